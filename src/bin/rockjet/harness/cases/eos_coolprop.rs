//! Case `eos-coolprop`: rockjet's Span-Wagner CO2 and IAPWS-95 water against CoolProp 8.0.0 at
//! every state of `reference-data/coolprop/states.csv` (drawn by `generate.py` beside it).
//!
//! At each (T, p): rho, c, h, s, cp, cv, the viscosity mu and the phase from `Fluid::state_tp`, and the inverse
//! solvers the jet uses, started from the answer: (rho, e) -> (T, p) (SPH) and (p, h) -> T
//! and (p, s) -> T (nozzle); the round trips check rockjet against itself. Relative errors: rho, c, cp, cv against |value|; h against max(|h|, 1e5 J/kg) and s
//! against max(|s|, 1e3 J/(kg K)) (both are zero at a reference state, so a plain relative error
//! would be meaningless there). The reference file is compiled in, so the case runs anywhere.
//! Beside the gated comparison it reports, ungated, Peng-Robinson's CO2 density error against
//! Span-Wagner at 20, 40 and 60 MPa over 280-420 K (`peng_robinson_co2.csv`, `.png`).

use crate::harness::{Case, CaseContext, HarnessError, Metric};
use crate::io::plot::{LinePlot, Series};
use crate::io::write_csv;
use rockjet::eos::peng_robinson::Root;
use rockjet::eos::{EosError, FluidKind, State};
use serde::{Deserialize, Serialize};
use std::time::Instant;

pub struct EosCoolprop;

const STATES: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/reference-data/coolprop/states.csv"
));
const COOLPROP_TIMING: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/reference-data/coolprop/timing.csv"
));
/// Scales of the h and s errors (the issue's gates): h = 0 and s = 0 occur at reference states.
const H_SCALE_J_KG: f64 = 1e5;
const S_SCALE_J_KGK: f64 = 1e3;
/// Errors are floored here on the log-axis plots (an exact match would not plot).
const PLOT_FLOOR: f64 = 1e-17;
/// Bins (in T, and in log p) of the plots.
const T_BINS: usize = 24;

#[derive(Deserialize)]
struct Reference {
    fluid: String,
    #[serde(rename = "T_K")]
    temperature_k: f64,
    #[serde(rename = "p_Pa")]
    pressure_pa: f64,
    #[serde(rename = "rho_kg_m3")]
    density_kg_m3: f64,
    c_m_s: f64,
    #[serde(rename = "h_J_kg")]
    enthalpy_j_kg: f64,
    #[serde(rename = "s_J_kgK")]
    entropy_j_kgk: f64,
    #[serde(rename = "cp_J_kgK")]
    cp_j_kgk: f64,
    #[serde(rename = "cv_J_kgK")]
    cv_j_kgk: f64,
    #[serde(rename = "mu_Pa_s")]
    mu_pa_s: f64,
    phase: String,
}

#[derive(Serialize, Clone)]
struct ErrorRow {
    fluid: String,
    #[serde(rename = "t_k")]
    temperature_k: f64,
    #[serde(rename = "p_pa")]
    pressure_pa: f64,
    phase_coolprop: String,
    phase_rockjet: String,
    rho_rel_error: f64,
    c_rel_error: f64,
    h_rel_error: f64,
    s_rel_error: f64,
    cp_rel_error: f64,
    cv_rel_error: f64,
    mu_rel_error: f64,
    rho_e_t_rel_error: f64,
    rho_e_p_error_over_rho_c2: f64,
    p_h_t_rel_error: f64,
    p_s_t_rel_error: f64,
    error: String,
}

#[derive(Serialize)]
struct PengRobinsonRow {
    #[serde(rename = "t_k")]
    temperature_k: f64,
    #[serde(rename = "p_pa")]
    pressure_pa: f64,
    rho_span_wagner_kg_m3: f64,
    rho_peng_robinson_kg_m3: f64,
    rel_error: f64,
}

/// Peng-Robinson's density error against Span-Wagner for CO2 over the jet's range (reported,
/// not gated: it is the cheap model's known cost, not a defect).
const PR_PRESSURES_PA: [f64; 3] = [20e6, 40e6, 60e6];
const PR_T_RANGE_K: (f64, f64) = (280.0, 420.0);
const PR_T_STEPS: usize = 57;

#[derive(Serialize)]
struct TimingRow {
    fluid: String,
    rockjet_seconds_per_tp_state: f64,
    coolprop_seconds_per_tp_state: f64,
    speed_up: f64,
}

fn rel(value: f64, reference: f64, scale: f64) -> f64 {
    (value - reference).abs() / scale
}

fn fluid_of(name: &str) -> Option<FluidKind> {
    match name {
        "CO2" => Some(FluidKind::Co2),
        "Water" => Some(FluidKind::Water),
        _ => None,
    }
}

