//! The cells of a worst-case study: boxes of nominal poses covering the exact set, their
//! widths, splitting, the test that drops a cell outside the set, and the candidate pose of
//! a cell proved to lie in the set (where a point certificate gives a lower bound).
//!
//! Everything here is generic in the number `N` of pose coordinates (3 for the planar and
//! spherical families, 6 for the hexapod); the set is taken once into [`Set`], the engine's
//! form of a [`PoseSet`] with its path vertices as arrays.

use super::charts::{cell_box, chart, cover, Chart, ChartCell};
use super::PathPosition;
use crate::arith::interval::Interval;
use crate::arith::scalar::Real;
use crate::sets::{polygon_parity, segment_misses_box, Orientation, PoseSet, Region};

use super::engine::LENGTH_SCALE;

/// A [`PoseSet`] for a robot of `N` pose coordinates (its path vertices as arrays).
#[derive(Clone, Debug)]
pub(super) enum Set<const N: usize> {
    /// [`PoseSet::Planar`].
    Planar { region: Region, phi: [Real; 2] },
    /// [`PoseSet::Polar`].
    Polar { theta_max: Real, sigma: [Real; 2] },
    /// [`PoseSet::Spatial`].
    Spatial {
        position: [[Real; 2]; 3],
        orientation: Orientation,
    },
    /// [`PoseSet::Path`].
    Path { vertices: Vec<[Real; N]> },
}

impl<const N: usize> Set<N> {
    /// The set for `N` pose coordinates; `None` when a path vertex has another number of
    /// coordinates, or the kind of set needs another `N` (planar and polar sets 3, spatial 6).
    pub(super) fn of(set: &PoseSet) -> Option<Set<N>> {
        Some(match set {
            PoseSet::Planar { region, phi } if N == 3 => Set::Planar {
                region: region.clone(),
                phi: *phi,
            },
            PoseSet::Polar { theta_max, sigma } if N == 3 => Set::Polar {
                theta_max: *theta_max,
                sigma: *sigma,
            },
            PoseSet::Spatial {
                position,
                orientation,
            } if N == 6 => Set::Spatial {
                position: *position,
                orientation: orientation.clone(),
            },
            PoseSet::Path { vertices } => Set::Path {
                vertices: vertices
                    .iter()
                    .map(|v| <[Real; N]>::try_from(v.as_slice()).ok())
                    .collect::<Option<Vec<_>>>()?,
            },
            _ => return None,
        })
    }
}

/// A cell of nominal poses.
#[derive(Clone, Debug)]
pub(super) struct Cell<const N: usize> {
    /// The pose box (SI), containing every nominal pose of the cell.
    pub(super) lo: [f64; N],
    pub(super) hi: [f64; N],
    /// For paths: the segment and the fraction range.
    pub(super) seg: Option<(usize, [f64; 2])>,
    /// For disks near their circle: the cell in polar coordinates; for a polygon's edge
    /// face: the piece of the edge (the pose box `lo`, `hi` encloses its image:
    /// [`super::charts`]).
    pub(super) chart: Option<ChartCell>,
    /// Upper bound per measure (`None`: not proved).
    pub(super) upper: Option<Vec<f64>>,
    /// Why the certificate failed.
    pub(super) reason: Option<String>,
    /// Per measure: proved to hold no maximiser of the set (the monotonicity test in the
    /// pose, see the engine's documentation); empty when not tested.
    pub(super) dominated: Vec<bool>,
    /// Per measure, how near the monotonicity test came to passing in this cell or the
    /// nearest tested ancestor (`PoseSlope::improvable`'s ratio, grown by the splits since),
    /// or empty: where it is far below 1 the test is not tried.
    pub(super) slope_hint: Vec<f64>,
    /// [`Cell::slope_hint`] for the faces' test (over every measure and face).
    pub(super) face_hint: f64,
    /// Bit `k`: the cell is a face of its parent on the set's limit in coordinate `k` (bit 0
    /// for a path's end), not to be reduced again.
    pub(super) on_face: u8,
}

impl<const N: usize> Cell<N> {
    /// A cell without bounds yet.
    pub(super) fn new(lo: [f64; N], hi: [f64; N], seg: Option<(usize, [f64; 2])>) -> Cell<N> {
        Cell {
            lo,
            hi,
            seg,
            chart: None,
            upper: None,
            reason: None,
            dominated: Vec::new(),
            slope_hint: Vec::new(),
            face_hint: f64::INFINITY,
            on_face: 0,
        }
    }

    /// A child of `parent` over `[lo, hi]`: the parent's upper bounds, no reason, untested.
    fn child(
        parent: &Cell<N>,
        lo: [f64; N],
        hi: [f64; N],
        seg: Option<(usize, [f64; 2])>,
    ) -> Cell<N> {
        // A split halves one of the `d` coordinates the parent spans (one, for paths): the
        // enclosures' radii shrink by about 2^(1/d) (2).
        let d = (0..N)
            .filter(|&k| parent.hi[k] > parent.lo[k])
            .count()
            .max(1);
        let grow = if seg.is_some() {
            2.0
        } else {
            2f64.powf(1.0 / d as f64)
        };
        Cell {
            chart: parent.chart,
            upper: parent.upper.clone(),
            slope_hint: parent.slope_hint.iter().map(|h| h * grow).collect(),
            face_hint: parent.face_hint * grow,
            on_face: parent.on_face,
            ..Cell::new(lo, hi, seg)
        }
    }

    /// Whether measure `i` was proved to hold no maximiser of the set in this cell.
    pub(super) fn is_dominated(&self, i: usize) -> bool {
        self.dominated.get(i).copied().unwrap_or(false)
    }
}

/// The cell of the chart cell `ch` of `region` with the φ range `phi`, child of `parent` (a
/// starting cell when `None`); `None` when its box cannot be enclosed.
fn chart_child<const N: usize>(
    parent: Option<&Cell<N>>,
    region: &Region,
    ch: ChartCell,
    phi: [f64; 2],
) -> Option<Cell<N>> {
    let (lo, hi) = cell_box(&chart(region, ch.piece)?, &ch, phi)?;
    let lo: [f64; N] = std::array::from_fn(|k| lo[k]);
    let hi: [f64; N] = std::array::from_fn(|k| hi[k]);
    let mut c = match parent {
        Some(p) => Cell::child(p, lo, hi, None),
        None => Cell::new(lo, hi, None),
    };
    c.chart = Some(ch);
    Some(c)
}

/// A Cartesian cell that meets a disk's circle, once it is small against the disk
/// ([`CHART_FROM`]), as the polar cell covering its part in the disk
/// ([`super::charts::cover`]), so that the circle is its face; `None` to split it as a box.
fn to_polar<const N: usize>(region: &Region, c: &Cell<N>) -> Option<Cell<N>> {
    let Region::Disk { r, .. } = region else {
        return None;
    };
    let (lo, hi) = ([c.lo[0], c.lo[1]], [c.hi[0], c.hi[1]]);
    if (hi[0] - lo[0]).max(hi[1] - lo[1]) > CHART_FROM * r.f
        || region.certainly_contains_box(lo, hi)
    {
        return None;
    }
    chart_child(Some(c), region, cover(region, lo, hi)?, [c.lo[2], c.hi[2]])
}

