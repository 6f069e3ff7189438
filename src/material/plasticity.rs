//! Metal plasticity: von Mises (J2) yield with isotropic hardening, through [`SolidMaterial`].
//! One type, [`J2Plasticity`], holds the elasticity and the radial return; its [`Hardening`] law is
//! linear ([`BilinearJ2`]) or Johnson-Cook ([`JohnsonCook`]).
//!
//! - Bilinear: sigma_y = sigma_y0 + H eps_p with H the *plastic* hardening modulus
//!   d sigma_y / d eps_p (Simo & Hughes 1998, Computational Inelasticity, ch. 2 in 1-D and the
//!   radial return of box 3.1 in 3-D). A uniaxial tangent modulus E_t converts as H = E E_t / (E - E_t). The Taylor
//!   bar's copper (docs/references.md, Simo 1992: "hardening modulus 100 MPa") is read as H = 100 MPa.
//!   The radial return is exact for linear hardening: d eps_p = (trial - sigma_y(eps_p)) / (3G + H).
//! - Johnson-Cook (Johnson & Cook 1983, Proc. 7th Int. Symp. Ballistics, The Hague, 541-547,
//!   eq. 1): sigma_y = (A + B eps_p^n)(1 + C ln eps_dot*)(1 - T*^m), eps_dot* = eps_dot / eps_dot0,
//!   T* = (T - T_room) / (T_melt - T_room). The return solves
//!   trial - 3G d eps_p = sigma_y(eps_p + d eps_p) by Newton's method kept inside the bracket
//!   [0, (trial - sigma_y(eps_p)) / (3G)], where the residual changes sign.
//!
//! Choices, named:
//! - Pressure is linear elastic in the logarithmic volumetric strain, P = K ln(1 + mu) =
//!   K ln(rho / rho0), K = E / (3 (1 - 2 nu)), G = E / (2 (1 + nu)). With the driver's logarithmic
//!   strains this makes the uniaxial-strain and uniaxial-stress closed forms exact at any strain.
//! - The Johnson-Cook rate factor takes the step's equivalent total strain rate (what
//!   [`SolidStep`] carries) and, as in the HJC file, is 1 + C ln(max(eps_dot*, 1)): never below 1,
//!   finite down to zero rate.
//! - The material point carries no temperature, so [`SolidMaterial::update`] runs Johnson-Cook
//!   isothermally at T* = 0; [`JohnsonCook::flow_stress_pa`] takes T* for callers that have one.

use super::solid::{radial_return, SolidMaterial, SolidResponse, SolidStep, StateWords};
use serde::Deserialize;
use thiserror::Error;

/// A parameter that cannot describe a material.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlasticityError {
    /// A parameter is not finite or lies outside its allowed range.
    #[error("plasticity parameter {name} = {value} must be {requirement}")]
    Invalid {
        /// Name of the parameter, as its parameter-table field.
        name: &'static str,
        /// The value given, in the unit its name carries.
        value: f64,
        /// What the value must be.
        requirement: &'static str,
    },
}

fn require(
    name: &'static str,
    value: f64,
    requirement: &'static str,
    holds: impl Fn(f64) -> bool,
) -> Result<(), PlasticityError> {
    if value.is_finite() && holds(value) {
        Ok(())
    } else {
        Err(PlasticityError::Invalid {
            name,
            value,
            requirement,
        })
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), PlasticityError> {
    require(name, value, "finite and positive", |v| v > 0.0)
}

fn non_negative(name: &'static str, value: f64) -> Result<(), PlasticityError> {
    require(name, value, "finite and non-negative", |v| v >= 0.0)
}

/// Isotropic linear elasticity from E and nu, with the density: the part both metals share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elasticity {
    density_kg_m3: f64,
    shear_modulus_pa: f64,
    bulk_modulus_pa: f64,
}

