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
    fmat_imat, fmat_ivec, identity_minus, inf_norm_upper, inverse, mat_vec, near_identity_ball,
    solve_near_identity, Mat,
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
    /// A request whose number of joints is not the robot's.
    #[error("robot {robot} has {dof} joints and pose coordinates, the request has {found}")]
    Dof {
        /// The robot's name.
        robot: String,
        /// Its number of joints.
        dof: usize,
        /// The request's.
        found: usize,
    },
    /// ε is not a positive finite number.
    #[error("eps for joint {joint} must be a positive finite number, got {value}")]
    Eps {
        /// Joint index (0-based).
        joint: usize,
        /// The offending value.
        value: f64,
    },
}

/// The most pieces of the adaptive branch proof.
const ADAPTIVE_PIECES: usize = 4096;

/// Why the branch proof failed (technical; see [`Problem::branch_detail`]).
#[derive(Clone, Debug)]
enum BranchFailure {
    /// Krawczyk failed on every piece grid tried: `(m, why)` per grid of `m^N` pieces.
    Branch(Vec<(usize, String)>),
    /// The branch is proved but a validity condition is not positive on a piece.
    Condition {
        name: String,
        index: usize,
        lower: f64,
        upper: f64,
        piece: usize,
        grid: usize,
    },
}

impl BranchFailure {
    fn detail(&self) -> String {
        match self {
            BranchFailure::Branch(tried) => {
                let v: Vec<String> = tried
                    .iter()
                    .map(|(m, why)| match m {
                        0 => why.clone(),
                        m => format!("grid {m}: {why}"),
                    })
                    .collect();
                format!(
                    "parametric Krawczyk test failed on every piece grid tried: {}",
                    v.join("; ")
                )
            }
            BranchFailure::Condition {
                name,
                index,
                lower,
                upper,
                piece,
                grid,
            } => format!(
                "validity condition {} ({name}) not proved positive: its enclosure over piece \
                 {piece} of the {grid}-grid is [{lower:.6e}, {upper:.6e}]",
                index + 1
            ),
        }
    }
}

/// `x` to 3 significant digits, plain (for messages).
fn sig3(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let digits = if x == 0.0 {
        0
    } else {
        (2 - x.abs().log10().floor() as i32).max(0) as usize
    };
    format!("{x:.digits$}")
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
    /// The float preconditioner `C` behind `e`.
    pub c: Mat<f64, N>,
}

/// One piece of the proved branch: a sub-box of the joint box, a pose enclosure in which the
/// constraints have exactly one solution for every `t` of the sub-box, and the data to
/// contract enclosures inside it.
#[derive(Clone, Debug)]
pub struct Piece<const N: usize> {
    /// The joint-offset sub-box.
    pub t: IBox<N>,
    /// The proved enclosure of the branch over `t`.
    pub x: IBox<N>,
    /// Float preconditioner used in the piece.
    pub c: Mat<f64, N>,
    /// `I − C·∂G/∂δ(x, t)`.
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
    /// Whether `c` and `jf` exist (false at a Type 2 singular nominal pose: both are zero).
    pub linearised: bool,
    /// The hull of the proved branch enclosure over `t_outer`, or why it could not be proved
    /// (one line in the designer's terms: what was found, what to try).
    pub root: Result<IBox<N>, String>,
    /// When the branch is not proved: the technical detail (which proof step failed on which
    /// piece grid, with its numbers).
    pub branch_detail: Option<String>,
    /// The pieces of the proof (one when the whole box is proved at once); they tile
    /// `t_outer`.
    pub pieces: Vec<Piece<N>>,
    /// Enclosures of the branch over point-like boxes (vertices), shared by all measures.
    point_cache: std::sync::Mutex<rustc_hash::FxHashMap<[(u64, u64); N], IBox<N>>>,
}

