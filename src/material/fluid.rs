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
/// surfaces carry zero (a jet leaving its nozzle at the outlet pressure keeps its size), and
/// floored at `cutoff_pa` like [`PressureCutoff`]; the sound speed is the fluid's own.
#[derive(Debug, Clone)]
pub struct GaugePressure<E> {
    pub eos: E,
    pub ambient_pa: f64,
    pub cutoff_pa: f64,
}

impl<E: FluidEos> FluidEos for GaugePressure<E> {
    fn state(&self, density_kg_m3: f64, energy_j_kg: f64) -> Result<FluidState, FluidStateError> {
        let state = self.eos.state(density_kg_m3, energy_j_kg)?;
        Ok(FluidState {
            pressure_pa: (state.pressure_pa - self.ambient_pa).max(self.cutoff_pa),
            ..state
        })
    }
}

/// A closed-form fluid that cannot hold tension below `cutoff_pa`: the pressure cutoff of
/// hydrocode fluid materials (a liquid cavitates, a splash separates instead of pulling). The
/// pressure is floored; the derivatives, and so the sound speed, are taken at the floor with the
/// fluid's own slopes, which keeps c real in deep expansion (where the Grüneisen expanded branch,
/// p = rho0 C^2 mu + gamma0 E, would give c^2 = C^2 + gamma0 rho0 p / rho^2 < 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureCutoff<E> {
    pub eos: E,
    pub cutoff_pa: f64,
}

impl<E: AnalyticEos> AnalyticEos for PressureCutoff<E> {
    fn pressure_and_derivatives(
        &self,
        density_kg_m3: f64,
        energy_j_kg: f64,
    ) -> Result<(f64, f64, f64), FluidStateError> {
        let (p, dp_drho, dp_de) = self
            .eos
            .pressure_and_derivatives(density_kg_m3, energy_j_kg)?;
        Ok((p.max(self.cutoff_pa), dp_drho, dp_de))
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
            cutoff_pa: f64::NEG_INFINITY,
        };
        let state = gauge.state(1.2, 2.5e5).unwrap();
        assert_eq!(state.pressure_pa, absolute.pressure_pa - 1e5);
        assert_eq!(state.sound_speed_m_s, absolute.sound_speed_m_s);
        // Far below the ambient the floor holds.
        let floored = GaugePressure {
            cutoff_pa: -2e4,
            ..gauge
        };
        assert_eq!(floored.state(0.1, 2.5e5).unwrap().pressure_pa, -2e4);
    }

    #[test]
    fn a_cut_grueneisen_holds_no_tension_and_keeps_a_real_sound_speed() {
        use crate::material::gruneisen::{Gruneisen, GruneisenParameters};
        // The seed's Table 1 set (a = 0, gamma0 = 0.11), pulled to rho = 236 kg/m^3 with
        // e = 201 kJ/kg as a splash particle was: p = -1.6 GPa and c^2 = C^2 + gamma0 rho0 p /
        // rho^2 = 1.85e6 - 3.5e6 m^2/s^2, refused.
        let seed = Gruneisen::new(GruneisenParameters {
            reference_density_kg_m3: 1112.0,
            c_m_s: 1360.0,
            s1: 2.56,
            s2: 1.986,
            s3: 0.2268,
            gamma0: 0.11,
            a: 0.0,
        })
        .unwrap();
        assert!(seed.state(236.0, 2.01e5).is_err());
        let cut = PressureCutoff {
            eos: seed,
            cutoff_pa: 0.0,
        };
        let state = cut.state(236.0, 2.01e5).unwrap();
        assert_eq!(state.pressure_pa, 0.0);
        // At p = 0 the expanded branch's c^2 is (dp/drho)_e = C^2.
        assert!((state.sound_speed_m_s - 1360.0).abs() < 1e-9);
        // In compression nothing changes.
        assert_eq!(cut.state(1200.0, 1e4), seed.state(1200.0, 1e4));
    }
}
