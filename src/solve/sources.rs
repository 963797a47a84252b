//! Certified bounds over every error source: the actuator box × the geometric tolerance box ×
//! the clearance disks (balls), independent of any robot, measure layout or output format.
//!
//! The error sources are one vector `e = (t, g)`: the joint offsets `t` (`N`), then the
//! perturbations `g` of the model's geometric parameters and the displacements of its
//! passive joints' centres ([`crate::model::Model::residual_src`]). Each coordinate lies in
//! `[−r_k, r_k]`, except the coordinates of a *ball* (a clearance), which lie together in
//! the ball `‖e_B‖ ≤ r_B`. The increment `δ(e)` solves `G(δ, e) = 0`.
//!
//! 1. **Branch**: the parametric Krawczyk test over the whole set `E` (balls enclosed by
//!    their boxes) proves that for every `e ∈ E` the constraints have exactly one solution
//!    in a box `X` (the branch through the nominal pose), and the validity conditions are
//!    proved positive over `X × E`.
//! 2. **First order**: `J0` (float estimate of `dδ/de` at `e = 0`). By the mean-value
//!    theorem applied to each component, `δ_i(e) − J0_i·e = (∇δ_i(ξ) − J0_i)·e` for some
//!    `ξ ∈ E`, and `∇δ_i(ξ)` lies in the enclosure `J(X, E)` of
//!    `−(∂G/∂δ)⁻¹ ∂G/∂e` over `X × E`: the *remainder* `r_i(e) ∈ Σ_k (J_ik − J0_ik)·E_k`,
//!    second order in the size of `E` (it also absorbs the float error of `J0`).
//! 3. **Maximum of the first-order term**: for a norm measure `‖P δ‖`,
//!    `max_{e∈E} ‖P J0 e‖ = max_{‖u‖=1} h(u)` with the support function
//!    `h(u) = Σ_k r_k |u·M_k| + Σ_B r_B ‖M_Bᵀ u‖` (`M = P J0`). In one dimension this is a
//!    sum; in two, `h(w)/‖w‖` is bounded by interval branch and bound over the boundary of
//!    the square (`w = (±1, s)`, `(s, ±1)`), all in outward-rounded arithmetic.
//!    `upper = g(h_max + ‖r‖)`, the measure's increasing function `g` of the norm.
//! 4. **Lower bound**: the maximising direction's point `e*` (signs of `u·M_k`, the balls'
//!    unit vectors `M_Bᵀu/‖M_Bᵀu‖`), taken inside the exact set, is solved and its solution
//!    enclosed (Krawczyk contraction from `X`, which holds the branch's unique solution):
//!    the measure there, rounded down, is a verified lower bound attained at `e*`.
//! 5. **Branch and bound** when the gap is not met: the box coordinates are bisected (the
//!    widest contribution to the remainder first), each piece bounded as above around the
//!    solution at its centre; balls are never split.
//!
//! The breakdown reports, per group of sources, the maximum of its first-order term alone
//! over its own set (`h` with only its columns), the first-order maximum of all sources
//! together, and the remainder bound.

use crate::arith::ad::Dual;
use crate::arith::interval::Interval;
use crate::arith::linalg::{fmat_ivec, identity_minus, inf_norm_upper, inverse, mat_vec, Mat};
use crate::arith::scalar::{Base, Real};
use crate::model::measure::{Measure, MeasureKind};
use crate::model::Model;
use crate::solve::bnb::Status;
use crate::solve::problem::{IBox, SetupError};

/// A group of coordinates of `e` for the breakdown (the joints, one tolerance, the
/// clearances).
#[derive(Clone, Debug, PartialEq)]
pub struct SourceGroup {
    /// Its label (`joints`, `leg.2.base`, `clearances`).
    pub label: String,
    /// Its coordinates in `e`.
    pub coords: Vec<usize>,
}

/// Which sources a scale factor multiplies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScaleWhat {
    /// The actuator errors ε.
    Eps,
    /// The geometric tolerances.
    Tolerances,
    /// The clearances.
    Clearances,
    /// All of them.
    All,
}

/// The set of error sources `E`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sources {
    /// The radius of each coordinate of `e = (t, g)` (for a ball's coordinates: the ball's
    /// radius); `≥ 0`, SI units.
    pub radius: Vec<Real>,
    /// The balls: first coordinate and dimension.
    pub balls: Vec<(usize, usize)>,
    /// The groups of the breakdown.
    pub groups: Vec<SourceGroup>,
    /// The number of joints `N` (the first coordinates).
    pub joints: usize,
}

impl Sources {
    /// The same sources with the radii of `what` multiplied by `s` (enclosed exactly:
    /// [`Real::scaled`]).
    pub fn scaled(&self, what: ScaleWhat, s: Real) -> Sources {
        let mut out = self.clone();
        for (k, r) in out.radius.iter_mut().enumerate() {
            let in_ball = self.balls.iter().any(|&(b, d)| (b..b + d).contains(&k));
            let class = if k < self.joints {
                ScaleWhat::Eps
            } else if in_ball {
                ScaleWhat::Clearances
            } else {
                ScaleWhat::Tolerances
            };
            if what == ScaleWhat::All || what == class {
                *r = r.scaled(s);
            }
        }
        out
    }

    /// The sources of a model: ε per joint, the tolerance of each component of its
    /// geometric parameters (`within`, in the order of
    /// [`crate::model::Model::geometric_parameters`]; zero: exact), the clearance radius of
    /// each of its clearance joints (zero: none). Groups: `joints`, each toleranced
    /// parameter, `clearances`.
    pub fn new(
        eps: &[Real],
        params: &[crate::model::GeoParam],
        within: &[Real],
        joints: &[crate::model::ClearanceJoint],
        clearance: &[Real],
    ) -> Sources {
        let n = eps.len();
        let mut radius = eps.to_vec();
        let mut groups = vec![SourceGroup {
            label: "joints".into(),
            coords: (0..n).collect(),
        }];
        let mut k = 0;
        for p in params {
            let coords: Vec<usize> = (0..p.components.len()).map(|j| n + k + j).collect();
            let mut any = false;
            for j in 0..p.components.len() {
                let w = within.get(k + j).copied().unwrap_or(Real::from_f64(0.0));
                any |= w.iv.sup() > 0.0;
                radius.push(w);
            }
            k += p.components.len();
            if any {
                groups.push(SourceGroup {
                    label: p.name.clone(),
                    coords,
                });
            }
        }
        let mut balls = Vec::new();
        let mut cl = Vec::new();
        for (j, jt) in joints.iter().enumerate() {
            let r = clearance.get(j).copied().unwrap_or(Real::from_f64(0.0));
            let first = radius.len();
            for _ in 0..jt.dim {
                radius.push(r);
            }
            balls.push((first, jt.dim));
            if r.iv.sup() > 0.0 {
                cl.extend(first..first + jt.dim);
            }
        }
        if !cl.is_empty() {
            groups.push(SourceGroup {
                label: "clearances".into(),
                coords: cl,
            });
        }
        Sources {
            radius,
            balls,
            groups,
            joints: n,
        }
    }

    fn ball_of(&self, k: usize) -> Option<usize> {
        self.balls
            .iter()
            .position(|&(b, d)| (b..b + d).contains(&k))
    }
}

/// Why a set of sources is not usable.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum SourcesError {
    /// The problem cannot be set up (pose, ε).
    #[error("{0}")]
    Setup(#[from] SetupError),
    /// A radius is negative or not finite, or the layout does not fit the model.
    #[error("{0}")]
    Invalid(String),
}

/// The certified bound of one measure over all sources.
#[derive(Clone, Debug)]
pub struct SourceBound {
    /// The measure.
    pub measure: Measure,
    /// Verified lower bound of the maximum (attained at `witness`), SI.
    pub lower: Option<f64>,
    /// Certified upper bound of the maximum, SI.
    pub upper: Option<f64>,
    /// Certified (gap met), budget exhausted (bounds proved, gap not met) or not certified.
    pub status: Status,
    /// Why not certified.
    pub reason: Option<String>,
    /// The point `e*` of all sources where `lower` is attained (SI units).
    pub witness: Option<Vec<f64>>,
    /// Upper bound of the maximum of the first-order term of all sources together (in the
    /// measure's norm: m, or `tan(Δφ/2)` for angles).
    pub first_order: f64,
    /// Upper bound of the remainder's contribution (same unit).
    pub remainder: f64,
    /// Per group: upper bound of the maximum of its first-order term alone over its set.
    pub shares: Vec<f64>,
    /// Pieces of the branch and bound.
    pub pieces: usize,
}

/// The result over all sources at one pose.
#[derive(Clone, Debug)]
pub struct SourceReport<const N: usize> {
    /// The proved branch enclosure over the whole set, or why it could not be proved.
    pub branch: Result<IBox<N>, String>,
    /// One bound per measure.
    pub bounds: Vec<SourceBound>,
}

/// Options of [`certify_sources`].
#[derive(Clone, Copy, Debug)]
pub struct SourceOptions {
    /// Certified when `upper − lower ≤ rel_tol·upper`.
    pub rel_tol: f64,
    /// Or when `upper − lower ≤ abs_tol`.
    pub abs_tol: f64,
    /// Most pieces of the branch and bound per measure.
    pub max_pieces: usize,
}

