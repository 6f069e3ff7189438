//! The interface every fluid equation of state offers to the SPH solver and the Riemann solver.
//!
//! SPH carries density and specific internal energy per particle, so a fluid EOS is asked for
//! pressure and sound speed at (rho, e). A closed-form EOS gives p and its two partial
//! derivatives, from which the isentropic sound speed follows:
//! c^2 = (dp/drho)_e + (p / rho^2) (dp/de)_rho; a real fluid answers through its solver or table.

/// Why a fluid state could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FluidStateError {
    #[error("non-finite fluid state: rho = {density_kg_m3} kg/m^3, e = {energy_j_kg} J/kg")]
    NonFinite {
        density_kg_m3: f64,
        energy_j_kg: f64,
    },
    #[error("density {density_kg_m3} kg/m^3 is not positive")]
    NonPositiveDensity { density_kg_m3: f64 },
    #[error(
        "{model} has no state at rho = {density_kg_m3} kg/m^3, e = {energy_j_kg} J/kg: {reason}"
    )]
    OutsideModel {
        model: &'static str,
        density_kg_m3: f64,
        energy_j_kg: f64,
        reason: String,
    },
    #[error(
        "no real sound speed at rho = {density_kg_m3} kg/m^3, e = {energy_j_kg} J/kg (c^2 = {c_squared} m^2/s^2)"
    )]
    Unstable {
        density_kg_m3: f64,
        energy_j_kg: f64,
        c_squared: f64,
    },
}

/// Pressure and sound speed of a fluid state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidState {
    pub pressure_pa: f64,
    pub sound_speed_m_s: f64,
}

/// A fluid equation of state as the SPH solver and the Riemann solver use it.
pub trait FluidEos: Sync {
    /// Pressure and isentropic sound speed at (rho, e), or why there is none.
    fn state(&self, density_kg_m3: f64, energy_j_kg: f64) -> Result<FluidState, FluidStateError>;
}

/// An equation of state in closed form, p(rho, e) with its partial derivatives; its sound speed
/// follows from them.
pub trait AnalyticEos: Sync {
    /// Pressure p(rho, e) [Pa] with its partial derivatives (dp/drho)_e [Pa m^3/kg] and
    /// (dp/de)_rho [Pa kg/J], for finite inputs with rho > 0; a model with a range of validity
    /// says when they fall outside it.
    fn pressure_and_derivatives(
        &self,
        density_kg_m3: f64,
        energy_j_kg: f64,
    ) -> Result<(f64, f64, f64), FluidStateError>;
}

/// Rejects non-finite input and rho <= 0.
pub fn check_fluid_input(density_kg_m3: f64, energy_j_kg: f64) -> Result<(), FluidStateError> {
    if !density_kg_m3.is_finite() || !energy_j_kg.is_finite() {
        return Err(FluidStateError::NonFinite {
            density_kg_m3,
            energy_j_kg,
        });
    }
    if density_kg_m3 <= 0.0 {
        return Err(FluidStateError::NonPositiveDensity { density_kg_m3 });
    }
    Ok(())
}

/// A fluid measured from an ambient pressure: p - p_ambient, the pressure SPH sees, whose free
/// surfaces carry zero (a jet leaving its nozzle at the outlet pressure keeps its size); the
/// sound speed is the fluid's own.
#[derive(Debug, Clone)]
pub struct GaugePressure<E> {
    pub eos: E,
    pub ambient_pa: f64,
}

impl<E: FluidEos> FluidEos for GaugePressure<E> {
    fn state(&self, density_kg_m3: f64, energy_j_kg: f64) -> Result<FluidState, FluidStateError> {
        let state = self.eos.state(density_kg_m3, energy_j_kg)?;
        Ok(FluidState {
            pressure_pa: state.pressure_pa - self.ambient_pa,
            ..state
        })
    }
}

impl<T: AnalyticEos> FluidEos for T {
    fn state(&self, density_kg_m3: f64, energy_j_kg: f64) -> Result<FluidState, FluidStateError> {
        check_fluid_input(density_kg_m3, energy_j_kg)?;
        let (p, dp_drho, dp_de) = self.pressure_and_derivatives(density_kg_m3, energy_j_kg)?;
        let c_squared = dp_drho + p / (density_kg_m3 * density_kg_m3) * dp_de;
        if c_squared.is_nan() || c_squared <= 0.0 || !p.is_finite() {
            return Err(FluidStateError::Unstable {
                density_kg_m3,
                energy_j_kg,
                c_squared,
            });
        }
        Ok(FluidState {
            pressure_pa: p,
            sound_speed_m_s: c_squared.sqrt(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::ideal_gas::IdealGas;

    #[test]
    fn gauge_pressure_subtracts_the_ambient_and_keeps_the_sound_speed() {
        let gas = IdealGas::new(1.4).unwrap();
        let absolute = gas.state(1.2, 2.5e5).unwrap();
        let gauge = GaugePressure {
            eos: gas,
            ambient_pa: 1e5,
        }
        .state(1.2, 2.5e5)
        .unwrap();
        assert_eq!(gauge.pressure_pa, absolute.pressure_pa - 1e5);
        assert_eq!(gauge.sound_speed_m_s, absolute.sound_speed_m_s);
    }
}
