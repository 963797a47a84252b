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
//! # Cells that hold no maximiser (monotonicity in the pose)
//! A first-order cell still open against the current verified lower bound `L` of a measure
//! (the largest point certificate's lower end, a value the error reaches at a pose of the set)
//! is tested with [`PoseSlope::improvable`] along the directions in which every pose of the set
//! in the cell can move a little and stay in the set ([`improving_directions`]: the box pushed
//! one double further lies in the region, the φ range does not end there, a path's segment
//! goes on). When it passes, every point `(p, t)` of the cell × the joint box whose error may
//! reach `L` is one where the error increases strictly along one of those directions, with `t`
//! fixed. Let `(p*, t*)` maximise the error over the set × the joint box (it exists when every
//! part is proved: the set is compact and the error continuous on the proved branch). Its
//! error is at least `L`, so if `p*` were in the cell, moving it a little along the straight
//! line or curve `γ` of the set with `γ(0) = p*`, `γ'(0) = v` (a circle through a disk's pose
//! for a tangent) would give a pose of the set with a larger error (the error is smooth in
//! the pose with `t` fixed, and its derivative along `v` at `p*` is positive; the joint box is
//! the same at every pose): no maximiser lies in the cell. The cell is then *set aside* for
//! that measure (`Cell::dominated`): it is not refined, and with every part proved its bound is left out of `upper` (the maximum
//! is attained in another cell, whose bound covers it). When some part failed, the argument
//! does not hold (the maximum may lie in a failed part, beyond the cell's direction), so the
//! set-aside cells' own bounds count in `upper_proved_part`. The test is tried only where it
//! may pass: the ratio of the directional derivative's midpoint to its radius at the failing
//! vertex is kept ([`Cell::slope_hint`]), grown by `2^(1/d)` per split (one of the `d`
//! coordinates the cell spans halved), and the test is tried again once it reaches
//! [`SLOPE_HINT`].
//!
//! A *failed part* is a cell whose certificate could not be proved down to the smallest size
//! (a singularity may lie in it, the branch or the assembly mode could not be isolated there,
//! or a budget ran out before it was split further): no bound is claimed for it, so none for
//! the set (`upper` is `None`), and `upper_proved_part` bounds the rest.
//!
//! # Every error source
//! With [`super::WorstSpec::sources`] (a design's geometric tolerances and joint clearances
//! beside the actuator box), a cell's certificate is [`certify_sources_of`] (the study's
//! measures) with the cell as its interval pose, and a point certificate is
//! [`certify_sources_of`] at the point pose. The cell's
//! bound is uniform over its poses for the reasons above, step by step in
//! `solve/sources.rs`: the parametric Krawczyk test over the whole set of sources and the
//! validity conditions are interval evaluations from `nom_i` (every pose's nominal data); a
//! piece's solution enclosure at its centre, the Jacobian enclosures and so the mean-value
//! remainder are computed from `nom_i` (for each pose `p` of the cell the mean-value theorem
//! applies to `δ_p`, whose derivative lies in the enclosure; the float Jacobian and solutions
//! only choose centres); the first-order maximum takes the supremum over the centre's
//! enclosure (the offset `a`); its monotonicity test fixes a coordinate only when the sign
//! holds for every Jacobian of the enclosure (so at every pose), and it drops a piece only
//! below a lower end computed from `nom_i`, which the error reaches at every pose of the cell.
//! Such a cell-wide lower end is not a lower bound of the set (the cell may stick out of it):
//! the set's lower bounds and witnesses come from point certificates only, as above, and the
//! witness then carries the whole point of the sources ([`WorstWitness::sources`]). The
//! monotonicity in the pose, the faces and the second-order cells are proved for the actuator
//! box alone and are not used with other sources: every cell is first order.
//!
//! # Any number of pose coordinates
//! The engine is generic in `N`, the robot's number of joints and pose coordinates (3 for the
//! planar and spherical families, 6 for `gough-stewart`): cells are boxes in all `N`
//! coordinates, and a coordinate the set fixes (a spatial set's orientation or a single
//! height) is a box of width zero or of its value's enclosure, never split. Nothing above
//! depends on `N`: the single-pose machinery is generic, and the set's limits, faces and
//! directions are per coordinate ([`super::cells`]).
//!
//! # Faces of the set
//! A cell reaching a limit of the set (`cells::faces`: a φ, σ or θ_max limit, a box region's
//! edge, a disk's circle, a polygon's edge, a path's vertex) has a face there and a direction
//! `v` such that from every pose of the set in the cell the motion along `v` stays in the
//! cell and the set until it meets the face. When the monotonicity test passes along `v` for
//! every measure (every point of the cell that may reach `L` improves along `v`), a maximiser
//! of the set in the cell would be beaten by a pose further along `v`, up to the face: the
//! cell's maximum over the set is at most the face's, and the cell is replaced by the face
//! (one dimension less). Disks: Cartesian cells meeting the circle, once small, become *polar
//! cells* about the exact centre (`r` from the box's distance to the centre to the radius, `θ`
//! the enclosure of the box's angles, so they cover the box's part of the disk); their box
//! is the interval image of the polar ranges, and their face on the circle is an arc. Polygons:
//! a Cartesian cell crossed from side to side by exactly one edge (every other edge certainly
//! misses it) is cut by it into a part inside (decided by the even-odd rule at a side's
//! middle) and a part outside; the motion along `±x` or `±y` from the inside part reaches the
//! edge inside the box, and the face is that piece of the edge (`study/worst/charts.rs`).
//!
//! # One study per measure
//! With several measures, each is studied on its own (the whole cell budget each, the time
//! left shared among the measures left) and the reports merged: the measures' maximisers lie
//! in different places, and one joint study refines every cell where any measure is open,
//! for all of them, and takes a face only when every measure improves toward it.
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

