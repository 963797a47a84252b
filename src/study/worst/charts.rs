//! Charts of planar regions whose boundary is a face: disks in polar coordinates about their
//! exact centre, and a polygon's edges as segments.
//!
//! A chart cell is a box `[u0, u1] × [v0, v1]` of chart parameters (with the cell's φ range
//! beside it); its pose box (`Cell::lo`, `Cell::hi`) is the chart's image of the parameter
//! box enclosed in interval arithmetic, so it holds every pose of the chart cell.
//!
//! - **Disk** `(r, c)`: `p = c + u·(cos v, sin v)`. Every pose of the exact disk has exact
//!   polar coordinates `u ∈ [0, r]`, `v` in any range of width 2π; the disk's circle is the
//!   face `u = r` (its enclosure), so that a cell whose maximiser lies on the circle is
//!   reduced to a cell of one dimension less, as a box region's edges are. A Cartesian cell
//!   meeting the circle goes to the chart once it is small ([`cover`]).
//! - **Edge** `k` of a polygon, `p = a + v·(b − a)` (`a = v_k`, `b = v_{k+1}` exact), `u` unused:
//!   the face of a Cartesian cell on that edge (see `cells::edge_face`), a segment of the
//!   polygon's boundary.

use crate::arith::interval::Interval;
use crate::arith::scalar::Real;
use crate::sets::Region;

/// A cell's chart parameters: the piece (0 for a disk, the edge for a polygon) and the
/// parameter ranges `u` (radial; unused on an edge) and `v` (around, or along the edge).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct ChartCell {
    pub(super) piece: usize,
    pub(super) u: [f64; 2],
    pub(super) v: [f64; 2],
    /// The cell's extents along the radius and around ([`Chart::lengths`]).
    pub(super) lengths: [f64; 2],
}

/// The chart of one piece of a region.
#[derive(Clone, Copy, Debug)]
pub(super) enum Chart {
    /// A disk about `(cx, cy)` of radius `r`.
    Polar { cx: Real, cy: Real, r: Real },
    /// The edge from `a` to `b`, `v ∈ [0, 1]`.
    Edge { a: [Real; 2], b: [Real; 2] },
}

/// The chart of piece `piece` of the region: the disk's polar chart (piece 0), or a polygon's
/// edge `piece`.
pub(super) fn chart(region: &Region, piece: usize) -> Option<Chart> {
    match region {
        Region::Disk { r, cx, cy } => Some(Chart::Polar {
            cx: *cx,
            cy: *cy,
            r: *r,
        }),
        Region::Polygon(p) if piece < p.len() => Some(Chart::Edge {
            a: p[piece],
            b: p[(piece + 1) % p.len()],
        }),
        _ => None,
    }
}

impl Chart {
    /// The enclosure of the chart's points over the parameter ranges.
    pub(super) fn image(&self, u: Interval, v: Interval) -> [Interval; 2] {
        match self {
            Chart::Polar { cx, cy, .. } => {
                let (s, c) = v.sin_cos();
                [cx.iv + u * c, cy.iv + u * s]
            }
            Chart::Edge { a, b } => std::array::from_fn(|i| a[i].iv + v * (b[i].iv - a[i].iv)),
        }
    }

    /// `∂p/∂u` over the `v` range, the outward radius `(cos v, sin v)` of a disk, enclosed.
    pub(super) fn radial(&self, v: Interval) -> [Interval; 2] {
        let (s, c) = v.sin_cos();
        [c, s]
    }

    /// The direction of increasing `v`: the circle's tangent `(−sin v, cos v)`, or the edge
    /// `b − a`.
    pub(super) fn around(&self, v: Interval) -> [Interval; 2] {
        match self {
            Chart::Polar { .. } => {
                let (s, c) = v.sin_cos();
                [-s, c]
            }
            Chart::Edge { a, b } => std::array::from_fn(|i| b[i].iv - a[i].iv),
        }
    }