impl Default for SourceOptions {
    fn default() -> Self {
        SourceOptions {
            rel_tol: 1e-3,
            abs_tol: 0.0,
            max_pieces: 64,
        }
    }
}

fn residual_e<M: Model<N>, S: crate::arith::scalar::Scalar, const N: usize>(
    m: &M,
    nom: &M::Nominal<S::Base>,
    d: &[S; N],
    e: &[S],
) -> [S; N] {
    let t: [S; N] = std::array::from_fn(|k| e[k]);
    m.residual_src(nom, d, &t, &e[N..])
}

fn jac_d<M: Model<N>, B: Base, const N: usize>(
    m: &M,
    nom: &M::Nominal<B>,
    x: &[B; N],
    e: &[B],
) -> Mat<B, N> {
    let d: [Dual<B, N>; N] = std::array::from_fn(|i| Dual::var(x[i], i));
    let ee: Vec<Dual<B, N>> = e.iter().map(|&v| Dual::constant(v)).collect();
    let r = residual_e(m, nom, &d, &ee);
    std::array::from_fn(|i| r[i].d)
}

/// Columns `∂G/∂e_k` for the coordinates `active`.
fn jac_e<M: Model<N>, B: Base, const N: usize>(
    m: &M,
    nom: &M::Nominal<B>,
    x: &[B; N],
    e: &[B],
    active: &[usize],
) -> Vec<[B; N]> {
    const K: usize = 8;
    let mut out = Vec::with_capacity(active.len());
    let d: [Dual<B, K>; N] = x.map(Dual::constant);
    for chunk in active.chunks(K) {
        let mut ee: Vec<Dual<B, K>> = e.iter().map(|&v| Dual::constant(v)).collect();
        for (j, &k) in chunk.iter().enumerate() {
            ee[k] = Dual::var(e[k], j);
        }
        let r = residual_e(m, nom, &d, &ee);
        for j in 0..chunk.len() {
            out.push(std::array::from_fn(|i| r[i].d[j]));
        }
    }
    out
}

/// For each active coordinate `k` (with float column `j[k]`): the enclosure over `x × e` of
/// the derivative of `G(δ + j_k·h, e + u_k·h)` in `h` at 0, i.e. `∂G/∂δ·j_k + ∂G/∂e_k`.
fn directional<M: Model<N>, const N: usize>(
    m: &M,
    nom: &M::Nominal<Interval>,
    x: &IBox<N>,
    e: &[Interval],
    active: &[usize],
    j: &[[f64; N]],
) -> Vec<[Interval; N]> {
    const K: usize = 8;
    let mut out = Vec::with_capacity(active.len());
    let cols: Vec<usize> = (0..active.len()).collect();
    for chunk in cols.chunks(K) {
        let mut d: [Dual<Interval, K>; N] = x.map(Dual::constant);
        let mut ee: Vec<Dual<Interval, K>> = e.iter().map(|&v| Dual::constant(v)).collect();
        for (slot, &jc) in chunk.iter().enumerate() {
            let h = Dual::<Interval, K>::var(Interval::ZERO, slot);
            for i in 0..N {
                if j[jc][i] != 0.0 {
                    d[i] = d[i] + h * Dual::constant(Interval::point(j[jc][i]));
                }
            }
            let k = active[jc];
            ee[k] = ee[k] + h;
        }
        let r = residual_e(m, nom, &d, &ee);
        for slot in 0..chunk.len() {
            out.push(std::array::from_fn(|i| r[i].d[slot]));
        }
    }
    out
}

/// A prepared problem over all sources.
struct Prepared<'m, M: Model<N>, const N: usize> {
    model: &'m M,
    nom_f: M::Nominal<f64>,
    nom_i: M::Nominal<Interval>,
    /// Outer radii and inner radii.
    r_out: Vec<f64>,
    r_in: Vec<f64>,
    /// Coordinates with a non-zero radius.
    active: Vec<usize>,
    /// Preconditioner at the nominal pose.
    c: Mat<f64, N>,
    sources: Sources,
}

/// One piece of `E`: the box coordinates' intervals (the balls' coordinates keep their
/// bounding boxes), the solution enclosure at its centre,
/// the float Jacobian there and the remainder enclosure.
#[derive(Clone)]
struct Piece<const N: usize> {
    e: Vec<Interval>,
    centre: Vec<f64>,
    xc: IBox<N>,
    j: Vec<[f64; N]>,
    rem: IBox<N>,
    /// Per active coordinate: the magnitudes of its terms of `rem`.
    rem_of: Vec<[f64; N]>,
    /// Per active coordinate: the enclosure of `∂δ/∂e_k` over the piece.
    jhull: Vec<IBox<N>>,
}

impl<'m, M: Model<N>, const N: usize> Prepared<'m, M, N> {
    fn outer_box(&self) -> Vec<Interval> {
        self.r_out
            .iter()
            .map(|&r| Interval::new(-r, r).unwrap_or(Interval::ZERO))
            .collect()
    }

    /// Krawczyk with ε-inflation over `E` (interval box), centred at `xc` (float solution
    /// at the centre `ec` of `E`): the proved enclosure and `I − C·∂G/∂δ(X, E)` with its
    /// norm bound.
    fn krawczyk(
        &self,
        e: &[Interval],
        ec: &[f64],
        xc: &[f64; N],
        x0: IBox<N>,
        c: &Mat<f64, N>,
    ) -> Result<IBox<N>, String> {
        let ci: IBox<N> = xc.map(Interval::point);
        let eci: Vec<Interval> = ec.iter().map(|&v| Interval::point(v)).collect();
        // C·G(xc, E): the natural form ∩ the mean-value form in e.
        let g_nat = residual_e(self.model, &self.nom_i, &ci, e);
        let g0 = residual_e(self.model, &self.nom_i, &ci, &eci);
        let ge = jac_e(self.model, &self.nom_i, &ci, e, &self.active);
        let g: IBox<N> = std::array::from_fn(|i| {
            let mut s = g0[i];
            for (col, &k) in ge.iter().zip(&self.active) {
                s = s + col[i] * (e[k] - eci[k]);
            }
            s.intersect(g_nat[i])
        });
        let cg = fmat_ivec(c, &g);
        let mut x = x0;
        for _ in 0..30 {
            let a = jac_d(self.model, &self.nom_i, &x, e);
            let em = identity_minus(c, &a);
            let dx: IBox<N> = std::array::from_fn(|i| x[i] - ci[i]);
            let ed = mat_vec(&em, &dx);
            let k: IBox<N> = std::array::from_fn(|i| ci[i] - cg[i] + ed[i]);
            if !k.iter().all(|v| v.is_bounded_nonempty()) {
                return Err("the pose Jacobian is unbounded over the error set".into());
            }
            if (0..N).all(|i| k[i].interior(x[i])) {
                if !(inf_norm_upper(&em) < 1.0) {
                    return Err("the preconditioned pose Jacobian is not near the identity".into());
                }
                return Ok(k);
            }
            x = std::array::from_fn(|i| {
                let h = k[i].hull(x[i]);
                h.inflate(0.1 * h.wid() + 1e-300)
            });
            if !x.iter().all(|v| v.wid() < 1.0) {
                break;
            }
        }
        Err(
            "Krawczyk's test failed over the whole error set (the sources may be too large, or \
             the pose near a singularity)"
                .into(),
        )
    }

    /// Float solution at the point `e` by chord iterations from `x`.
    fn solve_f(&self, e: &[f64], mut x: [f64; N]) -> Option<[f64; N]> {
        for _ in 0..40 {
            let g = residual_e(self.model, &self.nom_f, &x, e);
            let a = jac_d(self.model, &self.nom_f, &x, e);
            let ai = inverse(&a)?;
            let dx = mat_vec(&ai, &g);
            let mut small = true;
            for i in 0..N {
                x[i] -= dx[i];
                small &= dx[i].abs() <= 1e-17 + 1e-15 * x[i].abs();
            }
            if !x.iter().all(|v| v.is_finite()) {
                return None;
            }
            if small {
                break;
            }
        }
        Some(x)
    }

    /// Enclosure of the branch's solution at the point (or small box) `e`, contracted from
    /// `x` (which contains it: the branch's unique solution over a set holding `e`).
    fn contract(&self, e: &[Interval], guess: &[f64; N], x: &IBox<N>) -> Option<IBox<N>> {
        let c = inverse(&jac_d(self.model, &self.nom_f, guess, &mid(e)))?;
        let ci: IBox<N> = guess.map(Interval::point);
        let g = residual_e(self.model, &self.nom_i, &ci, e);
        let cg = fmat_ivec(&c, &g);
        let mut x = *x;
        for _ in 0..8 {
            let a = jac_d(self.model, &self.nom_i, &x, e);
            let em = identity_minus(&c, &a);
            let dx: IBox<N> = std::array::from_fn(|i| x[i] - ci[i]);
            let ed = mat_vec(&em, &dx);
            let k: IBox<N> = std::array::from_fn(|i| (ci[i] - cg[i] + ed[i]).intersect(x[i]));
            if k.iter().any(|v| v.is_empty()) {
                return None;
            }
            let done = (0..N).all(|i| k[i].wid() >= 0.9 * x[i].wid());
            x = k;
            if done {
                break;
            }
        }
        Some(x)
    }

