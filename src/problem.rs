//! A prepared accuracy problem at one nominal pose: nominal data, the input-error box, the
//! preconditioner, and the *proved* enclosure of the solution branch.
//!
//! # The branch proof
//! Write the constraints as `G(δ, t) = 0` with `t = q − q0 ∈ T = [−ε, ε]ⁿ` and `δ` the pose
//! increment; `δ = 0` solves them at `t = 0` exactly (`q0` is the exact inverse kinematics,
//! enclosed in intervals). With a float preconditioner `C ≈ (∂G/∂δ(0, 0))⁻¹`, the
//! parametric Krawczyk operator
//!
//! `K(X) = −C·G(0, T) + (I − C·∂G/∂δ(X, T))·X`
//!
//! is evaluated in interval arithmetic. If `K(X) ⊂ int X`, then for every `t ∈ T` the
//! constraints have exactly one solution in `X` (and every matrix in `∂G/∂δ(X, T)` is
//! regular), so the solutions form a continuous map `T → X` through `δ(0) = 0`: the branch
//! connected to the nominal pose, which is then enclosed by `K(X)`. `X` is found by
//! ε-inflation from the linearised image `J·T`; no pose box is chosen by hand. The
//! validity conditions of the model (working mode, Type 1, strokes) are then proved
//! positive over `X × T`.
//!
//! Afterwards, for any sub-box `T' ⊂ T` and any `X' ⊇ δ(T')`, `K(X', T') ∩ X'` still
//! contains `δ(T')` (mean-value theorem), so enclosures of sub-boxes and points are
//! contracted from the root without further existence proofs.

use crate::ad::Dual;
use crate::interval::Interval;
use crate::linalg::{
    fmat_imat, fmat_ivec, identity_minus, inf_norm_upper, inverse, mat_vec, solve_near_identity,
    Mat,
};
use crate::measure::Measure;
use crate::model::{Model, PoseError};
use crate::scalar::Real;

/// A box of interval coordinates.
pub type IBox<const N: usize> = [Interval; N];

/// Why a problem cannot be set up at all (invalid input).
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum SetupError {
    /// The nominal pose is unusable.
    #[error("{0}")]
    Pose(#[from] PoseError),
    /// ε is not a positive finite number.
    #[error("eps for joint {joint} must be a positive finite number, got {value}")]
    Eps {
        /// Joint index (0-based).
        joint: usize,
        /// The offending value.
        value: f64,
    },
}

/// Enclosures of the Jacobian `dδ/dt` over a box, with the data to reuse it.
#[derive(Clone, Copy, Debug)]
pub struct JacobianEnclosure<const N: usize> {
    /// `dδ/dt` enclosure, `j[i][k] = ∂δ_i/∂t_k`.
    pub j: Mat<Interval, N>,
    /// `I − C·∂G/∂δ` over the box.
    pub e: Mat<Interval, N>,
    /// Upper bound of `‖e‖∞` (< 1).
    pub e_norm: f64,
}

/// A prepared problem: everything that depends on the pose and ε but not on the measure.
pub struct Problem<'m, M: Model<N>, const N: usize> {
    /// The robot.
    pub model: &'m M,
    /// Nominal data, float estimates.
    pub nom_f: M::Nominal<f64>,
    /// Nominal data, enclosures.
    pub nom_i: M::Nominal<Interval>,
    /// ε per joint, exactly as given.
    pub eps: [Real; N],
    /// Outer box `[−ε_sup, ε_sup]` (contains the exact box).
    pub t_outer: IBox<N>,
    /// Lower ends of the ε enclosures: points with `|t_k| ≤ eps_inner[k]` are in the exact box.
    pub eps_inner: [f64; N],
    /// Preconditioner `C ≈ (∂G/∂δ(0,0))⁻¹` (float).
    pub c: Mat<f64, N>,
    /// Float Jacobian `dδ/dt` at the nominal pose (predictions only).
    pub jf: Mat<f64, N>,
    /// The proved enclosure of the branch over `t_outer`, or why it could not be proved.
    pub root: Result<IBox<N>, String>,
    /// `I − C·∂G/∂δ(root, t_outer)`: valid for every sub-box and point.
    e_root: Mat<Interval, N>,
    /// Upper bound of `‖e_root‖∞` (< 1 once the root is proved).
    e_root_norm: f64,
}

