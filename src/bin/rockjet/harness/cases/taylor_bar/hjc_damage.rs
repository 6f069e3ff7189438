//! Case `hjc-rod-damage`: HJC rods at 30 and 60 m/s, their damage profiles and damaged length
//! (see `super`).

use super::*;
use crate::io::plot::{LinePlot, Series};
use crate::io::write_csv;

const HJC_DAMAGE_SPEEDS_M_S: [f64; 2] = [30.0, 60.0];
/// Layers along the damaged HJC rods: dx = 0.5 mm quick, 0.33 mm full.
const HJC_DAMAGE_LAYERS_QUICK: usize = 40;
const HJC_DAMAGE_LAYERS_FULL: usize = 60;
/// The damage runs last this many multiples of the bar's 2 L / c0: long enough for damage to
/// stop growing after the first transit.
const HJC_DAMAGE_DURATION: f64 = 2.0;
/// A z-bin counts as damaged at this mean damage.
const DAMAGED_THRESHOLD: f64 = 0.5;

#[derive(Serialize)]
struct DamageProfileRow {
    speed_m_s: f64,
    z_mm: f64,
    mean_damage: f64,
}

#[derive(Serialize)]
struct DamageMapRow {
    speed_m_s: f64,
    x_mm: f64,
    z_mm: f64,
    damage: f64,
}

#[derive(Serialize)]
struct DamagedLengthRow {
    speed_m_s: f64,
    damaged_length_mm: f64,
    damage_equivalent_length_mm: f64,
    max_damage: f64,
    mean_damage: f64,
    energy_error_max: f64,
    particles_below_wall: usize,
}

/// Mean damage per z-bin of width dx from the wall: (bin centre, mean) for non-empty bins.
pub fn damage_profile(positions_m: &[SVector<f64, 3>], damage: &[f64], dx: f64) -> Vec<(f64, f64)> {
    let top = positions_m.iter().map(|x| x[2]).fold(0.0, f64::max);
    let bins = (top / dx).floor() as usize + 1;
    let mut sum = vec![(0.0, 0usize); bins];
    for (x, d) in positions_m.iter().zip(damage) {
        let b = ((x[2] / dx).floor().max(0.0) as usize).min(bins - 1);
        sum[b].0 += d;
        sum[b].1 += 1;
    }
    sum.iter()
        .enumerate()
        .filter(|(_, s)| s.1 > 0)
        .map(|(b, s)| ((b as f64 + 0.5) * dx, s.0 / s.1 as f64))
        .collect()
}

/// Length from the wall over which the mean damage of `profile` (bin centres dx apart, from the
/// wall up) stays at or above 1/2: the upper edge of the last bin of that unbroken run; 0 if the
/// first bin is below it.
pub fn damaged_length_m(profile: &[(f64, f64)], dx: f64) -> f64 {
    profile
        .iter()
        .take_while(|(_, d)| *d >= DAMAGED_THRESHOLD)
        .last()
        .map_or(0.0, |(z, _)| z + 0.5 * dx)
}

/// The integral of the mean damage along z, sum of mean damage times dx [m]: the length a fully
/// damaged rod section of the same total damage would have.
pub fn damage_equivalent_length_m(profile: &[(f64, f64)], dx: f64) -> f64 {
    profile.iter().map(|(_, d)| d * dx).sum()
}

struct DamageRun {
    profile: Vec<(f64, f64)>,
    map: Vec<DamageMapRow>,
    summary: DamagedLengthRow,
}

