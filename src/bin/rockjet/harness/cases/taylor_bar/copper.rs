//! Case `taylor-bar`: the Simo (1992) copper bar at several resolutions (see `super`).

use super::*;
use crate::io::plot::{LinePlot, Series};
use crate::io::write_csv;

const COPPER_RADIUS_M: f64 = 3.2e-3;
const COPPER_LENGTH_M: f64 = 32.4e-3;
const COPPER_SPEED_M_S: f64 = 227.0;
const COPPER_END_TIME_S: f64 = 80e-6;
/// Simo (1992), docs/references.md.
const REFERENCE_FOOT_RADIUS_M: f64 = 7.12e-3;
/// The published range of final lengths, docs/references.md.
const REFERENCE_LENGTH_RANGE_M: (f64, f64) = (21.42e-3, 21.48e-3);
/// Layers along the 3-D quarter rod: dx = 32.4 mm / layers = 0.79, 0.53, 0.40, 0.32 and 0.27 mm
/// (R0 / dx = 4.0, 6.0, 7.9, 9.9, 12.0). Quick runs the coarsest only.
const COPPER_LAYERS_FULL: [usize; 5] = [41, 61, 81, 101, 122];
/// Cells across the radius of the r-z rod, R0 / dx: dx = 0.4, 0.2, 0.1 and 0.05 mm. Quick runs
/// the first two; the gates judge the finest of each mode.
const COPPER_RZ_CELLS_FULL: [usize; 4] = [8, 16, 32, 64];
const COPPER_RZ_CELLS_QUICK: [usize; 2] = [8, 16];

/// Distance of a rod particle from its axis [m].
fn radial_m<const D: usize>(x: &SVector<f64, D>) -> f64 {
    if D == 3 {
        x[0].hypot(x[1])
    } else {
        x[0].abs()
    }
}

/// Largest radial distance of the particles below z = dx, plus dx / 2 [m].
pub fn foot_radius_m<const D: usize>(positions_m: &[SVector<f64, D>], spacing_m: f64) -> f64 {
    positions_m
        .iter()
        .filter(|x| x[D - 1] < spacing_m)
        .map(radial_m)
        .fold(0.0, f64::max)
        + 0.5 * spacing_m
}

/// Azimuthal sectors of the sector-mean foot radius: 10 degrees each over the quarter.
const FOOT_SECTORS: usize = 9;

/// Diagnostic (reported, not gated): the mean over 10-degree sectors of the bottom layer of the
/// largest radial distance in each sector, plus dx / 2 [m]. The cubic lattice imprints itself on
/// the foot's outline, so the largest radius overall is one lobe of it; the sector mean is the
/// outline's azimuthal average. Empty sectors are left out. An r-z rod has a round outline: its
/// sector mean is its foot radius.
pub fn foot_radius_sector_mean_m<const D: usize>(
    positions_m: &[SVector<f64, D>],
    spacing_m: f64,
) -> f64 {
    if D != 3 {
        return foot_radius_m(positions_m, spacing_m);
    }
    let mut largest = [f64::NAN; FOOT_SECTORS];
    for x in positions_m.iter().filter(|x| x[D - 1] < spacing_m) {
        let angle = x[1].atan2(x[0]).clamp(0.0, std::f64::consts::FRAC_PI_2);
        let sector = ((angle / std::f64::consts::FRAC_PI_2 * FOOT_SECTORS as f64) as usize)
            .min(FOOT_SECTORS - 1);
        largest[sector] = largest[sector].max(x[0].hypot(x[1]));
    }
    let filled: Vec<f64> = largest.iter().copied().filter(|r| !r.is_nan()).collect();
    filled.iter().sum::<f64>() / filled.len() as f64 + 0.5 * spacing_m
}

/// Largest z plus dx / 2 [m].
pub fn length_m<const D: usize>(positions_m: &[SVector<f64, D>], spacing_m: f64) -> f64 {
    positions_m.iter().map(|x| x[D - 1]).fold(0.0, f64::max) + 0.5 * spacing_m
}

