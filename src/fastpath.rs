//! The corner fast path of the papers, *proved* with interval enclosures over the whole box.
//!
//! # The argument
//! Let `s(t)` be a measure's merit over the input-error box `T` (see [`crate::measure`]).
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
//!
//! All derivatives are enclosed over `X × T` (the proved branch enclosure times the box) with
//! the implicit-function theorem and Taylor jets (see [`crate::problem`]). Where the conditions
//! are proved, the maximum is at a corner and the verified enclosures of the pose at the `2ⁿ`
//! corners give the certificate directly: no branch and bound.
//!
//! **Which corners are verified.** Every corner `t_c` first gets a cheap enclosure from the
//! mean-value form at the nominal pose, `δ(t_c) = ∫₀¹ δ'(s·t_c)·t_c ds ∈ J·t_c` (`δ(0) = 0`
//! exactly; `J` encloses `dδ/dt` over the convex box, so it contains the mean), hence an upper
//! bound `ŝ_c` of its merit. Corners are verified (tight enclosure, one interval residual) in
//! decreasing order of `ŝ_c`, until the best verified lower bound `L` reaches the next `ŝ_c`:
//! every corner not verified then has a merit `≤ ŝ_c ≤ L`, so the maximum over the corners lies
//! in `[L, U]` with `U` the largest verified upper bound, and the corner of `L` is its witness.

use serde::Serialize;

use crate::ad::Jet2;
use crate::bnb::Options;
use crate::interval::Interval;
use crate::linalg::Mat;
use crate::measure::{Measure, MeasureKind};
use crate::model::Model;
use crate::problem::{merit_second_along, IBox, JacobianEnclosure, Problem};

/// Outcome of one interval test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Check {
    /// Proved over the whole box.
    Proved,
    /// Not proved: the enclosure allows a violation somewhere in the box.
    NotProved,
}

impl Check {
    fn of(b: bool) -> Check {
        if b {
            Check::Proved
        } else {
            Check::NotProved
        }
    }
}

/// One named condition, per joint.
#[derive(Clone, Debug, Serialize)]
pub struct Condition {
    /// Machine name (`monotone`, `convex`, `no_parallel_wrenches`, …).
    pub name: &'static str,
    /// What it means.
    pub description: &'static str,
    /// Per joint.
    pub per_joint: PerJoint,
}

impl Condition {
    /// Whether it holds for every joint.
    pub fn all(&self) -> bool {
        self.per_joint.iter().all(|c| *c == Check::Proved)
    }
}

/// The outcomes of one test per joint (at most 32 joints), stored as bits; serialised as a
/// list of `"proved"` / `"not_proved"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct PerJoint {
    len: u8,
    proved: u32,
}

impl PerJoint {
    /// Number of joints.
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }
    /// Whether there are no joints.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The outcomes in joint order.
    pub fn iter(&self) -> impl Iterator<Item = &'static Check> {
        let bits = self.proved;
        (0..self.len()).map(move |k| check_bit(bits, k))
    }
}

/// The outcome stored in bit `k`.
fn check_bit(bits: u32, k: usize) -> &'static Check {
    if bits >> k & 1 == 1 {
        &Check::Proved
    } else {
        &Check::NotProved
    }
}

impl std::ops::Index<usize> for PerJoint {
    type Output = Check;
    fn index(&self, k: usize) -> &Check {
        assert!(k < self.len(), "joint {k} out of range");
        check_bit(self.proved, k)
    }
}

impl FromIterator<Check> for PerJoint {
    fn from_iter<I: IntoIterator<Item = Check>>(iter: I) -> Self {
        let mut out = PerJoint::default();
        for c in iter {
            assert!(out.len < 32, "at most 32 joints");
            if c == Check::Proved {
                out.proved |= 1 << out.len;
            }
            out.len += 1;
        }
        out
    }
}

