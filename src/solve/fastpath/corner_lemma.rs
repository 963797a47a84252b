//! The corner lemma, joint by joint: the monotone, signed, convex and cell-by-cell tests of
//! one measure (see the parent module for the order in which they are tried).
//!
//! **Coordinate lemma.** If for every joint `k` either `∂s/∂t_k` has a constant sign on `T`
//! (`s` monotone in `t_k`) or `∂²s/∂t_k² ≥ 0` on `T` (`s` convex in `t_k`), then the maximum
//! of `s` over `T` is attained at a corner. *Proof:* from any point, move the coordinates one
//! at a time to an end of their interval where `s` does not decrease (the upper end for a
//! non-decreasing coordinate, the lower end for a non-increasing one, the better of the two
//! ends for a convex one); after `n` moves the point is a corner and `s` has not decreased. ∎
//!
//! **Signed lemma** (orientation, torsion: `s = u²` with a signed `u`). If every `∂u/∂t_k`
//! has a constant sign on `T`, `u` is monotone in each coordinate, so both its maximum and its
//! minimum are at corners, and so is the maximum of `u²`. This is the paper's condition
//! "no two leg wrenches parallel" (`∂φ/∂q_k ≠ 0`).
//!
//! For the position (and the tilt), `s = |X − X0|²` and
//! `∂²s/∂t_k² = 2|∂X/∂t_k|² + 2(X − X0)·∂²X/∂t_k²`: it is positive as soon as `∂X/∂q_k` stays
//! away from zero (the paper's "no two wrenches meet at the platform centre"), because
//! `|X − X0|` is of the order of ε. This is the paper's edge condition (b), proved over the box
//! instead of argued from the direction of `∂X/∂q_k`; that direction's variation over the box is
//! still reported as a certified enclosure (the paper's diagnostic, Figs. 9 and 14).
//!
//! **Cell by cell.** The lemma only needs, for each joint `k`, that every line along `t_k`
//! through a *global* maximum point has its maximum at an end (then move one joint at a time
//! from a global maximum point to a corner). Split the box into cells (the pieces of the branch
//! proof, refined up to 2³ times each) and ask, cell by cell (closed cells): (i) `∂s/∂t_k` of
//! strict sign on the cell, or (for `s = u²`) `∂u/∂t_k` of strict sign (then `∂s/∂t_k`
//! vanishes only where `u = 0`, the minimum, not a maximum point unless `s ≡ 0` on the line),
//! or (ii) `∂²s/∂t_k² ≥ 0` on the cell, or (iii) the cell's merit certainly below a verified
//! corner value `L` (no global maximum point can lie there). *Proof* that then every line along
//! `t_k` through a global maximum point (value `M ≥ L`) has its maximum at an end: otherwise let
//! `a` be the smallest point of the line where `s = M`; it is interior, so `∂s/∂t_k(a) = 0`,
//! and no cell containing `a` is of kind (i) or (iii). The line meets a cell `C` containing `a`
//! in a segment `[c, a']` with `c < a` (finitely many closed cells cover a left neighbourhood
//! of `a`), and `C` is of kind (ii): if `a < a'`, the convex function has an interior maximum on
//! `[c, a']` and is constant there; if `a = a'`, convexity and `∂s/∂t_k(a) = 0` give
//! `s(h) ≥ s(a) = M` on `[c, a]`. Either way `s(c) = M` with `c < a`: a contradiction. ∎

use crate::model::measure::{Measure, MeasureKind};
use crate::model::Model;
use crate::solve::problem::{merit_second_along, IBox, Problem};

use super::line_lemma::ends_dominate;
use super::verified_corners::VerifiedCorners;
use super::{hulls, CellData, Check, Condition, FastPath, PerJoint};

/// The index in `δ` of a signed measure's coordinate (`s = u²`), if it is one.
fn signed_index(m: &Measure) -> Option<usize> {
    match m.kind {
        MeasureKind::Orientation => Some(m.offset),
        MeasureKind::Torsion => Some(m.offset + 2),
        _ => None,
    }
}