impl<'m, M: Model<N>, const N: usize> Problem<'m, M, N> {
    /// Prepares the problem and attempts the branch proof.
    pub fn new(model: &'m M, pose: &[Real; N], eps: &[Real; N]) -> Result<Self, SetupError> {
        for (joint, e) in eps.iter().enumerate() {
            if !(e.f > 0.0 && e.f.is_finite() && e.iv.inf() > 0.0 && e.iv.sup().is_finite()) {
                return Err(SetupError::Eps { joint, value: e.f });
            }
        }
        let nom_f = model.nominal::<f64>(pose)?;
        let nom_i = model.nominal::<Interval>(pose)?;
        let t_outer: IBox<N> =
            std::array::from_fn(|k| Interval::new(-eps[k].iv.sup(), eps[k].iv.sup()).unwrap());
        let eps_inner = std::array::from_fn(|k| eps[k].iv.inf());
        let zero = [0.0; N];
        let lin = linearise_f(model, &nom_f, &zero, &zero);
        let mut p = Problem {
            model,
            nom_f,
            nom_i,
            eps: *eps,
            t_outer,
            eps_inner,
            c: [[0.0; N]; N],
            jf: [[0.0; N]; N],
            linearised: false,
            root: Err(String::new()),
            branch_detail: None,
            pieces: Vec::new(),
            point_cache: std::sync::Mutex::new(rustc_hash::FxHashMap::default()),
        };
        let Some((c, jf)) = lin else {
            p.root = Err(
                "the nominal pose is a Type 2 (parallel) singularity: the constraint \
                          Jacobian with respect to the pose is singular"
                    .into(),
            );
            return Ok(p);
        };
        p.c = c;
        p.jf = jf;
        p.linearised = true;
        match p.prove_branch() {
            Ok(pieces) => {
                let mut hull = pieces[0].x;
                for pc in &pieces[1..] {
                    for i in 0..N {
                        hull[i] = hull[i].hull(pc.x[i]);
                    }
                }
                p.root = Ok(hull);
                p.pieces = pieces;
            }
            Err(fail) => {
                p.root = Err(p.designer_reason(&fail));
                p.branch_detail = Some(fail.detail());
            }
        }
        Ok(p)
    }

    /// The branch proof: the whole box at once, or else a uniform grid of `m^N` sub-boxes
    /// (`m = 2, 4, 8`), each proved by Krawczyk, glued along shared faces (the enclosure of
    /// one piece's solutions over a shared face lies in the neighbour's enclosure, so the two
    /// unique solutions coincide there) and anchored at the nominal pose (`δ = 0` lies in the
    /// enclosure of a piece containing `t = 0`). The glued solutions form one continuous map
    /// on the box through the nominal pose: the branch.
    fn prove_branch(&self) -> Result<Vec<Piece<N>>, BranchFailure> {
        let mut tried = Vec::new();
        for m in [1usize, 2, 4, 8, 16] {
            if (N > 3 && m > 4) || (N == 3 && m > 16) {
                break;
            }
            match self.prove_grid(m) {
                Ok(p) => return self.check_conditions(p, m),
                Err(w) => tried.push((m, w)),
            }
        }
        // Last resort: bisect only the pieces that fail (near a singularity the trouble is
        // often in a corner of the box, where a uniform grid would need too many pieces).
        match self.prove_adaptive() {
            Ok(p) => self.check_conditions(p, 0),
            Err(w) => {
                tried.push((0, w));
                Err(BranchFailure::Branch(tried))
            }
        }
    }