impl Serialize for PerJoint {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

/// The fast-path analysis of one measure.
#[derive(Clone, Debug, Serialize)]
pub struct FastPath {
    /// Whether the maximum is proved to be at a corner.
    pub corners_exact: bool,
    /// The interval tests.
    pub conditions: Vec<Condition>,
    /// Certified upper bound of the variation of the direction of `∂X/∂q_k` over the box (deg)
    /// (position and tilt only; `None` where the enclosure contains zero).
    pub direction_variation_deg: Option<Vec<Option<f64>>>,
    /// When `corners_exact`: certified `[lower, upper]` of the maximum (SI) from the verified
    /// corner enclosures.
    pub certified: Option<[f64; 2]>,
    /// The corner of the certified maximum, as signs (`"+-+"`).
    pub certified_corner: Option<String>,
    /// The measure at that corner, evaluated at the midpoint of its verified enclosure (an
    /// estimate inside `certified`, as accurate as the float corner path's value).
    pub corner_estimate: Option<f64>,
}

/// Runs the fast path for every measure; `None` if the branch is not proved. Every test is
/// made on every piece of the branch proof (see [`Problem::pieces`]): a derivative that has
/// one sign on every piece has it on the whole box.
///
/// The tests are made in order of cost: first those that need only the enclosure of `dδ/dt`
/// over each piece (monotone, signed, line lemma); then, for the measures still unproved (or
/// when the direction diagnostic is requested), the second derivatives; then finer cells.
///
/// Uses `opts.direction_diagnostic` (compute the diagnostic; ignored for more than three
/// joints) and `opts.line_lemma`.
pub fn analyse<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    measures: &[Measure],
    opts: &Options,
) -> Option<Vec<FastPath>> {
    // The direction diagnostic is for 3-DOF robots (see `direction_variation`).
    let (diagnostic, line_lemma) = (opts.direction_diagnostic && N <= 3, opts.line_lemma);
    let root = *p.root.as_ref().ok()?;
    // Cells: the pieces first; where a measure is not proved, every cell is split in 2ⁿ
    // (three times at most) and the tests are repeated on the finer cells (still over the
    // whole box).
    let mut cells: Vec<(usize, IBox<N>, IBox<N>)> = p
        .pieces
        .iter()
        .enumerate()
        .map(|(i, pc)| (i, pc.t, pc.x))
        .collect();
    let mut data = cell_data(p, &cells)?;
    let mut verified = VerifiedCorners::new();
    let mut out: Vec<FastPath> = measures
        .iter()
        .map(|m| analyse_measure(p, m, &data, &root, &mut verified, line_lemma))
        .collect();
    if diagnostic {
        with_second_derivatives(p, &mut data);
        for (m, f) in measures.iter().zip(out.iter_mut()) {
            f.direction_variation_deg = direction_variation(p, m, &data);
        }
    }
    for level in 0..4 {
        if out.iter().all(|f| f.corners_exact) {
            break;
        }
        if level > 0 {
            if cells.len() << N > 512 {
                break;
            }
            cells = refine(p, &cells);
            data = cell_data(p, &cells)?;
        }
        with_second_derivatives(p, &mut data);
        for (m, f) in measures.iter().zip(out.iter_mut()) {
            if !f.corners_exact {
                let variation = f.direction_variation_deg.take();
                *f = analyse_measure(p, m, &data, &root, &mut verified, line_lemma);
                f.direction_variation_deg = variation;
            }
        }
    }
    let mut cheap: Option<Vec<IBox<N>>> = None;
    for (m, f) in measures.iter().zip(out.iter_mut()) {
        if f.corners_exact {
            let cheap = cheap.get_or_insert_with(|| mean_value_corners(p, &root, &hulls(&data).1));
            match corner_certificate(p, m, &root, cheap, &mut verified) {
                Some((bounds, corner, estimate)) => {
                    f.certified = Some(bounds);
                    f.certified_corner = Some(corner);
                    f.corner_estimate = Some(estimate);
                }
                None => f.corners_exact = false,
            }
        }
    }
    Some(out)
}

struct CellData<const N: usize> {
    t: IBox<N>,
    x: IBox<N>,
    jac: JacobianEnclosure<N>,
    /// `½·∂²δ/∂t_k²` over the cell, per joint, once computed (shared by all measures).
    w: Option<Vec<Option<IBox<N>>>>,
}

