//! Second-order bounds of the worst error over a *cell* of nominal poses, from the corners.
//!
//! # The problem
//! A cell is a set of nominal poses `p = p_c + s`, `s ∈ e + W·ξ` (`ξ` in a box `Ξ ∋ 0`, `e` a
//! tiny box): a box of poses (`W = I`, `e = 0`) or a piece of a path segment (`W` the segment's
//! direction, one column). For every `p` and every joint error `t` in the box `T`, the error
//! is the merit of the branch `δ(t; p)` of the constraints at `p`. A certificate with the
//! whole cell as an interval pose bounds it to first order in the cell's size (every
//! nominal quantity is enclosed over the cell on its own); here the bound is a centred form,
//! whose excess is second order.
//!
//! # The argument
//! 1. *Corners.* The corner lemma of the fast path ([`crate::solve::fastpath`]) is proved
//!    over the cell: its sign tests are made on the problem whose nominal data are enclosures
//!    over the whole cell, so for every `p` of the cell the maximum over `T` is at a corner
//!    `c` of `T`. It remains to bound `f_c(p) = merit(δ(c; p))` over the cell for each of the
//!    `2ⁿ` corners.
//! 2. *The centre's branch.* Let `δ_c(τ)` be the branch at the centre `p_c` (joint offsets
//!    `τ` from the centre's nominal joints). The nominal configuration at `p` is, seen from
//!    the centre, the pose increment `u(s)` (the model's [`Model::pose_offset`]) reached with
//!    the joint offsets `a(s) = q₀(p) − q₀(p_c)`: `G_c(u(s), a(s)) = 0`. A parametric
//!    Krawczyk test in `a` (parameters `s`, residual `G_c(u(S), ·)`) proves, for every `s`, a
//!    unique such `a(s)` in a box `A` (strict inclusion; by continuity it is the working
//!    mode's joint value, the nominal data over the cell being valid). The branch at the
//!    centre is then proved over the enlarged box `T' = A + T` in one piece `X' × T'`; where
//!    `u(S) ⊂ X'`, uniqueness in `X'` gives `δ_c(a(s)) = u(s)`, and the branch at `p` is seen
//!    from the centre as `δ_c(a(s) + t)` (both are continuous solutions through the same
//!    configuration inside a region where `∂G/∂δ` is regular). Hence
//!    `δ(c; p) = R(u(s), D(c, s))` with `D(c, s) = δ_c(a(s) + c) − δ_c(a(s))` and `R` the
//!    model's [`Model::relative_increment`].
//! 3. *Derivatives in the pose.* `∂a/∂s = K = −(∂G/∂t)⁻¹·∂G/∂δ·∂u/∂s`, enclosed over
//!    `u(S) × A`; `∂D/∂s = (J_c(a + c) − J_c(a))·K` with `J_c = ∂δ_c/∂τ`, and the difference
//!    of Jacobians is `Σ_k c_k ∂J_c/∂τ_k` at an intermediate point (mean-value theorem along
//!    the segment `a → a + c`, inside `T'`): second derivatives of the branch enclosed over
//!    `X' × T'` (Taylor jets, polarised for the mixed ones). So `∂D/∂s` is of the size of
//!    `ε` times the cell, and its enclosure's width of the size of `ε` times the cell's
//!    width: the cancellation `J_c(a + c) − J_c(a)` is never left to interval subtraction.
//!    `D(c, S) ⊂ D(c, 0) + ∂D/∂s·S`, `D(c, 0) = δ_c(c)` (the centre's corner, a point
//!    enclosure).
//! 4. *The centred form.* `f_c(p_c + s) ≤ f_c(p_c) + g·s` for some `g` in the enclosure of
//!    `∂f_c/∂s` over the cell (mean-value theorem on the segment `0 → s`, inside the convex
//!    cell), evaluated by forward differentiation of `merit(R(u(s), D))` with `D`'s value
//!    `D(c, S)` and derivative `∂D/∂s`. `sup g·s ≤ sup(g·e) + Σ_j sup((g·W)_j·Ξ_j)`. The
//!    bound is the smaller of that and the natural enclosure `merit(R(u(S), D(c, S)))`.
//!
//! Every step is an interval evaluation; floats only choose the preconditioners and the
//! Krawczyk box's starting guess. Where a step cannot be proved (the lemma, the Krawczyk
//! test, the enlarged branch in one piece, `u(S) ⊂ X'`), the result is an error and the
//! caller falls back to the first-order certificate.