    /// The branch proof on an adaptive tiling: start from the whole box and bisect (in every
    /// coordinate) each piece whose Krawczyk test fails, down to `2⁻⁶` of the box per
    /// coordinate and at most [`ADAPTIVE_PIECES`] pieces. Pieces are then glued along every
    /// shared face portion (two pieces whose boxes meet in an `(N−1)`-dimensional face: the
    /// enclosure of one's solutions over that face lies in the other's enclosure, so the two
    /// unique solutions coincide there) and anchored at the nominal pose, as for the uniform
    /// grids.
    fn prove_adaptive(&self) -> Result<Vec<Piece<N>>, String> {
        let mut todo: Vec<(IBox<N>, u32)> = vec![(self.t_outer, 0)];
        let mut pieces = Vec::new();
        let mut last = String::new();
        while let Some((t, depth)) = todo.pop() {
            match self.prove_piece(&t, false) {
                Ok(pc) => pieces.push(pc),
                Err(why) => {
                    if depth >= 6 || pieces.len() + todo.len() + (1 << N) > ADAPTIVE_PIECES {
                        let w: Vec<String> = t.iter().map(|v| format!("{v}")).collect();
                        return Err(format!(
                            "adaptive: a piece of depth {depth} could not be proved ({why}) at \
                             t = ({})",
                            w.join(", ")
                        ));
                    }
                    last = why;
                    for mask in 0..1usize << N {
                        let c: IBox<N> = std::array::from_fn(|k| {
                            let m = t[k].mid();
                            let h = if mask >> k & 1 == 1 {
                                Interval::new(m, t[k].sup())
                            } else {
                                Interval::new(t[k].inf(), m)
                            };
                            h.unwrap_or(t[k])
                        });
                        todo.push((c, depth + 1));
                    }
                }
            }
        }
        let _ = last;
        let anchored = pieces
            .iter()
            .any(|pc| (0..N).all(|k| pc.t[k].contains(0.0) && pc.x[k].contains(0.0)));
        if !anchored {
            return Err("adaptive: the nominal pose is not in the enclosure of its piece".into());
        }
        for a in 0..pieces.len() {
            for b in 0..pieces.len() {
                let (pa, pb) = (&pieces[a], &pieces[b]);
                for k in 0..N {
                    if pa.t[k].sup() != pb.t[k].inf() {
                        continue;
                    }
                    let mut face = pa.t;
                    let mut meets = true;
                    for j in (0..N).filter(|&j| j != k) {
                        let (lo, hi) = (
                            pa.t[j].inf().max(pb.t[j].inf()),
                            pa.t[j].sup().min(pb.t[j].sup()),
                        );
                        match Interval::new(lo, hi) {
                            Some(v) if lo < hi => face[j] = v,
                            _ => meets = false,
                        }
                    }
                    if !meets {
                        continue;
                    }
                    face[k] = Interval::point(pa.t[k].sup());
                    // Either direction proves that the two unique solutions coincide there
                    // (the smaller piece's enclosure fits the larger one's more easily).
                    if !(self.glues(pb, pa, &face) || self.glues(pa, pb, &face)) {
                        return Err(format!(
                            "adaptive: two of the {} pieces could not be glued along joint {}",
                            pieces.len(),
                            k + 1
                        ));
                    }
                }
            }
        }
        Ok(pieces)
    }

    fn check_conditions(
        &self,
        pieces: Vec<Piece<N>>,
        m: usize,
    ) -> Result<Vec<Piece<N>>, BranchFailure> {
        for (j, pc) in pieces.iter().enumerate() {
            let conds = self.model.conditions(&self.nom_i, &pc.x, &pc.t);
            for (k, v) in conds.iter().enumerate() {
                if !v.certainly_positive() {
                    return Err(BranchFailure::Condition {
                        name: self.model.condition_name(k),
                        index: k,
                        lower: v.inf(),
                        upper: v.sup(),
                        piece: j,
                        grid: m,
                    });
                }
            }
        }
        Ok(pieces)
    }

    /// The errors the linearised branch reaches over the box, per measure, as text
    /// (`position about 1.2 mm, orientation about 3.4 deg`): `J·T` at the nominal pose with
    /// the float Jacobian (an estimate, for messages only).
    fn linearised_errors(&self) -> String {
        let x: IBox<N> = std::array::from_fn(|i| {
            let r: f64 = (0..N).map(|k| self.jf[i][k].abs() * self.eps[k].f).sum();
            Interval::point(0.0).inflate(r)
        });
        let v: Vec<String> = self
            .model
            .measures()
            .iter()
            .map(|m| {
                let s = m.merit(&x);
                let val = m.value_f64(s.sup());
                let shown = match m.unit() {
                    crate::measure::Unit::Length if val >= 1e-3 => {
                        format!("{} mm", sig3(val * 1e3))
                    }
                    crate::measure::Unit::Length => format!("{} µm", sig3(val * 1e6)),
                    crate::measure::Unit::Angle => format!("{} deg", sig3(val.to_degrees())),
                };
                format!("{} about {shown}", m.key())
            })
            .collect();
        v.join(", ")
    }

    /// The one-line reason of a failed branch proof, in the designer's terms.
    fn designer_reason(&self, f: &BranchFailure) -> String {
        let errors = self.linearised_errors();
        match f {
            BranchFailure::Branch(_) => format!(
                "the error box is too large for the assembly branch to be isolated \
                 (linearised, the errors reach {errors}): a Type 2 singularity or another \
                 assembly mode may be within reach; try a smaller eps"
            ),
            BranchFailure::Condition { name, .. } => format!(
                "the robot may leave its working mode or reach a singularity within the error \
                 box (linearised, the errors reach {errors}): could not prove that {name}; \
                 try a smaller eps"
            ),
        }
    }