impl Elasticity {
    /// Checks rho0 > 0, E > 0 and -1 < nu < 1/2 (positive G and K).
    pub fn new(
        density_kg_m3: f64,
        youngs_modulus_pa: f64,
        poisson_ratio: f64,
    ) -> Result<Self, PlasticityError> {
        positive("density_kg_m3", density_kg_m3)?;
        positive("youngs_modulus_pa", youngs_modulus_pa)?;
        require(
            "poisson_ratio",
            poisson_ratio,
            "finite, above -1 and below 0.5",
            |v| v > -1.0 && v < 0.5,
        )?;
        Ok(Self {
            density_kg_m3,
            shear_modulus_pa: youngs_modulus_pa / (2.0 * (1.0 + poisson_ratio)),
            bulk_modulus_pa: youngs_modulus_pa / (3.0 * (1.0 - 2.0 * poisson_ratio)),
        })
    }

    /// Shear modulus G = E / (2 (1 + nu)) [Pa].
    pub fn shear_modulus_pa(&self) -> f64 {
        self.shear_modulus_pa
    }

    /// Bulk modulus K = E / (3 (1 - 2 nu)) [Pa].
    pub fn bulk_modulus_pa(&self) -> f64 {
        self.bulk_modulus_pa
    }

    /// P = K ln(1 + mu) [Pa]; mu <= -1 (no volume left) is answered with the tension of mu = -1 +
    /// f64::EPSILON rather than -infinity.
    pub fn pressure_pa(&self, mu: f64) -> f64 {
        self.bulk_modulus_pa * (1.0 + mu).max(f64::EPSILON).ln()
    }
}

/// History of a metal point: the accumulated equivalent plastic strain.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlasticState {
    /// Equivalent plastic strain eps_p [-].
    pub plastic_strain: f64,
}

impl StateWords for PlasticState {
    const WORDS: usize = 1;
    fn to_words(&self, out: &mut Vec<f64>) {
        out.push(self.plastic_strain);
    }
    fn from_words(words: &[f64]) -> Self {
        Self {
            plastic_strain: words[0],
        }
    }
}

/// Bilinear (linear isotropic hardening) J2 parameters in SI units. As a TOML table, fields left
/// out keep the [`Default`]; unknown keys are refused.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BilinearParameters {
    /// Reference density rho0 [kg/m^3].
    pub density_kg_m3: f64,
    /// Young's modulus E [Pa].
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio nu [-].
    pub poisson_ratio: f64,
    /// Initial yield stress sigma_y0.
    pub yield_stress_pa: f64,
    /// Plastic hardening modulus H = d sigma_y / d eps_p (not the tangent modulus E_t).
    pub hardening_modulus_pa: f64,
}

impl Default for BilinearParameters {
    /// The Taylor bar's copper (docs/references.md; Simo 1992): rho = 8930 kg/m^3, E = 117 GPa,
    /// nu = 0.35, sigma_y = 400 MPa, H = 100 MPa.
    fn default() -> Self {
        Self {
            density_kg_m3: 8930.0,
            youngs_modulus_pa: 117e9,
            poisson_ratio: 0.35,
            yield_stress_pa: 400e6,
            hardening_modulus_pa: 100e6,
        }
    }
}

/// Johnson-Cook parameters in SI units. As a TOML table, fields left out keep the [`Default`];
/// unknown keys are refused.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JohnsonCookParameters {
    /// Reference density rho0 [kg/m^3].
    pub density_kg_m3: f64,
    /// Young's modulus E [Pa].
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio nu [-].
    pub poisson_ratio: f64,
    /// Yield stress A.
    pub a_pa: f64,
    /// Hardening coefficient B.
    pub b_pa: f64,
    /// Hardening exponent n [-].
    pub n: f64,
    /// Strain-rate coefficient C [-].
    pub c: f64,
    /// Thermal softening exponent m [-] (used only by `flow_stress_pa` with T* > 0).
    pub m: f64,
    /// Reference strain rate eps_dot0.
    pub reference_strain_rate_per_s: f64,
}