use crate::arith::ad::{Dual, Jet2};
use crate::arith::interval::Interval;
use crate::arith::linalg::solve_near_identity;
use crate::arith::linalg::{fmat_imat, fmat_ivec, identity_minus, inf_norm_upper, inverse, Mat};
use crate::arith::scalar::Real;
use crate::model::measure::{Measure, MeasureKind};
use crate::model::Model;
use crate::solve::problem::{linearise_f, IBox, Problem};

/// The largest joint offset `|a_k|` between the centre's nominal joints and those of a pose
/// of the cell, in units of `ε_k`, for which the second-order bound is tried.
pub const MAX_SPAN: f64 = 2.0;

/// A cell of nominal poses: `p = centre + s`, `s ∈ e + W·ξ`, `ξ ∈ xi`.
#[derive(Clone, Debug)]
pub struct PoseCell<const N: usize> {
    /// The centre pose (doubles).
    pub centre: [f64; N],
    /// The constant part of the offsets (a tiny box, or zero).
    pub e: IBox<N>,
    /// The directions: `w[j]` is the column of `W` for parameter `j`.
    pub w: Vec<IBox<N>>,
    /// The parameter box (containing 0).
    pub xi: Vec<Interval>,
    /// A box containing every pose of the cell (for the corner lemma).
    pub hull: IBox<N>,
}

/// The bound of one measure over a cell.
#[derive(Clone, Debug)]
pub struct CellBound {
    /// Upper bound of the measure (SI) at every pose of the cell and joint error of the box.
    pub upper: f64,
    /// The parameter vertex `ξ*` (per parameter, `xi[j].inf()` or `.sup()`) where the linear
    /// part of the worst corner's bound is largest: where to look for a large lower bound.
    pub ascent: Vec<f64>,
}

/// The second-order bounds of every measure over the cell (see the module documentation),
/// or why they could not be proved.
pub fn corner_cell_bounds<M: Model<N>, const N: usize>(
    model: &M,
    cell: &PoseCell<N>,
    eps: &[Real; N],
    measures: &[Measure],
) -> Result<Vec<CellBound>, String> {
    corner_cell_bounds_with(model, cell, eps, measures, |_, _, _| {})
}