    /// The piece over the box `e` (a sub-box of the outer box), inside the proved `x_all`.
    fn piece(&self, e: Vec<Interval>, x_all: &IBox<N>, whole: bool) -> Option<Piece<N>> {
        let centre: Vec<f64> = e
            .iter()
            .enumerate()
            .map(|(k, v)| {
                if self.sources.ball_of(k).is_some() || whole {
                    0.0
                } else {
                    v.mid()
                }
            })
            .collect();
        let centre = if whole { vec![0.0; e.len()] } else { centre };
        let (xf, xc) = if whole {
            ([0.0; N], [Interval::ZERO; N])
        } else {
            let xf = self.solve_f(&centre, [0.0; N])?;
            let ci: Vec<Interval> = centre.iter().map(|&v| Interval::point(v)).collect();
            (xf, self.contract(&ci, &xf, x_all)?)
        };
        // The enclosure over the piece: contracted from the whole set's.
        let x = if whole {
            *x_all
        } else {
            self.contract(&e, &xf, x_all)?
        };
        let c = inverse(&jac_d(self.model, &self.nom_f, &xf, &centre))?;
        let bf = jac_e(self.model, &self.nom_f, &xf, &centre, &self.active);
        let j: Vec<[f64; N]> = bf
            .iter()
            .map(|col| {
                let v = mat_vec(&c, col);
                v.map(|z| -z)
            })
            .collect();
        // J(X, E) column by column.
        let a = jac_d(self.model, &self.nom_i, &x, &e);
        let em = identity_minus(&c, &a);
        let en = inf_norm_upper(&em);
        // `J(ξ) − J_f = −A(ξ)⁻¹ (B(ξ) + A(ξ)·J_f)` exactly for any float `J_f`: the
        // right-hand side is the derivative of `G` along `(J_f,k, e_k)`, enclosed in one pass
        // (small: it vanishes at the centre up to the float error of `J_f`), so the solve's
        // overestimation is relative to it, not to `J`.
        let dirs = directional(self.model, &self.nom_i, &x, &e, &self.active, &j);
        let mut rem = [Interval::ZERO; N];
        let mut rem_of = Vec::with_capacity(self.active.len());
        let mut jhull = Vec::with_capacity(self.active.len());
        for ((col, &k), jf) in dirs.iter().zip(&self.active).zip(&j) {
            let b = fmat_ivec(&c, col).map(|z| -z);
            let djk = crate::arith::linalg::solve_near_identity(&em, en, &b)?;
            jhull.push(std::array::from_fn(|i| Interval::point(jf[i]) + djk[i]));
            let de = e[k] - Interval::point(centre[k]);
            let mut of = [0.0; N];
            for i in 0..N {
                let term = djk[i] * de;
                of[i] = term.mag();
                rem[i] = rem[i] + term;
            }
            rem_of.push(of);
        }
        Some(Piece {
            e,
            centre,
            xc,
            j,
            rem,
            rem_of,
            jhull,
        })
    }
}

/// Upper bound of `h(u)` over the directions of the arc whose chord joins the float points
/// `u0`, `u1`, from upper bounds `h0`, `h1` of `h` there (convexity; see [`Linear::max`]).
fn arc_bound(u0: [f64; 2], u1: [f64; 2], h0: f64, h1: f64) -> f64 {
    let (a0, a1, b0, b1) = (
        Interval::point(u0[0]),
        Interval::point(u0[1]),
        Interval::point(u1[0]),
        Interval::point(u1[1]),
    );
    let cross = (a0 * b1 - a1 * b0).abs();
    let chord = ((b0 - a0).sqr() + (b1 - a1).sqr()).sqrt();
    let dist = (cross / chord).inf();
    if !(dist > 0.0) {
        return f64::INFINITY;
    }
    let top = h0.max(h1);
    if top <= 0.0 {
        // h ≤ 0 on the chord: h(u) = h(w)/‖w‖ ≤ 0 for its directions.
        return 0.0;
    }
    (Interval::point(top) / Interval::point(dist)).sup()
}

fn mid(e: &[Interval]) -> Vec<f64> {
    e.iter().map(|v| v.mid()).collect()
}

/// A ball's columns `(coordinate, column)` and its radius.
type Ball = (Vec<(usize, [f64; 3])>, f64);

/// Directions of the first grid of [`Linear::max`] (half those of
/// [`Linear::directions_above`]).
const GRID: usize = 32;

/// An arc of directions to refine: angles, end points, upper bounds of `h` there.
type ArcTodo = (f64, f64, [f64; 2], [f64; 2], f64, f64);

/// A reduced piece with its value, and the best verified point found.
type Reduced<const N: usize> = (Option<(f64, Piece<N>)>, Option<(f64, Vec<f64>)>);

/// A square of directions on a face of the cube `[−1, 1]³`: the face's axis and sign, and
/// `(s0, s1, t0, t1)` along the next two axes (dyadic: exact corners).
type Square = (usize, f64, [f64; 4]);

/// The point of the cube face `(ax, sg)` at `(s, t)`.
fn cube_point(ax: usize, sg: f64, s: f64, t: f64) -> [f64; 3] {
    let mut w = [0.0; 3];
    w[ax] = sg;
    w[(ax + 1) % 3] = s;
    w[(ax + 2) % 3] = t;
    w
}

/// The four corners of a square.
fn square_corners(q: &Square) -> [[f64; 3]; 4] {
    let (ax, sg, [s0, s1, t0, t1]) = *q;
    [(s0, t0), (s1, t0), (s1, t1), (s0, t1)].map(|(s, t)| cube_point(ax, sg, s, t))
}

/// The initial squares: each face cut into `m × m`.
fn initial_squares(m: usize) -> Vec<Square> {
    let f = |k: usize| -1.0 + 2.0 * k as f64 / m as f64;
    let mut out = Vec::with_capacity(6 * m * m);
    for ax in 0..3 {
        for sg in [1.0, -1.0] {
            for i in 0..m {
                for j in 0..m {
                    out.push((ax, sg, [f(i), f(i + 1), f(j), f(j + 1)]));
                }
            }
        }
    }
    out
}

/// The four quarters of a square (`None` when it cannot be halved).
fn quarters(q: &Square) -> Option<[Square; 4]> {
    let (ax, sg, [s0, s1, t0, t1]) = *q;
    let (sm, tm) = (0.5 * (s0 + s1), 0.5 * (t0 + t1));
    if !(sm > s0 && sm < s1 && tm > t0 && tm < t1) {
        return None;
    }
    Some(
        [
            [s0, sm, t0, tm],
            [sm, s1, t0, tm],
            [s0, sm, tm, t1],
            [sm, s1, tm, t1],
        ]
        .map(|r| (ax, sg, r)),
    )
}

/// The linear image's data for one measure on one piece: columns (rows of the measure) of
/// the box coordinates and of the balls, with the outer radii.
struct Linear {
    dim: usize,
    boxes: Vec<(usize, [f64; 3], f64)>,
    balls: Vec<Ball>,
}

impl Linear {
    fn of<const N: usize>(
        meas: &Measure,
        p: &Piece<N>,
        active: &[usize],
        sources: &Sources,
        only: Option<&[usize]>,
    ) -> Linear {
        let rows = rows_of(meas);
        let dim = rows.len();
        let mut boxes = Vec::new();
        let mut balls: Vec<Ball> = vec![(Vec::new(), 0.0); sources.balls.len()];
        for (jcol, &k) in active.iter().enumerate() {
            if only.is_some_and(|o| !o.contains(&k)) {
                continue;
            }
            let col: [f64; 3] = std::array::from_fn(|i| rows.get(i).map_or(0.0, |&r| p.j[jcol][r]));
            let r = (p.e[k] - Interval::point(p.centre[k])).mag();
            match sources.ball_of(k) {
                Some(b) => {
                    balls[b].0.push((k, col));
                    balls[b].1 = sources.radius[k].iv.sup();
                }
                None => boxes.push((k, col, r)),
            }
        }
        balls.retain(|b| !b.0.is_empty());
        Linear { dim, boxes, balls }
    }