impl Default for JohnsonCookParameters {
    /// OFHC copper as Johnson & Cook (1983) tabulate it: rho = 8960 kg/m^3, A = 90 MPa,
    /// B = 292 MPa, n = 0.31, C = 0.025, m = 1.09 (T_melt = 1356 K), eps_dot0 = 1 /s; the same
    /// numbers stand in the later literature that cites it (e.g. Banerjee's evaluation of flow
    /// stress models for OFHC copper). Their table has no elastic constants: E and nu are the Taylor
    /// bar copper's (docs/references.md: 117 GPa, 0.35), so both copper sets share them.
    fn default() -> Self {
        Self {
            density_kg_m3: 8960.0,
            youngs_modulus_pa: 117e9,
            poisson_ratio: 0.35,
            a_pa: 90e6,
            b_pa: 292e6,
            n: 0.31,
            c: 0.025,
            m: 1.09,
            reference_strain_rate_per_s: 1.0,
        }
    }
}

/// Isotropic hardening of a J2 material: its yield stress and the plastic strain increment of a
/// radial return.
pub trait Hardening: Copy + Send + Sync + std::fmt::Debug {
    /// Isothermal yield stress at plastic strain `eps_p` and equivalent strain rate [Pa].
    fn yield_stress_pa(&self, eps_p: f64, strain_rate_per_s: f64) -> f64;

    /// d eps_p > 0 with trial - 3 G d eps_p = yield_stress(eps_p + d eps_p), for a trial above
    /// the current yield stress.
    fn return_increment(
        &self,
        trial_pa: f64,
        eps_p: f64,
        strain_rate_per_s: f64,
        shear_modulus_pa: f64,
    ) -> f64;
}

/// Linear isotropic hardening sigma_y = sigma_y0 + H eps_p, rate independent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearHardening {
    yield_stress_pa: f64,
    hardening_modulus_pa: f64,
}

impl Hardening for LinearHardening {
    fn yield_stress_pa(&self, eps_p: f64, _strain_rate_per_s: f64) -> f64 {
        self.yield_stress_pa + self.hardening_modulus_pa * eps_p
    }

    /// Exact: (trial - sigma_y(eps_p)) / (3 G + H).
    fn return_increment(&self, trial_pa: f64, eps_p: f64, _: f64, shear_modulus_pa: f64) -> f64 {
        radial_return(
            trial_pa,
            self.yield_stress_pa(eps_p, 0.0),
            shear_modulus_pa,
            self.hardening_modulus_pa,
        )
        .1
    }
}

/// Johnson-Cook hardening (A + B eps_p^n)(1 + C ln eps_dot*), isothermal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JohnsonCookHardening {
    params: JohnsonCookParameters,
}

/// Newton iterations of the Johnson-Cook return; the bracket halves whenever a step would leave
/// it, so the width shrinks at least geometrically and 200 is far beyond what a double resolves.
const JOHNSON_COOK_ITERATIONS: usize = 200;

impl JohnsonCookHardening {
    /// 1 + C ln(max(eps_dot / eps_dot0, 1)) [-].
    pub fn rate_factor(&self, strain_rate_per_s: f64) -> f64 {
        let ratio = (strain_rate_per_s.abs() / self.params.reference_strain_rate_per_s).max(1.0);
        1.0 + self.params.c * ratio.ln()
    }
}

impl Hardening for JohnsonCookHardening {
    fn yield_stress_pa(&self, eps_p: f64, strain_rate_per_s: f64) -> f64 {
        let p = &self.params;
        (p.a_pa + p.b_pa * eps_p.max(0.0).powf(p.n)) * self.rate_factor(strain_rate_per_s)
    }

    /// The root of g(x) = trial - 3 G x - sigma_y(eps_p + x) by Newton's method kept inside
    /// [0, (trial - sigma_y(eps_p)) / (3G)], where g >= 0 at the left end and <= 0 at the right.
    fn return_increment(
        &self,
        trial_pa: f64,
        eps_p: f64,
        strain_rate_per_s: f64,
        shear_modulus_pa: f64,
    ) -> f64 {
        let p = &self.params;
        let rate = self.rate_factor(strain_rate_per_s);
        let three_g = 3.0 * shear_modulus_pa;
        let g = |x: f64| trial_pa - three_g * x - (p.a_pa + p.b_pa * (eps_p + x).powf(p.n)) * rate;
        let (mut lo, mut hi) = (0.0, g(0.0) / three_g);
        let mut x = hi;
        for _ in 0..JOHNSON_COOK_ITERATIONS {
            let residual = g(x);
            if residual.abs() <= 1e-14 * trial_pa || hi - lo <= f64::EPSILON * hi {
                break;
            }
            if residual > 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            let slope = -three_g - p.b_pa * p.n * (eps_p + x).powf(p.n - 1.0) * rate;
            let newton = x - residual / slope;
            x = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
        }
        x
    }
}