/// [`corner_cell_bounds`], handing `slope(corner, measure, g)` each corner's enclosure `g` of
/// the merit's gradient with respect to the pose offset `s` over the cell (the slope of the
/// mean-value form, step 4; `corner` as a bit mask over the joints, bit set: `+ε`). For tests
/// of that enclosure.
#[doc(hidden)]
pub fn corner_cell_bounds_with<M: Model<N>, const N: usize>(
    model: &M,
    cell: &PoseCell<N>,
    eps: &[Real; N],
    measures: &[Measure],
    mut slope: impl FnMut(usize, usize, &[Interval; N]),
) -> Result<Vec<CellBound>, String> {
    let m = cell.xi.len();
    if cell.w.len() != m || m == 0 || N > 16 {
        return Err("malformed cell".into());
    }
    // 2. The centre: its problem, the offsets u(S) and the joint offsets A = a(S).
    let centre: [Real; N] = cell.centre.map(Real::from_f64);
    let s_box: IBox<N> = std::array::from_fn(|i| {
        let mut v = cell.e[i];
        for j in 0..m {
            v = v + cell.w[j][i] * cell.xi[j];
        }
        v
    });
    // A float estimate of the joint offsets first (`a ≈ J⁻¹·u`, no proof): a cell far beyond
    // the size where the bound pays is refused before any proof is attempted.
    {
        let nom_f = model.nominal::<f64>(&centre).map_err(|e| e.to_string())?;
        let zero = [0.0; N];
        let (_, jf) = linearise_f(model, &nom_f, &zero, &zero).ok_or("the centre is singular")?;
        let jinv = inverse(&jf).ok_or("the centre's Jacobian is singular")?;
        let u_f = model
            .pose_offset(&nom_f, &s_box.map(|v| v.mag()))
            .ok_or("the model gives no pose offsets")?;
        for k in 0..N {
            let a: f64 = (0..N).map(|i| (jinv[k][i] * u_f[i]).abs()).sum();
            if !(a <= MAX_SPAN * eps[k].iv.sup()) {
                return Err("the cell is large against the error box".into());
            }
        }
    }
    // The nominal data over the whole cell: every nominal pose is valid (reachable, in its
    // working mode, within its strokes), so the working mode's joints are continuous there.
    let hull: [Real; N] = std::array::from_fn(|k| Real {
        iv: cell.hull[k],
        f: cell.centre[k],
    });
    model
        .nominal::<Interval>(&hull)
        .map_err(|e| e.to_string())?;

    let p0 = Problem::new(model, &centre, eps).map_err(|e| e.to_string())?;
    let root0 = *p0.root.as_ref().map_err(|w| w.clone())?;
    let unsupported = || "the model gives no pose offsets".to_string();
    let u_box = model
        .pose_offset(&p0.nom_i, &s_box)
        .ok_or_else(unsupported)?;
    let s_dual: [Dual<Interval, N>; N] = std::array::from_fn(|i| Dual::var(s_box[i], i));
    let u_dual = model
        .pose_offset(&p0.nom_i, &s_dual)
        .ok_or_else(unsupported)?;
    let u_s: Mat<Interval, N> = std::array::from_fn(|i| u_dual[i].d);
    let a_box = joint_offsets(&p0, &u_box)?;
    // A cell whose joint offsets reach far beyond the error box gains nothing from the centred
    // form (its excess grows with |A|/ε) and makes the enlarged branch proof costly.
    if (0..N).any(|k| !(a_box[k].mag() <= MAX_SPAN * eps[k].iv.sup())) {
        return Err("the cell is large against the error box".into());
    }

    // 3a. K = ∂a/∂s over u(S) × A.
    let gt = p0.jac_t(&u_box, &a_box);
    let gd = p0.jac_delta(&u_box, &a_box);
    let ct = inverse(&gt.map(|r| r.map(|v| v.mid()))).ok_or("∂G/∂t is singular")?;
    let et = identity_minus(&ct, &gt);
    let et_norm = inf_norm_upper(&et);
    let gdu = mat_mul(&gd, &u_s);
    let rhs = fmat_imat(&ct, &gdu);
    let mut k_mat = [[Interval::ZERO; N]; N];
    for j in 0..N {
        let col: IBox<N> = std::array::from_fn(|i| -rhs[i][j]);
        let x = solve_near_identity(&et, et_norm, &col).ok_or("∂a/∂s not enclosed")?;
        for i in 0..N {
            k_mat[i][j] = x[i];
        }
    }

    // 3b. The branch at the centre over the enlarged box `A + T`, and its derivatives there
    // (hulls over the pieces of its proof).
    let eps_enl: [Real; N] = std::array::from_fn(|k| {
        let e = (Interval::point(eps[k].iv.sup()) + Interval::point(a_box[k].mag())).sup();
        Real::from_f64(e)
    });
    let pe = Problem::new(model, &centre, &eps_enl).map_err(|e| e.to_string())?;
    pe.root.as_ref().map_err(|w| w.clone())?;
    let t_box: IBox<N> = std::array::from_fn(|k| {
        Interval::new(-eps[k].iv.sup(), eps[k].iv.sup()).unwrap_or(Interval::ENTIRE)
    });
    let b_box: IBox<N> = std::array::from_fn(|k| a_box[k] + t_box[k]);
    let bd = branch_data(&pe, &b_box).ok_or("no derivatives of the enlarged branch")?;
    let bd_a = branch_data(&pe, &a_box).ok_or("no derivatives of the branch over A")?;
    let zero_box = [Interval::ZERO; N];
    let j0 = p0
        .jacobian(&zero_box, &zero_box)
        .ok_or("no Jacobian at the centre")?
        .j;

    // 1. The corner lemma over the cell, in the centre's coordinates.
    if !corner_lemma(&pe, &bd, &u_box, &t_box, measures) {
        return Err("the corner lemma is not proved over the cell".into());
    }

    // 4. Per corner, the centred form of each measure.
    let mut best: Vec<Option<(f64, Vec<f64>)>> = vec![None; measures.len()];
    let zero_u = [Interval::ZERO; N];
    for mask in 0..1usize << N {
        let c: IBox<N> = std::array::from_fn(|k| {
            let e = Interval::new(eps[k].iv.inf(), eps[k].iv.sup()).unwrap_or(eps[k].iv);
            if mask >> k & 1 == 1 {
                e
            } else {
                -e
            }
        });
        let d0 = p0
            .enclose_point(&c, &root0)
            .or_else(|| pe.enclose_point(&c, &bd.x))
            .ok_or("a corner of the centre is not enclosed")?;
        // ∂D/∂a = J(a + c) − J(a) ∈ (J(c) − J(0)) + H(c + A)·A − H(A)·A (mean-value theorem
        // from c and from 0: Hessians over boxes of the cell's size only, and the difference
        // J(c) − J(0) of two point enclosures), then ∂D/∂s = ∂D/∂a · K.
        let jc = p0
            .jacobian(&d0, &c)
            .or_else(|| pe.jacobian(&d0, &c))
            .ok_or("no Jacobian at a corner of the centre")?
            .j;
        let ca: IBox<N> = std::array::from_fn(|k| c[k] + a_box[k]);
        let bd_c = branch_data(&pe, &ca).ok_or("no derivatives of the branch near a corner")?;
        // Also ∈ Σ_k c_k H(A + [0, 1]·c) (mean-value theorem along c, with the Hessian over the
        // whole enlarged box): tighter while the cell is large against ε. Both hold: the
        // intersection.
        let da: Mat<Interval, N> = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let mut local = jc[i][j] - j0[i][j];
                let mut along = Interval::ZERO;
                for k in 0..N {
                    local = local + a_box[k] * bd_c.h[k][j][i] - a_box[k] * bd_a.h[k][j][i];
                    along = along + c[k] * bd.h[k][j][i];
                }
                let v = local.intersect(along);
                if v.is_empty() {
                    local
                } else {
                    v
                }
            })
        });
        let ds = mat_mul(&da, &k_mat);
        let d_box: IBox<N> = std::array::from_fn(|i| {
            let mut v = d0[i];
            for j in 0..N {
                v = v + ds[i][j] * s_box[j];
            }
            v
        });
        if !d_box.iter().all(|v| v.is_bounded_nonempty()) {
            return Err("the corner increment over the cell is unbounded".into());
        }
        let d_dual: [Dual<Interval, N>; N] = std::array::from_fn(|i| {
            let mut v = Dual::constant(d_box[i]);
            for j in 0..N {
                v = v + Dual::var(Interval::ZERO, j) * Dual::constant(ds[i][j]);
            }
            v
        });
        let r_dual = model
            .relative_increment(&p0.nom_i, &u_dual, &d_dual)
            .ok_or_else(unsupported)?;
        let r0 = model
            .relative_increment(&p0.nom_i, &zero_u, &d0)
            .ok_or_else(unsupported)?;
        for (mi, meas) in measures.iter().enumerate() {
            let f = meas.merit(&r_dual);
            let f0 = meas.merit(&r0);
            let g = f.d;
            slope(mask, mi, &g);
            let mut lin = f0;
            for i in 0..N {
                lin = lin + g[i] * cell.e[i];
            }
            let mut ascent = Vec::with_capacity(m);
            for j in 0..m {
                let mut gw = Interval::ZERO;
                for i in 0..N {
                    gw = gw + g[i] * cell.w[j][i];
                }
                lin = lin + gw * cell.xi[j];
                ascent.push(if gw.mid() >= 0.0 {
                    cell.xi[j].sup()
                } else {
                    cell.xi[j].inf()
                });
            }
            let mut up = lin.sup();
            if f.v.is_bounded_nonempty() {
                up = up.min(f.v.sup());
            }
            if !up.is_finite() {
                return Err("the centred form is unbounded".into());
            }
            if best[mi].as_ref().is_none_or(|b| up > b.0) {
                best[mi] = Some((up, ascent));
            }
        }
    }
    measures
        .iter()
        .zip(best)
        .map(|(meas, b)| {
            let (up, ascent) = b.ok_or("no corner")?;
            let merit = Interval::new(0.0, up.max(0.0)).ok_or("no bound")?;
            let upper = meas.value(merit).sup();
            if upper.is_finite() {
                Ok(CellBound { upper, ascent })
            } else {
                Err("no finite bound".to_string())
            }
        })
        .collect()
}