    /// An enclosure of `h(u) = u·a + Σ r_k |u·M_k| + Σ r_B ‖M_Bᵀ u‖` at the float point `u`
    /// (`a` an interval vector: the supremum over it). The box terms are summed in floats
    /// with an a-priori bound of the rounding error (standard bounds: each `u·M_k` is within
    /// `γ₂ (|u₀m₀| + |u₁m₁|)` of the computed one, each product and the sum of the `n`
    /// non-negative terms within `γ_{n+1}` relative; bounded here by `4u` and `(n + 2)u`
    /// with margin, `u = 2⁻⁵³`); the offset and the balls in interval arithmetic.
    fn h(&self, u: [f64; 3], a: [Interval; 3]) -> Interval {
        const UNIT: f64 = f64::EPSILON * 0.5;
        let (mut sum, mut abs) = (0.0f64, 0.0f64);
        for &(_, m, r) in &self.boxes {
            let (p0, p1, p2) = (u[0] * m[0], u[1] * m[1], u[2] * m[2]);
            sum += r * (p0 + p1 + p2).abs();
            abs += r * (p0.abs() + p1.abs() + p2.abs());
        }
        let n = self.boxes.len() as f64;
        let err = (5.0 * UNIT * abs + (n + 2.0) * UNIT * sum) * (1.0 + 1e-9) + f64::MIN_POSITIVE;
        let boxes = Interval::new((sum - err).next_down().max(0.0), (sum + err).next_up())
            .unwrap_or(Interval::ENTIRE);
        let w = u.map(Interval::point);
        let s = w[0] * a[0] + w[1] * a[1] + w[2] * a[2] + boxes;
        if self.balls.is_empty() {
            return s;
        }
        // The balls' terms `r_B ‖M_Bᵀ u‖` in floats with a priori bounds: each `u·m` is within
        // `e = 4u·Σ|u_i m_i|` of the computed `d` (the standard `γ₃` bound, with margin), so
        // `‖M_Bᵀ u‖` lies between the norms of `max(|d| − e, 0)` and `|d| + e`; the sums of
        // squares, the square roots, the products by `r_B` and the sum over the balls then
        // round with relative errors below `(2k + 2n + 12)u` (`k` columns, `n` balls), bounded
        // by `2(k + n + 8)u`, and one more ulp outward.
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        let mut kmax = 0usize;
        for (cols, r) in &self.balls {
            let (mut ql, mut qh) = (0.0f64, 0.0f64);
            for &(_, m) in cols {
                let (p0, p1, p2) = (u[0] * m[0], u[1] * m[1], u[2] * m[2]);
                let d = (p0 + p1 + p2).abs();
                let e = 4.0 * UNIT * (p0.abs() + p1.abs() + p2.abs()) + f64::MIN_POSITIVE;
                let (dl, dh) = ((d - e).max(0.0), d + e);
                ql += dl * dl;
                qh += dh * dh;
            }
            kmax = kmax.max(cols.len());
            lo += r * ql.sqrt();
            hi += r * qh.sqrt();
        }
        let rel = 2.0 * (kmax + self.balls.len() + 8) as f64 * UNIT;
        let balls = Interval::new(
            ((lo * (1.0 - rel)).next_down() - f64::MIN_POSITIVE).max(0.0),
            (hi * (1.0 + rel)).next_up() + f64::MIN_POSITIVE,
        )
        .unwrap_or(Interval::ENTIRE);
        s + balls
    }

    /// Upper bound of `max_{‖u‖=1} h(u)` and the best direction found (`dim` 1: `u = ±1`),
    /// and the upper ends of `h` at the first grid's [`GRID`] directions `θ_j = 2πj/GRID`
    /// (`dim` 2; empty for `dim` 1), which [`Linear::directions_above`] takes instead of
    /// evaluating them again.
    fn max(&self, a: [Interval; 3], tol: f64) -> (f64, [f64; 3], Vec<f64>) {
        if self.dim == 1 {
            let hp = self.h([1.0, 0.0, 0.0], a);
            let hm = self.h([-1.0, 0.0, 0.0], a);
            return if hp.sup() >= hm.sup() {
                (hp.sup(), [1.0, 0.0, 0.0], Vec::new())
            } else {
                (hm.sup(), [-1.0, 0.0, 0.0], Vec::new())
            };
        }
        if self.dim == 3 {
            let (h, u) = self.max3(a, tol);
            return (h, u, Vec::new());
        }
        // `h` is convex and positively homogeneous. On the chord `w(λ)` between the float
        // points `u0`, `u1` of an arc of directions, `h(w(λ)) ≤ max(h(u0), h(u1))`
        // (convexity) and `‖w(λ)‖` is at least the distance from the origin to the chord's
        // line, `|u0 × u1| / ‖u1 − u0‖`: `max(h(u0), h(u1)) / dist` bounds `h` over every
        // direction of the arc. The chords of consecutive points around the circle meet every
        // ray from the origin, so the largest arc bound bounds the maximum; the arcs near the
        // maximum are halved (the bound's excess is second order in the arc's angle).
        let pt = |th: f64| [th.cos(), th.sin()];
        let hu = |u: [f64; 2]| self.h([u[0], u[1], 0.0], a);
        let bound = arc_bound;
        let m0 = GRID;
        let tau = std::f64::consts::TAU;
        let mut best = f64::NEG_INFINITY;
        let mut best_u = [1.0, 0.0];
        // The width of the enclosures of `h` (the offset `a` is an interval): an excess that
        // no refinement of the directions removes, so the search stops within it.
        let mut slack = 0.0f64;
        let mut hs: Vec<(f64, [f64; 2], f64)> = Vec::with_capacity(m0);
        for j in 0..m0 {
            let th = tau * j as f64 / m0 as f64;
            let u = pt(th);
            let v = hu(u);
            slack = slack.max(v.wid());
            // A lower value of the maximum: h(u)/‖u‖ at a point.
            let n = (Interval::point(u[0]).sqr() + Interval::point(u[1]).sqr()).sqrt();
            let lo = (v / n).inf();
            if lo > best {
                best = lo;
                best_u = u;
            }
            hs.push((th, u, v.sup()));
        }
        // Live arcs: (bound, θ0, θ1, u0, u1, h0, h1).
        type Arc = (f64, f64, f64, [f64; 2], [f64; 2], f64, f64);
        let mut live: Vec<Arc> = (0..m0)
            .map(|j| {
                let (t0, u0, h0) = hs[j];
                let (t1, u1, h1) = if j + 1 < m0 {
                    hs[j + 1]
                } else {
                    (tau, hs[0].1, hs[0].2)
                };
                (bound(u0, u1, h0, h1), t0, t1, u0, u1, h0, h1)
            })
            .collect();
        let mut frozen = f64::NEG_INFINITY;
        for _ in 0..2000 {
            let (ix, arc) = live
                .iter()
                .enumerate()
                .max_by(|x, y| x.1 .0.total_cmp(&y.1 .0))
                .map(|(i, a)| (i, *a))
                .expect("non-empty");
            if arc.0 - best <= tol * best.abs().max(1e-300) + slack || !arc.0.is_finite() {
                break;
            }
            let (_, t0, t1, u0, u1, h0, h1) = arc;
            let tm = 0.5 * (t0 + t1);
            if !(tm > t0 && tm < t1) {
                // Not to be halved any more: its bound stays in the result.
                frozen = frozen.max(arc.0);
                live.swap_remove(ix);
                if live.is_empty() {
                    break;
                }
                continue;
            }
            let um = pt(tm);
            let v = hu(um);
            slack = slack.max(v.wid());
            let n = (Interval::point(um[0]).sqr() + Interval::point(um[1]).sqr()).sqrt();
            let lo = (v / n).inf();
            if lo > best {
                best = lo;
                best_u = um;
            }
            let hm = v.sup();
            live.swap_remove(ix);
            for child in [
                (bound(u0, um, h0, hm), t0, tm, u0, um, h0, hm),
                (bound(um, u1, hm, h1), tm, t1, um, u1, hm, h1),
            ] {
                if child.0 > best {
                    live.push(child);
                }
            }
            if live.is_empty() {
                break;
            }
        }
        let up = live.iter().map(|l| l.0).fold(best.max(frozen), f64::max);
        (
            up,
            [best_u[0], best_u[1], 0.0],
            hs.iter().map(|h| h.2).collect(),
        )
    }

    /// The bound of `h` over the directions of a square of a cube face (see
    /// [`Linear::max3`]): the upper bound, the square's normalised centre `c` (`‖c‖ ≤ 1`) and
    /// a lower value of the maximum, `h(c)/‖c‖`.
    fn square(&self, a: [Interval; 3], q: &Square) -> (f64, [f64; 3], f64, f64) {
        let (ax, sg, [s0, s1, t0, t1]) = *q;
        let cf = cube_point(ax, sg, 0.5 * (s0 + s1), 0.5 * (t0 + t1));
        let n = cf.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut c = cf.map(|x| x / n);
        let norm = |c: &[f64; 3]| {
            c.iter()
                .map(|&x| Interval::point(x).sqr())
                .fold(Interval::ZERO, |p, q| p + q)
                .sqrt()
        };
        // ‖c‖ ≤ 1 certainly.
        while !(norm(&c).sup() <= 1.0) {
            c = c.map(|x| x * (1.0 - 1e-15));
        }
        let hc = self.h(c, a);
        let lo = (hc / norm(&c)).inf();
        let wid = hc.wid();
        let mut up = f64::NEG_INFINITY;
        for w in square_corners(q) {
            let hw = self.h(w, a).sup();
            let cw = (0..3)
                .map(|i| Interval::point(c[i]) * Interval::point(w[i]))
                .fold(Interval::ZERO, |p, q| p + q)
                .inf();
            if !(cw > 0.0) {
                return (f64::INFINITY, c, lo, wid);
            }
            up = up.max((Interval::point(hw) / Interval::point(cw)).sup());
        }
        (up, c, lo, wid)
    }