/// Relative distance from `value` to the nearest end of [lo, hi]; 0 inside.
pub fn range_error(value: f64, (lo, hi): (f64, f64)) -> f64 {
    if value < lo {
        (lo - value) / lo
    } else if value > hi {
        (value - hi) / hi
    } else {
        0.0
    }
}

#[derive(Serialize)]
struct ConvergenceRow {
    /// `3-D quarter` or `r-z`.
    geometry: &'static str,
    /// R0 / dx.
    r0_over_dx: f64,
    dx_mm: f64,
    particles: usize,
    /// Lattice volume over the cylinder's (the quarter's in 3-D), minus one (the Gauss-circle
    /// count of the 3-D cross-section; 0 for the r-z rings; the rod's mass errs by as much).
    volume_error: f64,
    steps: u64,
    wall_s: f64,
    foot_radius_mm: f64,
    /// Diagnostic: [`foot_radius_sector_mean_m`] in 3-D (the r-z rod's outline is round: its
    /// foot radius).
    foot_radius_sector_mean_mm: f64,
    length_mm: f64,
    foot_radius_error: f64,
    length_error: f64,
    energy_error_max: f64,
    /// Plastic work over the initial kinetic energy.
    plastic_work_fraction: f64,
    /// (Internal energy - plastic work) over the initial kinetic energy: the elastic energy
    /// left in the rod and the artificial viscosity's heat.
    other_internal_fraction: f64,
}

#[derive(Serialize)]
struct EnergyRow {
    time_us: f64,
    kinetic_j: f64,
    internal_j: f64,
    plastic_work_j: f64,
    foot_radius_mm: f64,
    length_mm: f64,
}

#[derive(Serialize)]
struct ShapeRow {
    x_mm: f64,
    y_mm: f64,
    z_mm: f64,
    plastic_strain: f64,
}

struct CopperRun {
    row: ConvergenceRow,
    energy: Vec<EnergyRow>,
    shape: Vec<ShapeRow>,
}

/// Plastic work of linear hardening, sum (m / rho0) (sigma_y0 eps_p + H eps_p^2 / 2) [J].
fn plastic_work_j<const D: usize>(sim: &Simulation<D>, params: &BilinearParameters) -> f64 {
    (0..sim.particles.len())
        .map(|i| {
            let eps = sim.plastic_strain(i);
            sim.particles.mass_kg[i] / params.density_kg_m3
                * (params.yield_stress_pa * eps + 0.5 * params.hardening_modulus_pa * eps * eps)
        })
        .sum()
}

/// Energy samples per copper run: the CSV need not hold every step.
const ENERGY_SAMPLES: f64 = 200.0;

