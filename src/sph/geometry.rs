//! The geometry of a simulation: planar (1-, 2- or 3-D Cartesian) or axisymmetric (2-D r-z).
//!
//! Axisymmetric SPH after Petschek & Libersky (1993, J. Comput. Phys. 109:76) and Johnson,
//! Stryk & Beissel (1996, CMAME 139:347) for materials with strength; the equations below are
//! written out here from the cylindrical balance laws. A particle at (r, z) = (x[0], x[1])
//! stands for a ring: its mass is the ring's, m = 2 pi r rho A (A its area in the r-z plane), and
//! the planar 2-D kernel sums run over the areal density eta = 2 pi r rho, so that
//! m_j / eta_j = A_j is the particle's area. With T = sigma / rho, grad W the planar kernel
//! gradient in (r, z), and the cylindrical equations of motion
//! dv_r/dt = (1/rho) (d sigma_rr/dr + d sigma_rz/dz + (sigma_rr - sigma_tt) / r),
//! dv_z/dt = (1/rho) (d sigma_rz/dr + d sigma_zz/dz + sigma_rz / r), a pair of rings takes one of
//! two forms.
//!
//! Two rings of one fluid: the areal form, the planar pair loop on (eta, sigma / (rho eta)):
//!
//! - (F0) dv_i/dt = sum_j m_j (T_i / eta_i + T_j / eta_j) grad_i W_ij + viscosity, the estimate of
//!   (1/eta) div(2 pi r sigma) = (1/rho) div_rz(sigma) + sigma e_r / (rho r);
//! - (F1) d rho_i/dt = sum_j m_j / (2 pi r_i) v_ij . grad_i W_ij - rho_i v_r,i / r_i over the
//!   neighbours of its own fluid, the rate of the areal summation over 2 pi r_i, and the hoop
//!   rate; a neighbour of another material counts by its area, mu_j = rho_i A_j (the multiphase
//!   continuity of Colagrossi & Landrini), the weight the pressure work of (A3) is conjugate to:
//!   weighed by its mass, the rock's motion drove the water's density at the contact on the
//!   axis beyond its EOS (`impinging-jet`, elastic block);
//! - (F2) de_i/dt = -1/2 sum_j m_j v_ij . (T_i / eta_i + T_j / eta_j) grad_i W_ij, pair-symmetric.
//!
//! Every other pair (a solid with its own material, and any two materials): the volume form
//! (Colagrossi & Landrini 2003, J. Comput. Phys. 191:448) of (1 / (rho r)) div_rz(r sigma),
//! work-conjugate to the solid's strain rate (Bonet & Lok 1999, CMAME 180:97):
//!
//! - (A0) dv_i/dt = sum_j m_j (T~_i / eta_j + T~_j / eta_i) grad_i W_ij + viscosity
//!   = (1 / (rho_i r_i)) sum_j A_j (r_i sigma~_i + r_j sigma~_j) grad_i W_ij + ..., with
//!   T~ = T for one material and -p / rho I for two: a frictionless contact, whose work is done
//!   through the pressure alone, so that the deviator may see the same-material strain rate;
//! - (A2) d rho_i/dt = sum_j mu_j v_ij . grad_i W_ij - rho_i v_r,i / r_i for a solid i, with
//!   mu_j = m_j / (2 pi |r_j|) = rho_j A_j the ring's mass per radian and radius for a neighbour
//!   of the same material: the rate of the planar summation sum_j mu_j W_ij (rho is even across
//!   the axis, so this sum has no kink there), and the hoop rate. A neighbour of another
//!   material does not count: a solid's density follows its own body's motion, as its strain
//!   rate does (the plane does the same since 2026-12-24, `super::forces`). Counted by its area (the fluid's form, F1), a fluid spreading over the rock
//!   compressed the rock's top row: the planar sum over the fluid reads the fluid's
//!   dv_r/dr + dv_z/dz = -v_r / r, whose hoop part the solid's own hoop rate (its own v_r,
//!   about 0) does not cancel. Measured in `impinging-jet` (elastic block, R / dx = 8): the top
//!   row's pressure stood at 1.0-2.6 times the stagnation pressure and its traction integral at
//!   2.1-2.2 times the jet's momentum flux; without the fluid in its continuity, 1.01 (CO2) and
//!   1.06 (water) times. The solid keeps its share of the contact's pressure work (A3), so energy
//!   stays exact; the solids' pressure is a function of density alone (elastic, HJC), so their
//!   e does not feed back;
//! - (A3) de_i/dt = -sum_j A_j v_ij . (T~_i grad_i W_ij), the stress power (sigma_i / rho_i) : D_i
//!   of the strain rate the force is conjugate to, one-sided (the viscosity and the artificial
//!   stress add their pair-symmetric shares, as in (F2)).
//!
//! For both, the hoop terms per particle:
//!
//! - (A1) dv_r,i/dt += -sigma_tt,i N_i / (rho_i r_i) and de_i/dt += sigma_tt,i v_r,i N_i / (rho_i r_i),
//!
//! with sigma_tt = S_tt - p, the deviator's third diagonal component, and
//! N_i = sum_j A_j (|r_j| - r_i) dW_ij/dr_i the lattice's radial moment (1.01 in the interior
//! of a lattice with h = 1.3 dx, 0.45 in the innermost ring): the hoop force in the pair
//! loop's own discrete 1/r, so that a uniform stress is in exact equilibrium on a uniform
//! lattice (the pair sum of a uniform stress is -sigma N / (rho r) there; in the volume form
//! whatever the densities). The |r_j| matters within 2h of the axis: an axis ghost at -r_k is
//! the ring r_k itself, its mass and areal density that ring's, and the moment sees the same;
//! measured on a gas at rest in a closed cylinder, the density drift at the axis is 1e-12 with
//! it. The strain rate the solids see is the same-material velocity gradient
//! L_i = sum_j A_j (v_j - v_i) (x) grad_i W_ij with the hoop component D_tt = v_r / r.
//! A ring with N_i = 0 (no neighbour off its own radius: a splash ring flying alone) has no
//! hoop force or work, and its continuity leaves the hoop rate out too: the kernel cannot see
//! its cross-section thicken as it contracts, and the rate alone crushed a free CO2 ring flying
//! toward the axis to twice its density and 117 GPa (a round jet on rock at 1.4 mm, whose time
//! step then stalled the run).
//! h follows the particle's area: h = smoothing_factor sqrt(m / eta).
//!
//! Why two forms (tools/rz-stability/ holds the linearised model of the operators): with the
//! areal form for every pair, a solid's strain rate was not the one the force does work through,
//! and a stress-free elastic lattice had a mode growing at 0.1 c_L / dx in the innermost ring
//! (an elastic block under a jet broke down at the axis, and the rock failed along it); the
//! areal divergence of a stagnation flow (k r / 2, -k z) errs by +0.20 k at r = dx/2. The volume
//! form is conjugate (no growth in the model) and its divergence errs by -0.005 k in every ring.
//! For fluids it was measured worse: in `impinging-jet` the fluid's pressure in the innermost
//! rings at the wall rose to several times the stagnation value (5.7 against 0.06 of it with the
//! fixed viscosity), and with the volume form's continuity rho_i A_j the spherical Noh shock
//! over-compressed (plateau 82 against 64). A fluid has no deviator for the conjugacy to act on,
//! so it keeps the areal form and its known axis error. The remainders: in (A2) a neighbour
//! weighs mu_j = rho_j A_j where the force's conjugate weighs it rho_i A_j (they agree where
//! neighbours share a density; the mass weighting keeps a shock's jump); and the hoop rate of the
//! continuity and of the deviator is the continuum v_r / r, the force's and the energy's
//! N v_r / r, which differ in the two innermost rings only (N = 0.45, 0.96): the continuum rate
//! keeps the divergence right to the axis, the factor N a uniform state at rest, and the energy
//! carries the force's N so that it stays exact. Where N = 0 (an isolated ring, above) the
//! continuity has no hoop rate either, so the work balance's remainder there is the deviator's,
//! -(m / rho) S_tt v_r / r. The rule is a step: a ring with one neighbour grazing its kernel
//! (N just above 0) keeps the full hoop rate while its force carries N of it. With the kernel-gradient correction switched
//! on, the solid's corrected L is no longer the (A3) conjugate; conservation holds still.
//!
//! What holds exactly: the z-momentum sum_i m_i v_z,i (the pair forces are antisymmetric, the
//! axis ghosts' forces cancel in z, and the hoop term has no z component), and the total energy
//! sum_i m_i (v_i^2 / 2 + e_i) ((F2) and (A3) are the work of (F0) and (A0) pair by pair, axis
//! ghosts included, and the hoop energy is the work of the hoop force); both are tested to
//! round-off in a closed system, and the work balance of a solid's strain rates against the
//! force (the sum of m v . a and (m / rho) sigma : D) is tested to round-off, on rings of one
//! density, up to the stated hoop remainder. The r-momentum is not conserved: the hoop stress is
//! an external force in the r-z plane, as it is for the ring.
//!
//! The axis: a mirror plane r = 0 (free slip) is added to the simulation's mirrors, whose ghosts
//! are the reflected particles (r -> -r, v_r -> -v_r, sigma_rz -> -sigma_rz, eta kept), the
//! axis treatment of Petschek & Libersky; a particle that drifts across the axis is the same
//! ring seen from the other side, and is reflected back. A fluid ring is reflected already
//! where its centre comes within `axis_floor` (default half) of its cross-section's width
//! sqrt(A) of the axis: an annulus that wide touches the axis there. Without it a ring with
//! few neighbours at the corner of the axis and a mirror plane can be pushed onto the axis,
//! where its area, h and the 1/r terms grow without bound (spherical Noh at 1/dx = 200 stopped
//! at t = 0.39 on a ring at r = 0.03 dx whose density went through zero). LLNL Spheral's r-z
//! hydro after García-Senz (its `SPHHydroBaseGSRZ`) puts a point that comes within half a
//! particle spacing (h over its points per h) of the axis back as far outside, its position
//! only; here the radial velocity is turned outward too. Solids, whose strength holds
//! their shape, are reflected at the axis itself. The kernel estimate's error near the
//! axis (the 1/r terms and the one-sided sums within 2h of it) is the known weakness of r-z SPH;
//! the verification cases measure it separately.

