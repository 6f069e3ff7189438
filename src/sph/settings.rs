//! The numerical settings of a simulation: kernel, density method, artificial viscosity (fixed or
//! switched), density diffusion, time step limits and the optional corrections, with their one
//! set of defaults.

use super::geometry::Geometry;
use super::SphError;
use crate::kernel::KernelKind;

/// How particle densities evolve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DensityMethod {
    /// The continuity equation (default): right at free surfaces and material interfaces.
    Continuity,
    /// Summation over neighbours at every evaluation: consistent with the particle positions,
    /// which the continuity form is not across a sharp initial density jump (Sod's tube).
    Summation,
}

/// How the fluids' artificial viscosity coefficient is set (solids always use the fixed form).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViscosityForm {
    /// alpha = `viscosity_alpha` everywhere and always (default; Monaghan 1992).
    Fixed,
    /// A per-particle alpha between `viscosity_alpha_min` and `viscosity_alpha`, raised by
    /// compression and decaying behind it, times the Balsara shear limiter
    /// (`super::viscosity_switch`).
    Switch,
}

/// Numerical settings of a simulation; a scene's `[numerics]` table reads into it, each key left
/// out taking the default below.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SphSettings {
    /// The smoothing kernel (default `cubic-spline`).
    pub kernel: KernelKind,
    /// How densities evolve (default continuity).
    pub density: DensityMethod,
    /// h = smoothing_factor (m / rho)^(1/D).
    pub smoothing_factor: f64,
    /// Linear coefficient alpha of Monaghan's artificial viscosity [-] (default 1).
    pub viscosity_alpha: f64,
    /// Quadratic coefficient beta of Monaghan's artificial viscosity [-] (default 2).
    pub viscosity_beta: f64,
    /// Fixed or switched alpha for the fluids (default fixed).
    pub viscosity: ViscosityForm,
    /// The switch's floor alpha_min [-] (default 0.25; Morris & Monaghan 1997 used 0.1 for gas
    /// shocks, at which the r-z water jet's stagnation point broke down at R / dx = 32 in
    /// `impinging-jet`: verification/README.md).
    pub viscosity_alpha_min: f64,
    /// The switch's decay constant l: alpha relaxes to alpha_min over tau = h / (l c) [-]
    /// (default 0.2, Morris & Monaghan 1997: 0.1-0.2).
    pub viscosity_decay: f64,
    /// delta of the fluids' density diffusion (Molteni & Colagrossi 2009; 0.1 typical); 0 switches
    /// it off (default).
    pub density_diffusion: f64,
    /// Antuono et al.'s (2010) correction of the density diffusion: the renormalised density
    /// gradients' linear part is taken out of each pair's difference, so that a linear density
    /// field is not diffused where the kernel is truncated or the particles disordered (walls,
    /// the axis, free surfaces; Molteni & Colagrossi's form diffuses it there). Off by default.
    pub density_diffusion_correction: bool,
    /// The area floor of the r-z fluid rings' coalescing (`super::coalescing`), in squares of the
    /// spacing the particles were laid at (the drivers that know it pass it:
    /// `Simulation::coalesce_if_due`); 0 switches it off (default). At 0.3 `impinging-jet`
    /// takes 3-4x fewer steps with the wall's load within 3 %, but its pressure integral at the
    /// wall 10-25 % low (verification/README.md).
    pub ring_coalescing: f64,
    /// The area ceiling of the r-z fluid rings' splitting (`super::coalescing`), in squares of
    /// the spacing the particles were laid at; 0 switches it off (default). At 1.2 the rings in
    /// `impinging-jet`'s corner of the axis and the wall keep h at 1.1-1.2 dx (1.6-1.7 dx without;
    /// R / dx = 16, 32); its effect on the stagnation pressure is within the axis noise so far
    /// (verification/README.md). Mirror planes only: see the module.
    pub ring_splitting: f64,
    /// The fluids' axis floor in r-z, in widths of the ring's cross-section sqrt(A) (A = m / eta,
    /// the particle's area): a fluid ring whose centre comes closer to the axis than this is
    /// reflected back outside it (the axis in `super::geometry`). 0.5 (default): an annulus of that
    /// width touches the axis when its centre is half a width away, and cannot come nearer.
    /// 0 reflects only rings that cross the axis. Solids keep their shape by their strength and
    /// are reflected at the axis only.
    pub axis_floor: f64,
    /// Courant number of the signal-speed limit dt <= cfl h / (c + abs(v) + viscous terms) [-].
    pub cfl: f64,
    /// Factor of the acceleration limit dt <= force_cfl sqrt(h / abs(a)) [-].
    pub force_cfl: f64,
    /// XSPH epsilon; 0 switches it off (default).
    pub xsph_epsilon: f64,
    /// Artificial-stress epsilon (Monaghan 2000, 0.3 typical); 0 switches it off (default).
    pub artificial_stress_epsilon: f64,
    /// Kernel-gradient correction of the solids' velocity gradient (off by default).
    pub gradient_correction: bool,
    /// The run fails when dt falls below this [s].
    pub dt_floor_s: f64,
    /// Planar (default) or axisymmetric; a scene sets it from `run.dimension`, not from
    /// `[numerics]`.
    #[serde(skip)]
    pub geometry: Geometry,
}

