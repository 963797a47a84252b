//! The accuracy gate: certifies each requirement of a design file
//! ([`crate::design::Requirement`]) and decides it.
//!
//! For every requirement the certified `[lower, upper]` of the maximum of its measure over
//! every nominal pose of its target and every joint error in its box is computed:
//! - `poses`: each pose is certified ([`Robot::certify`]); `upper` is the largest upper
//!   bound (claimed only when every pose has one), `lower` the largest lower bound, with its
//!   pose and joint offsets as the witness;
//! - `region`, `theta_max`, `path`, `line`: [`certify_worst`] over the set.
//!
//! Robots of three joints take every target of their kind; robots of six (the Gough–Stewart
//! `hexapod`, `Robot::certify::<6>`) take boxes of positions with an orientation or a cap of
//! orientations (`region`, [`crate::sets::PoseSet::Spatial`]), and `poses`, `path`, `line`
//! of six coordinates (`x, y, z, phi, theta, sigma`).
//!
//! Then, with `max` the enclosure `[m⁻, m⁺]` of the exact decimal written
//! ([`decide`]):
//! - [`Verdict::Passed`]: `upper ≤ m⁻`, every part of the target certified (proved: the
//!   true maximum is at most `upper`, which is at most the exact `max`);
//! - [`Verdict::Violated`]: `lower > m⁺` (proved: `lower` is a verified error at an actual
//!   nominal pose and joint error, the witness, kept in the result);
//! - [`Verdict::Undecided`] otherwise, with the reason: the bounds straddle `max`, a pose or
//!   part of the target could not be certified (e.g. a singularity may be within reach), or
//!   a budget ran out.
//!
//! The overall verdict ([`GateReport::verdict`]) is `violated` when any requirement is
//! (a proof wins over an open question), else `undecided` when any is, else `passed`; the
//! command line's exit codes are 1, 3 and 0 ([`GateReport::exit_code`]), 2 for invalid input
//! (a [`GateError`] or a bad design file).
//!
//! The gate returns data: a [`RequirementResult`] says why it is not passed as a [`Reason`]
//! (the witness, the bounds, the failed pose or part), and its texts for people (the
//! reasons, the JSON of `check`, the error messages of [`GateError`]) are made in
//! [`crate::output::gate`].

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;
use serde_json::Value;

use crate::arith::interval::Interval;
use crate::arith::quantity::Kind;
use crate::arith::scalar::Real;
use crate::certify::robots::{Robot, RobotError};
use crate::certify::{Method, Request};
use crate::design::requirement::count_word;
use crate::design::{Design, Requirement, Target};
use crate::sets::PoseSet;
use crate::solve::bnb::{Options, Status};
use crate::solve::problem::SetupError;
use crate::solve::sources::{SourceOptions, SourcesError};
use crate::study::worst::{certify_worst, set_of_target, FailedPart, WorstSpec};

/// The JSON schema identifier of [`crate::output::gate::json`]; bumped on any incompatible change.
pub const CHECK_SCHEMA: &str = "robacc-verify/check/1";

/// What the gate decided about one requirement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Proved to hold: `upper ≤ max`.
    Passed,
    /// Proved violated: `lower > max`, at the witness.
    Violated,
    /// Not decided (see the reason).
    Undecided,
}

impl Verdict {
    /// The JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Passed => "passed",
            Verdict::Violated => "violated",
            Verdict::Undecided => "undecided",
        }
    }
}

/// Decides a requirement from certified bounds: `Violated` when `lower > max.sup()`,
/// `Passed` when the whole target is certified (`complete`) and `upper ≤ max.inf()`, else
/// `Undecided`. `max` encloses the exact maximum allowed; a NaN never decides anything.
pub fn decide(lower: Option<f64>, upper: Option<f64>, complete: bool, max: Interval) -> Verdict {
    if lower.is_some_and(|l| l > max.sup()) {
        Verdict::Violated
    } else if complete && upper.is_some_and(|u| u <= max.inf()) {
        Verdict::Passed
    } else {
        Verdict::Undecided
    }
}

/// Options of a gate run.
#[derive(Clone, Debug, Default)]
pub struct GateOptions {
    /// Budgets and options of the certificates. `rel_tol` is replaced by each requirement's
    /// gap; `max_boxes` and `max_time` apply per pose and measure for `poses`, per study for
    /// regions and paths (see [`WorstSpec::options`]).
    pub options: Options,
}