impl<'m, M: Model<N>, const N: usize> Problem<'m, M, N> {
    /// Prepares the problem and attempts the branch proof.
    pub fn new(model: &'m M, pose: &[Real; N], eps: &[Real; N]) -> Result<Self, SetupError> {
        for (joint, e) in eps.iter().enumerate() {
            if !(e.f > 0.0 && e.f.is_finite() && e.iv.inf() > 0.0 && e.iv.sup().is_finite()) {
                return Err(SetupError::Eps {
                    joint,
                    value: e.f,
                });
            }
        }
        let nom_f = model.nominal::<f64>(pose)?;
        let nom_i = model.nominal::<Interval>(pose)?;
        let t_outer: IBox<N> =
            std::array::from_fn(|k| Interval::new(-eps[k].iv.sup(), eps[k].iv.sup()).unwrap());
        let eps_inner = std::array::from_fn(|k| eps[k].iv.inf());
        let zero = [0.0; N];
        let gd = jac_f(model, &nom_f, &zero, &zero, true);
        let gt = jac_f(model, &nom_f, &zero, &zero, false);
        let mut p = Problem {
            model,
            nom_f,
            nom_i,
            eps: *eps,
            t_outer,
            eps_inner,
            c: [[0.0; N]; N],
            jf: [[0.0; N]; N],
            root: Err(String::new()),
            e_root: [[Interval::ENTIRE; N]; N],
            e_root_norm: f64::INFINITY,
        };
        let Some(c) = inverse(&gd) else {
            p.root = Err("the nominal pose is a Type 2 (parallel) singularity: the constraint \
                          Jacobian with respect to the pose is singular"
                .into());
            return Ok(p);
        };
        p.c = c;
        p.jf = std::array::from_fn(|i| {
            std::array::from_fn(|k| -(0..N).map(|j| c[i][j] * gt[j][k]).sum::<f64>())
        });
        p.root = p.prove_root();
        if let Ok(root) = &p.root {
            let e = identity_minus(&p.c, &p.jac_delta(root, &p.t_outer));
            let n = inf_norm_upper(&e);
            if n < 1.0 {
                p.e_root = e;
                p.e_root_norm = n;
            } else {
                p.root = Err("could not bound the pose Jacobian over the branch enclosure: \
                              a Type 2 singularity may be within reach"
                    .into());
            }
        }
        Ok(p)
    }

    /// Whether the branch was proved.
    pub fn is_proved(&self) -> bool {
        self.root.is_ok()
    }

    fn prove_root(&self) -> Result<IBox<N>, String> {
        let fail = |why: &str| {
            Err(format!(
                "could not prove a unique solution branch over the input-error box ({why}): \
                 a Type 2 singularity or another assembly mode may be within reach"
            ))
        };
        // Linearised image of the box, inflated.
        let mut x: IBox<N> = std::array::from_fn(|i| {
            let r: f64 = (0..N).map(|k| self.jf[i][k].abs() * self.t_outer[k].sup()).sum();
            let r = 1.5 * r + 1e-300;
            Interval::new(-r, r).unwrap_or(Interval::ENTIRE)
        });
        let scale0: f64 = x.iter().map(|v| v.mag()).fold(0.0, f64::max);
        let zero = [0.0; N];
        let mut proved = None;
        for _ in 0..25 {
            let Some(k) = self.krawczyk(&x, &self.t_outer, &zero) else {
                return fail("the Jacobian enclosure is unbounded");
            };
            if (0..N).all(|i| k[i].interior(x[i])) {
                proved = Some(k);
                break;
            }
            x = std::array::from_fn(|i| {
                let h = k[i].hull(x[i]);
                h.inflate(0.1 * h.wid() + 1e-300)
            });
            let scale: f64 = x.iter().map(|v| v.mag()).fold(0.0, f64::max);
            if !(scale <= 1e3 * scale0.max(1e-300)) || !scale.is_finite() {
                return fail("the pose enclosure kept growing");
            }
        }
        let Some(mut root) = proved else {
            return fail("Krawczyk test did not succeed");
        };
        if let Some(c) = self.contract(&root, &self.t_outer, &zero) {
            root = c;
        }
        let conds = self.model.conditions(&self.nom_i, &root, &self.t_outer);
        for (k, v) in conds.iter().enumerate() {
            if !(v.inf() > 0.0) {
                return Err(format!(
                    "could not prove that {} over the input-error box",
                    self.model.condition_name(k)
                ));
            }
        }
        Ok(root)
    }