/// A Cartesian cell meeting a disk's circle goes to polar coordinates once its widest side
/// is at most this fraction of the radius. Measured (3-RPR, AMD EPYC without AVX-512,
/// 2026-12-22): polar cells from the start cross the interior at every angle, and their
/// boxes, larger than their area, took 1.2× the cells on the disk 0.05 m at a gap of 0.1;
/// from 1/32 of the radius on, the interior is Cartesian and the cells along the circle
/// become faces (the disk 10 mm about (0, −0.2 m), φ 0..2°, gap 1e-2, one joint study of both
/// measures: 11 133 → 6 847 cells; 1/8 gave 3 518 there but 1.2× the cells on the disk
/// 0.05 m; 1/128 changed nothing).
const CHART_FROM: f64 = 1.0 / 32.0;

/// Scaled widths of a cell (see [`LENGTH_SCALE`]); for paths, the fraction width; for chart
/// cells, the lengths along the radius and around in place of x and y; for a
/// Tilt-and-Torsion cap, the azimuth's width times `sin θ` at the cell's largest tilt (the
/// arc the symmetry axis sweeps: near the pole every azimuth is nearly one orientation, and
/// the rotation is enclosed in axis–angle form, narrow there, so splitting φ gains little).
pub(super) fn scaled_widths<const N: usize>(
    set: &Set<N>,
    c: &Cell<N>,
    angles: [bool; N],
) -> [f64; N] {
    let mut w = box_widths(c, angles);
    let azimuth = match set {
        Set::Polar { .. } => Some(0),
        Set::Spatial {
            orientation: Orientation::Cap { .. },
            ..
        } => Some(3),
        _ => None,
    };
    if let (Some(k), None) = (azimuth, c.seg) {
        w[k] *= c.hi[k + 1].min(std::f64::consts::FRAC_PI_2).sin();
    }
    w
}

/// [`scaled_widths`] without the caps' weighting.
fn box_widths<const N: usize>(c: &Cell<N>, angles: [bool; N]) -> [f64; N] {
    if let Some((_, s)) = c.seg {
        return std::array::from_fn(|k| if k == 0 { s[1] - s[0] } else { 0.0 });
    }
    if let Some(ch) = &c.chart {
        return std::array::from_fn(|k| match k {
            0 | 1 => ch.lengths[k] / LENGTH_SCALE,
            _ => c.hi[k] - c.lo[k],
        });
    }
    std::array::from_fn(|k| {
        let w = c.hi[k] - c.lo[k];
        if angles[k] {
            w
        } else {
            w / LENGTH_SCALE
        }
    })
}

/// The box of the sub-segment `[s0, s1]` of segment `seg` (outward: the exact points of the
/// sub-segment between the exact vertices lie inside).
pub(super) fn path_box<const N: usize>(
    v: &[[Real; N]],
    seg: usize,
    s: [f64; 2],
) -> ([f64; N], [f64; N]) {
    let (a, b) = (v[seg], v[seg + 1]);
    let mut lo = [0.0; N];
    let mut hi = [0.0; N];
    for k in 0..N {
        let (ai, bi) = (a[k].iv, b[k].iv);
        let at = |t: f64| ai + Interval::point(t) * (bi - ai);
        let h = at(s[0]).hull(at(s[1]));
        lo[k] = h.inf();
        hi[k] = h.sup();
    }
    (lo, hi)
}

/// The exact point `a + s·(b − a)` (exact `a`, `b`, the double `s`) as enclosures with
/// doubles near it.
fn lerp(a: Real, b: Real, s: f64) -> Real {
    let iv = a.iv + Interval::point(s) * (b.iv - a.iv);
    let e = a.f + s * (b.f - a.f);
    let f = if iv.is_bounded_nonempty() {
        e.clamp(iv.inf(), iv.sup())
    } else {
        e
    };
    Real { iv, f }
}

/// The exact point `v_seg + s·(v_seg+1 − v_seg)` of the path (exact vertices, the double
/// `s`), as enclosures (the vertices themselves at `s = 0` and `1`) with doubles near it.
pub(super) fn path_point<const N: usize>(v: &[[Real; N]], seg: usize, s: f64) -> [Real; N] {
    if s == 0.0 {
        return v[seg];
    }
    if s == 1.0 {
        return v[seg + 1];
    }
    std::array::from_fn(|k| lerp(v[seg][k], v[seg + 1][k], s))
}

/// [`path_point`] for vertices of any length (the public API's).
pub(super) fn path_point_dyn(v: &[Vec<Real>], seg: usize, s: f64) -> Vec<Real> {
    if s == 0.0 {
        return v[seg].clone();
    }
    if s == 1.0 {
        return v[seg + 1].clone();
    }
    v[seg]
        .iter()
        .zip(&v[seg + 1])
        .map(|(a, b)| lerp(*a, *b, s))
        .collect()
}

/// Whether the box certainly misses the exact region (decided in interval arithmetic on the
/// limits' enclosures; `false` when unsure), so that dropping it loses no pose of the set.
pub(super) fn outside_region(region: &Region, lo: [f64; 2], hi: [f64; 2]) -> bool {
    let (blo, bhi) = region.enclosure();
    if lo[0] > bhi[0] || hi[0] < blo[0] || lo[1] > bhi[1] || hi[1] < blo[1] {
        return true;
    }
    match region {
        Region::Rect { .. } => false,
        Region::Disk { r, cx, cy } => {
            // The distance from the centre to the box, per coordinate: max(0, l − c, c − h).
            let gap = |c: Interval, l: f64, h: f64| {
                (Interval::point(l) - c)
                    .max(c - Interval::point(h))
                    .max(Interval::ZERO)
            };
            let d2 = gap(cx.iv, lo[0], hi[0]).sqr() + gap(cy.iv, lo[1], hi[1]).sqr();
            d2.certainly_above(r.iv.sqr().sup())
        }
        Region::Polygon(p) => {
            // No edge meets the box: it is wholly inside or wholly outside, as is a point of it
            // (not on the boundary, which no edge meets).
            let c = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
            (0..p.len()).all(|k| segment_misses_box(p[k], p[(k + 1) % p.len()], lo, hi))
                && polygon_parity(p, c[0], c[1]) == Some(false)
        }
    }
}

/// `x` (as a point) when it certainly lies in the exact range `r`; the range's value when it
/// is a single value (`r[0] == r[1]`, whatever `x`); `None` otherwise.
fn within(x: f64, r: &[Real; 2]) -> Option<Real> {
    if r[0] == r[1] {
        Some(r[0])
    } else if r[0].iv.sup() <= x && x <= r[1].iv.inf() {
        Some(Real::from_f64(x))
    } else {
        None
    }
}