/// Why a requirement could not be checked (invalid input: exit code 2). Its message
/// (`Display`) is written in [`crate::output::gate`].
#[derive(Debug)]
pub enum GateError {
    /// The design has no `[[requirement]]` tables.
    NoRequirements,
    /// A requirement that cannot be evaluated (an unreadable path file, a set the study
    /// refuses, ε of the wrong size).
    Requirement {
        /// The requirement's name.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// A pose of a `poses` requirement cannot be set up (unreachable, or its ε refused).
    Pose {
        /// The requirement's name.
        name: String,
        /// The pose's index in the list (0-based).
        index: usize,
        /// The pose (SI, nearest doubles).
        pose: Vec<f64>,
        /// Which coordinates are angles.
        is_angle: Vec<bool>,
        /// Why.
        source: SetupError,
    },
    /// The robot of the design could not be built.
    Robot(RobotError),
}

impl From<RobotError> for GateError {
    fn from(e: RobotError) -> GateError {
        GateError::Robot(e)
    }
}

/// Why a requirement is not passed: the data its reason text is made of.
#[derive(Clone, Debug, PartialEq)]
pub enum Reason {
    /// Proved violated at the result's witness; `eps` is the joint box's half-widths (SI),
    /// to show the witness's offsets in units of ε.
    Violated {
        /// ε of each joint (SI, nearest doubles).
        eps: Vec<f64>,
    },
    /// The certified bounds straddle `max`; `why` says why the gap was not met, when the
    /// certificate said so (for `poses`, at pose `pose`).
    Straddle {
        /// The certified lower bound (SI).
        lower: Option<f64>,
        /// The certified upper bound (SI).
        upper: Option<f64>,
        /// The pose (0-based index) whose certificate's reason is `why`.
        pose: Option<usize>,
        /// Why the gap is not met (the certificate's reason).
        why: Option<String>,
    },
    /// A pose of a `poses` target is not certified (the first of `1 + more`).
    PoseNotCertified {
        /// The pose's index (0-based).
        index: usize,
        /// The pose (SI).
        pose: Vec<f64>,
        /// The certificate's reason.
        why: String,
        /// How many more poses are not certified.
        more: usize,
    },
    /// No bound for a part of a region or path (the first of `1 + more`).
    PartFailed {
        /// The part's extent in pose coordinates (SI).
        extent: Vec<[f64; 2]>,
        /// Why.
        why: String,
        /// How many more parts failed.
        more: usize,
    },
    /// The study returned no bound for the requirement's measure.
    NoBound,
}

/// Where along a path a witness lies.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Along {
    /// Segment index (0-based, between vertices `segment` and `segment + 1`).
    pub segment: usize,
    /// Fraction along the segment, in `[0, 1]`.
    pub fraction: f64,
}

/// The worst verified point of a requirement: the nominal pose and joint offsets at which
/// the error `value` (a guaranteed lower bound of the true error there) was evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct GateWitness {
    /// The nominal pose (user-facing coordinates, SI: the nearest doubles of the pose), every
    /// coordinate of the robot.
    pub pose: Vec<f64>,
    /// Joint offsets `t = q − q0` (SI), inside their boxes.
    pub offset: Vec<f64>,
    /// The verified error there (SI): the requirement's `lower`.
    pub value: f64,
    /// For paths: where along the path.
    pub along: Option<Along>,
    /// For `poses`: the pose's index in the list (0-based).
    pub pose_index: Option<usize>,
}

/// The result of one requirement.
#[derive(Clone, Debug)]
pub struct RequirementResult {
    /// The requirement as written.
    pub requirement: Requirement,
    /// SI unit of the bounds: `m` or `rad`.
    pub unit: &'static str,
    /// The decision.
    pub verdict: Verdict,
    /// Guaranteed lower bound of the maximum (SI), attained at `witness`.
    pub lower: Option<f64>,
    /// Guaranteed upper bound of the maximum over the whole target (SI); `None` when some
    /// pose or part is not certified.
    pub upper: Option<f64>,
    /// Status of the bounds: `certified` (whole target, gap met), `budget_exhausted` (whole
    /// target, gap not met), `not_certified` (some pose or part without a bound).
    pub status: Status,
    /// Why the verdict is not `passed` (the violating point, what straddles, what failed);
    /// [`crate::output::gate::reason_text`] says it in words.
    pub reason: Option<Reason>,
    /// The worst verified point.
    pub witness: Option<GateWitness>,
    /// Parts of a region or path for which no bound is claimed.
    pub failed: Vec<FailedPart>,
    /// Nominal poses certified (`poses`) or cells of poses processed (regions, paths).
    pub evaluated: usize,
    /// Wall time (s).
    pub elapsed_s: f64,
}