    fn prove_grid(&self, m: usize) -> Result<Vec<Piece<N>>, String> {
        let cell = |idx: usize| -> String {
            let c: Vec<String> = (0..N)
                .map(|k| ((idx / m.pow(k as u32)) % m).to_string())
                .collect();
            format!("piece ({}) of {m}^{N}", c.join(","))
        };
        let count = m.pow(N as u32);
        let mut pieces = Vec::with_capacity(count);
        for idx in 0..count {
            let t: IBox<N> = std::array::from_fn(|k| {
                let j = (idx / m.pow(k as u32)) % m;
                grid_cell(self.t_outer[k], j, m)
            });
            pieces.push(
                self.prove_piece(&t, m == 1)
                    .map_err(|e| format!("{}: {e}", cell(idx)))?,
            );
        }
        if m > 1 {
            // Anchor: δ = 0 must lie in a piece containing t = 0.
            let anchored = pieces
                .iter()
                .any(|pc| (0..N).all(|k| pc.t[k].contains(0.0) && pc.x[k].contains(0.0)));
            if !anchored {
                return Err("the nominal pose is not in the enclosure of its piece".into());
            }
            // Glue along shared faces.
            for a in 0..count {
                for k in 0..N {
                    let ja = (a / m.pow(k as u32)) % m;
                    if ja + 1 == m {
                        continue;
                    }
                    let b = a + m.pow(k as u32);
                    let mut face = pieces[a].t;
                    face[k] = Interval::point(pieces[a].t[k].sup());
                    let (pa, pb) = (&pieces[a], &pieces[b]);
                    if !self.glues(pa, pb, &face) {
                        return Err(format!(
                            "{} and its neighbour along joint {} could not be glued",
                            cell(a),
                            k + 1
                        ));
                    }
                }
            }
        }
        Ok(pieces)
    }

    /// Whether the solutions of piece `pa` over `face` (a face shared with `pb`) lie in `pb`'s
    /// enclosure: by the contraction of [`Problem::enclose_in`], or else by the Krawczyk
    /// operator over the face with the centred residual (every solution in `pa.x` lies in
    /// `K(pa.x, face)`).
    fn glues(&self, pa: &Piece<N>, pb: &Piece<N>, face: &IBox<N>) -> bool {
        let fc: [f64; N] = face.map(|v| v.mid());
        let center = self.centre_f(&fc).unwrap_or(pa.x.map(|v| v.mid()));
        let inside = |x: &IBox<N>| (0..N).all(|i| x[i].subset(pb.x[i]));
        if self
            .enclose_in(pa, face, &center, &pa.x)
            .is_some_and(|x| inside(&x))
        {
            return true;
        }
        let center: [f64; N] =
            std::array::from_fn(|i| center[i].clamp(pa.x[i].inf(), pa.x[i].sup()));
        krawczyk_with(self, &pa.c, &pa.x, face, &center, Some(&fc)).is_some_and(|(k, _)| {
            let x: IBox<N> = std::array::from_fn(|i| k[i].intersect(pa.x[i]));
            x.iter().all(|v| !v.is_empty()) && inside(&x)
        })
    }

    /// Krawczyk with ε-inflation on one sub-box, centred at the float solution at its centre.
    fn prove_piece(&self, t: &IBox<N>, whole: bool) -> Result<Piece<N>, String> {
        let tc: [f64; N] = if whole { [0.0; N] } else { t.map(|v| v.mid()) };
        let (center, c, jl) = if whole {
            ([0.0; N], self.c, self.jf)
        } else {
            let d = self
                .solve_f(&tc)
                .ok_or("no float solution at the piece centre (Newton and continuation failed)")?;
            let (c, jl) = linearise_f(self.model, &self.nom_f, &d, &tc)
                .ok_or("singular pose Jacobian at the piece centre")?;
            (d, c, jl)
        };
        // The natural residual enclosure first (cheapest); where it is too wide (wrapping of
        // the residual over the joint box), the centred form.
        match self.krawczyk_loop(t, &tc, &center, &c, &jl, false) {
            Ok(pc) => Ok(pc),
            Err(plain) => self
                .krawczyk_loop(t, &tc, &center, &c, &jl, true)
                .map_err(|centred| format!("{plain}; with the centred residual: {centred}")),
        }
    }

