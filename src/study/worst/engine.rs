//! The engine behind [`super::certify_worst`]: branch and bound over cells of nominal poses.
//!
//! # Why a wide-pose certificate is sound
//! A cell is a box `P` of nominal poses (for paths: the box hull of a sub-segment). Its
//! single-pose certificate is made with the pose coordinates given as [`Real`]s whose
//! enclosures `iv` are the whole cell (`f`, the estimate, its midpoint). Every model computes
//! its nominal data with `B::real(pose[k])`, so `Problem::nom_i` then holds interval nominal
//! data containing the nominal data of *every* pose of the cell (each field enclosed on its
//! own: the combinations allowed are a superset of the true ones, which only widens).
//! Every proving step of the single-pose machinery evaluates in intervals from `nom_i`:
//! - the parametric Krawczyk test (`problem/`) then proves, for every parameter in the
//!   boxes (joint offsets *and* nominal data), a unique solution in `X`; `δ = 0` solves
//!   `G(δ, 0) = 0` for every nominal pose (the residual is written in increments), so the
//!   anchor argument is unchanged; the gluing of pieces and the validity conditions are
//!   interval evaluations over `X × T` with `nom_i`, uniform over the cell;
//! - the enclosures of sub-boxes and points (`enclose_with`: `δ̃ − C·G(δ̃, t) + E·[−ρ, ρ]`),
//!   the Jacobians `dδ/dt`, the second derivatives: intervals from `nom_i`, with floats
//!   (`nom_f`, `centre_f`, the preconditioners) only choosing centres and preconditioners,
//!   which any value makes valid;
//! - the fast path (`fastpath/`) is not used for cells (a short branch and bound is cheaper
//!   there, see `certify_cell`); the argument for it, should it be used again: its monotone,
//!   signed, line-lemma and convexity tests are sign tests of interval enclosures over the
//!   cells of the joint box, hence uniform over the poses; the mean-value corner bounds use
//!   `δ(0) = 0` (true at every pose); the "irrelevant cell" test compares with a verified
//!   corner's lower end, a uniform lower bound; so for every pose of the cell the maximum is
//!   at a corner, and the largest upper end of the verified corner enclosures bounds it;
//! - the branch and bound (`bnb.rs`): its upper bounds are natural and mean-value interval
//!   forms; its pruning compares with `best_l`, the lower end of a merit enclosure at a point
//!   `t_w`, which with `nom_i` is a lower bound of the merit at `t_w` for every pose of the
//!   cell (so pruning a node whose upper is below it loses nothing at any pose), and the
//!   final upper is at least `best_l`.
//!
//! The measures are functions of the increment `δ` alone, so a cell's `upper` bounds the
//! error at every nominal pose of the cell and every joint error. Its `lower` and witnesses
//! are *not* lower bounds at a single pose (they are uniform bounds, or midpoint estimates):
//! lower bounds come only from ordinary point certificates at poses inside the set.
//!
//! # The set as written
//! Every limit of the set is an enclosure of its exact value: the starting cells cover the
//! enclosures (rounded outward) and a cell is dropped only when it certainly misses the exact
//! region (`outside_region`), so the cells cover the set. A point certificate is made only
//! at a pose proved to lie in the exact set (`in_set`: interval arithmetic on the limits'
//! enclosures with the candidate as doubles, e.g. the even-odd rule with every decision
//! certain for polygons), or at the enclosure of one exact pose of the set (a path's point
//! `v_s + f·(v_s+1 − v_s)` for the double `f`, a vertex, a single orientation that is not a
//! double, a polygon vertex or box corner): its lower bound holds at every pose of the
//! enclosure, that exact pose included (the same argument as for cells). A candidate not
//! proved inside is skipped.
//!
//! Not relied upon: the float estimates `Problem::q0`, `nom_f`, `corner_estimate`, the
//! direction diagnostic (reported by single-pose certificates, not used here).
//! One caveat found in the audit (not exercised by the built-ins): the 3-RRR model reduces a
//! joint angle into `(−π, π]` with the turn count of the enclosure's midpoint; over a wide
//! cell whose joint enclosure straddles `±π`, a stroke check could then see a joint value
//! shifted by `2π` for part of the cell. Strokes of revolute joints far from `±π` (as
//! written by designers) are unaffected.
//!
//! # The search
//! Cells are split at the midpoint of their widest scaled coordinate (lengths divided by
//! [`LENGTH_SCALE`], angles in radians, path fractions as they are). Each round takes the
//! [`BATCH`] open cells of largest relative excess `(upper − lower/(1 − gap))/upper` over
//! every measure, splits them, certifies the children (in parallel; results are collected in
//! order, so the run is deterministic given the cell budget) and certifies a point pose in
//! every child that is still open (lower bounds and witnesses). A child's upper is the
//! smaller of its own and its parent's. A cell whose certificate fails is split down to
//! [`FAIL_DEPTH`] halvings of the widest starting coordinate; then it is reported failed.

