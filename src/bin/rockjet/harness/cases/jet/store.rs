//! The jet runs of one `verify` process: each variant runs once, on first demand, and its record
//! is shared by every case that asks for it.

use super::{JetGeometry, Record, Variant, SAMPLE_US, SEED_ARRIVAL_US, SEED_END_US};
use rayon::prelude::*;
use rockjet::scene::{JetRun, Observation};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The energy budget's drift from `start` to `now` over the kinetic energy the jet has brought
/// so far (its particles at the start and the rows since); NaN stays NaN, so a non-finite budget
/// fails the gate.
fn energy_error(start: &Observation, now: &Observation) -> f64 {
    let scale = start.kinetic_energy_j + now.inflow_kinetic_energy_j;
    (now.energy_budget_j - start.energy_budget_j).abs() / scale
}

/// The larger of two errors, NaN if either is (f64::max would drop a NaN; a NaN budget must
/// fail the gate).
fn worst(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

fn run_variant(variant: Variant) -> Record {
    let started = Instant::now();
    let mut record = Record {
        variant,
        series: Vec::new(),
        arrival_s: f64::NAN,
        profile: Vec::new(),
        wall_s: 0.0,
        energy_error: f64::NAN,
        mass_error: f64::NAN,
        error: None,
        frames: Vec::new(),
    };
    // The run's dimension: the plane and r-z are 2-D.
    let outcome = match variant.geometry {
        JetGeometry::Quarter3d => run_into::<3>(&mut record),
        JetGeometry::RoundRz | JetGeometry::PlanarSlab => run_into::<2>(&mut record),
    };
    record.error = outcome.err();
    record.wall_s = started.elapsed().as_secs_f64();
    record
}

/// Runs `record`'s variant in D dimensions to seed time 550 us, observing it every 10 us into
/// the record; why it stopped, if it did.
fn run_into<const D: usize>(record: &mut Record) -> Result<(), String> {
    let scene = record
        .variant
        .scene()?
        .resolve()
        .map_err(|e| e.to_string())?;
    let mut run = JetRun::<D>::new(&scene).map_err(|e| e.to_string())?;
    record.arrival_s = scene.standoff_m / run.inflow.velocity_m_s;
    let end_s = record.arrival_s + (SEED_END_US - SEED_ARRIVAL_US) * 1e-6;
    let start = run.observe().map_err(|e| e.to_string())?;
    record.series.push(start.clone());
    record.frames.push(run.damage_slice());
    record.energy_error = 0.0;
    observe_to(
        &mut run,
        &start,
        end_s,
        &mut record.energy_error,
        |run, now, _, _| {
            record.series.push(now);
            record.frames.push(run.damage_slice());
            Ok(())
        },
    )?;
    record.mass_error = run.mass_balance_error().map_err(|e| e.to_string())?;
    record.profile = run.column_profile();
    Ok(())
}

/// Advances `run` to `end_s` [s], observing it every `SAMPLE_US` and at `end_s`: each
/// observation raises `energy_error_max` (the budget's worst drift from `start` so far, kept when
/// the run stops)
/// and goes to `on_sample` with the run, its sample number (1, 2, ...) and its time [s]. Why the
/// run stopped, if it did.
pub(super) fn observe_to<const D: usize>(
    run: &mut JetRun<D>,
    start: &Observation,
    end_s: f64,
    energy_error_max: &mut f64,
    mut on_sample: impl FnMut(&JetRun<D>, Observation, usize, f64) -> Result<(), String>,
) -> Result<(), String> {
    let mut k = 1;
    loop {
        let t = (k as f64 * SAMPLE_US * 1e-6).min(end_s);
        run.advance_to(t, |_| {}).map_err(|e| e.to_string())?;
        let now = run.observe().map_err(|e| e.to_string())?;
        *energy_error_max = worst(*energy_error_max, energy_error(start, &now));
        on_sample(run, now, k, t)?;
        if t >= end_s {
            return Ok(());
        }
        k += 1;
    }
}

/// The records run so far, by variant key.
#[derive(Default)]
pub(super) struct RunStore {
    done: Mutex<HashMap<String, Arc<Record>>>,
    /// What `jet-rim-3d` measured of the rim at its end, for the plum-blossom claim (None when
    /// the case has not run in this process).
    pub(super) rim: Mutex<Option<String>>,
}

impl RunStore {
    /// The records of `variants`, running (in parallel) those this process has not run yet.
    pub(super) fn records(&self, variants: &[Variant]) -> Vec<Arc<Record>> {
        let done = &self.done;
        let missing: Vec<Variant> = {
            let map = done.lock().unwrap_or_else(|e| e.into_inner());
            variants
                .iter()
                .filter(|v| !map.contains_key(&v.key()))
                .copied()
                .collect()
        };
        let fresh: Vec<Record> = missing.into_par_iter().map(run_variant).collect();
        let mut map = done.lock().unwrap_or_else(|e| e.into_inner());
        for record in fresh {
            map.insert(record.variant.key(), Arc::new(record));
        }
        variants.iter().map(|v| map[&v.key()].clone()).collect()
    }
}

#[cfg(test)]
impl RunStore {
    /// A store that already holds `records` (synthetic run tables for tests).
    pub(super) fn holding(records: Vec<Arc<Record>>) -> Self {
        let done = records.into_iter().map(|r| (r.variant.key(), r)).collect();
        Self {
            done: Mutex::new(done),
            rim: Mutex::new(None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::worst;

    #[test]
    fn the_worst_error_keeps_a_nan() {
        assert_eq!(worst(0.1, 0.2), 0.2);
        assert!(worst(0.1, f64::NAN).is_nan());
        assert!(worst(f64::NAN, 0.2).is_nan());
    }
}
