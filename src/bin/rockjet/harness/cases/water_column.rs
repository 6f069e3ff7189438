//! Case `water-column`: a round water column (radius 4 mm, LS-DYNA Grüneisen water) at 100 m/s
//! in axisymmetric (r-z) SPH, onto a rigid wall and onto an elastic block.
//!
//! References, both one-dimensional and exact until the release from the column's free edge
//! reaches the axis (at about t_r = R / c*, c* the sound speed of the shocked water at rest):
//! - rigid wall: the water-hammer plateau of the exact Riemann problem, the Hugoniot state of the
//!   water with particle speed u_p = V (172.5 MPa, the plateau `riemann-gruneisen` checks);
//! - elastic block (rho = 2440 kg/m^3, K = 16 GPa, G = 14.86 GPa: the seed's rock, elastic): the
//!   water's Hugoniot p(u_p) meeting the block's acoustic line p = rho2 c_L2 (V - u_p), solved by
//!   bisection on p (the two-media value `tests/contact.rs` finds in 1-D, 143 MPa).
//!
//! Measure: the centre pressure, the mean SPH pressure of the shocked water within R / 4 of the
//! axis, between 2 dx above the wall (or interface) and half the exact shock's distance from it
//! (the plateau, away from the particle layer at the wall and from the smeared shock, as the 1-D
//! contact test measures it), averaged over the window 0.4 t_r to 0.8 t_r (after the shock has
//! formed, before the edge release), per resolution R / dx. A resolution too coarse for the
//! plateau to hold a particle reads NaN. Writes `convergence.csv`, `history.csv` (time, centre pressure and the
//! wall force d P_z / dt of the finest rigid-wall run) and `history.png`.

use crate::harness::tolerances::Mode;
use crate::harness::{Case, CaseContext, HarnessError, Metric};
use crate::io::plot::{LinePlot, Series};
use crate::io::write_csv;
use nalgebra::SVector;
use rockjet::eos::gruneisen::{Gruneisen, GruneisenParameters};
use rockjet::eos::FluidEos;
use rockjet::material::elastic::LinearElastic;
use rockjet::riemann::hugoniot_point;
use rockjet::sph::boundary::{MirrorKind, MirrorPlane};
use rockjet::sph::geometry::Geometry;
use rockjet::sph::model::{FluidModel, MaterialModel, SolidModel};
use rockjet::sph::particles::Particles;
use rockjet::sph::solver::{Simulation, SphSettings};
use serde::Serialize;
use std::time::Instant;

const RADIUS_M: f64 = 4e-3;
/// Column length: its shock reaches the top after about 7 us, long after the window.
const LENGTH_M: f64 = 12e-3;
const SPEED_M_S: f64 = 100.0;
/// The block: radius and depth three column radii (its bottom's echo returns after 6 us).
const BLOCK_SIZE_M: f64 = 12e-3;
pub(super) const BLOCK_DENSITY_KG_M3: f64 = 2440.0;
const BLOCK_BULK_MODULUS_PA: f64 = 16e9;
const BLOCK_SHEAR_MODULUS_PA: f64 = 14.86e9;
/// Cells across the column's radius, R / dx.
const CELLS_QUICK: [usize; 4] = [8, 16, 32, 64];
const CELLS_FULL: [usize; 5] = [8, 16, 32, 64, 128];
const WATER: u16 = 1;

/// What the column lands on.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    Wall,
    Block,
}

#[derive(Serialize)]
struct ConvergenceRow {
    target: &'static str,
    cells_across: usize,
    dx_mm: f64,
    particles: usize,
    steps: u64,
    wall_s: f64,
    centre_pressure_mpa: f64,
    exact_mpa: f64,
    pressure_error: f64,
    energy_error_max: f64,
}

#[derive(Serialize)]
struct HistoryRow {
    time_us: f64,
    centre_pressure_mpa: f64,
    wall_force_kn: f64,
}

#[derive(Serialize)]
struct ProfileRow {
    z_mm: f64,
    r_mm: f64,
    pressure_mpa: f64,
}

struct Run {
    row: ConvergenceRow,
    history: Vec<HistoryRow>,
    /// The water's pressure within R / 4 of the axis at the end (the window's close).
    profile: Vec<ProfileRow>,
}