/// The result of a gate run.
#[derive(Clone, Debug)]
pub struct GateReport {
    /// The robot's name.
    pub robot: String,
    /// The design (as in the pose report).
    pub design: std::sync::Arc<Value>,
    /// Names of the pose coordinates.
    pub pose_labels: Vec<&'static str>,
    /// Which pose coordinates are angles.
    pub pose_is_angle: Vec<bool>,
    /// Which joints are revolute.
    pub joint_is_angle: Vec<bool>,
    /// One result per requirement, in file order.
    pub results: Vec<RequirementResult>,
    /// Wall time (s).
    pub elapsed_s: f64,
}

impl GateReport {
    /// `violated` if any requirement is violated, else `undecided` if any is undecided, else
    /// `passed`.
    pub fn verdict(&self) -> Verdict {
        let any = |v| self.results.iter().any(|r| r.verdict == v);
        if any(Verdict::Violated) {
            Verdict::Violated
        } else if any(Verdict::Undecided) {
            Verdict::Undecided
        } else {
            Verdict::Passed
        }
    }

    /// The command line's exit code: 0 passed, 1 violated, 3 undecided.
    pub fn exit_code(&self) -> u8 {
        match self.verdict() {
            Verdict::Passed => 0,
            Verdict::Violated => 1,
            Verdict::Undecided => 3,
        }
    }

    /// How many requirements have each verdict: `(passed, violated, undecided)`.
    pub fn counts(&self) -> (usize, usize, usize) {
        let n = |v| self.results.iter().filter(|r| r.verdict == v).count();
        (
            n(Verdict::Passed),
            n(Verdict::Violated),
            n(Verdict::Undecided),
        )
    }
}

/// The robot a design describes: the built-in it names (`robot = "3rpr"`, reported under the
/// built-in's name), or the design's own robot.
pub fn robot_of(design: &Design) -> Result<Robot, RobotError> {
    match design.builtin() {
        Some(name) => Ok(Robot::by_name(name, None)?.with_tolerances(design.tolerances.clone())),
        None => Robot::from_design(design.clone()),
    }
}

