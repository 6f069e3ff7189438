//! Case `sod`: Sod's shock tube (Sod 1978; docs/references.md) with the ideal-gas EOS, gamma = 1.4,
//! run to t = 0.2 at several resolutions against the exact solution (`rockjet::riemann`).
//!
//! Writes `profile_n{N}.csv` per resolution (N = particles left of the diaphragm),
//! `convergence.csv` (the speed-accuracy trade: resolution, particles, steps, wall time, L1 of
//! rho, u and p) and `density.png`, `l1_vs_wall_time.png`. L1 is the volume-weighted mean
//! error over 0.1 <= x <= 0.9, which leaves out the wall ghosts' neighbourhood. The observed
//! order is the least-squares slope of log L1(rho) against log N.

use super::shock_tube::{Tube, TubeRun};
use crate::harness::tolerances::Mode;
use crate::harness::{Case, CaseContext, HarnessError, Metric};
use crate::io::plot::{LinePlot, Series};
use crate::io::write_csv;
use rockjet::eos::ideal_gas::IdealGas;
use rockjet::riemann::{ExactRiemann, Primitive};
use rockjet::sph::solver::{DensityMethod, SphSettings};
use serde::Serialize;

pub struct Sod;

const QUICK: [usize; 3] = [200, 400, 800];
const FULL: [usize; 5] = [200, 400, 800, 1600, 3200];
/// h = dx: the cubic B-spline on its own knot lattice is an exact partition of unity
/// (Schoenberg 1946), so the summed density and the pressure force carry no lattice error. At
/// h = 1.3 dx (the 3-D default) that error is O(1e-2) in the rarefaction fan at every
/// resolution: the zeroth-order inconsistency of SPH (Quinlan et al. 2006, IJNME 66:2064), which
/// does not shrink with dx at fixed h/dx and would cap the observed order.
const SMOOTHING_FACTOR: f64 = 1.0;
const L1_FROM: f64 = 0.1;
const L1_TO: f64 = 0.9;

#[derive(Serialize)]
struct ConvergenceRow {
    resolution: usize,
    particles: usize,
    steps: u64,
    wall_s: f64,
    l1_rho: f64,
    l1_u: f64,
    l1_p: f64,
}

/// Least-squares slope of -log(error) against log(resolution).
pub fn observed_order(resolutions: &[usize], errors: &[f64]) -> f64 {
    let xs: Vec<f64> = resolutions.iter().map(|&n| (n as f64).ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| -e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

impl Case for Sod {
    fn name(&self) -> &'static str {
        "sod"
    }

    fn summary(&self) -> &'static str {
        "Sod's shock tube (ideal gas) against the exact Riemann solution: L1 errors, observed order, cost"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let gas = IdealGas::new(1.4).expect("1.4 is a valid gamma");
        let state = |rho: f64, p: f64| Primitive {
            density_kg_m3: rho,
            velocity_m_s: 0.0,
            energy_j_kg: gas.energy_j_kg(rho, p),
        };
        let (left, right) = (state(1.0, 1.0), state(0.125, 0.1));
        let exact =
            ExactRiemann::solve(&gas, left, right).map_err(|e| HarnessError::Computation {
                what: "exact Sod solution".into(),
                message: e.to_string(),
            })?;
        let resolutions: &[usize] = if ctx.mode == Mode::Full {
            &FULL
        } else {
            &QUICK
        };
        let mut runs: Vec<TubeRun> = Vec::new();
        let mut rows = Vec::new();
        for &n in resolutions {
            let tube = Tube {
                x_min: 0.0,
                x_max: 1.0,
                diaphragm: 0.5,
                left,
                right,
                left_spacing: 0.5 / n as f64,
                wall_at_min: true,
                wall_at_max: true,
                end_time: 0.2,
            };
            let settings = SphSettings {
                density: DensityMethod::Summation,
                smoothing_factor: SMOOTHING_FACTOR,
                ..SphSettings::default()
            };
            let run = tube.run(gas, settings, &exact)?;
            write_csv(&ctx.dir.join(format!("profile_n{n}.csv")), &run.profile)?;
            rows.push(ConvergenceRow {
                resolution: n,
                particles: run.particles,
                steps: run.steps,
                wall_s: run.wall_s,
                l1_rho: run.l1(L1_FROM, L1_TO, |r| (r.rho, r.rho_exact)),
                l1_u: run.l1(L1_FROM, L1_TO, |r| (r.u, r.u_exact)),
                l1_p: run.l1(L1_FROM, L1_TO, |r| (r.p, r.p_exact)),
            });
            runs.push(run);
        }
        write_csv(&ctx.dir.join("convergence.csv"), &rows)?;
        let finest = runs.last().expect("at least one resolution");
        let exact_line: Vec<(f64, f64)> = (0..=1000)
            .map(|k| {
                let x = k as f64 / 1000.0;
                (x, exact.sample((x - 0.5) / 0.2).density_kg_m3)
            })
            .collect();
        let mut series = vec![Series {
            label: "exact".into(),
            points: exact_line,
            dashed: true,
        }];
        for (run, n) in runs.iter().zip(resolutions) {
            series.push(Series {
                label: format!("SPH, N = {n}"),
                points: run.profile.iter().map(|r| (r.x, r.rho)).collect(),
                dashed: false,
            });
        }
        LinePlot {
            title: "Sod shock tube, density at t = 0.2",
            x_label: "x [-] (dimensionless)",
            y_label: "rho [-] (dimensionless)",
            log_y: false,
            series,
        }
        .write(&ctx.dir.join("density.png"))?;
        let trade = |label: &str, pick: fn(&ConvergenceRow) -> f64| Series {
            label: label.into(),
            points: rows.iter().map(|r| (r.wall_s, pick(r))).collect(),
            dashed: false,
        };
        LinePlot {
            title: "Sod: L1 error against wall time (one point per resolution)",
            x_label: "wall time [s]",
            y_label: "L1 error of rho [-]",
            log_y: true,
            series: vec![
                trade("L1(rho)", |r| r.l1_rho),
                trade("L1(u)", |r| r.l1_u),
                trade("L1(p)", |r| r.l1_p),
            ],
        }
        .write(&ctx.dir.join("l1_vs_wall_time.png"))?;
        let l1_rho: Vec<f64> = rows.iter().map(|r| r.l1_rho).collect();
        let last = rows.last().expect("at least one resolution");
        Ok(vec![
            Metric::new("l1_rho_finest", last.l1_rho),
            Metric::new("observed_order_rho", observed_order(resolutions, &l1_rho)),
            Metric::new("energy_error_finest", finest.energy_error),
        ])
    }
}
