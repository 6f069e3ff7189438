//! `jet-temperature-sweep`: CO2 from 320 to 360 K, every EOS choice and spacing, with the
//! speed/accuracy trade of the choices at 340 K.

use super::*;

pub struct JetTemperatureSweep(pub(super) Arc<RunStore>);

impl Case for JetTemperatureSweep {
    fn name(&self) -> &'static str {
        "jet-temperature-sweep"
    }
    fn summary(&self) -> &'static str {
        "CO2 jets at 320-360 K, 60 MPa: fractured volume and length against T for each jet EOS at two resolutions (seed Figs. 4-5)"
    }
    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let records = self.0.records(&sweep_variants(ctx.mode));
        write_csv(&ctx.dir.join("runs.csv"), &run_rows(&records))?;
        let groups: Vec<Vec<&Arc<Record>>> = records
            .chunks(TEMPERATURES_K.len())
            .map(|c| c.iter().collect())
            .collect();
        for (file, title, y_label, pick) in [
            (
                "volume.png",
                "Fractured volume at seed time 550 us against inlet temperature",
                "fractured volume [mm^2 per mm]",
                (|r: &Record| r.fractured_volume_m2() * 1e6) as fn(&Record) -> f64,
            ),
            (
                "length.png",
                "Fractured length at seed time 550 us against inlet temperature",
                "fractured length [mm]",
                |r: &Record| r.last().map_or(f64::NAN, |o| o.fractured_length_m * 1e3),
            ),
        ] {
            LinePlot {
                title,
                x_label: "inlet temperature [K]",
                y_label,
                log_y: false,
                series: groups
                    .iter()
                    .map(|g| Series {
                        label: variant_label(&g[0].variant),
                        points: g
                            .iter()
                            .filter(|r| r.error.is_none())
                            .map(|r| (r.variant.temperature_k as f64, pick(r)))
                            .collect(),
                        dashed: false,
                    })
                    .collect(),
            }
            .write(&ctx.dir.join(file))?;
        }
        speed_accuracy(ctx, &records)?;
        Ok(health(&records, ctx.mode))
    }
}

/// `speed_accuracy.csv` and `.png`: each metric at 340 K against the run's wall time, per EOS
/// choice, one point per resolution.
fn speed_accuracy(ctx: &CaseContext, records: &[Arc<Record>]) -> Result<(), HarnessError> {
    #[derive(Serialize)]
    struct Row {
        eos: &'static str,
        spacing_mm: f64,
        wall_s: f64,
        fractured_volume_m2: f64,
        fractured_length_m: f64,
        pit_depth_m: f64,
    }
    let at_340: Vec<&Arc<Record>> = records
        .iter()
        .filter(|r| r.variant.temperature_k == 340 && r.error.is_none())
        .collect();
    let rows: Vec<Row> = at_340
        .iter()
        .map(|r| Row {
            eos: r.variant.eos.name(),
            spacing_mm: r.variant.spacing_mm,
            wall_s: r.wall_s,
            fractured_volume_m2: r.fractured_volume_m2(),
            fractured_length_m: r.last().map_or(f64::NAN, |o| o.fractured_length_m),
            pit_depth_m: r.last().map_or(f64::NAN, |o| o.pit.depth_max_m),
        })
        .collect();
    write_csv(&ctx.dir.join("speed_accuracy.csv"), &rows)?;
    LinePlot {
        title: "CO2 at 340 K: fractured volume against wall time (one point per resolution)",
        x_label: "wall time of the run [s]",
        y_label: "fractured volume [mm^2 per mm]",
        log_y: false,
        series: eos_choices(FluidKind::Co2)
            .iter()
            .map(|eos| Series {
                label: eos.name().into(),
                points: rows
                    .iter()
                    .filter(|r| r.eos == eos.name())
                    .map(|r| (r.wall_s, r.fractured_volume_m2 * 1e6))
                    .collect(),
                dashed: false,
            })
            .collect(),
    }
    .write(&ctx.dir.join("speed_accuracy.png"))?;
    Ok(())
}
