//! The seed's jet results as cases (issue 8): `jet-temperature-sweep`, `jet-scco2-vs-water`,
//! `jet-damage-stages`, and `seed-claims`, which writes `claims.csv` by the rules of
//! `verification/claims.md`.
//!
//! Every case runs 2-D scenes built from `scenes/co2-2d-quick.toml` (the seed's block, jet and
//! nozzle) for each variant: fluid, inlet temperature, jet EOS choice and spacing. A variant runs
//! once per `verify` process and is shared, through one [`store::RunStore`] made by [`cases`],
//! by the cases that need it. Each run lasts until seed
//! time 550 us (the jet's arrival is the seed's 100 us, claims.md) and is observed every 10 us.
//!
//! The cases gate on solver health only (claims.md): runs that stop, the energy budget against
//! the energy brought in, the mass bookkeeping, and the resolution study. What they measure of
//! the seed's claims goes to CSV and PNG, and to the verdicts of `claims.csv`.

mod claims;
mod stages;
mod store;
mod sweep;
mod versus;

use crate::harness::tolerances::Mode;
use crate::harness::{Case, CaseContext, HarnessError, Metric};
use crate::io::plot::{LinePlot, Series};
use crate::io::{write_atomic, write_csv};
use rockjet::eos::FluidKind;
use rockjet::morphology::{three_stage_fit, PitShape};
use rockjet::scene::{JetEos, Observation, Scene};
use serde::Serialize;
use std::sync::Arc;
use store::RunStore;

pub(super) const BASE_SCENE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenes/co2-2d-quick.toml"
));
const TEMPERATURES_K: [u32; 5] = [320, 330, 340, 350, 360];
/// The seed's time of the jet's arrival at the rock [us].
const SEED_ARRIVAL_US: f64 = 100.0;
/// Seed time at which the runs end [us].
const SEED_END_US: f64 = 550.0;
const SAMPLE_US: f64 = 10.0;

/// Spacings of the resolution study [mm]: quick keeps the whole study (36 runs) within a few
/// minutes on 2 cores; full halves it.
fn spacings_mm(mode: Mode) -> [f64; 2] {
    match mode {
        Mode::Full => [1.0, 0.5],
        _ => [1.4, 1.0],
    }
}

