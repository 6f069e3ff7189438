//! Fourier transform of a radial kernel and the lattice-sum error it predicts.
//!
//! Poisson summation (e.g. Stein & Weiss 1971, ch. VII, Cor. 2.6): for a lattice of spacing dx
//! through the particle, sum_j W(x_j) dx^D = sum_{k in Z^D} W^(2 pi k / dx), and W^(0) = 1, so the
//! lattice-sum error is exactly sum_{k != 0} W^(2 pi |k| / dx). This is the quantity the
//! `kernel-normalisation` case compares with its direct lattice sums, and the source of its bound.
//!
//! W^ is computed through the projection of W onto one axis, P(x) = int W(x, y) dy over the other
//! D - 1 coordinates (P = W in 1-D; P(x) = 2 int_0^sqrt(4h^2 - x^2) W(sqrt(x^2 + y^2)) dy in 2-D;
//! P(x) = 2 pi int_|x|^2h W(r) r dr in 3-D), because the transform of a radial function at
//! |omega| equals the 1-D cosine transform of its projection: W^(omega) = 2 int_0^2h P(x) cos(omega x) dx.
//! P is tabulated once at the quadrature nodes, so each further omega costs one weighted sum.

use super::{dimension, Kernel, SUPPORT_OVER_H};
use crate::quadrature::GaussLegendre;
use nalgebra::SVector;

/// Gauss points per panel; panels are short enough that P is smooth on each to rounding.
const POINTS_PER_PANEL: usize = 8;
/// Gauss points per piece of the projection integral (16 left 3e-11 in the 2-D Wendland C2 transform).
const PROJECTION_POINTS: usize = 32;

/// The kernel's projection P(x) tabulated at composite Gauss-Legendre nodes on [0, 2h].
#[derive(Debug, Clone)]
pub struct RadialTransform {
    nodes: Vec<f64>,
    weighted_projection: Vec<f64>,
}

impl RadialTransform {
    /// Tabulates P for `kernel` in `D` dimensions with `panels` panels on [0, 2h] (at least one),
    /// split at the kernel's breakpoints. The transform is accurate for omega 2h / panels below
    /// about pi, i.e. up to half a period of cos(omega x) per panel.
    pub fn new<K: Kernel, const D: usize>(kernel: &K, h: f64, panels: usize) -> Self {
        let rule = GaussLegendre::new(POINTS_PER_PANEL);
        let projection_rule = GaussLegendre::new(PROJECTION_POINTS);
        let mut edges = vec![0.0];
        edges.extend(kernel.breakpoints().iter().map(|q| q * h));
        edges.push(SUPPORT_OVER_H * h);
        let mut nodes = Vec::new();
        let mut weighted_projection = Vec::new();
        for piece in edges.windows(2) {
            let share = ((piece[1] - piece[0]) / (SUPPORT_OVER_H * h) * panels as f64).ceil();
            let count = (share as usize).max(1);
            let width = (piece[1] - piece[0]) / count as f64;
            for panel in 0..count {
                let lo = piece[0] + width * panel as f64;
                for (x, weight) in rule.points(lo, lo + width) {
                    nodes.push(x);
                    weighted_projection
                        .push(2.0 * weight * projection::<K, D>(kernel, h, x, &projection_rule));
                }
            }
        }
        Self {
            nodes,
            weighted_projection,
        }
    }

    /// W^(omega) [-], the D-dimensional Fourier transform at |omega| [1/m].
    pub fn at(&self, omega: f64) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weighted_projection)
            .map(|(&x, &pw)| pw * (omega * x).cos())
            .sum()
    }
}