/// A checked J2 metal: linear elasticity, a hardening law, and the radial return between them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct J2Plasticity<H: Hardening> {
    elasticity: Elasticity,
    hardening: H,
}

/// Bilinear (linear isotropic hardening) J2 plasticity.
pub type BilinearJ2 = J2Plasticity<LinearHardening>;
/// Johnson-Cook J2 plasticity (isothermal in [`SolidMaterial::update`]).
pub type JohnsonCook = J2Plasticity<JohnsonCookHardening>;

impl<H: Hardening> J2Plasticity<H> {
    /// The elastic part: density and moduli.
    pub fn elasticity(&self) -> &Elasticity {
        &self.elasticity
    }

    /// The hardening law.
    pub fn hardening(&self) -> &H {
        &self.hardening
    }
}

impl BilinearJ2 {
    /// Checks the parameters: rho0, E, sigma_y0 > 0, H >= 0, -1 < nu < 1/2, all finite.
    pub fn new(params: BilinearParameters) -> Result<Self, PlasticityError> {
        let elasticity = Elasticity::new(
            params.density_kg_m3,
            params.youngs_modulus_pa,
            params.poisson_ratio,
        )?;
        positive("yield_stress_pa", params.yield_stress_pa)?;
        non_negative("hardening_modulus_pa", params.hardening_modulus_pa)?;
        Ok(Self {
            elasticity,
            hardening: LinearHardening {
                yield_stress_pa: params.yield_stress_pa,
                hardening_modulus_pa: params.hardening_modulus_pa,
            },
        })
    }

    /// sigma_y0 + H eps_p [Pa].
    pub fn flow_stress_pa(&self, plastic_strain: f64) -> f64 {
        self.hardening.yield_stress_pa(plastic_strain, 0.0)
    }
}

impl JohnsonCook {
    /// Checks the parameters: rho0, E, A, eps_dot0 > 0; B, C >= 0; n, m > 0; -1 < nu < 1/2.
    pub fn new(params: JohnsonCookParameters) -> Result<Self, PlasticityError> {
        let elasticity = Elasticity::new(
            params.density_kg_m3,
            params.youngs_modulus_pa,
            params.poisson_ratio,
        )?;
        positive("a_pa", params.a_pa)?;
        non_negative("b_pa", params.b_pa)?;
        positive("n", params.n)?;
        non_negative("c", params.c)?;
        positive("m", params.m)?;
        positive(
            "reference_strain_rate_per_s",
            params.reference_strain_rate_per_s,
        )?;
        Ok(Self {
            elasticity,
            hardening: JohnsonCookHardening { params },
        })
    }

    /// The checked Johnson-Cook parameters.
    pub fn parameters(&self) -> &JohnsonCookParameters {
        &self.hardening.params
    }

    /// (A + B eps_p^n)(1 + C ln eps_dot*)(1 - T*^m) [Pa], with T* clamped to [0, 1].
    pub fn flow_stress_pa(
        &self,
        plastic_strain: f64,
        strain_rate_per_s: f64,
        homologous_temperature: f64,
    ) -> f64 {
        let thermal = 1.0
            - homologous_temperature
                .clamp(0.0, 1.0)
                .powf(self.hardening.params.m);
        self.hardening
            .yield_stress_pa(plastic_strain, strain_rate_per_s)
            * thermal
    }
}

impl<H: Hardening> SolidMaterial for J2Plasticity<H> {
    type State = PlasticState;

    fn reference_density_kg_m3(&self) -> f64 {
        self.elasticity.density_kg_m3
    }