/// The product of two interval matrices.
fn mat_mul<const N: usize>(a: &Mat<Interval, N>, b: &Mat<Interval, N>) -> Mat<Interval, N> {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut v = Interval::ZERO;
            for k in 0..N {
                v = v + a[i][k] * b[k][j];
            }
            v
        })
    })
}

/// A box `A` holding, for every increment `u ∈ u_box`, the unique `a` with `G_c(u, a) = 0`
/// in `A` (parametric Krawczyk test in the joint offsets, centred at `a = 0`, strict
/// inclusion).
fn joint_offsets<M: Model<N>, const N: usize>(
    p0: &Problem<'_, M, N>,
    u_box: &IBox<N>,
) -> Result<IBox<N>, String> {
    if !p0.linearised {
        return Err("the centre is singular".into());
    }
    let zero = [Interval::ZERO; N];
    let gt0 = p0.jac_t(&zero, &zero);
    let ct = inverse(&gt0.map(|r| r.map(|v| v.mid()))).ok_or("∂G/∂t is singular")?;
    // Float guess a ≈ J⁻¹·u (J = dδ/dt at the centre), inflated.
    let jinv = inverse(&p0.jf).ok_or("the centre's Jacobian is singular")?;
    let guess = fmat_ivec(&jinv, u_box);
    let mut a: IBox<N> = std::array::from_fn(|k| {
        let r = 2.0 * guess[k].mag() + 1e-300;
        Interval::new(-r, r).unwrap_or(Interval::ENTIRE)
    });
    let g0 = p0.model.residual(&p0.nom_i, u_box, &zero);
    let cg = fmat_ivec(&ct, &g0);
    for _ in 0..6 {
        let e = identity_minus(&ct, &p0.jac_t(u_box, &a));
        let ea: IBox<N> = std::array::from_fn(|i| {
            let mut v = Interval::ZERO;
            for j in 0..N {
                v = v + e[i][j] * a[j];
            }
            v
        });
        let k: IBox<N> = std::array::from_fn(|i| -cg[i] + ea[i]);
        if !k.iter().all(|v| v.is_bounded_nonempty()) {
            return Err("the joint offsets of the cell are unbounded".into());
        }
        if (0..N).all(|i| k[i].interior(a[i])) {
            return Ok(k);
        }
        // Inflate around the new image and try again.
        a = std::array::from_fn(|i| {
            let h = k[i].hull(a[i]);
            let r = 1.5 * h.mag() + 1e-300;
            Interval::new(-r, r).unwrap_or(Interval::ENTIRE)
        });
    }
    Err("the joint offsets of the cell's nominal poses are not proved unique".into())
}