/// P(x) for 0 <= x <= 2h, the integral of W over the D - 1 coordinates normal to the first axis.
fn projection<K: Kernel, const D: usize>(kernel: &K, h: f64, x: f64, rule: &GaussLegendre) -> f64 {
    let support = SUPPORT_OVER_H * h;
    let radial = |r: f64| {
        let mut v = SVector::<f64, D>::zeros();
        v[0] = r;
        kernel.w(&v, h)
    };
    // Pieces of r between x and 2h on which W is one polynomial.
    let mut radii = vec![x];
    radii.extend(
        kernel
            .breakpoints()
            .iter()
            .map(|q| q * h)
            .filter(|&r| r > x),
    );
    radii.push(support);
    match dimension::<D>() {
        1 => radial(x),
        2 => {
            // y = sqrt(r^2 - x^2) maps each radial piece to a piece in y. Odd powers of
            // r = sqrt(x^2 + y^2) are singular at y = +-i x, so pieces are also cut at y = x 2^n
            // (each no longer than its distance from the singularity) to keep Gauss converging.
            let mut cuts: Vec<f64> = radii
                .iter()
                .map(|r| (r * r - x * x).max(0.0).sqrt())
                .collect();
            let mut y = x;
            while y > 0.0 && y < cuts[cuts.len() - 1] {
                cuts.push(y);
                y *= 2.0;
            }
            cuts.sort_by(f64::total_cmp);
            cuts.windows(2)
                .map(|p| 2.0 * rule.integrate(p[0], p[1], |y| radial((x * x + y * y).sqrt())))
                .sum()
        }
        _ => radii
            .windows(2)
            .map(|p| 2.0 * std::f64::consts::PI * rule.integrate(p[0], p[1], |r| radial(r) * r))
            .sum(),
    }
}

/// Poisson-summation prediction of sum_j W(x_j) dx^D - 1 on the lattice of spacing dx through the
/// particle, summing reciprocal vectors k with max |k_i| <= `shells`; terms grouped by |k|^2.
pub fn lattice_sum_error<const D: usize>(transform: &RadialTransform, dx: f64, shells: i64) -> f64 {
    let side = (2 * shells + 1) as usize;
    let mut multiplicity = vec![0u64; D * (shells as usize).pow(2) + 1];
    let total = side.pow(D as u32);
    for index in 0..total {
        let mut rest = index;
        let mut norm2 = 0usize;
        for _ in 0..D {
            let k = (rest % side) as i64 - shells;
            rest /= side;
            norm2 += (k * k) as usize;
        }
        multiplicity[norm2] += 1;
    }
    multiplicity
        .iter()
        .enumerate()
        .skip(1)
        .filter(|(_, &count)| count > 0)
        .map(|(norm2, &count)| {
            count as f64 * transform.at(2.0 * std::f64::consts::PI * (norm2 as f64).sqrt() / dx)
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{CubicSpline, KernelKind};

    #[test]
    fn transform_at_zero_is_the_integral() {
        for k in KernelKind::ALL {
            for value in [
                RadialTransform::new::<_, 1>(&k, 0.8, 64).at(0.0),
                RadialTransform::new::<_, 2>(&k, 0.8, 64).at(0.0),
                RadialTransform::new::<_, 3>(&k, 0.8, 64).at(0.0),
            ] {
                assert!((value - 1.0).abs() < 1e-12, "{}: {value}", k.name());
            }
        }
    }

    #[test]
    fn cubic_spline_in_1d_is_sinc_to_the_fourth() {
        // M4 with knot spacing h is four box functions of width h convolved: W^ = sinc^4(omega h/2).
        let h = 1.3;
        let transform = RadialTransform::new::<_, 1>(&CubicSpline, h, 64);
        for omega in [0.5, 2.0, 7.0, 20.0, 60.0] {
            let x: f64 = omega * h / 2.0;
            let exact = (x.sin() / x).powi(4);
            assert!(
                (transform.at(omega) - exact).abs() < 1e-13,
                "omega = {omega}"
            );
        }
    }

    #[test]
    fn cubic_spline_1d_lattice_error_matches_the_closed_form_series() {
        // With dx = 1, h = 1.5: sum_{k != 0} sinc^4(pi k h) = 2 sum_k (sin(1.5 pi k) / (1.5 pi k))^4.
        let h = 1.5;
        let transform = RadialTransform::new::<_, 1>(&CubicSpline, h, 4000);
        let exact: f64 = (1..=200_000)
            .map(|k| {
                let x = std::f64::consts::PI * k as f64 * h;
                2.0 * (x.sin() / x).powi(4)
            })
            .sum();
        let predicted = lattice_sum_error::<1>(&transform, 1.0, 1000);
        assert!((predicted - exact).abs() < 1e-10, "{predicted} vs {exact}");
    }
}