use super::solver::Simulation;
use nalgebra::SVector;
use rayon::prelude::*;

/// The geometry of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Geometry {
    /// Cartesian in D dimensions (in 2-D: per unit thickness of a plane).
    #[default]
    Planar,
    /// Rotationally symmetric about the axis x[0] = 0 of a 2-D simulation in (r, z): particles
    /// are rings, masses the rings' [kg].
    Axisymmetric,
}

/// Distance from the axis of an axisymmetric particle [m].
pub fn ring_radius_m<const D: usize>(x: &SVector<f64, D>) -> f64 {
    x[0].abs()
}

impl Geometry {
    /// The density the pair loop sums: rho itself, or the areal density 2 pi r rho [kg/m^2] of
    /// an axisymmetric particle at `x`.
    pub fn pair_density<const D: usize>(self, x: &SVector<f64, D>, density_kg_m3: f64) -> f64 {
        match self {
            Geometry::Planar => density_kg_m3,
            Geometry::Axisymmetric => std::f64::consts::TAU * ring_radius_m(x) * density_kg_m3,
        }
    }

    /// The density rho [kg/m^3] of a particle at `x` whose pair density is `pair_density`: the
    /// inverse of [`Geometry::pair_density`].
    pub fn volume_density<const D: usize>(self, x: &SVector<f64, D>, pair_density: f64) -> f64 {
        match self {
            Geometry::Planar => pair_density,
            Geometry::Axisymmetric => pair_density / (std::f64::consts::TAU * ring_radius_m(x)),
        }
    }

