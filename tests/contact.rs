//! Fluid-solid contact through the shared SPH pair loop: a water column at 100 m/s onto an
//! elastic rock block (1-D), the interface pressure before release waves arrive.
//!
//! Reference: the water side follows its Rankine-Hugoniot curve from rest (LS-DYNA Grüneisen
//! water: p_H = rho0 C^2 eta / (1 - S1 eta - S2 eta^2 - S3 eta^3)^2, u_p^2 = p_H eta / rho0, with
//! eta = 1 - rho0/rho), the rock its acoustic line p = rho2 c2 v; the interface pressure solves
//! p_H(eta) = rho2 c2 (V - u_p(eta)). The two-media water-hammer formula
//! V rho1 c1 rho2 c2 / (rho1 c1 + rho2 c2) is the same with the water's shock speed taken as C:
//! at 100 m/s it is 11 % below, the difference being the water's Hugoniot, not the contact.

use nalgebra::SVector;
use rockjet::eos::gruneisen::{Gruneisen, GruneisenParameters};
use rockjet::material::elastic::LinearElastic;
use rockjet::sph::model::{FluidModel, MaterialModel, SolidModel};
use rockjet::sph::particles::Particles;
use rockjet::sph::solver::{Simulation, SphSettings};

const SPEED_M_S: f64 = 100.0;

