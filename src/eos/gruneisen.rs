//! Mie-Grüneisen EOS in the form of LS-DYNA's *EOS_GRUNEISEN (type 4), LS-DYNA Keyword User's
//! Manual vol. II; the two branches as in docs/references.md. With mu = rho/rho0 - 1 and
//! E = rho0 e the internal energy per unit initial volume:
//!
//! - compressed (mu > 0): p = rho0 C^2 mu [1 + (1 - g0/2) mu - (a/2) mu^2] / Den^2 + (g0 + a mu) E,
//!   Den = 1 - (S1 - 1) mu - S2 mu^2/(mu + 1) - S3 mu^3/(mu + 1)^2;
//! - expanded (mu <= 0): p = rho0 C^2 mu + (g0 + a mu) E.
//!
//! The compressed branch is the linear-Us-up Hugoniot plus a Grüneisen offset. It is singular
//! where Den = 0; a state at or beyond the first root is refused (the seed's S2 = +1.986 puts
//! that root at eta = 1 - rho0/rho = 0.312, see docs/references.md).

use super::{check_rho_e, closed_form_state, EosError, FluidEos, FluidState};

/// The *EOS_GRUNEISEN card: C, S1, S2, S3, GAMAO, A with the reference density.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct GruneisenParameters {
    /// Reference density rho0 [kg/m^3].
    pub reference_density_kg_m3: f64,
    /// Intercept of the Us-up line [m/s].
    pub c_m_s: f64,
    /// Coefficient S1 of the Us-up slope [-].
    pub s1: f64,
    /// Coefficient S2 of the Us-up slope [-].
    pub s2: f64,
    /// Coefficient S3 of the Us-up slope [-].
    pub s3: f64,
    /// Grüneisen gamma0 [-].
    pub gamma0: f64,
    /// First-order volume correction a [-].
    pub a: f64,
}

impl GruneisenParameters {
    /// The commonly quoted LS-DYNA water set (docs/references.md, "Mie-Grüneisen EOS").
    pub fn water_ls_dyna() -> Self {
        Self {
            reference_density_kg_m3: 1000.0,
            c_m_s: 1480.0,
            s1: 2.56,
            s2: -1.986,
            s3: 0.2268,
            gamma0: 0.4934,
            a: 1.3937,
        }
    }
}

/// Why a Grüneisen set was refused.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum GruneisenError {
    /// `reference_density_kg_m3` or `c_m_s` is not finite and positive.
    #[error("Grüneisen parameter {name} must be finite and positive, got {value}")]
    NotPositive {
        /// Field name of the refused parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// `s1`, `s2`, `s3`, `gamma0` or `a` is not finite.
    #[error("Grüneisen parameter {name} must be finite, got {value}")]
    NonFinite {
        /// Field name of the refused parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

/// A checked Mie-Grüneisen EOS, optionally with a pressure floor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gruneisen {
    params: GruneisenParameters,
    /// Smallest mu > 0 where the compressed branch's denominator vanishes (infinity if none).
    singular_mu: f64,
    /// The lowest pressure the fluid holds [Pa] (minus infinity: no floor).
    pressure_floor_pa: f64,
}

impl Gruneisen {
    /// Checks `params` and builds the EOS without a pressure floor; a `GruneisenError` if rho0 or C
    /// is not finite and positive, or another coefficient is not finite.
    pub fn new(params: GruneisenParameters) -> Result<Self, GruneisenError> {
        for (name, value) in [
            ("reference_density_kg_m3", params.reference_density_kg_m3),
            ("c_m_s", params.c_m_s),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(GruneisenError::NotPositive { name, value });
            }
        }
        for (name, value) in [
            ("s1", params.s1),
            ("s2", params.s2),
            ("s3", params.s3),
            ("gamma0", params.gamma0),
            ("a", params.a),
        ] {
            if !value.is_finite() {
                return Err(GruneisenError::NonFinite { name, value });
            }
        }
        let mut eos = Self {
            params,
            singular_mu: f64::INFINITY,
            pressure_floor_pa: f64::NEG_INFINITY,
        };
        eos.singular_mu = eos.first_denominator_root();
        Ok(eos)
    }

    /// The same fluid holding no pressure below `floor_pa`: the pressure cutoff of hydrocode
    /// fluid materials (a liquid cavitates, a splash separates instead of pulling). The pressure
    /// is floored; the sound speed is taken at the floor with the fluid's own slopes, which
    /// keeps c real in deep expansion (where the expanded branch, p = rho0 C^2 mu + gamma0 E,
    /// would give c^2 = C^2 + gamma0 rho0 p / rho^2 < 0).
    pub fn with_pressure_floor(self, floor_pa: f64) -> Self {
        Self {
            pressure_floor_pa: floor_pa,
            ..self
        }
    }

    /// The card this EOS was built from.
    pub fn parameters(&self) -> &GruneisenParameters {
        &self.params
    }

    /// Smallest compression mu > 0 at which the compressed branch is singular [-].
    pub fn singular_mu(&self) -> f64 {
        self.singular_mu
    }

    /// Den(mu) and dDen/dmu of the compressed branch.
    fn denominator(&self, mu: f64) -> (f64, f64) {
        let p = &self.params;
        let m1 = mu + 1.0;
        let den = 1.0 - (p.s1 - 1.0) * mu - p.s2 * mu * mu / m1 - p.s3 * mu.powi(3) / (m1 * m1);
        let slope = -(p.s1 - 1.0)
            - p.s2 * mu * (mu + 2.0) / (m1 * m1)
            - p.s3 * mu * mu * (mu + 3.0) / m1.powi(3);
        (den, slope)
    }

    /// First sign change of Den on mu in (0, 100], by scanning in eta = mu/(1+mu) and bisection.
    fn first_denominator_root(&self) -> f64 {
        let steps = 10_000;
        let mu_of = |eta: f64| eta / (1.0 - eta);
        let eta_max = 100.0 / 101.0;
        let mut previous = 0.0;
        for k in 1..=steps {
            let eta = eta_max * k as f64 / steps as f64;
            if self.denominator(mu_of(eta)).0 <= 0.0 {
                let (mut lo, mut hi) = (previous, eta);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if self.denominator(mu_of(mid)).0 > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                return mu_of(hi);
            }
            previous = eta;
        }
        f64::INFINITY
    }
}