/// A Tilt-and-Torsion pose `(φ, θ, σ)` proved in the cap `θ ≤ θ_max`, `σ ∈ sigma`.
fn in_cap(p: [f64; 3], theta_max: &Real, sigma: &[Real; 2]) -> Option<[Real; 3]> {
    // The azimuth in [0, 2π) (the double τ is below 2π), the tilt in [0, θ_max].
    let ok =
        (0.0..=std::f64::consts::TAU).contains(&p[0]) && (0.0..=theta_max.iv.inf()).contains(&p[1]);
    if !ok {
        return None;
    }
    Some([
        Real::from_f64(p[0]),
        Real::from_f64(p[1]),
        within(p[2], sigma)?,
    ])
}

/// The pose to certify for the double pose `p`, when `p` is proved to lie in the exact set
/// (interval arithmetic on the limits' enclosures): `p` itself, except that a coordinate whose
/// range is a single value (`phi[0] == phi[1]`, `sigma[0] == sigma[1]`, a spatial set's fixed
/// coordinate or orientation) is that value (its enclosure). `None` when not proved (and for
/// paths: their points come from [`path_point`]).
pub(super) fn in_set<const N: usize>(set: &Set<N>, p: &[f64; N]) -> Option<[Real; N]> {
    let v: Vec<Real> = match set {
        Set::Planar { region, phi } => {
            if !region.certainly_contains(p[0], p[1]) {
                return None;
            }
            vec![
                Real::from_f64(p[0]),
                Real::from_f64(p[1]),
                within(p[2], phi)?,
            ]
        }
        Set::Polar { theta_max, sigma } => in_cap([p[0], p[1], p[2]], theta_max, sigma)?.to_vec(),
        Set::Spatial {
            position,
            orientation,
        } => {
            let mut v = (0..3)
                .map(|k| within(p[k], &position[k]))
                .collect::<Option<Vec<Real>>>()?;
            match orientation {
                Orientation::Fixed(a) => v.extend(a),
                Orientation::Cap { theta_max, sigma } => {
                    v.extend(in_cap([p[3], p[4], p[5]], theta_max, sigma)?)
                }
            }
            v
        }
        Set::Path { .. } => return None,
    };
    v.try_into().ok()
}

/// A pose of the set inside the cell (its centre, or for a disk cut by the boundary the
/// nearest point of the disk, when proved inside the set: [`in_set`]; for paths the exact
/// point at the middle fraction), as the pose to certify, with its path position; `None`
/// when none is found.
pub(super) fn candidate<const N: usize>(
    set: &Set<N>,
    c: &Cell<N>,
) -> Option<([Real; N], Option<PathPosition>)> {
    if let (Set::Path { vertices }, Some((seg, s))) = (set, c.seg) {
        let f = 0.5 * (s[0] + s[1]);
        return Some((
            path_point(vertices, seg, f),
            Some(PathPosition {
                segment: seg,
                fraction: f,
            }),
        ));
    }
    let mid: [f64; N] = std::array::from_fn(|k| 0.5 * (c.lo[k] + c.hi[k]));
    if let (Some(cc), Set::Planar { region, .. }) = (&c.chart, set) {
        // The chart's point at the middle parameters, or (on the boundary, which cannot be
        // proved inside) a hair inside it: toward the disk's centre, or the polygon's
        // vertices' mean.
        let ch = chart(region, cc.piece)?;
        let (um, vm) = (0.5 * (cc.u[0] + cc.u[1]), 0.5 * (cc.v[0] + cc.v[1]));
        let q0 = ch.point(um, vm);
        let inner = match region {
            Region::Polygon(p) => {
                let n = p.len() as f64;
                p.iter()
                    .fold([0.0, 0.0], |s, v| [s[0] + v[0].f / n, s[1] + v[1].f / n])
            }
            _ => ch.point(0.0, vm),
        };
        let nudged = std::array::from_fn(|i| q0[i] + 1e-9 * (inner[i] - q0[i]));
        for q in [q0, nudged] {
            let mut p = mid;
            p[0] = q[0];
            p[1] = q[1];
            let in_cell = (0..2).all(|i| c.lo[i] <= p[i] && p[i] <= c.hi[i]);
            if in_cell {
                if let Some(p) = in_set(set, &p) {
                    return Some((p, None));
                }
            }
        }
    }
    if let Some(p) = in_set(set, &mid) {
        return Some((p, None));
    }
    if let Set::Planar {
        region: Region::Disk { r, cx, cy },
        ..
    } = set
    {
        let (dx, dy) = (mid[0] - cx.f, mid[1] - cy.f);
        let n = dx.hypot(dy);
        if n > 0.0 {
            let k = r.f * (1.0 - 1e-9) / n;
            let mut p = mid;
            p[0] = cx.f + dx * k;
            p[1] = cy.f + dy * k;
            let in_cell = (0..2).all(|i| c.lo[i] <= p[i] && p[i] <= c.hi[i]);
            if in_cell {
                if let Some(p) = in_set(set, &p) {
                    return Some((p, None));
                }
            }
        }
    }
    None
}

/// The unit vector `sign · e_k`.
fn unit<const N: usize>(k: usize, sign: f64) -> [Interval; N] {
    std::array::from_fn(|i| Interval::point(if i == k { sign } else { 0.0 }))
}

/// `x` one double further up is certainly below the range's upper limit.
fn below(x: f64, r: &[Real; 2]) -> bool {
    x.next_up() <= r[1].iv.inf()
}

/// `x` one double further down is certainly above the range's lower limit.
fn above(x: f64, r: &[Real; 2]) -> bool {
    x.next_down() >= r[0].iv.sup()
}

/// The directions of a range's coordinate `k` (see [`improving_directions`]).
fn range_directions<const N: usize>(
    c: &Cell<N>,
    k: usize,
    r: &[Real; 2],
    out: &mut Vec<[Interval; N]>,
) {
    if r[0] == r[1] {
        return;
    }
    if below(c.hi[k], r) {
        out.push(unit(k, 1.0));
    }
    if above(c.lo[k], r) {
        out.push(unit(k, -1.0));
    }
}

/// The directions of a Tilt-and-Torsion cap in coordinates `k..k + 3` (`φ, θ, σ`).
fn cap_directions<const N: usize>(
    c: &Cell<N>,
    k: usize,
    theta_max: &Real,
    sigma: &[Real; 2],
    out: &mut Vec<[Interval; N]>,
) {
    out.push(unit(k, 1.0));
    out.push(unit(k, -1.0));
    if c.hi[k + 1].next_up() <= theta_max.iv.inf() {
        out.push(unit(k + 1, 1.0));
    }
    if c.lo[k + 1] > 0.0 {
        out.push(unit(k + 1, -1.0));
    }
    range_directions(c, k + 2, sigma, out);
}