    /// Krawczyk with ε-inflation from 1.5× the linearised image `|jl|·rad(t)` around `center`,
    /// with the preconditioner `c`; `centred`: the residual over the joint box in the
    /// mean-value form (see [`krawczyk_with`]).
    fn krawczyk_loop(
        &self,
        t: &IBox<N>,
        tc: &[f64; N],
        center: &[f64; N],
        c: &Mat<f64, N>,
        jl: &Mat<f64, N>,
        centred: bool,
    ) -> Result<Piece<N>, String> {
        let c = *c;
        let mut x: IBox<N> = std::array::from_fn(|i| {
            let r: f64 = (0..N).map(|k| jl[i][k].abs() * t[k].rad()).sum();
            let r = 1.5 * r + 1e-300;
            Interval::point(center[i]).inflate(r)
        });
        let scale0: f64 = x.iter().map(|v| v.wid()).fold(0.0, f64::max);
        // ‖I − C·∂G/∂δ‖∞ over the first pose box (1.5× the linearised image): the figure
        // that decides whether Krawczyk can contract at all (it needs < 1).
        let mut norm0 = f64::NAN;
        for iteration in 0..25 {
            let Some((k, e)) = krawczyk_with(self, &c, &x, t, center, centred.then_some(tc)) else {
                return Err(format!(
                    "the enclosure of the pose Jacobian is unbounded over a pose box of width \
                     {:.3e}",
                    x.iter().map(|v| v.wid()).fold(0.0, f64::max)
                ));
            };
            if iteration == 0 {
                norm0 = inf_norm_upper(&e);
            }
            if (0..N).all(|i| k[i].interior(x[i])) {
                // Proved: K(X) ⊂ int X encloses the branch; `e`, computed over `X ⊃ K(X)`,
                // also encloses `I − C·∂G/∂δ` over the smaller box.
                let xk = k;
                let e_norm = inf_norm_upper(&e);
                if !(e_norm < 1.0) {
                    return Err(format!(
                        "the preconditioned pose Jacobian is not near the identity: \
                         ||I - C*dG/dx||inf <= {e_norm:.3} is not < 1"
                    ));
                }
                return Ok(Piece {
                    t: *t,
                    x: xk,
                    c,
                    e,
                    e_norm,
                });
            }
            x = std::array::from_fn(|i| {
                let h = k[i].hull(x[i]);
                h.inflate(0.1 * h.wid() + 1e-300)
            });
            let scale: f64 = x.iter().map(|v| v.wid()).fold(0.0, f64::max);
            if !(scale <= 1e3 * scale0.max(1e-300)) || !scale.is_finite() {
                return Err(format!(
                    "the pose enclosure kept growing under epsilon-inflation ({:.0}x the \
                     linearised image); ||I - C*dG/dx||inf <= {norm0:.3} over the first box \
                     (Krawczyk needs < 1)",
                    scale / scale0.max(1e-300),
                ));
            }
        }
        Err(format!(
            "Krawczyk K(X) is not inside X after 25 epsilon-inflations; \
             ||I - C*dG/dx||inf <= {norm0:.3} over the first box (Krawczyk needs < 1)"
        ))
    }

    /// The index of the piece containing the box `t` (`None` if it straddles pieces).
    pub fn piece_of(&self, t: &IBox<N>) -> Option<usize> {
        self.pieces
            .iter()
            .position(|pc| (0..N).all(|k| t[k].subset(pc.t[k])))
    }

    /// [`Problem::enclose`] for a point-like box (a vertex of the input-error box), memoised:
    /// the enclosure of `δ` over a given box does not depend on the measure, so the measures
    /// share it. `None` as for `enclose`.
    pub fn enclose_point(&self, t: &IBox<N>, parent: &IBox<N>) -> Option<IBox<N>> {
        let key: [(u64, u64); N] = t.map(|v| (v.inf().to_bits(), v.sup().to_bits()));
        if let Ok(cache) = self.point_cache.lock() {
            if let Some(x) = cache.get(&key) {
                return Some(*x);
            }
        }
        let x = self.enclose_vertex(t, parent)?;
        if let Ok(mut cache) = self.point_cache.lock() {
            cache.insert(key, x);
        }
        Some(x)
    }

    /// [`Problem::enclose_point`] without the memo (for callers that keep their own).
    pub fn enclose_vertex(&self, t: &IBox<N>, parent: &IBox<N>) -> Option<IBox<N>> {
        let tc: [f64; N] = t.map(|v| v.mid());
        let center = self
            .centre_f(&tc)
            .unwrap_or_else(|| parent.map(|v| v.mid()));
        let pc = &self.pieces[self.piece_of(t)?];
        self.enclose_with(pc, t, &center, parent, false)
    }

