//! Materials as the solver sees them: a fluid EOS or a solid model with per-particle history,
//! behind one object-safe trait so that one simulation can hold a jet and a rock.

use super::particles::Particles;
use super::SphError;
use crate::eos::FluidEos;
use crate::material::solid::{SolidMaterial, SolidStep, StateWords};
use rayon::prelude::*;

/// What the solver needs of a material.
pub trait MaterialModel<const D: usize>: Send + Sync {
    /// Shear modulus for the deviatoric stress rate [Pa]; 0 for fluids (no deviator).
    fn shear_modulus_pa(&self) -> f64;

    /// Floor of the density the solver integrates [kg/m^3] (0: none).
    fn minimum_density_kg_m3(&self) -> f64 {
        0.0
    }

    /// The pressure, sound speed and deviator return of each of this material's particles
    /// `members` (ascending particle indices; `responses[k]` is `members[k]`'s) from its
    /// density, energy and (for solids) trial deviator. History (plastic strain, damage) is
    /// committed only when `commit` is true, so that a predictor evaluation leaves no trace.
    fn update(
        &mut self,
        members: &[u32],
        particles: &Particles<D>,
        eq_strain_rate_per_s: &[f64],
        commit: bool,
        time_s: f64,
        responses: &mut [MaterialResponse],
    ) -> Result<(), SphError>;

    /// Damage in [0, 1] of the particle at `slot` in this material's list (0 for materials
    /// without damage); the accessors below take the same slot.
    fn damage(&self, _slot: usize) -> f64 {
        0.0
    }

    /// Accumulated equivalent plastic strain.
    fn plastic_strain(&self, _slot: usize) -> f64 {
        0.0
    }

    /// Energy the fracture law has dissipated per unit volume [J/m^3] (0 without one).
    fn fracture_work_j_m3(&self, _slot: usize) -> f64 {
        0.0
    }

    /// Whether the particle is cracked through ([`SolidMaterial::cracked`]).
    fn cracked(&self, _slot: usize) -> bool {
        false
    }

    /// Factor on the shear modulus in the particle's deviatoric stress rate (1 unless a damage
    /// law degrades the stiffness: [`SolidMaterial::shear_stiffness_factor`]).
    fn shear_stiffness_factor(&self, _slot: usize) -> f64 {
        1.0
    }

    /// Makes room for history when this material's particle count changes to `members`
    /// (new particles are appended, with the default history).
    fn resize(&mut self, _members: usize) {}

    /// Keeps the history of this material's particles `members` whose entry in `keep` (indexed
    /// by particle) is true, in order.
    fn retain(&mut self, _members: &[u32], _keep: &[bool]) {}

    /// Heap memory of the per-particle history [bytes].
    fn history_bytes(&self) -> usize {
        0
    }

    /// Words of history per particle of this material in a checkpoint (0 for materials without
    /// history).
    fn history_words_per_particle(&self) -> usize {
        0
    }

    /// The history as f64 words, this material's particles one after the other in slot order,
    /// for a checkpoint.
    fn save_history(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Sets the history from [`MaterialModel::save_history`]'s words, after `resize` to the
    /// material's particle count; the caller has checked that there are
    /// `history_words_per_particle` words for each of them.
    fn load_history(&mut self, _words: &[f64]) {}

    /// Appends the history words of the particle at `slot` to `out` (a particle that moves to
    /// another rank).
    fn push_history_of(&self, _slot: usize, _out: &mut Vec<f64>) {}

    /// Sets the history of the particle at `slot` from its `history_words_per_particle` words
    /// (a particle that arrived from another rank, after `resize`).
    fn set_history_of(&mut self, _slot: usize, _words: &[f64]) {}
}

/// What a material's update gives one of its particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialResponse {
    /// Pressure [Pa].
    pub pressure_pa: f64,
    /// Sound speed [m/s].
    pub sound_speed_m_s: f64,
    /// Factor that returns the trial deviator onto the yield surface (1 for fluids).
    pub deviator_scale: f64,
}