/// Enclosures of the branch over a box of joint offsets and of its derivatives: the hulls over
/// the pieces of the branch proof that meet the box (the branch is one smooth function over
/// the glued pieces, so mean-value arguments across pieces hold with the hulls).
struct BranchData<const N: usize> {
    /// `δ`.
    x: IBox<N>,
    /// `∂δ/∂τ`.
    j: Mat<Interval, N>,
    /// `h[k][j] = ∂²δ/∂τ_k∂τ_j` (a vector over δ's coordinates).
    h: Vec<Mat<Interval, N>>,
}

fn branch_data<M: Model<N>, const N: usize>(
    pe: &Problem<'_, M, N>,
    b: &IBox<N>,
) -> Option<BranchData<N>> {
    let mut out: Option<BranchData<N>> = None;
    for pc in &pe.pieces {
        let t: IBox<N> = std::array::from_fn(|k| pc.t[k].intersect(b[k]));
        if t.iter().any(|v| v.is_empty()) {
            continue;
        }
        let centre = pe
            .centre_f(&t.map(|v| v.mid()))
            .unwrap_or_else(|| pc.x.map(|v| v.mid()));
        let x = pe.enclose_in(pc, &t, &centre, &pc.x).unwrap_or(pc.x);
        let jac = pe.jacobian(&x, &t)?;
        let mut w1: Vec<IBox<N>> = Vec::with_capacity(N);
        for k in 0..N {
            w1.push(pe.delta_second_derivative(&x, &t, &jac, k)?);
        }
        let mut h = vec![[[Interval::ZERO; N]; N]; N];
        for k in 0..N {
            h[k][k] = w1[k].map(|v| Interval::point(2.0) * v);
            for j in k + 1..N {
                let mut u = [0.0; N];
                u[k] = 1.0;
                u[j] = 1.0;
                let wkj = pe.delta_second_along(&x, &t, &jac, &u)?;
                let mixed: IBox<N> = std::array::from_fn(|i| wkj[i] - w1[k][i] - w1[j][i]);
                h[k][j] = mixed;
                h[j][k] = mixed;
            }
        }
        out = Some(match out {
            None => BranchData { x, j: jac.j, h },
            Some(o) => BranchData {
                x: std::array::from_fn(|i| o.x[i].hull(x[i])),
                j: std::array::from_fn(|i| std::array::from_fn(|k| o.j[i][k].hull(jac.j[i][k]))),
                h: (0..N)
                    .map(|k| {
                        std::array::from_fn(|j| {
                            std::array::from_fn(|i| o.h[k][j][i].hull(h[k][j][i]))
                        })
                    })
                    .collect(),
            },
        });
    }
    out.filter(|o| {
        o.x.iter().all(|v| v.is_bounded_nonempty())
            && o.j.iter().flatten().all(|v| v.is_bounded_nonempty())
            && o.h
                .iter()
                .flatten()
                .flatten()
                .all(|v| v.is_bounded_nonempty())
    })
}

