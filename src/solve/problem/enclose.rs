//! Enclosures of the branch over sub-boxes and points, and of its derivatives.
//!
//! Once the branch is proved (see `branch.rs` for the Krawczyk operator `K`), for any sub-box
//! `T' ⊂ T` and any `X' ⊇ δ(T')`, `K(X', T') ∩ X'` still contains `δ(T')` (mean-value
//! theorem), so enclosures of sub-boxes and points are contracted from the root without
//! further existence proofs.

use crate::arith::ad::Dual;
use crate::arith::interval::Interval;
use crate::arith::linalg::{
    fmat_imat, fmat_ivec, identity_minus, inf_norm_upper, near_identity_ball, solve_near_identity,
    Mat,
};
use crate::model::measure::Measure;
use crate::model::Model;

use super::branch::Piece;
use super::{IBox, Problem};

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

impl<'m, M: Model<N>, const N: usize> Problem<'m, M, N> {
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
        use crate::arith::ad::Jet2;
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
    use crate::arith::ad::Jet2;
    let dj: [Jet2<Interval>; N] = std::array::from_fn(|i| Jet2::new(x[i], jac.j[i][k], w[i]));
    let v = Interval::point(2.0) * m.merit(&dj).d2;
    v.is_bounded_nonempty().then_some(v)
}
