//! The SPH pair loop: rates of density, velocity, energy and the velocity gradient.
//!
//! Monaghan (1992) Annu. Rev. Astron. Astrophys. 30:543, eqs. (2.7), (3.1) and (4.1)-(4.2);
//! for solids Libersky & Petschek (1991) and Gray, Monaghan & Swift (2001) CMAME 190:6641,
//! eqs. (2)-(8); the seed's eqs. (19)-(23). With sigma = -p I + S and A_ij the symmetric pair
//! tensor sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I (+ artificial stress):
//!
//! - d rho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij
//! - d v_i/dt   = sum_j m_j A_ij grad_i W_ij
//! - d e_i/dt   = -1/2 sum_j m_j (v_i - v_j) . A_ij grad_i W_ij
//! - L_i        = sum_j (m_j / rho_j) (v_j - v_i) (x) grad_i W_ij   (same-material neighbours)
//!
//! The energy rate is the pair-symmetric form, so total energy is conserved pair by pair. In
//! the axisymmetric geometry (`super::geometry`) the force and energy of two rings of one fluid
//! keep that form on the areal density (F0, F2), and every other pair takes the volume form
//! with its one-sided stress power (A0, A3); the viscosity and the artificial stress keep the
//! pair-symmetric form. The continuity there depends on the particle: a fluid's is (F1), over
//! all neighbours, and a solid's (A2), over those of its own material. Across two materials the
//! plane takes the same rules (since 2026-12-24): a fluid counts a neighbour of another material
//! by rho_i m_j / rho_j (Colagrossi & Landrini's multiphase form), a solid not at all, and a
//! crack face counts by rho_i m_j / rho_j as in r-z (it was m_j). Two solids of different
//! materials would therefore meet through the pair force alone, with neither density seeing the
//! other (in r-z as in the plane; no scene has two, and the summation density, which counts every
//! neighbour by m_j, does not follow these rules). Counted by
//! its mass, the jet arriving at 318 m/s compressed the HJC rock's top row by the fluid's motion,
//! not the rock's own, and HJC's compaction kept it: in the plane and the 3-D block the top row
//! stood at 2.6 times the axial stress of the row below it at 5 us and failed first, where r-z,
//! with these rules already, loaded both rows alike (`tests/contact.rs`).
//! Pi_ij is Monaghan's viscosity (alpha, beta) with alpha_ij the mean of the two particles'
//! alphas (the fixed `viscosity_alpha`, or the switch's, `super::viscosity_switch`) and beta
//! scaled with it; W_ij uses h_ij = (h_i + h_j)/2.
//!
//! Density diffusion (delta-SPH, Molteni & Colagrossi 2009, Comput. Phys. Commun. 180:861,
//! eq. 9), between fluid particles of one material, adds to the density rate
//! 2 delta h_ij c_ij sum_j (rho_j - rho_i) (x_j - x_i) . grad_i W_ij / |x_ij|^2 (m_j / rho_j):
//! a Laplacian of the density with coefficient delta h c, which damps the pressure noise of
//! the continuity form in a fast impact. It changes density without work, so the energy budget
//! is no longer exact (measured in `impinging-jet`). Fourtakas et al.'s (2019) hydrostatic
//! correction is for gravity, which these runs do not have. In r-z it diffuses rho itself
//! (not 2 pi r rho, which varies with r in a uniform state), with the area m_j / eta_j. With
//! `density_diffusion_correction` (Antuono et al. 2010, Comput. Phys. Commun. 181:532) the
//! difference rho_j - rho_i loses its linear part (x_j - x_i) . (<grad rho>_i + <grad rho>_j) / 2,
//! the renormalised gradients of `density_gradients`. The artificial
//! stress of Monaghan (2000) J. Comput. Phys. 159:290 and Gray et al. (2001) adds
//! f_ij^n (R_i + R_j) to A_ij, f_ij = W(r_ij)/W(dp), where R_i opposes tensile principal stress.
//!
//! With the kernel-gradient correction (Randles & Libersky 1996, CMAME 139:375; Bonet & Lok 1999,
//! CMAME 180:97) the velocity gradient becomes L_i M_i^-T with the moment matrix
//! M_i = sum_j (m_j / rho_j) grad_i W_ij (x) (x_j - x_i), so that a linear velocity field has its
//! exact gradient even at a free surface. It corrects the strain rate only, which keeps the
//! momentum and energy equations pair-symmetric and conservative.
//!
//! Each pair is evaluated once and adds to both its particles' sums in an order the cell grid
//! fixes (`CellGrid::for_each_near_pair`): the result does not depend on the number of threads.

use super::dimension_root;
use super::geometry::{ring_radius_m, Geometry};
use super::neighbours::{CellGrid, PairSum};
use super::settings::{SphSettings, ViscosityForm};
use super::vec_bytes;
use crate::kernel::{Kernel, KernelKind, SUPPORT_OVER_H};
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;
use std::f64::consts::TAU;

