//! Case `noh-rz`: the spherical Noh problem (Noh 1987, J. Comput. Phys. 72:78) in axisymmetric
//! (r-z) SPH, the check of the r-z hydrodynamics against an exact solution with a shock and of
//! its error at the axis.
//!
//! An ideal gas (gamma = 5/3) of density 1 at rest pressure ~0 streams at speed 1 towards the
//! origin. Exact (spherical): a shock leaves the origin at speed 1/3; inside it rho = 64, v = 0,
//! p = 64/3; outside rho = (1 + t / R)^2, v = -1 (R = |x| the distance from the origin). The gas
//! starts as a ball of radius 1, of which the quarter r >= 0, z >= 0 is simulated (the axis and a
//! mirror plane z = 0); the exact solution holds inside R < 1 - t, where the ball's free surface
//! has not yet been felt. At t = 0.6 the shock stands at R = 0.2.
//!
//! Measures at t = 0.6, per resolution dx = 1 / cells: the L1 density error
//! sum V_i |rho_i - rho(R_i)| / sum V_i rho(R_i) over the particles with R < 0.35 (V = m / rho,
//! the ring's volume), its observed order between the two finest resolutions, and, reported
//! beside it, the same L1 error restricted to the particles within 2h of the axis (the known
//! weakness of r-z SPH) and away from it. Writes `convergence.csv` and, for the finest run,
//! `profile.csv` (R, rho, exact rho, distance from the axis) and `profile.png`.

use crate::harness::tolerances::Mode;
use crate::harness::{Case, CaseContext, HarnessError, Metric};
use crate::io::plot::{LinePlot, Series};
use crate::io::write_csv;
use nalgebra::SVector;
use rockjet::eos::ideal_gas::IdealGas;
use rockjet::sph::boundary::{MirrorKind, MirrorPlane};
use rockjet::sph::geometry::Geometry;
use rockjet::sph::model::{FluidModel, MaterialModel};
use rockjet::sph::particles::Particles;
use rockjet::sph::solver::{Simulation, SphSettings};
use serde::Serialize;
use std::time::Instant;

const GAMMA: f64 = 5.0 / 3.0;
/// The rest pressure (the problem's is zero; an ideal gas needs some for a real sound speed).
const REST_PRESSURE: f64 = 1e-6;
const END_TIME: f64 = 0.6;
/// Particles within this distance of the origin are measured (inside 1 - t = 0.4, the region the
/// ball's free surface has not reached, less a margin of a few smoothing lengths).
const MEASURED_RADIUS: f64 = 0.35;
/// Cells across the unit radius.
const CELLS_QUICK: [usize; 3] = [25, 50, 100];
const CELLS_FULL: [usize; 4] = [25, 50, 100, 200];

/// The exact density at distance `radius` from the origin at time t.
fn exact_density(radius: f64, t: f64) -> f64 {
    if radius < t / 3.0 {
        64.0
    } else {
        (1.0 + t / radius).powi(2)
    }
}

#[derive(Serialize)]
struct ConvergenceRow {
    cells: usize,
    dx: f64,
    particles: usize,
    steps: u64,
    wall_s: f64,
    l1_density_error: f64,
    /// The L1 error of the particles within 2h of the axis.
    l1_near_axis: f64,
    /// The L1 error of the particles farther from the axis.
    l1_off_axis: f64,
    energy_error: f64,
}

#[derive(Serialize)]
struct ProfileRow {
    radius: f64,
    density: f64,
    exact_density: f64,
    distance_from_axis: f64,
    /// Within 2h of the axis.
    near_axis: bool,
}

struct Run {
    row: ConvergenceRow,
    profile: Vec<ProfileRow>,
}