fn cell_data<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    cells: &[(usize, IBox<N>, IBox<N>)],
) -> Option<Vec<CellData<N>>> {
    // Exact capacity (a collect into `Option<Vec>` would reserve for four cells, which is
    // beyond the allocator's fast path for one).
    let mut out = Vec::with_capacity(cells.len());
    for (_, t, x) in cells {
        out.push(CellData {
            t: *t,
            x: *x,
            jac: p.jacobian(x, t)?,
            w: None,
        });
    }
    Some(out)
}

fn with_second_derivatives<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    data: &mut [CellData<N>],
) {
    for d in data.iter_mut().filter(|d| d.w.is_none()) {
        d.w = Some(
            (0..N)
                .map(|k| p.delta_second_derivative(&d.x, &d.t, &d.jac, k))
                .collect(),
        );
    }
}

/// Splits every cell in `2ⁿ` and encloses the branch on each half-size cell.
fn refine<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    cells: &[(usize, IBox<N>, IBox<N>)],
) -> Vec<(usize, IBox<N>, IBox<N>)> {
    let mut out = Vec::with_capacity(cells.len() << N);
    for (piece, t, x) in cells {
        for mask in 0..1usize << N {
            let st: IBox<N> = std::array::from_fn(|k| {
                let m = t[k].mid();
                let h = if mask >> k & 1 == 1 {
                    Interval::new(m, t[k].sup())
                } else {
                    Interval::new(t[k].inf(), m)
                };
                h.unwrap_or(t[k])
            });
            let c = p
                .centre_f(&st.map(|v| v.mid()))
                .unwrap_or_else(|| x.map(|v| v.mid()));
            let sx = p.enclose_in(&p.pieces[*piece], &st, &c, x).unwrap_or(*x);
            out.push((*piece, st, sx));
        }
    }
    out
}

/// The index in `δ` of a signed measure's coordinate (`s = u²`), if it is one.
fn signed_index(m: &Measure) -> Option<usize> {
    match m.kind {
        MeasureKind::Orientation => Some(m.offset),
        MeasureKind::Torsion => Some(m.offset + 2),
        _ => None,
    }
}