/// The fields the pair loop reads, real particles and ghosts together in the cell grid's
/// order (so that neighbours lie close in memory, however the particles are numbered): the
/// positions and smoothing lengths on their own (the test of a candidate against the pair's
/// support reads only them), the rest of a particle together, so that a neighbour's fields come
/// in a few cache lines.
#[derive(Debug, Clone, Default)]
pub struct PairFields<const D: usize> {
    /// Position [m].
    pub position_m: Vec<SVector<f64, D>>,
    /// Smoothing length h [m], one per position.
    pub smoothing_length_m: Vec<f64>,
    /// The other fields, one entry per position.
    pub particle: Vec<PairParticle<D>>,
    /// Artificial stress R / (rho rho_pair), rho_pair the summed density of `PairParticle`, one
    /// per position; empty unless switched on.
    pub artificial_stress: Vec<SMatrix<f64, D, D>>,
    /// The renormalised gradient of the (volume) density [kg/m^4], one per position, for the
    /// corrected density diffusion (`density_gradients`); empty unless that is on.
    pub density_gradient: Vec<SVector<f64, D>>,
    /// The entry of each real particle.
    pub entry_of_particle: Vec<u32>,
    /// The cell grid over the entries, numbered as they are.
    pub grid: CellGrid<D>,
    /// Whether any entry is a cracked solid (`PairParticle::cracked`).
    pub any_cracked: bool,
    /// The positions as made, before the cell ordering (a buffer kept between builds).
    pub(super) unordered_positions: Vec<SVector<f64, D>>,
    /// The smoothing lengths as made, likewise.
    pub(super) unordered_smoothing_lengths: Vec<f64>,
}

/// One particle's fields in the pair loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairParticle<const D: usize> {
    /// Velocity [m/s].
    pub velocity_m_s: SVector<f64, D>,
    /// The stress term T of the momentum equation: sigma / rho^2 in the planar geometry
    /// [Pa m^6/kg^2], sigma / rho in the axisymmetric one [Pa m^3/kg] (D x D block of the
    /// Cauchy stress).
    pub stress_term: SMatrix<f64, D, D>,
    /// Mass [kg].
    pub mass_kg: f64,
    /// The density the pair loop sums: rho [kg/m^3], or in r-z the areal density
    /// eta = 2 pi r rho [kg/m^2].
    pub density_kg_m3: f64,
    /// The mass over the pair density, m / rho: the volume [m^3], or in r-z the area [m^2]
    /// (kept, so that the pair loop does not divide for it).
    pub volume_m3: f64,
    /// Sound speed [m/s].
    pub sound_speed_m_s: f64,
    /// The pressure term p / rho [Pa m^3/kg], which axisymmetric pairs of two materials
    /// exchange instead of the stress term.
    pub pressure_over_rho: f64,
    /// The alpha of the artificial viscosity the pair loop uses (fixed, or the switch's
    /// alpha times its shear limiter) [-].
    pub viscosity_alpha: f64,
    /// Material id.
    pub material: u16,
    /// Whether the entry is a real particle (not a mirror ghost), whose sums the pair loop
    /// takes.
    pub real: bool,
    /// Whether the particle's material carries deviatoric stress.
    pub solid: bool,
    /// Whether the particle is a solid cracked through (`MaterialModel::cracked`): a pair of
    /// solids with a cracked member is a crack face, which meets in compression only.
    pub cracked: bool,
}

impl<const D: usize> PairFields<D> {
    /// Number of real particles (the entries that are not ghosts).
    pub fn real_count(&self) -> usize {
        self.entry_of_particle.len()
    }

    /// Number of entries, real particles and ghosts together.
    pub fn len(&self) -> usize {
        self.position_m.len()
    }

    /// Whether there are no entries.
    pub fn is_empty(&self) -> bool {
        self.position_m.is_empty()
    }

    /// The mean smoothing length of entries i and j, h_ij [m].
    #[inline(always)]
    fn pair_smoothing_length_m(&self, i: usize, j: usize) -> f64 {
        0.5 * (self.smoothing_length_m[i] + self.smoothing_length_m[j])
    }

    /// The test whether an entry lies within the support of its mean smoothing length with
    /// entry i ([`within_support`], as the pair functions apply it), with i's values read once.
    #[inline(always)]
    fn within_support_of(&self, i: usize) -> impl Fn(usize) -> bool + '_ {
        let (x_i, h_i) = (self.position_m[i], self.smoothing_length_m[i]);
        move |j| {
            let r2 = (x_i - self.position_m[j]).norm_squared();
            within_support(r2, 0.5 * (h_i + self.smoothing_length_m[j]))
        }
    }

    /// Heap memory of the arrays and the grid [bytes].
    pub fn heap_bytes(&self) -> usize {
        vec_bytes(&self.position_m)
            + vec_bytes(&self.smoothing_length_m)
            + vec_bytes(&self.particle)
            + vec_bytes(&self.artificial_stress)
            + vec_bytes(&self.density_gradient)
            + vec_bytes(&self.entry_of_particle)
            + self.grid.heap_bytes()
            + vec_bytes(&self.unordered_positions)
            + vec_bytes(&self.unordered_smoothing_lengths)
    }
}

/// The rates of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates<const D: usize> {
    /// Acceleration dv/dt [m/s^2].
    pub acceleration_m_s2: SVector<f64, D>,
    /// Density rate d rho/dt [kg/(m^3 s)].
    pub density_rate_kg_m3_s: f64,
    /// Specific internal energy rate de/dt [W/kg].
    pub energy_rate_w_kg: f64,
    /// Velocity gradient dv_a/dx_b [1/s] (solids only; zero otherwise).
    pub velocity_gradient_per_s: SMatrix<f64, D, D>,
    /// XSPH velocity correction [m/s] (zero unless switched on).
    pub xsph_m_s: SVector<f64, D>,
    /// Largest |mu_ij| of the viscosity over neighbours, for the viscous time-step limit [m/s].
    pub max_viscous_mu_m_s: f64,
    /// The lattice's radial moment sum_j (m_j / rho_j) (|x_j,0| - x_i,0) dW_ij/dx_i,0 [-] (1 in the
    /// continuum), which the axisymmetric hoop terms use; 0 in the planar geometry. Used within
    /// the evaluation that computes it, so not kept in checkpoints.
    pub radial_moment: f64,
}

