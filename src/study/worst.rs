//! The certified worst case over a set of nominal poses: a whole workspace region
//! ([`PoseSet::Planar`], [`PoseSet::Polar`], and for six-coordinate robots
//! [`PoseSet::Spatial`]: a box of positions at one orientation or over a cap of orientations)
//! or a continuous path ([`PoseSet::Path`]).
//!
//! A map ([`crate::study::map`]) certifies its nodes; between nodes nothing is proved.
//! [`certify_worst`] certifies `[lower, upper]` of each measure's maximum over *every* nominal
//! pose of the set and every joint error in its box, with the worst nominal pose and joint
//! errors found as the witness of `lower`.
//!
//! The types and the parsing here are the contract shared by the region engine, the
//! `region`/`path` commands and the accuracy gate ([`crate::study`]).

use crate::arith::interval::Interval;
use crate::arith::quantity::{parse_quantity, Kind};
use crate::arith::scalar::Real;
use crate::certify::robots::Robot;
use crate::design::requirement::parse_path;
use crate::design::{Family, Target};
use crate::sets::{PoseSet, SetError};
use crate::solve::bnb::{Options, Status};
use crate::solve::sources::Sources;

mod cells;
mod charts;
mod engine;
#[doc(hidden)]
pub use engine::{cell_upper, cell_upper_second_order};

/// Why a worst-case study could not be run (bad input; a failed proof is not an error).
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum WorstError {
    /// A malformed region, range, path or option.
    #[error("{0}")]
    Spec(String),
    /// The set does not fit the robot (a planar region for a spherical robot...).
    #[error("{0}")]
    Robot(String),
}

impl From<SetError> for WorstError {
    fn from(e: SetError) -> WorstError {
        match e {
            SetError::Spec(m) => WorstError::Spec(m),
            SetError::Robot(m) => WorstError::Robot(m),
        }
    }
}

/// What to certify.
#[derive(Clone, Debug)]
pub struct WorstSpec {
    /// The nominal poses.
    pub set: PoseSet,
    /// Input error bound per joint (exact values), one per joint of the robot.
    pub eps: Vec<Real>,
    /// Relative gap: certified when `upper − lower ≤ gap · upper` (default 1e-4).
    pub gap: f64,
    /// Budgets (`max_boxes` counts the cells of nominal poses processed per measure: each
    /// measure is studied on its own; `max_time` the wall time of the whole study, shared
    /// among the measures) and the options of the single-pose machinery.
    pub options: Options,
    /// The measure keys to certify (`None`: every measure of the robot).
    pub measures: Option<Vec<String>>,
    /// A value (SI, an enclosure of the exact value) to decide against instead of reaching
    /// the gap (the accuracy gate's `max`). With it, a cell is settled as soon as its upper
    /// bounds are `≤ threshold.inf()` for every measure, and the study stops as soon as every
    /// measure has a verified lower bound `> threshold.sup()`; cells whose upper bound is
    /// above the threshold are still refined to the gap. The bounds returned are as sound
    /// as without it; their status is `Certified` only when the gap happens to be met, else
    /// `BudgetExhausted` with the reason "stopped once decided against the threshold".
    /// `None`: run to the gap.
    pub threshold: Option<Interval>,
    /// Every error source: the actuator box × the design's tolerance box × its clearance
    /// balls ([`crate::certify::robots::Robot::sources`]; its joints' radii must be `eps`).
    /// `None`: the actuator box alone.
    pub sources: Option<Sources>,
}

/// Where along a path ([`PoseSet::Path`]) a witness lies.
#[derive(Clone, Debug, PartialEq)]
pub struct PathPosition {
    /// Index of the segment (0-based: between vertices `segment` and `segment + 1`).
    pub segment: usize,
    /// Fraction along the segment, in `[0, 1]`.
    pub fraction: f64,
}