fn run_copper<const D: usize>(rod: Rod<D>) -> Result<CopperRun, HarnessError> {
    let params = BilinearParameters::default();
    let copper = BilinearJ2::new(params).expect("docs/references.md's copper is valid");
    let dx = rod.spacing_m;
    let started = Instant::now();
    let mut sim = rod_simulation(&rod, copper, COPPER_SPEED_M_S, "copper Taylor bar")?;
    let energy_start = sim.energy_budget_j();
    let kinetic_start = sim.particles.kinetic_energy_j();
    let mut energy_error_max: f64 = 0.0;
    let mut energy = Vec::new();
    let sample_every = COPPER_END_TIME_S / ENERGY_SAMPLES;
    let mut next_sample = 0.0;
    sim.run_until(COPPER_END_TIME_S, |sim| {
        let error = (sim.energy_budget_j() - energy_start).abs() / energy_start;
        energy_error_max = energy_error_max.max(error);
        if sim.time_s() >= next_sample {
            next_sample += sample_every;
            energy.push(EnergyRow {
                time_us: sim.time_s() * 1e6,
                kinetic_j: sim.particles.kinetic_energy_j(),
                internal_j: sim.particles.internal_energy_j(),
                plastic_work_j: plastic_work_j(sim, &params),
                foot_radius_mm: foot_radius_m(&sim.particles.position_m, dx) * 1e3,
                length_mm: length_m(&sim.particles.position_m, dx) * 1e3,
            });
        }
    })
    .map_err(failed("copper Taylor bar"))?;
    let wall_s = started.elapsed().as_secs_f64();
    let foot = foot_radius_m(&sim.particles.position_m, dx);
    let length = length_m(&sim.particles.position_m, dx);
    let plastic_work = plastic_work_j(&sim, &params);
    let shape = (0..sim.particles.len())
        .map(|i| {
            let x = sim.particles.position_m[i] * 1e3;
            ShapeRow {
                x_mm: x[0],
                y_mm: if D == 3 { x[1] } else { 0.0 },
                z_mm: x[D - 1],
                plastic_strain: sim.plastic_strain(i),
            }
        })
        .collect();
    Ok(CopperRun {
        row: ConvergenceRow {
            geometry: match rod.geometry {
                Geometry::Planar => "3-D quarter",
                Geometry::Axisymmetric => "r-z",
            },
            r0_over_dx: COPPER_RADIUS_M / dx,
            dx_mm: dx * 1e3,
            particles: sim.particles.len(),
            volume_error: rod.cross_section_m2
                / (match rod.geometry {
                    Geometry::Planar => std::f64::consts::FRAC_PI_4,
                    Geometry::Axisymmetric => std::f64::consts::PI,
                } * COPPER_RADIUS_M.powi(2))
                - 1.0,
            steps: sim.steps(),
            wall_s,
            foot_radius_mm: foot * 1e3,
            foot_radius_sector_mean_mm: foot_radius_sector_mean_m(&sim.particles.position_m, dx)
                * 1e3,
            length_mm: length * 1e3,
            foot_radius_error: (foot / REFERENCE_FOOT_RADIUS_M - 1.0).abs(),
            length_error: range_error(length, REFERENCE_LENGTH_RANGE_M),
            energy_error_max,
            plastic_work_fraction: plastic_work / kinetic_start,
            other_internal_fraction: (sim.particles.internal_energy_j() - plastic_work)
                / kinetic_start,
        },
        energy,
        shape,
    })
}

/// Case `taylor-bar`.
pub struct TaylorBar;