/// The directions of a chart cell (see [`improving_directions`]): a polar cell's outward
/// radius while the cell ends inside the circle, its inward radius and both ways around the
/// circle away from the centre; an edge's both ways along it inside its ends
/// ([`Chart::can_go_around`]).
fn chart_directions<const N: usize>(region: &Region, cc: &ChartCell, out: &mut Vec<[Interval; N]>) {
    let (Some(ch), Some(v)) = (chart(region, cc.piece), Interval::new(cc.v[0], cc.v[1])) else {
        return;
    };
    let lift = |d: [Interval; 2], sign: f64| -> [Interval; N] {
        std::array::from_fn(|k| {
            if k < 2 {
                d[k] * Interval::point(sign)
            } else {
                Interval::ZERO
            }
        })
    };
    if let Chart::Polar { r, .. } = ch {
        let radial = ch.radial(v);
        if cc.u[1].next_up() <= r.iv.inf() {
            out.push(lift(radial, 1.0));
        }
        if cc.u[0] > 0.0 {
            out.push(lift(radial, -1.0));
        }
    }
    let around = ch.around(v);
    for (forward, sign) in [(true, 1.0), (false, -1.0)] {
        if ch.can_go_around(cc, forward) {
            out.push(lift(around, sign));
        }
    }
}

/// The directions `v` (in pose coordinates, enclosed) along which every pose of the set in the
/// cell can move a little and stay in the set, along a straight line or a curve leaving the
/// pose with the velocity `v` (for the monotonicity test: see the engine's documentation), each
/// proved in interval arithmetic on the limits' enclosures:
/// - planar regions: `±x`, `±y` when the cell's box pushed one double further that way lies in
///   the region (for a box region: when the cell's range in that coordinate ends, one double
///   further, inside the box's); `±φ` when the cell's φ range ends so inside the set's; for a
///   polar cell of a disk, the outward radius `(cos θ, sin θ)` (enclosed over the cell's θ)
///   when the cell ends inside the circle, the inward radius and the tangents `±(−sin θ,
///   cos θ)` (the circle through the pose) away from the centre; for a piece of a polygon's
///   edge, both ways along the edge inside its ends;
/// - the Tilt-and-Torsion set: `±φ` always (every azimuth is in the set), `+θ` below θ_max,
///   `−θ` above 0, `±σ` inside the σ range;
/// - spatial sets: `±x`, `±y`, `±z` as a box region's (not for a single value), and a cap's
///   as the Tilt-and-Torsion set's;
/// - paths: along the segment (the exact direction lies in the enclosure of
///   `v_{s+1} − v_s`), forward when the cell ends before the segment's end, backward when it
///   starts after its start.
pub(super) fn improving_directions<const N: usize>(
    set: &Set<N>,
    c: &Cell<N>,
) -> Vec<[Interval; N]> {
    let mut out = Vec::new();
    match (set, c.seg) {
        (Set::Planar { region, phi }, None) => {
            if let Some(ch) = &c.chart {
                chart_directions(region, ch, &mut out);
            }
            if let Region::Rect { x0, x1, y0, y1 } = region {
                // One coordinate at a time: a pose of the set keeps the other in its range.
                range_directions(c, 0, &[*x0, *x1], &mut out);
                range_directions(c, 1, &[*y0, *y1], &mut out);
            } else {
                for k in 0..2 {
                    let (lo, hi) = ([c.lo[0], c.lo[1]], [c.hi[0], c.hi[1]]);
                    let (mut up, mut down) = ((lo, hi), (lo, hi));
                    up.1[k] = hi[k].next_up();
                    down.0[k] = lo[k].next_down();
                    if region.certainly_contains_box(up.0, up.1) {
                        out.push(unit(k, 1.0));
                    }
                    if region.certainly_contains_box(down.0, down.1) {
                        out.push(unit(k, -1.0));
                    }
                }
            }
            if below(c.hi[2], phi) {
                out.push(unit(2, 1.0));
            }
            if above(c.lo[2], phi) {
                out.push(unit(2, -1.0));
            }
        }
        (Set::Polar { theta_max, sigma }, None) => {
            cap_directions(c, 0, theta_max, sigma, &mut out);
        }
        (
            Set::Spatial {
                position,
                orientation,
            },
            None,
        ) => {
            for (k, r) in position.iter().enumerate() {
                range_directions(c, k, r, &mut out);
            }
            if let Orientation::Cap { theta_max, sigma } = orientation {
                cap_directions(c, 3, theta_max, sigma, &mut out);
            }
        }
        (Set::Path { vertices }, Some((seg, f))) => {
            let dir: [Interval; N] =
                std::array::from_fn(|k| vertices[seg + 1][k].iv - vertices[seg][k].iv);
            if f[1] < 1.0 {
                out.push(dir);
            }
            if f[0] > 0.0 {
                out.push(dir.map(|v| -v));
            }
        }
        _ => {}
    }
    out
}

/// A face of a cell on a limit of the set: the direction toward the limit and the face.
pub(super) type Face<const N: usize> = ([Interval; N], Cell<N>);