    /// Whether moving from any pose of the chart cell with the velocity `±`[`Chart::around`]
    /// keeps it in the set for a while (`forward`: increasing `v`): on the circle through the
    /// pose, away from the centre (`u > 0`), for a disk; along the edge while `0 < v < 1`.
    pub(super) fn can_go_around(&self, cell: &ChartCell, forward: bool) -> bool {
        match self {
            Chart::Polar { .. } => cell.u[0] > 0.0,
            Chart::Edge { .. } => {
                if forward {
                    cell.v[1] < 1.0
                } else {
                    cell.v[0] > 0.0
                }
            }
        }
    }

    /// The chart cell of piece `piece` over the parameter ranges `u`, `v`.
    pub(super) fn cell(&self, piece: usize, u: [f64; 2], v: [f64; 2]) -> ChartCell {
        ChartCell {
            piece,
            u,
            v,
            lengths: self.lengths(u, v),
        }
    }

    /// The extents of a parameter box along the radius and around (the arc at the outer
    /// radius, or the piece of the edge), as doubles for choosing a split.
    fn lengths(&self, u: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        let (du, dv) = (u[1] - u[0], v[1] - v[0]);
        match self {
            Chart::Polar { .. } => [du, dv * u[1]],
            Chart::Edge { a, b } => [0.0, dv * (b[0].f - a[0].f).hypot(b[1].f - a[1].f)],
        }
    }

    /// The point at the parameters `(u, v)` (doubles, an estimate: a candidate for a point
    /// certificate, proved inside the set before use).
    pub(super) fn point(&self, u: f64, v: f64) -> [f64; 2] {
        match self {
            Chart::Polar { cx, cy, .. } => [cx.f + u * v.cos(), cy.f + u * v.sin()],
            Chart::Edge { a, b } => std::array::from_fn(|i| a[i].f + v * (b[i].f - a[i].f)),
        }
    }
}

/// The polar cell covering the part of the box `[lo, hi]` (x, y) in the disk: `u` from the
/// box's distance to the exact centre (enclosed, its lower end) to the radius's upper end, `v`
/// the enclosure of the angles of the box's points seen from the centre (`atan2`, in
/// `(−π, π]`, or in `(0, 2π)` for a box across the negative x-axis). `None` for other regions,
/// when the centre may lie in the box or the angles span π or more.
pub(super) fn cover(region: &Region, lo: [f64; 2], hi: [f64; 2]) -> Option<ChartCell> {
    let Region::Disk { r, cx, cy } = region else {
        return None;
    };
    let (x, y) = (Interval::new(lo[0], hi[0])?, Interval::new(lo[1], hi[1])?);
    let (dx, dy) = (x - cx.iv, y - cy.iv);
    if dx.contains(0.0) && dy.contains(0.0) {
        return None;
    }
    // The box's distance to the centre, per coordinate max(0, l − c, c − h) (outward bounds).
    let gap = |d: Interval| (-d.sup()).max(d.inf()).max(0.0);
    let (gx, gy) = (Interval::point(gap(dx)), Interval::point(gap(dy)));
    let d = (gx.sqr() + gy.sqr()).sqrt();
    let u = [d.inf().max(0.0), r.iv.sup()];
    if !(u[0] <= u[1]) {
        return None;
    }
    let theta = if dx.sup() < 0.0 && dy.contains(0.0) {
        let pi = Interval::ONE.atan() * Interval::point(4.0);
        (-dy).atan2(-dx) + pi
    } else {
        dy.atan2(dx)
    };
    if !(theta.is_bounded_nonempty() && theta.wid() < std::f64::consts::PI) {
        return None;
    }
    Some(chart(region, 0)?.cell(0, u, [theta.inf(), theta.sup()]))
}