    /// [`Linear::max`] in three dimensions. Every direction is a positive multiple of a
    /// point `w` of a face of the cube `[−1, 1]³`; a face is cut into dyadic squares (exact
    /// corners). On a square `Q` with corners `w_i` and any `c` with `‖c‖ ≤ 1` and
    /// `c·w_i > 0`: a point `w = Σ λ_i w_i` has `h(w) ≤ Σ λ_i h(w_i)` (convexity) and
    /// `‖w‖ ≥ c·w = Σ λ_i c·w_i`, so `h(w)/‖w‖ ≤ max_i h(w_i)/(c·w_i)` (the mediant). With
    /// `c` the normalised centre of the square the excess is second order in its size near
    /// the maximum; the squares of largest bound are quartered.
    fn max3(&self, a: [Interval; 3], tol: f64) -> (f64, [f64; 3]) {
        let mut best = f64::NEG_INFINITY;
        let mut best_u = [1.0, 0.0, 0.0];
        let mut live: Vec<(f64, Square)> = Vec::with_capacity(256);
        // As in two dimensions: the width of `h`'s enclosures bounds what refining can remove.
        let mut slack = 0.0f64;
        let mut add =
            |q: Square, live: &mut Vec<(f64, Square)>, best: &mut f64, slack: &mut f64| {
                let (up, c, lo, wid) = self.square(a, &q);
                if lo > *best {
                    *best = lo;
                    best_u = c;
                }
                *slack = slack.max(wid);
                live.push((up, q));
            };
        for q in initial_squares(4) {
            add(q, &mut live, &mut best, &mut slack);
        }
        let mut frozen = f64::NEG_INFINITY;
        for _ in 0..1500 {
            let Some((ix, _)) = live
                .iter()
                .enumerate()
                .max_by(|x, y| x.1 .0.total_cmp(&y.1 .0))
            else {
                break;
            };
            let (b, q) = live[ix];
            if b - best <= tol * best.abs().max(1e-300) + slack || !b.is_finite() {
                break;
            }
            live.swap_remove(ix);
            let Some(children) = quarters(&q) else {
                frozen = frozen.max(b);
                if live.is_empty() {
                    break;
                }
                continue;
            };
            for child in children {
                add(child, &mut live, &mut best, &mut slack);
            }
            live.retain(|l| l.0 > best);
            if live.is_empty() {
                break;
            }
        }
        let up = live.iter().map(|l| l.0).fold(best.max(frozen), f64::max);
        (up, best_u)
    }

    /// Upper bound of `max ‖Σ e_k M_k‖` over the box `|e_k| ≤ r_k` (no balls, no offset):
    /// the norm is convex, so the maximum is at a vertex; every vertex (up to the sign of
    /// the whole) is evaluated in interval arithmetic.
    fn vertex_max(&self) -> f64 {
        let n = self.boxes.len();
        let mut best = 0.0f64;
        for mask in 0..(1usize << n.saturating_sub(1)) {
            let mut v = [Interval::ZERO; 3];
            for (j, &(_, m, r)) in self.boxes.iter().enumerate() {
                let s = if mask >> j & 1 == 1 { -r } else { r };
                for i in 0..3 {
                    v[i] = v[i] + Interval::point(s) * Interval::point(m[i]);
                }
            }
            best = best.max((v[0].sqr() + v[1].sqr() + v[2].sqr()).sqrt().sup());
        }
        best
    }

    /// A superset of the unit directions `u` with `h(u) ≥ tau`, as chords `(u0, u1)` of arcs
    /// (every such direction is a positive multiple of a point of a chord); `dim` 1: the
    /// points `±1` as degenerate chords. `None` when too many arcs would be needed. `grid`:
    /// the upper ends of `h` at `θ_j = 2πj/GRID` from [`Linear::max`] with the same `a` (the
    /// same doubles as the even points of this grid), or empty.
    fn directions_above(
        &self,
        a: [Interval; 3],
        tau: f64,
        grid: &[f64],
    ) -> Option<Vec<Vec<[f64; 3]>>> {
        if self.dim == 1 {
            let mut out = Vec::new();
            for u in [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]] {
                let v = self.h(u, a);
                if v.sup() >= tau {
                    out.push(vec![u]);
                }
            }
            return Some(out);
        }
        if self.dim == 3 {
            return self.squares_above(a, tau);
        }
        let pt = |th: f64| [th.cos(), th.sin()];
        let hu = |u: [f64; 2]| self.h([u[0], u[1], 0.0], a).sup();
        let tau_c = std::f64::consts::TAU;
        let m0 = 2 * GRID;
        // `h` at each point of the grid once (`2πj/m0` for even `j` is the double `2π(j/2)/GRID`
        // of `max`'s grid: scaling by two is exact).
        let hs: Vec<f64> = (0..m0)
            .map(|j| match grid.get(j / 2) {
                Some(&v) if j % 2 == 0 && grid.len() == GRID => v,
                _ => hu(pt(tau_c * j as f64 / m0 as f64)),
            })
            .collect();
        let mut todo: Vec<ArcTodo> = (0..m0)
            .map(|j| {
                let (t0, t1) = (
                    tau_c * j as f64 / m0 as f64,
                    tau_c * (j + 1) as f64 / m0 as f64,
                );
                let (u0, u1) = (pt(t0), if j + 1 == m0 { pt(0.0) } else { pt(t1) });
                (t0, t1, u0, u1, hs[j], hs[(j + 1) % m0])
            })
            .collect();
        let mut out = Vec::new();
        let mut evals = 0;
        while let Some((t0, t1, u0, u1, h0, h1)) = todo.pop() {
            let b = arc_bound(u0, u1, h0, h1);
            if b < tau {
                continue;
            }
            if t1 - t0 <= 0.008 || evals > 200 {
                out.push(vec![[u0[0], u0[1], 0.0], [u1[0], u1[1], 0.0]]);
                if out.len() > 256 {
                    return None;
                }
                continue;
            }
            let tm = 0.5 * (t0 + t1);
            let um = pt(tm);
            let hm = hu(um);
            evals += 1;
            todo.push((t0, tm, u0, um, h0, hm));
            todo.push((tm, t1, um, u1, hm, h1));
        }
        Some(out)
    }

    /// [`Linear::directions_above`] in three dimensions: the squares of cube faces (their
    /// corners) whose bound ([`Linear::square`]) reaches `tau`, quartered down to a side of
    /// 1/32 of a face; `None` beyond 256 of them.
    fn squares_above(&self, a: [Interval; 3], tau: f64) -> Option<Vec<Vec<[f64; 3]>>> {
        let mut todo = initial_squares(4);
        let mut out = Vec::new();
        let mut evals = 0;
        while let Some(q) = todo.pop() {
            let (up, _, _, _) = self.square(a, &q);
            evals += 1;
            if up < tau {
                continue;
            }
            let side = q.2[1] - q.2[0];
            match quarters(&q) {
                Some(children) if side > 1.0 / 16.0 && evals < 2000 => todo.extend(children),
                _ => {
                    out.push(square_corners(&q).to_vec());
                    if out.len() > 256 {
                        return None;
                    }
                }
            }
        }
        Some(out)
    }

    /// The point of the piece's sources where the first-order term is largest along `u`
    /// (inside the exact set: inner radii; `base` holds the other coordinates).
    fn argmax(&self, u: [f64; 3], base: &mut [f64], r_in: &[f64], centre: &[f64], rad: &[f64]) {
        for &(k, m, _) in &self.boxes {
            let dir = u[0] * m[0] + u[1] * m[1] + u[2] * m[2];
            // Inner half-width of the piece along k: within the exact box.
            let h = rad[k].min(r_in[k] - centre[k].abs()).max(0.0);
            base[k] = centre[k] + if dir >= 0.0 { h } else { -h };
        }
        for (cols, _) in &self.balls {
            let v: Vec<f64> = cols
                .iter()
                .map(|&(_, m)| u[0] * m[0] + u[1] * m[1] + u[2] * m[2])
                .collect();
            let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            let k0 = cols[0].0;
            let r = r_in[k0];
            for (&(k, _), vi) in cols.iter().zip(&v) {
                base[k] = if n > 0.0 { vi / n * r } else { 0.0 };
            }
            // Rounding: shrink until the norm is certainly within the inner radius.
            let mut f = 1.0 - 1e-12;
            loop {
                let q = cols
                    .iter()
                    .map(|&(k, _)| Interval::point(base[k]).sqr())
                    .fold(Interval::ZERO, |a, b| a + b)
                    .sqrt();
                if q.sup() <= r || f < 0.5 {
                    break;
                }
                for &(k, _) in cols {
                    base[k] *= f;
                }
                f *= f;
            }
        }
    }
}

/// Certified bounds of each measure of the model over the sources at one nominal pose.
pub fn certify_sources<M: Model<N>, const N: usize>(
    model: &M,
    pose: &[Real; N],
    sources: &Sources,
    opts: &SourceOptions,
) -> Result<SourceReport<N>, SourcesError> {
    certify_sources_of(model, pose, sources, opts, model.measures())
}

