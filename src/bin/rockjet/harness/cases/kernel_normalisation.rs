//! Case `kernel-normalisation`: each kernel integrates to one, and on a regular lattice its
//! discrete sums come out as Poisson summation says they must.
//!
//! For an interior particle of a Cartesian lattice of spacing dx (lengths below are in units of
//! dx), with h/dx in {1.0, 1.2, 1.5, 2.0} and D in {1, 2, 3}:
//! - sum_w_error = |sum_j W(x_i - x_j) dx^D - 1| (the SPH density error of a uniform state),
//! - grad_sum_norm = |sum_j grad W dx^D| and first_moment_error = |sum_j (x_j - x_i) W dx^D|,
//!   zero by the lattice's point symmetry, so only rounding may remain;
//! - the signed lattice error against its Poisson-summation prediction sum_{k != 0} W^(2 pi k/dx)
//!   (`rockjet::kernel::fourier`), an independent route to the same number through the kernel's
//!   Fourier transform. That prediction is also where the bound on sum_w_error comes from
//!   (verification/tolerances.toml gives the numbers).

use crate::harness::{Case, CaseContext, HarnessError, Metric};
use crate::io::plot::{LinePlot, Series};
use crate::io::write_csv;
use nalgebra::SVector;
use rayon::prelude::*;
use rockjet::kernel::fourier::{lattice_sum_error, RadialTransform};
use rockjet::kernel::{radial_integral, Kernel, KernelKind, SUPPORT_OVER_H};
use serde::Serialize;

pub struct KernelNormalisation;

const H_OVER_DX: [f64; 4] = [1.0, 1.2, 1.5, 2.0];
/// The lattice sum error is gated from this h/dx on. At h = dx a particle has so few neighbours
/// that the Wendland kernels miss one by up to 7 % (lattice_sums.csv); that row is reported only.
const GATED_FROM_H_OVER_DX: f64 = 1.2;
/// Reciprocal-lattice shells summed per dimension. The neglected terms fall off as |k|^-(4..6)
/// (the kernels' smoothness), measured in the tolerance reason.
const POISSON_SHELLS: [i64; 3] = [200, 64, 20];
/// Values plotted on the log axis are floored here: a sum that is exact to rounding reads 1e-16.
const PLOT_FLOOR: f64 = 1e-16;

#[derive(Serialize, Clone)]
struct LatticeRow {
    kernel: &'static str,
    dim: usize,
    h_over_dx: f64,
    sum_w_error: f64,
    grad_sum_norm: f64,
    first_moment_error: f64,
}

#[derive(Serialize)]
struct PoissonRow {
    kernel: &'static str,
    dim: usize,
    h_over_dx: f64,
    lattice_error_signed: f64,
    poisson_prediction: f64,
    difference: f64,
}

#[derive(Serialize)]
struct IntegralRow {
    kernel: &'static str,
    dim: usize,
    integral_minus_one: f64,
}

/// Signed sum_j W dx^D - 1, |sum grad W dx^D| and |sum (x_j - x_i) W dx^D| at spacing dx = 1.
fn lattice_sums<const D: usize>(kernel: KernelKind, h: f64) -> (f64, f64, f64) {
    let reach = (SUPPORT_OVER_H * h).ceil() as i64;
    let side = 2 * reach + 1;
    let (mut sum, mut grad, mut moment) =
        (0.0, SVector::<f64, D>::zeros(), SVector::<f64, D>::zeros());
    for index in 0..side.pow(D as u32) {
        let mut rest = index;
        let mut offset = SVector::<f64, D>::zeros();
        for axis in 0..D {
            offset[axis] = (rest % side - reach) as f64;
            rest /= side;
        }
        // r = x_i - x_j with x_i at the origin and x_j = offset.
        let r = -offset;
        let w = kernel.w(&r, h);
        sum += w;
        grad += kernel.grad_w(&r, h);
        moment += offset * w;
    }
    (sum - 1.0, grad.norm(), moment.norm())
}

fn poisson_prediction<const D: usize>(kernel: KernelKind, h: f64) -> f64 {
    let shells = POISSON_SHELLS[D - 1];
    // Half a period of cos(omega x) per panel at the largest |omega| = 2 pi shells sqrt(D).
    let omega_max = 2.0 * std::f64::consts::PI * shells as f64 * (D as f64).sqrt();
    let panels = (omega_max * SUPPORT_OVER_H * h / std::f64::consts::PI).ceil() as usize;
    lattice_sum_error::<D>(
        &RadialTransform::new::<_, D>(&kernel, h, panels),
        1.0,
        shells,
    )
}

/// (lattice row, signed lattice error, Poisson prediction) for one kernel, dimension and h/dx.
fn evaluate(kernel: KernelKind, dim: usize, h: f64) -> (LatticeRow, f64, f64) {
    let ((signed, grad, moment), predicted) = match dim {
        1 => (
            lattice_sums::<1>(kernel, h),
            poisson_prediction::<1>(kernel, h),
        ),
        2 => (
            lattice_sums::<2>(kernel, h),
            poisson_prediction::<2>(kernel, h),
        ),
        _ => (
            lattice_sums::<3>(kernel, h),
            poisson_prediction::<3>(kernel, h),
        ),
    };
    let row = LatticeRow {
        kernel: kernel.name(),
        dim,
        h_over_dx: h,
        sum_w_error: signed.abs(),
        grad_sum_norm: grad,
        first_moment_error: moment,
    };
    (row, signed, predicted)
}