impl Default for MaterialResponse {
    fn default() -> Self {
        Self {
            pressure_pa: 0.0,
            sound_speed_m_s: 0.0,
            deviator_scale: 1.0,
        }
    }
}

/// A fluid: pressure and sound speed from its EOS at (rho, e); no deviatoric stress.
pub struct FluidModel<E: FluidEos + Send> {
    /// The fluid's equation of state.
    pub eos: E,
    /// Floor of the particles' density [kg/m^3] (0: none). A fluid that holds no tension
    /// (`crate::eos::gruneisen::Gruneisen::with_pressure_floor`) has nothing that stops its continuity density
    /// from falling as a splash spreads; the floor keeps it positive and h bounded.
    pub min_density_kg_m3: f64,
}

impl<const D: usize, E: FluidEos + Send> MaterialModel<D> for FluidModel<E> {
    fn shear_modulus_pa(&self) -> f64 {
        0.0
    }

    fn minimum_density_kg_m3(&self) -> f64 {
        self.min_density_kg_m3
    }

    fn update(
        &mut self,
        members: &[u32],
        particles: &Particles<D>,
        _eq_strain_rate_per_s: &[f64],
        _commit: bool,
        time_s: f64,
        responses: &mut [MaterialResponse],
    ) -> Result<(), SphError> {
        let eos = &self.eos;
        members
            .par_iter()
            .zip(responses.par_iter_mut())
            .try_for_each(|(&i, response)| {
                let i = i as usize;
                let state = eos
                    .state(particles.density_kg_m3[i], particles.energy_j_kg[i])
                    .map_err(|source| SphError::Fluid {
                        particle: i,
                        position_m: super::error_position(&particles.position_m[i]),
                        time_s,
                        source,
                    })?;
                *response = MaterialResponse {
                    pressure_pa: state.pressure_pa,
                    sound_speed_m_s: state.sound_speed_m_s,
                    deviator_scale: 1.0,
                };
                Ok(())
            })
    }
}

/// A solid with the history of each of its particles, in slot order.
pub struct SolidModel<S: SolidMaterial + Send> {
    /// The solid material law.
    pub material: S,
    history: Vec<S::State>,
    /// Floor of the particles' density [kg/m^3] (0: none).
    density_floor_kg_m3: f64,
}

impl<S: SolidMaterial + Send> SolidModel<S> {
    /// A solid model of `material` with no particle history yet.
    pub fn new(material: S) -> Self {
        Self {
            material,
            history: Vec::new(),
            density_floor_kg_m3: 0.0,
        }
    }

    /// A solid model whose k-th particle (in particle order among this material's) starts with
    /// `initial[k]` (flaws drawn at set-up, say); particles beyond the list start with the
    /// default history.
    pub fn with_history(material: S, initial: Vec<S::State>) -> Self {
        Self {
            material,
            history: initial,
            density_floor_kg_m3: 0.0,
        }
    }

    /// The model with a floor on its particles' density [kg/m^3]. For rock that cracks, whose
    /// debris would otherwise thin without bound as it flies apart (in r-z a ring's density
    /// falls as it moves out), the floor also caps h = factor (m / rho)^(1/D).
    pub fn with_density_floor(self, density_floor_kg_m3: f64) -> Self {
        Self {
            density_floor_kg_m3,
            ..self
        }
    }
}

impl<const D: usize, S: SolidMaterial + Send> MaterialModel<D> for SolidModel<S> {
    fn shear_modulus_pa(&self) -> f64 {
        self.material.shear_modulus_pa()
    }

    fn minimum_density_kg_m3(&self) -> f64 {
        self.density_floor_kg_m3
    }

