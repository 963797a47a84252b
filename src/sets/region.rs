//! Planar workspace regions: disks, boxes and polygons, with their exact limits, and the
//! proofs of containment the region study needs ([`Region::certainly_contains`],
//! [`polygon_parity`], [`segment_misses_box`]).

use super::SetError;
use crate::arith::interval::Interval;
use crate::arith::quantity::{parse_quantity, Kind};
use crate::arith::scalar::Real;

/// A planar workspace region (metres). Every limit is a [`Real`]: an enclosure of the exact
/// value as written (`"0.1"` is not a double) and its nearest double. Maps select their nodes
/// with the doubles ([`Region::contains`], [`Region::bbox`]); the region study
/// (the region study) covers the exact region ([`Region::enclosure`]) and takes lower
/// bounds only at points certainly inside it ([`Region::certainly_contains`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Region {
    /// The disk of radius `r` about `(cx, cy)`.
    Disk {
        /// Radius.
        r: Real,
        /// Centre x.
        cx: Real,
        /// Centre y.
        cy: Real,
    },
    /// The box `[x0, x1] × [y0, y1]`.
    Rect {
        /// Lower x.
        x0: Real,
        /// Upper x.
        x1: Real,
        /// Lower y.
        y0: Real,
        /// Upper y.
        y1: Real,
    },
    /// A simple polygon (vertices in order; closed implicitly).
    Polygon(Vec<[Real; 2]>),
}

impl Region {
    /// Parses `disk:R[@x,y]`, `box:x0,x1,y0,y1` or `polygon:x,y;x,y;...` (lengths with
    /// optional units: `0.245`, `245mm`).
    pub fn parse(text: &str) -> Result<Region, SetError> {
        let t = text.trim();
        let bad = |m: String| SetError::Spec(format!("{t:?}: {m}"));
        let len = |s: &str| -> Result<Real, SetError> {
            parse_quantity(s.trim(), Kind::Length).map_err(|e| bad(e.to_string()))
        };
        let (kind, rest) = t.split_once(':').ok_or_else(|| {
            bad("expected disk:R[@x,y], box:x0,x1,y0,y1 or polygon:x,y;...".into())
        })?;
        let region = match kind.trim() {
            "disk" => {
                let (r, c) = match rest.split_once('@') {
                    Some((r, c)) => (r, Some(c)),
                    None => (rest, None),
                };
                let r = len(r)?;
                let (cx, cy) = match c {
                    None => (Real::from_f64(0.0), Real::from_f64(0.0)),
                    Some(c) => {
                        let v: Vec<&str> = c.split(',').collect();
                        if v.len() != 2 {
                            return Err(bad("the centre is x,y".into()));
                        }
                        (len(v[0])?, len(v[1])?)
                    }
                };
                if !(r.iv.inf() > 0.0) {
                    return Err(bad("the radius must be positive".into()));
                }
                Region::Disk { r, cx, cy }
            }
            "box" => {
                let v = rest.split(',').map(len).collect::<Result<Vec<_>, _>>()?;
                if v.len() != 4 {
                    return Err(bad("expected box:x0,x1,y0,y1".into()));
                }
                // Certainly ordered (the exact values, not only their doubles).
                if !(v[0].iv.sup() < v[1].iv.inf() && v[2].iv.sup() < v[3].iv.inf()) {
                    return Err(bad("expected x0 < x1 and y0 < y1".into()));
                }
                Region::Rect {
                    x0: v[0],
                    x1: v[1],
                    y0: v[2],
                    y1: v[3],
                }
            }
            "polygon" => {
                let mut pts = Vec::new();
                for p in rest.split(';').filter(|s| !s.trim().is_empty()) {
                    let v: Vec<&str> = p.split(',').collect();
                    if v.len() != 2 {
                        return Err(bad(format!("vertex {p:?} is not x,y")));
                    }
                    pts.push([len(v[0])?, len(v[1])?]);
                }
                if pts.len() < 3 {
                    return Err(bad("a polygon needs at least 3 vertices".into()));
                }
                let (b0, b1) = bbox_of(&pts, |r| r.f, |r| r.f);
                if !(b0[0] < b1[0] && b0[1] < b1[1]) {
                    return Err(bad("the polygon is degenerate".into()));
                }
                Region::Polygon(pts)
            }
            k => {
                // The kinds are few and short: one or two edits away is a slip (`disc`).
                let near = ["disk", "box", "polygon"]
                    .into_iter()
                    .filter(|n| strsim::levenshtein(&k.to_ascii_lowercase(), n) <= 2)
                    .min_by_key(|n| strsim::levenshtein(&k.to_ascii_lowercase(), n));
                let hint = near.map_or(String::new(), |n| format!(": did you mean {n}?"));
                return Err(bad(format!(
                    "unknown region kind {k:?}{hint} (expected disk:R[@x,y], box:x0,x1,y0,y1 \
                     or polygon:x,y;...)"
                )));
            }
        };
        let (lo, hi) = region.enclosure();
        if !(lo.iter().chain(&hi).all(|v| v.is_finite())) {
            return Err(bad("coordinates must be finite".into()));
        }
        Ok(region)
    }

