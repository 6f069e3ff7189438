//! `jet-scco2-vs-water`: CO2 against water at 330 K, choice by choice and spacing by spacing.

use super::*;

pub struct JetScco2VsWater(pub(super) Arc<RunStore>);

impl Case for JetScco2VsWater {
    fn name(&self) -> &'static str {
        "jet-scco2-vs-water"
    }
    fn summary(&self) -> &'static str {
        "CO2 and water jets at 330 K, 60 MPa: pit profiles side by side, W-index of each, volume ratio (seed Fig. 2)"
    }
    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let mut variants = Vec::new();
        for geometry in [JetGeometry::RoundRz, JetGeometry::PlanarSlab] {
            for fluid in [FluidKind::Co2, FluidKind::Water] {
                variants.extend(at_temperature(geometry, fluid, 330, ctx.mode));
            }
        }
        let records = self.0.records(&variants);
        write_csv(&ctx.dir.join("runs.csv"), &run_rows(&records))?;
        #[derive(Serialize)]
        struct ProfileRow {
            geometry: &'static str,
            member: u64,
            fluid: &'static str,
            eos: &'static str,
            spacing_mm: f64,
            r_m: f64,
            depth_m: f64,
            /// A stack of the column failed down to the boundary zone: the depth is a lower bound.
            capped: bool,
        }
        let rows: Vec<ProfileRow> = records
            .iter()
            .flat_map(|r| {
                r.profile.iter().map(|c| ProfileRow {
                    geometry: r.variant.geometry.name(),
                    member: r.variant.member,
                    fluid: r.variant.fluid.name(),
                    eos: r.variant.eos.name(),
                    spacing_mm: r.variant.spacing_mm,
                    r_m: c.r_m,
                    depth_m: c.depth_m,
                    capped: c.capped,
                })
            })
            .collect();
        write_csv(&ctx.dir.join("profiles.csv"), &rows)?;
        let round = JetGeometry::RoundRz;
        let finest = round
            .spacings_mm(ctx.mode)
            .last()
            .copied()
            .unwrap_or(f64::NAN);
        write_profiles(
            ctx.dir,
            "Round jet (r-z): pit profiles at seed time 550 us, 330 K (finest resolution, first member; mirrored)",
            &records,
            |v| v.geometry == round && v.spacing_mm == finest,
            |r| profile_series(r, r.variant.fluid == FluidKind::Water),
        )?;
        Ok(health(&records, ctx.mode))
    }
}