    /// The mass of a particle of density `density_kg_m3` and cell size `cell_m` (its length,
    /// area or volume in D dimensions) at `x`: rho dx^D, or the ring's 2 pi r rho dx^2 [kg].
    pub fn cell_mass_kg<const D: usize>(
        self,
        x: &SVector<f64, D>,
        density_kg_m3: f64,
        cell_m: f64,
    ) -> f64 {
        self.pair_density(x, density_kg_m3) * cell_m.powi(D as i32)
    }
}

impl Geometry {
    /// Brings an axisymmetric particle that drifted closer to the axis than `floor_m` back
    /// outside it, as far as it went in, and turns its radial velocity outward (|v_r|): the ring
    /// it stands for meets its own mirror image there. At `floor_m` = 0, a particle that crossed
    /// the axis is the same ring seen from the other side: r -> -r, v_r -> -v_r. Planar
    /// particles are untouched.
    pub(super) fn keep_off_axis<const D: usize>(
        self,
        x: &mut SVector<f64, D>,
        v: &mut SVector<f64, D>,
        floor_m: f64,
    ) {
        if self != Geometry::Axisymmetric {
            return;
        }
        if floor_m > 0.0 && x[0] < floor_m {
            x[0] = 2.0 * floor_m - x[0];
            v[0] = v[0].abs();
        } else if x[0] < 0.0 {
            x[0] = -x[0];
            v[0] = -v[0];
        }
    }

    /// The hoop strain rate D_tt = v_r / r of an axisymmetric particle [1/s].
    pub(super) fn hoop_strain_rate<const D: usize>(
        x: &SVector<f64, D>,
        v: &SVector<f64, D>,
    ) -> f64 {
        v[0] / ring_radius_m(x)
    }
}