use std::time::{Duration, Instant};

use rayon::prelude::*;

use super::cells::{
    candidate, faces, improving_directions, in_set, initial_cells, path_point, scaled_widths,
    split, Cell, Set,
};
use super::{
    FailedPart, PathPosition, WorstError, WorstMeasure, WorstReport, WorstSpec, WorstWitness,
};
use crate::arith::interval::Interval;
use crate::arith::scalar::Real;
use crate::certify::robots::{Kinematics, Robot};
use crate::certify::{certify_pose_of, Method, Request};
use crate::model::measure::Measure;
use crate::model::{Model, PoseError};
use crate::sets::{Orientation, PoseSet};
use crate::solve::bnb::{maximise, Options, Status};
use crate::solve::pose_cell::{corner_cell_bounds, PoseCell};
use crate::solve::pose_slope::PoseSlope;
use crate::solve::problem::{Problem, SetupError};
use crate::solve::sources::{certify_sources_of, SourceOptions, Sources, SourcesError};

/// The length that counts as one radian when choosing the coordinate to split (m).
pub(crate) const LENGTH_SCALE: f64 = 0.1;
/// Cells split per round.
pub(crate) const BATCH: usize = 32;
/// How many halvings (of the widest starting scaled width) a failing cell is split before it
/// is reported as failed.
pub(crate) const FAIL_DEPTH: i32 = 10;
/// Branch-and-bound nodes per measure for one cell certificate; its upper is sound whatever
/// the budget. Measured (2026-12-21, 3-RPR disk 0.05 m and a path, gaps 0.1 to 1e-5): 20 to
/// 400 nodes give the same cells and bounds; 50 keeps a margin, 8 is worse. Robots of more
/// joints get `2^(N − 3)` times as many ([`boxes_for`]): the hexapod's joint box has 64
/// corners, and its point certificates need 65 nodes (50 leave a 30 % gap at every cell).
const CELL_BOXES: usize = 50;
/// Sub-boxes of the joint box per measure for the monotonicity test of a cell
/// ([`PoseSlope::improvable`]) for three joints; see [`slope_boxes`].
const SLOPE_BOXES: usize = 64;

/// The monotonicity test's budget for a robot of `n` joints: [`SLOPE_BOXES`] for three; 8 for
/// more. Measured on the hexapod's box ±50 mm × ±50 mm × 0.45..0.55 m, gap 1e-3: the test
/// sets aside no cell there at any budget from 1 to 1024 (the position's cells are the same),
/// and at 64 it took half the time (a 6-D joint box needs more than 64 sub-boxes to separate
/// its corners); 8 keeps the cheap cases (the corner pre-check) and costs little.
fn slope_boxes(n: usize) -> usize {
    if n <= 3 {
        SLOPE_BOXES
    } else {
        8
    }
}

/// A per-measure node budget set for three joints, for a robot of `n` joints.
fn boxes_for(base: usize, n: usize) -> usize {
    base << n.saturating_sub(3).min(8)
}
/// The monotonicity test is tried on a cell when its hint ([`Cell::slope_hint`]) is at least
/// this.
const SLOPE_HINT: f64 = 0.7;
/// Branch-and-bound nodes per measure of a point certificate (lower bounds).
const POINT_BOXES: usize = 20_000;

/// Lower bound, witness pose (the pose certified), the point of the error box (the joint
/// offsets; with every source, the whole point `e = (t, g)`) and path position of one
/// measure.
type Best<const N: usize> = Option<(f64, [Real; N], Vec<f64>, Option<PathPosition>)>;

/// Per measure, a point certificate's lower bound and its point of the error box (as in
/// [`Best`]).
type PointLowers = Vec<Option<(f64, Vec<f64>)>>;

/// An evaluated cell: the cell (with its upper bounds), and the point lowers at its candidate
/// poses with those poses (and their path positions).
type Evaluated<const N: usize> = (Cell<N>, Vec<(PointLowers, [Real; N], Option<PathPosition>)>);

/// The result of a cell certificate.
enum CellCert<const N: usize> {
    /// Upper bounds per measure; with the second-order bound, the cell's parametrisation and
    /// per measure the parameter vertex where the bound's linear part is largest.
    /// Also, per measure, whether the cell was proved to hold no maximiser of the set, and
    /// the monotonicity test's hints ([`Cell::slope_hint`], [`Cell::face_hint`]).
    Upper(
        Vec<f64>,
        Option<Box<(PoseCell<N>, Vec<Vec<f64>>)>>,
        Vec<bool>,
        (Vec<f64>, f64),
    ),
    /// Every measure's maximiser over the cell (where the error reaches the lower bound) lies
    /// on this face of it on the set's limit: the cell is replaced by the face (its upper
    /// bounds, the cell's, still to be tightened by the face's own certificate).
    Face(Box<Cell<N>>),
    Failed(String),
}