impl Case for TaylorBar {
    fn name(&self) -> &'static str {
        "taylor-bar"
    }

    fn summary(&self) -> &'static str {
        "Copper Taylor bar (Simo 1992) in r-z and as a 3-D quarter: foot radius, length, energy, and their convergence with resolution"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let full = ctx.mode == Mode::Full;
        let (layers_3d, cells_rz): (&[usize], &[usize]) = if full {
            (&COPPER_LAYERS_FULL, &COPPER_RZ_CELLS_FULL)
        } else {
            (&COPPER_LAYERS_FULL[..1], &COPPER_RZ_CELLS_QUICK)
        };
        let mut quarter = Vec::new();
        for &layers in layers_3d {
            quarter.push(run_copper(quarter_rod(
                COPPER_RADIUS_M,
                COPPER_LENGTH_M,
                layers,
            ))?);
        }
        let mut rz = Vec::new();
        for &cells in cells_rz {
            rz.push(run_copper(rz_rod(COPPER_RADIUS_M, COPPER_LENGTH_M, cells))?);
        }
        let rows: Vec<&ConvergenceRow> = quarter.iter().chain(&rz).map(|r| &r.row).collect();
        write_csv(&ctx.dir.join("convergence.csv"), &rows)?;
        let finest_3d = quarter.last().expect("at least one 3-D resolution");
        let finest = rz.last().expect("at least one r-z resolution");
        write_csv(&ctx.dir.join("energy_copper.csv"), &finest.energy)?;
        write_csv(&ctx.dir.join("shape_copper.csv"), &finest.shape)?;
        write_csv(&ctx.dir.join("shape_copper_3d.csv"), &finest_3d.shape)?;
        let series = |runs: &[CopperRun],
                      label: &str,
                      x: fn(&ConvergenceRow) -> f64,
                      y: fn(&ConvergenceRow) -> f64| Series {
            label: label.into(),
            points: runs.iter().map(|r| (x(&r.row), y(&r.row))).collect(),
            dashed: false,
        };
        let wall = |r: &ConvergenceRow| r.wall_s;
        LinePlot {
            title: "Copper Taylor bar: error against wall time (one point per resolution)",
            x_label: "wall time [s]",
            y_label: "relative error [-]",
            log_y: true,
            series: vec![
                series(&rz, "foot radius, r-z", wall, |r| r.foot_radius_error),
                series(&quarter, "foot radius, 3-D quarter", wall, |r| {
                    r.foot_radius_error
                }),
                series(&rz, "length (to 21.42-21.48 mm), r-z", wall, |r| {
                    r.length_error
                }),
                series(&quarter, "length, 3-D quarter", wall, |r| r.length_error),
                series(
                    &quarter,
                    "sector-mean foot radius, 3-D (not gated)",
                    wall,
                    |r| {
                        (r.foot_radius_sector_mean_mm / (REFERENCE_FOOT_RADIUS_M * 1e3) - 1.0).abs()
                    },
                ),
            ],
        }
        .write(&ctx.dir.join("radius_error_vs_wall_time.png"))?;
        let resolution = |r: &ConvergenceRow| r.r0_over_dx;
        let most = rows.iter().map(|r| r.r0_over_dx).fold(0.0, f64::max);
        LinePlot {
            title: "Copper Taylor bar: final foot radius against resolution",
            x_label: "R0 / dx [-]",
            y_label: "foot radius [mm]",
            log_y: false,
            series: vec![
                series(&rz, "r-z", resolution, |r| r.foot_radius_mm),
                series(&quarter, "3-D quarter", resolution, |r| r.foot_radius_mm),
                Series {
                    label: "Simo (1992): 7.12 mm".into(),
                    points: vec![(0.0, 7.12), (most, 7.12)],
                    dashed: true,
                },
            ],
        }
        .write(&ctx.dir.join("foot_radius_vs_resolution.png"))?;
        let energy_series = |label: &str, pick: fn(&EnergyRow) -> f64| Series {
            label: label.into(),
            points: finest.energy.iter().map(|r| (r.time_us, pick(r))).collect(),
            dashed: false,
        };
        LinePlot {
            title: "Copper Taylor bar, finest r-z resolution: energies",
            x_label: "t [us]",
            y_label: "energy [J] (whole rod)",
            log_y: false,
            series: vec![
                energy_series("kinetic", |r| r.kinetic_j),
                energy_series("internal", |r| r.internal_j),
                energy_series("kinetic + internal", |r| r.kinetic_j + r.internal_j),
                energy_series("plastic work", |r| r.plastic_work_j),
            ],
        }
        .write(&ctx.dir.join("energy_copper.png"))?;
        let copper_energy = rows.iter().map(|r| r.energy_error_max).fold(0.0, f64::max);
        Ok(vec![
            Metric::new("foot_radius_error", finest.row.foot_radius_error),
            Metric::new("length_error", finest.row.length_error),
            Metric::new("foot_radius_error_3d", finest_3d.row.foot_radius_error),
            Metric::new("length_error_3d", finest_3d.row.length_error),
            Metric::new("copper_energy_error", copper_energy),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lattice_fills_only_the_quarter_cylinder_with_its_volume() {
        let (radius, length) = (COPPER_RADIUS_M, COPPER_LENGTH_M);
        let exact = std::f64::consts::FRAC_PI_4 * radius * radius * length;
        for layers in [41, 81, 162] {
            let rod = quarter_rod(radius, length, layers);
            let dx = rod.spacing_m;
            assert!(rod.positions_m.iter().all(|x| x[0] > 0.0
                && x[1] > 0.0
                && x[0].hypot(x[1]) < radius
                && x[2] > 0.0
                && x[2] < length));
            // Every lattice point of the first quadrant that is inside is taken: the count
            // per layer is the Gauss-circle count, checked here by brute force.
            let n = (2.0 * radius / dx) as i64;
            let brute = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .filter(|&(i, j)| {
                    let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                    x * x + y * y < radius * radius
                })
                .count();
            assert_eq!(rod.positions_m.len(), brute * layers);
            let volume = rod.positions_m.len() as f64 * dx.powi(3);
            assert!((rod.cross_section_m2 * length - volume).abs() < 1e-12 * volume);
            // A cell counted in error lies within dx / sqrt(2) of the arc: the band of that
            // half-width along the quarter arc bounds the area error.
            let band = std::f64::consts::FRAC_PI_2 * radius * 2.0 * dx / 2f64.sqrt() * length;
            assert!((volume - exact).abs() < band, "layers {layers}");
        }
    }

    #[test]
    fn the_foot_radius_takes_the_bottom_layer_plus_half_a_spacing() {
        let dx = 0.5e-3;
        let positions = vec![
            SVector::from([1e-3, 0.0, 0.25e-3]),
            SVector::from([1.2e-3, 1.6e-3, 0.49e-3]),
            // Above z = dx: not in the bottom layer, however far out.
            SVector::from([9e-3, 0.0, 0.51e-3]),
            SVector::from([0.0, 0.0, 7.75e-3]),
        ];
        assert!((foot_radius_m(&positions, dx) - (2e-3 + 0.25e-3)).abs() < 1e-15);
        assert!((length_m(&positions, dx) - 8e-3).abs() < 1e-15);
        // On the undeformed lattice the rules give the rod's length exactly.
        let rod = quarter_rod(COPPER_RADIUS_M, COPPER_LENGTH_M, 81);
        assert!((length_m(&rod.positions_m, rod.spacing_m) - COPPER_LENGTH_M).abs() < 1e-12);
        let foot = foot_radius_m(&rod.positions_m, rod.spacing_m);
        assert!((foot - COPPER_RADIUS_M).abs() < rod.spacing_m);
    }

    #[test]
    fn the_sector_mean_averages_the_outline_over_ten_degree_sectors() {
        let dx = 0.5e-3;
        // One point per sector at 5 mm, one lobe at 8 mm in the first sector.
        let mut positions: Vec<SVector<f64, 3>> = (0..FOOT_SECTORS)
            .map(|k| {
                let a = (k as f64 + 0.5) * std::f64::consts::FRAC_PI_2 / FOOT_SECTORS as f64;
                SVector::from([5e-3 * a.cos(), 5e-3 * a.sin(), 0.25e-3])
            })
            .collect();
        positions.push(SVector::from([8e-3, 0.1e-3, 0.25e-3]));
        let expected = (8e-3f64.hypot(0.1e-3) + 8.0 * 5e-3) / 9.0 + 0.25e-3;
        assert!((foot_radius_sector_mean_m(&positions, dx) - expected).abs() < 1e-15);
        assert!((foot_radius_m(&positions, dx) - (8e-3f64.hypot(0.1e-3) + 0.25e-3)).abs() < 1e-15);
    }

    #[test]
    fn the_range_error_is_zero_inside_and_relative_to_the_nearer_end() {
        assert_eq!(range_error(21.45e-3, REFERENCE_LENGTH_RANGE_M), 0.0);
        assert!((range_error(22.48e-3, (21.42e-3, 21.48e-3)) - 1.0 / 21.48).abs() < 1e-12);
        assert!((range_error(20.42e-3, (21.42e-3, 21.48e-3)) - 1.0 / 21.42).abs() < 1e-12);
    }
}
