//! `jet-rz-vs-3d` (issue 17, item 2): the round jet in r-z against the same jet on a quarter of
//! the block in 3-D (two symmetry planes), at the round jet's coarsest spacing (quick 2 mm,
//! full 1 mm), one CO2 and one water case: the cross-check of the axisymmetric answer.
//!
//! The runs: 330 K, 60 MPa, the seed's printed EOS sets (the real fluids fail no ring or a few
//! at these spacings in r-z, README, so their pits would compare zero with zero); the r-z runs
//! are `jet-scco2-vs-water`'s, three ensemble members with coalesced thin rings; the quarter is
//! one run with the first member's seed, the same numerics (the viscosity switch) but no ring
//! coalescing (it has no rings). Its volumes are the whole block's (four quarters).
//!
//! Compared at seed time 550 us (`rz_vs_3d.csv`): the pit depth and the surface width (the
//! column measures of claims.md) and the fractured volume. The rule, written before the first
//! run: the 3-D value agrees with r-z when it lies within twice the r-z ensemble's standard
//! deviation of its mean (claims.md's noise rule, with the one 3-D run taken to have the r-z
//! spread); otherwise the CSV gives the difference. The agreement is reported, not gated: one
//! coarse spacing decides nothing about convergence. Gates: solver health, as the other jet
//! cases.
//!
//! Known biases of the comparison: the quarter's jet is a staircase of lattice columns, 13 mm^2
//! of the quarter at 1 mm against pi R^2 / 4 = 12.57 mm^2 (+3.5 %; -4.5 % at 2 mm). The column
//! measures average an annulus's lattice stacks (since 2026-12-25; before, they pooled its
//! particles, so that one intact particle anywhere on the ring set its depth, and the quarter's
//! depth and width read low); the pit profiles in the figure are the same columns
//! (`JetRun::column_profile`; until 2026-12-25 the binned profile, which pooled an annulus's
//! particles). The volumes are the failed rock within the inner radius (both geometries
//! leave the boundary zone out), the failed counts in `runs.csv` the quarter's own.

use super::*;

pub struct JetRzVs3d(pub(super) Arc<RunStore>);

/// The cross-check's inlet temperature [K]: the seed's scene's.
const TEMPERATURE_K: u32 = 330;

/// The variants: the round jet's r-z study at 330 K with the seed's printed set of each fluid
/// (every spacing and member, so that the health gate can see it complete; the store has them
/// from `jet-scco2-vs-water`), and the 3-D quarter's run.
fn crosscheck_variants(mode: Mode) -> Vec<Variant> {
    let mut out = Vec::new();
    for fluid in [FluidKind::Co2, FluidKind::Water] {
        let printed = eos_choices(fluid)[0];
        for geometry in [JetGeometry::RoundRz, JetGeometry::Quarter3d] {
            out.extend(
                at_temperature(geometry, fluid, TEMPERATURE_K, mode)
                    .into_iter()
                    .filter(|v| v.eos == printed),
            );
        }
    }
    out
}

#[derive(Serialize)]
struct CrossRow {
    fluid: &'static str,
    eos: &'static str,
    spacing_mm: f64,
    quantity: &'static str,
    rz_mean: f64,
    rz_sd: f64,
    rz_members: usize,
    quarter_3d: f64,
    /// 3-D less the r-z mean.
    difference: f64,
    /// 3-D over the r-z mean.
    ratio: f64,
    /// The rule of the module notes: `agrees` within 2 s, `differs` beyond, `not run`.
    outcome: &'static str,
}

/// A run's value of a compared quantity.
type Pick = fn(&Record) -> f64;

/// The quantities compared, each in the unit its name gives.
const QUANTITIES: [(&str, Pick); 3] = [
    ("pit depth [mm]", |r| {
        r.last()
            .map_or(f64::NAN, |o| o.pit_columns.depth_max_m * 1e3)
    }),
    ("pit width at the surface [mm]", |r| {
        r.last()
            .map_or(f64::NAN, |o| o.pit_columns.width_surface_m * 1e3)
    }),
    ("fractured volume [mm^3]", |r| r.claims_volume() * 1e9),
];