/// The corner lemma for every measure over the cell: for every nominal pose `p` of the cell
/// and every joint `k`, the merit along every line of `T` in direction `k` is convex
/// (`∂²f/∂t_k² ≥ 0`) or monotone (`∂f/∂t_k` of one strict sign); or, for merits that are one
/// squared component `v²`, `v` is monotone in every joint. Either way the maximum over `T`
/// is at a corner for every pose of the cell.
///
/// Seen from the centre, the error at `p = p_c + s` for joint error `t` is
/// `merit(R(u(s), D))` with `D = δ_c(a(s) + t) − δ_c(a(s))`: `∂D/∂t_k = ∂δ_c/∂τ_k` and
/// `∂²D/∂t_k² = ∂²δ_c/∂τ_k²` at `a(s) + t ∈ A + T`, and `D ∈ J_c(A + T)·t` (mean-value theorem
/// from `t = 0`). A Taylor jet along `t_k` with these enclosures and `u ∈ u(S)` held fixed
/// encloses both derivatives of the merit over the whole cell.
fn corner_lemma<M: Model<N>, const N: usize>(
    pe: &Problem<'_, M, N>,
    bd: &BranchData<N>,
    u_box: &IBox<N>,
    t_box: &IBox<N>,
    measures: &[Measure],
) -> bool {
    let d_box: IBox<N> = std::array::from_fn(|i| {
        let mut v = Interval::ZERO;
        for k in 0..N {
            v = v + bd.j[i][k] * t_box[k];
        }
        v
    });
    let half = Interval::point(0.5);
    let u_jet: [Jet2<Interval>; N] = u_box.map(Jet2::constant);
    measures.iter().all(|m| {
        let mut coordinatewise = true;
        let mut signed = matches!(m.kind, MeasureKind::Orientation | MeasureKind::Torsion);
        for k in 0..N {
            let d: [Jet2<Interval>; N] =
                std::array::from_fn(|i| Jet2::new(d_box[i], bd.j[i][k], half * bd.h[k][k][i]));
            let Some(r) = pe.model.relative_increment(&pe.nom_i, &u_jet, &d) else {
                return false;
            };
            let f = m.merit(&r);
            let convex = f.d2.certainly_nonnegative();
            let monotone = f.d1.certainly_positive() || f.d1.certainly_negative();
            coordinatewise &= convex || monotone;
            if signed {
                let v = r[m.offset + if m.kind == MeasureKind::Torsion { 2 } else { 0 }].d1;
                signed = v.certainly_positive() || v.certainly_negative();
            }
        }
        coordinatewise || signed
    })
}