    /// The canonical text (SI, the round-trip text of each limit's nearest double):
    /// `Region::parse(r.text())` has the same doubles, and is `r` when every limit was
    /// written as the shortest text of its double (as `text` writes it).
    pub fn text(&self) -> String {
        match self {
            Region::Disk { r, cx, cy } if cx.f == 0.0 && cy.f == 0.0 => format!("disk:{:?}", r.f),
            Region::Disk { r, cx, cy } => format!("disk:{:?}@{:?},{:?}", r.f, cx.f, cy.f),
            Region::Rect { x0, x1, y0, y1 } => {
                format!("box:{:?},{:?},{:?},{:?}", x0.f, x1.f, y0.f, y1.f)
            }
            Region::Polygon(p) => {
                let v: Vec<String> = p
                    .iter()
                    .map(|[x, y]| format!("{:?},{:?}", x.f, y.f))
                    .collect();
                format!("polygon:{}", v.join(";"))
            }
        }
    }

    /// The bounding box `([x0, y0], [x1, y1])` of the limits' nearest doubles (the map's
    /// grid).
    pub fn bbox(&self) -> ([f64; 2], [f64; 2]) {
        match self {
            Region::Disk { r, cx, cy } => ([cx.f - r.f, cy.f - r.f], [cx.f + r.f, cy.f + r.f]),
            Region::Rect { x0, x1, y0, y1 } => ([x0.f, y0.f], [x1.f, y1.f]),
            Region::Polygon(p) => bbox_of(p, |r| r.f, |r| r.f),
        }
    }

    /// A box `([x0, y0], [x1, y1])` containing the exact region (rounded outward).
    pub fn enclosure(&self) -> ([f64; 2], [f64; 2]) {
        match self {
            Region::Disk { r, cx, cy } => {
                let (x, y) = (cx.iv - r.iv, cy.iv - r.iv);
                let (u, v) = (cx.iv + r.iv, cy.iv + r.iv);
                ([x.inf(), y.inf()], [u.sup(), v.sup()])
            }
            Region::Rect { x0, x1, y0, y1 } => {
                ([x0.iv.inf(), y0.iv.inf()], [x1.iv.sup(), y1.iv.sup()])
            }
            Region::Polygon(p) => bbox_of(p, |r| r.iv.inf(), |r| r.iv.sup()),
        }
    }

    /// Whether `(x, y)` is in the region (closed; a float test on the nearest doubles that
    /// only selects map nodes).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match self {
            Region::Disk { r, cx, cy } => (x - cx.f).powi(2) + (y - cy.f).powi(2) <= r.f * r.f,
            Region::Rect { x0, x1, y0, y1 } => x0.f <= x && x <= x1.f && y0.f <= y && y <= y1.f,
            Region::Polygon(p) => {
                let p: Vec<[f64; 2]> = p.iter().map(|v| v.map(|r| r.f)).collect();
                in_polygon(&p, x, y)
            }
        }
    }

    /// The exact vertices of the region (polygon vertices, box corners; none for a disk):
    /// points of the closed region.
    pub fn vertices(&self) -> Vec<[Real; 2]> {
        match self {
            Region::Disk { .. } => Vec::new(),
            Region::Rect { x0, x1, y0, y1 } => vec![[*x0, *y0], [*x1, *y0], [*x1, *y1], [*x0, *y1]],
            Region::Polygon(p) => p.clone(),
        }
    }

    /// Whether the point `(x, y)` (doubles, exactly) certainly lies in the exact region:
    /// decided in interval arithmetic on the limits' enclosures, `false` when unsure. A
    /// `true` is a proof (lower bounds are taken only at such points).
    pub fn certainly_contains(&self, x: f64, y: f64) -> bool {
        let (px, py) = (Interval::point(x), Interval::point(y));
        match self {
            Region::Disk { r, cx, cy } => {
                let d2 = (px - cx.iv).sqr() + (py - cy.iv).sqr();
                d2.certainly_below(r.iv.sqr().inf())
            }
            Region::Rect { x0, x1, y0, y1 } => {
                x0.iv.sup() <= x && x <= x1.iv.inf() && y0.iv.sup() <= y && y <= y1.iv.inf()
            }
            Region::Polygon(p) => polygon_parity(p, x, y) == Some(true),
        }
    }
}

