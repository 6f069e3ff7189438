//! Smoothed particle hydrodynamics for fluids and solids in 1, 2 and 3 dimensions.
//!
//! - [`particles`]: the particle arrays;
//! - [`neighbours`]: the cell-list search;
//! - [`forces`]: the pair loop (continuity, momentum, energy, velocity gradient), fed by the
//!   pair fields with their mirror ghosts (`ghosts.rs`) and followed by the dashpots and the
//!   deviatoric stress rate (`rates.rs`);
//! - [`model`]: fluids and solids as the solver sees them;
//! - [`boundary`]: mirror planes and non-reflecting faces;
//! - [`settings`]: the numerical settings and their defaults;
//! - [`geometry`]: planar or axisymmetric (r-z) with its hoop terms;
//! - [`viscosity_switch`]: the fluids' time-dependent viscosity with its shear limiter;
//! - [`solver`]: the time integration;
//! - [`checkpoint`]: the binary format of a saved simulation, written and read;
//! - [`domain`]: a run split over ranks (slabs, halo, migration) and its messages.

pub mod boundary;
pub mod checkpoint;
mod coalescing;
pub mod domain;
pub mod forces;
pub mod geometry;
mod ghosts;
mod members;
pub mod model;
pub mod neighbours;
pub mod particles;
mod rates;
pub mod settings;
pub mod solver;
pub mod viscosity_switch;

use crate::eos::EosError;

/// Heap memory held by a vector [bytes].
pub(crate) fn vec_bytes<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}

/// Why a simulation stopped or could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SphError {
    /// A particle given to the simulation (at the start or when added) has a non-finite field,
    /// or a mass or density that is not positive.
    #[error("particle {particle}: invalid {field} at the start")]
    InvalidParticle {
        /// Index of the particle.
        particle: usize,
        /// Name of the offending field.
        field: &'static str,
    },
    /// A particle's material id has no material model.
    #[error("particle {particle} names material {material}, which does not exist")]
    UnknownMaterial {
        /// Index of the particle.
        particle: usize,
        /// The material id it carries.
        material: u16,
    },
    /// A particle's field has become non-finite during the run.
    #[error("particle {particle} at {}: {field} is not finite at t = {time_s} s", millimetres(.position_m))]
    NonFinite {
        /// Index of the particle (in a decomposed run, on its rank).
        particle: usize,
        /// Where it was [m] (in r-z: r, z).
        position_m: Vec<f64>,
        /// Name of the field.
        field: &'static str,
        /// Simulation time [s].
        time_s: f64,
    },
    /// The EOS could not give a fluid particle's state.
    #[error("particle {particle} at {}: fluid state failed at t = {time_s} s: {source}", millimetres(.position_m))]
    Fluid {
        /// Index of the particle (in a decomposed run, on its rank).
        particle: usize,
        /// Where it was [m] (in r-z: r, z).
        position_m: Vec<f64>,
        /// Simulation time [s].
        time_s: f64,
        /// The EOS's error.
        #[source]
        source: EosError,
    },
    /// A numerical setting is out of its range.
    #[error("setting {name} = {value}: {reason}")]
    InvalidSetting {
        /// The setting's name in [`settings::SphSettings`].
        name: &'static str,
        /// Its value.
        value: f64,
        /// The range it must lie in.
        reason: &'static str,
    },
    /// The axisymmetric geometry was asked of a simulation that is not 2-D.
    #[error("an axisymmetric simulation is 2-D (r, z), not {dimension}-D")]
    AxisymmetricDimension {
        /// The simulation's dimension.
        dimension: usize,
    },
    /// The time step fell below the settings' `dt_floor_s` (or is NaN).
    #[error(
        "time step {dt_s} s fell below the floor {floor_s} s at t = {time_s} s (set by {})",
        limiting_particle(*.particle, .position_m)
    )]
    TimeStepCollapsed {
        /// The step that would have been taken [s].
        dt_s: f64,
        /// The floor it fell below [s].
        floor_s: f64,
        /// Index of the particle that limits this rank's stable step (in a decomposed run, on
        /// its rank).
        particle: usize,
        /// Where it was [m] (in r-z: r, z); empty on a rank whose particles do not set the
        /// global step.
        position_m: Vec<f64>,
        /// Simulation time [s].
        time_s: f64,
    },
    /// A collective of a decomposed run failed (`domain`).
    #[error("the ranks of a decomposed run: {source}")]
    Communication {
        /// What the collective reported.
        #[source]
        source: domain::comm::CommError,
    },
}

/// A particle's position [m] as the errors carry it.
fn error_position<const D: usize>(x: &nalgebra::SVector<f64, D>) -> Vec<f64> {
    x.iter().copied().collect()
}

/// A position [m] as "(x, y, z) mm", for the errors: an index alone names nothing a user can
/// find in the output, and in a decomposed run it is the rank's own.
fn millimetres(position_m: &[f64]) -> String {
    let coordinates: Vec<String> = position_m
        .iter()
        .map(|x| format!("{:.4}", x * 1e3))
        .collect();
    format!("({}) mm", coordinates.join(", "))
}

/// The particle that set a collapsed step, or that another rank's did (its position empty).
fn limiting_particle(particle: usize, position_m: &[f64]) -> String {
    if position_m.is_empty() {
        "a particle on another rank".to_string()
    } else {
        format!("particle {particle} at {}", millimetres(position_m))
    }
}

/// x^(1/D): the spacing of a particle of volume (in 2-D area, in 1-D length) x [m].
#[inline]
pub(crate) fn dimension_root<const D: usize>(x: f64) -> f64 {
    match D {
        1 => x,
        2 => x.sqrt(),
        _ => x.cbrt(),
    }
}
