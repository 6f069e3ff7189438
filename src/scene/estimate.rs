//! What a scene will cost before it runs: particle counts, memory, the time step and the wall
//! time (`rockjet scene check`), from the measured rates of the development machine.

use super::{Dimension, ResolvedScene, Scene};
use crate::eos::gruneisen::GruneisenParameters;

/// What `scene check` reports before a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSummary {
    /// Number of rock particles.
    pub rock_particles: usize,
    /// Number of jet particles brought in by the end time.
    pub jet_particles: usize,
    /// Peak memory estimate of a step [B].
    pub memory_bytes: f64,
    /// Jet speed at the nozzle exit [m/s].
    pub jet_velocity_m_s: f64,
    /// Density of the entering jet particles [kg/m^3].
    pub jet_density_kg_m3: f64,
    /// The fitted set, for `gruneisen-fitted`.
    pub jet_fit: Option<GruneisenParameters>,
    /// Whether the nozzle flow is choked.
    pub jet_choked: bool,
    /// CFL estimate from the fastest signal (rock c_L or jet c + u) [s].
    pub time_step_s: f64,
    /// Estimated number of time steps to the end time.
    pub steps: f64,
    /// Wall time on a 2-core machine like the development one [s] (see [`particle_steps_per_s`]).
    pub wall_time_estimate_s: f64,
}

/// Particle-steps per second on the 2-core development machine: 3-D from `benches/sph.rs`
/// (4.4e5 for the solid step), 2-D from `scenes/co2-2d-quick.toml` (3,200 particles, 1,745 steps
/// in 3.6 s).
pub fn particle_steps_per_s(dimension: Dimension) -> f64 {
    if dimension == Dimension::Quarter {
        4.4e5
    } else {
        1.5e6
    }
}

/// Jet radius in spacings up to which a row's particles are counted one by one.
const MAX_EXACT_ROW: usize = 4096;

/// Bytes per particle at the peak of a step, measured by `benches/sph.rs` (785-869 B in 3-D; the
/// 2-D figure is lower, so this bounds it).
pub(super) const BYTES_PER_PARTICLE: f64 = 900.0;

/// Rock particles, and jet particles brought in by the end time (the column of the run's
/// length at the jet speed), of a scene; saturating, so that a spacing typed far too small
/// reaches the memory check instead of overflowing.
pub(super) fn count_particles(scene: &Scene, jet_velocity_m_s: f64) -> (usize, usize) {
    let dx = scene.run.spacing_mm * 1e-3;
    let cells = |length_m: f64| (length_m / dx).round().clamp(1.0, 1e15) as usize;
    let lateral = cells(0.5 * scene.rock.width_mm * 1e-3)
        .saturating_pow(scene.run.dimension.sph_dimension() as u32 - 1);
    let rock = lateral.saturating_mul(cells(scene.rock.depth_mm * 1e-3));
    let radius = scene.jet.radius_mm * 1e-3;
    let n = (radius / dx).ceil() as usize;
    let per_row = if n > MAX_EXACT_ROW {
        // Beyond any scene that fits in memory: the row's area in cells.
        let cells_across = radius / dx;
        if scene.run.dimension != Dimension::Quarter {
            cells_across as usize
        } else {
            (0.25 * std::f64::consts::PI * cells_across * cells_across).min(1e15) as usize
        }
    } else if scene.run.dimension != Dimension::Quarter {
        (0..n).filter(|&i| (i as f64 + 0.5) * dx < radius).count()
    } else {
        (0..n * n)
            .filter(|&k| {
                let (a, b) = ((k % n) as f64 + 0.5, (k / n) as f64 + 0.5);
                (a * a + b * b).sqrt() * dx < radius
            })
            .count()
    };
    // The column from the jet's front to the inlet, then what the nozzle feeds.
    let column = cells((scene.jet.inlet_height_mm - scene.jet.standoff_mm) * 1e-3);
    let feed_time_s = scene
        .jet
        .duration_us
        .unwrap_or(scene.run.end_time_us)
        .min(scene.run.end_time_us)
        * 1e-6;
    let jet = per_row.saturating_mul(column.saturating_add(cells(jet_velocity_m_s * feed_time_s)));
    (rock, jet)
}

impl ResolvedScene {
    /// Particle counts, memory, the nozzle's jet and the time-step estimate, with the wall time
    /// they imply on a machine like the development one.
    pub fn summary(&self) -> SceneSummary {
        let scene = self.scene();
        let settings = &self.settings;
        let u = self.flow.exit.u_m_s;
        let (rock, jet) = self.particle_counts;
        let signal = self
            .hjc
            .longitudinal_wave_speed_m_s()
            .max(self.jet.sound_speed_m_s + u);
        let h = settings.smoothing_factor * self.domain.spacing_m;
        let dt = settings.cfl * h / (signal * (1.0 + 0.6 * settings.viscosity_alpha));
        let steps = self.end_time_s / dt;
        SceneSummary {
            rock_particles: rock,
            jet_particles: jet,
            memory_bytes: (rock as f64 + jet as f64) * BYTES_PER_PARTICLE,
            jet_velocity_m_s: u,
            jet_density_kg_m3: self.jet.density_kg_m3,
            jet_fit: self.jet.fit.as_ref().map(|fit| fit.parameters),
            jet_choked: self.flow.choked,
            time_step_s: dt,
            steps,
            // The jet column grows from nothing: on average half of it is in the run.
            wall_time_estimate_s: steps * (rock as f64 + 0.5 * jet as f64)
                / particle_steps_per_s(scene.run.dimension),
        }
    }
}