/// The faces of a cell on the set's limits: per face, the direction `v` toward the limit (in
/// pose coordinates) and the face as a cell (the limit's enclosure in that coordinate). A cell
/// has a face on a limit when the limit lies within the cell's range in that coordinate and
/// moving along `v` from any pose of the set keeps it in the set up to the limit:
/// - planar sets: the φ range's ends; a box region's edges; a polar cell's arc on a disk's
///   circle (toward it along the radius, [`polar_face`]); a Cartesian cell's piece of the one
///   polygon edge that crosses it from side to side (toward it along `±x` or `±y`,
///   [`edge_face`]);
/// - the Tilt-and-Torsion set: `θ = θ_max` and the σ range's ends;
/// - spatial sets: the position box's faces, a cap's as the Tilt-and-Torsion set's;
/// - paths: the segment's ends (the face is the vertex, `f = 0` or `1`).
///
/// So if every pose of the cell whose error may reach the lower bound improves along `v`, a
/// maximiser over the cell lies on the face (see the engine's documentation).
pub(super) fn faces<const N: usize>(set: &Set<N>, c: &Cell<N>) -> Vec<Face<N>> {
    let mut out = Vec::new();
    // The face of the box at the limit `r` of coordinate `k` (`up`: an upper limit).
    let limit = |k: usize, r: Real, up: bool, out: &mut Vec<Face<N>>| {
        if c.on_face >> k & 1 == 1 || c.lo[k] == c.hi[k] {
            return;
        }
        let (l, h) = (r.iv.inf(), r.iv.sup());
        let (mut lo, mut hi) = (c.lo, c.hi);
        // The face is the limit's enclosure (inside the cell): the poses of the cell beyond
        // the limit are not in the set.
        let reaches = if up {
            c.lo[k] < l && h <= c.hi[k]
        } else {
            c.lo[k] <= l && h < c.hi[k]
        };
        if !reaches {
            return;
        }
        lo[k] = l;
        hi[k] = h;
        let mut face = Cell::child(c, lo, hi, c.seg);
        face.slope_hint = c.slope_hint.clone();
        face.on_face |= 1 << k;
        out.push((unit(k, if up { 1.0 } else { -1.0 }), face));
    };
    let range = |k: usize, r: &[Real; 2], out: &mut Vec<Face<N>>| {
        if r[0] != r[1] {
            limit(k, r[1], true, out);
            limit(k, r[0], false, out);
        }
    };
    match (set, c.seg) {
        (Set::Planar { region, phi }, None) => {
            if let Region::Rect { x0, x1, y0, y1 } = region {
                range(0, &[*x0, *x1], &mut out);
                range(1, &[*y0, *y1], &mut out);
            }
            match &c.chart {
                Some(cc) => polar_face(region, c, cc, &mut out),
                None => edge_face(region, c, &mut out),
            }
            range(2, phi, &mut out);
        }
        (Set::Polar { theta_max, sigma }, None) => {
            limit(1, *theta_max, true, &mut out);
            range(2, sigma, &mut out);
        }
        (
            Set::Spatial {
                position,
                orientation,
            },
            None,
        ) => {
            for (k, r) in position.iter().enumerate() {
                range(k, r, &mut out);
            }
            if let Orientation::Cap { theta_max, sigma } = orientation {
                limit(4, *theta_max, true, &mut out);
                range(5, sigma, &mut out);
            }
        }
        (Set::Path { vertices }, Some((seg, f))) if c.on_face & 1 == 0 && f[0] < f[1] => {
            let dir: [Interval; N] =
                std::array::from_fn(|k| vertices[seg + 1][k].iv - vertices[seg][k].iv);
            for (end, v) in [(1.0, dir), (0.0, dir.map(|x| -x))] {
                if f[0] <= end && end <= f[1] {
                    let (lo, hi) = path_box(vertices, seg, [end, end]);
                    let mut face = Cell::child(c, lo, hi, Some((seg, [end, end])));
                    face.slope_hint = c.slope_hint.clone();
                    face.on_face |= 1;
                    out.push((v, face));
                }
            }
        }
        _ => {}
    }
    out
}

/// Bit of [`Cell::on_face`] for a chart cell's outer face.
const CHART_FACE: u8 = 1 << 7;

/// The face of a polar cell on the disk's circle `u = r`, toward it along the radius, when
/// the cell's `u` range holds `r`'s enclosure.
fn polar_face<const N: usize>(
    region: &Region,
    c: &Cell<N>,
    cc: &ChartCell,
    out: &mut Vec<Face<N>>,
) {
    let (Some(ch @ Chart::Polar { r, .. }), Some(v)) =
        (chart(region, cc.piece), Interval::new(cc.v[0], cc.v[1]))
    else {
        return;
    };
    let (l, h) = (r.iv.inf(), r.iv.sup());
    if c.on_face & CHART_FACE != 0 || !(cc.u[0] < l && h <= cc.u[1]) {
        return;
    }
    let Some(mut face) = chart_child(
        Some(c),
        region,
        ch.cell(0, [l, h], cc.v),
        [c.lo[2], c.hi[2]],
    ) else {
        return;
    };
    face.slope_hint = c.slope_hint.clone();
    face.on_face |= CHART_FACE;
    let d = ch.radial(v);
    out.push((
        std::array::from_fn(|k| if k < 2 { d[k] } else { Interval::ZERO }),
        face,
    ));
}

/// The face of a Cartesian cell of a polygon on the one edge `k` that crosses it from side
/// to side: when every other edge certainly misses the box and edge `k` meets both sides
/// `x_j = lo_j`, `x_j = hi_j` strictly inside the box's range in the other coordinate `i`,
/// the edge cuts the box in two parts, one in the polygon and one outside (decided at the
/// middle of a side `x_i = lo_i` or `hi_i` by the even-odd rule, certain or no face). From
/// every pose of the polygon in the cell, the motion along `±e_i` toward the edge stays in
/// the box and the polygon up to the edge, where it meets it at a parameter of the edge
/// within the hull of those at the two sides: the face is that piece of the edge (a chart
/// cell [`Chart::Edge`]).
fn edge_face<const N: usize>(region: &Region, c: &Cell<N>, out: &mut Vec<Face<N>>) {
    let Region::Polygon(p) = region else {
        return;
    };
    if c.on_face & CHART_FACE != 0 {
        return;
    }
    let (lo, hi) = ([c.lo[0], c.lo[1]], [c.hi[0], c.hi[1]]);
    let n = p.len();
    let mut meets = (0..n).filter(|&k| !segment_misses_box(p[k], p[(k + 1) % n], lo, hi));
    let (Some(k), None) = (meets.next(), meets.next()) else {
        return;
    };
    let (a, b) = (p[k], p[(k + 1) % n]);
    for j in 0..2 {
        let i = 1 - j;
        let dj = b[j].iv - a[j].iv;
        if dj.contains(0.0) {
            continue;
        }
        let t_at = |x: f64| (Interval::point(x) - a[j].iv) / dj;
        let (t0, t1) = (t_at(lo[j]), t_at(hi[j]));
        let t = t0.hull(t1);
        let other = |t: Interval| a[i].iv + t * (b[i].iv - a[i].iv);
        let strictly_in = |y: Interval| y.inf() > lo[i] && y.sup() < hi[i];
        if !(t.inf() > 0.0 && t.sup() < 1.0 && strictly_in(other(t0)) && strictly_in(other(t1))) {
            continue;
        }
        let side = |y: f64| {
            let mut q = [0.0; 2];
            q[j] = 0.5 * (lo[j] + hi[j]);
            q[i] = y;
            polygon_parity(p, q[0], q[1])
        };
        let sign = match (side(lo[i]), side(hi[i])) {
            (Some(true), Some(false)) => 1.0,
            (Some(false), Some(true)) => -1.0,
            _ => return,
        };
        let ch = Chart::Edge { a, b };
        let Some(mut face) = chart_child(
            Some(c),
            region,
            ch.cell(k, [0.0, 0.0], [t.inf(), t.sup()]),
            [c.lo[2], c.hi[2]],
        ) else {
            return;
        };
        face.slope_hint = c.slope_hint.clone();
        face.on_face |= CHART_FACE;
        out.push((unit(i, sign), face));
        return;
    }
}
/// The cells of a grid of `n[k]` parts per coordinate over `[lo, hi]` (the ends exact).
fn grid<const N: usize>(lo: [f64; N], hi: [f64; N], n: [usize; N]) -> Vec<Cell<N>> {
    let at = |k: usize, j: usize| {
        if j == 0 {
            lo[k]
        } else if j == n[k] {
            hi[k]
        } else {
            lo[k] + (hi[k] - lo[k]) * j as f64 / n[k] as f64
        }
    };
    let total: usize = n.iter().product();
    (0..total)
        .map(|mut i| {
            // The last coordinate varies fastest.
            let mut idx = [0usize; N];
            for k in (0..N).rev() {
                idx[k] = i % n[k];
                i /= n[k];
            }
            Cell::new(
                std::array::from_fn(|k| at(k, idx[k])),
                std::array::from_fn(|k| at(k, idx[k] + 1)),
                None,
            )
        })
        .collect()
}