pub(super) fn analyse_measure<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    m: &Measure,
    data: &[CellData<N>],
    root: &IBox<N>,
    verified: &mut VerifiedCorners<N>,
    line_lemma: bool,
) -> FastPath {
    let all_cells = |f: &dyn Fn(&CellData<N>) -> bool| data.iter().all(f);
    let grads: Vec<IBox<N>> = data
        .iter()
        .map(|d| p.merit_gradient(m, &d.x, &d.jac))
        .collect();
    let monotone: PerJoint = (0..N)
        .map(|k| {
            Check::of(
                grads.iter().all(|g| g[k].certainly_nonnegative())
                    || grads.iter().all(|g| g[k].certainly_nonpositive()),
            )
        })
        .collect();
    // The line lemma over the hull of the cells (the enclosures of δ and dδ/dt over the box).
    let (xh, jh) = hulls(data);
    let ends: PerJoint = (0..N)
        .map(|k| Check::of(line_lemma && ends_dominate(m, &xh, &jh, p.eps_inner[k], k)))
        .collect();
    let signed_idx = signed_index(m);
    let mut conditions = vec![Condition {
        name: "monotone",
        description: "the merit's derivative along the joint has one sign over the box",
        per_joint: monotone,
    }];
    let mut per_joint: Vec<bool> = (0..N)
        .map(|k| monotone[k] == Check::Proved || ends[k] == Check::Proved)
        .collect();
    match m.kind {
        MeasureKind::Orientation | MeasureKind::Torsion => {
            let idx = signed_idx.unwrap_or(m.offset);
            // Signed lemma: `u` monotone in every joint.
            let signed: PerJoint = (0..N)
                .map(|k| {
                    Check::of(
                        all_cells(&|d| d.jac.j[idx][k].certainly_positive())
                            || all_cells(&|d| d.jac.j[idx][k].certainly_negative()),
                    )
                })
                .collect();
            if signed.iter().all(|c| *c == Check::Proved) {
                per_joint = vec![true; N];
            }
            let (name, description) = rate_condition(m.kind);
            conditions.push(Condition {
                name,
                description,
                per_joint: signed,
            });
        }
        MeasureKind::Position | MeasureKind::Tilt => {
            let o = m.offset;
            let (name, description) = rate_condition(m.kind);
            conditions.push(Condition {
                name,
                description,
                per_joint: (0..N)
                    .map(|k| {
                        Check::of(all_cells(&|d| {
                            // Planar position and tilt: two components; spatial position:
                            // three (any one bounded away from zero suffices).
                            let dim = if m.kind == MeasureKind::Position {
                                m.dim
                            } else {
                                2
                            };
                            (0..dim).any(|c| !d.jac.j[o + c][k].contains(0.0))
                        }))
                    })
                    .collect(),
            });
        }
    }
    conditions.push(Condition {
        name: "ends_dominate",
        description: "line lemma: along every line parallel to the joint's axis, the merit at \
                      the farther end exceeds any interior critical value (from the enclosure \
                      of d(delta)/dq over the box: eps*q > gamma)",
        per_joint: ends,
    });
    // The cell-by-cell tests: where the tests above leave a joint unproved, or once the second
    // derivatives are computed (before that, no cell is known convex).
    let second = data.iter().all(|d| d.w.is_some());
    if second || !per_joint.iter().all(|b| *b) {
        // Per cell and joint: the merit is convex along the joint on the cell (false where the
        // second derivatives are not computed).
        let conv: Vec<[bool; N]> = data
            .iter()
            .map(|d| {
                std::array::from_fn(|k| {
                    d.w.as_ref().and_then(|w| w[k].as_ref()).is_some_and(|w| {
                        merit_second_along(m, &d.x, &d.jac, k, w)
                            .is_some_and(|v| v.certainly_nonnegative())
                    })
                })
            })
            .collect();
        let convex: PerJoint = (0..N)
            .map(|k| Check::of(conv.iter().all(|c| c[k])))
            .collect();
        // Cells whose merit is certainly below a verified corner value cannot hold a maximum
        // point: the cell-by-cell arguments below need not hold there (the corner lemma is
        // applied from a global maximum point, moving one joint at a time along lines whose
        // maximum is the global one).
        let irrelevant = irrelevant_cells(p, m, data, root, verified);
        for k in 0..N {
            per_joint[k] |= conv.iter().zip(&irrelevant).all(|(c, irr)| *irr || c[k]);
        }
        // Cell by cell (see the module documentation): on a cell where `∂s/∂t_k` has a strict
        // sign, no point is critical along `t_k`; for a signed measure (`s = u²`), on a cell
        // where `∂u/∂t_k` has one sign, the only critical points along `t_k` are where
        // `u = 0` (the minimum); on a cell where `s` is convex along `t_k` it has no strict
        // interior maximum. If every relevant cell is one of these, every line along `t_k`
        // through a global maximum point has its maximum at an end (a plateau would need
        // `∂s/∂t_k = 0` at a boundary point of a cell of the first two kinds, or a convex
        // cell whose maximum is not at its ends).
        let cell_wise: PerJoint = (0..N)
            .map(|k| {
                Check::of(data.iter().zip(&grads).zip(&conv).zip(&irrelevant).all(
                    |(((d, g), c), irr)| {
                        let signed = signed_idx.is_some_and(|idx| {
                            let u = d.jac.j[idx][k];
                            u.certainly_positive() || u.certainly_negative()
                        });
                        *irr || c[k]
                            || signed
                            || g[k].certainly_positive()
                            || g[k].certainly_negative()
                    },
                ))
            })
            .collect();
        if second {
            conditions.push(Condition {
                name: "convex",
                description: "the merit's second derivative along the joint is >= 0 over the box \
                          (no maximum inside an edge)",
                per_joint: convex,
            });
        }
        for k in 0..N {
            per_joint[k] |= cell_wise[k] == Check::Proved;
        }
        conditions.push(Condition {
            name: "no_interior_max_along_joint",
            description: "cell by cell, the merit (or the signed error) is strictly monotone \
                          along the joint, or the merit is convex along it, or the cell is \
                          certainly below a verified corner value (a parallel-wrench \
                          configuration inside the box is then a minimum, as the paper argues \
                          for the 3-RPR)",
            per_joint: cell_wise,
        });
    }
    let exact = per_joint.iter().all(|b| *b);
    conditions.push(Condition {
        name: "corner_lemma",
        description: "for each joint, every line along it in the box has its maximum at an end \
                      (by the tests above): the maximum is at a corner",
        per_joint: per_joint.into_iter().map(Check::of).collect(),
    });
    FastPath {
        corners_exact: exact,
        conditions,
        direction_variation_deg: None,
        certified: None,
        certified_corner: None,
        corner_estimate: None,
    }
}

