//! Monotonicity of the error in the *nominal pose* (Hansen's monotonicity test, in the pose).
//!
//! # The derivative
//! Over a cell `P` of nominal poses (the cell's [`Problem`], whose nominal data are enclosures
//! over the whole cell) the branch `δ(t; p)` solves `G(δ, t; p) = 0`, where `p` enters through
//! the nominal data (inverse kinematics and derived constants) and `t` are the joint offsets
//! from the nominal joints of `p`. By the implicit-function theorem
//! `∂δ/∂p = −(∂G/∂δ)⁻¹·∂G/∂p`: `∂G/∂δ` is enclosed over `X × T'` from the interval nominal
//! data (as in every proof of the crate), `∂G/∂p` by evaluating the residual over the nominal
//! data computed in [`PoseDual`] numbers (the pose coordinates the variables, see
//! [`crate::arith::scalar::Base::pose_coordinate`]), and the linear system is solved by the
//! preconditioned enclosure [`solve_near_identity`] (every matrix of the enclosure regular).
//! The merit's gradient in the pose is `∇s(δ)·∂δ/∂p`, by forward differentiation.
//!
//! # The test
//! [`PoseSlope::improvable`] answers: is every point `(p, t)` of `P × T` whose error may reach
//! a given verified lower bound `L` of the set's maximum one where the error increases
//! strictly along one of the given directions `v` (`∇_p s · v > 0` over a sub-box of `T`
//! holding `t`)? The joint box is subdivided; a sub-box whose error enclosure is below `L` is
//! left out (no point of it reaches `L`). A `true` is a proof, for the caller's use: if the
//! directions are ones along which every pose of the cell can move a little and stay in the
//! set, no maximiser of the error over the set × `T` lies in the cell (at a maximiser
//! `(p*, t*)` the error is at least `L`, so `t*` lies in a sub-box that was not left out, and
//! `p* + h·v` is in the set with a larger error for a small `h > 0`, the joint box `T` being
//! the same at every pose).

use crate::arith::ad::{Dual, PoseDual};
use crate::arith::interval::Interval;
use crate::arith::linalg::{identity_minus, inf_norm_upper, inverse, solve_near_identity};
use crate::arith::scalar::Real;
use crate::model::measure::Measure;
use crate::model::Model;
use crate::solve::problem::{IBox, Problem};

/// The pose derivatives of a cell's problem.
pub struct PoseSlope<'p, 'm, M: Model<N>, const N: usize> {
    p: &'p Problem<'m, M, N>,
    nom: M::Nominal<PoseDual<N>>,
}

impl<'p, 'm, M: Model<N>, const N: usize> PoseSlope<'p, 'm, M, N> {
    /// The nominal data of `pose` (the cell, as the interval pose of `p`) with their pose
    /// derivatives; `None` when the model refuses the pose.
    pub fn new(p: &'p Problem<'m, M, N>, pose: &[Real; N]) -> Option<Self> {
        let nom = p.model.nominal::<PoseDual<N>>(pose).ok()?;
        Some(PoseSlope { p, nom })
    }

    /// An enclosure of `∂δ/∂p` (`[i][k] = ∂δ_i/∂p_k`) at every pose of the cell, joint offset
    /// of `t` and increment of `x ⊇ δ(t)`; `None` when `∂G/∂δ` is not proved regular there.
    pub fn increment_slope(&self, x: &IBox<N>, t: &IBox<N>) -> Option<[[Interval; N]; N]> {
        let gd = self.p.jac_delta(x, t);
        let xd: [PoseDual<N>; N] = x.map(|v| PoseDual(Dual::constant(v)));
        let td: [PoseDual<N>; N] = t.map(|v| PoseDual(Dual::constant(v)));
        let g = self.p.model.residual(&self.nom, &xd, &td);
        let c = inverse(&gd.map(|r| r.map(|v| v.mid())))?;
        let e = identity_minus(&c, &gd);
        let e_norm = inf_norm_upper(&e);
        let mut out = [[Interval::ZERO; N]; N];
        for k in 0..N {
            // −C·∂G/∂p_k, with C applied in intervals.
            let b: IBox<N> = std::array::from_fn(|i| {
                let mut v = Interval::ZERO;
                for (j, gj) in g.iter().enumerate() {
                    v = v + Interval::point(c[i][j]) * gj.0.d[k];
                }
                -v
            });
            let col = solve_near_identity(&e, e_norm, &b)?;
            for i in 0..N {
                out[i][k] = col[i];
            }
        }
        Some(out)
    }