impl<const D: usize> Default for Rates<D> {
    fn default() -> Self {
        Self {
            acceleration_m_s2: SVector::zeros(),
            density_rate_kg_m3_s: 0.0,
            energy_rate_w_kg: 0.0,
            velocity_gradient_per_s: SMatrix::zeros(),
            xsph_m_s: SVector::zeros(),
            max_viscous_mu_m_s: 0.0,
            radial_moment: 0.0,
        }
    }
}

/// Whether a pair at squared distance `r2` [m^2] lies within the support of its mean
/// smoothing length `h` [m].
#[inline(always)]
fn within_support(r2: f64, h: f64) -> bool {
    let support = SUPPORT_OVER_H * h;
    r2 < support * support
}

/// Exponent n of the artificial-stress factor f_ij^n (Monaghan 2000, J. Comput. Phys. 159:290:
/// n = 4 with the kernel ratio at the mean spacing); an integer, so the pair loop multiplies
/// instead of calling pow (4 % of a jet scene's instructions).
const ARTIFICIAL_STRESS_EXPONENT: i32 = 4;

/// The pair loop's per-entry sums (its largest buffer), kept between evaluations: with the
/// moment matrix where an optional term (the kernel-gradient correction among them) can act,
/// without it otherwise (only one of the two is kept at a time).
#[derive(Debug, Clone, Default)]
pub struct PairScratch<const D: usize> {
    with_moment: Vec<PairSums<D, Moment<D>>>,
    lean: Vec<PairSums<D, NoMoment>>,
}

impl<const D: usize> PairScratch<D> {
    /// Heap memory [bytes].
    pub fn heap_bytes(&self) -> usize {
        vec_bytes(&self.with_moment) + vec_bytes(&self.lean)
    }
}

/// The running sum of the kernel-gradient correction's moment matrix ([`Moment`]), or nothing
/// ([`NoMoment`]): a run without the correction carries no D x D numbers per entry through the
/// pair loop (72 of a 3-D entry's 224 bytes).
trait MomentSum<const D: usize>: Copy + Default + Send + Sync {
    /// Subtracts a (x) b.
    fn subtract_outer(&mut self, a: &SVector<f64, D>, b: &SVector<f64, D>);
    /// Adds another sum.
    fn merge(&mut self, other: &Self);
    /// The matrix, where one is summed.
    fn matrix(&self) -> Option<&SMatrix<f64, D, D>>;
}

/// The moment matrix sum_j A_j grad_i W_ij (x) (x_j - x_i).
#[derive(Debug, Clone, Copy)]
struct Moment<const D: usize>(SMatrix<f64, D, D>);

impl<const D: usize> Default for Moment<D> {
    fn default() -> Self {
        Self(SMatrix::zeros())
    }
}

impl<const D: usize> MomentSum<D> for Moment<D> {
    #[inline(always)]
    fn subtract_outer(&mut self, a: &SVector<f64, D>, b: &SVector<f64, D>) {
        self.0 -= a * b.transpose();
    }
    fn merge(&mut self, other: &Self) {
        self.0 += other.0;
    }
    fn matrix(&self) -> Option<&SMatrix<f64, D, D>> {
        Some(&self.0)
    }
}

/// No moment matrix.
#[derive(Debug, Clone, Copy, Default)]
struct NoMoment;

impl<const D: usize> MomentSum<D> for NoMoment {
    #[inline(always)]
    fn subtract_outer(&mut self, _: &SVector<f64, D>, _: &SVector<f64, D>) {}
    fn merge(&mut self, _: &Self) {}
    fn matrix(&self) -> Option<&SMatrix<f64, D, D>> {
        None
    }
}

/// A particle's pair sums: its rates and, for the kernel-gradient correction, the moment matrix.
#[derive(Debug, Clone, Copy)]
struct PairSums<const D: usize, M> {
    rates: Rates<D>,
    moment: M,
}

impl<const D: usize, M: MomentSum<D>> PairSum for PairSums<D, M> {
    fn merge(&mut self, other: &Self) {
        let (a, b) = (&mut self.rates, &other.rates);
        a.acceleration_m_s2 += b.acceleration_m_s2;
        a.density_rate_kg_m3_s += b.density_rate_kg_m3_s;
        a.energy_rate_w_kg += b.energy_rate_w_kg;
        a.velocity_gradient_per_s += b.velocity_gradient_per_s;
        a.xsph_m_s += b.xsph_m_s;
        a.max_viscous_mu_m_s = a.max_viscous_mu_m_s.max(b.max_viscous_mu_m_s);
        a.radial_moment += b.radial_moment;
        self.moment.merge(&other.moment);
    }
}

impl<const D: usize, M: Default> Default for PairSums<D, M> {
    fn default() -> Self {
        Self {
            rates: Rates::default(),
            moment: M::default(),
        }
    }
}

/// What a pair's two sides share, computed once and seen from its first particle i: every
/// vector here changes sign when seen from j (r, grad_i W_ij = -grad_j W_ji, v_ij, the
/// symmetric pair force and the tractions), every scalar and outer product does not.
struct PairTerms<const D: usize> {
    r: SVector<f64, D>,
    r2: f64,
    h: f64,
    grad: SVector<f64, D>,
    vij: SVector<f64, D>,
    /// v_ij . r_ij [m^2/s]: negative while the pair approaches.
    approach: f64,
    c_mean: f64,
    /// -mu_ij while the pair approaches, else 0 [m/s].
    viscous_mu_m_s: f64,
    crack_face: bool,
    same_material: bool,
    /// The pair tensor's symmetric part (stresses and viscosity) times grad_i W_ij.
    force: SVector<f64, D>,
    /// The r-z volume form's tractions T_i grad_i W_ij and T_j grad_i W_ij (A0), else zero.
    tractions: [SVector<f64, D>; 2],
    /// v_ij (x) grad_i W_ij, where a side takes the velocity gradient, else zero.
    velocity_outer: SMatrix<f64, D, D>,
    /// W_ij where the XSPH correction or the artificial stress needs it.
    w: f64,
}