/// Per cell, whether its merit is certainly below the best verified corner value (a lower
/// bound of the maximum): such a cell holds no maximum point.
fn irrelevant_cells<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    m: &Measure,
    data: &[CellData<N>],
    root: &IBox<N>,
    verified: &mut VerifiedCorners<N>,
) -> Vec<bool> {
    let corner_lower = (0..1usize << N)
        .map(|mask| {
            verified
                .get(p, mask, root)
                .map_or(f64::NEG_INFINITY, |x| m.merit(&x).inf())
        })
        .fold(f64::NEG_INFINITY, f64::max);
    data.iter()
        .map(|d| m.merit(&d.x).certainly_below(corner_lower))
        .collect()
}

/// Name and description of the paper's derivative condition for a measure: the rate of the
/// signed error (orientation, torsion) or of the position or axis (position, tilt) with
/// respect to each joint does not vanish over the box.
fn rate_condition(kind: MeasureKind) -> (&'static str, &'static str) {
    match kind {
        MeasureKind::Orientation => (
            "no_parallel_wrenches",
            "d(phi)/dq_k != 0 over the box: no two leg wrenches parallel \
             (signed lemma: the orientation is monotone in every joint)",
        ),
        MeasureKind::Torsion => (
            "torsion_monotone",
            "d(torsion)/dq_k != 0 over the box (signed lemma)",
        ),
        MeasureKind::Position => (
            "no_wrenches_meeting_at_centre",
            "dX/dq_k != 0 over the box: no two leg wrenches intersect at the platform centre",
        ),
        MeasureKind::Tilt => ("tilt_rate_nonzero", "d(axis)/dq_k != 0 over the box"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::interval::Interval;
    use crate::solve::fastpath::{cell_data, refine};
    /// Where the corners underestimate (the Agile Eye case of `tests/fastpath.rs`: the tilt
    /// maximum inside an edge), no cell declared irrelevant may reach the verified value at
    /// the branch and bound's witness, at any refinement level of the fast path. (Teeth: a
    /// corner bound overstated 1.5× fails it; at these cell sizes the merit enclosures near
    /// the maximum are about twice the maximum, so milder errors change no cell.)
    #[test]
    fn cells_declared_irrelevant_are_below_the_maximum() {
        use crate::arith::scalar::Real;
        use crate::model::agile_eye::AgileEye;
        use crate::solve::bnb::{maximise, Options, Status};
        let pose =
            [0.12755865265981098, 1.0893761968370783, 1.2822897661325172].map(Real::from_f64);
        let m = AgileEye::default();
        let p = Problem::new(&m, &pose, &[Real::from_f64(1f64.to_radians()); 3]).unwrap();
        let root = p.root.clone().unwrap();
        let tilt = Measure::TILT;
        let opts = Options {
            rel_tol: 1e-9,
            ..Options::default()
        };
        let b = maximise(&p, tilt, &opts);
        assert_eq!(b.status, Status::Certified);
        let w = b.witness.unwrap().map(Interval::point);
        let lower = tilt.merit(&p.enclose_vertex(&w, &root).unwrap()).inf();
        let mut cells: Vec<(usize, IBox<3>, IBox<3>)> = p
            .pieces
            .iter()
            .enumerate()
            .map(|(i, pc)| (i, pc.t, pc.x))
            .collect();
        let (mut declared, mut total) = (0, 0);
        for _ in 0..3 {
            let data = cell_data(&p, &cells).unwrap();
            let irr = irrelevant_cells(&p, &tilt, &data, &root, &mut VerifiedCorners::new());
            for (d, irr) in data.iter().zip(&irr) {
                if *irr {
                    declared += 1;
                    assert!(tilt.merit(&d.x).sup() < lower, "cell {:?}", d.t);
                }
                total += 1;
            }
            cells = refine(&p, &cells);
        }
        // The test has teeth: some cells are declared irrelevant, and not all.
        assert!(declared > 0 && declared < total, "{declared} of {total}");
    }
}