    /// Encloses the branch `δ(t)` for every `t` in the box `t` (inside one piece), given any
    /// `parent ⊇ δ(t)` and a float estimate `center`. See [`Problem::enclose_in`].
    pub fn enclose(&self, t: &IBox<N>, center: &[f64; N], parent: &IBox<N>) -> Option<IBox<N>> {
        let pc = &self.pieces[self.piece_of(t)?];
        self.enclose_in(pc, t, center, parent)
    }

    /// Encloses the branch `δ(t)` for every `t` in the box `t ⊂ piece.t`, given any
    /// `parent ⊇ δ(t)` and a float estimate `center`.
    ///
    /// For the branch solution `δ*` and `δ̃ = center` (clamped into the piece enclosure), the
    /// mean-value theorem over the convex piece enclosure gives
    /// `δ* − δ̃ = −C·G(δ̃, t) + E'(δ* − δ̃)` with `E' ∈ piece.e`, hence
    /// `|δ* − δ̃|∞ ≤ ‖C·G(δ̃, t)‖∞ / (1 − ‖piece.e‖∞)` and
    /// `δ* ∈ δ̃ − C·G(δ̃, t) + piece.e·[−ρ, ρ]ⁿ`: one interval evaluation of the residual.
    pub fn enclose_in(
        &self,
        piece: &Piece<N>,
        t: &IBox<N>,
        center: &[f64; N],
        parent: &IBox<N>,
    ) -> Option<IBox<N>> {
        self.enclose_with(piece, t, center, parent, true)
    }

    /// [`Problem::enclose_in`], with or without the refinement step of the linear enclosure
    /// (not needed for point-like boxes, where the correction is at rounding level).
    fn enclose_with(
        &self,
        piece: &Piece<N>,
        t: &IBox<N>,
        center: &[f64; N],
        parent: &IBox<N>,
        refine: bool,
    ) -> Option<IBox<N>> {
        let c: [f64; N] = std::array::from_fn(|i| {
            let v = if center[i].is_finite() {
                center[i]
            } else {
                parent[i].mid()
            };
            v.clamp(piece.x[i].inf(), piece.x[i].sup())
        });
        let ci: IBox<N> = c.map(Interval::point);
        let g = self.model.residual(&self.nom_i, &ci, t);
        let cg = fmat_ivec(&piece.c, &g);
        let neg: IBox<N> = cg.map(|v| -v);
        let dx = if refine {
            solve_near_identity(&piece.e, piece.e_norm, &neg)?
        } else {
            near_identity_ball(&piece.e, piece.e_norm, &neg)?
        };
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
        let pc = self.pieces.iter().find(|pc| pc.t == *t && pc.x == *x);
        let c = self.piece_of(t).map_or(&self.c, |i| &self.pieces[i].c);
        let (e, e_norm) = match pc {
            Some(pc) => (pc.e, pc.e_norm),
            None => {
                let e = identity_minus(c, &self.jac_delta(x, t));
                let n = inf_norm_upper(&e);
                (e, n)
            }
        };
        if !(e_norm < 1.0) {
            return None;
        }
        let b = fmat_imat(c, &self.jac_t(x, t));
        let mut j = [[Interval::ZERO; N]; N];
        for k in 0..N {
            let col: IBox<N> = std::array::from_fn(|i| -b[i][k]);
            let s = solve_near_identity(&e, e_norm, &col)?;
            for i in 0..N {
                j[i][k] = s[i];
            }
        }
        Some(JacobianEnclosure {
            j,
            e,
            e_norm,
            c: *c,
        })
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
        let mut u = [0.0; N];
        u[k] = 1.0;
        self.delta_second_along(x, t, jac, &u)
    }