/// Rates of the real particles of `fields`, in the particles' order; ghosts are read, not
/// updated. `scratch` is a buffer kept between calls. Each pair is evaluated once
/// (`CellGrid::for_each_near_pair`): its shared terms, then each real side's share of them.
///
/// The loop is compiled for each geometry and for whether any optional term can act (the
/// artificial stress, XSPH, density diffusion, the kernel-gradient correction, a cracked
/// solid's crack faces), so that a run without them tests for none of them pair by pair (the
/// 3-D elastic cube: 18 % fewer instructions) and carries no moment matrix; the terms
/// themselves are the same code in every instance.
pub fn compute_rates<const D: usize>(
    fields: &PairFields<D>,
    settings: &SphSettings,
    rates: &mut Vec<Rates<D>>,
    scratch: &mut PairScratch<D>,
) {
    let optional_terms = settings.artificial_stress_epsilon > 0.0
        || settings.xsph_epsilon > 0.0
        || settings.density_diffusion > 0.0
        || settings.gradient_correction
        || fields.any_cracked;
    // One buffer at a time (the other is dropped, once, when a run's first crack switches).
    if optional_terms {
        scratch.lean = Vec::new();
    } else {
        scratch.with_moment = Vec::new();
    }
    let args = (fields, settings, rates);
    let (full, lean) = (&mut scratch.with_moment, &mut scratch.lean);
    match (settings.geometry, optional_terms) {
        (Geometry::Planar, false) => rates_of::<D, false, false, _>(args, lean),
        (Geometry::Planar, true) => rates_of::<D, false, true, _>(args, full),
        (Geometry::Axisymmetric, false) => rates_of::<D, true, false, _>(args, lean),
        (Geometry::Axisymmetric, true) => rates_of::<D, true, true, _>(args, full),
    }
}

/// The arguments of [`compute_rates`] but its buffer.
type RatesArgs<'a, const D: usize> = (&'a PairFields<D>, &'a SphSettings, &'a mut Vec<Rates<D>>);

/// [`compute_rates`] for one geometry (`AXI`: axisymmetric) and with (`OPTIONAL`) or without
/// the optional terms, summing into `sums`.
fn rates_of<const D: usize, const AXI: bool, const OPTIONAL: bool, M: MomentSum<D>>(
    (fields, settings, rates): RatesArgs<D>,
    sums: &mut Vec<PairSums<D, M>>,
) {
    let is_real = |k: usize| fields.particle[k].real;
    // The fields are numbered in the grid's cell order, so entry k's sum is sums[k].
    sums.resize(fields.len(), PairSums::default());
    sums.par_iter_mut()
        .with_min_len(1024)
        .for_each(|s| *s = PairSums::default());
    fields.grid.for_each_near_pair(
        sums,
        |i| fields.within_support_of(i),
        // Inlined into the grid's loop, so that its wide-vector instance compiles them too.
        #[inline(always)]
        |i, j| pair_terms::<D, AXI, OPTIONAL>(i, j, fields, settings, || is_real(i) || is_real(j)),
        #[inline(always)]
        |i, j, pair, sum_i, sum_j| {
            if is_real(i) {
                add_side::<D, AXI, OPTIONAL, M>(i, j, 1.0, pair, fields, settings, sum_i);
            }
            if is_real(j) {
                add_side::<D, AXI, OPTIONAL, M>(j, i, -1.0, pair, fields, settings, sum_j);
            }
        },
    );
    rates.resize(fields.real_count(), Rates::default());
    rates
        .par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, out)| {
            let k = fields.entry_of_particle[i] as usize;
            *out = finish(k, &sums[k], fields, settings)
        });
}

/// Whether particle k takes the velocity gradient: solids for their stress, switched fluids
/// for the switch.
#[inline]
fn wants_gradient<const D: usize>(p: &PairParticle<D>, settings: &SphSettings) -> bool {
    p.solid || settings.viscosity == ViscosityForm::Switch
}