    /// `K(X, T) = δ̃ − C·G(δ̃, T) + (I − C·∂G/∂δ(X, T))·(X − δ̃)`; `None` if not finite.
    pub fn krawczyk(&self, x: &IBox<N>, t: &IBox<N>, center: &[f64; N]) -> Option<IBox<N>> {
        let ci: IBox<N> = center.map(Interval::point);
        let g = self.model.residual(&self.nom_i, &ci, t);
        let a = self.jac_delta(x, t);
        let e = identity_minus(&self.c, &a);
        let dx: IBox<N> = std::array::from_fn(|i| x[i] - ci[i]);
        let cg = fmat_ivec(&self.c, &g);
        let ed = mat_vec(&e, &dx);
        let k: IBox<N> = std::array::from_fn(|i| ci[i] - cg[i] + ed[i]);
        if k.iter().all(|v| v.is_bounded_nonempty()) {
            Some(k)
        } else {
            None
        }
    }

    /// Contracts an enclosure `x ⊇ δ(t)` with Krawczyk steps centred at `center`
    /// (clamped into `x`). `None` only if the result would be empty, which would mean
    /// `x` did not contain the branch (an internal error).
    pub fn contract(&self, x: &IBox<N>, t: &IBox<N>, center: &[f64; N]) -> Option<IBox<N>> {
        let mut x = *x;
        let mut c: [f64; N] = std::array::from_fn(|i| center[i].clamp(x[i].inf(), x[i].sup()));
        for _ in 0..5 {
            let w0: f64 = x.iter().map(|v| v.wid()).sum();
            let Some(k) = self.krawczyk(&x, t, &c) else {
                return Some(x);
            };
            let nx: IBox<N> = std::array::from_fn(|i| k[i].intersect(x[i]));
            if nx.iter().any(|v| v.is_empty()) {
                return None;
            }
            x = nx;
            let w1: f64 = x.iter().map(|v| v.wid()).sum();
            if !(w1 < 0.5 * w0) {
                break;
            }
            c = std::array::from_fn(|i| c[i].clamp(x[i].inf(), x[i].sup()));
        }
        Some(x)
    }

    /// Encloses the branch `δ(t)` for every `t` in the box `t ⊂ t_outer`, given any
    /// `parent ⊇ δ(t)` inside the root enclosure and a float estimate `center`.
    ///
    /// For the branch solution `δ*` and `δ̃ = center` (clamped into the root), the mean-value
    /// theorem over the convex root enclosure gives
    /// `δ* − δ̃ = −C·G(δ̃, t) + E'(δ* − δ̃)` with `E' ∈ e_root`, hence
    /// `|δ* − δ̃|∞ ≤ ‖C·G(δ̃, t)‖∞ / (1 − ‖e_root‖∞)` and
    /// `δ* ∈ δ̃ − C·G(δ̃, t) + e_root·[−ρ, ρ]ⁿ`: one interval evaluation of the residual.
    pub fn enclose(&self, t: &IBox<N>, center: &[f64; N], parent: &IBox<N>) -> Option<IBox<N>> {
        let root = self.root.as_ref().ok()?;
        let c: [f64; N] = std::array::from_fn(|i| {
            let v = if center[i].is_finite() { center[i] } else { parent[i].mid() };
            v.clamp(root[i].inf(), root[i].sup())
        });
        let ci: IBox<N> = c.map(Interval::point);
        let g = self.model.residual(&self.nom_i, &ci, t);
        let cg = fmat_ivec(&self.c, &g);
        let neg: IBox<N> = cg.map(|v| -v);
        let dx = solve_near_identity(&self.e_root, self.e_root_norm, &neg)?;
        let x: IBox<N> = std::array::from_fn(|i| (ci[i] + dx[i]).intersect(parent[i]));
        if x.iter().all(|v| v.is_bounded_nonempty()) {
            Some(x)
        } else {
            None
        }
    }

    /// Interval enclosure of `∂G/∂δ` over `x × t`.
    pub fn jac_delta(&self, x: &IBox<N>, t: &IBox<N>) -> Mat<Interval, N> {
        let d: [Dual<Interval, N>; N] = std::array::from_fn(|i| Dual::var(x[i], i));
        let tt: [Dual<Interval, N>; N] = t.map(Dual::constant);
        let r = self.model.residual(&self.nom_i, &d, &tt);
        std::array::from_fn(|i| r[i].d)
    }

