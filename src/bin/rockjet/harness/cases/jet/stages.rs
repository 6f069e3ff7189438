//! `jet-damage-stages`: the failed count of CO2 at 340 K against seed time, with its
//! three-stage fit; in full mode an animation of the first member's damage per EOS and spacing
//! (`damage_<eos>_<dx>mm_m0.gif`).

use super::*;
use crate::io::plot::{damage_map, write_animation, FieldPlot};

pub struct JetDamageStages(pub(super) Arc<RunStore>);

impl Case for JetDamageStages {
    fn name(&self) -> &'static str {
        "jet-damage-stages"
    }
    fn summary(&self) -> &'static str {
        "CO2 jet at 340 K, 60 MPa: failed count against time with the three-stage fit, pit depth and width, probe stresses (seed Figs. 6-9)"
    }
    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let records = self.0.records(&at_temperature(
            JetGeometry::RoundRz,
            FluidKind::Co2,
            340,
            ctx.mode,
        ));
        #[derive(Serialize)]
        struct Row {
            member: u64,
            eos: &'static str,
            spacing_mm: f64,
            seed_time_us: f64,
            failed_count: usize,
            pit_depth_m: f64,
            pit_width_m: f64,
            probe_a_pa: f64,
            probe_b_pa: f64,
            probe_c_pa: f64,
        }
        let mut rows = Vec::new();
        let mut fits = Vec::new();
        for r in records.iter().filter(|r| r.error.is_none()) {
            let probe =
                |o: &Observation, k: usize| o.probe_stress_pa.get(k).copied().unwrap_or(f64::NAN);
            for o in &r.series {
                rows.push(Row {
                    member: r.variant.member,
                    eos: r.variant.eos.name(),
                    spacing_mm: r.variant.spacing_mm,
                    seed_time_us: r.seed_time_us(o),
                    failed_count: o.failed_count,
                    pit_depth_m: o.pit_columns.depth_max_m,
                    pit_width_m: o.pit_columns.width_surface_m,
                    probe_a_pa: probe(o, 0),
                    probe_b_pa: probe(o, 1),
                    probe_c_pa: probe(o, 2),
                });
            }
            fits.push(stage_fit_row(r));
        }
        write_csv(&ctx.dir.join("stages.csv"), &rows)?;
        write_csv(&ctx.dir.join("stage_fits.csv"), &fits)?;
        let plot = |file: &str, title: &str, y_label: &str, pick: &dyn Fn(&Observation) -> f64| {
            LinePlot {
                title,
                x_label: "seed time [us]",
                y_label,
                log_y: false,
                series: records
                    .iter()
                    .filter(|r| r.error.is_none())
                    .map(|r| Series {
                        label: format!(
                            "{}, member {}",
                            variant_label(&r.variant),
                            r.variant.member
                        ),
                        points: r
                            .series
                            .iter()
                            .map(|o| (r.seed_time_us(o), pick(o)))
                            .collect(),
                        dashed: false,
                    })
                    .collect(),
            }
            .write(&ctx.dir.join(file))
        };
        plot(
            "failed_count.png",
            "Round jet (r-z): failed rock particles against seed time, CO2 340 K",
            "failed particles [count]",
            &|o| o.failed_count as f64,
        )?;
        plot(
            "pit_depth.png",
            "Round jet (r-z): pit depth against seed time, CO2 340 K (seed: 13.6 mm at 240 us)",
            "pit depth [mm]",
            &|o| o.pit_columns.depth_max_m * 1e3,
        )?;
        plot(
            "pit_width.png",
            "Round jet (r-z): pit width at the surface against seed time, CO2 340 K (seed: 6 mm at 240 us)",
            "pit width [mm]",
            &|o| o.pit_columns.width_surface_m * 1e3,
        )?;
        for (k, name) in ["A", "B", "C"].iter().enumerate() {
            plot(
                &format!("probe_{name}.png"),
                &format!("Effective stress at probe {name} against seed time, CO2 340 K"),
                "effective stress [MPa]",
                &|o| o.probe_stress_pa.get(k).copied().unwrap_or(f64::NAN) * 1e-6,
            )?;
        }
        // Full mode: the damage's growth, one frame per observation (10 us), per run of the
        // first member.
        if ctx.mode == Mode::Full {
            for r in records
                .iter()
                .filter(|r| !r.frames.is_empty() && r.variant.member == 0)
            {
                let frames: Vec<FieldPlot> = r
                    .frames
                    .iter()
                    .zip(&r.series)
                    .map(|(slice, o)| damage_map(slice, o.time_s))
                    .collect();
                let name = format!(
                    "damage_{}_{}mm_m{}.gif",
                    r.variant.eos.name(),
                    spacing_text(r.variant.spacing_mm),
                    r.variant.member
                );
                write_animation(&ctx.dir.join(name), &frames, 200)?;
            }
        }
        Ok(health(&records, ctx.mode))
    }
}