impl<const D: usize> Simulation<D> {
    /// The axisymmetric hoop terms (A1) and the hoop rate of (F1) and (A2) of the module notes,
    /// added to the pair loop's rates of every real particle; nothing in the planar geometry.
    pub(super) fn add_hoop_terms(&mut self) {
        if self.settings.geometry != Geometry::Axisymmetric {
            return;
        }
        let p = &self.particles;
        self.rates.par_iter_mut().enumerate().for_each(|(i, rate)| {
            let x = &p.position_m[i];
            let rho = p.density_kg_m3[i];
            let r = ring_radius_m(x);
            let v_r = p.velocity_m_s[i][0];
            let hoop_stress = p.deviator_pa[i][(2, 2)] - p.pressure_pa[i];
            // A ring with no neighbour off its own radius (N = 0: an isolated splash ring) has
            // no hoop force or work; its density leaves the hoop rate out with them, as the
            // kernel cannot see its cross-section thicken as it contracts (with the rate, a free
            // CO2 ring flying at 62 m/s toward the axis reached twice its density and 117 GPa
            // in 30 us, and its sound speed stalled the run).
            if rate.radial_moment != 0.0 {
                rate.density_rate_kg_m3_s -= rho * v_r / r;
            }
            // The hoop term in the pair loop's own discrete 1/r (the radial moment over r, 1 / r
            // in the continuum), so that a uniform stress is in exact equilibrium.
            let inverse_radius = rate.radial_moment / r;
            rate.acceleration_m_s2[0] -= hoop_stress / rho * inverse_radius;
            rate.energy_rate_w_kg += hoop_stress * v_r / rho * inverse_radius;
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::ideal_gas::IdealGas;
    use crate::kernel::Kernel;
    use crate::material::elastic::LinearElastic;
    use crate::sph::model::{FluidModel, MaterialModel, SolidModel};
    use crate::sph::particles::Particles;
    use crate::sph::settings::SphSettings;
    use crate::sph::SphError;
    use proptest::prelude::*;

    #[test]
    fn a_ring_inside_the_floor_is_put_back_as_far_outside_it_and_turned_outward() {
        let g = Geometry::Axisymmetric;
        let (mut x, mut v) = (SVector::from([0.1, 2.0]), SVector::from([-3.0, 1.0]));
        g.keep_off_axis(&mut x, &mut v, 0.25);
        assert_eq!(
            (x, v),
            (SVector::from([0.4, 2.0]), SVector::from([3.0, 1.0]))
        );
        // Outside the floor nothing changes; an outward ring inside it keeps its velocity.
        g.keep_off_axis(&mut x, &mut v, 0.25);
        assert_eq!(
            (x, v),
            (SVector::from([0.4, 2.0]), SVector::from([3.0, 1.0]))
        );
        let (mut x, mut v) = (SVector::from([0.125, 0.0]), SVector::from([1.0, 0.0]));
        g.keep_off_axis(&mut x, &mut v, 0.25);
        assert_eq!((x[0], v[0]), (0.375, 1.0));
        // At floor 0 a ring across the axis is the same ring seen from the other side.
        let (mut x, mut v) = (SVector::from([-0.1, 0.0]), SVector::from([-1.0, 0.0]));
        g.keep_off_axis(&mut x, &mut v, 0.0);
        assert_eq!((x[0], v[0]), (0.1, 1.0));
        let (mut x, mut v) = (SVector::from([-0.1, 0.0]), SVector::from([0.5, 0.0]));
        g.keep_off_axis(&mut x, &mut v, 0.0);
        assert_eq!((x[0], v[0]), (0.1, -0.5));
        // Planar particles are untouched.
        let (mut x, mut v) = (SVector::from([-0.1, 0.0]), SVector::from([-1.0, 0.0]));
        Geometry::Planar.keep_off_axis(&mut x, &mut v, 0.25);
        assert_eq!((x[0], v[0]), (-0.1, -1.0));
    }

    fn axisymmetric() -> SphSettings {
        SphSettings {
            geometry: Geometry::Axisymmetric,
            ..SphSettings::default()
        }
    }

    fn materials() -> Vec<Box<dyn MaterialModel<2>>> {
        vec![
            Box::new(FluidModel {
                eos: IdealGas::new(1.4).unwrap(),
                min_density_kg_m3: 0.0,
            }),
            Box::new(SolidModel::new(LinearElastic::new(1.0, 3.0, 1.0).unwrap())),
        ]
    }

    /// Sum of m a_z, the scale of its terms, sum of m (v.a + de/dt) and its scale, over the
    /// real particles at the current rates.
    fn balances(sim: &Simulation<2>) -> (f64, f64, f64, f64) {
        let p = &sim.particles;
        let (mut momentum, mut momentum_scale, mut power, mut power_scale) = (0.0, 0.0, 0.0, 0.0);
        for (i, r) in sim.rates.iter().enumerate() {
            let m = p.mass_kg[i];
            momentum += m * r.acceleration_m_s2[1];
            momentum_scale += (m * r.acceleration_m_s2[1]).abs();
            let kinetic = p.velocity_m_s[i].dot(&r.acceleration_m_s2);
            power += m * (kinetic + r.energy_rate_w_kg);
            power_scale += m * (kinetic.abs() + r.energy_rate_w_kg.abs());
        }
        (momentum, momentum_scale, power, power_scale)
    }

    proptest! {
        #![proptest_config(crate::testing::proptest_config(64))]
        #[test]
        fn the_rates_conserve_z_momentum_and_energy_to_round_off(
            points in prop::collection::vec(
                (0.01f64..1.0, 0.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, 0.5f64..2.0, 0u16..2),
                2..60,
            ),
        ) {
            // Random rings of gas and of an elastic solid (with a deviator whose hoop component
            // is set), mirrored on the axis, no other boundary: the pair forces, the axis ghosts
            // and the hoop terms together keep sum m a_z = 0 and sum m (v.a + de/dt) = 0.
            let mut p = Particles::default();
            for &(r, z, vr, vz, rho, material) in &points {
                let x = SVector::<f64, 2>::new(r, z);
                let mass = Geometry::Axisymmetric.cell_mass_kg(&x, rho, 0.1);
                p.push(x, SVector::<f64, 2>::new(vr, vz), mass, rho, 2.5, material);
                if material == 1 {
                    let last = p.len() - 1;
                    p.deviator_pa[last] = nalgebra::Matrix3::new(
                        vr, vz, 0.0, vz, -vr - 0.5 * rho, 0.0, 0.0, 0.0, 0.5 * rho,
                    );
                }
            }
            let sim = Simulation::new(p, materials(), axisymmetric(), vec![], vec![]).unwrap();
            let (momentum, momentum_scale, power, power_scale) = balances(&sim);
            prop_assert!(momentum.abs() <= 1e-12 * momentum_scale.max(1e-300), "{momentum} vs {momentum_scale}");
            prop_assert!(power.abs() <= 1e-12 * power_scale.max(1e-300), "{power} vs {power_scale}");
        }
    }

    proptest! {
        #![proptest_config(crate::testing::proptest_config(64))]
        #[test]
        fn the_strain_rates_do_the_work_of_the_force_up_to_the_hoop_remainder(
            points in prop::collection::vec(
                (0.01f64..1.0, 0.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
                2..60,
            ),
            rho in 0.5f64..2.0,
        ) {
            // Rule: without viscosity, the force's power sum m v . a and the stress power of the
            // strain rates the materials see, sum (m / rho) sigma : D (D_rr, D_rz, D_zz from the
            // solid's velocity gradient, D_tt = v_r / r, tr D = -(d rho/dt) / rho from the
            // continuity), cancel to round-off but for the stated hoop remainder
            // -sum (m / rho) sigma_tt (N - 1) v_r / r. The areal form this replaced missed by
            // about 10 % of the scale near the axis. (Changed after a result: the rule was
            // written for rings of gas and solid of random densities with the volume form for
            // every pair; that form over-compressed the Noh shock and spoilt the fluid's
            // stagnation pressure, so fluids keep the areal form and a solid's continuity weighs
            // by mass, conjugate where neighbours share a density: the rings here are solid and
            // share one. Changed again on 2026-12-24: a ring with no neighbour off its own
            // radius, N = 0, as two coincident rings, leaves the hoop rate out of its density
            // rate; the remainder there is the deviator's, -(m / rho) S_tt v_r / r.)
            let mut p = Particles::default();
            for &(r, z, vr, vz) in &points {
                let material = 1;
                let x = SVector::<f64, 2>::new(r, z);
                let mass = Geometry::Axisymmetric.cell_mass_kg(&x, rho, 0.1);
                p.push(x, SVector::<f64, 2>::new(vr, vz), mass, rho, 2.5, material);
                let last = p.len() - 1;
                p.deviator_pa[last] = nalgebra::Matrix3::new(
                    vr, vz, 0.0, vz, -vr - 0.5 * rho, 0.0, 0.0, 0.0, 0.5 * rho,
                );
            }
            let settings = SphSettings {
                viscosity_alpha: 0.0,
                viscosity_alpha_min: 0.0,
                viscosity_beta: 0.0,
                ..axisymmetric()
            };
            let sim = Simulation::new(p, materials(), settings, vec![], vec![]).unwrap();
            let p = &sim.particles;
            let (mut sum, mut scale) = (0.0, 0.0);
            for (i, rate) in sim.rates.iter().enumerate() {
                let (m, rho, pressure) = (p.mass_kg[i], p.density_kg_m3[i], p.pressure_pa[i]);
                let (x, v, s) = (&p.position_m[i], &p.velocity_m_s[i], &p.deviator_pa[i]);
                let force_power = m * v.dot(&rate.acceleration_m_s2);
                let l = &rate.velocity_gradient_per_s;
                let hoop_rate = Geometry::hoop_strain_rate(x, v);
                let deviator_power = s[(0, 0)] * l[(0, 0)]
                    + s[(0, 1)] * (l[(0, 1)] + l[(1, 0)])
                    + s[(1, 1)] * l[(1, 1)]
                    + s[(2, 2)] * hoop_rate;
                let pressure_power = pressure * rate.density_rate_kg_m3_s / rho;
                let stress_power = m / rho * (pressure_power + deviator_power);
                let hoop_stress = s[(2, 2)] - pressure;
                // A ring with N = 0 leaves the hoop rate out of its density rate too, so its
                // pressure does no hoop work, and only its deviator's is left over.
                let isolated_pressure = if rate.radial_moment == 0.0 { pressure } else { 0.0 };
                let remainder = m / rho
                    * (hoop_stress * (rate.radial_moment - 1.0) - isolated_pressure)
                    * hoop_rate;
                sum += force_power + stress_power + remainder;
                scale += force_power.abs() + stress_power.abs() + remainder.abs();
            }
            prop_assert!(sum.abs() <= 1e-12 * scale.max(1e-300), "{sum} vs {scale}");
        }
    }

    #[test]
    fn a_stagnation_flow_has_no_divergence_up_to_the_axis() {
        // v = (k r / 2, -k z) is divergence-free: d rho/dt = 0. Rule (written before the volume
        // form was run): |d rho/dt| / (rho k) < 0.01 in every ring of a solid 2h inside the
        // lattice's free edges, the two innermost included (the lattice's own normalisation errs
        // by 0.5 %; the areal form, which fluids keep, gives +0.20 in the innermost ring). A
        // free-slip wall at z = 0 continues the field exactly.
        let (dx, n, k) = (0.05, 16, 0.1);
        let mut p = Particles::default();
        for a in 0..n {
            for b in 0..n {
                let x = SVector::<f64, 2>::new((a as f64 + 0.5) * dx, (b as f64 + 0.5) * dx);
                let v = SVector::<f64, 2>::new(0.5 * k * x[0], -k * x[1]);
                let mass = Geometry::Axisymmetric.cell_mass_kg(&x, 1.0, dx);
                p.push(x, v, mass, 1.0, 2.5, 1);
            }
        }
        let wall = crate::sph::boundary::MirrorPlane {
            axis: 1,
            position_m: 0.0,
            material_above: true,
            kind: crate::sph::boundary::MirrorKind::FreeSlip,
        };
        let sim = Simulation::new(p, materials(), axisymmetric(), vec![wall], vec![]).unwrap();
        let reach = 2.0 * 1.3 * dx;
        let edge = n as f64 * dx - reach;
        let (mut innermost, mut checked) = (0, 0);
        for (i, x) in sim.particles.position_m.iter().enumerate() {
            if x[0] > edge || x[1] > edge {
                continue;
            }
            let rate = sim.rates[i].density_rate_kg_m3_s / (sim.particles.density_kg_m3[i] * k);
            assert!(rate.abs() < 0.01, "ring r = {} dx: {rate}", x[0] / dx);
            checked += 1;
            innermost += usize::from(x[0] < 2.0 * dx);
        }
        assert!(checked > 80 && innermost > 15, "{checked} {innermost}");
    }

    #[test]
    fn an_axisymmetric_run_is_bitwise_identical_on_one_and_two_threads() {
        // Gas converging on the axis above an elastic solid: every field after 20 steps.
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let (n, dx) = (24, 1.0 / 24.0);
                let mut p = Particles::default();
                for k in 0..n * n {
                    let x = SVector::<f64, 2>::new(
                        ((k % n) as f64 + 0.5) * dx,
                        ((k / n) as f64 + 0.5) * dx - 0.5,
                    );
                    let solid = x[1] < 0.0;
                    let rho = if solid { 1.0 } else { 0.5 };
                    let v = if solid { SVector::zeros() } else { -0.3 * x };
                    let mass = Geometry::Axisymmetric.cell_mass_kg(&x, rho, dx);
                    p.push(x, v, mass, rho, 2.5, u16::from(solid));
                }
                let mut sim =
                    Simulation::new(p, materials(), axisymmetric(), vec![], vec![]).unwrap();
                for _ in 0..20 {
                    sim.step(f64::INFINITY).unwrap();
                }
                let q = &sim.particles;
                let mut bits: Vec<u64> = Vec::new();
                for i in 0..q.len() {
                    bits.extend(q.position_m[i].iter().map(|x| x.to_bits()));
                    bits.extend(q.velocity_m_s[i].iter().map(|x| x.to_bits()));
                    bits.extend(q.deviator_pa[i].iter().map(|x| x.to_bits()));
                    bits.push(q.density_kg_m3[i].to_bits());
                    bits.push(q.energy_j_kg[i].to_bits());
                }
                bits
            })
        };
        assert_eq!(run(1), run(2));
    }

    #[test]
    fn a_ring_on_or_across_the_axis_is_refused_and_3d_is_not_axisymmetric() {
        let mut p = Particles::<2>::default();
        p.push(
            SVector::<f64, 2>::new(0.0, 0.5),
            SVector::zeros(),
            1.0,
            1.0,
            2.5,
            0,
        );
        let refused = Simulation::new(p, materials(), axisymmetric(), vec![], vec![]);
        assert!(matches!(
            refused.err(),
            Some(SphError::InvalidParticle { particle: 0, .. })
        ));
        let mut q = Particles::<3>::default();
        q.push(
            SVector::<f64, 3>::new(0.5, 0.5, 0.5),
            SVector::zeros(),
            1.0,
            1.0,
            2.5,
            0,
        );
        let gas: Vec<Box<dyn MaterialModel<3>>> = vec![Box::new(FluidModel {
            eos: IdealGas::new(1.4).unwrap(),
            min_density_kg_m3: 0.0,
        })];
        assert!(matches!(
            Simulation::new(q, gas, axisymmetric(), vec![], vec![]).err(),
            Some(SphError::AxisymmetricDimension { dimension: 3 })
        ));
    }

    #[test]
    fn an_isolated_ring_flying_toward_the_axis_keeps_its_density() {
        // A gas ring alone (no neighbour within 2h) moving inward: no hoop force, no hoop work,
        // and so no hoop compression; a second one, with a neighbour beside it, has its rate.
        let dx = 0.05;
        let mut p = Particles::default();
        let mass =
            Geometry::Axisymmetric.cell_mass_kg(&SVector::<f64, 2>::from([1.0, 1.0]), 1.0, dx);
        p.push(
            SVector::<f64, 2>::from([1.0, 1.0]),
            SVector::from([-3.0, 2.0]),
            mass,
            1.0,
            1.0,
            0,
        );
        for r in [1.0, 1.0 + dx] {
            let x = SVector::<f64, 2>::from([r, 3.0]);
            let mass = Geometry::Axisymmetric.cell_mass_kg(&x, 1.0, dx);
            p.push(x, SVector::from([-3.0, 0.0]), mass, 1.0, 1.0, 0);
        }
        let sim = Simulation::new(p, materials(), axisymmetric(), vec![], vec![]).unwrap();
        let alone = &sim.rates[0];
        assert_eq!(alone.radial_moment, 0.0);
        assert_eq!(alone.density_rate_kg_m3_s, 0.0);
        assert_eq!(alone.energy_rate_w_kg, 0.0);
        assert_eq!(alone.acceleration_m_s2, SVector::<f64, 2>::zeros());
        // The pair moves as one: only the hoop rate, 3 / r rho, is left of its density rate.
        let paired = sim.rates[1].density_rate_kg_m3_s;
        assert!((paired - 3.0).abs() < 1e-12, "{paired}");
    }

    #[test]
    fn a_uniform_radial_expansion_has_the_hoop_strain_rate_in_its_density_rate() {
        // v_r = k r, v_z = 0 in a solid cylinder: d rho/dt = -rho (dv_r/dr + v_r/r) = -2 k rho
        // and the deviator rate 2 G dev(diag(k, 0, k)). The planar kernel sums of the r-z
        // plane give dv_r/dr times the lattice's gradient normalisation N (computed below),
        // the volume form's areas A_j weighting the sum;
        // checked on the particles more than 2h from the axis and from the free surfaces.
        let (dx, n, k) = (0.05, 20, 0.1);
        let mut p = Particles::default();
        for a in 0..n {
            for b in 0..n {
                let x = SVector::<f64, 2>::new((a as f64 + 0.5) * dx, (b as f64 + 0.5) * dx);
                let mass = Geometry::Axisymmetric.cell_mass_kg(&x, 1.0, dx);
                p.push(x, SVector::<f64, 2>::new(k * x[0], 0.0), mass, 1.0, 0.0, 1);
            }
        }
        let sim = Simulation::new(p, materials(), axisymmetric(), vec![], vec![]).unwrap();
        let reach = 2.0 * 1.3 * dx;
        // The lattice's own gradient normalisation sum_j A (r_j - r_i) dW/dr_i at an interior
        // particle (1 in the continuum): the pair loop's divergence carries it.
        let kernel = SphSettings::default().kernel;
        let h = 1.3 * dx;
        let mut normalisation = 0.0;
        for a in -4i32..=4 {
            for b in -4i32..=4 {
                let offset = SVector::<f64, 2>::new(a as f64 * dx, b as f64 * dx);
                let grad = kernel.grad_w(&(-offset), h);
                normalisation += dx * dx * offset[0] * grad[0];
            }
        }
        let inner = |x: &SVector<f64, 2>| {
            x[0] > reach
                && x[0] < n as f64 * dx - reach
                && x[1] > reach
                && x[1] < n as f64 * dx - reach
        };
        let mut checked = 0;
        for i in (0..sim.particles.len()).filter(|&i| inner(&sim.particles.position_m[i])) {
            // d rho/dt = -rho (k N + k): the lattice's dv_r/dr, then the hoop rate v_r / r exactly.
            let rate = sim.rates[i].density_rate_kg_m3_s;
            let expected = -(k * normalisation + k);
            assert!(
                (rate / expected - 1.0).abs() < 1e-9,
                "particle {i}: {rate} vs {expected}"
            );
            // The deviator rate's hoop component 2 G (D_tt - tr D / 3), G = 1, with the
            // lattice's D_rr = k N and the exact D_tt = k.
            let hoop = sim.deviator_rate[i][(2, 2)];
            let expected = 2.0 * (k - (k * normalisation + k) / 3.0);
            assert!(
                (hoop / expected - 1.0).abs() < 1e-9,
                "particle {i}: {hoop} vs {expected}"
            );
            checked += 1;
        }
        assert!(checked > 100);
    }
}

#[cfg(test)]
mod uniform_state {
    use super::*;
    use crate::eos::ideal_gas::IdealGas;
    use crate::sph::boundary::{MirrorKind, MirrorPlane};
    use crate::sph::model::{FluidModel, MaterialModel};
    use crate::sph::particles::Particles;
    use crate::sph::settings::SphSettings;