    fn shear_modulus_pa(&self) -> f64 {
        self.elasticity.shear_modulus_pa
    }

    fn bulk_modulus_pa(&self, _state: &PlasticState) -> f64 {
        self.elasticity.bulk_modulus_pa
    }

    fn update(&self, step: &SolidStep, state: &mut PlasticState) -> SolidResponse {
        if !step.is_finite() {
            return SolidResponse::STRESS_FREE;
        }
        let pressure_pa = self.elasticity.pressure_pa(step.mu);
        let trial = step.trial_sigma_eq_pa.abs();
        let rate = step.eq_strain_rate_per_s;
        if trial <= self.hardening.yield_stress_pa(state.plastic_strain, rate) {
            return SolidResponse {
                pressure_pa,
                deviator_scale: 1.0,
                plastic_strain_increment: 0.0,
            };
        }
        let d_eps_p = self.hardening.return_increment(
            trial,
            state.plastic_strain,
            rate,
            self.elasticity.shear_modulus_pa,
        );
        state.plastic_strain += d_eps_p;
        // On the surface: sigma_eq = trial - 3 G d eps_p = sigma_y(eps_p + d eps_p).
        SolidResponse {
            pressure_pa,
            deviator_scale: self.hardening.yield_stress_pa(state.plastic_strain, rate) / trial,
            plastic_strain_increment: d_eps_p,
        }
    }