    /// Enclosure of `½·d²δ/dh²` along the line `t(h) = t + h·u` over `x × t` (see
    /// [`Problem::delta_second_derivative`]). With `u = e_k + e_j` it gives the mixed
    /// derivative `∂²δ/∂t_k∂t_j = w(e_k + e_j) − w(e_k) − w(e_j)`.
    pub fn delta_second_along(
        &self,
        x: &IBox<N>,
        t: &IBox<N>,
        jac: &JacobianEnclosure<N>,
        u: &[f64; N],
    ) -> Option<IBox<N>> {
        use crate::ad::Jet2;
        let d: [Jet2<Interval>; N] = std::array::from_fn(|i| {
            let mut d1 = Interval::ZERO;
            for (k, uk) in u.iter().enumerate() {
                if *uk != 0.0 {
                    d1 = d1 + Interval::point(*uk) * jac.j[i][k];
                }
            }
            Jet2::new(x[i], d1, Interval::ZERO)
        });
        let tt: [Jet2<Interval>; N] =
            std::array::from_fn(|j| Jet2::new(t[j], Interval::point(u[j]), Interval::ZERO));
        let r = self.model.residual(&self.nom_i, &d, &tt);
        let q: IBox<N> = std::array::from_fn(|i| -r[i].d2);
        solve_near_identity(&jac.e, jac.e_norm, &fmat_ivec(&jac.c, &q))
    }

    /// A float centre for an enclosure of `δ(t)`: chord iterations until the step is below
    /// `1e-12` of the solution (an estimate). The enclosure `δ̃ − C·G(δ̃, t) + E·[−ρ, ρ]`
    /// (see [`Problem::enclose_in`]) corrects the centre's error to first order: its width is
    /// about `‖E‖` times that error, far below the widths the solver needs.
    pub fn centre_f(&self, t: &[f64; N]) -> Option<[f64; N]> {
        chord_f(
            self.model,
            &self.nom_f,
            &self.c,
            mat_vec(&self.jf, t),
            t,
            1e-12,
        )
        .or_else(|| self.solve_f(t))
    }