/// Certifies and decides every requirement, in order (poses of a requirement in parallel on
/// rayon's current pool).
///
/// ```
/// use robacc_verify::study::gate::{check, robot_of, GateOptions, Verdict};
/// use robacc_verify::Design;
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// // max = "100um" at two poses of the built-in 3-RPR: proved violated at the second.
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/designs/gate-fails.toml");
/// let design = Design::load(file)?;
/// let robot = robot_of(&design)?;
/// let report = check(&robot, &design.requirements, &GateOptions::default())?;
/// assert_eq!((report.verdict(), report.exit_code(), report.counts()), (Verdict::Violated, 1, (0, 1, 0)));
/// let r = &report.results[0];
/// // A verified error of 115.85 µm > 100 µm, at nominal pose 2, (-100 mm, -100 mm, 10°).
/// let lower = r.lower.ok_or("a lower bound")?;
/// assert!((115.84e-6..115.86e-6).contains(&lower), "{lower}");
/// assert_eq!(r.witness.as_ref().and_then(|w| w.pose_index), Some(1));
/// # Ok(())
/// # }
/// ```
pub fn check(
    robot: &Robot,
    requirements: &[Requirement],
    opts: &GateOptions,
) -> Result<GateReport, GateError> {
    let start = Instant::now();
    if requirements.is_empty() {
        return Err(GateError::NoRequirements);
    }
    let results = requirements
        .iter()
        .map(|r| check_one(robot, r, opts))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(GateReport {
        robot: robot.name().to_string(),
        design: std::sync::Arc::new(robot.design_json().clone()),
        pose_labels: robot.pose_labels(),
        pose_is_angle: robot.pose_is_angle(),
        joint_is_angle: robot.joint_is_angle(),
        results,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// Certifies and decides one requirement.
pub(crate) fn check_one(
    robot: &Robot,
    req: &Requirement,
    opts: &GateOptions,
) -> Result<RequirementResult, GateError> {
    let start = Instant::now();
    let err = |message: String| GateError::Requirement {
        name: req.name.clone(),
        message,
    };
    let dof = robot.dof();
    let options = Options {
        rel_tol: req.gap(),
        ..opts.options.clone()
    };
    let mut r = match (dof, &req.target) {
        (3, Target::Poses(poses)) => {
            check_poses(robot, req, poses, eps_of::<3>(robot, req)?, &options)?
        }
        (6, Target::Poses(poses)) => {
            check_poses(robot, req, poses, eps_of::<6>(robot, req)?, &options)?
        }
        (3 | 6, target) => {
            let eps = if dof == 3 {
                eps_of::<3>(robot, req)?.to_vec()
            } else {
                eps_of::<6>(robot, req)?.to_vec()
            };
            let set = set_of_target(robot, target)
                .map_err(err)?
                .ok_or_else(|| err("expected a set of poses".into()))?;
            check_set(robot, req, set, eps, options)?
        }
        _ => {
            return Err(err(format!(
                "the gate handles robots of three or six joints; {} has {}",
                robot.name(),
                dof
            )))
        }
    };
    r.elapsed_s = start.elapsed().as_secs_f64();
    Ok(r)
}

/// ε of the `N` joints of a requirement: its `eps`, or the robot's default.
fn eps_of<const N: usize>(robot: &Robot, req: &Requirement) -> Result<[Real; N], GateError> {
    let err = |message: String| GateError::Requirement {
        name: req.name.clone(),
        message,
    };
    match &req.eps {
        Some(e) => e.to_array::<N>().ok_or_else(|| {
            err(format!(
                "eps has {} values; {} has {} joints",
                e.len(),
                robot.name(),
                N
            ))
        }),
        None => robot.default_eps_n::<N>().ok_or_else(|| {
            err(format!(
                "the robot's default eps is not of {} joints",
                count_word(N)
            ))
        }),
    }
}

pub(crate) fn si_unit(kind: Kind) -> &'static str {
    match kind {
        Kind::Length => "m",
        Kind::Angle => "rad",
    }
}

/// A result with nothing decided yet.
fn result_of(req: &Requirement) -> RequirementResult {
    RequirementResult {
        requirement: req.clone(),
        unit: si_unit(req.kind),
        verdict: Verdict::Undecided,
        lower: None,
        upper: None,
        status: Status::NotCertified,
        reason: None,
        witness: None,
        failed: Vec::new(),
        evaluated: 0,
        elapsed_s: 0.0,
    }
}

/// Certifies every pose of a `poses` target on a robot of `N` joints (3 or 6) and decides.
fn check_poses<const N: usize>(
    robot: &Robot,
    req: &Requirement,
    poses: &[Vec<Real>],
    eps: [Real; N],
    options: &Options,
) -> Result<RequirementResult, GateError> {
    let poses = poses
        .iter()
        .enumerate()
        .map(|(k, p)| {
            <[Real; N]>::try_from(p.as_slice()).map_err(|_| GateError::Requirement {
                name: req.name.clone(),
                message: format!(
                    "pose {} has {} coordinates; {} has {} ({})",
                    k + 1,
                    p.len(),
                    robot.name(),
                    N,
                    robot.pose_labels().join(", ")
                ),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    // With the design's tolerances and clearances: the certificate over
    // all sources at each pose.
    let tolerances = robot.has_tolerances();
    let pose_err = |k: usize, pose: &[Real; N], e: SetupError| GateError::Pose {
        name: req.name.clone(),
        index: k,
        pose: pose.iter().map(|c| c.f).collect(),
        is_angle: robot.pose_is_angle(),
        source: e,
    };
    let reports = poses
        .par_iter()
        .enumerate()
        .map(|(k, pose)| {
            if tolerances {
                let sources = robot
                    .sources(&eps, None)
                    .ok_or_else(|| GateError::Requirement {
                        name: req.name.clone(),
                        message: "tolerances are not supported for this family".into(),
                    })?;
                let opts = SourceOptions {
                    rel_tol: options.rel_tol,
                    ..SourceOptions::default()
                };
                let rep = robot
                    .certify_sources(pose, &sources, &opts)
                    .map_err(|e| match e {
                        SourcesError::Setup(s) => pose_err(k, pose, s),
                        other => GateError::Requirement {
                            name: req.name.clone(),
                            message: other.to_string(),
                        },
                    })?;
                return Ok(rep
                    .measures
                    .iter()
                    .map(|m| Bound {
                        key: m.key,
                        status: m.status_value,
                        lower: m.lower,
                        upper: m.upper,
                        reason: m.reason.clone(),
                        offset: m.witness.as_ref().map(|w| w.joints.clone()),
                    })
                    .collect::<Vec<_>>());
            }
            let request = Request {
                pose: *pose,
                eps,
                options: options.clone(),
                method: Method::Both,
                edges: None,
            };
            let rep = robot.certify(&request).map_err(|e| pose_err(k, pose, e))?;
            Ok(rep
                .measures
                .iter()
                .map(|m| Bound {
                    key: m.key,
                    status: m.status,
                    lower: m.lower,
                    upper: m.upper,
                    reason: m.reason.clone(),
                    offset: m.witness.as_ref().map(|w| w.offset.clone()),
                })
                .collect::<Vec<_>>())
        })
        .collect::<Result<Vec<_>, GateError>>()?;
    let mut r = result_of(req);
    r.evaluated = poses.len();
    let mut upper = Some(f64::NEG_INFINITY);
    let mut status = Status::Certified;
    let mut first_failure: Option<(usize, String)> = None;
    let mut failures = 0usize;
    let mut budget: Option<(usize, String)> = None;
    for (k, rep) in reports.iter().enumerate() {
        let m =
            rep.iter()
                .find(|m| m.key == req.measure)
                .ok_or_else(|| GateError::Requirement {
                    name: req.name.clone(),
                    message: format!("robot {} has no measure {:?}", robot.name(), req.measure),
                })?;
        match (m.status, m.upper) {
            (Status::NotCertified, _) | (_, None) => {
                upper = None;
                status = Status::NotCertified;
                failures += 1;
                first_failure.get_or_insert_with(|| {
                    let why = m.reason.as_deref().unwrap_or("no reason given");
                    (k, why.to_string())
                });
            }
            (s, Some(u)) => {
                upper = upper.map(|v| v.max(u));
                if s == Status::BudgetExhausted {
                    if status == Status::Certified {
                        status = Status::BudgetExhausted;
                    }
                    budget.get_or_insert_with(|| {
                        let why = m.reason.as_deref().unwrap_or("budget exhausted");
                        (k, why.to_string())
                    });
                }
            }
        }
        if let (Some(l), Some(w)) = (m.lower, &m.offset) {
            if r.lower.is_none_or(|b| l > b) {
                r.lower = Some(l);
                let p = &poses[k];
                r.witness = Some(GateWitness {
                    pose: p.iter().map(|c| c.f).collect(),
                    offset: w.clone(),
                    value: l,
                    along: None,
                    pose_index: Some(k),
                });
            }
        }
    }
    r.upper = upper;
    r.status = status;
    r.verdict = decide(r.lower, r.upper, status != Status::NotCertified, req.max.iv);
    r.reason = match r.verdict {
        Verdict::Passed => None,
        Verdict::Violated => r.witness.as_ref().map(|_| Reason::Violated {
            eps: eps.iter().map(|e| e.f).collect(),
        }),
        Verdict::Undecided => Some(match first_failure {
            Some((index, why)) => Reason::PoseNotCertified {
                index,
                pose: poses[index].iter().map(|c| c.f).collect(),
                why,
                more: failures - 1,
            },
            None => Reason::Straddle {
                lower: r.lower,
                upper: r.upper,
                pose: budget.as_ref().map(|b| b.0),
                why: budget.map(|b| b.1),
            },
        }),
    };
    Ok(r)
}

/// One measure's bounds at one pose, from either certificate.
struct Bound {
    key: &'static str,
    status: Status,
    lower: Option<f64>,
    upper: Option<f64>,
    reason: Option<String>,
    /// The joint offsets of the lower bound's point.
    offset: Option<Vec<f64>>,
}

fn check_set(
    robot: &Robot,
    req: &Requirement,
    set: PoseSet,
    eps: Vec<Real>,
    options: Options,
) -> Result<RequirementResult, GateError> {
    let spec = WorstSpec {
        set,
        eps: eps.clone(),
        gap: req.gap(),
        options,
        measures: Some(vec![req.measure.to_string()]),
        // Stop as soon as the requirement is decided.
        threshold: Some(req.max.iv),
        // With the design's tolerances and clearances: over every source.
        sources: if robot.has_tolerances() {
            Some(
                robot
                    .sources(&eps, None)
                    .ok_or_else(|| GateError::Requirement {
                        name: req.name.clone(),
                        message: "tolerances are not supported for this family".into(),
                    })?,
            )
        } else {
            None
        },
    };
    let rep = certify_worst(robot, &spec).map_err(|e| GateError::Requirement {
        name: req.name.clone(),
        message: e.to_string(),
    })?;
    let mut r = result_of(req);
    r.evaluated = rep.cells;
    r.failed.clone_from(&rep.failed);
    let Some(m) = rep.measures.iter().find(|m| m.key == req.measure) else {
        r.reason = Some(Reason::NoBound);
        return Ok(r);
    };
    r.lower = m.lower;
    r.status = m.status;
    // `upper` covers the certified part only: claimed for the requirement only when nothing
    // failed.
    let complete = rep.failed.is_empty() && m.status != Status::NotCertified;
    r.upper = if complete { m.upper } else { None };
    r.witness = m.witness.as_ref().map(|w| GateWitness {
        pose: w.pose.to_vec(),
        offset: w.offsets.to_vec(),
        value: w.value,
        along: w.along.as_ref().map(|a| Along {
            segment: a.segment,
            fraction: a.fraction,
        }),
        pose_index: None,
    });
    r.verdict = decide(r.lower, r.upper, complete, req.max.iv);
    r.reason = match r.verdict {
        Verdict::Passed => None,
        Verdict::Violated => r.witness.as_ref().map(|_| Reason::Violated {
            eps: eps.iter().map(|e| e.f).collect(),
        }),
        Verdict::Undecided => Some(if let Some(f) = rep.failed.first() {
            Reason::PartFailed {
                extent: f.extent.clone(),
                why: f.reason.clone(),
                more: rep.failed.len() - 1,
            }
        } else {
            Reason::Straddle {
                lower: r.lower,
                upper: m.upper,
                pose: None,
                why: m.reason.clone().filter(|_| m.status != Status::Certified),
            }
        }),
    };
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iv(lo: f64, hi: f64) -> Interval {
        Interval::new(lo, hi).unwrap()
    }

    #[test]
    fn verdicts_compare_with_the_right_end_of_max() {
        let max = iv(1.0, 1.0 + 1e-15);
        // upper ≤ max.inf: passed; at max.sup (above the exact max possibly): not passed.
        assert_eq!(decide(Some(0.5), Some(1.0), true, max), Verdict::Passed);
        assert_eq!(
            decide(Some(0.5), Some(1.0 + 1e-15), true, max),
            Verdict::Undecided
        );
        // lower > max.sup: violated; lower inside the enclosure of max: not proved.
        assert_eq!(
            decide(Some(1.0 + 2e-15), None, false, max),
            Verdict::Violated
        );
        assert_eq!(
            decide(Some(1.0 + 1e-15), None, false, max),
            Verdict::Undecided
        );
        assert_eq!(decide(Some(1.0), Some(2.0), true, max), Verdict::Undecided);
        // A violation is a proof even when part of the target failed.
        assert_eq!(decide(Some(3.0), Some(4.0), false, max), Verdict::Violated);
        // Incomplete targets never pass; no bounds decide nothing; NaN decides nothing.
        assert_eq!(decide(Some(0.1), Some(0.2), false, max), Verdict::Undecided);
        assert_eq!(decide(None, None, true, max), Verdict::Undecided);
        assert_eq!(
            decide(Some(f64::NAN), Some(f64::NAN), true, max),
            Verdict::Undecided
        );
    }
}