/// The shared terms of pair (i, j), or None beyond the kernel's support or where `wanted`,
/// asked only within it, says no.
#[inline(always)]
fn pair_terms<const D: usize, const AXI: bool, const OPTIONAL: bool>(
    i: usize,
    j: usize,
    f: &PairFields<D>,
    settings: &SphSettings,
    wanted: impl FnOnce() -> bool,
) -> Option<PairTerms<D>> {
    let r = f.position_m[i] - f.position_m[j];
    let r2 = r.norm_squared();
    let (p_i, p_j) = (&f.particle[i], &f.particle[j]);
    let h = f.pair_smoothing_length_m(i, j);
    if !within_support(r2, h) || r2 == 0.0 || !wanted() {
        return None;
    }
    let kernel = settings.kernel;
    let grad = kernel.grad_w_at_distance(&r, r2.sqrt(), h);
    let vij = p_i.velocity_m_s - p_j.velocity_m_s;
    let approach = vij.dot(&r);
    let (rho_i, rho_j) = (p_i.density_kg_m3, p_j.density_kg_m3);
    let c_mean = 0.5 * (p_i.sound_speed_m_s + p_j.sound_speed_m_s);
    let (mut pi, mut viscous_mu_m_s) = (0.0, 0.0);
    if approach < 0.0 {
        let mu = h * approach / (r2 + 0.01 * h * h);
        let rho_mean = 0.5 * (rho_i + rho_j);
        let alpha = 0.5 * (p_i.viscosity_alpha + p_j.viscosity_alpha);
        // beta follows alpha's share of the fixed value (exactly beta in the fixed form).
        let beta = if alpha == settings.viscosity_alpha {
            // The fixed form's (and a switch at its ceiling): no division.
            settings.viscosity_beta
        } else if settings.viscosity_alpha > 0.0 {
            settings.viscosity_beta * (alpha / settings.viscosity_alpha)
        } else {
            settings.viscosity_beta
        };
        pi = (-alpha * c_mean * mu + beta * mu * mu) / rho_mean;
        viscous_mu_m_s = -mu;
    }
    // A crack face (two solids, one cracked through) is a contact: it transmits pressure,
    // never tension, and the intact side's strain does not see the debris moving away
    // (without this the kernel spreads a crack's opening over the particles next to it).
    let crack_face = OPTIONAL && p_i.solid && p_j.solid && (p_i.cracked || p_j.cracked);
    let same_material = p_j.material == p_i.material;
    let same_body = same_material && !crack_face;
    let axisymmetric = AXI;
    // The pair tensor: the planar stresses, or the r-z stresses of two rings of one fluid
    // in the areal form (F0), and the viscosity, with the pair-symmetric energy split; other
    // r-z pairs follow in the volume form (A0).
    let areal_pair = same_material && !p_i.solid && !p_j.solid;
    let mut tensor = match (axisymmetric, areal_pair) {
        (false, _) if crack_face => {
            // p / rho^2 of each side, compression only; planar pair densities are rho.
            let compression =
                |k: usize| f.particle[k].pressure_over_rho.max(0.0) / f.particle[k].density_kg_m3;
            SMatrix::<f64, D, D>::identity() * -(compression(i) + compression(j))
        }
        (false, _) => p_i.stress_term + p_j.stress_term,
        (true, true) => p_i.stress_term / rho_i + p_j.stress_term / rho_j,
        (true, false) => SMatrix::<f64, D, D>::zeros(),
    };
    for d in 0..D {
        tensor[(d, d)] -= pi;
    }
    let mut tractions = [SVector::<f64, D>::zeros(); 2];
    if axisymmetric && !areal_pair {
        // (A0): m_j (T_i / eta_j + T_j / eta_i) grad W, T = sigma / rho, whose stress power
        // is one-sided (A3); two materials (and crack faces) exchange their pressures only.
        let pressure = |k: usize| {
            let p = f.particle[k].pressure_over_rho;
            SMatrix::<f64, D, D>::identity() * -(if crack_face { p.max(0.0) } else { p })
        };
        for (traction, k) in tractions.iter_mut().zip([i, j]) {
            let t = if same_body {
                f.particle[k].stress_term
            } else {
                pressure(k)
            };
            *traction = t * grad;
        }
    }
    let gradient_wanted =
        same_body && (wants_gradient(p_i, settings) || wants_gradient(p_j, settings));
    let velocity_outer = if gradient_wanted {
        vij * grad.transpose()
    } else {
        SMatrix::zeros()
    };
    let w = if OPTIONAL && (settings.xsph_epsilon > 0.0 || settings.artificial_stress_epsilon > 0.0)
    {
        kernel.w(&r, h)
    } else {
        0.0
    };
    Some(PairTerms {
        r,
        r2,
        h,
        grad,
        vij,
        approach,
        c_mean,
        viscous_mu_m_s,
        crack_face,
        same_material,
        force: tensor * grad,
        tractions,
        velocity_outer,
        w,
    })
}