    fn plastic_strain(&self, state: &PlasticState) -> f64 {
        state.plastic_strain
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::point::{run_material_point, PointPath, PointProgram};

    fn copper() -> BilinearJ2 {
        BilinearJ2::new(BilinearParameters::default()).expect("REFERENCE copper is valid")
    }

    fn ofhc() -> JohnsonCook {
        JohnsonCook::new(JohnsonCookParameters::default()).expect("JC 1983 copper is valid")
    }

    fn step(mu: f64, trial_sigma_eq_pa: f64, eq_strain_rate_per_s: f64) -> SolidStep {
        SolidStep {
            mu,
            trial_sigma_eq_pa,
            eq_strain_rate_per_s,
        }
    }

    fn uniaxial_stress(strain_max: f64, steps: u32, rate: f64) -> PointProgram {
        PointProgram {
            path: PointPath::Triaxial {
                confining_pressure_pa: 0.0,
            },
            strain_max,
            steps,
            unload: false,
            strain_rate_per_s: rate,
        }
    }

    #[test]
    fn copper_moduli_follow_from_e_and_nu() {
        // E = 117 GPa, nu = 0.35: G = 117 / 2.7 GPa, K = 117 / 0.9 = 130 GPa.
        let e = copper();
        assert!((e.elasticity().shear_modulus_pa() / (117e9 / 2.7) - 1.0).abs() < 1e-15);
        assert!((e.elasticity().bulk_modulus_pa() / 130e9 - 1.0).abs() < 1e-15);
        assert!((e.elasticity().pressure_pa(0.01) / (130e9 * 1.01f64.ln()) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn bilinear_uniaxial_stress_follows_the_closed_form_to_large_strain() {
        // Uniaxial stress (triaxial path at zero confinement), logarithmic strain eps:
        // sigma = E eps below sigma_y0 / E, then sigma_y0 + E_t (eps - sigma_y0 / E) with the
        // tangent modulus E_t = E H / (E + H); eps_p = (sigma - sigma_y0) / H.
        let (e, sy, h) = (117e9, 400e6, 100e6);
        let e_t = e * h / (e + h);
        let rows = run_material_point(&copper(), &uniaxial_stress(0.3, 600, 1.0)).expect("runs");
        let mut plastic_rows = 0;
        for row in &rows {
            let eps = row.strain;
            let expected = if eps <= sy / e {
                e * eps
            } else {
                sy + e_t * (eps - sy / e)
            };
            assert!(
                (row.sigma_eq_pa - expected).abs() <= 1e-9 * expected.max(1.0),
                "eps = {eps}: {} vs {expected}",
                row.sigma_eq_pa
            );
            // Zero lateral stress: P = sigma / 3.
            assert!((row.pressure_pa - row.sigma_eq_pa / 3.0).abs() <= 1e-9 * sy);
            if eps > sy / e {
                plastic_rows += 1;
                assert!((row.plastic_strain - (expected - sy) / h).abs() <= 1e-9);
            }
        }
        assert!(plastic_rows > 500);
    }

    #[test]
    fn bilinear_radial_return_is_exact_in_one_step() {
        let m = copper();
        let g = m.elasticity().shear_modulus_pa();
        let mut state = PlasticState::default();
        let r = m.update(&step(0.0, 1e9, 1.0), &mut state);
        let d = (1e9 - 400e6) / (3.0 * g + 100e6);
        assert!((r.plastic_strain_increment / d - 1.0).abs() < 1e-14);
        assert!((r.deviator_scale * 1e9 - (400e6 + 100e6 * d)).abs() < 1e-5);
        assert_eq!(state.plastic_strain, r.plastic_strain_increment);
        // Below the hardened surface the next step is elastic.
        let again = m.update(&step(0.0, 400e6, 1.0), &mut state);
        assert_eq!(
            (again.deviator_scale, again.plastic_strain_increment),
            (1.0, 0.0)
        );
    }

    #[test]
    fn johnson_cook_flow_stress_rate_and_thermal_terms() {
        let m = ofhc();
        // (90 + 292 * 0.1^0.31) MPa at eps_p = 0.1, reference rate, room temperature.
        let quasi = 90e6 + 292e6 * 0.1f64.powf(0.31);
        assert!((m.flow_stress_pa(0.1, 1.0, 0.0) / quasi - 1.0).abs() < 1e-14);
        let fast = quasi * (1.0 + 0.025 * 1e4f64.ln());
        assert!((m.flow_stress_pa(0.1, 1e4, 0.0) / fast - 1.0).abs() < 1e-14);
        assert_eq!(
            m.flow_stress_pa(0.1, 1e-6, 0.0),
            m.flow_stress_pa(0.1, 1.0, 0.0)
        );
        let warm = quasi * (1.0 - 0.5f64.powf(1.09));
        assert!((m.flow_stress_pa(0.1, 1.0, 0.5) / warm - 1.0).abs() < 1e-14);
        assert_eq!(m.flow_stress_pa(0.1, 1.0, 1.0), 0.0);
    }

    #[test]
    fn johnson_cook_uniaxial_stress_obeys_additive_log_strain_and_the_flow_curve() {
        // Uniaxial stress below the reference rate (rate factor 1): eps = sigma / E + eps_p holds
        // exactly for logarithmic strains, and sigma follows A + B eps_p^n.
        let m = ofhc();
        let rows = run_material_point(&m, &uniaxial_stress(0.5, 500, 1e-3)).expect("runs");
        assert!(rows.iter().filter(|r| r.plastic_strain > 0.0).count() > 400);
        for row in rows.iter().filter(|r| r.plastic_strain > 0.0) {
            let elastic = row.sigma_eq_pa / 117e9;
            assert!((row.strain - elastic - row.plastic_strain).abs() < 1e-9);
            let flow = 90e6 + 292e6 * row.plastic_strain.powf(0.31);
            assert!((row.sigma_eq_pa / flow - 1.0).abs() < 1e-9, "{row:?}");
        }
    }

    #[test]
    fn johnson_cook_in_uniaxial_strain_sees_two_thirds_of_the_axial_rate() {
        // eps_l = 0, so sqrt(2/3 e_dot : e_dot) = (2/3) eps_dot_a: 1.5e3 /s axial is 1e3 /s.
        let m = ofhc();
        let program = PointProgram {
            path: PointPath::UniaxialStrain,
            strain_max: 0.2,
            steps: 200,
            unload: false,
            strain_rate_per_s: 1.5e3,
        };
        let rows = run_material_point(&m, &program).expect("runs");
        let factor = 1.0 + 0.025 * 1e3f64.ln();
        for row in rows.iter().filter(|r| r.plastic_strain > 0.0) {
            let flow = (90e6 + 292e6 * row.plastic_strain.powf(0.31)) * factor;
            assert!((row.sigma_eq_pa / flow - 1.0).abs() < 1e-9, "{row:?}");
        }
    }

    #[test]
    fn invalid_parameters_are_typed_errors_naming_the_field() {
        let cases: [(BilinearParameters, &str); 4] = [
            (
                BilinearParameters {
                    youngs_modulus_pa: -1.0,
                    ..Default::default()
                },
                "youngs_modulus_pa",
            ),
            (
                BilinearParameters {
                    poisson_ratio: 0.5,
                    ..Default::default()
                },
                "poisson_ratio",
            ),
            (
                BilinearParameters {
                    yield_stress_pa: f64::NAN,
                    ..Default::default()
                },
                "yield_stress_pa",
            ),
            (
                BilinearParameters {
                    hardening_modulus_pa: f64::INFINITY,
                    ..Default::default()
                },
                "hardening_modulus_pa",
            ),
        ];
        for (params, field) in cases {
            assert!(
                matches!(BilinearJ2::new(params), Err(PlasticityError::Invalid { name, .. }) if name == field),
                "{field}"
            );
        }
        let jc = JohnsonCookParameters {
            n: 0.0,
            ..Default::default()
        };
        assert!(matches!(
            JohnsonCook::new(jc),
            Err(PlasticityError::Invalid { name: "n", .. })
        ));
        let rate = JohnsonCookParameters {
            reference_strain_rate_per_s: 0.0,
            ..Default::default()
        };
        assert!(JohnsonCook::new(rate).is_err());
        assert!(toml::from_str::<JohnsonCookParameters>("a = 1").is_err());
        let partial: BilinearParameters = toml::from_str("yield_stress_pa = 2e8").expect("valid");
        assert_eq!(partial.hardening_modulus_pa, 100e6);
    }

    #[test]
    fn non_finite_steps_answer_stress_free() {
        let mut state = PlasticState {
            plastic_strain: 0.1,
        };
        let nan = step(f64::NAN, 1e9, 1.0);
        assert_eq!(
            copper().update(&nan, &mut state),
            SolidResponse::STRESS_FREE
        );
        assert_eq!(ofhc().update(&nan, &mut state), SolidResponse::STRESS_FREE);
        assert_eq!(state.plastic_strain, 0.1);
        // Total compression (mu -> -1) is a large finite tension, not -infinity.
        assert!(copper().elasticity().pressure_pa(-1.0).is_finite());
    }

    mod properties {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(crate::testing::proptest_config(256))]

            #[test]
            fn returns_land_on_the_hardened_yield_surface(
                trial in 0.0f64..1e11,
                eps_p in 0.0f64..2.0,
                log_rate in -6.0f64..6.0,
                mu in -0.5f64..1.0,
            ) {
                let rate = 10f64.powf(log_rate);
                let bilinear = copper();
                let mut state = PlasticState { plastic_strain: eps_p };
                let r = bilinear.update(&step(mu, trial, rate), &mut state);
                prop_assert!(r.pressure_pa.is_finite());
                let hardened = bilinear.flow_stress_pa(state.plastic_strain);
                if r.plastic_strain_increment > 0.0 {
                    prop_assert!((r.deviator_scale * trial - hardened).abs() <= 1e-9 * trial);
                } else {
                    prop_assert!(trial <= hardened);
                }

                let jc = ofhc();
                let mut state = PlasticState { plastic_strain: eps_p };
                let r = jc.update(&step(mu, trial, rate), &mut state);
                prop_assert!(r.deviator_scale.is_finite() && (0.0..=1.0).contains(&r.deviator_scale));
                prop_assert!(r.plastic_strain_increment >= 0.0);
                let flow = jc.flow_stress_pa(state.plastic_strain, rate, 0.0);
                if r.plastic_strain_increment > 0.0 {
                    prop_assert!((r.deviator_scale * trial - flow).abs() <= 1e-9 * trial);
                } else {
                    prop_assert!(trial <= flow);
                }
            }
        }
    }
}