use std::time::Instant;

use rayon::prelude::*;

use super::{
    FailedPart, PathPosition, WorstError, WorstMeasure, WorstReport, WorstSpec, WorstWitness,
};
use crate::arith::interval::Interval;
use crate::arith::scalar::Real;
use crate::certify::robots::{Kinematics, Robot};
use crate::certify::{certify_pose, Method, Request};
use crate::model::measure::Measure;
use crate::model::{Model, PoseError};
use crate::sets::{polygon_parity, segment_misses_box, PoseSet, Region};
use crate::solve::bnb::{maximise, Options, Status};
use crate::solve::problem::{Problem, SetupError};

/// The length that counts as one radian when choosing the coordinate to split (m).
pub const LENGTH_SCALE: f64 = 0.1;
/// Cells split per round.
pub const BATCH: usize = 32;
/// How many halvings (of the widest starting scaled width) a failing cell is split before it
/// is reported as failed.
pub const FAIL_DEPTH: i32 = 10;
/// Branch-and-bound nodes per measure for one cell certificate; its upper is sound whatever
/// the budget. Measured (2026-12-21, 3-RPR disk 0.05 m and a path, gaps 0.1 to 1e-5): 20 to
/// 400 nodes give the same cells and bounds; 50 keeps a margin, 8 is worse.
const CELL_BOXES: usize = 50;
/// Branch-and-bound nodes per measure of a point certificate (lower bounds).
const POINT_BOXES: usize = 20_000;

/// A cell of nominal poses.
#[derive(Clone, Debug)]
struct Cell {
    /// The pose box (SI), containing every nominal pose of the cell.
    lo: [f64; 3],
    hi: [f64; 3],
    /// For paths: the segment and the fraction range.
    seg: Option<(usize, [f64; 2])>,
    /// Upper bound per measure (`None`: not proved).
    upper: Option<Vec<f64>>,
    /// Why the certificate failed.
    reason: Option<String>,
}

/// Lower bound, witness pose (the pose certified), offsets and path position of one measure.
type Best = Option<(f64, [Real; 3], [f64; 3], Option<PathPosition>)>;

/// Per measure, a point certificate's lower bound and its joint offsets.
type PointLowers = Vec<Option<(f64, [f64; 3])>>;

/// An evaluated cell: the cell (with its upper bounds), the point lowers at its candidate pose
/// and that pose (with its path position).
type Evaluated = (Cell, PointLowers, Option<([Real; 3], Option<PathPosition>)>);

/// The result of a cell certificate.
enum CellCert {
    Upper(Vec<f64>),
    Failed(String),
}

/// Runs the study (see the module documentation).
pub(super) fn run(robot: &Robot, spec: &WorstSpec) -> Result<WorstReport, WorstError> {
    match robot.kinematics() {
        Kinematics::Rpr3(m) => run_model(m, robot, spec),
        Kinematics::Rpr3Prismatic(m) => run_model(m, robot, spec),
        Kinematics::Prr3(m) => run_model(m, robot, spec),
        Kinematics::Rrr3(m) => run_model(m, robot, spec),
        Kinematics::Srrr3(m) => run_model(m, robot, spec),
        Kinematics::GoughStewart(_) => Err(WorstError::Robot(format!(
            "robot {}: worst-case studies are for the planar and spherical families (three \
             joints) for now",
            robot.name()
        ))),
    }
}

/// The measures selected by the spec, in the model's order.
fn selected(
    all: &'static [Measure],
    keys: &Option<Vec<String>>,
) -> Result<Vec<Measure>, WorstError> {
    match keys {
        None => Ok(all.to_vec()),
        Some(keys) => {
            for k in keys {
                if !all.iter().any(|m| m.key() == k) {
                    let known: Vec<&str> = all.iter().map(|m| m.key()).collect();
                    return Err(WorstError::Spec(format!(
                        "unknown measure {k:?} (this robot has {})",
                        known.join(", ")
                    )));
                }
            }
            Ok(all
                .iter()
                .filter(|m| keys.iter().any(|k| k == m.key()))
                .copied()
                .collect())
        }
    }
}