    fn update(
        &mut self,
        members: &[u32],
        particles: &Particles<D>,
        eq_strain_rate_per_s: &[f64],
        commit: bool,
        time_s: f64,
        responses: &mut [MaterialResponse],
    ) -> Result<(), SphError> {
        if self.history.len() != members.len() {
            self.history.resize(members.len(), S::State::default());
        }
        let material = &self.material;
        let rho0 = material.reference_density_kg_m3();
        let g = material.shear_modulus_pa();
        members
            .par_iter()
            .zip(responses.par_iter_mut())
            .zip(self.history.par_iter_mut())
            .try_for_each(|((&i, response), history)| {
                let i = i as usize;
                let rho = particles.density_kg_m3[i];
                let mut state = *history;
                let trial = (1.5 * particles.deviator_pa[i].norm_squared()).sqrt();
                let step = material.update(
                    &SolidStep {
                        mu: rho / rho0 - 1.0,
                        trial_sigma_eq_pa: trial,
                        eq_strain_rate_per_s: eq_strain_rate_per_s.get(i).copied().unwrap_or(0.0),
                    },
                    &mut state,
                );
                if !step.pressure_pa.is_finite() || !step.deviator_scale.is_finite() {
                    return Err(SphError::NonFinite {
                        particle: i,
                        position_m: super::error_position(&particles.position_m[i]),
                        field: "solid pressure or deviator",
                        time_s,
                    });
                }
                let modulus = material.bulk_modulus_pa(&state) + 4.0 / 3.0 * g;
                *response = MaterialResponse {
                    pressure_pa: step.pressure_pa,
                    sound_speed_m_s: (modulus / rho).sqrt(),
                    deviator_scale: step.deviator_scale,
                };
                if commit {
                    *history = state;
                }
                Ok(())
            })
    }

    fn damage(&self, slot: usize) -> f64 {
        self.history
            .get(slot)
            .map_or(0.0, |s| self.material.damage(s))
    }

    fn plastic_strain(&self, slot: usize) -> f64 {
        self.history
            .get(slot)
            .map_or(0.0, |s| self.material.plastic_strain(s))
    }

    fn fracture_work_j_m3(&self, slot: usize) -> f64 {
        self.history
            .get(slot)
            .map_or(0.0, |s| self.material.fracture_work_j_m3(s))
    }

    fn cracked(&self, slot: usize) -> bool {
        self.history
            .get(slot)
            .is_some_and(|s| self.material.cracked(s))
    }

    fn shear_stiffness_factor(&self, slot: usize) -> f64 {
        self.history
            .get(slot)
            .map_or(1.0, |s| self.material.shear_stiffness_factor(s))
    }

    fn resize(&mut self, members: usize) {
        self.history.resize(members, S::State::default());
    }

    fn retain(&mut self, members: &[u32], keep: &[bool]) {
        let mut kept = members
            .iter()
            .map(|&i| keep.get(i as usize).copied().unwrap_or(true));
        self.history.retain(|_| kept.next().unwrap_or(true));
    }

    fn history_bytes(&self) -> usize {
        self.history.capacity() * std::mem::size_of::<S::State>()
    }

    fn history_words_per_particle(&self) -> usize {
        S::State::WORDS
    }

    fn save_history(&self) -> Vec<f64> {
        let mut words = Vec::with_capacity(self.history.len() * S::State::WORDS);
        for state in &self.history {
            state.to_words(&mut words);
        }
        words
    }

    fn load_history(&mut self, words: &[f64]) {
        // Without words the history is the default state, which `resize` already laid out.
        if S::State::WORDS > 0 {
            self.history = words
                .chunks_exact(S::State::WORDS)
                .map(S::State::from_words)
                .collect();
        }
    }

    fn push_history_of(&self, slot: usize, out: &mut Vec<f64>) {
        if let Some(state) = self.history.get(slot) {
            state.to_words(out);
        }
    }

    fn set_history_of(&mut self, slot: usize, words: &[f64]) {
        if let Some(state) = self.history.get_mut(slot) {
            *state = S::State::from_words(words);
        }
    }
}
