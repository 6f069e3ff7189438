//! SPH smoothing kernels behind one contract.
//!
//! Every kernel here is radial, W(r, h) = sigma_D / h^D f(q) with q = |r| / h and support 2h, so
//! one trait supplies W, grad W and dW/dh from the profile f(q) and its slope f'(q):
//! - grad W = sigma_D / h^(D+1) f'(q) r / |r|,
//! - dW/dh = -sigma_D / h^(D+1) (D f(q) + q f'(q)).
//!
//! The dimension is the const generic `D` of the vector type, so 1-, 2- and 3-D runs share one
//! code path; `D` outside 1..=3 is a compile-time error.

mod cubic_spline;
pub mod fourier;
mod wendland;

pub use cubic_spline::CubicSpline;
pub use wendland::{WendlandC2, WendlandC4};

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Ratio of the support radius to the smoothing length h, the same for every kernel here.
pub const SUPPORT_OVER_H: f64 = 2.0;

/// A radial SPH kernel with compact support 2h.
///
/// Preconditions of the evaluation methods: `h > 0` and finite. They do not check it (they run in
/// the pair loop); scenes validate h where it enters.
pub trait Kernel: Copy + Send + Sync {
    /// Name used in scene files and reports.
    fn name(&self) -> &'static str;

    /// sigma_D for D = 1, 2, 3: the constant with which W = sigma_D / h^D f(q) integrates to one.
    fn sigma(&self) -> [f64; 3];

    /// Values of q inside (0, 2) where the profile changes polynomial piece (for exact quadrature).
    fn breakpoints(&self) -> &'static [f64];

    /// The profile f(q) and its slope f'(q) for the given dimension (1, 2 or 3); zero for q >= 2.
    fn shape(&self, q: f64, dim: usize) -> (f64, f64);

    /// Kernel value W(r, h) [1/m^D].
    fn w<const D: usize>(&self, r: &SVector<f64, D>, h: f64) -> f64 {
        let (f, _) = self.shape(r.norm() / h, dimension::<D>());
        normalisation::<Self, D>(self, h) * f
    }

    /// Kernel gradient with respect to r [1/m^(D+1)]; zero at r = 0, where the slope vanishes.
    fn grad_w<const D: usize>(&self, r: &SVector<f64, D>, h: f64) -> SVector<f64, D> {
        self.grad_w_at_distance(r, r.norm(), h)
    }

    /// [`Kernel::grad_w`] for a caller that already has |r| (the SPH pair loop):
    /// sigma_D / h^(D+1) f'(q) r / |r|, with one reciprocal of h.
    #[inline]
    fn grad_w_at_distance<const D: usize>(
        &self,
        r: &SVector<f64, D>,
        distance: f64,
        h: f64,
    ) -> SVector<f64, D> {
        if distance == 0.0 {
            return SVector::zeros();
        }
        let inv_h = 1.0 / h;
        let (_, slope) = self.shape(distance * inv_h, dimension::<D>());
        r * (self.sigma()[D - 1] * inv_h.powi(D as i32 + 1) * slope / distance)
    }

    /// Derivative of W with respect to h at fixed r [1/m^(D+1)].
    fn dw_dh<const D: usize>(&self, r: &SVector<f64, D>, h: f64) -> f64 {
        let q = r.norm() / h;
        let (f, slope) = self.shape(q, dimension::<D>());
        -normalisation::<Self, D>(self, h) / h * (D as f64 * f + q * slope)
    }
}

/// `D` checked at compile time: SPH kernels here are defined for 1, 2 and 3 dimensions.
const fn dimension<const D: usize>() -> usize {
    const { assert!(D >= 1 && D <= 3, "kernels are defined for D = 1, 2, 3") };
    D
}

fn normalisation<K: Kernel, const D: usize>(kernel: &K, h: f64) -> f64 {
    kernel.sigma()[dimension::<D>() - 1] / h.powi(D as i32)
}

/// The kernels a scene can choose, by name (`cubic-spline`, `wendland-c2`, `wendland-c4`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KernelKind {
    /// The M4 cubic B-spline, [`CubicSpline`].
    CubicSpline,
    /// The Wendland C2 kernel, [`WendlandC2`].
    WendlandC2,
    /// The Wendland C4 kernel, [`WendlandC4`].
    WendlandC4,
}

