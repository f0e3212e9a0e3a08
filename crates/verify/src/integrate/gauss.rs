//! Gauss–Legendre rules on [−1, 1], computed once: the paired tensor rules of grid cells and
//! the rule of chi-square cells cut along a grid.

use std::f64::consts::PI;
use std::sync::OnceLock;

/// Nodes and weights of the n-point Gauss–Legendre rule on [−1, 1], by Newton's iteration on
/// the Legendre polynomial Pₙ (three-term recurrence) from the asymptotic guess
/// cos(π(i + 3/4)/(n + 1/2)) (Abramowitz & Stegun 25.4.29; Press et al., *Numerical Recipes*,
/// §4.6). Exact for polynomials of degree 2n − 1.
pub(crate) fn gauss_legendre(n: usize) -> Nodes {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Nodes and weights of one rule.
pub(crate) type Nodes = Vec<(f64, f64)>;

/// The paired rules of grid cells: 8 points (the value) and 5 points (the check).
pub(crate) fn pair() -> &'static (Nodes, Nodes) {
    static PAIR: OnceLock<(Nodes, Nodes)> = OnceLock::new();
    PAIR.get_or_init(|| (gauss_legendre(8), gauss_legendre(5)))
}

/// The n-point rule, for n = 1 ..= 16, computed once per n.
pub(crate) fn rule(n: usize) -> &'static [(f64, f64)] {
    static RULES: [OnceLock<Nodes>; 16] = [const { OnceLock::new() }; 16];
    assert!((1..=16).contains(&n), "Gauss–Legendre rules of 1 to 16 points are cached");
    RULES[n - 1].get_or_init(|| gauss_legendre(n))
}

/// Nodes and weights of the (n + 1)-point Clenshaw–Curtis rule on [−1, 1] (n even): the nodes
/// cos(kπ/n), ends included, and the weights
/// w_k = (c_k/n)(1 − Σ_{j=1}^{n/2} b_j cos(2jkπ/n)/(4j² − 1)), c = 1 at the ends and 2 inside,
/// b = 1 for j = n/2 and 2 below (Trefethen, *Spectral Methods in MATLAB*, 2000, `clencurt`;
/// Waldvogel 2006). The rule of n/2 is the even-indexed nodes of this one: the pair shares its
/// evaluations. Exact for polynomials of degree n.
pub(crate) fn clenshaw_curtis(n: usize) -> Nodes {
    assert!(n >= 2 && n.is_multiple_of(2), "Clenshaw–Curtis rules here have an even n");
    (0..=n)
        .map(|k| {
            let theta = PI * k as f64 / n as f64;
            let sum: f64 = (1..=n / 2)
                .map(|j| {
                    let b = if 2 * j == n { 1.0 } else { 2.0 };
                    b * (2.0 * j as f64 * theta).cos() / (4.0 * (j * j) as f64 - 1.0)
                })
                .sum();
            let c = if k == 0 || k == n { 1.0 } else { 2.0 };
            (theta.cos(), c / n as f64 * (1.0 - sum))
        })
        .collect()
}

/// The 9-point Clenshaw–Curtis rule, whose even nodes are the 5-point one (chi-square cells).
pub(crate) fn clenshaw_curtis_9() -> &'static [(f64, f64)] {
    static NINE: OnceLock<Nodes> = OnceLock::new();
    NINE.get_or_init(|| clenshaw_curtis(8))
}

/// The 5-point Clenshaw–Curtis rule (the even nodes of [`clenshaw_curtis_9`]).
pub(crate) fn clenshaw_curtis_5() -> &'static [(f64, f64)] {
    static FIVE: OnceLock<Nodes> = OnceLock::new();
    FIVE.get_or_init(|| clenshaw_curtis(4))
}

/// The 6-point rule of the chi-square cells cut along a grid's lines.
pub(crate) fn six_point() -> &'static [(f64, f64)] {
    static SIX: OnceLock<Nodes> = OnceLock::new();
    SIX.get_or_init(|| gauss_legendre(6))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Clenshaw–Curtis: the 5-point weights are 1/15, 8/15, 12/15 (Trefethen 2000), the
    /// 9-point rule integrates x^k exactly up to k = 8 (x^10 to 7.2e-5), and its even nodes are
    /// the 5-point rule's.
    #[test]
    fn clenshaw_curtis_rules_have_their_weights_and_degree() {
        let five = clenshaw_curtis(4);
        for (got, want) in five.iter().map(|p| p.1).zip([1.0, 8.0, 12.0, 8.0, 1.0]) {
            assert!((got - want / 15.0).abs() < 1e-15, "{five:?}");
        }
        let nine = clenshaw_curtis(8);
        let moment = |k: i32| nine.iter().map(|&(x, w)| w * x.powi(k)).sum::<f64>();
        for k in 0..=8 {
            let exact = if k % 2 == 1 { 0.0 } else { 2.0 / (k as f64 + 1.0) };
            assert!((moment(k) - exact).abs() < 1e-15, "x^{k}: {}", moment(k));
        }
        assert!((moment(10) - 2.0 / 11.0).abs() > 1e-5);
        for (i, &(x, _)) in five.iter().enumerate() {
            assert_eq!(x, nine[2 * i].0);
        }
    }

    /// The 3- and 6-point nodes and weights against the values tabulated in Abramowitz &
    /// Stegun, Table 25.4; every n-point rule integrates x^(2n−2) exactly.
    #[test]
    fn rules_match_tables_and_integrate_polynomials() {
        let three = gauss_legendre(3);
        assert!((three[0].0.abs() - 0.774_596_669_241_483_4).abs() < 1e-15);
        assert!((three[1].0).abs() < 1e-15);
        assert!((three[1].1 - 8.0 / 9.0).abs() < 1e-15);
        let six = gauss_legendre(6);
        let mut nodes: Vec<f64> = six.iter().map(|p| p.0.abs()).collect();
        nodes.sort_by(f64::total_cmp);
        for (x, want) in nodes.iter().step_by(2).zip([
            0.238_619_186_083_197,
            0.661_209_386_466_265,
            0.932_469_514_203_152,
        ]) {
            assert!((x - want).abs() < 1e-14, "{x} vs {want}");
        }
        for n in [3, 5, 6, 8] {
            let rule = gauss_legendre(n);
            let k = 2 * n as i32 - 2;
            let got: f64 = rule.iter().map(|(x, w)| w * x.powi(k)).sum();
            assert!((got - 2.0 / f64::from(k + 1)).abs() < 1e-14, "n = {n}: {got}");
            let odd: f64 = rule.iter().map(|(x, w)| w * x.powi(k + 1)).sum();
            assert!(odd.abs() < 1e-14);
        }
    }
}