/// [`certify_sources`] for the given measures of the model only (in that order): the branch
/// proof is the same, the bounds of the others are not computed.
pub fn certify_sources_of<M: Model<N>, const N: usize>(
    model: &M,
    pose: &[Real; N],
    sources: &Sources,
    opts: &SourceOptions,
    measures: &[Measure],
) -> Result<SourceReport<N>, SourcesError> {
    let n_geo: usize = model
        .geometric_parameters()
        .iter()
        .map(|p| p.components.len())
        .sum::<usize>()
        + model
            .clearance_joints()
            .iter()
            .map(|j| j.dim)
            .sum::<usize>();
    if sources.radius.len() != N + n_geo || sources.joints != N {
        return Err(SourcesError::Invalid(format!(
            "the sources have {} coordinates; robot {} has {N} joints and {n_geo} geometric \
             coordinates",
            sources.radius.len(),
            model.name()
        )));
    }
    for (k, r) in sources.radius.iter().enumerate() {
        if !(r.iv.inf() >= 0.0 && r.iv.sup().is_finite() && r.f.is_finite()) {
            return Err(SourcesError::Invalid(format!(
                "source {} has radius {}: expected a finite number >= 0",
                k + 1,
                r.f
            )));
        }
    }
    let nom_f = model.nominal::<f64>(pose).map_err(SetupError::from)?;
    let nom_i = model.nominal::<Interval>(pose).map_err(SetupError::from)?;
    let r_out: Vec<f64> = sources.radius.iter().map(|r| r.iv.sup()).collect();
    let r_in: Vec<f64> = sources.radius.iter().map(|r| r.iv.inf()).collect();
    let active: Vec<usize> = (0..r_out.len()).filter(|&k| r_out[k] > 0.0).collect();
    let zero_e = vec![0.0; r_out.len()];
    let refuse = |why: String| SourceReport {
        branch: Err(why.clone()),
        bounds: measures
            .iter()
            .map(|m| SourceBound {
                measure: *m,
                lower: None,
                upper: None,
                status: Status::NotCertified,
                reason: Some(why.clone()),
                witness: None,
                first_order: f64::NAN,
                remainder: f64::NAN,
                shares: Vec::new(),
                pieces: 0,
            })
            .collect(),
    };
    let Some(c) = inverse(&jac_d(model, &nom_f, &[0.0; N], &zero_e)) else {
        return Ok(refuse(
            "the nominal pose is a Type 2 (parallel) singularity".to_string(),
        ));
    };
    let prep = Prepared {
        model,
        nom_f,
        nom_i,
        r_out,
        r_in,
        active,
        c,
        sources: sources.clone(),
    };
    let e_all = prep.outer_box();
    // The first box of the branch proof: 1.5× the linearised image.
    let bf = jac_e(model, &prep.nom_f, &[0.0; N], &zero_e, &prep.active);
    let x0: IBox<N> = std::array::from_fn(|i| {
        let r: f64 = bf
            .iter()
            .zip(&prep.active)
            .map(|(col, &k)| mat_vec(&prep.c, col)[i].abs() * prep.r_out[k])
            .sum();
        Interval::ZERO.inflate(1.5 * r + 1e-300)
    });
    let x_all = match prep.krawczyk(&e_all, &zero_e, &[0.0; N], x0, &prep.c) {
        Ok(x) => x,
        Err(why) => return Ok(refuse(why)),
    };
    let t_all: IBox<N> = std::array::from_fn(|k| e_all[k]);
    let conds = model.conditions_src(&prep.nom_i, &x_all, &t_all, &e_all[N..]);
    for (k, v) in conds.iter().enumerate() {
        if !v.certainly_positive() {
            return Ok(refuse(format!(
                "validity condition may fail over the error set: {}",
                model.condition_name(k)
            )));
        }
    }
    let Some(root) = prep.piece(e_all.clone(), &x_all, true) else {
        return Ok(refuse(
            "the Jacobian over the error set could not be enclosed".into(),
        ));
    };
    let bounds = measures
        .iter()
        .map(|m| bound_measure(&prep, m, &root, &x_all, opts))
        .collect();
    Ok(SourceReport {
        branch: Ok(x_all),
        bounds,
    })
}

/// The rows of δ whose Euclidean norm the bound is taken of: the position's coordinates,
/// the orientation's `τ`, the tilt's `(g1, g2)`, the torsion's `g3`.
fn rows_of(meas: &Measure) -> Vec<usize> {
    let o = meas.offset;
    match meas.kind {
        MeasureKind::Position => (o..o + meas.dim).collect(),
        MeasureKind::Orientation => vec![o],
        MeasureKind::Tilt => vec![o, o + 1],
        MeasureKind::Torsion => vec![o + 2],
    }
}

/// The offset `a` (the solution at a piece's centre) in the measure's rows.
fn offset_of<const N: usize>(rows: &[usize], xc: &IBox<N>) -> [Interval; 3] {
    std::array::from_fn(|i| rows.get(i).map_or(Interval::ZERO, |&r| xc[r]))
}

/// Upper bound of the measure's norm over a piece: `(first order, remainder, direction,
/// grid)` (the grid of [`Linear::max`]).
fn piece_upper<const N: usize>(
    meas: &Measure,
    p: &Piece<N>,
    lin: &Linear,
    tol: f64,
) -> (f64, f64, [f64; 3], Vec<f64>) {
    let (h, u, grid) = lin.max(offset_of(&rows_of(meas), &p.xc), tol);
    (h, piece_rem(meas, p), u, grid)
}

/// Upper bound of the Euclidean norm of the remainder of a piece in the measure's rows, as
/// in [`piece_upper`] (without the first-order maximum).
fn piece_rem<const N: usize>(meas: &Measure, p: &Piece<N>) -> f64 {
    let rows = rows_of(meas);
    if rows.len() == 1 {
        return p.rem[rows[0]].mag();
    }
    rows.iter()
        .map(|&r| Interval::point(p.rem[r].mag()).sqr())
        .fold(Interval::ZERO, |a, b| a + b)
        .sqrt()
        .sup()
}

/// A lower bound of the norm whose measure is `m` (the inverse of [`norm_to_measure`],
/// rounded down): `m` itself for positions, `tan(m/2)` for angles (for the tilt,
/// `α ≤ 2·atan ‖(g1, g2)‖`: see [`norm_to_measure`]).
fn norm_of_measure(meas: &Measure, m: f64) -> f64 {
    if !(m > 0.0) {
        return 0.0;
    }
    match meas.kind {
        MeasureKind::Position => m,
        _ => {
            // tan is increasing: bisect for the largest float `x` with `2·atan(x) ≤ m`
            // (certainly), from the estimate.
            let mut x = (0.5 * m).tan() * (1.0 - 1e-12);
            for _ in 0..4 {
                if (Interval::point(2.0) * Interval::point(x).atan()).sup() <= m {
                    return x;
                }
                x *= 1.0 - 1e-10;
            }
            0.0
        }
    }
}

/// Upper bound of the measure where the Euclidean norm of its rows of `δ` (the position's
/// coordinates, the orientation's `τ`, the tilt's `(g1, g2)`, the torsion's `g3`) is at
/// most `norm_up`: the position itself, `2·atan` of it for the orientation and the torsion,
/// and for the tilt `2·atan ‖(g1, g2)‖` too: `sin²(α/2) = a/(1 + a + g3²) ≤ a/(1 + a)` with
/// `a = g1² + g2²`, and `asin √(a/(1 + a)) = atan √a`.
pub fn norm_to_measure(meas: &Measure, norm_up: f64) -> f64 {
    if !norm_up.is_finite() {
        return norm_up;
    }
    match meas.kind {
        MeasureKind::Tilt => Measure::TORSION.value(Interval::point(norm_up).sqr()).sup(),
        _ => meas.value(Interval::point(norm_up).sqr()).sup(),
    }
}

