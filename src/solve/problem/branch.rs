//! The branch proof.
//!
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

use crate::arith::interval::Interval;
use crate::arith::linalg::{fmat_imat, fmat_ivec, identity_minus, inf_norm_upper, mat_vec, Mat};
use crate::model::Model;

use super::reasons::BranchFailure;
use super::{linearise_f, IBox, Problem};

/// The most pieces of the adaptive branch proof.
const ADAPTIVE_PIECES: usize = 4096;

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

impl<'m, M: Model<N>, const N: usize> Problem<'m, M, N> {
    /// The branch proof: the whole box at once, or else a uniform grid of `m^N` sub-boxes
    /// (`m = 2, 4, 8`), each proved by Krawczyk, glued along shared faces (the enclosure of
    /// one piece's solutions over a shared face lies in the neighbour's enclosure, so the two
    /// unique solutions coincide there) and anchored at the nominal pose (`δ = 0` lies in the
    /// enclosure of a piece containing `t = 0`). The glued solutions form one continuous map
    /// on the box through the nominal pose: the branch.
    pub(super) fn prove_branch(&self) -> Result<Vec<Piece<N>>, BranchFailure> {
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
                        let c = super::half_box(&t, mask);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::scalar::Real;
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
