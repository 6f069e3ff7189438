//! The SPH solver at the extremes the jets reach: the highest wall-impact speed, a near-vacuum
//! double rarefaction, and material pulled into tension. Each run must end with finite fields
//! (measured: every one does, so an error here is a failure, not an accepted outcome).

use nalgebra::SVector;
use rockjet::eos::gruneisen::{Gruneisen, GruneisenParameters};
use rockjet::eos::ideal_gas::IdealGas;
use rockjet::eos::FluidEos;
use rockjet::material::hjc::{Hjc, HjcParameters};
use rockjet::riemann::{ExactRiemann, Primitive};
use rockjet::sph::boundary::{MirrorKind, MirrorPlane};
use rockjet::sph::model::{FluidModel, MaterialModel, SolidModel};
use rockjet::sph::particles::Particles;
use rockjet::sph::solver::{Simulation, SphSettings};
use rockjet::sph::SphError;

/// A 1-D column of `n` particles of spacing dx, velocity u(x).
fn column(n: usize, dx: f64, rho: f64, e: f64, u: impl Fn(f64) -> f64) -> Particles<1> {
    let mut p = Particles::default();
    for k in 0..n {
        let x = (k as f64 + 0.5) * dx;
        p.push(
            SVector::<f64, 1>::new(x),
            SVector::<f64, 1>::new(u(x)),
            rho * dx,
            rho,
            e,
            0,
        );
    }
    p
}

fn assert_finite(sim: &Simulation<1>) {
    let p = &sim.particles;
    for i in 0..p.len() {
        assert!(p.position_m[i][0].is_finite() && p.velocity_m_s[i][0].is_finite());
        assert!(p.density_kg_m3[i].is_finite() && p.density_kg_m3[i] > 0.0);
        assert!(p.pressure_pa[i].is_finite() && p.energy_j_kg[i].is_finite());
    }
}

/// Runs to `end_s`; the fields must then be finite.
fn ends_finite(sim: &mut Simulation<1>, end_s: f64) -> Result<(), SphError> {
    sim.run_until(end_s, |_| {})?;
    assert_finite(sim);
    Ok(())
}

#[test]
fn water_at_345_m_s_onto_a_wall_reaches_the_exact_plateau() {
    let water = Gruneisen::new(GruneisenParameters::water_ls_dyna()).unwrap();
    let dx = 1e-3;
    let length = 0.2;
    let wall = MirrorPlane {
        axis: 0,
        position_m: length,
        material_above: false,
        kind: MirrorKind::FreeSlip,
    };
    let settings = SphSettings {
        smoothing_factor: 1.0,
        ..SphSettings::default()
    };
    let mut sim = Simulation::new(
        column((length / dx) as usize, dx, 1000.0, 0.0, |_| 345.0),
        vec![Box::new(FluidModel {
            min_density_kg_m3: 0.0,
            eos: water,
        })],
        settings,
        vec![wall],
        vec![],
    )
    .unwrap();
    let t = 40e-6;
    assert_eq!(ends_finite(&mut sim, t), Ok(()));
    let at = |u| Primitive {
        density_kg_m3: 1000.0,
        velocity_m_s: u,
        energy_j_kg: 0.0,
    };
    let exact = ExactRiemann::solve(&water, at(345.0), at(-345.0)).unwrap();
    let shock = exact.shock_speeds_m_s().0.unwrap();
    // Mean pressure over the middle of the shocked layer, between the wall and the shock.
    let (near, far) = (length + 0.25 * shock * t, length + 0.75 * shock * t);
    let p = &sim.particles;
    let inside: Vec<f64> = (0..p.len())
        .filter(|&i| (far..=near).contains(&p.position_m[i][0]))
        .map(|i| p.pressure_pa[i])
        .collect();
    let mean = inside.iter().sum::<f64>() / inside.len() as f64;
    assert!(inside.len() > 10);
    assert!(
        (mean / exact.star_pressure_pa() - 1.0).abs() < 0.02,
        "{mean} vs {}",
        exact.star_pressure_pa()
    );
}