/// The enclosure of a range (outward) and its number of starting parts (`parts`, 1 for a
/// single value or a range within one double).
fn range_grid(r: &[Real; 2], parts: usize) -> (f64, f64, usize) {
    let (a, b) = (r[0].iv.inf(), r[1].iv.sup());
    let n = if r[0] != r[1] && b > a { parts } else { 1 };
    (a, b, n)
}

/// The Tilt-and-Torsion cap's starting grid: `φ` over `[0, 2π]` in 8, `θ` in 2, `σ` in 2.
fn cap_grid(theta_max: &Real, sigma: &[Real; 2]) -> ([f64; 3], [f64; 3], [usize; 3]) {
    let (s0, s1, ns) = range_grid(sigma, 2);
    (
        [0.0, 0.0, s0],
        // φ over [0, 2π] (the double after τ: the double τ is below 2π); outward.
        [std::f64::consts::TAU.next_up(), theta_max.iv.sup(), s1],
        [8, 2, ns],
    )
}

/// The starting cells.
pub(super) fn initial_cells<const N: usize>(set: &Set<N>) -> Vec<Cell<N>> {
    let arr = |v: &[f64]| -> [f64; N] { std::array::from_fn(|k| v[k]) };
    let arr_n = |v: &[usize]| -> [usize; N] { std::array::from_fn(|k| v[k]) };
    match set {
        Set::Planar { region, phi } => {
            // Outward: the cells cover the exact region and range.
            let (lo, hi) = region.enclosure();
            let (p0, p1, nphi) = range_grid(phi, 2);
            grid(
                arr(&[lo[0], lo[1], p0]),
                arr(&[hi[0], hi[1], p1]),
                arr_n(&[4, 4, nphi]),
            )
            .into_iter()
            .filter(|c| !outside_region(region, [c.lo[0], c.lo[1]], [c.hi[0], c.hi[1]]))
            .collect()
        }
        Set::Polar { theta_max, sigma } => {
            let (lo, hi, n) = cap_grid(theta_max, sigma);
            grid(arr(&lo), arr(&hi), arr_n(&n))
        }
        Set::Spatial {
            position,
            orientation,
        } => {
            let (mut lo, mut hi, mut n) = (Vec::new(), Vec::new(), Vec::new());
            for r in position {
                let (a, b, parts) = range_grid(r, 2);
                lo.push(a);
                hi.push(b);
                n.push(parts);
            }
            match orientation {
                Orientation::Fixed(a) => {
                    for r in a {
                        lo.push(r.iv.inf());
                        hi.push(r.iv.sup());
                        n.push(1);
                    }
                }
                Orientation::Cap { theta_max, sigma } => {
                    let (l, h, parts) = cap_grid(theta_max, sigma);
                    lo.extend(l);
                    hi.extend(h);
                    n.extend(parts);
                }
            }
            grid(arr(&lo), arr(&hi), arr_n(&n))
        }
        Set::Path { vertices } => (0..vertices.len() - 1)
            .map(|seg| {
                let s = [0.0, 1.0];
                let (lo, hi) = path_box(vertices, seg, s);
                Cell::new(lo, hi, Some((seg, s)))
            })
            .collect(),
    }
}

/// The two halves of a cell along its widest scaled coordinate (those certainly outside the
/// set dropped).
pub(super) fn split<const N: usize>(set: &Set<N>, c: &Cell<N>, angles: [bool; N]) -> Vec<Cell<N>> {
    let mut out = Vec::with_capacity(2);
    if let (Set::Path { vertices }, Some((seg, s))) = (set, c.seg) {
        let m = 0.5 * (s[0] + s[1]);
        for h in [[s[0], m], [m, s[1]]] {
            let (lo, hi) = path_box(vertices, seg, h);
            out.push(Cell::child(c, lo, hi, Some((seg, h))));
        }
        return out;
    }
    let w = scaled_widths(set, c, angles);
    let k = (0..N).fold(0, |b, k| if w[k] > w[b] { k } else { b });
    if let (Some(cc), Set::Planar { region, .. }) = (&c.chart, set) {
        let Some(ch) = chart(region, cc.piece) else {
            return out;
        };
        for half in 0..2 {
            let (mut u, mut v, mut phi) = (cc.u, cc.v, [c.lo[2], c.hi[2]]);
            let r = match k {
                0 => &mut u,
                1 => &mut v,
                _ => &mut phi,
            };
            let m = 0.5 * (r[0] + r[1]);
            r[1 - half] = m;
            if let Some(child) = chart_child(Some(c), region, ch.cell(cc.piece, u, v), phi) {
                out.push(child);
            }
        }
        return out;
    }
    if let (None, Set::Planar { region, .. }) = (&c.chart, set) {
        if let Some(polar) = to_polar(region, c) {
            return vec![polar];
        }
    }
    let m = 0.5 * (c.lo[k] + c.hi[k]);
    for half in 0..2 {
        let (mut lo, mut hi) = (c.lo, c.hi);
        if half == 0 {
            hi[k] = m;
        } else {
            lo[k] = m;
        }
        if let Set::Planar { region, .. } = set {
            if outside_region(region, [lo[0], lo[1]], [hi[0], hi[1]]) {
                continue;
            }
        }
        out.push(Cell::child(c, lo, hi, None));
    }
    out
}

#[cfg(test)]
mod tests {
    //! The set tests against exact rational arithmetic on the decimal limits: a box dropped
    //! as outside misses the exact region, a pose proved inside lies in it.
    use num_bigint::BigInt;
    use num_rational::BigRational;

    use super::*;

    type Q = BigRational;

    /// The exact value of a plain decimal text (`-0.0123`).
    fn rat(t: &str) -> Q {
        let neg = t.starts_with('-');
        let t = t.trim_start_matches('-');
        let (ip, fp) = t.split_once('.').unwrap_or((t, ""));
        let n: BigInt = format!("0{ip}{fp}").parse().unwrap();
        let r = Q::new(n, BigInt::from(10).pow(fp.len() as u32));
        if neg {
            -r
        } else {
            r
        }
    }

    fn q(x: f64) -> Q {
        Q::from_float(x).unwrap()
    }

    /// A deterministic generator of doubles in `[0, 1)`.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A decimal near `x` that is not a double (20 digits after the point, ending in 7).
    fn text(x: f64) -> String {
        format!("{x:.19}7")
    }

    fn cross(a: &[Q; 2], b: &[Q; 2], p: &[Q; 2]) -> Q {
        (&b[0] - &a[0]) * (&p[1] - &a[1]) - (&p[0] - &a[0]) * (&b[1] - &a[1])
    }