fn check_spec(robot: &Robot, spec: &WorstSpec) -> Result<(), WorstError> {
    if !(spec.gap > 0.0 && spec.gap < 1.0) {
        return Err(WorstError::Spec(format!(
            "gap must be in (0, 1), got {}",
            spec.gap
        )));
    }
    for (joint, e) in spec.eps.iter().enumerate() {
        if !(e.f > 0.0 && e.f.is_finite() && e.iv.inf() > 0.0 && e.iv.sup().is_finite()) {
            return Err(WorstError::Spec(format!(
                "eps for joint {} must be a positive finite number, got {}",
                joint + 1,
                e.f
            )));
        }
    }
    let angles = robot.pose_is_angle();
    let fin = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let fin_r = |v: &[Real]| v.iter().all(|x| x.iv.is_bounded_nonempty());
    // Not certainly reversed (an empty range); the cells cover `[a.inf, b.sup]`.
    let range = |r: &[Real; 2]| fin_r(r) && r[0].iv.inf() <= r[1].iv.sup();
    match &spec.set {
        PoseSet::Planar { region, phi } => {
            if angles != [false, false, true] {
                return Err(WorstError::Robot(format!(
                    "robot {} is not planar: a planar region does not apply",
                    robot.name()
                )));
            }
            let (lo, hi) = region.enclosure();
            if !(fin(&lo) && fin(&hi) && range(phi)) {
                return Err(WorstError::Spec("the region and phi must be finite".into()));
            }
        }
        PoseSet::Polar { theta_max, sigma } => {
            if angles != [true, true, true] {
                return Err(WorstError::Robot(format!(
                    "robot {} is not spherical: a Tilt-and-Torsion set does not apply",
                    robot.name()
                )));
            }
            if !(theta_max.iv.inf() > 0.0
                && theta_max.iv.sup() < std::f64::consts::PI
                && range(sigma))
            {
                return Err(WorstError::Spec(
                    "theta_max must be in (0, π) and sigma a finite range a ≤ b".into(),
                ));
            }
        }
        PoseSet::Path { vertices } => {
            if vertices.len() < 2 {
                return Err(WorstError::Spec(
                    "a path needs at least two vertices".into(),
                ));
            }
            if let Some(i) = vertices.iter().position(|v| !fin_r(v)) {
                return Err(WorstError::Spec(format!(
                    "path vertex {} is not finite",
                    i + 1
                )));
            }
        }
    }
    Ok(())
}