/// Adds neighbour j's share of `pair` to particle i's sums; `sign` is +1 where i is the
/// pair's first particle and -1 where it is the second (the odd terms change sign).
#[inline(always)]
fn add_side<const D: usize, const AXI: bool, const OPTIONAL: bool, M: MomentSum<D>>(
    i: usize,
    j: usize,
    sign: f64,
    pair: &PairTerms<D>,
    f: &PairFields<D>,
    settings: &SphSettings,
    sums: &mut PairSums<D, M>,
) {
    let out = &mut sums.rates;
    let (p_i, p_j) = (&f.particle[i], &f.particle[j]);
    let xi = f.position_m[i];
    let rho_i = p_i.density_kg_m3;
    let axisymmetric = AXI;
    let (grad, vij) = (pair.grad * sign, pair.vij * sign);
    let mj = p_j.mass_kg;
    let rho_j = p_j.density_kg_m3;
    let area_j = p_j.volume_m3;
    let same_body = pair.same_material && !pair.crack_face;
    // The continuity sum_j m_j v_ij . grad W. In every geometry a neighbour of another material
    // counts by rho_i A_j (A_j = m_j / eta_j, the volume in the plane) for a fluid i and not at
    // all for a solid i, one across a crack face by rho_i A_j; a neighbour of the same material
    // by m_j in the plane and in r-z (F1, A2) by m_j / (2 pi r_i) for a fluid i, m_j / (2 pi
    // |r_j|) for a solid i (the hoop rate is added per particle). A crack face counts while it closes or while i is still compressed (so a
    // face that opens lets i relax to zero pressure, never into tension): without the
    // second condition an opening face kept its compression and pushed on, pumping energy
    // into debris (`jet-temperature-sweep`: energy error 2.7 %, a splash past CO2's range).
    let opening_face = pair.crack_face && pair.approach >= 0.0 && p_i.pressure_over_rho <= 0.0;
    let continuity_weight = if opening_face {
        0.0
    } else if p_i.solid && !pair.same_material {
        // A solid's density follows its own body's motion alone (A2), as its strain rate does.
        0.0
    } else if !same_body {
        settings.geometry.volume_density(&xi, rho_i) * area_j
    } else if !axisymmetric {
        mj
    } else if p_i.solid {
        mj / (TAU * ring_radius_m(&f.position_m[j]))
    } else {
        mj / (TAU * xi[0])
    };
    // v_ij . grad_i W_ij is even under the swap.
    out.density_rate_kg_m3_s += continuity_weight * pair.vij.dot(&pair.grad);
    out.max_viscous_mu_m_s = out.max_viscous_mu_m_s.max(pair.viscous_mu_m_s);
    if OPTIONAL && settings.density_diffusion > 0.0 && !p_i.solid && pair.same_material {
        let rho_true_i = settings.geometry.volume_density(&xi, rho_i);
        let rho_true_j = settings.geometry.volume_density(&f.position_m[j], rho_j);
        let mut difference = rho_true_j - rho_true_i;
        if settings.density_diffusion_correction {
            // Less the linear part, (x_j - x_i) . (grad rho_i + grad rho_j) / 2.
            let to_j = f.position_m[j] - xi;
            difference -= 0.5 * to_j.dot(&(f.density_gradient[i] + f.density_gradient[j]));
        }
        out.density_rate_kg_m3_s += 2.0
            * settings.density_diffusion
            * pair.h
            * pair.c_mean
            * difference
            * (-pair.r.dot(&pair.grad))
            / pair.r2
            * area_j;
    }
    let mut force = pair.force * sign;
    if OPTIONAL && settings.artificial_stress_epsilon > 0.0 && !pair.crack_face {
        // f_ij^n with the spacing of j's area, as Gray et al. (2001) take it per particle.
        let mut at_spacing = SVector::<f64, D>::zeros();
        at_spacing[0] = dimension_root::<D>(area_j);
        let ratio = pair.w / settings.kernel.w(&at_spacing, pair.h);
        force += (f.artificial_stress[i] + f.artificial_stress[j])
            * ratio.powi(ARTIFICIAL_STRESS_EXPONENT)
            * grad;
    }
    out.acceleration_m_s2 += force * mj;
    out.energy_rate_w_kg -= 0.5 * mj * vij.dot(&force);
    if axisymmetric {
        // |r_j|: an axis ghost is the ring itself, its mass that of radius |r_j|, as the pair
        // sums see it; so a uniform stress balances up to the axis.
        let radial_offset = ring_radius_m(&f.position_m[j]) - xi[0];
        out.radial_moment += area_j * radial_offset * grad[0];
        let (first, second) = (pair.tractions[0] * sign, pair.tractions[1] * sign);
        let (traction_i, traction_j) = if sign > 0.0 {
            (first, second)
        } else {
            (second, first)
        };
        out.acceleration_m_s2 += traction_i * area_j + traction_j * (mj / rho_i);
        out.energy_rate_w_kg -= area_j * vij.dot(&traction_i);
    }
    if same_body && wants_gradient(p_i, settings) {
        // v_ij (x) grad_i W_ij is even under the swap, as is grad_i W_ij (x) r_ij.
        out.velocity_gradient_per_s -= pair.velocity_outer * area_j;
        if settings.gradient_correction {
            sums.moment.subtract_outer(&(pair.grad * area_j), &pair.r);
        }
    }
    if OPTIONAL && settings.xsph_epsilon > 0.0 {
        out.xsph_m_s -= vij * (settings.xsph_epsilon * mj / (0.5 * (rho_i + rho_j)) * pair.w);
    }
}

/// Particle i's rates from its pair sums: the velocity gradient corrected when asked for.
fn finish<const D: usize, M: MomentSum<D>>(
    i: usize,
    sums: &PairSums<D, M>,
    f: &PairFields<D>,
    settings: &SphSettings,
) -> Rates<D> {
    let mut out = sums.rates;
    if settings.gradient_correction && wants_gradient(&f.particle[i], settings) {
        // A near-singular moment matrix (too few same-material neighbours) keeps the raw gradient.
        if let Some(inverse) = sums.moment.matrix().and_then(|m| m.try_inverse()) {
            if inverse.iter().all(|x| x.is_finite()) {
                out.velocity_gradient_per_s *= inverse.transpose();
            }
        }
    }
    out
}

/// A fluid entry's sums for its renormalised density gradient: sum_j (rho_j - rho_i) grad_i W_ij A_j
/// and the moment matrix sum_j grad_i W_ij (x) (x_j - x_i) A_j.
#[derive(Debug, Clone, Copy)]
struct GradientSums<const D: usize> {
    difference: SVector<f64, D>,
    moment: SMatrix<f64, D, D>,
}

impl<const D: usize> Default for GradientSums<D> {
    fn default() -> Self {
        Self {
            difference: SVector::zeros(),
            moment: SMatrix::zeros(),
        }
    }
}

impl<const D: usize> PairSum for GradientSums<D> {
    fn merge(&mut self, other: &Self) {
        self.difference += other.difference;
        self.moment += other.moment;
    }
}