/// Runs the study (see the module documentation).
pub(super) fn run(robot: &Robot, spec: &WorstSpec) -> Result<WorstReport, WorstError> {
    match robot.kinematics() {
        Kinematics::Rpr3(m) => run_measures(m, robot, spec),
        Kinematics::Rpr3Prismatic(m) => run_measures(m, robot, spec),
        Kinematics::Prr3(m) => run_measures(m, robot, spec),
        Kinematics::Rrr3(m) => run_measures(m, robot, spec),
        Kinematics::Srrr3(m) => run_measures(m, robot, spec),
        Kinematics::GoughStewart(m) => run_measures(m, robot, spec),
    }
}

/// One study per measure, in the model's order, each with the whole cell budget (the cell
/// budget is per measure) and the time left divided by the measures left (a measure that
/// finishes early leaves its rest to the next), merged into one report: the measures'
/// maximisers lie in different places, and a joint study refines every cell where any
/// measure is open, for all of them, and takes a face of the set only when every measure
/// improves toward it. Measured (2026-12-22, AMD EPYC without AVX-512,
/// release, 2 threads): the 3-PRR triangle 5 mm inside its edges, φ 0°..10°, 20 s: a gap of
/// 0.0045 on position alone against 0.17 for both measures studied jointly.
fn run_measures<M: Model<N>, const N: usize>(
    model: &M,
    robot: &Robot,
    spec: &WorstSpec,
) -> Result<WorstReport, WorstError> {
    let measures = selected(model.measures(), &spec.measures)?;
    if measures.len() <= 1 {
        return run_model(model, robot, spec, spec.options.max_time);
    }
    let start = Instant::now();
    let mut merged: Option<WorstReport> = None;
    let n = measures.len();
    for (i, m) in measures.iter().enumerate() {
        let share = spec.options.max_time.saturating_sub(start.elapsed()) / (n - i) as u32;
        let one = WorstSpec {
            measures: Some(vec![m.key().to_string()]),
            ..spec.clone()
        };
        let r = run_model(model, robot, &one, share)?;
        merged = Some(match merged {
            None => r,
            Some(mut acc) => {
                acc.measures.extend(r.measures);
                for f in r.failed {
                    if !acc.failed.contains(&f) {
                        acc.failed.push(f);
                    }
                }
                acc.cells += r.cells;
                acc.discarded += r.discarded;
                acc.faces += r.faces;
                acc
            }
        });
    }
    let mut report = merged.expect("at least two measures");
    report.elapsed_s = start.elapsed().as_secs_f64();
    Ok(report)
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
    if spec.eps.len() != robot.dof() {
        return Err(WorstError::Spec(format!(
            "expected {} eps values (one per joint), got {}",
            robot.dof(),
            spec.eps.len()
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
    if let Some(src) = &spec.sources {
        if src.joints != spec.eps.len() || src.radius.get(..src.joints) != Some(&spec.eps[..]) {
            return Err(WorstError::Spec(
                "the sources' joint radii must be the eps values".into(),
            ));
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
        PoseSet::Spatial {
            position,
            orientation,
        } => {
            if angles != [false, false, false, true, true, true] {
                return Err(WorstError::Robot(format!(
                    "robot {} does not have six pose coordinates (x, y, z, φ, θ, σ): a \
                     spatial set does not apply",
                    robot.name()
                )));
            }
            if !position.iter().all(range) {
                return Err(WorstError::Spec(
                    "the position ranges must be finite, a ≤ b".into(),
                ));
            }
            match orientation {
                Orientation::Fixed(a) => {
                    if !fin_r(a) {
                        return Err(WorstError::Spec("the orientation must be finite".into()));
                    }
                }
                Orientation::Cap { theta_max, sigma } => {
                    if !(theta_max.iv.inf() > 0.0
                        && theta_max.iv.sup() < std::f64::consts::PI
                        && range(sigma))
                    {
                        return Err(WorstError::Spec(
                            "theta_max must be in (0, π) and sigma a finite range a ≤ b".into(),
                        ));
                    }
                }
            }
        }
        PoseSet::Path { vertices } => {
            if let Some(i) = vertices.iter().position(|v| v.len() != angles.len()) {
                return Err(WorstError::Spec(format!(
                    "path vertex {} has {} coordinates, the robot's poses {}",
                    i + 1,
                    vertices[i].len(),
                    angles.len()
                )));
            }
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

/// The certificate of a cell: an upper bound per measure valid at every nominal pose of the
/// cell (see the module documentation), or why it failed. The second-order bound of
/// [`corner_cell_bounds`] first, where the model and the set allow it; else (or where it
/// cannot be proved) the first-order certificate with the cell as an interval pose.
///
/// `lower` (per measure, the current verified lower bound of the set's maximum, 0 when none):
/// the first-order certificate then also runs the monotonicity test in the pose on every
/// measure it leaves open.
#[allow(clippy::too_many_arguments)]
fn certify_cell<M: Model<N>, const N: usize>(
    model: &M,
    set: &Set<N>,
    c: &Cell<N>,
    eps: &[Real; N],
    sources: Option<&Sources>,
    measures: &[Measure],
    gap: f64,
    lower: &[f64],
) -> CellCert<N> {
    if let Some(src) = sources {
        return sources_cell(model, c, src, measures, gap);
    }
    if let Some(pc) = pose_cell_of(set, c) {
        let r = corner_cell_bounds(model, &pc, eps, measures);
        if let Ok(b) = r {
            let upper = b.iter().map(|b| b.upper).collect();
            let ascent = b.into_iter().map(|b| b.ascent).collect();
            return CellCert::Upper(
                upper,
                Some(Box::new((pc, ascent))),
                Vec::new(),
                (c.slope_hint.clone(), c.face_hint),
            );
        }
    }
    let directions = improving_directions(set, c);
    let faces = faces(set, c);
    first_order_cell(model, c, eps, measures, gap, lower, &directions, &faces)
}

/// A cell's pose as [`Real`]s whose enclosures are the cell (estimates: the midpoints).
fn cell_pose<const N: usize>(c: &Cell<N>) -> [Real; N] {
    std::array::from_fn(|k| match Interval::new(c.lo[k], c.hi[k]) {
        Some(iv) => Real { iv, f: iv.mid() },
        None => Real::from_f64(f64::NAN),
    })
}

/// Budget of pieces per measure of a cell's certificate over every source. Measured
/// (2026-12-22, 3-RPR with 12 tolerances and 3 clearances, one thread, AMD EPYC without
/// AVX-512): the path (50, −30 mm, 10°) → (60, −20 mm, 10°) at gap 1e-3 is certified in 87
/// cells (0.27 s) with 4 pieces and not in 1 000 cells with 1 (each cell's bound then keeps
/// the remainder of the whole box of sources); on the disk 0.05 m, φ 0..5°, 3 000 cells
/// give the same gap (0.10) with 1, 4 or 16 pieces in 4.8, 11.9 and 41 s (there the cells'
/// width dominates).
const CELL_PIECES: usize = 4;
/// Budget of pieces per measure of a point certificate over every source.
const POINT_PIECES: usize = 64;

/// The certificate of a cell over every error source: [`certify_sources_of`] with the cell as
/// its interval pose (the argument of the module documentation, "Every error source"); no
/// monotonicity in the pose or faces (they are proved for the actuator box alone).
fn sources_cell<M: Model<N>, const N: usize>(
    model: &M,
    c: &Cell<N>,
    sources: &Sources,
    measures: &[Measure],
    gap: f64,
) -> CellCert<N> {
    let opts = SourceOptions {
        rel_tol: gap / 4.0,
        abs_tol: 0.0,
        max_pieces: CELL_PIECES,
    };
    let rep = match certify_sources_of(model, &cell_pose(c), sources, &opts, measures) {
        Ok(r) => r,
        Err(SourcesError::Setup(SetupError::Pose(e))) => {
            return CellCert::Failed(match e {
                PoseError::Unreachable(w) => format!("some poses may be unreachable: {w}"),
                PoseError::Singular(w) => format!("a singularity may be within the cell: {w}"),
                PoseError::NotFinite { .. } => e.to_string(),
            })
        }
        Err(e) => return CellCert::Failed(e.to_string()),
    };
    if let Err(why) = &rep.branch {
        return CellCert::Failed(why.clone());
    }
    let mut out = Vec::with_capacity(measures.len());
    for m in measures {
        let Some(b) = rep.bounds.iter().find(|b| b.measure == *m) else {
            return CellCert::Failed(format!("no bound of the {} measure", m.key()));
        };
        match b.upper {
            Some(u) if u.is_finite() && b.status != Status::NotCertified => out.push(u),
            _ => {
                return CellCert::Failed(
                    b.reason
                        .clone()
                        .unwrap_or_else(|| "no bound could be proved".into()),
                )
            }
        }
    }
    CellCert::Upper(
        out,
        None,
        vec![false; measures.len()],
        (c.slope_hint.clone(), c.face_hint),
    )
}

/// The parametrisation of a cell for [`corner_cell_bounds`]: planar regions, Tilt-and-Torsion
/// caps (boxes in `(φ, θ, σ)`) and spatial sets (boxes in the six pose coordinates; a fixed
/// coordinate a box of width zero or of its enclosure's width) as boxes around the cell's
/// midpoint, path cells as the sub-segment around its middle fraction.
fn pose_cell_of<const N: usize>(set: &Set<N>, c: &Cell<N>) -> Option<PoseCell<N>> {
    let hull: [Interval; N] =
        std::array::from_fn(|k| Interval::new(c.lo[k], c.hi[k]).unwrap_or(Interval::EMPTY));
    if !hull.iter().all(|v| v.is_bounded_nonempty()) {
        return None;
    }
    match (set, c.seg) {
        (Set::Planar { .. } | Set::Polar { .. } | Set::Spatial { .. }, None) => {
            let centre: [f64; N] = std::array::from_fn(|k| 0.5 * c.lo[k] + 0.5 * c.hi[k]);
            let xi: Vec<Interval> = (0..N)
                .map(|k| hull[k] - Interval::point(centre[k]))
                .collect();
            let w = (0..N)
                .map(|j| {
                    std::array::from_fn(|i| {
                        if i == j {
                            Interval::ONE
                        } else {
                            Interval::ZERO
                        }
                    })
                })
                .collect();
            Some(PoseCell {
                centre,
                e: [Interval::ZERO; N],
                w,
                xi,
                hull,
            })
        }
        (Set::Path { vertices }, Some((seg, f))) => {
            let fc = 0.5 * f[0] + 0.5 * f[1];
            let exact = path_point(vertices, seg, fc);
            let centre: [f64; N] = exact.map(|r| r.f);
            let e: [Interval; N] =
                std::array::from_fn(|k| exact[k].iv - Interval::point(centre[k]));
            let dir: [Interval; N] =
                std::array::from_fn(|k| vertices[seg + 1][k].iv - vertices[seg][k].iv);
            let xi = Interval::new(f[0], f[1])? - Interval::point(fc);
            // The hull must hold the centre's enclosure too (it does: fc ∈ [f0, f1]).
            let hull: [Interval; N] = std::array::from_fn(|k| hull[k].hull(exact[k].iv));
            Some(PoseCell {
                centre,
                e,
                w: vec![dir],
                xi: vec![xi],
                hull,
            })
        }
        _ => None,
    }
}

/// The first-order certificate of a cell: one single-pose certificate with the cell as its
/// interval pose (see the module documentation); then, for each measure whose upper bound is
/// still open against `lower` (which may be empty: no test), the monotonicity test in the pose
/// along `directions` ([`improving_directions`]), and when no measure is set aside, the test
/// of each face on the set's limits ([`faces`]) for every measure.
#[allow(clippy::too_many_arguments)]
fn first_order_cell<M: Model<N>, const N: usize>(
    model: &M,
    c: &Cell<N>,
    eps: &[Real; N],
    measures: &[Measure],
    gap: f64,
    lower: &[f64],
    directions: &[[Interval; N]],
    faces: &[([Interval; N], Cell<N>)],
) -> CellCert<N> {
    let pose = cell_pose(c);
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
        max_boxes: boxes_for(CELL_BOXES, N),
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
    let mut dominated = vec![false; measures.len()];
    let mut hints = c.slope_hint.clone();
    hints.resize(measures.len(), f64::INFINITY);
    if !directions.is_empty() {
        let mut slope = None;
        for (i, m) in measures.iter().enumerate() {
            let Some(&l) = lower.get(i) else { continue };
            if !(l > 0.0) || measure_done(out[i], l, gap, None) || hints[i] < SLOPE_HINT {
                continue;
            }
            if slope.is_none() {
                slope = PoseSlope::new(&p, &pose);
                if slope.is_none() {
                    break;
                }
            }
            if let Some(s) = &slope {
                match s.improvable(m, l, directions, slope_boxes(N)) {
                    Ok(()) => dominated[i] = true,
                    // An unknown distance: try again after about one halving of the cell.
                    Err(r) => hints[i] = if r > 0.0 { r } else { 0.5 },
                }
            }
        }
    }
    let all_lower = lower.len() == measures.len() && lower.iter().all(|l| *l > 0.0);
    let mut face_hint = c.face_hint;
    if !faces.is_empty() && all_lower && !dominated.iter().any(|d| *d) && c.face_hint >= SLOPE_HINT
    {
        if let Some(slope) = PoseSlope::new(&p, &pose) {
            face_hint = 0.0;
            for (v, face) in faces {
                // How near this face came: the least ratio over the measures.
                let mut near = f64::INFINITY;
                for (m, l) in measures.iter().zip(lower) {
                    match slope.improvable(m, *l, std::slice::from_ref(v), slope_boxes(N)) {
                        Ok(()) => {}
                        Err(r) => {
                            near = if r > 0.0 { r } else { 0.5 };
                            break;
                        }
                    }
                }
                face_hint = face_hint.max(near);
                if near == f64::INFINITY {
                    let mut face = face.clone();
                    face.upper = Some(match &c.upper {
                        Some(parent) => out.iter().zip(parent).map(|(a, b)| a.min(*b)).collect(),
                        None => out,
                    });
                    return CellCert::Face(Box::new(face));
                }
            }
        }
    }
    CellCert::Upper(out, None, dominated, (hints, face_hint))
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
    fn go<M: Model<3>>(m: &M, c: &Cell<3>, eps: &[Real; 3], gap: f64) -> Result<Vec<f64>, String> {
        match first_order_cell(m, c, eps, m.measures(), gap, &[], &[], &[]) {
            CellCert::Upper(u, ..) => Ok(u),
            CellCert::Failed(why) => Err(why),
            CellCert::Face(_) => Err("no face without a lower bound".into()),
        }
    }
    if (0..3).any(|k| !(lo[k] <= hi[k])) {
        return Err("expected lo ≤ hi in every coordinate".into());
    }
    let c = Cell::new(lo, hi, None);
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

/// The poses where the second-order bounds of a cell predict the worst errors (one per
/// distinct parameter vertex of [`crate::solve::pose_cell::CellBound::ascent`]), proved inside the set: for paths the
/// exact point at the vertex's fraction; for regions the vertex, else the first of the
/// points `centre + λ·ξ*` (λ = 0.9, 0.75, 0.5, 0.25) proved inside.
fn ascent_candidates<const N: usize>(
    set: &Set<N>,
    c: &Cell<N>,
    pc: &PoseCell<N>,
    ascent: &[Vec<f64>],
) -> Vec<([Real; N], Option<PathPosition>)> {
    let mut seen: Vec<&Vec<f64>> = Vec::new();
    let mut out = Vec::new();
    for xi in ascent {
        if seen.contains(&xi) {
            continue;
        }
        seen.push(xi);
        match (set, c.seg) {
            (Set::Path { vertices }, Some((seg, f))) => {
                let fc = 0.5 * f[0] + 0.5 * f[1];
                let fr = (fc + xi[0]).clamp(f[0], f[1]);
                out.push((
                    path_point(vertices, seg, fr),
                    Some(PathPosition {
                        segment: seg,
                        fraction: fr,
                    }),
                ));
            }
            _ => {
                for lambda in [1.0, 0.9, 0.75, 0.5, 0.25] {
                    let p: [f64; N] = std::array::from_fn(|k| {
                        (pc.centre[k] + lambda * xi[k]).clamp(c.lo[k], c.hi[k])
                    });
                    if let Some(r) = in_set(set, &p) {
                        out.push((r, None));
                        break;
                    }
                }
            }
        }
    }
    out
}

/// [`cell_upper`] with the second-order bound of [`corner_cell_bounds`] (the cell a box of
/// planar poses, or of Tilt-and-Torsion angles for the spherical family): per measure the
/// upper bound, or why it could not be proved. For tests.
pub fn cell_upper_second_order(
    robot: &Robot,
    lo: [f64; 3],
    hi: [f64; 3],
    eps: &[Real; 3],
) -> Result<Vec<f64>, String> {
    fn go<M: Model<3>>(m: &M, pc: &PoseCell<3>, eps: &[Real; 3]) -> Result<Vec<f64>, String> {
        corner_cell_bounds(m, pc, eps, m.measures()).map(|b| b.iter().map(|b| b.upper).collect())
    }
    let c = Cell::new(lo, hi, None);
    let set = match robot.kinematics() {
        Kinematics::Srrr3(_) => Set::<3>::Polar {
            theta_max: Real::from_f64(hi[1]),
            sigma: [Real::from_f64(lo[2]), Real::from_f64(hi[2])],
        },
        _ => Set::<3>::Planar {
            region: crate::sets::Region::Disk {
                r: Real::from_f64(1.0),
                cx: Real::from_f64(0.0),
                cy: Real::from_f64(0.0),
            },
            phi: [Real::from_f64(lo[2]), Real::from_f64(hi[2])],
        },
    };
    let pc = pose_cell_of(&set, &c).ok_or("expected lo ≤ hi in every coordinate")?;
    match robot.kinematics() {
        Kinematics::Rpr3(m) => go(m, &pc, eps),
        Kinematics::Rpr3Prismatic(m) => go(m, &pc, eps),
        Kinematics::Prr3(m) => go(m, &pc, eps),
        Kinematics::Rrr3(m) => go(m, &pc, eps),
        Kinematics::Srrr3(m) => go(m, &pc, eps),
        Kinematics::GoughStewart(_) => {
            Err("second-order cells here are for robots of three joints".into())
        }
    }
}

/// Point certificate at a pose of the set: per measure its verified lower bound and offsets.
fn certify_point<M: Model<N>, const N: usize>(
    model: &M,
    pose: [Real; N],
    eps: &[Real; N],
    sources: Option<&Sources>,
    measures: &[Measure],
    gap: f64,
) -> PointLowers {
    if let Some(src) = sources {
        let opts = SourceOptions {
            rel_tol: gap / 8.0,
            abs_tol: 0.0,
            max_pieces: POINT_PIECES,
        };
        let Ok(rep) = certify_sources_of(model, &pose, src, &opts, measures) else {
            return vec![None; measures.len()];
        };
        return measures
            .iter()
            .map(|m| {
                let b = rep.bounds.iter().find(|b| b.measure == *m)?;
                Some((b.lower?, b.witness.clone()?))
            })
            .collect();
    }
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
    let Ok(rep) = certify_pose_of(model, &req, measures) else {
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
            Some((l, w.offset[..N].to_vec()))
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
fn excess<const N: usize>(
    c: &Cell<N>,
    lower: &[f64],
    top: &[f64],
    gap: f64,
    threshold: Option<Interval>,
) -> f64 {
    match &c.upper {
        None => f64::INFINITY,
        Some(u) => u
            .iter()
            .enumerate()
            .map(|(i, &u)| {
                let target = lower[i] / (1.0 - gap);
                if c.is_dominated(i) || measure_done(u, lower[i], gap, threshold) {
                    f64::NEG_INFINITY
                } else {
                    (u - target) / top[i].max(f64::MIN_POSITIVE)
                }
            })
            .fold(f64::NEG_INFINITY, f64::max),
    }
}

/// What one study holds fixed while its cells are refined.
struct Study<'a, M: Model<N>, const N: usize> {
    model: &'a M,
    set: &'a Set<N>,
    eps: [Real; N],
    /// Every error source (`None`: the actuator box `eps` alone).
    sources: Option<Sources>,
    measures: Vec<Measure>,
    gap: f64,
    threshold: Option<Interval>,
    angles: [bool; N],
    /// The width below which a failing cell is reported as failed rather than split.
    min_width: f64,
}

impl<M: Model<N>, const N: usize> Study<'_, M, N> {
    /// The largest scaled width of a cell.
    fn width(&self, c: &Cell<N>) -> f64 {
        scaled_widths(self.set, c, self.angles)
            .into_iter()
            .fold(0.0, f64::max)
    }

    /// Evaluates a batch of fresh cells: certificate, then a point certificate in the cells
    /// that are still open against `lower` (in parallel, results in order). `first`: the
    /// starting cells, where a point is always certified so that the report has a lower bound
    /// and a witness even when a threshold settles everything at once.
    fn evaluate(&self, batch: Vec<Cell<N>>, lower: &[f64], first: bool) -> Vec<Evaluated<N>> {
        let (model, eps, measures, gap) = (self.model, &self.eps, &self.measures, self.gap);
        let src = self.sources.as_ref();
        batch
            .into_par_iter()
            .map(|mut c| {
                let mut guesses = Vec::new();
                let mut cert = certify_cell(model, self.set, &c, eps, src, measures, gap, lower);
                // The maximiser lies on a face: the cell is the face from now on (a face of a
                // face too, each coordinate once).
                let mut reductions = 0;
                while let CellCert::Face(face) = cert {
                    c = *face;
                    reductions += 1;
                    let lower = if reductions < 4 { lower } else { &[] };
                    cert = certify_cell(model, self.set, &c, eps, src, measures, gap, lower);
                }
                match cert {
                    CellCert::Face(_) => unreachable!("the loop above takes every face"),
                    CellCert::Upper(u, second, dominated, hints) => {
                        c.dominated = dominated;
                        (c.slope_hint, c.face_hint) = hints;
                        if let Some(second) = second {
                            let (pc, ascent) = *second;
                            guesses = ascent_candidates(self.set, &c, &pc, &ascent);
                        }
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
                    u.iter().zip(lower).enumerate().any(|(i, (u, l))| {
                        !c.is_dominated(i) && !measure_done(*u, *l, gap, self.threshold)
                    })
                });
                if !(open || first) {
                    return (c, Vec::new());
                }
                let mut tries = guesses;
                if tries.is_empty() {
                    tries.extend(candidate(self.set, &c));
                }
                let pts = tries
                    .into_iter()
                    .map(|(pose, along)| {
                        (
                            certify_point(model, pose, eps, src, measures, gap),
                            pose,
                            along,
                        )
                    })
                    .collect();
                (c, pts)
            })
            .collect()
    }

    /// The exact poses of the set certified beside the cells (often where the worst case
    /// is): a path's vertices; a region's vertices (polygon vertices, box corners) at the ends
    /// of the φ range, those only when both ends are certainly in order. Certified at their
    /// enclosures.
    fn exact_points(&self) -> Vec<([Real; N], Option<PathPosition>)> {
        match self.set {
            Set::Path { vertices } => (0..vertices.len())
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
            Set::Planar { region, phi } => {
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
                    .flat_map(|v| {
                        ends.iter().map(move |p| {
                            let xyp = [v[0], v[1], *p];
                            (std::array::from_fn(|k| xyp[k]), None)
                        })
                    })
                    .collect()
            }
            // The box's corners at the fixed orientation (a single value once).
            Set::Spatial {
                position,
                orientation: Orientation::Fixed(a),
            } => {
                let ends = |r: &[Real; 2]| -> Vec<Real> {
                    if r[0] == r[1] {
                        vec![r[0]]
                    } else {
                        vec![r[0], r[1]]
                    }
                };
                let mut out = Vec::new();
                for x in ends(&position[0]) {
                    for y in ends(&position[1]) {
                        for z in ends(&position[2]) {
                            let p = [x, y, z, a[0], a[1], a[2]];
                            out.push((std::array::from_fn(|k| p[k]), None));
                        }
                    }
                }
                out
            }
            Set::Polar { .. } | Set::Spatial { .. } => Vec::new(),
        }
    }

    /// The parts of the set without a bound, with why (a cell still open when a budget ran
    /// out was not split to the smallest size).
    fn failed_parts(&self, unproved: &[&Cell<N>], budget: &Option<String>) -> Vec<FailedPart> {
        unproved
            .iter()
            .map(|c| {
                let why = c.reason.clone().unwrap_or_else(|| "not proved".into());
                let small = self.width(c) <= self.min_width;
                FailedPart {
                    extent: (0..N).map(|k| [c.lo[k], c.hi[k]]).collect(),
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
fn offer<const N: usize>(
    best: &mut [Best<N>],
    pts: PointLowers,
    pose: [Real; N],
    along: &Option<PathPosition>,
) {
    for (i, p) in pts.into_iter().enumerate() {
        if let Some((l, t)) = p {
            if best[i].as_ref().is_none_or(|b| l > b.0) {
                best[i] = Some((l, pose, t, along.clone()));
            }
        }
    }
}

/// Takes the point certificates of evaluated cells into `best`; returns the cells.
fn absorb<const N: usize>(results: Vec<Evaluated<N>>, best: &mut [Best<N>]) -> Vec<Cell<N>> {
    let mut out = Vec::with_capacity(results.len());
    for (c, pts) in results {
        for (pt, pose, along) in pts {
            offer(best, pt, pose, &along);
        }
        out.push(c);
    }
    out
}

/// The current lower bound of each measure (0 before any).
fn lowers<const N: usize>(best: &[Best<N>]) -> Vec<f64> {
    best.iter()
        .map(|b| b.as_ref().map_or(0.0, |b| b.0))
        .collect()
}

/// The largest upper bound of each measure over the cells that have one.
fn tops<'a, const N: usize>(cells: impl Iterator<Item = &'a Cell<N>>, nm: usize) -> Vec<f64> {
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

fn run_model<M: Model<N>, const N: usize>(
    model: &M,
    robot: &Robot,
    spec: &WorstSpec,
    time: Duration,
) -> Result<WorstReport, WorstError> {
    let start = Instant::now();
    check_spec(robot, spec)?;
    let measures = selected(model.measures(), &spec.measures)?;
    let nm = measures.len();
    let set = &Set::<N>::of(&spec.set).ok_or_else(|| {
        WorstError::Robot(format!(
            "robot {}: the set does not fit its {N} pose coordinates",
            robot.name()
        ))
    })?;
    let eps: [Real; N] = spec.eps.as_slice().try_into().map_err(|_| {
        WorstError::Spec(format!(
            "expected {N} eps values (one per joint), got {}",
            spec.eps.len()
        ))
    })?;
    let (gap, threshold) = (spec.gap, spec.threshold);
    let max_cells = spec.options.max_boxes.max(1);
    let mut study = Study {
        model,
        set,
        eps,
        sources: spec.sources.clone(),
        measures,
        gap,
        threshold,
        angles: model.pose_is_angle(),
        min_width: 0.0,
    };

    let mut best: Vec<Best<N>> = vec![None; nm];
    let mut open: Vec<Cell<N>> = initial_cells(set);
    let start_width = open.iter().map(|c| study.width(c)).fold(0.0, f64::max);
    study.min_width = start_width * 0.5f64.powi(FAIL_DEPTH);
    let study = study;
    let mut settled: Vec<Cell<N>> = Vec::new();
    let mut failed: Vec<Cell<N>> = Vec::new();
    let mut cells = 0usize;
    let mut budget: Option<String> = None;

    cells += open.len();
    let first = study.evaluate(std::mem::take(&mut open), &vec![0.0; nm], true);
    open = absorb(first, &mut best);
    let exact = study.exact_points();
    let pts: Vec<PointLowers> = exact
        .par_iter()
        .map(|(p, _)| {
            let src = study.sources.as_ref();
            certify_point(model, *p, &study.eps, src, &study.measures, gap)
        })
        .collect();
    for ((pose, along), pt) in exact.iter().zip(pts) {
        offer(&mut best, pt, *pose, along);
    }

    loop {
        let lower = lowers(&best);
        // Failed cells at the smallest size leave the search.
        let (small_failed, rest): (Vec<Cell<N>>, Vec<Cell<N>>) = open
            .into_iter()
            .partition(|c| c.upper.is_none() && study.width(c) <= study.min_width);
        failed.extend(small_failed);
        open = rest;
        let top = tops(open.iter().chain(&settled), nm);
        // Settle the cells that meet the gap.
        let (done, rest): (Vec<Cell<N>>, Vec<Cell<N>>) = open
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
        if start.elapsed() >= time {
            // The spec's budget, and this measure's share of it when the measures share it.
            budget = Some(if time == spec.options.max_time {
                format!("time budget of {:?} exhausted", spec.options.max_time)
            } else {
                format!(
                    "time budget of {:?} exhausted (this measure's share: {:.1?})",
                    spec.options.max_time, time
                )
            });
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

    let proved: Vec<&Cell<N>> = open
        .iter()
        .chain(&settled)
        .filter(|c| c.upper.is_some())
        .collect();
    let unproved: Vec<&Cell<N>> = open
        .iter()
        .chain(&failed)
        .filter(|c| c.upper.is_none())
        .collect();
    let failed_parts = study.failed_parts(&unproved, &budget);
    let discarded = proved
        .iter()
        .filter(|c| (0..nm).any(|i| c.is_dominated(i)))
        .count();
    let faces = proved.iter().filter(|c| c.on_face != 0).count();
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
        discarded,
        faces,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// The result of measure `m` (index `i`): the largest upper bound of the proved cells (at
/// least the lower bound), the best point certificate as lower bound and witness, and the
/// status with its reason.
#[allow(clippy::too_many_arguments)]
fn measure_result<const N: usize>(
    m: &Measure,
    i: usize,
    proved: &[&Cell<N>],
    best: &Best<N>,
    failed_parts: &[FailedPart],
    budget: &Option<String>,
    gap: f64,
    threshold: Option<Interval>,
) -> WorstMeasure {
    let lo = best.as_ref().map(|b| b.0);
    // With every part proved, the cells proved to hold no maximiser are left out (the set's
    // maximum is attained in another cell); otherwise they count, with their own bounds (the
    // argument needs the maximum over the whole set).
    let whole = failed_parts.is_empty();
    let upper_proved_part = proved
        .iter()
        .filter(|c| !(whole && c.is_dominated(i)))
        .filter_map(|c| c.upper.as_ref().map(|u| u[i]))
        .fold(None, |a: Option<f64>, u| Some(a.map_or(u, |a| a.max(u))))
        .map(|u| u.max(lo.unwrap_or(0.0)));
    let witness = best.as_ref().map(|(l, pose, t, along)| WorstWitness {
        pose: pose.iter().map(|r| r.f).collect(),
        exact: pose.to_vec(),
        offsets: t[..N].to_vec(),
        sources: (t.len() > N).then(|| t.clone()),
        value: *l,
        along: along.clone(),
    });
    let upper = upper_proved_part.filter(|_| failed_parts.is_empty());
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
                "no bound is claimed for {} part(s) of the set ({}), so none for the set; {}",
                failed_parts.len(),
                failed_parts[0].reason,
                if upper_proved_part.is_some() {
                    "upper_proved_part covers the rest"
                } else {
                    "no part was proved"
                }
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
        upper_proved_part,
        status,
        reason,
        witness,
    }
}