impl Region {
    /// Whether the box `[lo, hi]` certainly lies in the exact region (decided in interval
    /// arithmetic on the limits' enclosures, `false` when unsure).
    pub fn certainly_contains_box(&self, lo: [f64; 2], hi: [f64; 2]) -> bool {
        if !(lo[0] <= hi[0] && lo[1] <= hi[1]) {
            return false;
        }
        match self {
            Region::Disk { r, cx, cy } => {
                // The farthest point of the box from the centre.
                let far = |c: Interval, l: f64, h: f64| {
                    (Interval::point(l) - c)
                        .abs()
                        .max((Interval::point(h) - c).abs())
                };
                let d2 = far(cx.iv, lo[0], hi[0]).sqr() + far(cy.iv, lo[1], hi[1]).sqr();
                d2.certainly_below(r.iv.sqr().inf())
            }
            Region::Rect { x0, x1, y0, y1 } => {
                x0.iv.sup() <= lo[0]
                    && hi[0] <= x1.iv.inf()
                    && y0.iv.sup() <= lo[1]
                    && hi[1] <= y1.iv.inf()
            }
            Region::Polygon(p) => {
                // No edge meets the box, and a point of it is inside.
                (0..p.len()).all(|k| segment_misses_box(p[k], p[(k + 1) % p.len()], lo, hi))
                    && polygon_parity(p, lo[0], lo[1]) == Some(true)
            }
        }
    }
}

fn bbox_of<T>(
    p: &[[T; 2]],
    lo_of: impl Fn(&T) -> f64,
    hi_of: impl Fn(&T) -> f64,
) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for v in p {
        for k in 0..2 {
            lo[k] = lo[k].min(lo_of(&v[k]));
            hi[k] = hi[k].max(hi_of(&v[k]));
        }
    }
    (lo, hi)
}

/// Point in polygon: on an edge (to a relative 1e-12 of the size) counts as inside, else the
/// even-odd rule (a float test: map nodes only).
fn in_polygon(p: &[[f64; 2]], x: f64, y: f64) -> bool {
    let (lo, hi) = bbox_of(p, |v| *v, |v| *v);
    let tol = 1e-12 * (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let mut inside = false;
    for k in 0..p.len() {
        let [ax, ay] = p[k];
        let [bx, by] = p[(k + 1) % p.len()];
        let (dx, dy) = (bx - ax, by - ay);
        let l2 = dx * dx + dy * dy;
        let s = (((x - ax) * dx + (y - ay) * dy) / l2).clamp(0.0, 1.0);
        if (x - ax - s * dx).hypot(y - ay - s * dy) <= tol {
            return true;
        }
        if (ay > y) != (by > y) && x < ax + (y - ay) / (by - ay) * dx {
            inside = !inside;
        }
    }
    inside
}

/// The even-odd rule for the exact polygon and the point `(x, y)` (doubles, exactly), every
/// decision proved in interval arithmetic on the vertices' enclosures: `Some(inside)` when
/// every decision is certain, `None` when one is not. A ray to the right of the point crosses
/// the edge `ab` when `(a_y > y) ≠ (b_y > y)` and the point is left of the edge, i.e. when
/// `(b_x − a_x)(y − a_y) − (x − a_x)(b_y − a_y)` has the sign of `b_y − a_y`. With every
/// decision exact, the parity is the exact even-odd rule (for a point on the boundary either
/// answer is a point of the closed polygon, or, when an edge through it is crossed, `None`).
pub(crate) fn polygon_parity(p: &[[Real; 2]], x: f64, y: f64) -> Option<bool> {
    let (px, py) = (Interval::point(x), Interval::point(y));
    // `Some(v > y)` when certain.
    let above = |v: Interval| {
        if v.inf() > y {
            Some(true)
        } else if v.sup() <= y {
            Some(false)
        } else {
            None
        }
    };
    let mut inside = false;
    for k in 0..p.len() {
        let [ax, ay] = p[k].map(|r| r.iv);
        let [bx, by] = p[(k + 1) % p.len()].map(|r| r.iv);
        let (a_up, b_up) = (above(ay)?, above(by)?);
        if a_up == b_up {
            continue;
        }
        let cross = (bx - ax) * (py - ay) - (px - ax) * (by - ay);
        // `b` above `y` and `a` not: `b_y − a_y > 0` (and the reverse).
        let crosses = if cross.certainly_positive() {
            b_up
        } else if cross.certainly_negative() {
            a_up
        } else {
            return None;
        };
        if crosses {
            inside = !inside;
        }
    }
    Some(inside)
}

/// Whether the segment between the exact points `a` and `b` certainly misses the box
/// `[l, h]` (a separating axis proved in interval arithmetic; `false` when unsure).
pub(crate) fn segment_misses_box(a: [Real; 2], b: [Real; 2], l: [f64; 2], h: [f64; 2]) -> bool {
    let (a, b) = (a.map(|r| r.iv), b.map(|r| r.iv));
    for k in 0..2 {
        if (a[k].sup() < l[k] && b[k].sup() < l[k]) || (a[k].inf() > h[k] && b[k].inf() > h[k]) {
            return true;
        }
    }
    // The line through `a` and `b`: every corner of the box strictly on one side.
    let d = [b[0] - a[0], b[1] - a[1]];
    let side =
        |c: [f64; 2]| d[0] * (Interval::point(c[1]) - a[1]) - d[1] * (Interval::point(c[0]) - a[0]);
    let corners = [l, [h[0], l[1]], h, [l[0], h[1]]].map(side);
    corners.iter().all(|s| s.certainly_positive()) || corners.iter().all(|s| s.certainly_negative())
}