fn run(cells: usize) -> Result<Run, HarnessError> {
    let gas = IdealGas::new(GAMMA).map_err(|e| HarnessError::computation("ideal gas", e))?;
    let dx = 1.0 / cells as f64;
    let geometry = Geometry::Axisymmetric;
    let energy = gas.energy_j_kg(1.0, REST_PRESSURE);
    let mut p = Particles::<2>::default();
    for i in 0..cells {
        for k in 0..cells {
            let x = SVector::from([(i as f64 + 0.5) * dx, (k as f64 + 0.5) * dx]);
            if x.norm() < 1.0 {
                let mass = geometry.cell_mass_kg(&x, 1.0, dx);
                p.push(x, -x / x.norm(), mass, 1.0, energy, 0);
            }
        }
    }
    let materials: Vec<Box<dyn MaterialModel<2>>> = vec![Box::new(FluidModel {
        eos: gas,
        min_density_kg_m3: 0.0,
    })];
    let settings = SphSettings {
        geometry,
        ..SphSettings::default()
    };
    let mirror = MirrorPlane {
        axis: 1,
        position_m: 0.0,
        material_above: true,
        kind: MirrorKind::FreeSlip,
    };
    let what = format!("Noh at 1 / dx = {cells}");
    let started = Instant::now();
    let mut sim = Simulation::new(p, materials, settings, vec![mirror], vec![])
        .map_err(|e| HarnessError::computation(&what, e))?;
    let energy_start = sim.energy_budget_j();
    let mut energy_error: f64 = 0.0;
    sim.run_until(END_TIME, |sim| {
        let error = (sim.energy_budget_j() - energy_start).abs() / energy_start;
        energy_error = energy_error.max(error);
    })
    .map_err(|e| HarnessError::computation(&what, e))?;
    let p = &sim.particles;
    let measured: Vec<usize> = (0..p.len())
        .filter(|&i| p.position_m[i].norm() < MEASURED_RADIUS)
        .collect();
    let l1 = |subset: &mut dyn Iterator<Item = usize>| {
        let (mut error, mut total) = (0.0, 0.0);
        for i in subset {
            let volume = p.mass_kg[i] / p.density_kg_m3[i];
            let exact = exact_density(p.position_m[i].norm(), END_TIME);
            error += volume * (p.density_kg_m3[i] - exact).abs();
            total += volume * exact;
        }
        error / total
    };
    let near_axis = |i: &usize| p.position_m[*i][0] < 2.0 * p.smoothing_length_m[*i];
    let profile = measured
        .iter()
        .map(|&i| ProfileRow {
            radius: p.position_m[i].norm(),
            density: p.density_kg_m3[i],
            exact_density: exact_density(p.position_m[i].norm(), END_TIME),
            distance_from_axis: p.position_m[i][0],
            near_axis: near_axis(&i),
        })
        .collect();
    Ok(Run {
        row: ConvergenceRow {
            cells,
            dx,
            particles: p.len(),
            steps: sim.steps(),
            wall_s: started.elapsed().as_secs_f64(),
            l1_density_error: l1(&mut measured.iter().copied()),
            l1_near_axis: l1(&mut measured.iter().copied().filter(near_axis)),
            l1_off_axis: l1(&mut measured.iter().copied().filter(|i| !near_axis(i))),
            energy_error,
        },
        profile,
    })
}

/// The profile's particles near (or off) the axis as a line in R.
fn profile_series(profile: &[ProfileRow], near_axis: bool, label: &str) -> Series {
    let mut points: Vec<(f64, f64)> = profile
        .iter()
        .filter(|r| r.near_axis == near_axis)
        .map(|r| (r.radius, r.density))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    Series {
        label: label.into(),
        points,
        dashed: false,
    }
}

/// Case `noh-rz`.
pub struct NohRz;

impl Case for NohRz {
    fn name(&self) -> &'static str {
        "noh-rz"
    }

    fn summary(&self) -> &'static str {
        "Spherical Noh problem in r-z SPH: L1 density error against the exact solution at three or more resolutions, its observed order, and the error near the axis (reported)"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let cells: &[usize] = if ctx.mode == Mode::Full {
            &CELLS_FULL
        } else {
            &CELLS_QUICK
        };
        let mut runs = Vec::new();
        for &n in cells {
            runs.push(run(n)?);
        }
        let rows: Vec<&ConvergenceRow> = runs.iter().map(|r| &r.row).collect();
        write_csv(&ctx.dir.join("convergence.csv"), &rows)?;
        let finest = runs.last().expect("at least one resolution");
        write_csv(&ctx.dir.join("profile.csv"), &finest.profile)?;
        let exact: Vec<(f64, f64)> = (1..=350)
            .map(|k| {
                let radius = k as f64 * 1e-3;
                (radius, exact_density(radius, END_TIME))
            })
            .collect();
        LinePlot {
            title: "Spherical Noh in r-z at t = 0.6: density against distance from the origin",
            x_label: "r [-] (dimensionless)",
            y_label: "rho [-] (dimensionless)",
            log_y: false,
            series: vec![
                profile_series(&finest.profile, true, "SPH within 2h of the axis"),
                profile_series(&finest.profile, false, "SPH off the axis"),
                Series {
                    label: "exact".into(),
                    points: exact,
                    dashed: true,
                },
            ],
        }
        .write(&ctx.dir.join("profile.png"))?;
        let [.., coarser, finer] = rows.as_slice() else {
            return Err(HarnessError::computation(
                "noh-rz",
                "fewer than two resolutions",
            ));
        };
        let order = (coarser.l1_density_error / finer.l1_density_error).log2()
            / (finer.cells as f64 / coarser.cells as f64).log2();
        let energy = rows.iter().map(|r| r.energy_error).fold(0.0, f64::max);
        Ok(vec![
            Metric::new("l1_density_error", finer.l1_density_error),
            Metric::new("l1_observed_order", order),
            Metric::new("energy_error", energy),
        ])
    }
}