/// A verified worst case: the nominal pose and joint errors at which the error `value` was
/// evaluated (in verified arithmetic: `value` is a lower bound of the true error there).
#[derive(Clone, Debug, PartialEq)]
pub struct WorstWitness {
    /// The nominal pose (user-facing coordinates, SI): `exact`'s doubles, inside the set
    /// whenever `exact` is a point (one value per pose coordinate).
    pub pose: Vec<f64>,
    /// The pose the certificate was made at: a pose of the set, either `pose` itself (point
    /// enclosures, proved inside the set) or enclosures of one exact pose of the set (a
    /// path vertex or a path point at `along`, a polygon vertex or box corner, a single
    /// orientation or torsion that is not a double); `value` is a lower bound of the error at
    /// every pose of these enclosures.
    pub exact: Vec<Real>,
    /// The joint offsets `t = q − q0` (SI), inside their boxes, one per joint.
    pub offsets: Vec<f64>,
    /// With every error source ([`WorstSpec::sources`]): the whole point `e = (t, g)` of the
    /// sources where `value` is attained (the joint offsets, then the perturbations in the
    /// model's layout, [`crate::model::Model::residual_src`]; named by
    /// [`crate::certify::robots::Robot::sources_witness`]).
    pub sources: Option<Vec<f64>>,
    /// The certified lower end of the error at that point (the measure's `lower`).
    pub value: f64,
    /// Where along the path, for paths.
    pub along: Option<PathPosition>,
}

/// The certificate of one measure's maximum over the set.
#[derive(Clone, Debug, PartialEq)]
pub struct WorstMeasure {
    /// Measure key (`position`, `orientation`, `tilt`, `torsion`).
    pub key: String,
    /// Lower bound of the maximum (attained by `witness`); `None` if no pose was evaluated.
    pub lower: Option<f64>,
    /// Upper bound of the maximum over the **whole** set; `None` when some part of the set
    /// could not be proved ([`WorstReport::failed`]): then no bound over the set is claimed,
    /// and [`WorstMeasure::upper_proved_part`] bounds the rest.
    pub upper: Option<f64>,
    /// Upper bound of the maximum over the proved part of the set (every nominal pose outside
    /// [`WorstReport::failed`]; the whole set when nothing failed, then equal to `upper`);
    /// `None` when no part was proved.
    pub upper_proved_part: Option<f64>,
    /// `Certified` (the whole set proved and the gap met), `BudgetExhausted` (the whole set
    /// proved, the gap not met), `NotCertified` (some part failed: see `failed`; no `upper`,
    /// `upper_proved_part` covers the rest only).
    pub status: Status,
    /// Why the status is not `Certified`, in a designer's terms.
    pub reason: Option<String>,
    /// The worst verified point.
    pub witness: Option<WorstWitness>,
}

/// A part of the set for which no bound is claimed.
#[derive(Clone, Debug, PartialEq)]
pub struct FailedPart {
    /// Its extent: a box `[lo, hi]` per pose coordinate (SI) containing the failed nominal
    /// poses (for paths: the sub-segment's box).
    pub extent: Vec<[f64; 2]>,
    /// For paths: the segment and the fraction range `[f0, f1]` along it.
    pub along: Option<(usize, [f64; 2])>,
    /// Why (e.g. a singularity may lie within reach).
    pub reason: String,
}

/// The result of [`certify_worst`].
#[derive(Clone, Debug, PartialEq)]
pub struct WorstReport {
    /// One entry per measure, in the robot's report order.
    pub measures: Vec<WorstMeasure>,
    /// Parts of the set no bound is claimed for (empty when the whole set was proved).
    pub failed: Vec<FailedPart>,
    /// Cells of nominal poses processed.
    pub cells: usize,
    /// Cells of the final partition set aside for at least one measure by the monotonicity
    /// test in the pose (proved to hold no maximiser of the set: their bounds are not needed).
    pub discarded: usize,
    /// Cells of the final partition that are faces of the set's limits (a cell whose
    /// maximiser was proved to lie on its face on a limit of the set is replaced by the face).
    pub faces: usize,
    /// Wall time (s).
    pub elapsed_s: f64,
}