fn bound_measure<M: Model<N>, const N: usize>(
    prep: &Prepared<'_, M, N>,
    meas: &Measure,
    root: &Piece<N>,
    x_all: &IBox<N>,
    opts: &SourceOptions,
) -> SourceBound {
    let mut out = SourceBound {
        measure: *meas,
        lower: None,
        upper: None,
        status: Status::NotCertified,
        reason: None,
        witness: None,
        first_order: f64::NAN,
        remainder: f64::NAN,
        shares: Vec::new(),
        pieces: 1,
    };
    let tol = (opts.rel_tol * 0.05).max(1e-9);
    let lin = Linear::of(meas, root, &prep.active, &prep.sources, None);
    let (h, r, u0, grid0) = piece_upper(meas, root, &lin, tol);
    out.first_order = h;
    out.remainder = r;
    out.shares = prep
        .sources
        .groups
        .iter()
        .map(|g| {
            // An upper bound whatever the tolerance; 1e-4: the table shows 4 digits. A few box
            // coordinates alone: the maximum of the convex norm is at a vertex (exact).
            let l = Linear::of(meas, root, &prep.active, &prep.sources, Some(&g.coords));
            if l.balls.is_empty() && l.boxes.len() <= 8 {
                l.vertex_max()
            } else {
                l.max([Interval::ZERO; 3], 1e-4).0
            }
        })
        .collect();
    // Branch and bound over the box coordinates.
    let mut best_lower = f64::NEG_INFINITY;
    let mut best_w: Option<Vec<f64>> = None;
    let mut consider = |found: Option<(f64, Vec<f64>)>| {
        if let Some((lo, pt)) = found {
            if lo > best_lower {
                best_lower = lo;
                best_w = Some(pt);
            }
        }
        best_lower
    };
    let upper_of = |p: &Piece<N>| -> (f64, [f64; 3], Vec<f64>) {
        let l = Linear::of(meas, p, &prep.active, &prep.sources, None);
        let (h, r, u, grid) = piece_upper(meas, p, &l, tol);
        (
            norm_to_measure(meas, (Interval::point(h) + Interval::point(r)).sup()),
            u,
            grid,
        )
    };
    let mut live: Vec<(f64, Piece<N>)> = Vec::new();
    // The root's bound, as `upper_of` gives it (computed once above).
    let v0 = norm_to_measure(meas, (Interval::point(h) + Interval::point(r)).sup());
    let mut lower_now = consider(verified_at(prep, meas, root, &lin, u0, x_all));
    let rows = rows_of(meas);
    let (kept, found) = reduce(
        prep,
        meas,
        (root.clone(), grid0),
        v0,
        lower_now,
        x_all,
        tol,
        &rows,
    );
    lower_now = consider(found);
    if let Some(k) = kept {
        live.push(k);
    }
    let met = |up: f64, lo: f64| up - lo <= opts.rel_tol * up || up - lo <= opts.abs_tol;
    let mut pieces = 1;
    loop {
        let up = live.iter().map(|l| l.0).fold(lower_now, f64::max);
        if live.is_empty() || met(up, lower_now) || pieces >= opts.max_pieces {
            break;
        }
        let ix = live
            .iter()
            .enumerate()
            .max_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
            .map(|(i, _)| i)
            .expect("non-empty");
        let (v, p) = live.swap_remove(ix);
        // Split the box coordinate whose terms of the first-order term and of the remainder
        // are largest in the measure's rows (the first split breaks the symmetry that keeps
        // the monotonicity test from fixing coordinates).
        let mut kbest = None;
        let mut wbest = 0.0;
        for (jcol, &k) in prep.active.iter().enumerate() {
            if prep.sources.ball_of(k).is_some() {
                continue;
            }
            let w: f64 = rows
                .iter()
                .map(|&i| p.rem_of[jcol][i] + p.j[jcol][i].abs() * p.e[k].rad())
                .sum();
            if w > wbest {
                wbest = w;
                kbest = Some(k);
            }
        }
        let Some(k) = kbest else {
            live.push((v, p));
            break;
        };
        let m = p.e[k].mid();
        let mut children = Vec::with_capacity(2);
        for half in [
            Interval::new(p.e[k].inf(), m),
            Interval::new(m, p.e[k].sup()),
        ] {
            let mut e = p.e.clone();
            e[k] = half.unwrap_or(p.e[k]);
            match prep.piece(e, x_all, false) {
                Some(q) => children.push(q),
                None => break,
            }
        }
        if children.len() < 2 {
            // Keep the parent's sound bound and stop refining.
            live.push((v, p));
            break;
        }
        for q in children {
            let (vq, u, grid) = upper_of(&q);
            let l = Linear::of(meas, &q, &prep.active, &prep.sources, None);
            lower_now = consider(verified_at(prep, meas, &q, &l, u, x_all));
            let (kept, found) = reduce(
                prep,
                meas,
                (q, grid),
                vq.min(v),
                lower_now,
                x_all,
                tol,
                &rows,
            );
            lower_now = consider(found);
            // A piece none of whose points reaches the lower bound is dropped (the maximum
            // is elsewhere, and the upper bound stays at least the lower bound).
            if let Some(k) = kept {
                live.push(k);
            }
        }
        pieces += 2;
    }
    let up = live.iter().map(|l| l.0).fold(lower_now, f64::max);
    out.pieces = pieces;
    out.upper = up.is_finite().then_some(up);
    if best_lower.is_finite() {
        out.lower = Some(best_lower.max(0.0).min(up));
        out.witness = best_w;
    }
    out.status = if out.upper.is_some() && out.lower.is_some() && met(up, best_lower) {
        Status::Certified
    } else if out.upper.is_some() {
        out.reason = Some(format!(
            "the gap between the bounds was not brought below the tolerance within {} pieces",
            opts.max_pieces
        ));
        Status::BudgetExhausted
    } else {
        out.reason = Some("no upper bound could be proved".into());
        Status::NotCertified
    };
    out
}

/// The monotonicity reduction of a piece (value `v`): with `lower` a verified lower bound
/// `L` of the maximum, the maximum over the piece (if it reaches `L`) is over its points
/// where the norm is at least `L`; the directions `u = Pδ/‖Pδ‖` there satisfy
/// `h(u) + ‖rem‖ ≥ L`. Where `u·∂(Pδ)/∂e_k` has one sign for all those directions and all
/// Jacobians of the piece, the norm increases towards one end of `e_k`'s interval at each
/// such point (and the path stays among them): the maximum is on that face. Fixing those
/// coordinates removes their part of the remainder. `None`: no point of the piece reaches
/// `L` (the piece can be dropped). Also returns the best verified point found. `start`: the
/// piece and the grid of its [`piece_upper`].
#[allow(clippy::too_many_arguments)]
fn reduce<M: Model<N>, const N: usize>(
    prep: &Prepared<'_, M, N>,
    meas: &Measure,
    start: (Piece<N>, Vec<f64>),
    mut v: f64,
    mut lower: f64,
    x_all: &IBox<N>,
    tol: f64,
    rows: &[usize],
) -> Reduced<N> {
    let (mut cur, mut grid) = start;
    let mut best: Option<(f64, Vec<f64>)> = None;
    for _round in 0..4 {
        let l = Linear::of(meas, &cur, &prep.active, &prep.sources, None);
        // Only the remainder: the first-order maximum is not needed here.
        let r = piece_rem(meas, &cur);
        let a = offset_of(rows, &cur.xc);
        let l_norm = norm_of_measure(meas, lower);
        let tau = (Interval::point(l_norm) - Interval::point(r)).inf();
        let Some(arcs) = l.directions_above(a, tau, &grid) else {
            break;
        };
        if arcs.is_empty() && lower.is_finite() {
            return (None, best);
        }
        let mut e = cur.e.clone();
        let mut fixed = 0;
        for (jcol, &k) in prep.active.iter().enumerate() {
            if prep.sources.ball_of(k).is_some() || cur.e[k].inf() == cur.e[k].sup() {
                continue;
            }
            if (cur.e[k].inf() == prep.r_in[k] || cur.e[k].sup() == -prep.r_in[k])
                && cur.e[k].wid() <= 1e-12 * prep.r_out[k]
            {
                continue; // already on a face
            }
            let jk = cur.jhull[jcol];
            // `u·∂(Pδ)/∂e_k` is linear in `u`: one sign at a polygon's corners (for every
            // Jacobian of the enclosure) is its sign over the polygon's directions.
            let dot = |u: &[f64; 3]| {
                rows.iter()
                    .enumerate()
                    .map(|(i, &r)| Interval::point(u[i]) * jk[r])
                    .fold(Interval::ZERO, |p, q| p + q)
            };
            let pos = arcs
                .iter()
                .all(|poly| poly.iter().all(|u| dot(u).certainly_positive()));
            let neg = arcs
                .iter()
                .all(|poly| poly.iter().all(|u| dot(u).certainly_negative()));
            if !(pos || neg) {
                continue;
            }
            let iv = cur.e[k];
            let end = |x: f64| -> Interval {
                // The set's own face: the exact radius lies in [r_in, r_out].
                if x == prep.r_out[k] {
                    Interval::new(prep.r_in[k], prep.r_out[k]).unwrap_or(Interval::point(x))
                } else if x == -prep.r_out[k] {
                    Interval::new(-prep.r_out[k], -prep.r_in[k]).unwrap_or(Interval::point(x))
                } else {
                    Interval::point(x)
                }
            };
            e[k] = if pos { end(iv.sup()) } else { end(iv.inf()) };
            fixed += 1;
        }
        if fixed == 0 {
            break;
        }
        let Some(q) = prep.piece(e, x_all, false) else {
            break;
        };
        let lq = Linear::of(meas, &q, &prep.active, &prep.sources, None);
        let (h, r, u, grid_q) = piece_upper(meas, &q, &lq, tol);
        let vq = norm_to_measure(meas, (Interval::point(h) + Interval::point(r)).sup());
        if let Some((lo, pt)) = verified_at(prep, meas, &q, &lq, u, x_all) {
            if best.as_ref().is_none_or(|b| lo > b.0) {
                best = Some((lo, pt));
            }
            lower = lower.max(lo);
        }
        v = v.min(vq);
        cur = q;
        grid = grid_q;
    }
    (Some((v, cur)), best)
}

/// The verified value of the measure at the first-order maximiser of a piece along `u`:
/// the point (inside the exact set) and the measure's lower end there, from the enclosure of
/// the branch's solution contracted from the whole set's proved enclosure `x_all`.
fn verified_at<M: Model<N>, const N: usize>(
    prep: &Prepared<'_, M, N>,
    meas: &Measure,
    p: &Piece<N>,
    lin: &Linear,
    u: [f64; 3],
    x_all: &IBox<N>,
) -> Option<(f64, Vec<f64>)> {
    let rad: Vec<f64> =
        p.e.iter()
            .zip(&p.centre)
            .map(|(v, &c)| (v.sup() - c).min(c - v.inf()).max(0.0))
            .collect();
    let mut pt = p.centre.clone();
    lin.argmax(u, &mut pt, &prep.r_in, &p.centre, &rad);
    // Inside the exact set: every box coordinate within its inner radius.
    for (k, v) in pt.iter_mut().enumerate() {
        if prep.sources.ball_of(k).is_none() {
            *v = v.clamp(-prep.r_in[k], prep.r_in[k]);
        }
    }
    let guess: [f64; N] =
        std::array::from_fn(|i| p.xc[i].mid() + lin_pred(&p.j, &prep.active, &pt, &p.centre, i));
    let xf = prep.solve_f(&pt, guess)?;
    let ei: Vec<Interval> = pt.iter().map(|&v| Interval::point(v)).collect();
    let x = prep.contract(&ei, &xf, x_all)?;
    let lo = meas.value(meas.merit(&x)).inf();
    lo.is_finite().then_some((lo, pt))
}