#[test]
fn einfeldt_near_vacuum_double_rarefaction_ends_with_finite_fields() {
    // Toro's test 2 (Einfeldt et al. 1991): u = -2 | +2, rho = 1, p = 0.4; p* = 0.00189.
    let gas = IdealGas::new(1.4).unwrap();
    let e = gas.energy_j_kg(1.0, 0.4);
    let mut sim = Simulation::new(
        column(
            400,
            1.0 / 400.0,
            1.0,
            e,
            |x| if x < 0.5 { -2.0 } else { 2.0 },
        ),
        vec![Box::new(FluidModel {
            min_density_kg_m3: 0.0,
            eos: gas,
        })],
        SphSettings::default(),
        vec![],
        vec![],
    )
    .unwrap();
    assert_eq!(ends_finite(&mut sim, 0.15), Ok(()));
    // The centre empties. SPH does not resolve the near-vacuum: the innermost particle
    // (x = 0.588 at 400 particles) keeps rho = 0.21 where the exact fan has 0.04, because its
    // kernel spans the gap. The check is only that the expansion happened, to the fan's
    // depth: at least a factor 3 below the initial density.
    let innermost = (0..sim.particles.len())
        .min_by(|&a, &b| {
            let d = |i: usize| (sim.particles.position_m[i][0] - 0.5).abs();
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    assert!(sim.particles.density_kg_m3[innermost] < 1.0 / 3.0);
}

#[test]
fn water_pulled_apart_ends_finite_in_tension() {
    // Two halves receding at 50 m/s: the expanded Grüneisen branch in deep tension.
    let water = Gruneisen::new(GruneisenParameters::water_ls_dyna()).unwrap();
    assert!(
        water.state(500.0, 0.0).is_ok(),
        "the expanded branch is defined at half density"
    );
    let mut sim = Simulation::new(
        column(
            200,
            1e-3,
            1000.0,
            0.0,
            |x| if x < 0.1 { -50.0 } else { 50.0 },
        ),
        vec![Box::new(FluidModel {
            min_density_kg_m3: 0.0,
            eos: water,
        })],
        SphSettings::default(),
        vec![],
        vec![],
    )
    .unwrap();
    assert_eq!(ends_finite(&mut sim, 50e-6), Ok(()));
    // The halves pull the middle into tension: the expanded branch carries it.
    let least = sim
        .particles
        .pressure_pa
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    assert!(least < 0.0, "no tension reached: least pressure {least} Pa");
}

#[test]
fn hjc_rock_in_tension_fails_to_full_damage_with_finite_fields() {
    // An HJC bar pulled apart at 30 m/s: the pressure is cut at -T (1 - D) and damage reaches 1.
    let hjc = Hjc::new(HjcParameters::default()).unwrap();
    let model = SolidModel::new(hjc);
    let models: Vec<Box<dyn MaterialModel<1>>> = vec![Box::new(model)];
    let dx = 0.5e-3;
    let mut sim = Simulation::new(
        column(
            100,
            dx,
            2440.0,
            0.0,
            |x| if x < 0.025 { -30.0 } else { 30.0 },
        ),
        models,
        SphSettings {
            smoothing_factor: 1.0,
            ..SphSettings::default()
        },
        vec![],
        vec![],
    )
    .unwrap();
    assert_eq!(ends_finite(&mut sim, 20e-6), Ok(()));
    let p = &sim.particles;
    let tensile_strength = HjcParameters::default().tensile_strength_pa;
    assert!(p
        .pressure_pa
        .iter()
        .all(|&q| q >= -tensile_strength * (1.0 + 1e-12)));
    let damaged = (0..p.len()).filter(|&i| sim.damage(i) >= 1.0).count();
    assert!(damaged > 0, "the tension never broke the bar");
}

#[test]
fn tabulated_co2_columns_colliding_reach_the_real_fluid_riemann_plateau() {
    // Two CO2 columns at the jet's inlet state (340 K, 60 MPa) meeting at 50 m/s each (the
    // plane between them is a rigid wall for either), between walls: SPH on the Span-Wagner
    // table against the exact Riemann solution on the direct solver. The walls' rarefactions
    // (60 -> 24 MPa) stay far from the central plateau (60 -> 96 MPa) until the end time.
    use rockjet::eos::table::{EosTable, TableRange};
    use rockjet::eos::FluidKind;
    let inlet = FluidKind::Co2.fluid().state_tp(340.0, 60e6).unwrap();
    let range = TableRange {
        rho_min_kg_m3: 750.0,
        rho_max_kg_m3: 1100.0,
        e_min_j_kg: inlet.energy_j_kg - 20e3,
        e_max_j_kg: inlet.energy_j_kg + 20e3,
        n_rho: 65,
        n_e: 65,
    };
    let table = EosTable::build(FluidKind::Co2.fluid(), range).unwrap();
    let (rho, e) = (inlet.density_kg_m3, inlet.energy_j_kg);
    let (dx, length, speed) = (1e-3, 0.4, 50.0);
    let wall = |x, above| MirrorPlane {
        axis: 0,
        position_m: x,
        material_above: above,
        kind: MirrorKind::FreeSlip,
    };
    let mut sim = Simulation::new(
        column((length / dx) as usize, dx, rho, e, |x| {
            if x < 0.5 * length {
                speed
            } else {
                -speed
            }
        }),
        vec![Box::new(FluidModel {
            min_density_kg_m3: 0.0,
            eos: table,
        })],
        SphSettings {
            smoothing_factor: 1.0,
            ..SphSettings::default()
        },
        vec![wall(0.0, true), wall(length, false)],
        vec![],
    )
    .unwrap();
    let t = 60e-6;
    assert_eq!(ends_finite(&mut sim, t), Ok(()));
    let at = |u| Primitive {
        density_kg_m3: rho,
        velocity_m_s: u,
        energy_j_kg: e,
    };
    let exact = ExactRiemann::solve(FluidKind::Co2.fluid(), at(speed), at(-speed)).unwrap();
    let shock = exact.shock_speeds_m_s().1.unwrap();
    let p = &sim.particles;
    let inside: Vec<f64> = (0..p.len())
        .filter(|&i| (p.position_m[i][0] - 0.5 * length).abs() <= 0.5 * shock * t)
        .map(|i| p.pressure_pa[i])
        .collect();
    let mean = inside.iter().sum::<f64>() / inside.len() as f64;
    assert!(inside.len() > 20);
    // Within 2 % of the rise p* - 60 MPa (about rho c V = 36 MPa).
    let rise = exact.star_pressure_pa() - 60e6;
    assert!(rise > 30e6 && rise < 45e6, "rise {rise}");
    assert!(
        ((mean - 60e6) / rise - 1.0).abs() < 0.02,
        "{mean} vs {}",
        exact.star_pressure_pa()
    );
}