/// Fills `fields.density_gradient` with each entry's renormalised gradient of the volume density
/// (Antuono et al. 2010, Comput. Phys. Commun. 181:532; Randles & Libersky 1996):
/// M_i^-1 sum_j (rho_j - rho_i) grad_i W_ij A_j over the neighbours of its own fluid, with
/// M_i = sum_j grad_i W_ij (x) (x_j - x_i) A_j (A = m / rho_pair, the pair loop's volume or r-z
/// area), exact for a linear field however the neighbourhood is cut. Ghosts get their own (a
/// ghost's cut neighbourhood is what M corrects); solids, and an entry whose M is singular, zero.
pub fn density_gradients<const D: usize>(fields: &mut PairFields<D>, settings: &SphSettings) {
    let f = &*fields;
    let geometry = settings.geometry;
    let volume_density =
        |k: usize| geometry.volume_density(&f.position_m[k], f.particle[k].density_kg_m3);
    let mut sums = vec![GradientSums::<D>::default(); f.len()];
    f.grid.for_each_near_pair(
        &mut sums,
        |i| f.within_support_of(i),
        |i, j| {
            let (p_i, p_j) = (&f.particle[i], &f.particle[j]);
            if p_i.solid || p_j.material != p_i.material {
                return None;
            }
            let r = f.position_m[i] - f.position_m[j];
            let r2 = r.norm_squared();
            let h = f.pair_smoothing_length_m(i, j);
            if !within_support(r2, h) || r2 == 0.0 {
                return None;
            }
            let grad = settings.kernel.grad_w_at_distance(&r, r2.sqrt(), h);
            Some((grad, r, volume_density(j) - volume_density(i)))
        },
        |i, j, (grad, r, difference), sum_i, sum_j| {
            // Seen from j, grad W and x_i - x_j change sign, and so does the difference.
            let (area_i, area_j) = (f.particle[i].volume_m3, f.particle[j].volume_m3);
            let outer = grad * (-r).transpose();
            sum_i.difference += grad * (difference * area_j);
            sum_i.moment += outer * area_j;
            sum_j.difference += grad * (difference * area_i);
            sum_j.moment += outer * area_i;
        },
    );
    // Filled in place: the buffer is kept from one evaluation to the next.
    fields.density_gradient.clear();
    fields
        .density_gradient
        .par_extend(sums.par_iter().map(|s| match s.moment.try_inverse() {
            Some(inverse) if inverse.iter().all(|x| x.is_finite()) => inverse * s.difference,
            _ => SVector::zeros(),
        }));
}