fn lin_pred<const N: usize>(
    j: &[[f64; N]],
    active: &[usize],
    pt: &[f64],
    centre: &[f64],
    i: usize,
) -> f64 {
    j.iter()
        .zip(active)
        .map(|(col, &k)| col[i] * (pt[k] - centre[k]))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid [`Linear::max`] hands to [`Linear::directions_above`] is what it would
    /// evaluate itself (the same directions, bit for bit, and values): the arcs are the same
    /// with and without it.
    #[test]
    fn the_shared_grid_changes_nothing() {
        let tau = std::f64::consts::TAU;
        for i in 0..GRID {
            let a = tau * i as f64 / GRID as f64;
            let b = tau * (2 * i) as f64 / (2 * GRID) as f64;
            assert_eq!(a.to_bits(), b.to_bits(), "{i}");
        }
        let lin = Linear {
            dim: 2,
            boxes: vec![
                (0, [1.0, 0.3, 0.0], 2e-5),
                (1, [-0.2, 0.9, 0.0], 1e-5),
                (2, [0.5, 0.5, 0.0], 3e-5),
            ],
            balls: vec![(vec![(3, [0.1, -0.4, 0.0]), (4, [0.7, 0.2, 0.0])], 1e-5)],
        };
        // The offset: the solution at a piece's centre (a point, as enclosed there).
        let a = [
            Interval::point(1.5e-6),
            Interval::point(-1e-6),
            Interval::ZERO,
        ];
        let (h, _, grid) = lin.max(a, 5e-5);
        assert_eq!(grid.len(), GRID);
        for frac in [0.5, 0.9, 0.99, 0.999] {
            let with = lin.directions_above(a, frac * h, &grid);
            let without = lin.directions_above(a, frac * h, &[]);
            assert_eq!(with, without, "{frac}");
            // Near the maximum, a few arcs (far below it, too many: `None`).
            assert!(frac < 0.9 || with.is_some_and(|v| !v.is_empty()), "{frac}");
        }
    }

    /// The three-dimensional maximum of the support function bounds the exact maximum of
    /// the norm over the image of a box (every vertex, a different method) and of boxes plus
    /// balls (dense samples of the balls' spheres), and is within the tolerance of it.
    #[test]
    fn three_dimensional_maximum_contains_the_vertices_and_samples() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for case in 0..20 {
            let nb = 2 + case % 6;
            let boxes: Vec<(usize, [f64; 3], f64)> = (0..nb)
                .map(|k| (k, [rnd(), rnd(), rnd()], 1e-5 * (1.5 + rnd())))
                .collect();
            let lin = Linear {
                dim: 3,
                boxes: boxes.clone(),
                balls: Vec::new(),
            };
            let a = [Interval::ZERO; 3];
            let (h, u, _) = lin.max(a, 1e-6);
            // The exact maximum over the vertices (floats, compared with a relative margin).
            let mut exact = 0.0f64;
            for mask in 0..(1usize << nb) {
                let mut v = [0.0; 3];
                for (j, &(_, m, r)) in boxes.iter().enumerate() {
                    let s = if mask >> j & 1 == 1 { -r } else { r };
                    for i in 0..3 {
                        v[i] += s * m[i];
                    }
                }
                exact = exact.max(v.iter().map(|x| x * x).sum::<f64>().sqrt());
            }
            assert!(h >= exact * (1.0 - 1e-12), "case {case}: {h} < {exact}");
            assert!(h <= exact * (1.0 + 2e-6), "case {case}: {h} vs {exact}");
            let un = u.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!(un > 0.9 && un <= 1.0 + 1e-15, "{u:?}");
            assert!(
                (lin.vertex_max() - exact).abs() <= 1e-12 * exact,
                "case {case}"
            );
            // With an offset and a ball: samples of the set's image.
            let ball = vec![
                (nb, [rnd(), rnd(), rnd()]),
                (nb + 1, [rnd(), rnd(), rnd()]),
                (nb + 2, [rnd(), rnd(), rnd()]),
            ];
            let rb = 2e-5;
            let lin = Linear {
                dim: 3,
                boxes: boxes.clone(),
                balls: vec![(ball.clone(), rb)],
            };
            let off = [3e-6 * rnd(), 3e-6 * rnd(), 3e-6 * rnd()];
            let (h, _, _) = lin.max(off.map(Interval::point), 1e-6);
            let mut sampled = 0.0f64;
            for _ in 0..4000 {
                let mut v = off;
                for &(_, m, r) in &boxes {
                    let s = if rnd() > 0.0 { r } else { -r };
                    for i in 0..3 {
                        v[i] += s * m[i];
                    }
                }
                let z = [rnd(), rnd(), rnd()];
                let zn = z.iter().map(|x| x * x).sum::<f64>().sqrt();
                for (k, &(_, m)) in ball.iter().enumerate() {
                    for i in 0..3 {
                        v[i] += rb * z[k] / zn * m[i];
                    }
                }
                sampled = sampled.max(v.iter().map(|x| x * x).sum::<f64>().sqrt());
            }
            assert!(h >= sampled * (1.0 - 1e-12), "case {case}: {h} < {sampled}");
            assert!(h <= sampled * 1.05, "case {case}: {h} far above {sampled}");
        }
    }

    /// An interval offset (a piece's centre solution over a cell of poses) widens the bound by
    /// about its width, not by the unrefined grid's excess: the search stops within the width
    /// of `h`'s enclosures, and an arc that cannot be halved keeps its bound without ending
    /// the search (two dimensions, and the same in three).
    #[test]
    fn wide_offsets_widen_the_maximum_by_their_width() {
        let lin = Linear {
            dim: 2,
            boxes: vec![],
            balls: vec![(vec![(3, [0.5, -0.4, 0.0]), (4, [0.7, 0.2, 0.0])], 1e-5)],
        };
        for w in [0.0, 1e-9, 3e-8] {
            let a = [
                Interval::new(7.61e-5, 7.61e-5 + w).unwrap(),
                Interval::new(-1.308e-4 - w, -1.308e-4).unwrap(),
                Interval::ZERO,
            ];
            let (h, _, _) = lin.max(a, 5e-6);
            let (h0, _, _) = lin.max(
                [
                    Interval::point(7.61e-5),
                    Interval::point(-1.308e-4),
                    Interval::ZERO,
                ],
                5e-6,
            );
            assert!(
                h >= h0 && h <= h0 * (1.0 + 1e-5) + 3.0 * w,
                "{w:e}: {h:e} vs {h0:e}"
            );
            let lin3 = Linear {
                dim: 3,
                boxes: vec![(0, [0.2, 0.1, -0.3], 2e-5)],
                balls: vec![(vec![(3, [0.5, -0.4, 0.1]), (4, [0.7, 0.2, 0.3])], 1e-5)],
            };
            let a3 = [a[0], a[1], Interval::new(2e-5, 2e-5 + w).unwrap()];
            let (g, _, _) = lin3.max(a3, 5e-6);
            let (g0, _, _) = lin3.max(
                [a3[0].inf(), a3[1].sup(), a3[2].inf()].map(Interval::point),
                5e-6,
            );
            assert!(
                g >= g0 * (1.0 - 1e-12) && g <= g0 * (1.0 + 1e-5) + 4.0 * w,
                "{w:e}: {g:e} vs {g0:e}"
            );
        }
    }

    /// The balls' terms of `h`, bounded in floats with a priori error bounds, contain their
    /// interval evaluation (the former method), and are tight (relative 1e-13).
    #[test]
    fn float_ball_terms_contain_the_interval_evaluation() {
        let mut seed = 0x1234_5678_9abc_def1u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for case in 0..200 {
            let nb = 1 + case % 12;
            let balls: Vec<Ball> = (0..nb)
                .map(|b| {
                    let cols = (0..3)
                        .map(|j| (3 * b + j, [rnd(), rnd() * 1e-3, rnd() * 10.0]))
                        .collect();
                    (cols, 1e-5 * (1.1 + rnd()))
                })
                .collect();
            let lin = Linear {
                dim: 3,
                boxes: Vec::new(),
                balls: balls.clone(),
            };
            let u = [rnd(), rnd(), rnd()];
            let f = lin.h(u, [Interval::ZERO; 3]);
            let w = u.map(Interval::point);
            let mut iv = Interval::ZERO;
            for (cols, r) in &balls {
                let mut q = Interval::ZERO;
                for &(_, m) in cols {
                    let d = w[0] * Interval::point(m[0])
                        + w[1] * Interval::point(m[1])
                        + w[2] * Interval::point(m[2]);
                    q = q + d.sqr();
                }
                iv = iv + Interval::point(*r) * q.sqrt();
            }
            assert!(
                f.inf() <= iv.inf() && iv.sup() <= f.sup(),
                "case {case}: {f} does not contain {iv}"
            );
            assert!(
                f.wid() <= 1e-13 * iv.sup() + 1e-300,
                "case {case}: {f} vs {iv}"
            );
        }
    }
}