/// Exact interface pressure by bisection on eta, from the Hugoniot written out here.
fn exact_interface_pressure(w: &GruneisenParameters, rock_impedance: f64) -> f64 {
    let hugoniot = |eta: f64| {
        let den = 1.0 - w.s1 * eta - w.s2 * eta * eta - w.s3 * eta.powi(3);
        w.reference_density_kg_m3 * w.c_m_s * w.c_m_s * eta / (den * den)
    };
    let residual = |eta: f64| {
        let p = hugoniot(eta);
        let u_p = (p * eta / w.reference_density_kg_m3).sqrt();
        p - rock_impedance * (SPEED_M_S - u_p)
    };
    let (mut lo, mut hi) = (0.0, 0.2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hugoniot(0.5 * (lo + hi))
}

#[test]
fn water_hammer_on_an_elastic_block_matches_the_two_media_solution() {
    let water = GruneisenParameters::water_ls_dyna();
    let (rho_rock, k, g) = (2440.0, 16e9, 14.86e9);
    let rock = LinearElastic::new(rho_rock, k, g).unwrap();
    let rock_impedance = rho_rock * rock.longitudinal_wave_speed_m_s();
    let dx = 0.5e-3;
    let mut p = Particles::<1>::default();
    // Water on [-0.1, 0) moving at +100 m/s, rock on [0, 0.2) at rest.
    for k in 0..200 {
        let x = -0.1 + (k as f64 + 0.5) * dx;
        p.push(
            SVector::<f64, 1>::new(x),
            SVector::<f64, 1>::new(SPEED_M_S),
            1000.0 * dx,
            1000.0,
            0.0,
            1,
        );
    }
    for k in 0..400 {
        let x = (k as f64 + 0.5) * dx;
        p.push(
            SVector::<f64, 1>::new(x),
            SVector::zeros(),
            rho_rock * dx,
            rho_rock,
            0.0,
            0,
        );
    }
    let materials: Vec<Box<dyn MaterialModel<1>>> = vec![
        Box::new(SolidModel::new(rock)),
        Box::new(FluidModel {
            min_density_kg_m3: 0.0,
            eos: Gruneisen::new(water).unwrap(),
        }),
    ];
    let settings = SphSettings {
        smoothing_factor: 1.0,
        ..SphSettings::default()
    };
    let mut sim = Simulation::new(p, materials, settings, vec![], vec![]).unwrap();
    // 30 us: the water's shock has run 5 cm of its 10, the rock's wave 11.5 cm of its 20.
    sim.run_until(30e-6, |_| {}).unwrap();
    let p = &sim.particles;
    let near: Vec<f64> = (0..p.len())
        .filter(|&i| p.material[i] == 1 && (-0.02..-0.004).contains(&p.position_m[i][0]))
        .map(|i| p.pressure_pa[i])
        .collect();
    assert!(near.len() > 10);
    let measured = near.iter().sum::<f64>() / near.len() as f64;
    let exact = exact_interface_pressure(&water, rock_impedance);
    let acoustic =
        SPEED_M_S * 1000.0 * water.c_m_s * rock_impedance / (1000.0 * water.c_m_s + rock_impedance);
    assert!(
        (measured / exact - 1.0).abs() < 0.05,
        "SPH {measured} against exact {exact}"
    );
    // The acoustic formula misses the water's nonlinearity by about 11 % here (see above).
    assert!(
        (exact / acoustic - 1.0 - 0.11).abs() < 0.02,
        "exact {exact} acoustic {acoustic}"
    );
}

/// The seed's CO2 jet (fitted Grüneisen, 60 MPa and 330 K at the inlet, radius 4 mm) on the HJC
/// block at 1 mm, in `dimension`, run to 5 us: the mean axial stress -sigma_zz of the rock's top
/// row and of the row below it, over the rings or columns within 3 mm of the axis [Pa].
fn top_rows_axial_stress(dimension: &str) -> (f64, f64) {
    use rockjet::scene::{JetRun, Scene};
    let text = format!(
        "[run]\nname = \"top-row\"\ndimension = {dimension}\nspacing_mm = 1.0\n\
         end_time_us = 5.0\noutput_interval_us = 5.0\n\n\
         [rock]\nwidth_mm = 24.0\ndepth_mm = 12.0\n\n\
         [jet]\nfluid = \"co2\"\ninlet_pressure_mpa = 60.0\ninlet_temperature_k = 330.0\n\
         radius_mm = 4.0\nstandoff_mm = 2.0\neos = \"gruneisen-fitted\"\n"
    );
    let resolved = Scene::from_toml(&text).unwrap().resolve().unwrap();
    let mut run = JetRun::<2>::new(&resolved).unwrap();
    run.advance_to(resolved.end_time_s, |_| {}).unwrap();
    let p = &run.sim.particles;
    let dx = 1e-3;
    let row_mean = |row: f64| {
        let stresses: Vec<f64> = (0..p.len())
            .filter(|&i| {
                let x = p.position_m[i];
                p.material[i] == rockjet::scene::ROCK
                    && x[0].abs() < 3e-3
                    && (-(row + 1.0) * dx..-row * dx).contains(&x[1])
            })
            .map(|i| p.pressure_pa[i] - p.deviator_pa[i][(1, 1)])
            .collect();
        assert!(
            stresses.len() >= 3,
            "row {row}: {} particles",
            stresses.len()
        );
        stresses.iter().sum::<f64>() / stresses.len() as f64
    };
    (row_mean(0.0), row_mean(1.0))
}

/// The rock's top row carries the jet's load as the row below it does (traction continuity:
/// the load changes over the impact's few microseconds, a row is crossed in a quarter of one),
/// in the plane and in r-z. Rule, set before its first run: the top row's mean within 25 % of
/// the second row's. A solid whose continuity counted the fluid's neighbours by their mass (the
/// plane's rule until 2026-12-24) read 179 against 68 MPa in the plane at 5 us: its top row was
/// compressed by the fluid's motion, not its own, and failed first (the 3-D block's early
/// failure that r-z did not show).
#[test]
fn a_jet_loads_the_rock_s_top_row_as_the_row_below_it() {
    for dimension in ["2", "\"axisymmetric\""] {
        let (top, second) = top_rows_axial_stress(dimension);
        assert!(
            second > 20e6,
            "{dimension}: the second row carries {second} Pa"
        );
        assert!(
            (top / second - 1.0).abs() < 0.25,
            "{dimension}: top row {top} Pa against {second} Pa below it"
        );
    }
}