fn run_hjc_damage(layers: usize, speed_m_s: f64) -> Result<DamageRun, HarnessError> {
    let material = hjc();
    let c0 = hjc_bar_speed_m_s(&material);
    let rod = quarter_rod(HJC_RADIUS_M, HJC_LENGTH_M, layers);
    let what = format!("HJC rod at {speed_m_s} m/s");
    let mut sim = rod_simulation(&rod, material, speed_m_s, &what)?;
    let energy_start = sim.energy_budget_j();
    let mut energy_error_max: f64 = 0.0;
    sim.run_until(HJC_DAMAGE_DURATION * 2.0 * HJC_LENGTH_M / c0, |sim| {
        let error = (sim.energy_budget_j() - energy_start).abs() / energy_start;
        energy_error_max = energy_error_max.max(error);
    })
    .map_err(failed(&what))?;
    let n = sim.particles.len();
    let damage: Vec<f64> = (0..n).map(|i| sim.damage(i)).collect();
    let positions = &sim.particles.position_m;
    let profile = damage_profile(positions, &damage, rod.spacing_m);
    let map = positions
        .iter()
        .zip(&damage)
        .map(|(x, &d)| DamageMapRow {
            speed_m_s,
            x_mm: x[0] * 1e3,
            z_mm: x[2] * 1e3,
            damage: d,
        })
        .collect();
    let summary = DamagedLengthRow {
        speed_m_s,
        damaged_length_mm: damaged_length_m(&profile, rod.spacing_m) * 1e3,
        damage_equivalent_length_mm: damage_equivalent_length_m(&profile, rod.spacing_m) * 1e3,
        max_damage: damage.iter().copied().fold(0.0, f64::max),
        mean_damage: damage.iter().sum::<f64>() / n as f64,
        energy_error_max,
        particles_below_wall: positions.iter().filter(|x| x[2] < 0.0).count(),
    };
    Ok(DamageRun {
        profile,
        map,
        summary,
    })
}

/// Case `hjc-rod-damage`.
pub struct HjcRodDamage;

impl Case for HjcRodDamage {
    fn name(&self) -> &'static str {
        "hjc-rod-damage"
    }

    fn summary(&self) -> &'static str {
        "HJC rods at 30 and 60 m/s on a rigid wall in 3-D: damage profile and damaged length (reported), energy and wall penetration gated"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let damage_layers = if ctx.mode == Mode::Full {
            HJC_DAMAGE_LAYERS_FULL
        } else {
            HJC_DAMAGE_LAYERS_QUICK
        };
        let mut profiles = Vec::new();
        let mut maps = Vec::new();
        let mut summaries = Vec::new();
        for &speed in &HJC_DAMAGE_SPEEDS_M_S {
            let run = run_hjc_damage(damage_layers, speed)?;
            profiles.extend(run.profile.iter().map(|&(z, d)| DamageProfileRow {
                speed_m_s: speed,
                z_mm: z * 1e3,
                mean_damage: d,
            }));
            maps.extend(run.map);
            summaries.push(run.summary);
        }
        write_csv(&ctx.dir.join("damage_profile.csv"), &profiles)?;
        write_csv(&ctx.dir.join("damage_map.csv"), &maps)?;
        write_csv(&ctx.dir.join("damaged_length.csv"), &summaries)?;
        LinePlot {
            title: "HJC rods: mean damage along the rod (wall at z = 0)",
            x_label: "z [mm]",
            y_label: "mean damage [-]",
            log_y: false,
            series: HJC_DAMAGE_SPEEDS_M_S
                .iter()
                .map(|&speed| Series {
                    label: format!("{speed} m/s"),
                    points: profiles
                        .iter()
                        .filter(|r| r.speed_m_s == speed)
                        .map(|r| (r.z_mm, r.mean_damage))
                        .collect(),
                    dashed: false,
                })
                .collect(),
        }
        .write(&ctx.dir.join("damage_profile.png"))?;
        Ok(vec![
            Metric::new(
                "hjc_damage_energy_error",
                summaries
                    .iter()
                    .map(|s| s.energy_error_max)
                    .fold(0.0, f64::max),
            ),
            Metric::new(
                "hjc_particles_below_wall",
                summaries
                    .iter()
                    .map(|s| s.particles_below_wall)
                    .sum::<usize>() as f64,
            ),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_damaged_length_is_the_top_of_the_highest_damaged_bin() {
        let dx = 1e-3;
        let positions: Vec<SVector<f64, 3>> = (0..10)
            .map(|k| SVector::from([0.0, 0.0, (k as f64 + 0.5) * dx]))
            .collect();
        // A crushed zone of three bins from the wall, then a separate damaged bin (spall).
        let damage = [1.0, 0.9, 0.6, 0.2, 0.7, 0.1, 0.0, 0.0, 0.0, 0.0];
        let profile = damage_profile(&positions, &damage, dx);
        assert_eq!(profile.len(), 10);
        assert!((profile[4].1 - 0.7).abs() < 1e-15);
        assert!((damaged_length_m(&profile, dx) - 3e-3).abs() < 1e-15);
        assert_eq!(damaged_length_m(&profile[3..], dx), 0.0);
        assert!((damage_equivalent_length_m(&profile, dx) - 3.5e-3).abs() < 1e-15);
    }
}