/// The data lines of the committed file, counted as text (not by the CSV reader that the case
/// compares through): the case must read every one of them.
fn committed_states() -> usize {
    STATES
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .count()
}

/// The errors of one state; solver failures land in `error` with NaN errors.
fn compare(kind: FluidKind, r: &Reference) -> ErrorRow {
    let fluid = kind.fluid();
    let mut row = ErrorRow {
        fluid: r.fluid.clone(),
        temperature_k: r.temperature_k,
        pressure_pa: r.pressure_pa,
        phase_coolprop: r.phase.clone(),
        phase_rockjet: String::new(),
        rho_rel_error: f64::NAN,
        c_rel_error: f64::NAN,
        h_rel_error: f64::NAN,
        s_rel_error: f64::NAN,
        cp_rel_error: f64::NAN,
        cv_rel_error: f64::NAN,
        mu_rel_error: f64::NAN,
        rho_e_t_rel_error: f64::NAN,
        rho_e_p_error_over_rho_c2: f64::NAN,
        p_h_t_rel_error: f64::NAN,
        p_s_t_rel_error: f64::NAN,
        error: String::new(),
    };
    let result = (|| -> Result<(), EosError> {
        let s: State = fluid.state_tp(r.temperature_k, r.pressure_pa)?;
        row.phase_rockjet = s.phase.name().into();
        row.rho_rel_error = rel(s.density_kg_m3, r.density_kg_m3, r.density_kg_m3.abs());
        row.c_rel_error = rel(s.sound_speed_m_s, r.c_m_s, r.c_m_s.abs());
        row.h_rel_error = rel(
            s.enthalpy_j_kg,
            r.enthalpy_j_kg,
            r.enthalpy_j_kg.abs().max(H_SCALE_J_KG),
        );
        row.s_rel_error = rel(
            s.entropy_j_kgk,
            r.entropy_j_kgk,
            r.entropy_j_kgk.abs().max(S_SCALE_J_KGK),
        );
        row.cp_rel_error = rel(s.cp_j_kgk, r.cp_j_kgk, r.cp_j_kgk.abs());
        row.cv_rel_error = rel(s.cv_j_kgk, r.cv_j_kgk, r.cv_j_kgk.abs());
        row.mu_rel_error = rel(fluid.viscosity_pa_s(&s)?, r.mu_pa_s, r.mu_pa_s.abs());
        let back = fluid.state_rho_e(s.density_kg_m3, s.energy_j_kg, None)?;
        row.rho_e_t_rel_error = rel(back.temperature_k, r.temperature_k, r.temperature_k);
        // A liquid's p at fixed rho is steep in T: its error is measured against the bulk
        // modulus rho c^2, i.e. as the density change that would explain it.
        row.rho_e_p_error_over_rho_c2 = rel(
            back.pressure_pa,
            s.pressure_pa,
            s.density_kg_m3 * s.sound_speed_m_s.powi(2),
        );
        let nozzle = fluid.state_ph(r.pressure_pa, s.enthalpy_j_kg)?;
        row.p_h_t_rel_error = rel(nozzle.temperature_k, r.temperature_k, r.temperature_k);
        let isentrope = fluid.state_ps(r.pressure_pa, s.entropy_j_kgk)?;
        row.p_s_t_rel_error = rel(isentrope.temperature_k, r.temperature_k, r.temperature_k);
        Ok(())
    })();
    if let Err(error) = result {
        row.error = error.to_string();
    }
    row
}

/// Seconds per (T, p) -> full state for `kind` over the reference states, best of three passes.
fn time_per_state(kind: FluidKind, states: &[(f64, f64)]) -> f64 {
    let fluid = kind.fluid();
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let started = Instant::now();
        let mut sink = 0.0;
        for &(t, p) in states {
            if let Ok(s) = fluid.state_tp(t, p) {
                sink += s.sound_speed_m_s;
            }
        }
        let elapsed = started.elapsed().as_secs_f64();
        std::hint::black_box(sink);
        best = best.min(elapsed / states.len().max(1) as f64);
    }
    best
}