/// Certifies the maximum of each measure over every nominal pose of the set and every joint
/// error in its box: branch and bound over cells of nominal poses, each cell's upper bound
/// from one single-pose certificate made with the cell as its (interval) pose, lower bounds
/// from point certificates at poses of the set. Why a cell's certificate holds at every pose
/// of the cell, and how the cells are chosen: see the `engine` module's source documentation
/// (`cargo doc --document-private-items`).
///
/// Budgets: `spec.options.max_boxes` counts cells per measure (each measure is studied on its
/// own and the reports merged; the run is deterministic given it; the cells are certified in
/// parallel on the current rayon pool), `spec.options.max_time` the wall time of the whole
/// study (the time left is shared among the measures left). Bad input (a gap outside
/// `(0, 1)`, ε not positive, a set that does not fit the robot, an unknown measure) is an
/// error; a part of the set that cannot be proved is a report ([`WorstReport::failed`],
/// status `NotCertified`).
///
/// ```
/// use robacc_verify::sets::PoseSet;
/// use robacc_verify::study::worst::{certify_worst, WorstSpec};
/// use robacc_verify::{Options, Robot, Status};
///
/// let robot = Robot::by_name("3rpr", None).unwrap();
/// let set = PoseSet::from_texts(&robot, Some("disk:0.02"), Some("0deg"), None, None).unwrap();
/// let spec = WorstSpec {
///     set,
///     eps: robot.default_eps(),
///     gap: 1e-3,
///     options: Options::default(),
///     measures: Some(vec!["position".into()]),
///     threshold: None,
///     sources: None,
/// };
/// let report = certify_worst(&robot, &spec).unwrap();
/// let position = &report.measures[0];
/// assert_eq!(position.status, Status::Certified);
/// let (lower, upper) = (position.lower.unwrap(), position.upper.unwrap());
/// assert!(lower <= upper && upper - lower <= 1e-3 * upper);
/// ```
pub fn certify_worst(robot: &Robot, spec: &WorstSpec) -> Result<WorstReport, WorstError> {
    engine::run(robot, spec)
}

/// Parses a path file: CSV with a header naming the robot's pose coordinates (`x,y,phi`,
/// `phi,theta,sigma` or `x,y,z,phi,theta,sigma`, in any order), one vertex per line, values with optional unit suffixes
/// (bare numbers are SI). Blank lines and lines starting with `#` are skipped. Errors name the
/// line and the column. At least two vertices are required.
pub fn parse_path_csv(robot: &Robot, text: &str) -> Result<Vec<Vec<Real>>, WorstError> {
    let labels = robot.pose_labels();
    let angles = robot.pose_is_angle();
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hline, header) = lines
        .next()
        .ok_or_else(|| WorstError::Spec("the path file is empty".into()))?;
    let names: Vec<&str> = header.split(',').map(|s| s.trim()).collect();
    let mut order = vec![usize::MAX; labels.len()];
    for (col, n) in names.iter().enumerate() {
        match labels.iter().position(|l| l.eq_ignore_ascii_case(n)) {
            Some(k) if order[k] == usize::MAX => order[k] = col,
            Some(_) => {
                return Err(WorstError::Spec(format!(
                    "line {hline}, column {}: {n:?} appears twice in the header",
                    col + 1
                )))
            }
            None => {
                return Err(WorstError::Spec(format!(
                    "line {hline}, column {}: unknown column {n:?} (expected {})",
                    col + 1,
                    labels.join(",")
                )))
            }
        }
    }
    if let Some(k) = order.iter().position(|o| *o == usize::MAX) {
        return Err(WorstError::Spec(format!(
            "line {hline}: the header must name {} (missing {:?})",
            labels.join(","),
            labels[k]
        )));
    }
    let mut out = Vec::new();
    for (line, l) in lines {
        let items: Vec<&str> = l.split(',').collect();
        if items.len() != names.len() {
            return Err(WorstError::Spec(format!(
                "line {line}: expected {} values, got {}",
                names.len(),
                items.len()
            )));
        }
        let mut v = vec![Real::from_f64(0.0); labels.len()];
        for k in 0..labels.len() {
            let col = order[k];
            let q = parse_quantity(items[col].trim(), Kind::of(angles[k])).map_err(|e| {
                WorstError::Spec(format!(
                    "line {line}, column {} ({}): {e}",
                    col + 1,
                    labels[k]
                ))
            })?;
            if !q.f.is_finite() {
                return Err(WorstError::Spec(format!(
                    "line {line}, column {}: not a finite number",
                    col + 1
                )));
            }
            v[k] = q;
        }
        out.push(v);
    }
    if out.len() < 2 {
        return Err(WorstError::Spec(format!(
            "a path needs at least two vertices, the file has {}",
            out.len()
        )));
    }
    Ok(out)
}