    /// A box near a random point of the triangle's boundary (or anywhere), of random size.
    fn near_box(g: &mut Lcg, v: &[[f64; 2]; 3]) -> ([f64; 2], [f64; 2]) {
        let k = (g.next() * 3.0) as usize;
        let (a, b) = (v[k], v[(k + 1) % 3]);
        let t = g.next();
        let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        let w = [1e-18, 1e-16, 1e-14, 1e-9, 1e-3][(g.next() * 5.0) as usize];
        let c = [
            p[0] + w * (2.0 * g.next() - 1.0),
            p[1] + w * (2.0 * g.next() - 1.0),
        ];
        let h = [w * g.next(), w * g.next()];
        ([c[0] - h[0], c[1] - h[1]], [c[0] + h[0], c[1] + h[1]])
    }

    #[test]
    fn polygon_cells_dropped_miss_and_points_proved_inside_are_in_the_exact_triangle() {
        let mut g = Lcg(19);
        let (mut dropped, mut proved) = (0, 0);
        for _ in 0..200 {
            let v: [[f64; 2]; 3] = std::array::from_fn(|_| [0.1 * g.next(), 0.1 * g.next()]);
            let t: Vec<[String; 2]> = v.iter().map(|p| p.map(text)).collect();
            let region = Region::parse(&format!(
                "polygon:{},{};{},{};{},{}",
                t[0][0], t[0][1], t[1][0], t[1][1], t[2][0], t[2][1]
            ))
            .unwrap();
            let e: Vec<[Q; 2]> = t.iter().map(|p| [rat(&p[0]), rat(&p[1])]).collect();
            let inside = |p: &[Q; 2]| {
                let c: Vec<Q> = (0..3).map(|k| cross(&e[k], &e[(k + 1) % 3], p)).collect();
                let z = Q::from_integer(0.into());
                c.iter().all(|c| *c >= z) || c.iter().all(|c| *c <= z)
            };
            for _ in 0..20 {
                let (lo, hi) = near_box(&mut g, &v);
                if outside_region(&region, lo, hi) {
                    dropped += 1;
                    // Exact: a separating axis among x, y and the edges' normals (convex).
                    let corners = [
                        [lo[0], lo[1]],
                        [hi[0], lo[1]],
                        [hi[0], hi[1]],
                        [lo[0], hi[1]],
                    ]
                    .map(|c| [q(c[0]), q(c[1])]);
                    let by_axis = (0..2).any(|k| {
                        e.iter().all(|p| p[k] < q(lo[k])) || e.iter().all(|p| p[k] > q(hi[k]))
                    });
                    let by_edge = (0..3).any(|k| {
                        let (a, b) = (&e[k], &e[(k + 1) % 3]);
                        let third = &e[(k + 2) % 3];
                        let s = cross(a, b, third);
                        let z = Q::from_integer(0.into());
                        corners.iter().all(|c| cross(a, b, c) * &s < z)
                    });
                    assert!(by_axis || by_edge, "{region:?} box {lo:?} {hi:?}");
                }
                let p = [lo[0], lo[1], 0.0];
                let set = PoseSet::Planar {
                    region: region.clone(),
                    phi: [Real::from_f64(0.0); 2],
                };
                if in_set(&Set::<3>::of(&set).unwrap(), &p).is_some() {
                    proved += 1;
                    assert!(inside(&[q(p[0]), q(p[1])]), "{region:?} {p:?}");
                }
            }
        }
        assert!(dropped > 100 && proved > 100, "{dropped} {proved}");
    }

    #[test]
    fn disk_cells_dropped_miss_and_points_proved_inside_are_in_the_exact_disk() {
        let mut g = Lcg(7);
        let (mut dropped, mut proved) = (0, 0);
        for _ in 0..200 {
            let (r, cx, cy) = (0.01 + 0.05 * g.next(), 0.1 * g.next(), 0.1 * g.next());
            let t = [text(r), text(cx), text(cy)];
            let region = Region::parse(&format!("disk:{}@{},{}", t[0], t[1], t[2])).unwrap();
            let (er, ex, ey) = (rat(&t[0]), rat(&t[1]), rat(&t[2]));
            for _ in 0..20 {
                let a = std::f64::consts::TAU * g.next();
                let p = [cx + r * a.cos(), cy + r * a.sin()];
                let (lo, hi) = near_box(&mut g, &[p, p, p]);
                let set = PoseSet::Planar {
                    region: region.clone(),
                    phi: [Real::from_f64(0.0); 2],
                };
                if outside_region(&region, lo, hi) {
                    dropped += 1;
                    let gap = |c: &Q, l: f64, h: f64| {
                        let z = Q::from_integer(0.into());
                        let d = (q(l) - c).max(c - q(h));
                        if d > z {
                            d
                        } else {
                            z
                        }
                    };
                    let (dx, dy) = (gap(&ex, lo[0], hi[0]), gap(&ey, lo[1], hi[1]));
                    assert!(
                        &dx * &dx + &dy * &dy > &er * &er,
                        "{region:?} {lo:?} {hi:?}"
                    );
                }
                let c = [lo[0], hi[1], 0.0];
                if in_set(&Set::<3>::of(&set).unwrap(), &c).is_some() {
                    proved += 1;
                    let (dx, dy) = (q(c[0]) - &ex, q(c[1]) - &ey);
                    assert!(&dx * &dx + &dy * &dy <= &er * &er, "{region:?} {c:?}");
                }
            }
        }
        assert!(dropped > 100 && proved > 100, "{dropped} {proved}");
    }