impl Case for EosCoolprop {
    fn name(&self) -> &'static str {
        "eos-coolprop"
    }

    fn summary(&self) -> &'static str {
        "Span-Wagner CO2 and IAPWS-95 water agree with CoolProp 8.0.0 at ~1000 committed (T, p) states"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let csv_error = |source| HarnessError::ReferenceData {
            path: "reference-data/coolprop/states.csv",
            source,
        };
        let mut rows = Vec::new();
        let mut unknown_fluids = 0usize;
        for record in csv::Reader::from_reader(STATES.as_bytes()).deserialize() {
            let reference: Reference = record.map_err(csv_error)?;
            match fluid_of(&reference.fluid) {
                Some(kind) => rows.push((kind, compare(kind, &reference))),
                None => unknown_fluids += 1,
            }
        }
        let errors: Vec<ErrorRow> = rows.iter().map(|(_, row)| row.clone()).collect();
        write_csv(&ctx.dir.join("errors.csv"), &errors)?;

        let mut timing = Vec::new();
        for kind in FluidKind::ALL {
            let states: Vec<(f64, f64)> = rows
                .iter()
                .filter(|(k, _)| *k == kind)
                .map(|(_, r)| (r.temperature_k, r.pressure_pa))
                .collect();
            let ours = time_per_state(kind, &states);
            let theirs = coolprop_seconds(kind);
            timing.push(TimingRow {
                fluid: kind.name().into(),
                rockjet_seconds_per_tp_state: ours,
                coolprop_seconds_per_tp_state: theirs,
                speed_up: theirs / ours,
            });
        }
        write_csv(&ctx.dir.join("timing.csv"), &timing)?;
        self.plot(ctx, &rows)?;
        self.peng_robinson(ctx)?;

        // A failed state has NaN errors; max() would skip them, so failures are counted apart.
        let max = |f: fn(&ErrorRow) -> f64| {
            errors
                .iter()
                .map(f)
                .filter(|v| !v.is_nan())
                .fold(0.0, f64::max)
        };
        let failed = errors.iter().filter(|r| !r.error.is_empty()).count() + unknown_fluids;
        let phase_mismatches = errors
            .iter()
            .filter(|r| r.error.is_empty() && r.phase_rockjet != r.phase_coolprop)
            .count();
        Ok(vec![
            Metric::new(
                "states_unread",
                committed_states().saturating_sub(errors.len()) as f64,
            ),
            Metric::new("failed_states", failed as f64),
            Metric::new("phase_mismatches", phase_mismatches as f64),
            Metric::new("rho_rel_error_max", max(|r| r.rho_rel_error)),
            Metric::new("c_rel_error_max", max(|r| r.c_rel_error)),
            Metric::new("h_rel_error_max", max(|r| r.h_rel_error)),
            Metric::new("s_rel_error_max", max(|r| r.s_rel_error)),
            Metric::new("cp_rel_error_max", max(|r| r.cp_rel_error)),
            Metric::new("cv_rel_error_max", max(|r| r.cv_rel_error)),
            Metric::new("mu_rel_error_max", max(|r| r.mu_rel_error)),
            Metric::new(
                "rho_e_roundtrip_t_rel_error_max",
                max(|r| r.rho_e_t_rel_error),
            ),
            Metric::new(
                "rho_e_roundtrip_p_error_over_rho_c2_max",
                max(|r| r.rho_e_p_error_over_rho_c2),
            ),
            Metric::new("p_h_roundtrip_t_rel_error_max", max(|r| r.p_h_t_rel_error)),
            Metric::new("p_s_roundtrip_t_rel_error_max", max(|r| r.p_s_t_rel_error)),
        ])
    }
}

/// CoolProp's seconds per (T, p) state, as `generate.py` measured them (NaN if absent).
fn coolprop_seconds(kind: FluidKind) -> f64 {
    let label = match kind {
        FluidKind::Co2 => "CO2",
        FluidKind::Water => "Water",
    };
    COOLPROP_TIMING
        .lines()
        .skip(1)
        .filter_map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            (fields.first() == Some(&label))
                .then(|| fields.get(2).and_then(|v| v.trim().parse().ok()))
                .flatten()
        })
        .next()
        .unwrap_or(f64::NAN)
}

impl EosCoolprop {
    /// `peng_robinson_co2.csv` and `.png`: rho_PR / rho_SW - 1 against T at 20, 40, 60 MPa.
    fn peng_robinson(&self, ctx: &CaseContext) -> Result<(), HarnessError> {
        let fluid = FluidKind::Co2.fluid();
        let mut rows = Vec::new();
        for p in PR_PRESSURES_PA {
            for i in 0..PR_T_STEPS {
                let t = PR_T_RANGE_K.0
                    + (PR_T_RANGE_K.1 - PR_T_RANGE_K.0) * i as f64 / (PR_T_STEPS - 1) as f64;
                let Ok(reference) = fluid.state_tp(t, p) else {
                    continue;
                };
                let rho_pr = fluid.peng_robinson.density_kg_m3(t, p, Root::Liquid);
                rows.push(PengRobinsonRow {
                    temperature_k: t,
                    pressure_pa: p,
                    rho_span_wagner_kg_m3: reference.density_kg_m3,
                    rho_peng_robinson_kg_m3: rho_pr,
                    rel_error: rho_pr / reference.density_kg_m3 - 1.0,
                });
            }
        }
        write_csv(&ctx.dir.join("peng_robinson_co2.csv"), &rows)?;
        let series = PR_PRESSURES_PA
            .iter()
            .map(|&p| Series {
                label: format!("{:.0} MPa", p * 1e-6),
                points: rows
                    .iter()
                    .filter(|r| r.pressure_pa == p)
                    .map(|r| (r.temperature_k, 100.0 * r.rel_error))
                    .collect(),
                dashed: false,
            })
            .collect();
        LinePlot {
            title: "CO2: Peng-Robinson density error against Span-Wagner",
            x_label: "T [K]",
            y_label: "rho_PR / rho_SW - 1 [%]",
            log_y: false,
            series,
        }
        .write(&ctx.dir.join("peng_robinson_co2.png"))?;
        Ok(())
    }

