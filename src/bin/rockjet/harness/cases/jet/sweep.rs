//! `jet-temperature-sweep`: CO2 from 320 to 360 K, every EOS choice and spacing, with the
//! speed/accuracy trade of the choices at 340 K.

use super::*;

pub struct JetTemperatureSweep(pub(super) Arc<RunStore>);

impl Case for JetTemperatureSweep {
    fn name(&self) -> &'static str {
        "jet-temperature-sweep"
    }
    fn summary(&self) -> &'static str {
        "CO2 jets at 320-360 K, 60 MPa: fractured volume and length against T for each jet EOS, round jet at three resolutions with ensembles, planar slab beside it (seed Figs. 4-5)"
    }
    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let round = self
            .0
            .records(&sweep_variants(JetGeometry::RoundRz, ctx.mode));
        let planar = self
            .0
            .records(&sweep_variants(JetGeometry::PlanarSlab, ctx.mode));
        let all: Vec<Arc<Record>> = round.iter().chain(&planar).cloned().collect();
        write_csv(&ctx.dir.join("runs.csv"), &run_rows(&all))?;
        // One series per (EOS, spacing) of the round jet: the ensemble means over temperature.
        let ensembles = Ensemble::group(&round);
        let mut series_of: Vec<(Variant, Vec<&Ensemble>)> = Vec::new();
        for e in &ensembles {
            let same = |v: &Variant| v.eos == e.variant.eos && v.spacing_mm == e.variant.spacing_mm;
            match series_of.iter_mut().find(|(v, _)| same(v)) {
                Some((_, list)) => list.push(e),
                None => series_of.push((e.variant, vec![e])),
            }
        }
        for (file, title, y_label, pick) in [
            (
                "volume.png",
                "Round jet (r-z): fractured volume at seed time 550 us against inlet temperature (ensemble means)",
                "fractured volume [mm^3]",
                (|r: &Record| r.claims_volume() * 1e9) as fn(&Record) -> f64,
            ),
            (
                "length.png",
                "Round jet (r-z): fractured length at seed time 550 us against inlet temperature (ensemble means)",
                "fractured length [mm]",
                |r: &Record| {
                    r.last()
                        .map_or(f64::NAN, |o| o.connected_fracture.length_m * 1e3)
                },
            ),
        ] {
            LinePlot {
                title,
                x_label: "inlet temperature [K]",
                y_label,
                log_y: false,
                series: series_of
                    .iter()
                    .map(|(v, list)| Series {
                        label: variant_label(v),
                        points: list
                            .iter()
                            .filter(|e| e.finished())
                            .map(|e| (e.variant.temperature_k as f64, e.stats(pick).0))
                            .collect(),
                        dashed: false,
                    })
                    .collect(),
            }
            .write(&ctx.dir.join(file))?;
        }
        speed_accuracy(ctx, &round)?;
        Ok(health(&all, ctx.mode))
    }
}

/// `speed_accuracy.csv` and `.png`: each metric of the round jet at 340 K (ensemble means)
/// against the run's wall time, per EOS choice, one point per resolution.
fn speed_accuracy(ctx: &CaseContext, records: &[Arc<Record>]) -> Result<(), HarnessError> {
    #[derive(Serialize)]
    struct Row {
        eos: &'static str,
        spacing_mm: f64,
        wall_s: f64,
        fractured_volume_m3: f64,
        fractured_length_m: f64,
        pit_depth_m: f64,
    }
    let rows: Vec<Row> = Ensemble::group(records)
        .iter()
        .filter(|e| e.variant.temperature_k == 340 && e.finished())
        .map(|e| Row {
            eos: e.variant.eos.name(),
            spacing_mm: e.variant.spacing_mm,
            wall_s: e.stats(|r| r.wall_s).0,
            fractured_volume_m3: e.stats(Record::claims_volume).0,
            fractured_length_m: e
                .stats(|r| r.last().map_or(f64::NAN, |o| o.connected_fracture.length_m))
                .0,
            pit_depth_m: e
                .stats(|r| r.last().map_or(f64::NAN, |o| o.pit_columns.depth_max_m))
                .0,
        })
        .collect();
    write_csv(&ctx.dir.join("speed_accuracy.csv"), &rows)?;
    LinePlot {
        title: "Round jet, CO2 at 340 K: fractured volume against wall time (one point per resolution)",
        x_label: "wall time of the run [s]",
        y_label: "fractured volume [mm^3]",
        log_y: false,
        series: eos_choices(FluidKind::Co2)
            .iter()
            .map(|eos| Series {
                label: eos.name().into(),
                points: rows
                    .iter()
                    .filter(|r| r.eos == eos.name())
                    .map(|r| (r.wall_s, r.fractured_volume_m3 * 1e9))
                    .collect(),
                dashed: false,
            })
            .collect(),
    }
    .write(&ctx.dir.join("speed_accuracy.png"))?;
    Ok(())
}