/// Scaled widths of a cell (see [`LENGTH_SCALE`]); for paths, the fraction width.
fn scaled_widths(set: &PoseSet, c: &Cell, angles: [bool; 3]) -> [f64; 3] {
    if let Some((_, s)) = c.seg {
        return [s[1] - s[0], 0.0, 0.0];
    }
    let _ = set;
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
fn path_box(v: &[[Real; 3]], seg: usize, s: [f64; 2]) -> ([f64; 3], [f64; 3]) {
    let (a, b) = (v[seg], v[seg + 1]);
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for k in 0..3 {
        let (ai, bi) = (a[k].iv, b[k].iv);
        let at = |t: f64| ai + Interval::point(t) * (bi - ai);
        let h = at(s[0]).hull(at(s[1]));
        lo[k] = h.inf();
        hi[k] = h.sup();
    }
    (lo, hi)
}

/// The exact point `v_seg + s·(v_seg+1 − v_seg)` of the path (exact vertices, the double
/// `s`), as enclosures (the vertices themselves at `s = 0` and `1`) with doubles near it.
pub(super) fn path_point(v: &[[Real; 3]], seg: usize, s: f64) -> [Real; 3] {
    if s == 0.0 {
        return v[seg];
    }
    if s == 1.0 {
        return v[seg + 1];
    }
    std::array::from_fn(|k| {
        let (a, b) = (v[seg][k], v[seg + 1][k]);
        let iv = a.iv + Interval::point(s) * (b.iv - a.iv);
        let e = a.f + s * (b.f - a.f);
        let f = if iv.is_bounded_nonempty() {
            e.clamp(iv.inf(), iv.sup())
        } else {
            e
        };
        Real { iv, f }
    })
}

/// Whether the box certainly misses the exact region (decided in interval arithmetic on the
/// limits' enclosures; `false` when unsure), so that dropping it loses no pose of the set.
fn outside_region(region: &Region, lo: [f64; 2], hi: [f64; 2]) -> bool {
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

/// The pose to certify for the double pose `p`, when `p` is proved to lie in the exact set
/// (interval arithmetic on the limits' enclosures): `p` itself, except that a coordinate whose
/// range is a single value (`phi[0] == phi[1]`, `sigma[0] == sigma[1]`) that `p` does not
/// certainly equal is that value (its enclosure). `None` when not proved (and for paths: their
/// points come from [`path_point`]).
fn in_set(set: &PoseSet, p: &[f64; 3]) -> Option<[Real; 3]> {
    let within = |x: f64, r: &[Real; 2]| -> Option<Real> {
        if r[0].iv.sup() <= x && x <= r[1].iv.inf() {
            Some(Real::from_f64(x))
        } else if r[0] == r[1] {
            Some(r[0])
        } else {
            None
        }
    };
    match set {
        PoseSet::Planar { region, phi } => {
            if !region.certainly_contains(p[0], p[1]) {
                return None;
            }
            Some([
                Real::from_f64(p[0]),
                Real::from_f64(p[1]),
                within(p[2], phi)?,
            ])
        }
        PoseSet::Polar { theta_max, sigma } => {
            // The azimuth in [0, 2π) (the double τ is below 2π), the tilt in [0, θ_max].
            let ok = (0.0..=std::f64::consts::TAU).contains(&p[0])
                && (0.0..=theta_max.iv.inf()).contains(&p[1]);
            if !ok {
                return None;
            }
            Some([
                Real::from_f64(p[0]),
                Real::from_f64(p[1]),
                within(p[2], sigma)?,
            ])
        }
        PoseSet::Path { .. } => None,
    }
}

/// A pose of the set inside the cell (its centre, or for a disk cut by the boundary the
/// nearest point of the disk, when proved inside the set: [`in_set`]; for paths the exact
/// point at the middle fraction), as the pose to certify, with its path position; `None`
/// when none is found.
fn candidate(set: &PoseSet, c: &Cell) -> Option<([Real; 3], Option<PathPosition>)> {
    if let (PoseSet::Path { vertices }, Some((seg, s))) = (set, c.seg) {
        let f = 0.5 * (s[0] + s[1]);
        return Some((
            path_point(vertices, seg, f),
            Some(PathPosition {
                segment: seg,
                fraction: f,
            }),
        ));
    }
    let mid: [f64; 3] = std::array::from_fn(|k| 0.5 * (c.lo[k] + c.hi[k]));
    if let Some(p) = in_set(set, &mid) {
        return Some((p, None));
    }
    if let PoseSet::Planar {
        region: Region::Disk { r, cx, cy },
        ..
    } = set
    {
        let (dx, dy) = (mid[0] - cx.f, mid[1] - cy.f);
        let n = dx.hypot(dy);
        if n > 0.0 {
            let k = r.f * (1.0 - 1e-9) / n;
            let p = [cx.f + dx * k, cy.f + dy * k, mid[2]];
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

/// The starting cells.
fn initial_cells(set: &PoseSet) -> Vec<Cell> {
    let cell = |lo: [f64; 3], hi: [f64; 3]| Cell {
        lo,
        hi,
        seg: None,
        upper: None,
        reason: None,
    };
    let grid = |lo: [f64; 3], hi: [f64; 3], n: [usize; 3]| -> Vec<Cell> {
        let mut out = Vec::new();
        let at = |k: usize, j: usize| {
            if j == 0 {
                lo[k]
            } else if j == n[k] {
                hi[k]
            } else {
                lo[k] + (hi[k] - lo[k]) * j as f64 / n[k] as f64
            }
        };
        for i in 0..n[0] {
            for j in 0..n[1] {
                for l in 0..n[2] {
                    out.push(cell(
                        [at(0, i), at(1, j), at(2, l)],
                        [at(0, i + 1), at(1, j + 1), at(2, l + 1)],
                    ));
                }
            }
        }
        out
    };
    match set {
        PoseSet::Planar { region, phi } => {
            // Outward: the cells cover the exact region and range.
            let (lo, hi) = region.enclosure();
            let (p0, p1) = (phi[0].iv.inf(), phi[1].iv.sup());
            let nphi = if phi[0] != phi[1] && p1 > p0 { 2 } else { 1 };
            grid([lo[0], lo[1], p0], [hi[0], hi[1], p1], [4, 4, nphi])
                .into_iter()
                .filter(|c| !outside_region(region, [c.lo[0], c.lo[1]], [c.hi[0], c.hi[1]]))
                .collect()
        }
        PoseSet::Polar { theta_max, sigma } => {
            let (s0, s1) = (sigma[0].iv.inf(), sigma[1].iv.sup());
            let ns = if sigma[0] != sigma[1] && s1 > s0 {
                2
            } else {
                1
            };
            grid(
                [0.0, 0.0, s0],
                // φ over [0, 2π] (the double after τ: the double τ is below 2π); outward.
                [std::f64::consts::TAU.next_up(), theta_max.iv.sup(), s1],
                [8, 2, ns],
            )
        }
        PoseSet::Path { vertices } => (0..vertices.len() - 1)
            .map(|seg| {
                let s = [0.0, 1.0];
                let (lo, hi) = path_box(vertices, seg, s);
                Cell {
                    lo,
                    hi,
                    seg: Some((seg, s)),
                    upper: None,
                    reason: None,
                }
            })
            .collect(),
    }
}

/// The two halves of a cell along its widest scaled coordinate (those certainly outside the
/// set dropped).
fn split(set: &PoseSet, c: &Cell, angles: [bool; 3]) -> Vec<Cell> {
    let mut out = Vec::with_capacity(2);
    if let (PoseSet::Path { vertices }, Some((seg, s))) = (set, c.seg) {
        let m = 0.5 * (s[0] + s[1]);
        for h in [[s[0], m], [m, s[1]]] {
            let (lo, hi) = path_box(vertices, seg, h);
            out.push(Cell {
                lo,
                hi,
                seg: Some((seg, h)),
                upper: c.upper.clone(),
                reason: None,
            });
        }
        return out;
    }
    let w = scaled_widths(set, c, angles);
    let k = (0..3).fold(0, |b, k| if w[k] > w[b] { k } else { b });
    let m = 0.5 * (c.lo[k] + c.hi[k]);
    for half in 0..2 {
        let (mut lo, mut hi) = (c.lo, c.hi);
        if half == 0 {
            hi[k] = m;
        } else {
            lo[k] = m;
        }
        if let PoseSet::Planar { region, .. } = set {
            if outside_region(region, [lo[0], lo[1]], [hi[0], hi[1]]) {
                continue;
            }
        }
        out.push(Cell {
            lo,
            hi,
            seg: None,
            upper: c.upper.clone(),
            reason: None,
        });
    }
    out
}

/// The certificate of a cell: an upper bound per measure valid at every nominal pose of the
/// cell (see the module documentation), or why it failed.
fn certify_cell<M: Model<3>>(
    model: &M,
    c: &Cell,
    eps: &[Real; 3],
    measures: &[Measure],
    gap: f64,
) -> CellCert {
    let pose: [Real; 3] = std::array::from_fn(|k| match Interval::new(c.lo[k], c.hi[k]) {
        Some(iv) => Real { iv, f: iv.mid() },
        None => Real::from_f64(f64::NAN),
    });
    let p = match Problem::new(model, &pose, eps) {
        Ok(p) => p,
        Err(SetupError::Pose(e)) => {
            return CellCert::Failed(match e {
                PoseError::Unreachable(w) => format!("some poses may be unreachable: {w}"),
                PoseError::Singular(w) => format!("a singularity may be within the cell: {w}"),
                PoseError::NotFinite { .. } => e.to_string(),
            })
        }
        Err(e) => return CellCert::Failed(e.to_string()),
    };
    if let Err(why) = &p.root {
        return CellCert::Failed(why.clone());
    }
    let opts = Options {
        rel_tol: gap / 4.0,
        max_boxes: CELL_BOXES,
        direction_diagnostic: false,
        ..Options::default()
    };
    // A short branch and bound, no fast path: over a cell of poses the fast path's sign tests
    // mostly fail after most of their work, and where they succeed the bound is the same
    // (measured: identical cells and bounds, 1.7–4× less time; see CELL_BOXES).
    let mut out = Vec::with_capacity(measures.len());
    for m in measures {
        let b = maximise(&p, *m, &opts);
        if b.status == Status::NotCertified || !b.upper.is_finite() {
            return CellCert::Failed(
                b.reason
                    .unwrap_or_else(|| "the branch and bound proved no bound".into()),
            );
        }
        out.push(b.upper);
    }
    CellCert::Upper(out)
}

/// The certificate of one cell of nominal poses `[lo, hi]` (SI, per pose coordinate): per
/// measure of the robot (report order), an upper bound of the error valid at every nominal
/// pose of the cell and every joint error (see the module documentation), or why it could
/// not be proved. For tests and studies of the wide-pose argument.
pub fn cell_upper(
    robot: &Robot,
    lo: [f64; 3],
    hi: [f64; 3],
    eps: &[Real; 3],
    gap: f64,
) -> Result<Vec<f64>, String> {
    fn go<M: Model<3>>(m: &M, c: &Cell, eps: &[Real; 3], gap: f64) -> Result<Vec<f64>, String> {
        match certify_cell(m, c, eps, m.measures(), gap) {
            CellCert::Upper(u) => Ok(u),
            CellCert::Failed(why) => Err(why),
        }
    }
    if (0..3).any(|k| !(lo[k] <= hi[k])) {
        return Err("expected lo ≤ hi in every coordinate".into());
    }
    let c = Cell {
        lo,
        hi,
        seg: None,
        upper: None,
        reason: None,
    };
    match robot.kinematics() {
        Kinematics::Rpr3(m) => go(m, &c, eps, gap),
        Kinematics::Rpr3Prismatic(m) => go(m, &c, eps, gap),
        Kinematics::Prr3(m) => go(m, &c, eps, gap),
        Kinematics::Rrr3(m) => go(m, &c, eps, gap),
        Kinematics::Srrr3(m) => go(m, &c, eps, gap),
        Kinematics::GoughStewart(_) => {
            Err("worst-case cells are for robots of three joints".into())
        }
    }
}

/// Point certificate at a pose of the set: per measure its verified lower bound and offsets.
fn certify_point<M: Model<3>>(
    model: &M,
    pose: [Real; 3],
    eps: &[Real; 3],
    measures: &[Measure],
    gap: f64,
) -> Vec<Option<(f64, [f64; 3])>> {
    let req = Request {
        pose,
        eps: *eps,
        options: Options {
            rel_tol: gap / 8.0,
            max_boxes: POINT_BOXES,
            direction_diagnostic: false,
            ..Options::default()
        },
        method: Method::Both,
        edges: None,
    };
    let Ok(rep) = certify_pose(model, &req) else {
        return vec![None; measures.len()];
    };
    measures
        .iter()
        .map(|m| {
            let r = rep.measure(m.key())?;
            if r.status == Status::NotCertified {
                return None;
            }
            let w = r.witness.as_ref()?;
            let l = r.lower?;
            Some((l, [w.offset[0], w.offset[1], w.offset[2]]))
        })
        .collect()
}

/// Whether a measure of a cell with upper bound `u` needs no more work: `u` meets the gap
/// against the measure's current lower bound, or (with a threshold) it is decided: `u` at
/// most the threshold, or the lower bound already above it.
fn measure_done(u: f64, lower: f64, gap: f64, threshold: Option<Interval>) -> bool {
    u <= lower / (1.0 - gap) || threshold.is_some_and(|t| u <= t.inf() || lower > t.sup())
}

/// The relative excess of a cell over the current lower bounds (`> 0`: still open).
fn excess(c: &Cell, lower: &[f64], top: &[f64], gap: f64, threshold: Option<Interval>) -> f64 {
    match &c.upper {
        None => f64::INFINITY,
        Some(u) => u
            .iter()
            .enumerate()
            .map(|(i, &u)| {
                let target = lower[i] / (1.0 - gap);
                if measure_done(u, lower[i], gap, threshold) {
                    f64::NEG_INFINITY
                } else {
                    (u - target) / top[i].max(f64::MIN_POSITIVE)
                }
            })
            .fold(f64::NEG_INFINITY, f64::max),
    }
}

/// What one study holds fixed while its cells are refined.
struct Study<'a, M: Model<3>> {
    model: &'a M,
    set: &'a PoseSet,
    eps: [Real; 3],
    measures: Vec<Measure>,
    gap: f64,
    threshold: Option<Interval>,
    angles: [bool; 3],
    /// The width below which a failing cell is reported as failed rather than split.
    min_width: f64,
}

impl<M: Model<3>> Study<'_, M> {
    /// The largest scaled width of a cell.
    fn width(&self, c: &Cell) -> f64 {
        scaled_widths(self.set, c, self.angles)
            .into_iter()
            .fold(0.0, f64::max)
    }

    /// Evaluates a batch of fresh cells: certificate, then a point certificate in the cells
    /// that are still open against `lower` (in parallel, results in order). `first`: the
    /// starting cells, where a point is always certified so that the report has a lower bound
    /// and a witness even when a threshold settles everything at once.
    fn evaluate(&self, batch: Vec<Cell>, lower: &[f64], first: bool) -> Vec<Evaluated> {
        let (model, eps, measures, gap) = (self.model, &self.eps, &self.measures, self.gap);
        batch
            .into_par_iter()
            .map(|mut c| {
                match certify_cell(model, &c, eps, measures, gap) {
                    CellCert::Upper(u) => {
                        let u: Vec<f64> = match &c.upper {
                            Some(parent) => u.iter().zip(parent).map(|(a, b)| a.min(*b)).collect(),
                            None => u,
                        };
                        c.upper = Some(u);
                        c.reason = None;
                    }
                    CellCert::Failed(why) => {
                        c.upper = None;
                        c.reason = Some(why);
                    }
                }
                let open = c.upper.as_ref().is_some_and(|u| {
                    u.iter()
                        .zip(lower)
                        .any(|(u, l)| !measure_done(*u, *l, gap, self.threshold))
                });
                let (pts, at) = match candidate(self.set, &c).filter(|_| open || first) {
                    Some((pose, along)) => (
                        certify_point(model, pose, eps, measures, gap),
                        Some((pose, along)),
                    ),
                    None => (vec![None; measures.len()], None),
                };
                (c, pts, at)
            })
            .collect()
    }

    /// The exact poses of the set certified beside the cells (often where the worst case
    /// is): a path's vertices; a region's vertices (polygon vertices, box corners) at the ends
    /// of the φ range, those only when both ends are certainly in order. Certified at their
    /// enclosures.
    fn exact_points(&self) -> Vec<([Real; 3], Option<PathPosition>)> {
        match self.set {
            PoseSet::Path { vertices } => (0..vertices.len())
                .map(|i| {
                    let (seg, f) = if i + 1 < vertices.len() {
                        (i, 0.0)
                    } else {
                        (i - 1, 1.0)
                    };
                    let along = PathPosition {
                        segment: seg,
                        fraction: f,
                    };
                    (path_point(vertices, seg, f), Some(along))
                })
                .collect(),
            PoseSet::Planar { region, phi } => {
                let ends: Vec<Real> = if phi[0] == phi[1] {
                    vec![phi[0]]
                } else if phi[0].iv.sup() <= phi[1].iv.inf() {
                    vec![phi[0], phi[1]]
                } else {
                    Vec::new()
                };
                region
                    .vertices()
                    .iter()
                    .flat_map(|v| ends.iter().map(move |p| ([v[0], v[1], *p], None)))
                    .collect()
            }
            PoseSet::Polar { .. } => Vec::new(),
        }
    }

    /// The parts of the set without a bound, with why (a cell still open when a budget ran
    /// out was not split to the smallest size).
    fn failed_parts(&self, unproved: &[&Cell], budget: &Option<String>) -> Vec<FailedPart> {
        unproved
            .iter()
            .map(|c| {
                let why = c.reason.clone().unwrap_or_else(|| "not proved".into());
                let small = self.width(c) <= self.min_width;
                FailedPart {
                    extent: std::array::from_fn(|k| [c.lo[k], c.hi[k]]),
                    along: c.seg,
                    reason: match (budget, small) {
                        (Some(b), false) => {
                            format!("{b} before this part could be split further: {why}")
                        }
                        _ => why,
                    },
                }
            })
            .collect()
    }
}

/// Keeps, per measure, the larger verified lower bound: `pts` at `pose`.
fn offer(best: &mut [Best], pts: PointLowers, pose: [Real; 3], along: &Option<PathPosition>) {
    for (i, p) in pts.into_iter().enumerate() {
        if let Some((l, t)) = p {
            if best[i].as_ref().is_none_or(|b| l > b.0) {
                best[i] = Some((l, pose, t, along.clone()));
            }
        }
    }
}

/// Takes the point certificates of evaluated cells into `best`; returns the cells.
fn absorb(results: Vec<Evaluated>, best: &mut [Best]) -> Vec<Cell> {
    let mut out = Vec::with_capacity(results.len());
    for (c, pts, at) in results {
        if let Some((pose, along)) = at {
            offer(best, pts, pose, &along);
        }
        out.push(c);
    }
    out
}

/// The current lower bound of each measure (0 before any).
fn lowers(best: &[Best]) -> Vec<f64> {
    best.iter()
        .map(|b| b.as_ref().map_or(0.0, |b| b.0))
        .collect()
}

/// The largest upper bound of each measure over the cells that have one.
fn tops<'a>(cells: impl Iterator<Item = &'a Cell>, nm: usize) -> Vec<f64> {
    let mut top = vec![0.0f64; nm];
    for c in cells {
        if let Some(u) = &c.upper {
            for i in 0..nm {
                top[i] = top[i].max(u[i]);
            }
        }
    }
    top
}

fn run_model<M: Model<3>>(
    model: &M,
    robot: &Robot,
    spec: &WorstSpec,
) -> Result<WorstReport, WorstError> {
    let start = Instant::now();
    check_spec(robot, spec)?;
    let measures = selected(model.measures(), &spec.measures)?;
    let nm = measures.len();
    let set = &spec.set;
    let (gap, threshold) = (spec.gap, spec.threshold);
    let max_cells = spec.options.max_boxes.max(1);
    let mut study = Study {
        model,
        set,
        eps: spec.eps,
        measures,
        gap,
        threshold,
        angles: model.pose_is_angle(),
        min_width: 0.0,
    };

    let mut best: Vec<Best> = vec![None; nm];
    let mut open: Vec<Cell> = initial_cells(set);
    let start_width = open.iter().map(|c| study.width(c)).fold(0.0, f64::max);
    study.min_width = start_width * 0.5f64.powi(FAIL_DEPTH);
    let study = study;
    let mut settled: Vec<Cell> = Vec::new();
    let mut failed: Vec<Cell> = Vec::new();
    let mut cells = 0usize;
    let mut budget: Option<String> = None;

    cells += open.len();
    let first = study.evaluate(std::mem::take(&mut open), &vec![0.0; nm], true);
    open = absorb(first, &mut best);
    let exact = study.exact_points();
    let pts: Vec<PointLowers> = exact
        .par_iter()
        .map(|(p, _)| certify_point(model, *p, &study.eps, &study.measures, gap))
        .collect();
    for ((pose, along), pt) in exact.iter().zip(pts) {
        offer(&mut best, pt, *pose, along);
    }

    loop {
        let lower = lowers(&best);
        // Failed cells at the smallest size leave the search.
        let (small_failed, rest): (Vec<Cell>, Vec<Cell>) = open
            .into_iter()
            .partition(|c| c.upper.is_none() && study.width(c) <= study.min_width);
        failed.extend(small_failed);
        open = rest;
        let top = tops(open.iter().chain(&settled), nm);
        // Settle the cells that meet the gap.
        let (done, rest): (Vec<Cell>, Vec<Cell>) = open
            .into_iter()
            .partition(|c| excess(c, &lower, &top, gap, threshold) == f64::NEG_INFINITY);
        settled.extend(done);
        open = rest;
        if open.is_empty() {
            break;
        }
        // Every measure proved above the threshold: decided, whatever the open cells hold.
        if threshold.is_some_and(|t| lower.iter().all(|l| *l > t.sup())) {
            break;
        }
        if cells >= max_cells {
            budget = Some(format!("cell budget of {max_cells} exhausted"));
            break;
        }
        if start.elapsed() >= spec.options.max_time {
            budget = Some(format!(
                "time budget of {:?} exhausted",
                spec.options.max_time
            ));
            break;
        }
        let mut order: Vec<(f64, usize)> = open
            .iter()
            .enumerate()
            .map(|(i, c)| (excess(c, &lower, &top, gap, threshold), i))
            .collect();
        order.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let take = BATCH
            .min(order.len())
            .min((max_cells - cells).div_ceil(2).max(1));
        let mut chosen: Vec<usize> = order[..take].iter().map(|x| x.1).collect();
        chosen.sort_unstable();
        let mut children = Vec::new();
        let mut keep = Vec::with_capacity(open.len());
        let mut next = chosen.iter().peekable();
        for (i, c) in open.into_iter().enumerate() {
            if next.peek() == Some(&&i) {
                next.next();
                children.extend(split(set, &c, study.angles));
            } else {
                keep.push(c);
            }
        }
        cells += children.len();
        let results = study.evaluate(children, &lower, false);
        keep.extend(absorb(results, &mut best));
        open = keep;
    }

    let proved: Vec<&Cell> = open
        .iter()
        .chain(&settled)
        .filter(|c| c.upper.is_some())
        .collect();
    let unproved: Vec<&Cell> = open
        .iter()
        .chain(&failed)
        .filter(|c| c.upper.is_none())
        .collect();
    let failed_parts = study.failed_parts(&unproved, &budget);
    let out = study
        .measures
        .iter()
        .enumerate()
        .map(|(i, m)| {
            measure_result(
                m,
                i,
                &proved,
                &best[i],
                &failed_parts,
                &budget,
                gap,
                threshold,
            )
        })
        .collect();
    Ok(WorstReport {
        measures: out,
        failed: failed_parts,
        cells,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// The result of measure `m` (index `i`): the largest upper bound of the proved cells (at
/// least the lower bound), the best point certificate as lower bound and witness, and the
/// status with its reason.
#[allow(clippy::too_many_arguments)]
fn measure_result(
    m: &Measure,
    i: usize,
    proved: &[&Cell],
    best: &Best,
    failed_parts: &[FailedPart],
    budget: &Option<String>,
    gap: f64,
    threshold: Option<Interval>,
) -> WorstMeasure {
    let lo = best.as_ref().map(|b| b.0);
    let upper = proved
        .iter()
        .filter_map(|c| c.upper.as_ref().map(|u| u[i]))
        .fold(None, |a: Option<f64>, u| Some(a.map_or(u, |a| a.max(u))))
        .map(|u| u.max(lo.unwrap_or(0.0)));
    let witness = best.as_ref().map(|(l, pose, t, along)| WorstWitness {
        pose: pose.map(|r| r.f),
        exact: *pose,
        offsets: *t,
        value: *l,
        along: along.clone(),
    });
    let gap_met = match (lo, upper) {
        (Some(l), Some(u)) => {
            let g = Interval::point(u) - Interval::point(l);
            l <= u && g.sup() <= gap * u
        }
        _ => false,
    };
    let (status, reason) = if !failed_parts.is_empty() {
        (
            Status::NotCertified,
            Some(format!(
                "no bound is claimed for {} part(s) of the set ({}); upper covers the rest",
                failed_parts.len(),
                failed_parts[0].reason
            )),
        )
    } else if gap_met {
        (Status::Certified, None)
    } else if lo.is_none() {
        (
            Status::BudgetExhausted,
            Some(
                "no pose was proved to lie in the set (is it thinner than the doubles \
                 resolve?): no lower bound; upper covers the set"
                    .into(),
            ),
        )
    } else if threshold.is_some() && budget.is_none() {
        (
            Status::BudgetExhausted,
            Some("stopped once decided against the threshold".into()),
        )
    } else {
        (
            Status::BudgetExhausted,
            Some(budget.clone().unwrap_or_else(|| {
                "the gap is finer than the precision of the point enclosures".into()
            })),
        )
    };
    WorstMeasure {
        key: m.key().to_string(),
        lower: lo,
        upper,
        status,
        reason,
        witness,
    }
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
                if in_set(&set, &p).is_some() {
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
                if in_set(&set, &c).is_some() {
                    proved += 1;
                    let (dx, dy) = (q(c[0]) - &ex, q(c[1]) - &ey);
                    assert!(&dx * &dx + &dy * &dy <= &er * &er, "{region:?} {c:?}");
                }
            }
        }
        assert!(dropped > 100 && proved > 100, "{dropped} {proved}");
    }
}