    /// Interval enclosure of `∂G/∂t` over `x × t`.
    pub fn jac_t(&self, x: &IBox<N>, t: &IBox<N>) -> Mat<Interval, N> {
        let d: [Dual<Interval, N>; N] = x.map(Dual::constant);
        let tt: [Dual<Interval, N>; N] = std::array::from_fn(|k| Dual::var(t[k], k));
        let r = self.model.residual(&self.nom_i, &d, &tt);
        std::array::from_fn(|i| r[i].d)
    }

    /// Enclosure of `dδ/dt = −(∂G/∂δ)⁻¹ ∂G/∂t` over `x × t`, valid where `x ⊇ δ(t)`.
    pub fn jacobian(&self, x: &IBox<N>, t: &IBox<N>) -> Option<JacobianEnclosure<N>> {
        let is_root = self.root.as_ref().is_ok_and(|r| r == x) && *t == self.t_outer;
        let (e, e_norm) = if is_root {
            (self.e_root, self.e_root_norm)
        } else {
            let e = identity_minus(&self.c, &self.jac_delta(x, t));
            let n = inf_norm_upper(&e);
            (e, n)
        };
        if !(e_norm < 1.0) {
            return None;
        }
        let b = fmat_imat(&self.c, &self.jac_t(x, t));
        let mut j = [[Interval::ZERO; N]; N];
        for k in 0..N {
            let col: IBox<N> = std::array::from_fn(|i| -b[i][k]);
            let s = solve_near_identity(&e, e_norm, &col)?;
            for i in 0..N {
                j[i][k] = s[i];
            }
        }
        Some(JacobianEnclosure { j, e, e_norm })
    }

    /// Enclosure of the gradient `∂s/∂t` of a measure's merit over `x × t`.
    pub fn merit_gradient(&self, m: &Measure, x: &IBox<N>, jac: &JacobianEnclosure<N>) -> IBox<N> {
        let d: [Dual<Interval, N>; N] = std::array::from_fn(|i| Dual::var(x[i], i));
        let ds = m.merit(&d).d;
        std::array::from_fn(|k| {
            let mut acc = ds[0] * jac.j[0][k];
            for i in 1..N {
                acc = acc + ds[i] * jac.j[i][k];
            }
            acc
        })
    }

    /// Enclosure of `∂²s/∂t_k²` over `x × t` (implicit second derivative by Taylor jets).
    pub fn merit_second_derivative(
        &self,
        m: &Measure,
        x: &IBox<N>,
        t: &IBox<N>,
        jac: &JacobianEnclosure<N>,
        k: usize,
    ) -> Option<Interval> {
        let w = self.delta_second_derivative(x, t, jac, k)?;
        merit_second_along(m, x, jac, k, &w)
    }

    /// Enclosure of `½·∂²δ/∂t_k²` over `x × t`: along `t(h) = t + h·e_k` the branch is
    /// `δ(h) = δ + δ_k h + w h² + …`, and the `h²` coefficient of `G(δ(h), t(h))` vanishes:
    /// `∂G/∂δ · w = −q` where `q` is that coefficient computed with `w = 0` (Taylor jets).
    pub fn delta_second_derivative(
        &self,
        x: &IBox<N>,
        t: &IBox<N>,
        jac: &JacobianEnclosure<N>,
        k: usize,
    ) -> Option<IBox<N>> {
        use crate::ad::Jet2;
        let d: [Jet2<Interval>; N] =
            std::array::from_fn(|i| Jet2::new(x[i], jac.j[i][k], Interval::ZERO));
        let tt: [Jet2<Interval>; N] = std::array::from_fn(|j| {
            Jet2::new(t[j], Interval::point(if j == k { 1.0 } else { 0.0 }), Interval::ZERO)
        });
        let r = self.model.residual(&self.nom_i, &d, &tt);
        let q: IBox<N> = std::array::from_fn(|i| -r[i].d2);
        solve_near_identity(&jac.e, jac.e_norm, &fmat_ivec(&self.c, &q))
    }