fn cross_rows(records: &[Arc<Record>], spacing_mm: f64) -> Vec<CrossRow> {
    let mut rows = Vec::new();
    for fluid in [FluidKind::Co2, FluidKind::Water] {
        let of = |geometry: JetGeometry| -> Vec<Arc<Record>> {
            records
                .iter()
                .filter(|r| {
                    r.variant.fluid == fluid
                        && r.variant.geometry == geometry
                        && r.variant.spacing_mm == spacing_mm
                })
                .cloned()
                .collect()
        };
        let (rz, quarter) = (of(JetGeometry::RoundRz), of(JetGeometry::Quarter3d));
        let Some(first) = rz.first().or(quarter.first()) else {
            continue;
        };
        for (quantity, pick) in QUANTITIES {
            let finished = |list: &[Arc<Record>]| -> Vec<f64> {
                list.iter()
                    .filter(|r| r.error.is_none())
                    .map(|r| pick(r))
                    .collect()
            };
            let rz_values = finished(&rz);
            let (rz_mean, rz_sd) = sample_stats(&rz_values);
            let quarter_3d = finished(&quarter).first().copied().unwrap_or(f64::NAN);
            let difference = quarter_3d - rz_mean;
            let outcome = if !difference.is_finite() || rz_values.len() < rz.len() {
                "not run"
            } else if difference.abs() <= 2.0 * rz_sd {
                "agrees"
            } else {
                "differs"
            };
            rows.push(CrossRow {
                fluid: fluid.name(),
                eos: first.variant.eos.name(),
                spacing_mm,
                quantity,
                rz_mean,
                rz_sd,
                rz_members: rz_values.len(),
                quarter_3d,
                difference,
                ratio: quarter_3d / rz_mean,
                outcome,
            });
        }
    }
    rows
}

impl Case for JetRzVs3d {
    fn name(&self) -> &'static str {
        "jet-rz-vs-3d"
    }

    fn summary(&self) -> &'static str {
        "the round jet in r-z against the 3-D quarter at one spacing (quick 2 mm, full 1 mm), CO2 and water at 330 K: pit depth, width and fractured volume side by side, solver health gated"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let records = self.0.records(&crosscheck_variants(ctx.mode));
        let spacing_mm = JetGeometry::Quarter3d.spacings_mm(ctx.mode)[0];
        write_csv(&ctx.dir.join("runs.csv"), &run_rows(&records))?;
        write_csv(
            &ctx.dir.join("rz_vs_3d.csv"),
            &cross_rows(&records, spacing_mm),
        )?;
        write_profiles(
            ctx.dir,
            "330 K, seed time 550 us: pit profiles, r-z (first member) and 3-D quarter (dashed)",
            &records,
            |v| v.spacing_mm == spacing_mm,
            |r| Series {
                label: format!("{} {}", r.variant.fluid.name(), r.variant.geometry.name()),
                ..profile_series(r, r.variant.geometry == JetGeometry::Quarter3d)
            },
        )?;
        Ok(health(&records, ctx.mode))
    }
}

#[cfg(test)]
mod tests {
    use super::super::synthetic::{record, Shows};
    use super::*;

    #[test]
    fn the_3d_value_agrees_within_twice_the_r_z_spread_and_differs_beyond_it() {
        // r-z volumes 4, 5, 6 mm^3 (mean 5, s 1); the quarter's whole-block volume (four times
        // its own) at 6.9 mm^3 agrees, at 7.1 differs.
        let with_volume = |geometry: JetGeometry, member: u64, volume_mm3: f64| {
            let mut v = at_temperature(geometry, FluidKind::Co2, 330, Mode::Quick)[0];
            v.member = member;
            record(
                v,
                &Shows {
                    volume_m2: volume_mm3 * 1e-9 / geometry.volume_factor(),
                    ..Shows::quiet(1.0)
                },
            )
        };
        for (quarter_mm3, expected) in [(6.9, "agrees"), (7.1, "differs")] {
            let records = vec![
                with_volume(JetGeometry::RoundRz, 0, 4.0),
                with_volume(JetGeometry::RoundRz, 1, 5.0),
                with_volume(JetGeometry::RoundRz, 2, 6.0),
                with_volume(JetGeometry::Quarter3d, 0, quarter_mm3),
            ];
            let rows = cross_rows(&records, records[0].variant.spacing_mm);
            let volume = rows
                .iter()
                .find(|r| r.quantity == "fractured volume [mm^3]")
                .unwrap();
            assert!((volume.rz_mean - 5.0).abs() < 1e-9 && (volume.rz_sd - 1.0).abs() < 1e-9);
            assert!((volume.quarter_3d - quarter_mm3).abs() < 1e-9);
            assert_eq!(volume.outcome, expected, "quarter at {quarter_mm3} mm^3");
        }
    }
}