impl KernelKind {
    /// Every kernel, in report order.
    pub const ALL: [KernelKind; 3] = [Self::CubicSpline, Self::WendlandC2, Self::WendlandC4];
}

/// Forwards to the concrete kernel; the match is on a closed enum, so it stays cheap in loops.
macro_rules! forward {
    ($self:ident, $k:ident => $call:expr) => {
        match $self {
            KernelKind::CubicSpline => {
                let $k = CubicSpline;
                $call
            }
            KernelKind::WendlandC2 => {
                let $k = WendlandC2;
                $call
            }
            KernelKind::WendlandC4 => {
                let $k = WendlandC4;
                $call
            }
        }
    };
}

impl Kernel for KernelKind {
    fn name(&self) -> &'static str {
        forward!(self, k => k.name())
    }
    #[inline]
    fn sigma(&self) -> [f64; 3] {
        forward!(self, k => k.sigma())
    }
    fn breakpoints(&self) -> &'static [f64] {
        forward!(self, k => k.breakpoints())
    }
    #[inline]
    fn shape(&self, q: f64, dim: usize) -> (f64, f64) {
        forward!(self, k => k.shape(q, dim))
    }
}

/// Integral of W over R^D [-], by Gauss-Legendre on each polynomial piece of the radial profile
/// (exact up to rounding: every profile here is a polynomial of degree <= 8 in q on each piece).
/// The integral is S_D int_0^2h W(r) r^(D-1) dr with S_D = 2, 2 pi, 4 pi; W is sampled along the
/// first axis, and the kernels' rotation invariance is tested separately.
pub fn radial_integral<K: Kernel, const D: usize>(kernel: &K, h: f64) -> f64 {
    use crate::quadrature::GaussLegendre;
    let surface =
        [2.0, 2.0 * std::f64::consts::PI, 4.0 * std::f64::consts::PI][dimension::<D>() - 1];
    let rule = GaussLegendre::new(8);
    let mut edges = vec![0.0];
    edges.extend(kernel.breakpoints().iter().map(|q| q * h));
    edges.push(SUPPORT_OVER_H * h);
    let along_axis = |r: f64| {
        let mut x = SVector::<f64, D>::zeros();
        x[0] = r;
        kernel.w(&x, h) * r.powi(D as i32 - 1)
    };
    surface
        * edges
            .windows(2)
            .map(|piece| rule.integrate(piece[0], piece[1], along_axis))
            .sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation2, Rotation3, Unit, Vector3};
    use proptest::prelude::*;

    fn kernel_strategy() -> impl Strategy<Value = KernelKind> {
        prop::sample::select(KernelKind::ALL.to_vec())
    }

    fn vector<const D: usize>(max: f64) -> impl Strategy<Value = SVector<f64, D>> {
        prop::array::uniform::<_, D>(-max..max).prop_map(SVector::from)
    }

    fn check_grad_matches_finite_difference<const D: usize>(
        k: KernelKind,
        r: SVector<f64, D>,
        h: f64,
    ) {
        let step = 1e-6 * h;
        let grad = k.grad_w(&r, h);
        let scale = k.sigma()[D - 1] / h.powi(D as i32 + 1);
        for axis in 0..D {
            let mut e = SVector::<f64, D>::zeros();
            e[axis] = step;
            let fd = (k.w(&(r + e), h) - k.w(&(r - e), h)) / (2.0 * step);
            // Central differences err by O(step^2 f''') and O(eps/step); 1e-6 of the gradient
            // scale covers both, also across the cubic's q = 1 seam where f''' jumps.
            assert!(
                (grad[axis] - fd).abs() <= 1e-6 * scale,
                "{} D={D} axis {axis}: {} vs {}",
                k.name(),
                grad[axis],
                fd
            );
        }
    }

    proptest! {
        #![proptest_config(crate::testing::proptest_config(256))]

        #[test]
        fn integral_is_one(k in kernel_strategy(), h in 1e-3f64..1e3) {
            for value in [radial_integral::<_, 1>(&k, h), radial_integral::<_, 2>(&k, h), radial_integral::<_, 3>(&k, h)] {
                prop_assert!((value - 1.0).abs() < 1e-10, "{}: {}", k.name(), value);
            }
        }

        #[test]
        fn vanishes_outside_the_support(k in kernel_strategy(), h in 1e-3f64..1e3, beyond in 1.0f64..10.0) {
            let r = Vector3::new(SUPPORT_OVER_H * h * beyond, 0.0, 0.0);
            prop_assert_eq!(k.w(&r, h), 0.0);
            prop_assert_eq!(k.grad_w(&r, h), Vector3::zeros());
            prop_assert_eq!(k.dw_dh(&r, h), 0.0);
        }

        #[test]
        fn is_non_negative_and_even(k in kernel_strategy(), r in vector::<3>(2.5), h in 0.5f64..1.5) {
            prop_assert!(k.w(&r, h) >= 0.0);
            prop_assert_eq!(k.w(&r, h), k.w(&(-r), h));
            prop_assert_eq!(k.grad_w(&r, h), -k.grad_w(&(-r), h));
        }

        #[test]
        fn gradient_is_a_finite_difference_derivative(
            k in kernel_strategy(), r1 in vector::<1>(2.2), r2 in vector::<2>(2.2), r3 in vector::<3>(2.2), h in 0.5f64..1.5,
        ) {
            check_grad_matches_finite_difference(k, r1, h);
            check_grad_matches_finite_difference(k, r2, h);
            check_grad_matches_finite_difference(k, r3, h);
        }

        #[test]
        fn dw_dh_is_a_finite_difference_derivative(k in kernel_strategy(), r in vector::<3>(2.2), h in 0.5f64..1.5) {
            let step = 1e-6 * h;
            let fd = (k.w(&r, h + step) - k.w(&r, h - step)) / (2.0 * step);
            let scale = k.sigma()[2] / h.powi(4);
            prop_assert!((k.dw_dh(&r, h) - fd).abs() <= 1e-6 * scale);
        }

        #[test]
        fn is_invariant_under_rotation(
            k in kernel_strategy(), r in vector::<3>(2.2), axis in vector::<3>(1.0), angle in -3.2f64..3.2, h in 0.5f64..1.5,
        ) {
            prop_assume!(axis.norm() > 1e-3);
            let rotation = Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle);
            let w = k.w(&r, h);
            prop_assert!((k.w(&(rotation * r), h) - w).abs() <= 1e-12 * w.max(1.0));
            let rotated_grad = rotation * k.grad_w(&r, h);
            prop_assert!((k.grad_w(&(rotation * r), h) - rotated_grad).norm() <= 1e-12);
            let r2 = r.fixed_rows::<2>(0).into_owned();
            let w2 = k.w(&r2, h);
            prop_assert!((k.w(&(Rotation2::new(angle) * r2), h) - w2).abs() <= 1e-12 * w2.max(1.0));
        }
    }

    #[test]
    fn a_wrong_normalisation_would_fail_the_integral_check() {
        // Guards the integral test itself: a kernel with the cubic's 2-D sigma of 15/(7 pi)
        // (the constant of the form 2/3 - q^2 + q^3/2, Liu & Liu 2003) must integrate away from one.
        #[derive(Clone, Copy)]
        struct MisNormalised;
        impl Kernel for MisNormalised {
            fn name(&self) -> &'static str {
                "mis-normalised"
            }
            fn sigma(&self) -> [f64; 3] {
                let mut s = CubicSpline.sigma();
                s[1] = 15.0 / (7.0 * std::f64::consts::PI);
                s
            }
            fn breakpoints(&self) -> &'static [f64] {
                CubicSpline.breakpoints()
            }
            fn shape(&self, q: f64, dim: usize) -> (f64, f64) {
                CubicSpline.shape(q, dim)
            }
        }
        assert!((radial_integral::<_, 2>(&MisNormalised, 1.0) - 1.0).abs() > 0.1);
    }

    #[test]
    fn kernel_kind_names_round_trip_through_serde() {
        for k in KernelKind::ALL {
            let text = format!("\"{}\"", k.name());
            let parsed: KernelKind = parse_kernel_name(&text);
            assert_eq!(parsed, k);
        }
    }

    /// Parses a quoted kebab-case name the way a scene file's value would be read.
    fn parse_kernel_name(quoted: &str) -> KernelKind {
        #[derive(Deserialize)]
        struct Holder {
            kernel: KernelKind,
        }
        let holder: Holder = toml::from_str(&format!("kernel = {quoted}")).expect("valid name");
        holder.kernel
    }
}