/// The pose of a path at a position along it (doubles near the exact point; a vertex's own
/// doubles at the vertices), e.g. to locate a witness: the doubles of [`path_pose_exact`].
pub fn path_pose(vertices: &[Vec<Real>], at: &PathPosition) -> Option<Vec<f64>> {
    path_pose_exact(vertices, at).map(|p| p.iter().map(|r| r.f).collect())
}

/// The exact pose of a path at a position along it: `v_s + f·(v_s+1 − v_s)` for the exact
/// vertices and the exact fraction `f`, as enclosures (a vertex itself at `f = 0` and `1`).
pub fn path_pose_exact(vertices: &[Vec<Real>], at: &PathPosition) -> Option<Vec<Real>> {
    (at.segment + 1 < vertices.len() && (0.0..=1.0).contains(&at.fraction))
        .then(|| cells::path_point_dyn(vertices, at.segment, at.fraction))
}

/// The set of nominal poses of a requirement's target (`None` for a list of poses, which is
/// not a set): the texts read by [`PoseSet::from_texts`] / [`PoseSet::from_texts_oriented`],
/// a path file read and parsed. Errors are messages for the requirement.
pub fn set_of_target(robot: &Robot, target: &Target) -> Result<Option<PoseSet>, String> {
    let set = match target {
        Target::Poses(_) => return Ok(None),
        Target::Region { region, phi } => {
            PoseSet::from_texts(robot, Some(region), phi.as_deref(), None, None)
        }
        Target::Spatial {
            region,
            orientation,
            theta_max,
            sigma,
        } => PoseSet::from_texts_oriented(
            robot,
            Some(region),
            None,
            theta_max.as_deref(),
            sigma.as_deref(),
            orientation.as_deref(),
        ),
        Target::Tilt { theta_max, sigma } => {
            PoseSet::from_texts(robot, None, None, Some(theta_max), sigma.as_deref())
        }
        Target::Path { file, resolved } => {
            let family = Family::from_name(robot.family())
                .ok_or_else(|| format!("unknown family {}", robot.family()))?;
            let text = std::fs::read_to_string(resolved)
                .map_err(|e| format!("path {file:?}: cannot read the file: {e}"))?;
            let vertices = parse_path(&text, family)
                .map_err(|e| format!("path {}: {e}", resolved.display()))?;
            Ok(PoseSet::Path { vertices })
        }
        Target::Line { from, to } => Ok(PoseSet::Path {
            vertices: vec![from.clone(), to.clone()],
        }),
    };
    set.map(Some).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sets::PoseSet;

    #[test]
    fn sets_follow_the_robot_kind() {
        let planar = Robot::by_name("3rpr", None).unwrap();
        let s = PoseSet::from_texts(&planar, Some("disk:0.2"), Some("0..10deg"), None, None);
        assert!(matches!(s, Ok(PoseSet::Planar { .. })));
        assert!(PoseSet::from_texts(&planar, None, None, Some("60deg"), None).is_err());
        let eye = Robot::by_name("agile-eye", None).unwrap();
        let s = PoseSet::from_texts(&eye, None, None, Some("60deg"), Some("0..120deg"));
        assert!(matches!(s, Ok(PoseSet::Polar { .. })), "{s:?}");
        assert!(PoseSet::from_texts(&eye, None, None, Some("190deg"), None).is_err());
        assert!(PoseSet::from_texts(&eye, Some("disk:0.1"), None, None, None).is_err());
    }
}
