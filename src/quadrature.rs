//! Gauss-Legendre quadrature (Abramowitz & Stegun 1972, eq. 25.4.29).
//!
//! Nodes are the roots of the Legendre polynomial P_n, found by Newton's method from the
//! Chebyshev-like first guess cos(pi (i - 1/4) / (n + 1/2)); weights are
//! 2 / ((1 - x^2) P_n'(x)^2). An n-point rule integrates polynomials of degree 2n - 1 exactly.

/// An n-point Gauss-Legendre rule on [-1, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl GaussLegendre {
    /// Builds the rule with `n` points; `n = 0` gives an empty rule that integrates to zero.
    pub fn new(n: usize) -> Self {
        let mut nodes = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        let nf = n as f64;
        for i in 0..n {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
            // Newton converges quadratically from this guess; 100 is a generous cap.
            for _ in 0..100 {
                let (p, dp) = legendre_and_derivative(n, x);
                let step = p / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            let (_, dp) = legendre_and_derivative(n, x);
            nodes.push(x);
            weights.push(2.0 / ((1.0 - x * x) * dp * dp));
        }
        Self { nodes, weights }
    }

    /// The rule's (node, weight) pairs mapped to [a, b].
    pub fn points(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let half = 0.5 * (b - a);
        let mid = 0.5 * (a + b);
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(move |(&x, &w)| (mid + half * x, w * half))
    }

    /// Integral of `f` over [a, b].
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        self.points(a, b).map(|(x, w)| w * f(x)).sum()
    }

    /// Integral of `f` over [a, b] split into `panels` equal panels, each with this rule.
    pub fn integrate_composite(
        &self,
        a: f64,
        b: f64,
        panels: usize,
        mut f: impl FnMut(f64) -> f64,
    ) -> f64 {
        let width = (b - a) / panels as f64;
        (0..panels)
            .map(|i| {
                let lo = a + width * i as f64;
                self.integrate(lo, lo + width, &mut f)
            })
            .sum()
    }
}

/// P_n(x) and P_n'(x) by the three-term recurrence (A&S 22.7.10) and 22.8.5.
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let (mut p_prev, mut p) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let next = ((2.0 * kf - 1.0) * x * p - (kf - 1.0) * p_prev) / kf;
        p_prev = p;
        p = next;
    }
    let derivative = n as f64 * (x * p - p_prev) / (x * x - 1.0);
    (p, derivative)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_of_degree_2n_minus_1_exactly() {
        for n in 1..=12 {
            let rule = GaussLegendre::new(n);
            for degree in 0..(2 * n) {
                let exact = (3f64.powi(degree as i32 + 1) - (-1f64).powi(degree as i32 + 1))
                    / (degree as f64 + 1.0);
                let value = rule.integrate(-1.0, 3.0, |x| x.powi(degree as i32));
                assert!(
                    (value - exact).abs() <= 1e-12 * exact.abs().max(1.0),
                    "n = {n}, degree = {degree}: {value} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn is_not_exact_beyond_degree_2n_minus_1() {
        let rule = GaussLegendre::new(3);
        let value = rule.integrate(-1.0, 1.0, |x| x.powi(6));
        assert!((value - 2.0 / 7.0).abs() > 1e-3);
    }

    #[test]
    fn weights_sum_to_interval_length() {
        for n in [1, 5, 16, 64] {
            let rule = GaussLegendre::new(n);
            assert!((rule.integrate(0.0, 2.5, |_| 1.0) - 2.5).abs() < 1e-13);
        }
    }

    #[test]
    fn composite_rule_resolves_oscillation() {
        let rule = GaussLegendre::new(8);
        let omega = 200.0;
        let value = rule.integrate_composite(0.0, 1.0, 200, |x| (omega * x).cos());
        assert!((value - omega.sin() / omega).abs() < 1e-13);
    }
}