/// The pose box of a chart cell with the φ range `phi`: the chart's image of the parameter
/// box (outward) and `phi`; `None` when a range is not an interval.
pub(super) fn cell_box(
    ch: &Chart,
    cell: &ChartCell,
    phi: [f64; 2],
) -> Option<([f64; 3], [f64; 3])> {
    let u = Interval::new(cell.u[0], cell.u[1])?;
    let v = Interval::new(cell.v[0], cell.v[1])?;
    let p = ch.image(u, v);
    if !(p[0].is_bounded_nonempty() && p[1].is_bounded_nonempty()) {
        return None;
    }
    Some((
        [p[0].inf(), p[1].inf(), phi[0]],
        [p[0].sup(), p[1].sup(), phi[1]],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(s: &mut u64) -> f64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*s >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The polar cover of a box holds every point of the box in the disk, in its parameter
    /// ranges (polar coordinates computed in floats, with a margin for their rounding) and its
    /// pose box; an edge cell's box holds the edge's points over its parameters.
    #[test]
    fn covers_and_edges_hold_their_points() {
        let mut s = 3u64;
        let disk = Region::parse("disk:0.2@0.01,-0.02").unwrap();
        let Region::Disk { cx, cy, .. } = disk else {
            unreachable!()
        };
        let (rlo, rhi) = disk.enclosure();
        let (mut checked, mut covered) = (0, 0);
        for _ in 0..2000 {
            let w = [1e-5, 1e-4, 1e-3, 1e-2][(lcg(&mut s) * 4.0) as usize];
            let c: [f64; 2] = std::array::from_fn(|i| rlo[i] + (rhi[i] - rlo[i]) * lcg(&mut s));
            let lo = [c[0] - w * lcg(&mut s), c[1] - w * lcg(&mut s)];
            let hi = [c[0] + w * lcg(&mut s), c[1] + w * lcg(&mut s)];
            let Some(cc) = cover(&disk, lo, hi) else {
                continue;
            };
            covered += 1;
            let ch = chart(&disk, 0).unwrap();
            let (blo, bhi) = cell_box(&ch, &cc, [0.0, 0.0]).unwrap();
            for _ in 0..20 {
                let p: [f64; 2] = std::array::from_fn(|i| lo[i] + (hi[i] - lo[i]) * lcg(&mut s));
                if !disk.certainly_contains(p[0], p[1]) {
                    continue;
                }
                checked += 1;
                let (dx, dy) = (p[0] - cx.f, p[1] - cy.f);
                let t = dy.atan2(dx);
                let tau = std::f64::consts::TAU;
                let t = if t < cc.v[0] - 1e-9 { t + tau } else { t };
                let m = 1e-12;
                let (u, v) = (dx.hypot(dy), t);
                assert!(
                    cc.u[0] - m <= u && u <= cc.u[1] + m && cc.v[0] - m <= v && v <= cc.v[1] + m,
                    "box {lo:?} {hi:?} point {p:?} ({u}, {v}): {cc:?}"
                );
                assert!(
                    (0..2).all(|i| blo[i] <= p[i] && p[i] <= bhi[i]),
                    "{p:?} {blo:?} {bhi:?}"
                );
            }
        }
        assert!(checked > 2000 && covered > 500, "{checked} {covered}");
        // No cover of a box holding the centre.
        assert!(cover(&disk, [0.0, -0.03], [0.02, 0.0]).is_none());
        let tri = Region::parse("polygon:0,0.1;-0.08,-0.05;0.09,-0.04").unwrap();
        let ch = chart(&tri, 1).unwrap();
        let cc = ch.cell(1, [0.0, 0.0], [0.25, 0.5]);
        let (blo, bhi) = cell_box(&ch, &cc, [0.0, 0.0]).unwrap();
        for k in 0..=10 {
            let t = 0.25 + 0.025 * k as f64;
            let p = [-0.08 + t * 0.17, -0.05 + t * 0.01];
            assert!(
                (0..2).all(|i| blo[i] <= p[i] + 1e-15 && p[i] - 1e-15 <= bhi[i]),
                "{p:?}"
            );
        }
        assert!(bhi[0] - blo[0] < 0.0426 && bhi[1] - blo[1] < 0.0026);
    }
}