/// Summation density rho_i = sum_j m_j W(x_i - x_j, h_ij) (self included) of the real
/// particles of `fields`, in the particles' order (Monaghan 1992 eq. 2.6), each pair evaluated
/// once.
pub fn sum_densities<const D: usize>(
    fields: &PairFields<D>,
    kernel: KernelKind,
    density: &mut [f64],
) {
    // The fields are numbered in the grid's cell order, so entry k's sum is sums[k].
    let mut sums = vec![0.0; fields.len()];
    fields.grid.for_each_pair(
        &mut sums,
        |i, j| {
            let r = fields.position_m[i] - fields.position_m[j];
            Some(kernel.w(&r, fields.pair_smoothing_length_m(i, j)))
        },
        |i, j, w, sum_i, sum_j| {
            *sum_i += fields.particle[j].mass_kg * w;
            *sum_j += fields.particle[i].mass_kg * w;
        },
    );
    density[..fields.real_count()]
        .par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, rho)| {
            let k = fields.entry_of_particle[i] as usize;
            let own = fields.particle[k].mass_kg
                * kernel.w(&SVector::<f64, D>::zeros(), fields.smoothing_length_m[k]);
            *rho = own + sums[k];
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::ideal_gas::IdealGas;
    use crate::material::elastic::LinearElastic;
    use crate::sph::boundary::{MirrorKind, MirrorPlane};
    use crate::sph::model::{FluidModel, MaterialModel, SolidModel};
    use crate::sph::particles::Particles;
    use crate::sph::settings::DensityMethod;
    use crate::sph::solver::Simulation;

    /// Adds pair (k, l)'s share to k's sums by the loop's instance with every optional term.
    fn gather<const AXI: bool>(
        k: usize,
        l: usize,
        f: &PairFields<2>,
        s: &SphSettings,
        sums: &mut PairSums<2, Moment<2>>,
    ) {
        if let Some(pair) = pair_terms::<2, AXI, true>(k, l, f, s, || true) {
            add_side::<2, AXI, true, Moment<2>>(k, l, 1.0, &pair, f, s, sums);
        }
    }

    /// Gas over an elastic solid on a jittered lattice (14^2 in 2-D, 7^3 in 3-D) with a
    /// swirling velocity, a mirror at the last axis' 0 (and in r-z the axis): pairs of one and
    /// of two materials, real and ghost.
    fn two_materials<const D: usize>(settings: SphSettings) -> Simulation<D> {
        let n: usize = if D == 3 { 7 } else { 14 };
        let dx = 1.0 / n as f64;
        let mut p = Particles::default();
        for k in 0..n.pow(D as u32) {
            let jitter = 0.15 * (((k * 7) % 11) as f64 / 11.0 - 0.5);
            let mut x = SVector::<f64, D>::zeros();
            for d in 0..D {
                let index = (k / n.pow(d as u32)) % n;
                x[d] = (index as f64 + 0.5 + if d == 0 { jitter } else { 0.0 }) * dx;
            }
            let top = x[D - 1];
            let solid = top < 0.4;
            let mut v = SVector::<f64, D>::zeros();
            v[0] = (3.0 * top).sin() * 0.2;
            v[1] = -(2.0 * x[0]).cos() * 0.2;
            if D == 3 {
                v[2] = x[1].sin() * 0.2;
            }
            let rho = if solid { 1.0 } else { 0.5 + 0.1 * x[0] };
            let mass = settings.geometry.cell_mass_kg(&x, rho, dx);
            p.push(x, v, mass, rho, 2.5, u16::from(solid));
        }
        let materials: Vec<Box<dyn MaterialModel<D>>> = vec![
            Box::new(FluidModel {
                eos: IdealGas::new(1.4).unwrap(),
                min_density_kg_m3: 0.0,
            }),
            Box::new(SolidModel::new(LinearElastic::new(1.0, 3.0, 1.0).unwrap())),
        ];
        let floor = MirrorPlane {
            axis: D - 1,
            position_m: 0.0,
            material_above: true,
            kind: MirrorKind::FreeSlip,
        };
        Simulation::new(p, materials, settings, vec![floor], vec![]).unwrap()
    }

    /// The option sets the pair-loop tests run: none; every optional term at once; the
    /// corrected density diffusion alone.
    fn option_sets(geometry: Geometry) -> [SphSettings; 3] {
        [
            SphSettings {
                geometry,
                ..SphSettings::default()
            },
            SphSettings {
                geometry,
                viscosity: ViscosityForm::Switch,
                density_diffusion: 0.1,
                xsph_epsilon: 0.5,
                artificial_stress_epsilon: 0.3,
                gradient_correction: true,
                density: DensityMethod::Continuity,
                ..SphSettings::default()
            },
            SphSettings {
                geometry,
                density_diffusion: 0.1,
                density_diffusion_correction: true,
                ..SphSettings::default()
            },
        ]
    }

    /// The rates, the corrected diffusion's density gradients and the summed densities of
    /// `sim`'s fields on the pair loop the CPU selects and on the portable one, as text (Debug
    /// prints the shortest decimal that reads back to the same bits).
    fn wide_and_portable<const D: usize>(sim: &Simulation<D>) -> [String; 2] {
        let (s, n) = (&sim.settings, sim.particles.len());
        let mut portable = sim.fields.clone();
        portable.grid = portable.grid.portable_only();
        [sim.fields.clone(), portable].map(|mut f| {
            density_gradients(&mut f, s);
            let (mut rates, mut scratch) = (Vec::new(), PairScratch::default());
            compute_rates(&f, s, &mut rates, &mut scratch);
            let mut density = vec![0.0; n];
            sum_densities(&f, s.kernel, &mut density);
            format!("{rates:?} {:?} {density:?}", f.density_gradient)
        })
    }

    #[test]
    fn the_wide_vector_pair_loop_gives_the_portable_one_s_bits() {
        #[cfg(target_arch = "x86_64")]
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 here: both loops are the portable one, the comparison is moot");
        }
        for geometry in [Geometry::Planar, Geometry::Axisymmetric] {
            for settings in option_sets(geometry) {
                let [wide, portable] = wide_and_portable(&two_materials::<2>(settings));
                assert_eq!(wide, portable, "{geometry:?}");
            }
        }
        // The 3-D solid pairs, whose 3 x 3 tensors the wide loop speeds up most.
        for settings in option_sets(Geometry::Planar) {
            let [wide, portable] = wide_and_portable(&two_materials::<3>(settings));
            assert_eq!(wide, portable, "3-D");
        }
    }

    #[test]
    fn each_pair_once_gives_each_particle_what_its_own_gather_gives() {
        // The reference: every particle gathers over every entry, taking each pair as its
        // first member (sign +1), with no grid; the pair loop takes each pair once and gives
        // the second member its share with sign -1. A sign slip shows at O(1).
        for geometry in [Geometry::Planar, Geometry::Axisymmetric] {
            for settings in option_sets(geometry) {
                let sim = two_materials::<2>(settings);
                let (f, s, n) = (&sim.fields, &sim.settings, sim.particles.len());
                let (mut rates, mut scratch) = (Vec::new(), PairScratch::default());
                compute_rates(f, s, &mut rates, &mut scratch);
                let gathered: Vec<Rates<2>> = (0..n)
                    .map(|i| {
                        let k = f.entry_of_particle[i] as usize;
                        let mut sums = PairSums::<2, Moment<2>>::default();
                        // The instance with every optional term, against the one the
                        // settings select.
                        for l in (0..f.len()).filter(|&l| l != k) {
                            match geometry {
                                Geometry::Planar => gather::<false>(k, l, f, s, &mut sums),
                                Geometry::Axisymmetric => gather::<true>(k, l, f, s, &mut sums),
                            }
                        }
                        finish(k, &sums, f, s)
                    })
                    .collect();
                type Components = fn(&Rates<2>) -> Vec<f64>;
                let fields: [(&str, Components); 6] = [
                    ("acceleration", |r| {
                        r.acceleration_m_s2.iter().copied().collect()
                    }),
                    ("density rate", |r| vec![r.density_rate_kg_m3_s]),
                    ("energy rate", |r| vec![r.energy_rate_w_kg]),
                    ("velocity gradient", |r| {
                        r.velocity_gradient_per_s.iter().copied().collect()
                    }),
                    ("xsph", |r| r.xsph_m_s.iter().copied().collect()),
                    ("radial moment and mu", |r| {
                        vec![r.radial_moment, r.max_viscous_mu_m_s]
                    }),
                ];
                for (name, values) in fields {
                    let scale = gathered
                        .iter()
                        .flat_map(values)
                        .fold(0.0f64, |a, x| a.max(x.abs()));
                    // XSPH and the radial moment are zero where switched off (planar, default).
                    let always_present = !matches!(name, "xsph" | "radial moment and mu");
                    assert!(
                        scale > 0.0 || !always_present,
                        "{name}: all zero in {geometry:?}"
                    );
                    for (once, gather) in rates.iter().zip(&gathered) {
                        for (a, b) in values(once).into_iter().zip(values(gather)) {
                            assert!(
                                (a - b).abs() <= 1e-12 * scale,
                                "{name} in {geometry:?}: {a} against {b}"
                            );
                        }
                    }
                }
            }
        }
    }
}