    /// The faces of cells on the set's limits lie on the exact limits (their range holds the
    /// limit's enclosure, inside the cell), point toward them, are offered only to cells that
    /// reach the limit, and once only; the directions of cells inside the set push them the
    /// right way.
    #[test]
    fn faces_lie_on_the_limits_and_point_to_them() {
        let dec = |t: &str| Real::decimal(t).unwrap();
        let set = PoseSet::Planar {
            region: Region::parse("box:-0.1,0.1,-0.2,-0.05").unwrap(),
            phi: [dec("0.1"), dec("0.3")],
        };
        let (x1, phi0, phi1) = (dec("0.1"), dec("0.1"), dec("0.3"));
        let c = Cell::new([0.05, -0.1, 0.0], [0.1f64.next_up(), -0.08, 0.15], None);
        let f = faces(&Set::<3>::of(&set).unwrap(), &c);
        // The x face (x1 = 0.1 lies in [0.05, 0.1⁺]) and the lower φ face (0.1 ∈ [0, 0.15]).
        assert_eq!(f.len(), 2, "{f:?}");
        for (v, face) in &f {
            let k = (0..3).find(|&k| v[k] != Interval::ZERO).unwrap();
            let (lim, up) = if k == 0 { (x1, true) } else { (phi0, false) };
            assert_eq!(v[k], Interval::point(if up { 1.0 } else { -1.0 }));
            assert!(
                face.lo[k] <= lim.iv.inf() && lim.iv.sup() <= face.hi[k],
                "{face:?}"
            );
            assert!(c.lo[k] <= face.lo[k] && face.hi[k] <= c.hi[k]);
            // Thin: the limit's enclosure, not the cell's range.
            assert!(face.hi[k] - face.lo[k] <= 4.0 * f64::EPSILON, "{face:?}");
            for j in (0..3).filter(|&j| j != k) {
                assert!(face.lo[j] == c.lo[j] && face.hi[j] == c.hi[j]);
            }
            assert!(faces(&Set::<3>::of(&set).unwrap(), face)
                .iter()
                .all(|(w, _)| w[k] == Interval::ZERO));
        }
        // A cell reaching the upper φ limit: the face is at φ = 0.3, pointing up.
        let c = Cell::new([-0.05, -0.1, 0.25], [0.0, -0.08, 0.35], None);
        let f = faces(&Set::<3>::of(&set).unwrap(), &c);
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].0[2], Interval::ONE);
        assert!(f[0].1.lo[2] <= phi1.iv.inf() && phi1.iv.sup() <= f[0].1.hi[2]);
        assert!(f[0].1.lo[2] >= 0.25 && f[0].1.hi[2] <= 0.35 && f[0].1.lo[2] > 0.29);
        // Inside the set: no face, and the directions are the ones that stay inside.
        let c = Cell::new([-0.05, -0.1, 0.15], [0.0, -0.08, 0.2], None);
        assert!(faces(&Set::<3>::of(&set).unwrap(), &c).is_empty());
        assert_eq!(
            improving_directions(&Set::<3>::of(&set).unwrap(), &c).len(),
            6
        );
        let c = Cell::new([-0.05, -0.2, 0.15], [0.0, -0.18, 0.2], None);
        let d = improving_directions(&Set::<3>::of(&set).unwrap(), &c);
        assert_eq!(d.len(), 5);
        assert!(d.iter().all(|v| v[1] != Interval::point(-1.0)), "{d:?}");
        // Paths: the end of the segment is the face (the vertex).
        let v = vec![
            [dec("0"), dec("0"), dec("0")],
            [dec("0.05"), dec("0.02"), dec("0.1")],
        ];
        let set = PoseSet::Path {
            vertices: v.iter().map(|v| v.to_vec()).collect(),
        };
        let (lo, hi) = path_box(&v, 0, [0.5, 1.0]);
        let f = faces(
            &Set::<3>::of(&set).unwrap(),
            &Cell::new(lo, hi, Some((0, [0.5, 1.0]))),
        );
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].1.seg, Some((0, [1.0, 1.0])));
        assert_eq!(f[0].0[0], v[1][0].iv - v[0][0].iv);
    }

    /// A spatial set (six coordinates): the fixed orientation and height are the cells' single
    /// values and the candidates' exact values; the box's faces and directions are the x and y
    /// ranges' only; a cap adds the Tilt-and-Torsion limits in coordinates 3..6.
    #[test]
    fn spatial_sets_fix_their_single_values_and_face_their_ranges() {
        let dec = |t: &str| Real::decimal(t).unwrap();
        let ten_deg = dec("10").scaled(Real::deg());
        let fixed = PoseSet::Spatial {
            position: [
                [dec("-0.05"), dec("0.05")],
                [dec("0.01"), dec("0.03")],
                [dec("0.5"), dec("0.5")],
            ],
            orientation: Orientation::Fixed([dec("0"), ten_deg, dec("0")]),
        };
        let set = Set::<6>::of(&fixed).unwrap();
        assert!(Set::<3>::of(&fixed).is_none());
        let cells = initial_cells(&set);
        // Two parts in x and y, one in z and the orientation.
        assert_eq!(cells.len(), 4);
        for c in &cells {
            assert_eq!((c.lo[2], c.hi[2]), (0.5, 0.5));
            assert!(c.lo[4] <= ten_deg.iv.inf() && ten_deg.iv.sup() <= c.hi[4]);
            assert!(c.hi[4] - c.lo[4] <= 2.0 * f64::EPSILON);
        }
        // The candidate: the cell's centre in x, y; the exact values elsewhere.
        let (p, _) = candidate(&set, &cells[0]).unwrap();
        assert_eq!(p[2], dec("0.5"));
        assert_eq!(p[4], ten_deg);
        assert!(p[0].iv.inf() == p[0].iv.sup() && (-0.05..=0.05).contains(&p[0].f));
        // Outside the box: not proved inside.
        let mut out = [0.0, 0.02, 0.5, 0.0, 0.17, 0.0];
        assert!(in_set(&set, &out).is_some());
        out[0] = 0.06;
        assert!(in_set(&set, &out).is_none());
        // A cell inside in x, on the y = 0.03 face: ±x, −y; the face at y = 0.03 only.
        let c = Cell::new(
            [-0.01, 0.02, 0.5, 0.0, ten_deg.iv.inf(), 0.0],
            [0.01, 0.03f64.next_up(), 0.5, 0.0, ten_deg.iv.sup(), 0.0],
            None,
        );
        let d = improving_directions(&set, &c);
        assert_eq!(d.len(), 3, "{d:?}");
        assert!(d
            .iter()
            .all(|v| v[2] == Interval::ZERO && v[4] == Interval::ZERO));
        let f = faces(&set, &c);
        assert_eq!(f.len(), 1, "{f:?}");
        assert_eq!(f[0].0[1], Interval::ONE);
        let y1 = dec("0.03");
        assert!(f[0].1.lo[1] <= y1.iv.inf() && y1.iv.sup() <= f[0].1.hi[1]);
        // The box's corners are the exact points (z and the orientation once).
        // A cap at one position: φ ∈ [0, 2π], θ ∈ [0, θmax], σ's range; its limits.
        let cap = PoseSet::Spatial {
            position: [
                [dec("0"), dec("0")],
                [dec("0"), dec("0")],
                [dec("0.5"), dec("0.5")],
            ],
            orientation: Orientation::Cap {
                theta_max: dec("0.1"),
                sigma: [dec("0"), dec("0.2")],
            },
        };
        let set = Set::<6>::of(&cap).unwrap();
        let cells = initial_cells(&set);
        assert_eq!(cells.len(), 8 * 2 * 2);
        assert!(cells
            .iter()
            .all(|c| c.lo[..3] == [0.0, 0.0, 0.5] && c.hi[..3] == [0.0, 0.0, 0.5]));
        let top = cells
            .iter()
            .find(|c| c.hi[4] >= 0.1 && c.hi[5] >= 0.2)
            .unwrap();
        let f = faces(&set, top);
        // θ = θmax and σ = 0.2.
        assert_eq!(f.len(), 2, "{f:?}");
        assert!(f.iter().any(|(v, _)| v[4] == Interval::ONE));
        assert!(f.iter().any(|(v, _)| v[5] == Interval::ONE));
        let d = improving_directions(&set, top);
        // ±φ, −θ, −σ.
        assert_eq!(d.len(), 4, "{d:?}");
        assert!(d.iter().all(|v| v[..3] == [Interval::ZERO; 3]));
    }
}