/// The pressure of the water struck at `SPEED_M_S` against a target of acoustic impedance
/// `impedance` (infinite: a rigid wall): the Hugoniot point whose p = Z (V - u_p), by bisection
/// on p [Pa].
fn impact_pressure_pa(eos: &Gruneisen, rho0: f64, impedance: f64) -> Result<f64, HarnessError> {
    let particle_speed = |p: f64| {
        hugoniot_point(eos, rho0, 0.0, p)
            .map(|h| h.particle_velocity_m_s)
            .map_err(|e| HarnessError::computation("water Hugoniot", e))
    };
    // Below the water-hammer value rho0 C V the residual is negative, above 4 times it positive.
    let (mut lo, mut hi) = (1.0, 4.0 * rho0 * eos.parameters().c_m_s * SPEED_M_S);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let u_p = particle_speed(mid)?;
        let residual = if impedance.is_finite() {
            mid - impedance * (SPEED_M_S - u_p)
        } else {
            u_p - SPEED_M_S
        };
        if residual < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Cell centres ((i + 1/2) dx, z0 + (k + 1/2) dx) of an r-z rectangle.
pub(super) fn lattice(radius_m: f64, z0_m: f64, height_m: f64, dx: f64) -> Vec<SVector<f64, 2>> {
    let (across, up) = (
        (radius_m / dx).round() as usize,
        (height_m / dx).round() as usize,
    );
    (0..up)
        .flat_map(|k| {
            (0..across)
                .map(move |i| SVector::from([(i as f64 + 0.5) * dx, z0_m + (k as f64 + 0.5) * dx]))
        })
        .collect()
}

/// The elastic block of `Target::Block`.
pub(super) fn elastic_block() -> Result<LinearElastic, HarnessError> {
    LinearElastic::new(
        BLOCK_DENSITY_KG_M3,
        BLOCK_BULK_MODULUS_PA,
        BLOCK_SHEAR_MODULUS_PA,
    )
    .map_err(|e| HarnessError::computation("elastic block", e))
}

fn run(
    target: Target,
    cells: usize,
    exact_pa: f64,
    eos: Gruneisen,
    block: LinearElastic,
) -> Result<Run, HarnessError> {
    let water = eos.parameters();
    let rho0 = water.reference_density_kg_m3;
    let dx = RADIUS_M / cells as f64;
    let geometry = Geometry::Axisymmetric;
    let mut p = Particles::<2>::default();
    let down = SVector::from([0.0, -SPEED_M_S]);
    for x in lattice(RADIUS_M, 0.0, LENGTH_M, dx) {
        p.push(
            x,
            down,
            geometry.cell_mass_kg(&x, rho0, dx),
            rho0,
            0.0,
            WATER,
        );
    }
    let mut mirrors = Vec::new();
    match target {
        Target::Wall => mirrors.push(MirrorPlane {
            axis: 1,
            position_m: 0.0,
            material_above: true,
            kind: MirrorKind::FreeSlip,
        }),
        Target::Block => {
            for x in lattice(BLOCK_SIZE_M, -BLOCK_SIZE_M, BLOCK_SIZE_M, dx) {
                let mass = geometry.cell_mass_kg(&x, BLOCK_DENSITY_KG_M3, dx);
                p.push(x, SVector::zeros(), mass, BLOCK_DENSITY_KG_M3, 0.0, 0);
            }
        }
    }
    let materials: Vec<Box<dyn MaterialModel<2>>> = vec![
        Box::new(SolidModel::new(block)),
        Box::new(FluidModel {
            eos,
            min_density_kg_m3: 0.0,
        }),
    ];
    let settings = SphSettings {
        geometry,
        ..SphSettings::default()
    };
    let what = format!("water column at R / dx = {cells}");
    let started = Instant::now();
    let mut sim = Simulation::new(p, materials, settings, mirrors, vec![])
        .map_err(|e| HarnessError::computation(&what, e))?;
    // The shocked water at rest: its sound speed sets when the edge release reaches the axis.
    let shocked = hugoniot_point(&eos, rho0, 0.0, exact_pa)
        .map_err(|e| HarnessError::computation(&what, e))?;
    let c_star = eos
        .state(shocked.density_kg_m3, shocked.energy_j_kg)
        .map_err(|e| HarnessError::computation(&what, e))?
        .sound_speed_m_s;
    let release_s = RADIUS_M / c_star;
    let window = (0.4 * release_s, 0.8 * release_s);
    let shock_speed = shocked.shock_speed_m_s - SPEED_M_S;
    let energy_start = sim.energy_budget_j();
    let mut energy_error_max: f64 = 0.0;
    let mut history = Vec::new();
    let mut momentum_before = (0.0, sim.particles.momentum_kg_m_s()[1]);
    let (mut sum, mut samples) = (0.0, 0usize);
    sim.run_until(window.1, |sim| {
        let error = (sim.energy_budget_j() - energy_start).abs() / energy_start;
        energy_error_max = energy_error_max.max(error);
        let p = &sim.particles;
        let t = sim.time_s();
        let plateau = 2.0 * dx..0.5 * shock_speed * t;
        let centre: Vec<f64> = (0..p.len())
            .filter(|&i| {
                p.material[i] == WATER
                    && p.position_m[i][0] < 0.25 * RADIUS_M
                    && plateau.contains(&p.position_m[i][1])
            })
            .map(|i| p.pressure_pa[i])
            .collect();
        let centre_pa = centre.iter().sum::<f64>() / centre.len() as f64;
        let momentum = p.momentum_kg_m_s()[1];
        if (window.0..=window.1).contains(&t) && !centre.is_empty() {
            sum += centre_pa;
            samples += 1;
        }
        history.push(HistoryRow {
            time_us: t * 1e6,
            centre_pressure_mpa: centre_pa * 1e-6,
            wall_force_kn: (momentum - momentum_before.1) / (t - momentum_before.0) * 1e-3,
        });
        momentum_before = (t, momentum);
    })
    .map_err(|e| HarnessError::computation(&what, e))?;
    let centre = sum / samples as f64;
    let p = &sim.particles;
    let profile = (0..p.len())
        .filter(|&i| p.material[i] == WATER && p.position_m[i][0] < 0.25 * RADIUS_M)
        .map(|i| ProfileRow {
            z_mm: p.position_m[i][1] * 1e3,
            r_mm: p.position_m[i][0] * 1e3,
            pressure_mpa: p.pressure_pa[i] * 1e-6,
        })
        .collect();
    Ok(Run {
        row: ConvergenceRow {
            target: match target {
                Target::Wall => "rigid wall",
                Target::Block => "elastic block",
            },
            cells_across: cells,
            dx_mm: dx * 1e3,
            particles: sim.particles.len(),
            steps: sim.steps(),
            wall_s: started.elapsed().as_secs_f64(),
            centre_pressure_mpa: centre * 1e-6,
            exact_mpa: exact_pa * 1e-6,
            pressure_error: (centre / exact_pa - 1.0).abs(),
            energy_error_max,
        },
        history,
        profile,
    })
}

/// Case `water-column`.
pub struct WaterColumn;

impl Case for WaterColumn {
    fn name(&self) -> &'static str {
        "water-column"
    }

    fn summary(&self) -> &'static str {
        "A round water column at 100 m/s in r-z onto a rigid wall and an elastic block: the centre pressure against the exact 1-D impact values until the edge release arrives"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let cells: &[usize] = if ctx.mode == Mode::Full {
            &CELLS_FULL
        } else {
            &CELLS_QUICK
        };
        let params = GruneisenParameters::water_ls_dyna();
        let eos =
            Gruneisen::new(params).map_err(|e| HarnessError::computation("LS-DYNA water", e))?;
        let rho0 = params.reference_density_kg_m3;
        let block = elastic_block()?;
        let impedance = BLOCK_DENSITY_KG_M3 * block.longitudinal_wave_speed_m_s();
        let wall_exact = impact_pressure_pa(&eos, rho0, f64::INFINITY)?;
        let block_exact = impact_pressure_pa(&eos, rho0, impedance)?;
        let mut wall = Vec::new();
        let mut on_block = Vec::new();
        for &n in cells {
            wall.push(run(Target::Wall, n, wall_exact, eos, block)?);
            on_block.push(run(Target::Block, n, block_exact, eos, block)?);
        }
        let rows: Vec<&ConvergenceRow> = wall.iter().chain(&on_block).map(|r| &r.row).collect();
        write_csv(&ctx.dir.join("convergence.csv"), &rows)?;
        let finest = wall.last().expect("at least one resolution");
        let finest_block = on_block.last().expect("at least one resolution");
        write_csv(&ctx.dir.join("history.csv"), &finest.history)?;
        write_csv(&ctx.dir.join("profile_wall.csv"), &finest.profile)?;
        write_csv(&ctx.dir.join("profile_block.csv"), &finest_block.profile)?;
        let end_us = finest.history.last().map_or(1.0, |r| r.time_us);
        LinePlot {
            title: "Water column at 100 m/s on a rigid wall (r-z, finest): centre pressure",
            x_label: "t [us]",
            y_label: "p [MPa]",
            log_y: false,
            series: vec![
                Series {
                    label: format!("SPH, R / dx = {}", finest.row.cells_across),
                    points: finest
                        .history
                        .iter()
                        .map(|r| (r.time_us, r.centre_pressure_mpa))
                        .collect(),
                    dashed: false,
                },
                Series {
                    label: format!("exact 1-D wall value {:.1} MPa", wall_exact * 1e-6),
                    points: vec![(0.0, wall_exact * 1e-6), (end_us, wall_exact * 1e-6)],
                    dashed: true,
                },
            ],
        }
        .write(&ctx.dir.join("history.png"))?;
        let energy = rows.iter().map(|r| r.energy_error_max).fold(0.0, f64::max);
        Ok(vec![
            Metric::new("wall_pressure_error", finest.row.pressure_error),
            Metric::new("block_pressure_error", finest_block.row.pressure_error),
            Metric::new("energy_error", energy),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_impact_pressures_are_the_published_plateaus() {
        // docs/references.md and issue 5: 172.5 MPa on a rigid wall at 100 m/s; tests/contact.rs:
        // 143.0 MPa on the elastic block.
        let params = GruneisenParameters::water_ls_dyna();
        let eos = Gruneisen::new(params).unwrap();
        let wall = impact_pressure_pa(&eos, 1000.0, f64::INFINITY).unwrap();
        assert!((wall * 1e-6 - 172.5).abs() < 0.1, "{wall}");
        let block = LinearElastic::new(2440.0, 16e9, 14.86e9).unwrap();
        let z = 2440.0 * block.longitudinal_wave_speed_m_s();
        let on_block = impact_pressure_pa(&eos, 1000.0, z).unwrap();
        assert!((on_block * 1e-6 - 143.0).abs() < 0.1, "{on_block}");
    }
}