impl Gruneisen {
    /// Pressure p(rho, e) [Pa], before any floor, with (dp/drho)_e [Pa m^3/kg] and
    /// (dp/de)_rho [Pa kg/J]; a compression at or beyond the singular mu is an error.
    pub fn pressure_and_derivatives(
        &self,
        density_kg_m3: f64,
        energy_j_kg: f64,
    ) -> Result<(f64, f64, f64), EosError> {
        let p = &self.params;
        let rho0 = p.reference_density_kg_m3;
        let mu = density_kg_m3 / rho0 - 1.0;
        let volume_energy = rho0 * energy_j_kg;
        let gamma = p.gamma0 + p.a * mu;
        let stiffness = rho0 * p.c_m_s * p.c_m_s;
        let (cold, cold_slope) = if mu > 0.0 {
            if mu >= self.singular_mu {
                return Err(EosError::BeyondSingularCompression {
                    mu,
                    singular_mu: self.singular_mu,
                });
            }
            let b = 1.0 - 0.5 * p.gamma0;
            let numerator = stiffness * mu * (1.0 + b * mu - 0.5 * p.a * mu * mu);
            let numerator_slope = stiffness * (1.0 + 2.0 * b * mu - 1.5 * p.a * mu * mu);
            let (den, den_slope) = self.denominator(mu);
            (
                numerator / (den * den),
                numerator_slope / (den * den) - 2.0 * numerator * den_slope / den.powi(3),
            )
        } else {
            (stiffness * mu, stiffness)
        };
        let pressure = cold + gamma * volume_energy;
        // d/drho = (1/rho0) d/dmu at fixed e.
        let dp_drho = (cold_slope + p.a * volume_energy) / rho0;
        let dp_de = gamma * rho0;
        Ok((pressure, dp_drho, dp_de))
    }
}