/// The seed's own EOS for each fluid, then the fitted and the tabulated real fluid.
fn eos_choices(fluid: FluidKind) -> [JetEos; 3] {
    let printed = match fluid {
        FluidKind::Co2 => JetEos::SeedTable1,
        FluidKind::Water => JetEos::GruneisenWater,
    };
    [printed, JetEos::GruneisenFitted, JetEos::Tabulated]
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Variant {
    fluid: FluidKind,
    temperature_k: u32,
    eos: JetEos,
    spacing_mm: f64,
}

impl Variant {
    fn key(&self) -> String {
        format!(
            "{}-{}K-{}-{}mm",
            self.fluid.name(),
            self.temperature_k,
            self.eos.name(),
            self.spacing_mm
        )
    }

    fn scene(&self) -> Result<Scene, String> {
        let mut scene = Scene::from_toml(BASE_SCENE).map_err(|e| e.to_string())?;
        scene.run.name = self.key();
        scene.run.spacing_mm = self.spacing_mm;
        scene.jet.fluid = self.fluid;
        scene.jet.inlet_temperature_k = self.temperature_k as f64;
        scene.jet.eos = self.eos;
        Ok(scene)
    }
}

/// The four jet cases, sharing one store of runs.
pub fn cases() -> Vec<Box<dyn Case>> {
    let store = Arc::new(RunStore::default());
    vec![
        Box::new(sweep::JetTemperatureSweep(store.clone())),
        Box::new(versus::JetScco2VsWater(store.clone())),
        Box::new(stages::JetDamageStages(store.clone())),
        Box::new(claims::SeedClaims(store)),
    ]
}

/// One finished (or stopped) run.
#[derive(Debug, Clone)]
struct Record {
    variant: Variant,
    /// Observations every 10 us from t = 0.
    series: Vec<Observation>,
    /// Our time of the jet's arrival (stand-off / u) [s].
    arrival_s: f64,
    profile: Vec<(f64, f64)>,
    wall_s: f64,
    energy_error: f64,
    mass_error: f64,
    /// Why the run stopped early, if it did.
    error: Option<String>,
    /// The rock's damage slice (`JetRun::damage_slice`) at each observation, for the animation.
    frames: Vec<Vec<(f64, f64, f64)>>,
}

impl Record {
    fn seed_time_us(&self, o: &Observation) -> f64 {
        (o.time_s - self.arrival_s) * 1e6 + SEED_ARRIVAL_US
    }

    fn last(&self) -> Option<&Observation> {
        self.series.last()
    }

    /// Fractured volume at the end: failed rock present plus rock gone as debris [m^2].
    fn fractured_volume_m2(&self) -> f64 {
        let dx = self.variant.spacing_mm * 1e-3;
        self.last().map_or(f64::NAN, |o| {
            o.failed_volume_m3 + o.debris_count as f64 * dx * dx
        })
    }

    /// `pick` of the observations at seed time `t_us`, linear between the two samples around
    /// it (None outside the run).
    fn at_seed_time(&self, t_us: f64, pick: fn(&Observation) -> f64) -> Option<f64> {
        self.series.windows(2).find_map(|w| {
            let (t0, t1) = (self.seed_time_us(&w[0]), self.seed_time_us(&w[1]));
            (t0 <= t_us && t_us <= t1).then(|| {
                let f = (t_us - t0) / (t1 - t0);
                (1.0 - f) * pick(&w[0]) + f * pick(&w[1])
            })
        })
    }
}

fn sweep_variants(mode: Mode) -> Vec<Variant> {
    let mut out = Vec::new();
    for eos in eos_choices(FluidKind::Co2) {
        for spacing_mm in spacings_mm(mode) {
            for temperature_k in TEMPERATURES_K {
                out.push(Variant {
                    fluid: FluidKind::Co2,
                    temperature_k,
                    eos,
                    spacing_mm,
                });
            }
        }
    }
    out
}

fn at_temperature(fluid: FluidKind, temperature_k: u32, mode: Mode) -> Vec<Variant> {
    let mut out = Vec::new();
    for eos in eos_choices(fluid) {
        for spacing_mm in spacings_mm(mode) {
            out.push(Variant {
                fluid,
                temperature_k,
                eos,
                spacing_mm,
            });
        }
    }
    out
}

/// The health metrics every jet case gates on.
fn health(records: &[Arc<Record>]) -> Vec<Metric> {
    let failed = records.iter().filter(|r| r.error.is_some()).count();
    let finished: Vec<&Arc<Record>> = records.iter().filter(|r| r.error.is_none()).collect();
    let worst = |pick: fn(&Record) -> f64| {
        finished.iter().map(|r| pick(r)).fold(0.0, |a: f64, b| {
            if b.is_nan() {
                f64::INFINITY
            } else {
                a.max(b)
            }
        })
    };
    let mut spacings: Vec<f64> = finished.iter().map(|r| r.variant.spacing_mm).collect();
    spacings.sort_by(f64::total_cmp);
    spacings.dedup();
    vec![
        Metric::new("runs_stopped", failed as f64),
        Metric::new("energy_error_max", worst(|r| r.energy_error)),
        Metric::new("mass_error_max", worst(|r| r.mass_error)),
        Metric::new("resolutions", spacings.len() as f64),
    ]
}

/// `runs.csv`: one line per run with its end state, cost and health.
#[derive(Serialize)]
struct RunRow {
    fluid: &'static str,
    temperature_k: u32,
    eos: &'static str,
    spacing_mm: f64,
    wall_s: f64,
    fractured_volume_m2: f64,
    fractured_length_m: f64,
    failed_count: usize,
    debris_count: usize,
    pit_depth_m: f64,
    pit_width_m: f64,
    pit_area_m2: f64,
    w_index: f64,
    shape: String,
    energy_error: f64,
    mass_error: f64,
    stopped: String,
}

fn run_rows(records: &[Arc<Record>]) -> Vec<RunRow> {
    records
        .iter()
        .map(|r| {
            let last = r.last();
            let pick = |f: fn(&Observation) -> f64| last.map_or(f64::NAN, f);
            RunRow {
                fluid: r.variant.fluid.name(),
                temperature_k: r.variant.temperature_k,
                eos: r.variant.eos.name(),
                spacing_mm: r.variant.spacing_mm,
                wall_s: r.wall_s,
                fractured_volume_m2: r.fractured_volume_m2(),
                fractured_length_m: pick(|o| o.fractured_length_m),
                failed_count: last.map_or(0, |o| o.failed_count),
                debris_count: last.map_or(0, |o| o.debris_count),
                pit_depth_m: pick(|o| o.pit.depth_max_m),
                pit_width_m: pick(|o| o.pit.width_surface_m),
                pit_area_m2: pick(|o| o.pit.area_2d_m2),
                w_index: pick(|o| o.pit.w_index),
                shape: last.map_or("none".into(), |o| format!("{:?}", o.pit.shape)),
                energy_error: r.energy_error,
                mass_error: r.mass_error,
                stopped: r.error.clone().unwrap_or_default(),
            }
        })
        .collect()
}

fn variant_label(v: &Variant) -> String {
    format!("{} {}, {} mm", v.fluid.name(), v.eos.name(), v.spacing_mm)
}

#[derive(Serialize, Clone)]
struct StageFitRow {
    eos: &'static str,
    spacing_mm: f64,
    break1_us: f64,
    break1_lo_us: f64,
    break1_hi_us: f64,
    break2_us: f64,
    break2_lo_us: f64,
    break2_hi_us: f64,
    slope1_per_us: f64,
    slope2_per_us: f64,
    slope3_per_us: f64,
}

/// The three-stage fit of the failed count against seed time, from the arrival on.
fn stage_fit_row(r: &Record) -> StageFitRow {
    let samples: Vec<(f64, f64)> = r
        .series
        .iter()
        .map(|o| (r.seed_time_us(o), o.failed_count as f64))
        .filter(|&(t, _)| t >= SEED_ARRIVAL_US)
        .collect();
    let (t, y): (Vec<f64>, Vec<f64>) = samples.into_iter().unzip();
    let fit = three_stage_fit(&t, &y).ok();
    let get = |f: &dyn Fn(&rockjet::morphology::StageFit) -> f64| fit.as_ref().map_or(f64::NAN, f);
    StageFitRow {
        eos: r.variant.eos.name(),
        spacing_mm: r.variant.spacing_mm,
        break1_us: get(&|f| f.break_times[0]),
        break1_lo_us: get(&|f| f.break_ranges[0][0]),
        break1_hi_us: get(&|f| f.break_ranges[0][1]),
        break2_us: get(&|f| f.break_times[1]),
        break2_lo_us: get(&|f| f.break_ranges[1][0]),
        break2_hi_us: get(&|f| f.break_ranges[1][1]),
        slope1_per_us: get(&|f| f.slopes[0]),
        slope2_per_us: get(&|f| f.slopes[1]),
        slope3_per_us: get(&|f| f.slopes[2]),
    }
}