/// The line lemma for joint `k` (see the module documentation): with `V` the enclosure of
/// `∂δ/∂t_k` over the box and `X` that of `δ`, `q = inf ½·vᵀ∇²s(ξ)v` (`ξ ∈ X`, `v ∈ V`) and
/// `γ = sup |∇s(ξ)·w|` (`w ∈ V − V`), every line along `t_k` has its maximum at an end if
/// `q > 0` and `ε_k·q > γ`. Both are Taylor-jet evaluations of the merit alone.
fn ends_dominate<const N: usize>(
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

fn analyse_measure<M: Model<N>, const N: usize>(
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

/// The hulls of the cells' enclosures of `δ` and of `dδ/dt` (enclosures over the whole box).
fn hulls<const N: usize>(data: &[CellData<N>]) -> (IBox<N>, Mat<Interval, N>) {
    let mut x = data[0].x;
    let mut j = data[0].jac.j;
    for d in &data[1..] {
        for i in 0..N {
            x[i] = x[i].hull(d.x[i]);
            for k in 0..N {
                j[i][k] = j[i][k].hull(d.jac.j[i][k]);
            }
        }
    }
    (x, j)
}

/// The certified `[lower, upper]` of the maximum of a measure over the corners, the corner of
/// the lower bound as signs (`"+-+"`) and the measure at the midpoint of that corner's
/// enclosure (an estimate); `None` if a corner that matters cannot be enclosed.
/// Only the corners whose cheap bound (from `cheap_boxes`, see [`mean_value_corners`]) exceeds
/// the best verified value are verified (see the module documentation).
fn corner_certificate<M: Model<N>, const N: usize>(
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
fn mean_value_corners<M: Model<N>, const N: usize>(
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

/// The certified direction diagnostic of a position or tilt measure (`None` for the others):
/// per joint, an upper bound of the variation of the direction of `∂X/∂q_k` over the box (deg).
fn direction_variation<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    m: &Measure,
    data: &[CellData<N>],
) -> Option<Vec<Option<f64>>> {
    // A direction angle in the plane: the planar position, and the tilt axis `(g1, g2)`; not
    // for a spatial position.
    // Not for six joints either: the paper's diagnostic is for the 3-DOF robots, and at
    // N = 6 it would cost about four times the certificate itself.
    if !matches!(m.kind, MeasureKind::Position | MeasureKind::Tilt)
        || (m.kind == MeasureKind::Position && m.dim != 2)
        || N > 3
    {
        return None;
    }
    let angles: Vec<[Option<Interval>; N]> =
        data.iter().map(|d| column_angles(p, d, m.offset)).collect();
    Some(
        (0..N)
            .map(|k| {
                let mut hull: Option<Interval> = None;
                for a in &angles {
                    let a = a[k]?;
                    hull = Some(hull.map_or(a, |h| h.hull(a)));
                }
                let h = hull?;
                let w = Interval::point(h.sup()) - Interval::point(h.inf());
                Some((w * Interval::point(180.0) / Interval::PI).sup())
            })
            .collect(),
    )
}

/// The verified enclosures of the corners computed so far (mask order), shared by the
/// measures of one fast-path analysis.
struct VerifiedCorners<const N: usize>(Vec<Option<Option<IBox<N>>>>);

impl<const N: usize> VerifiedCorners<N> {
    fn new() -> Self {
        VerifiedCorners(vec![None; 1 << N])
    }
    /// The enclosure of corner `mask`, computed on first use (`None` if it cannot be
    /// enclosed).
    fn get<M: Model<N>>(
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

/// Enclosures of the angles (radians, from the nominal direction) of the columns
/// `(∂δ_o/∂t_k, ∂δ_{o+1}/∂t_k)` over a cell, for the direction diagnostic. Each column is
/// written in the frame of its nominal direction `(c, s)` (parallel `c·a + s·b`, perpendicular
/// `c·b − s·a`) *before* the mean-value form
/// `J_k(t) ∈ J_k(t_c) + Σ_j ∂²δ/∂t_k∂t_j(cell)·(t_j − t_c,j)` is summed, so that a change of the
/// column's length does not leak into its perpendicular component; the mixed derivatives come
/// from Taylor jets (`∂²δ/∂t_k∂t_j = w(e_k + e_j) − w(e_k) − w(e_j)`, `w` the half second
/// derivative along a direction). The width is of second order in the cell size. Each angle is
/// intersected with the one of the plain enclosure of `J` over the cell.
fn column_angles<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    d: &CellData<N>,
    o: usize,
) -> [Option<Interval>; N] {
    let plain: [Option<Interval>; N] = std::array::from_fn(|k| {
        direction_angle(p.jf[o][k], p.jf[o + 1][k], d.jac.j[o][k], d.jac.j[o + 1][k])
    });
    let Some(mv) = mean_value_columns(p, d, o) else {
        return plain;
    };
    std::array::from_fn(|k| {
        let [par, perp] = mv[k];
        let a = angle_of(par, perp);
        match (a, plain[k]) {
            (Some(a), Some(b)) => Some(a.intersect(b)).filter(|v| !v.is_empty()),
            (a, b) => a.or(b),
        }
    })
}

/// Per column `k`: enclosures of the (parallel, perpendicular) components of
/// `(∂δ_o/∂t_k, ∂δ_{o+1}/∂t_k)` over the cell in the frame of its nominal direction
/// (mean-value form, see [`column_angles`]).
fn mean_value_columns<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    d: &CellData<N>,
    o: usize,
) -> Option<[[Interval; 2]; N]> {
    let tc: [f64; N] = d.t.map(|v| v.mid());
    let tcb: IBox<N> = tc.map(Interval::point);
    let center = p.centre_f(&tc)?;
    let xc = p.enclose(&tcb, &center, &d.x)?;
    let jc = p.jacobian(&xc, &tcb)?;
    let w: Vec<&IBox<N>> =
        d.w.as_ref()?
            .iter()
            .map(|w| w.as_ref())
            .collect::<Option<_>>()?;
    let mut mixed = vec![[[Interval::ZERO; N]; N]; N];
    for k in 0..N {
        mixed[k][k] = w[k].map(|v| Interval::point(2.0) * v);
        for j in k + 1..N {
            let mut u = [0.0; N];
            u[k] = 1.0;
            u[j] = 1.0;
            let wkj = p.delta_second_along(&d.x, &d.t, &d.jac, &u)?;
            let m: IBox<N> = std::array::from_fn(|i| wkj[i] - w[k][i] - w[j][i]);
            mixed[k][j] = m;
            mixed[j][k] = m;
        }
    }
    let mut out = [[Interval::ZERO; 2]; N];
    for k in 0..N {
        let rot = nominal_frame(p.jf[o][k], p.jf[o + 1][k])?;
        let mut acc = rot(jc.j[o][k], jc.j[o + 1][k]);
        for j in 0..N {
            let dt = d.t[j] - tcb[j];
            let h = rot(mixed[k][j][o], mixed[k][j][o + 1]);
            acc = [acc[0] + h[0] * dt, acc[1] + h[1] * dt];
        }
        out[k] = acc;
    }
    Some(out)
}

/// Enclosure of `atan2(y, x)` for `x > 0` (radians); `None` if `x` may be `≤ 0`.
fn angle_of(x: Interval, y: Interval) -> Option<Interval> {
    if !x.certainly_positive() {
        return None;
    }
    // The angle is atan(z) with z = y/x, and atan(z) ∈ z + [−1, 1]·|z|³/3: no general atan call.
    let z = y / x;
    let m = z.mag();
    if !(m < 0.5) {
        return Some(y.atan2(x));
    }
    let r = (Interval::point(m).sqr() * Interval::point(m) / Interval::point(3.0)).sup();
    Some(z.inflate(r))
}

/// Enclosure of the angles (radians) of the vectors in the box `(a, b)`, measured from the
/// nominal direction `(a0, b0)`; `None` if the box may contain the zero vector or spans too
/// wide an angle.
fn direction_angle(a0: f64, b0: f64, a: Interval, b: Interval) -> Option<Interval> {
    let [x, y] = nominal_frame(a0, b0)?(a, b);
    angle_of(x, y)
}

/// The rotation by `−angle(a0, b0)` (it shifts all angles by the same amount, so the nominal
/// direction lands near `+x`): `(a, b) ↦ (c·a + s·b, c·b − s·a)` with `(c, s)` the float unit
/// vector of `(a0, b0)` (its rounding only scales, it does not change angles); `None` for a
/// zero nominal direction.
fn nominal_frame(a0: f64, b0: f64) -> Option<impl Fn(Interval, Interval) -> [Interval; 2]> {
    let n = a0.hypot(b0);
    if !(n > 0.0) {
        return None;
    }
    let (c, s) = (Interval::point(a0 / n), Interval::point(b0 / n));
    Some(move |a: Interval, b: Interval| [c * a + s * b, c * b - s * a])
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

    /// Where the corners underestimate (the Agile Eye case of `tests/fastpath.rs`: the tilt
    /// maximum inside an edge), no cell declared irrelevant may reach the verified value at
    /// the branch and bound's witness, at any refinement level of the fast path. (Teeth: a
    /// corner bound overstated 1.5× fails it; at these cell sizes the merit enclosures near
    /// the maximum are about twice the maximum, so milder errors change no cell.)
    #[test]
    fn cells_declared_irrelevant_are_below_the_maximum() {
        use crate::bnb::{maximise, Options, Status};
        use crate::model::agile_eye::AgileEye;
        use crate::scalar::Real;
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

    /// The certificate from the corners that the cheap bounds cannot rule out is the one from
    /// all `2ⁿ` verified corners: the same lower bound (the best corner is always verified) and
    /// an upper bound no larger, at poses over each robot's workspace.
    #[test]
    fn skipped_corners_do_not_change_the_certificate() {
        use crate::model::{agile_eye::AgileEye, prr3::Prr3, rpr3::Rpr3};
        use crate::scalar::Real;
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
