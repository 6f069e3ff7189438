//! `jet-rim-3d` (issue 21): the Sc-CO2 jet on the seed's whole block in 3-D
//! (`scenes/co2-3d-full-coarse.toml`: 1 mm, four particles per jet radius, no symmetry planes),
//! and the azimuthal modes of its crater rim, which a quarter cannot hold (it keeps only even
//! modes). Full mode runs to seed time 550 us; quick runs the first 20 us after the jet's
//! arrival as a smoke run of the 3-D full-block scene (the impact, before a pit exists).
//!
//! The rim, by the rule written before the first run (`verification/README.md`): the pit points
//! are the rock particles of the top layer (less than one spacing below the original surface and
//! less than half a spacing above it: not the debris thrown up), outside the boundary zone (two
//! spacings next to the side faces), whose damage has reached 1; `rockjet::morphology::rim_modes` takes their (x, y) on 16 sectors
//! of the full circle and gives the relative amplitudes of modes 1-7. `rim_modes.csv` holds
//! them every 50 us and at the run's end, `rim_sectors.csv` the sector radii at the end.
//! The plum-blossom claim needs k >= 3 with amplitude >= 0.1 at three resolutions
//! (`verification/claims.md`); one coarse resolution decides nothing, and the case says so.
//!
//! Gates: solver health only, as the other jet cases (runs that stop, the energy budget, the
//! mass bookkeeping).

use super::store::{observe_to, RunStore};
use super::{SEED_ARRIVAL_US, SEED_END_US};
use crate::harness::tolerances::Mode;
use crate::harness::{Case, CaseContext, HarnessError, Metric};
use crate::io::write_atomic;
use rockjet::morphology::{rim_modes, RimModes};
use rockjet::scene::{JetRun, Scene, ROCK};
use std::sync::Arc;

const SCENE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenes/co2-3d-full-coarse.toml"
));
/// Sectors of the full circle: about 3 mm of arc at the 8 mm of a jet-sized rim, three
/// particles of the 1 mm lattice.
const SECTORS: usize = 16;
/// The highest mode 16 sectors resolve without aliasing.
const MAX_MODE: usize = 7;
/// Time after the jet's arrival that the quick smoke run covers [us].
const SMOKE_US: f64 = 20.0;
/// Observations of the rim: every fifth of the budget's (`store::observe_to`: 10 us), 50 us.
const RIM_EVERY_SAMPLES: usize = 5;

pub struct JetRim3d(pub(super) Arc<RunStore>);

/// The rim's modes now, from the failed top-layer rock (module doc), or why there are none.
fn rim_now(run: &JetRun<3>, spacing_m: f64) -> Result<RimModes, String> {
    let p = &run.sim.particles;
    // Outside the boundary zone, as the other jet measures.
    let inner = run.inner_radius_m();
    let pit: Vec<(f64, f64)> = (0..p.len())
        .filter(|&i| {
            let x = &p.position_m[i];
            p.material[i] == ROCK
                && (-0.5 * spacing_m..spacing_m).contains(&-x[2])
                && x[0].abs().max(x[1].abs()) < inner
                && run.sim.damage(i) >= 1.0
        })
        .map(|i| (p.position_m[i][0], p.position_m[i][1]))
        .collect();
    rim_modes(&pit, SECTORS, false, MAX_MODE).map_err(|e| e.to_string())
}

impl Case for JetRim3d {
    fn name(&self) -> &'static str {
        "jet-rim-3d"
    }

    fn summary(&self) -> &'static str {
        "the CO2 jet on the whole block in 3-D at 1 mm: the crater rim's azimuthal modes (full: to seed time 550 us; quick: a 20 us smoke run), solver health gated"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let fail = |e: &dyn std::fmt::Display| HarnessError::computation("jet-rim-3d run", e);
        let scene = Scene::from_toml(SCENE)
            .and_then(|s| s.resolve())
            .map_err(|e| fail(&e))?;
        let spacing_m = scene.domain.spacing_m;
        let mut run = JetRun::<3>::new(&scene).map_err(|e| fail(&e))?;
        let arrival_s = scene.standoff_m / run.inflow.velocity_m_s;
        let after_arrival_us = match ctx.mode {
            Mode::Full => SEED_END_US - SEED_ARRIVAL_US,
            _ => SMOKE_US,
        };
        let end_s = arrival_s + after_arrival_us * 1e-6;
        let start = run.observe().map_err(|e| fail(&e))?;
        let mut energy = 0.0;
        let mut rows = String::from("time_us,seed_time_us,mean_radius_mm,dominant_mode");
        for k in 1..=MAX_MODE {
            rows.push_str(&format!(",amplitude_{k}"));
        }
        rows.push('\n');
        let mut last_rim = Err("no observation".to_string());
        let observed = observe_to(&mut run, &start, end_s, &mut energy, |run, _, k, t| {
            if k % RIM_EVERY_SAMPLES != 0 && t < end_s {
                return Ok(());
            }
            last_rim = rim_now(run, spacing_m);
            let seed_us = SEED_ARRIVAL_US + (t - arrival_s) * 1e6;
            match &last_rim {
                Ok(m) => {
                    rows.push_str(&format!(
                        "{},{seed_us},{},{}",
                        t * 1e6,
                        m.mean_radius_m * 1e3,
                        m.dominant_mode.map_or(0, |k| k)
                    ));
                    for a in &m.amplitudes {
                        rows.push_str(&format!(",{a}"));
                    }
                    rows.push('\n');
                }
                Err(why) => rows.push_str(&format!("# t = {} us: no rim: {why}\n", t * 1e6)),
            }
            Ok(())
        });
        let stopped = match observed {
            Ok(()) => 0.0,
            Err(e) => {
                rows.push_str(&format!("# stopped: {e}\n"));
                1.0
            }
        };
        write_atomic(&ctx.dir.join("rim_modes.csv"), rows.as_bytes())?;
        let mut sectors = String::from("sector,theta_centre_deg,radius_mm\n");
        if let Ok(m) = &last_rim {
            for (i, r) in m.sector_radius_m.iter().enumerate() {
                let theta = (i as f64 + 0.5) * 360.0 / SECTORS as f64;
                sectors.push_str(&format!("{i},{theta},{}\n", r * 1e3));
            }
        }
        write_atomic(&ctx.dir.join("rim_sectors.csv"), sectors.as_bytes())?;
        let seed_end_us = SEED_ARRIVAL_US + after_arrival_us;
        let measured = match (&last_rim, stopped > 0.0) {
            (_, true) => "the 1 mm whole-block run stopped".to_string(),
            (Ok(m), false) => format!(
                "jet-rim-3d at 1 mm (one spacing), seed time {seed_end_us:.0} us: dominant mode {} \
                 with amplitude {:.2}, mean rim radius {:.1} mm",
                m.dominant_mode.map_or(0, |k| k),
                m.dominant_mode.map_or(0.0, |k| m.amplitudes[k - 1]),
                m.mean_radius_m * 1e3
            ),
            (Err(why), false) => {
                format!("jet-rim-3d at 1 mm, seed time {seed_end_us:.0} us: no rim ({why})")
            }
        };
        *self.0.rim.lock().unwrap_or_else(|e| e.into_inner()) = Some(measured);
        Ok(vec![
            Metric::new("runs_stopped", stopped),
            Metric::new("energy_error_max", energy),
            Metric::new(
                "mass_error_max",
                run.mass_balance_error().map_err(|e| fail(&e))?,
            ),
        ])
    }
}