    /// Float solution `δ(t)` by chord iterations from the linear prediction (an estimate).
    pub fn solve_f(&self, t: &[f64; N]) -> Option<[f64; N]> {
        chord_f(
            self.model,
            &self.nom_f,
            &self.c,
            mat_vec(&self.jf, t),
            t,
            1e-15,
        )
        .or_else(|| newton_f(self.model, &self.nom_f, t, mat_vec(&self.jf, t)))
        .or_else(|| {
            // Near singularities the linear prediction is poor: continue from the nominal
            // pose along the segment 0 → t.
            let mut d = [0.0; N];
            let steps = 16;
            for i in 1..=steps {
                let ti: [f64; N] = std::array::from_fn(|k| t[k] * i as f64 / steps as f64);
                d = newton_f(self.model, &self.nom_f, &ti, d)?;
            }
            Some(d)
        })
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

/// The `j`-th of `m` equal cells of an interval (outward: cells overlap by rounding only).
fn grid_cell(t: Interval, j: usize, m: usize) -> Interval {
    if m == 1 {
        return t;
    }
    let (lo, hi) = (t.inf(), t.sup());
    let at = |k: usize| {
        if k == 0 {
            lo
        } else if k == m {
            hi
        } else {
            lo + (hi - lo) * (k as f64) / (m as f64)
        }
    };
    Interval::new(at(j), at(j + 1)).unwrap_or(t)
}

/// `K(X, T) = δ̃ − C·G(δ̃, T) + (I − C·∂G/∂δ(X, T))·(X − δ̃)`, with the matrix
/// `I − C·∂G/∂δ(X, T)`; `None` if not finite. With `centred = Some(tc)` (`tc ∈ T`), `C·G(δ̃, T)`
/// is also enclosed in the mean-value form `C·G(δ̃, tc) + (C·∂G/∂t(δ̃, T))·(T − tc)` and the
/// two enclosures are intersected (tighter where the natural form wraps).
fn krawczyk_with<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    c: &Mat<f64, N>,
    x: &IBox<N>,
    t: &IBox<N>,
    center: &[f64; N],
    centred: Option<&[f64; N]>,
) -> Option<(IBox<N>, Mat<Interval, N>)> {
    let ci: IBox<N> = center.map(Interval::point);
    let g = p.model.residual(&p.nom_i, &ci, t);
    let a = p.jac_delta(x, t);
    let e = identity_minus(c, &a);
    let dx: IBox<N> = std::array::from_fn(|i| x[i] - ci[i]);
    let mut cg = fmat_ivec(c, &g);
    if let Some(tc) = centred {
        // Mean-value form in t (tc ∈ t): C·G(c̃, t) ∈ C·G(c̃, tc) + (C·∂G/∂t(c̃, T))·(T − tc),
        // intersected with the natural form (both enclose it).
        let tci: IBox<N> = tc.map(Interval::point);
        let g0 = fmat_ivec(c, &p.model.residual(&p.nom_i, &ci, &tci));
        let b = fmat_imat(c, &p.jac_t(&ci, t));
        let dt: IBox<N> = std::array::from_fn(|k| t[k] - tci[k]);
        let lin = mat_vec(&b, &dt);
        cg = std::array::from_fn(|i| (g0[i] + lin[i]).intersect(cg[i]));
    }
    let ed = mat_vec(&e, &dx);
    let k: IBox<N> = std::array::from_fn(|i| ci[i] - cg[i] + ed[i]);
    k.iter().all(|v| v.is_bounded_nonempty()).then_some((k, e))
}

/// Float linearisation of the branch at `(d, t)`: the preconditioner `C = (∂G/∂δ)⁻¹` and the
/// Jacobian `dδ/dt = −C·∂G/∂t` (estimates); `None` where `∂G/∂δ` is singular.
pub fn linearise_f<M: Model<N>, const N: usize>(
    model: &M,
    nom: &M::Nominal<f64>,
    d: &[f64; N],
    t: &[f64; N],
) -> Option<(Mat<f64, N>, Mat<f64, N>)> {
    let gt = jac_f(model, nom, d, t, false);
    let c = inverse(&jac_f(model, nom, d, t, true))?;
    let j = std::array::from_fn(|i| {
        std::array::from_fn(|k| -(0..N).map(|l| c[i][l] * gt[l][k]).sum::<f64>())
    });
    Some((c, j))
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
/// converges fast when `C` is the inverse Jacobian near the solution). Stops when the step is
/// below `rel_step` times the solution or no longer decreases; `None` if it diverges.
pub fn chord_f<M: Model<N>, const N: usize>(
    model: &M,
    nom: &M::Nominal<f64>,
    c: &Mat<f64, N>,
    start: [f64; N],
    t: &[f64; N],
    rel_step: f64,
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
        if sn <= rel_step * dn || sn == 0.0 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rpr3::Rpr3;

    /// The adaptive branch proof (the last resort after the uniform grids): its pieces tile
    /// the box, and at sample points of the box the float solution continued from the nominal
    /// pose (an independent estimate) lies in the enclosure of a piece containing the point.
    #[test]
    fn adaptive_pieces_tile_the_box_and_enclose_the_branch() {
        let model = Rpr3::default();
        let d = |s: &str| Real::decimal(s).unwrap();
        // Near the Type 2 circle: the whole box fails, finer pieces succeed.
        let pose = [d("0.2"), d("0.1"), d("0")];
        let eps = [d("0.008"); 3];
        let p = Problem::new(&model, &pose, &eps).unwrap();
        assert!(
            p.prove_piece(&p.t_outer, true).is_err(),
            "the whole box at once fails"
        );
        let pieces = p.prove_adaptive().unwrap_or_else(|e| panic!("{e}"));
        assert!(pieces.len() > 8, "{} pieces", pieces.len());
        let vol = |t: &IBox<3>| t.iter().map(|v| v.wid()).product::<f64>();
        let total: f64 = pieces.iter().map(|pc| vol(&pc.t)).sum();
        assert!(
            (total / vol(&p.t_outer) - 1.0).abs() < 1e-12,
            "tiling volume {total}"
        );
        for (a, pa) in pieces.iter().enumerate() {
            for pb in &pieces[a + 1..] {
                let overlap: f64 = (0..3)
                    .map(|k| {
                        (pa.t[k].sup().min(pb.t[k].sup()) - pa.t[k].inf().max(pb.t[k].inf()))
                            .max(0.0)
                    })
                    .product();
                assert!(overlap == 0.0, "pieces overlap");
            }
        }
        let mut s = 0x1234_5678_u64;
        let mut unit = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let t: [f64; 3] = std::array::from_fn(|_| 0.008 * (2.0 * unit() - 1.0));
            let Some(x) = p.solve_f(&t) else { continue };
            let ok = pieces.iter().any(|pc| {
                (0..3).all(|k| pc.t[k].contains(t[k]))
                    && (0..3).all(|i| pc.x[i].inflate(1e-12).contains(x[i]))
            });
            assert!(
                ok,
                "the float solution at {t:?} is in no piece containing it"
            );
        }
    }
}