impl Default for SphSettings {
    fn default() -> Self {
        Self {
            kernel: KernelKind::CubicSpline,
            density: DensityMethod::Continuity,
            smoothing_factor: 1.3,
            viscosity_alpha: 1.0,
            viscosity_beta: 2.0,
            viscosity: ViscosityForm::Fixed,
            viscosity_alpha_min: 0.25,
            viscosity_decay: 0.2,
            density_diffusion: 0.0,
            density_diffusion_correction: false,
            ring_coalescing: 0.0,
            ring_splitting: 0.0,
            axis_floor: 0.5,
            cfl: 0.3,
            force_cfl: 0.25,
            xsph_epsilon: 0.0,
            artificial_stress_epsilon: 0.0,
            gradient_correction: false,
            dt_floor_s: 1e-15,
            geometry: Geometry::Planar,
        }
    }
}

impl SphSettings {
    /// Checks the values a simulation cannot run with, each against its range and the reason
    /// for it.
    pub fn check(&self) -> Result<(), SphError> {
        let within =
            |name: &'static str, value: f64, range: std::ops::RangeInclusive<f64>, reason| {
                if range.contains(&value) {
                    Ok(())
                } else {
                    Err(SphError::InvalidSetting {
                        name,
                        value,
                        reason,
                    })
                }
            };
        let positive = |name, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(SphError::InvalidSetting {
                    name,
                    value,
                    reason: "must be finite and positive",
                })
            }
        };
        let not_negative = |name, value: f64| {
            within(
                name,
                value,
                0.0..=f64::MAX,
                "must be finite and not negative",
            )
        };
        // Neighbours grow as (h/dx)^D: beyond 3 the pair loop's cost and memory explode without
        // a gain in accuracy (the usual range is 1.2-2).
        within(
            "smoothing_factor",
            self.smoothing_factor,
            0.5..=3.0,
            "must lie in [0.5, 3] (h in spacings)",
        )?;
        // The explicit integrator's signal and force limits: beyond 1 a wave crosses a particle
        // in one step.
        within(
            "cfl",
            self.cfl,
            f64::MIN_POSITIVE..=1.0,
            "must lie in (0, 1]",
        )?;
        within(
            "force_cfl",
            self.force_cfl,
            f64::MIN_POSITIVE..=1.0,
            "must lie in (0, 1]",
        )?;
        positive("dt_floor_s", self.dt_floor_s)?;
        not_negative("viscosity_alpha", self.viscosity_alpha)?;
        not_negative("viscosity_beta", self.viscosity_beta)?;
        // The floor matters only to the switch (a fixed alpha below it is no contradiction).
        if self.viscosity == ViscosityForm::Switch {
            within(
                "viscosity_alpha_min",
                self.viscosity_alpha_min,
                0.0..=self.viscosity_alpha,
                "must lie between 0 and viscosity_alpha",
            )?;
        } else {
            not_negative("viscosity_alpha_min", self.viscosity_alpha_min)?;
        }
        positive("viscosity_decay", self.viscosity_decay)?;
        // Monaghan's XSPH average moves a particle with at most its neighbours' mean velocity.
        within(
            "xsph_epsilon",
            self.xsph_epsilon,
            0.0..=1.0,
            "must lie in [0, 1]",
        )?;
        not_negative("artificial_stress_epsilon", self.artificial_stress_epsilon)?;
        // The diffusion delta h c is explicit: stable while delta * cfl stays below about 0.5
        // (the usual value is 0.1, Molteni & Colagrossi 2009).
        within(
            "density_diffusion",
            self.density_diffusion,
            0.0..=1.0,
            "must lie in [0, 1]",
        )?;
        // Two rings below the floor merge into at most twice its area: at most one spacing^2.
        within(
            "ring_coalescing",
            self.ring_coalescing,
            0.0..=0.5,
            "must lie in [0, 0.5] (squares of the spacing)",
        )?;
        // A ring split in two leaves halves above half the ceiling, so a ceiling of at least one
        // spacing^2 keeps them above any coalescing floor (at most 0.5): no split is merged back.
        if self.ring_splitting != 0.0 {
            within(
                "ring_splitting",
                self.ring_splitting,
                1.0..=4.0,
                "must be 0 or lie in [1, 4] (squares of the spacing)",
            )?;
        }
        // Beyond half a width the floor would hold off the axis a ring whose annulus fits.
        within(
            "axis_floor",
            self.axis_floor,
            0.0..=0.5,
            "must lie in [0, 0.5] (widths of the ring's cross-section)",
        )?;
        Ok(())
    }
}