impl FluidEos for Gruneisen {
    fn state_with_hint(
        &self,
        density_kg_m3: f64,
        energy_j_kg: f64,
        _: Option<f64>,
    ) -> Result<FluidState, EosError> {
        check_rho_e(density_kg_m3, energy_j_kg)?;
        let (p, dp_drho, dp_de) = self.pressure_and_derivatives(density_kg_m3, energy_j_kg)?;
        closed_form_state(
            density_kg_m3,
            energy_j_kg,
            (p.max(self.pressure_floor_pa), dp_drho, dp_de),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn water() -> Gruneisen {
        Gruneisen::new(GruneisenParameters::water_ls_dyna()).unwrap()
    }

    /// The linear-Us-up Hugoniot written with eta = 1 - rho0/rho (docs/references.md), independent
    /// of the mu form used by the EOS.
    fn hugoniot_pressure(eos: &Gruneisen, rho: f64) -> f64 {
        let p = eos.parameters();
        let eta = 1.0 - p.reference_density_kg_m3 / rho;
        p.reference_density_kg_m3 * p.c_m_s.powi(2) * eta
            / (1.0 - p.s1 * eta - p.s2 * eta * eta - p.s3 * eta.powi(3)).powi(2)
    }

    #[test]
    fn compressed_branch_on_the_hugoniot_energy_is_the_us_up_hugoniot() {
        // On the Hugoniot from (rho0, e = 0, p = 0): e_H = p_H (1/rho0 - 1/rho) / 2.
        let eos = water();
        for rho in [1010.0, 1100.0, 1200.0, 1300.0] {
            let p_h = hugoniot_pressure(&eos, rho);
            let e_h = 0.5 * p_h * (1.0 / 1000.0 - 1.0 / rho);
            let (p, _, _) = eos.pressure_and_derivatives(rho, e_h).unwrap();
            approx::assert_relative_eq!(p, p_h, max_relative = 1e-12);
        }
    }

    #[test]
    fn seed_sign_slip_is_singular_at_eta_0312() {
        let seed = GruneisenParameters {
            s2: 1.986,
            ..GruneisenParameters::water_ls_dyna()
        };
        let eos = Gruneisen::new(seed).unwrap();
        let eta = eos.singular_mu() / (1.0 + eos.singular_mu());
        assert!((eta - 0.312).abs() < 5e-4, "eta = {eta}");
        assert!(eos.state(1000.0 / (1.0 - 0.32), 0.0).is_err());
        assert!(water().singular_mu() > 10.0);
    }

    #[test]
    fn ambient_sound_speed_is_c() {
        let state = water().state(1000.0, 0.0).unwrap();
        assert_eq!(state.pressure_pa, 0.0);
        approx::assert_relative_eq!(state.sound_speed_m_s, 1480.0, max_relative = 1e-14);
    }

    proptest! {
        #![proptest_config(crate::testing::proptest_config(256))]

        #[test]
        fn derivatives_match_finite_differences(rho in 800.0f64..1400.0, e in -2e5f64..5e5) {
            // The branches meet at mu = 0 with equal slope but unequal curvature, so a central
            // difference that straddles rho0 errs by ~1e-4; keep the stencil on one branch.
            prop_assume!((rho - 1000.0).abs() > 0.2);
            let eos = water();
            let (_, dp_drho, dp_de) = eos.pressure_and_derivatives(rho, e).unwrap();
            let (hr, he) = (1e-4 * rho, 1e-4 * e.abs().max(1e3));
            let fd_rho = (eos.pressure_and_derivatives(rho + hr, e).unwrap().0
                - eos.pressure_and_derivatives(rho - hr, e).unwrap().0) / (2.0 * hr);
            let fd_e = (eos.pressure_and_derivatives(rho, e + he).unwrap().0
                - eos.pressure_and_derivatives(rho, e - he).unwrap().0) / (2.0 * he);
            // Central differences lose ~h^2 relative accuracy; the branch switch at mu = 0 is C1.
            prop_assert!((dp_drho - fd_rho).abs() <= 1e-5 * dp_drho.abs().max(1e6));
            prop_assert!((dp_de - fd_e).abs() <= 1e-8 * dp_de.abs());
        }
    }

    #[test]
    fn a_cut_grueneisen_holds_no_tension_and_keeps_a_real_sound_speed() {
        // The seed's Table 1 set (a = 0, gamma0 = 0.11), pulled to rho = 236 kg/m^3 with
        // e = 201 kJ/kg as a splash particle was: p = -1.6 GPa and c^2 = C^2 + gamma0 rho0 p /
        // rho^2 = 1.85e6 - 3.5e6 m^2/s^2, refused.
        let seed = Gruneisen::new(crate::scene::seed_table1()).unwrap();
        assert!(seed.state(236.0, 2.01e5).is_err());
        let cut = seed.with_pressure_floor(0.0);
        let state = cut.state(236.0, 2.01e5).unwrap();
        assert_eq!(state.pressure_pa, 0.0);
        // At p = 0 the expanded branch's c^2 is (dp/drho)_e = C^2.
        assert!((state.sound_speed_m_s - 1360.0).abs() < 1e-9);
        // In compression nothing changes.
        assert_eq!(cut.state(1200.0, 1e4), seed.state(1200.0, 1e4));
    }
}
