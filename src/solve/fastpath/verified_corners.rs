//! Verified corner enclosures, and the certificate they give once the maximum is proved to be
//! at a corner.
//!
//! **Which corners are verified.** Every corner `t_c` first gets a cheap enclosure from the
//! mean-value form at the nominal pose, `δ(t_c) = ∫₀¹ δ'(s·t_c)·t_c ds ∈ J·t_c` (`δ(0) = 0`
//! exactly; `J` encloses `dδ/dt` over the convex box, so it contains the mean), hence an upper
//! bound `ŝ_c` of its merit. Corners are verified (tight enclosure, one interval residual) in
//! decreasing order of `ŝ_c`, until the best verified lower bound `L` reaches the next `ŝ_c`:
//! every corner not verified then has a merit `≤ ŝ_c ≤ L`, so the maximum over the corners lies
//! in `[L, U]` with `U` the largest verified upper bound, and the corner of `L` is its witness.

use crate::arith::interval::Interval;
use crate::arith::linalg::Mat;
use crate::model::measure::Measure;
use crate::model::Model;
use crate::solve::problem::{IBox, Problem};

/// The certified `[lower, upper]` of the maximum of a measure over the corners, the corner of
/// the lower bound as signs (`"+-+"`) and the measure at the midpoint of that corner's
/// enclosure (an estimate); `None` if a corner that matters cannot be enclosed.
/// Only the corners whose cheap bound (from `cheap_boxes`, see [`mean_value_corners`]) exceeds
/// the best verified value are verified (see the module documentation).
pub(super) fn corner_certificate<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    m: &Measure,
    root: &IBox<N>,
    cheap_boxes: &[IBox<N>],
    verified: &mut VerifiedCorners<N>,
) -> Option<([f64; 2], String, f64)> {
    let mut cheap: Vec<(f64, usize)> = cheap_boxes
        .iter()
        .enumerate()
        .map(|(mask, x)| {
            // An empty or unbounded enclosure (never expected) forces verification.
            let b = m.merit(x).sup();
            (if b.is_finite() { b } else { f64::INFINITY }, mask)
        })
        .collect();
    // Largest bound first.
    cheap.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut lo = 0.0f64;
    let mut hi = 0.0f64;
    let mut arg = None;
    let mut estimate = 0.0;
    for (bound, mask) in cheap {
        if arg.is_some() && bound <= lo {
            break;
        }
        let x = verified.get(p, mask, root)?;
        let s = m.merit(&x);
        if !(s.is_bounded_nonempty()) {
            return None;
        }
        if arg.is_none() || s.inf() > lo {
            lo = s.inf().max(0.0);
            arg = Some(mask);
            let mid: [f64; N] = x.map(|v| v.mid());
            estimate = m.value_f64(m.merit(&mid));
        }
        hi = hi.max(s.sup());
    }
    let arg = arg?;
    let bounds = [
        m.value(Interval::point(lo)).inf().max(0.0),
        m.value(Interval::point(hi)).sup(),
    ];
    Some((
        bounds,
        (0..N)
            .map(|k| if arg >> k & 1 == 1 { '+' } else { '-' })
            .collect(),
        estimate.max(bounds[0]).min(bounds[1]),
    ))
}

/// Cheap enclosures of the branch at the `2ⁿ` corners (mask order) from the mean-value form at
/// the nominal pose, `δ(t_c) ∈ J·t_c ∩ root`, with `j` enclosing `dδ/dt` over the whole box.
pub(super) fn mean_value_corners<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    root: &IBox<N>,
    j: &Mat<Interval, N>,
) -> Vec<IBox<N>> {
    (0..1usize << N)
        .map(|mask| {
            let t = corner_box(p, mask);
            std::array::from_fn(|i| {
                let mut acc = j[i][0] * t[0];
                for k in 1..N {
                    acc = acc + j[i][k] * t[k];
                }
                acc.intersect(root[i])
            })
        })
        .collect()
}

/// The joint box of corner `mask` of the exact box (bit `k` set: `t_k = +ε_k`), over the tiny
/// interval `[ε_inf, ε_sup]` of the ε enclosure so that it covers the exact corner.
fn corner_box<M: Model<N>, const N: usize>(p: &Problem<'_, M, N>, mask: usize) -> IBox<N> {
    std::array::from_fn(|k| {
        let (lo, hi) = (p.eps_inner[k], p.t_outer[k].sup());
        let iv = Interval::new(lo, hi).unwrap_or(Interval::point(hi));
        if mask >> k & 1 == 1 {
            iv
        } else {
            -iv
        }
    })
}