    /// An enclosure of the merit's gradient in the nominal pose over the cell × `t`, for
    /// `x ⊇ δ(t)` over the cell.
    pub fn merit_gradient(&self, m: &Measure, x: &IBox<N>, t: &IBox<N>) -> Option<IBox<N>> {
        let s = self.increment_slope(x, t)?;
        let d: [Dual<Interval, N>; N] = std::array::from_fn(|i| {
            let mut v = Dual::constant(x[i]);
            for (k, sk) in s[i].iter().enumerate() {
                v = v + Dual::var(Interval::ZERO, k) * Dual::constant(*sk);
            }
            v
        });
        let f = m.merit(&d);
        f.d.iter().all(|v| v.is_bounded_nonempty()).then_some(f.d)
    }

    /// Whether every point of the cell × the joint box whose error (measure `m`) may reach
    /// `lower` (a verified lower bound of the set's maximum) is one where the error increases
    /// strictly along one of `directions` (see the module documentation), proved with at
    /// most `budget` sub-boxes of the joint box: `Ok(())` when proved; otherwise `Err(r)` with
    /// `r` the best ratio `mid / radius` of the directional derivatives' enclosures at the
    /// first vertex of the joint box where the test failed (about how far the cell is from
    /// passing: the radius shrinks about in proportion to the cell's width), 0 when unknown.
    pub fn improvable(
        &self,
        m: &Measure,
        lower: f64,
        directions: &[IBox<N>],
        budget: usize,
    ) -> Result<(), f64> {
        let p = self.p;
        if directions.is_empty() || p.root.is_err() || !(lower > 0.0) {
            return Err(0.0);
        }
        let along = |g: &IBox<N>, v: &IBox<N>| {
            let mut s = Interval::ZERO;
            for k in 0..N {
                s = s + g[k] * v[k];
            }
            s
        };
        let improves = |g: &IBox<N>| directions.iter().any(|v| along(g, v).certainly_positive());
        let ratio = |g: &IBox<N>| {
            directions
                .iter()
                .map(|v| {
                    let s = along(g, v);
                    let r = 0.5 * s.wid();
                    if r > 0.0 {
                        s.mid() / r
                    } else {
                        0.0
                    }
                })
                .fold(0.0, f64::max)
        };
        // A cheap necessary check first: at every vertex of the joint box that may reach
        // `lower`, the test must hold for the vertex alone (the sub-boxes holding it hold no
        // less); most cells that fail, fail here.
        let root = p.root.as_ref().ok();
        for mask in 0..1usize << N.min(10) {
            let t: IBox<N> = std::array::from_fn(|k| {
                let e = p.t_outer[k].sup();
                Interval::point(if mask >> k & 1 == 1 { e } else { -e })
            });
            let Some(x) = root.and_then(|r| p.enclose_point(&t, r)) else {
                return Err(0.0);
            };
            let merit = m.merit(&x);
            let top = m.value(Interval::new(0.0, merit.sup()).unwrap_or(Interval::ENTIRE));
            if top.sup() < lower {
                continue;
            }
            match self.merit_gradient(m, &x, &t) {
                Some(g) if improves(&g) => {}
                Some(g) => return Err(ratio(&g)),
                None => return Err(0.0),
            }
        }
        let mut stack: Vec<(usize, IBox<N>, IBox<N>)> = p
            .pieces
            .iter()
            .enumerate()
            .map(|(i, pc)| (i, pc.t, pc.x))
            .collect();
        let mut used = 0usize;
        while let Some((i, t, parent)) = stack.pop() {
            used += 1;
            if used > budget {
                return Err(0.0);
            }
            let pc = &p.pieces[i];
            let centre = p
                .centre_f(&t.map(|v| v.mid()))
                .unwrap_or_else(|| parent.map(|v| v.mid()));
            let Some(x) = p.enclose_in(pc, &t, &centre, &parent) else {
                return Err(0.0);
            };
            let merit = m.merit(&x);
            let top = m.value(Interval::new(0.0, merit.sup()).unwrap_or(Interval::ENTIRE));
            if top.sup() < lower {
                continue;
            }
            if self.merit_gradient(m, &x, &t).is_some_and(|g| improves(&g)) {
                continue;
            }
            // Split along the widest joint coordinate (relative to the box).
            let w = |k: usize| t[k].wid() / p.t_outer[k].wid();
            let k = (0..N).fold(0, |b, k| if w(k) > w(b) { k } else { b });
            let mid = t[k].mid();
            let (Some(lo), Some(hi)) = (
                Interval::new(t[k].inf(), mid),
                Interval::new(mid, t[k].sup()),
            ) else {
                return Err(0.0);
            };
            if !(t[k].inf() < mid && mid < t[k].sup()) {
                return Err(0.0);
            }
            let (mut a, mut b) = (t, t);
            a[k] = lo;
            b[k] = hi;
            stack.push((i, a, x));
            stack.push((i, b, x));
        }
        Ok(())
    }
}