    /// Float solution `δ(t)` by chord iterations from the linear prediction (an estimate).
    pub fn solve_f(&self, t: &[f64; N]) -> Option<[f64; N]> {
        chord_f(self.model, &self.nom_f, &self.c, mat_vec(&self.jf, t), t)
            .or_else(|| newton_f(self.model, &self.nom_f, t, mat_vec(&self.jf, t)))
    }

    /// Nominal joint values (estimates).
    pub fn q0(&self) -> [f64; N] {
        self.model.nominal_joints(&self.nom_f)
    }
}

/// Enclosure of `∂²s/∂t_k²` from the enclosures of `δ`, `∂δ/∂t_k` (column `k` of `jac`)
/// and `½·∂²δ/∂t_k²` (`w`), by a Taylor jet of the merit.
pub fn merit_second_along<const N: usize>(
    m: &Measure,
    x: &IBox<N>,
    jac: &JacobianEnclosure<N>,
    k: usize,
    w: &IBox<N>,
) -> Option<Interval> {
    use crate::ad::Jet2;
    let dj: [Jet2<Interval>; N] = std::array::from_fn(|i| Jet2::new(x[i], jac.j[i][k], w[i]));
    let v = Interval::point(2.0) * m.merit(&dj).d2;
    v.is_bounded_nonempty().then_some(v)
}

/// Float Jacobian of the residual with respect to `δ` (`wrt_delta`) or `t`.
pub fn jac_f<M: Model<N>, const N: usize>(
    model: &M,
    nom: &M::Nominal<f64>,
    d: &[f64; N],
    t: &[f64; N],
    wrt_delta: bool,
) -> Mat<f64, N> {
    let (dd, tt): ([Dual<f64, N>; N], [Dual<f64, N>; N]) = if wrt_delta {
        (
            std::array::from_fn(|i| Dual::var(d[i], i)),
            t.map(Dual::constant),
        )
    } else {
        (
            d.map(Dual::constant),
            std::array::from_fn(|i| Dual::var(t[i], i)),
        )
    };
    let r = model.residual(nom, &dd, &tt);
    std::array::from_fn(|i| r[i].d)
}

/// Float chord iterations `δ ← δ − C·G(δ, t)` with a fixed preconditioner `C` (an estimate;
/// converges fast when `C` is the inverse Jacobian near the solution). Stops when the step no
/// longer decreases; `None` if it diverges.
pub fn chord_f<M: Model<N>, const N: usize>(
    model: &M,
    nom: &M::Nominal<f64>,
    c: &Mat<f64, N>,
    start: [f64; N],
    t: &[f64; N],
) -> Option<[f64; N]> {
    let mut d = start;
    let mut last = f64::INFINITY;
    for _ in 0..30 {
        let g = model.residual(nom, &d, t);
        let step = mat_vec(c, &g);
        let mut sn = 0.0f64;
        let mut dn = 0.0f64;
        for i in 0..N {
            sn = sn.max(step[i].abs());
            dn = dn.max(d[i].abs());
        }
        if !sn.is_finite() || sn > 0.9 * last {
            // Not contracting any more: converged to rounding level if the step is tiny.
            return (sn <= 1e-12 * dn.max(1e-300) || sn == 0.0).then_some(d);
        }
        for i in 0..N {
            d[i] -= step[i];
        }
        if sn <= 1e-16 * dn || sn == 0.0 {
            return Some(d);
        }
        last = sn;
    }
    None
}

/// Float Newton–Raphson for `G(δ, t) = 0` from `start` (an estimate; `None` if it fails).
pub fn newton_f<M: Model<N>, const N: usize>(
    model: &M,
    nom: &M::Nominal<f64>,
    t: &[f64; N],
    start: [f64; N],
) -> Option<[f64; N]> {
    let mut d = start;
    for _ in 0..50 {
        let a = jac_f(model, nom, &d, t, true);
        let inv = inverse(&a)?;
        let g = model.residual(nom, &d, t);
        let step = mat_vec(&inv, &g);
        let mut sn = 0.0f64;
        let mut dn = 0.0f64;
        for i in 0..N {
            d[i] -= step[i];
            sn = sn.max(step[i].abs());
            dn = dn.max(d[i].abs());
        }
        if !sn.is_finite() {
            return None;
        }
        if sn <= 1e-16 * dn || sn == 0.0 {
            return Some(d);
        }
    }
    let g = model.residual(nom, &d, t);
    if g.iter().all(|v| v.abs() < 1e-13) {
        Some(d)
    } else {
        None
    }
}