fn metric_name_for_bound(kernel: KernelKind) -> String {
    format!("sum_w_error_max_{}", kernel.name().replace('-', "_"))
}

impl Case for KernelNormalisation {
    fn name(&self) -> &'static str {
        "kernel-normalisation"
    }

    fn summary(&self) -> &'static str {
        "kernels integrate to 1; lattice sums of W, grad W and x W match symmetry and Poisson summation"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Metric>, HarnessError> {
        let combos: Vec<(KernelKind, usize, f64)> = KernelKind::ALL
            .iter()
            .flat_map(|&k| (1..=3).flat_map(move |d| H_OVER_DX.iter().map(move |&h| (k, d, h))))
            .collect();
        let results: Vec<(LatticeRow, f64, f64)> = combos
            .par_iter()
            .map(|&(k, d, h)| evaluate(k, d, h))
            .collect();

        let integrals: Vec<IntegralRow> = KernelKind::ALL
            .iter()
            .flat_map(|&k| {
                [
                    (1, radial_integral::<_, 1>(&k, 1.0)),
                    (2, radial_integral::<_, 2>(&k, 1.0)),
                    (3, radial_integral::<_, 3>(&k, 1.0)),
                ]
                .map(|(dim, integral)| IntegralRow {
                    kernel: k.name(),
                    dim,
                    integral_minus_one: integral - 1.0,
                })
            })
            .collect();

        let lattice: Vec<LatticeRow> = results.iter().map(|(row, _, _)| row.clone()).collect();
        let poisson: Vec<PoissonRow> = results
            .iter()
            .map(|(row, signed, predicted)| PoissonRow {
                kernel: row.kernel,
                dim: row.dim,
                h_over_dx: row.h_over_dx,
                lattice_error_signed: *signed,
                poisson_prediction: *predicted,
                difference: signed - predicted,
            })
            .collect();
        write_csv(&ctx.dir.join("lattice_sums.csv"), &lattice)?;
        write_csv(&ctx.dir.join("poisson_prediction.csv"), &poisson)?;
        write_csv(&ctx.dir.join("quadrature.csv"), &integrals)?;
        self.plot(ctx, &lattice)?;

        let max = |values: &mut dyn Iterator<Item = f64>| values.fold(0.0, f64::max);
        let mut metrics = vec![
            Metric::new(
                "quadrature_integral_error_max",
                max(&mut integrals.iter().map(|r| r.integral_minus_one.abs())),
            ),
            Metric::new(
                "grad_sum_norm_max",
                max(&mut lattice.iter().map(|r| r.grad_sum_norm)),
            ),
            Metric::new(
                "first_moment_error_max",
                max(&mut lattice.iter().map(|r| r.first_moment_error)),
            ),
            Metric::new(
                "poisson_prediction_discrepancy_max",
                max(&mut poisson.iter().map(|r| r.difference.abs())),
            ),
        ];
        for kernel in KernelKind::ALL {
            let worst = max(&mut lattice
                .iter()
                .filter(|r| r.kernel == kernel.name() && r.h_over_dx >= GATED_FROM_H_OVER_DX)
                .map(|r| r.sum_w_error));
            metrics.push(Metric::new(metric_name_for_bound(kernel), worst));
        }
        Ok(metrics)
    }
}

impl KernelNormalisation {
    fn plot(&self, ctx: &CaseContext, lattice: &[LatticeRow]) -> Result<(), HarnessError> {
        let mut series = Vec::new();
        for kernel in KernelKind::ALL {
            for dim in 1..=3 {
                series.push(Series {
                    label: format!("{} {dim}-D", kernel.name()),
                    points: lattice
                        .iter()
                        .filter(|r| r.kernel == kernel.name() && r.dim == dim)
                        .map(|r| (r.h_over_dx, r.sum_w_error.max(PLOT_FLOOR)))
                        .collect(),
                    dashed: false,
                });
            }
            if let Some(bound) = ctx.tolerance(&metric_name_for_bound(kernel)) {
                series.push(Series {
                    label: format!("{} bound (h/dx >= {GATED_FROM_H_OVER_DX})", kernel.name()),
                    points: vec![(GATED_FROM_H_OVER_DX, bound), (H_OVER_DX[3], bound)],
                    dashed: true,
                });
            }
        }
        LinePlot {
            title: "Lattice sum error |sum W dx^D - 1| (floored at 1e-16)",
            x_label: "h / dx [-]",
            y_label: "sum_w_error [-]",
            log_y: true,
            series,
        }
        .write(&ctx.dir.join("sum_w_error.png"))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_1d_lattice_sum_is_exact_at_h_equal_dx() {
        // At h = dx the 1-D cubic B-spline is a partition of unity: its integer translates sum to one.
        let (signed, _, _) = lattice_sums::<1>(KernelKind::CubicSpline, 1.0);
        assert!(signed.abs() < 1e-15);
    }

    #[test]
    fn cubic_1d_lattice_error_at_h_1_5_dx_is_the_closed_form() {
        // Poisson: error = 2 sum_k sinc^4(1.5 pi k); only odd k survive with |sin| = 1.
        let expected: f64 = (1..100_000)
            .filter(|k| k % 2 == 1)
            .map(|k| 2.0 / (1.5 * std::f64::consts::PI * k as f64).powi(4))
            .sum();
        let (signed, _, _) = lattice_sums::<1>(KernelKind::CubicSpline, 1.5);
        assert!((signed - expected).abs() < 1e-12, "{signed} vs {expected}");
    }
}