    /// The largest speed over c and density deviation of a region.
    #[derive(Debug, Default, Clone, Copy)]
    struct Drift {
        speed: f64,
        density: f64,
    }

    /// Gas at rest at rho = 1, p = 1 in the closed cylinder r < 1, 0 < z < 1 (walls at z = 0,
    /// z = 1 and r = 1) of n x n rings, after 5 n steps (about 1.3 sound crossings of the
    /// radius): the drift within 2h of the axis and in the interior beyond it (2h from the walls).
    fn drift(n: usize) -> (Drift, Drift) {
        let gas = IdealGas::new(1.4).unwrap();
        let dx = 1.0 / n as f64;
        let mut p = Particles::<2>::default();
        for a in 0..n {
            for b in 0..n {
                let x = SVector::<f64, 2>::new((a as f64 + 0.5) * dx, (b as f64 + 0.5) * dx);
                let mass = Geometry::Axisymmetric.cell_mass_kg(&x, 1.0, dx);
                p.push(x, SVector::zeros(), mass, 1.0, gas.energy_j_kg(1.0, 1.0), 0);
            }
        }
        let wall = |axis: usize, position_m: f64, material_above: bool| MirrorPlane {
            axis,
            position_m,
            material_above,
            kind: MirrorKind::FreeSlip,
        };
        let materials: Vec<Box<dyn MaterialModel<2>>> = vec![Box::new(FluidModel {
            eos: gas,
            min_density_kg_m3: 0.0,
        })];
        let settings = SphSettings {
            geometry: Geometry::Axisymmetric,
            ..SphSettings::default()
        };
        let walls = vec![wall(1, 0.0, true), wall(1, 1.0, false), wall(0, 1.0, false)];
        let mut sim = Simulation::new(p, materials, settings, walls, vec![]).unwrap();
        for _ in 0..5 * n {
            sim.step(f64::INFINITY).unwrap();
        }
        let c = 1.4f64.sqrt();
        let p = &sim.particles;
        let (mut axis, mut interior) = (Drift::default(), Drift::default());
        for i in 0..p.len() {
            let (x, reach) = (p.position_m[i], 2.0 * p.smoothing_length_m[i]);
            if x[0] > 1.0 - reach || x[1] < reach || x[1] > 1.0 - reach {
                continue;
            }
            let region = if x[0] < reach {
                &mut axis
            } else {
                &mut interior
            };
            region.speed = region.speed.max(p.velocity_m_s[i].norm() / c);
            region.density = region.density.max((p.density_kg_m3[i] - 1.0).abs());
        }
        (axis, interior)
    }

    #[test]
    fn a_gas_at_rest_stays_at_rest_up_to_the_axis() {
        // Rule: the state stays at rest and uniform to round-off (1e-10 of c and of rho), at the
        // axis as in the interior: the pair sums see an axis ghost as the ring itself (mass and
        // radius |r|), and the hoop term's radial moment uses the same |r|, so a uniform stress
        // balances exactly on a uniform lattice. (Changed after a result: the rule was 1 % in the
        // interior and 10 % at the axis while the moment used the ghost's signed r, with which the
        // axis density drifted by 6.2 %; with |r| it stays at 1e-12.)
        let runs: Vec<(Drift, Drift)> = [10, 20, 40].into_iter().map(drift).collect();
        for (axis, interior) in &runs {
            for region in [axis, interior] {
                assert!(region.speed < 1e-10 && region.density < 1e-10, "{runs:?}");
            }
        }
    }
}
