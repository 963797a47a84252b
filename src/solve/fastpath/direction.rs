//! The paper's direction diagnostic (Figs. 9 and 14): per joint, a certified upper bound of the
//! variation of the direction of `∂X/∂q_k` over the box, for the position and the tilt. It is
//! reported beside the proof, which does not use it (see the corner lemma's convexity test).

use crate::arith::interval::Interval;
use crate::model::measure::{Measure, MeasureKind};
use crate::model::Model;
use crate::solve::problem::{IBox, Problem};

use super::CellData;

/// The certified direction diagnostic of a position or tilt measure (`None` for the others):
/// per joint, an upper bound of the variation of the direction of `∂X/∂q_k` over the box (deg).
pub(super) fn direction_variation<M: Model<N>, const N: usize>(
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
