//! The line lemma: a test of the corner lemma's condition from first derivatives only.
//!
//! **Line lemma** (needs only first derivatives). Let `X ⊇ δ(T)` and `V ⊇ ∂δ/∂t_k(T)` be
//! boxes (convex), `q ≤ ½·vᵀ∇²s(ξ)v` for all `ξ ∈ X`, `v ∈ V`, and `γ ≥ |∇s(ξ)·w|` for all
//! `ξ ∈ X`, `w ∈ V − V`. If `q > 0` and `ε_k·q > γ`, every line along `t_k` in the box has its
//! maximum at an end. *Proof:* let `h*` be an interior maximum point of the line, `δ* = δ(h*)`;
//! then `∇s(δ*)·∂δ/∂t_k(h*) = 0`. For a point of the line at distance `d` from `h*`,
//! `δ(h) − δ* = d·J̄` with `J̄` the mean of `∂δ/∂t_k` over the segment, `J̄ ∈ V` (convexity),
//! and Taylor's theorem on the segment `[δ*, δ(h)] ⊂ X` gives
//! `s(h) − s(h*) = d·∇s(δ*)·(J̄ − ∂δ/∂t_k(h*)) + ½d²·J̄ᵀ∇²s(ξ)J̄ ≥ q·d² − γ·|d|`, which is
//! positive for `|d| > γ/q`. The farther end of the line is at `|d| ≥ ε_k > γ/q`: it beats the
//! interior maximum, a contradiction. ∎ For the position, `s = |X − X0|²`: `q = inf |PV|²`
//! (`P` the projection on the position) and `γ ≈ 2|X − X0|·wid(V)`, so the test needs
//! `∂X/∂q_k ≠ 0` (no two wrenches meeting at the platform centre) and a Jacobian that varies
//! little over the box: the paper's two conditions for the position, made quantitative. The
//! tests of `q` and `γ` are Taylor-jet evaluations of the merit alone, over the enclosures that
//! the branch proof gives anyway, so this test is nearly free; it is tried first.

use crate::arith::ad::Jet2;
use crate::arith::interval::Interval;
use crate::arith::linalg::Mat;
use crate::model::measure::Measure;
use crate::solve::problem::IBox;

/// The line lemma for joint `k` (see the module documentation): with `V` the enclosure of
/// `∂δ/∂t_k` over the box and `X` that of `δ`, `q = inf ½·vᵀ∇²s(ξ)v` (`ξ ∈ X`, `v ∈ V`) and
/// `γ = sup |∇s(ξ)·w|` (`w ∈ V − V`), every line along `t_k` has its maximum at an end if
/// `q > 0` and `ε_k·q > γ`. Both are Taylor-jet evaluations of the merit alone.
pub(super) fn ends_dominate<const N: usize>(
    m: &Measure,
    x: &IBox<N>,
    j: &Mat<Interval, N>,
    eps: f64,
    k: usize,
) -> bool {
    let v: IBox<N> = std::array::from_fn(|i| j[i][k]);
    let curv: [Jet2<Interval>; N] = std::array::from_fn(|i| Jet2::new(x[i], v[i], Interval::ZERO));
    let q = m.merit(&curv).d2.inf();
    if !(q > 0.0) {
        return false;
    }
    // `V − V`: every difference of two vectors of the box, `[−wid, wid]` per coordinate.
    let slope: [Jet2<Interval>; N] = std::array::from_fn(|i| {
        let w = v[i].wid();
        Jet2::new(
            x[i],
            Interval::new(-w, w).unwrap_or(Interval::ENTIRE),
            Interval::ZERO,
        )
    });
    let gamma = m.merit(&slope).d1.mag();
    (Interval::point(eps) * Interval::point(q) - Interval::point(gamma)).certainly_positive()
}

#[cfg(test)]
mod tests {
    use super::*;
    fn iv(a: f64, b: f64) -> Interval {
        Interval::new(a, b).unwrap()
    }

    /// Boxes of `δ` and `dδ/dh` along a line `δ(h)`, `|h| ≤ ε`, sampled densely and widened
    /// (they enclose the curve: the functions below are smooth and slowly varying).
    fn boxes(
        f: impl Fn(f64) -> [f64; 2],
        df: impl Fn(f64) -> [f64; 2],
        eps: f64,
    ) -> (IBox<3>, Mat<Interval, 3>) {
        let (mut lo, mut hi) = ([f64::INFINITY; 4], [f64::NEG_INFINITY; 4]);
        for i in 0..=2000 {
            let h = eps * (i as f64 / 1000.0 - 1.0);
            let (v, d) = (f(h), df(h));
            for (j, x) in [v[0], v[1], d[0], d[1]].into_iter().enumerate() {
                lo[j] = lo[j].min(x);
                hi[j] = hi[j].max(x);
            }
        }
        let w = |j: usize| iv(lo[j] - 1e-3, hi[j] + 1e-3);
        let x = [w(0), w(1), Interval::ZERO];
        let mut j = [[Interval::ZERO; 3]; 3];
        j[0][0] = w(2);
        j[1][0] = w(3);
        (x, j)
    }

    /// A straight line `δ(h) = (1, h)`: `|δ|² = 1 + h²` is largest at the ends, and the line
    /// lemma proves it.
    #[test]
    fn line_lemma_proves_a_straight_segment() {
        let (x, j) = boxes(|h| [1.0, h], |_| [0.0, 1.0], 0.5);
        assert!(ends_dominate(&Measure::PLANAR_POSITION, &x, &j, 0.5, 0));
    }

    /// An arc `δ(h) = (0.5, 0) + (cos h, sin h)`: `|δ|² = 1.25 + cos h` is largest at `h = 0`,
    /// inside the segment. The lemma must not claim the ends: `q > 0` here, only the `γ` term
    /// (the variation of the Jacobian) rules it out.
    #[test]
    fn line_lemma_refuses_an_arc_with_an_interior_maximum() {
        let f = |h: f64| [0.5 + h.cos(), h.sin()];
        let df = |h: f64| [-h.sin(), h.cos()];
        let eps = 0.5;
        let (x, j) = boxes(f, df, eps);
        let s = |h: f64| f(h)[0].powi(2) + f(h)[1].powi(2);
        assert!(
            s(0.0) > s(eps) && s(0.0) > s(-eps),
            "the test curve has an interior maximum"
        );
        let v = [j[0][0], j[1][0], Interval::ZERO];
        let curv = Measure::PLANAR_POSITION.merit(&v.map(|c| Jet2::new(c, c, Interval::ZERO)));
        assert!(curv.v.inf() > 0.0, "q > 0: the refusal must come from γ");
        assert!(!ends_dominate(&Measure::PLANAR_POSITION, &x, &j, eps, 0));
        // A gently curved arc through the origin, as the branch of a robot passes through the
        // nominal pose: `|δ|² = 2R²(1 − cos(h/R))` grows with `|h|`, and the lemma proves it.
        let r = 10.0;
        let (x, j) = boxes(
            |h| [r * (1.0 - (h / r).cos()), r * (h / r).sin()],
            |h| [(h / r).sin(), (h / r).cos()],
            eps,
        );
        assert!(ends_dominate(&Measure::PLANAR_POSITION, &x, &j, eps, 0));
    }
}