/// The verified enclosures of the corners computed so far (mask order), shared by the
/// measures of one fast-path analysis.
pub(super) struct VerifiedCorners<const N: usize>(Vec<Option<Option<IBox<N>>>>);

impl<const N: usize> VerifiedCorners<N> {
    pub(super) fn new() -> Self {
        VerifiedCorners(vec![None; 1 << N])
    }
    /// The enclosure of corner `mask`, computed on first use (`None` if it cannot be
    /// enclosed).
    pub(super) fn get<M: Model<N>>(
        &mut self,
        p: &Problem<'_, M, N>,
        mask: usize,
        root: &IBox<N>,
    ) -> Option<IBox<N>> {
        *self.0[mask].get_or_insert_with(|| p.enclose_vertex(&corner_box(p, mask), root))
    }
}

/// Verified pose enclosures at the `2ⁿ` corners of the exact box (each over the tiny
/// interval `[ε_inf, ε_sup]` of the ε enclosure, so that it covers the exact corner).
pub fn corner_enclosures<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    root: &IBox<N>,
) -> Vec<IBox<N>> {
    let mut out = Vec::with_capacity(1 << N);
    for mask in 0..1usize << N {
        match p.enclose_vertex(&corner_box(p, mask), root) {
            Some(x) => out.push(x),
            None => return Vec::new(),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::fastpath::{cell_data, hulls};
    /// The certificate from the corners that the cheap bounds cannot rule out is the one from
    /// all `2ⁿ` verified corners: the same lower bound (the best corner is always verified) and
    /// an upper bound no larger, at poses over each robot's workspace.
    #[test]
    fn skipped_corners_do_not_change_the_certificate() {
        use crate::arith::scalar::Real;
        use crate::model::{agile_eye::AgileEye, prr3::Prr3, rpr3::Rpr3};
        fn check<M: Model<3>>(m: &M, pose: [Real; 3], eps: Real) -> usize {
            let p = Problem::new(m, &pose, &[eps; 3]).unwrap();
            let Ok(root) = p.root.clone() else { return 0 };
            let data = cell_data(&p, &[(0, p.pieces[0].t, p.pieces[0].x)]).unwrap();
            let (_, jh) = hulls(&data);
            let cheap = mean_value_corners(&p, &root, &jh);
            let all = corner_enclosures(&p, &root);
            assert_eq!(all.len(), 8);
            let mut checked = 0;
            for meas in m.measures() {
                let ([l, u], arg, est) =
                    corner_certificate(&p, meas, &root, &cheap, &mut VerifiedCorners::new())
                        .unwrap();
                assert!(l <= est && est <= u, "{pose:?} {}", meas.key());
                let (mut lo, mut hi, mut best) = (0.0f64, 0.0f64, 0);
                for (mask, x) in all.iter().enumerate() {
                    let s = meas.merit(x);
                    if s.inf() > lo {
                        (lo, best) = (s.inf(), mask);
                    }
                    hi = hi.max(s.sup());
                }
                let full_l = meas.value(Interval::point(lo)).inf().max(0.0);
                let full_u = meas.value(Interval::point(hi)).sup();
                assert_eq!(l, full_l, "{pose:?} {}", meas.key());
                assert!(
                    u <= full_u && u >= l,
                    "{pose:?} {}: {u} vs {full_u}",
                    meas.key()
                );
                let signs: String = (0..3)
                    .map(|k| if best >> k & 1 == 1 { '+' } else { '-' })
                    .collect();
                assert_eq!(arg, signs);
                checked += 1;
            }
            checked
        }
        let d = |x: f64| Real::from_f64(x);
        let deg = |x: f64| Real::degrees(x);
        let mut n = 0;
        for i in 0..12 {
            let a = i as f64 * 0.52;
            let (c, s) = (a.cos(), a.sin());
            n += check(
                &Rpr3::default(),
                [d(0.15 * c), d(0.15 * s), deg(10.0 * s)],
                d(2e-4),
            );
            n += check(
                &Prr3::default(),
                [d(0.1 * c), d(0.08 * s), deg(10.0 * c)],
                d(1e-5),
            );
            n += check(
                &AgileEye::default(),
                [
                    deg(30.0 * i as f64),
                    deg(10.0 + 5.0 * i as f64),
                    deg(20.0 * c),
                ],
                deg(0.01),
            );
        }
        assert!(n >= 60, "only {n} certificates compared");
    }
}