    /// The error plots over T and over log p.
    fn plot(&self, ctx: &CaseContext, rows: &[(FluidKind, ErrorRow)]) -> Result<(), HarnessError> {
        self.plot_over(ctx, rows, "T [K]", "t", |r| r.temperature_k)?;
        self.plot_over(ctx, rows, "log10(p / Pa) [-]", "p", |r| {
            r.pressure_pa.log10()
        })
    }

    /// Per fluid, the largest error of each property in bins of `axis`, with two gates dashed.
    fn plot_over(
        &self,
        ctx: &CaseContext,
        rows: &[(FluidKind, ErrorRow)],
        x_label: &str,
        suffix: &str,
        axis: fn(&ErrorRow) -> f64,
    ) -> Result<(), HarnessError> {
        type Field = (&'static str, &'static str, fn(&ErrorRow) -> f64);
        let fields: [Field; 7] = [
            ("rho", "rho_rel_error_max", |r| r.rho_rel_error),
            ("c", "c_rel_error_max", |r| r.c_rel_error),
            ("h", "h_rel_error_max", |r| r.h_rel_error),
            ("s", "s_rel_error_max", |r| r.s_rel_error),
            ("cp", "cp_rel_error_max", |r| r.cp_rel_error),
            ("cv", "cv_rel_error_max", |r| r.cv_rel_error),
            ("mu", "mu_rel_error_max", |r| r.mu_rel_error),
        ];
        for kind in FluidKind::ALL {
            let mine: Vec<&ErrorRow> = rows
                .iter()
                .filter(|(k, _)| *k == kind)
                .map(|(_, r)| r)
                .collect();
            let (t0, t1) = mine.iter().fold((f64::MAX, f64::MIN), |(a, b), r| {
                (a.min(axis(r)), b.max(axis(r)))
            });
            if mine.is_empty() {
                continue;
            }
            let width = (t1 - t0).max(1e-3) / T_BINS as f64;
            let mut series = Vec::new();
            for (label, metric, field) in fields {
                let mut worst = [f64::NAN; T_BINS];
                for r in &mine {
                    let bin = (((axis(r) - t0) / width) as usize).min(T_BINS - 1);
                    let value = field(r).max(PLOT_FLOOR);
                    if value.is_finite() {
                        worst[bin] = if worst[bin].is_nan() {
                            value
                        } else {
                            worst[bin].max(value)
                        };
                    }
                }
                series.push(Series {
                    label: format!("{label} (max per bin)"),
                    points: worst
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.is_finite())
                        .map(|(i, v)| (t0 + (i as f64 + 0.5) * width, *v))
                        .collect(),
                    dashed: false,
                });
                if label == "rho" || label == "c" {
                    if let Some(gate) = ctx.tolerance(metric) {
                        series.push(Series {
                            label: format!("{label} gate"),
                            points: vec![(t0, gate), (t1, gate)],
                            dashed: true,
                        });
                    }
                }
            }
            let title = format!(
                "{} vs CoolProp 8.0.0: largest relative error per {suffix} bin",
                kind.fluid().model.name
            );
            LinePlot {
                title: &title,
                x_label,
                y_label: "relative error [-]",
                log_y: true,
                series,
            }
            .write(
                &ctx.dir
                    .join(format!("errors_{}_over_{suffix}.png", kind.name())),
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_committed_file_holds_the_states_issue_3_asks_for() {
        // At least 500 CO2 and 300 water states (generate.py draws 700 and 350).
        let count = |fluid: &str| {
            STATES
                .lines()
                .skip(1)
                .filter(|l| l.split(',').next() == Some(fluid))
                .count()
        };
        assert!(count("CO2") >= 500, "{} CO2 states", count("CO2"));
        assert!(count("Water") >= 300, "{} water states", count("Water"));
        assert_eq!(committed_states(), count("CO2") + count("Water"));
    }
}
