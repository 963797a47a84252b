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
//! Robots of three joints take every target; robots of six (the Gough–Stewart `hexapod`,
//! `Robot::certify::<6>`) take `poses` targets only, six coordinates per pose
//! (`x, y, z, phi, theta, sigma`): the region and path studies handle three joints, so the
//! other targets are refused ([`GateError::Requirement`], naming the requirement and the
//! target; the design parser refuses them first).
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

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;
use serde_json::{json, Value};

use crate::bnb::{Options, Status};
use crate::certify::{Method, Request};
use crate::design::requirement::{count_word, parse_path, unsupported_target};
use crate::design::{Design, Family, Requirement, Target};
use crate::interval::Interval;
use crate::problem::SetupError;
use crate::quantity::{Kind, Unit};
use crate::report::{format_sig, Round};
use crate::robots::{Robot, RobotError};
use crate::scalar::Real;
use crate::study::worst::{certify_worst, FailedPart, PoseSet, WorstSpec};

/// The JSON schema identifier of [`GateReport::to_json`]; bumped on any incompatible change.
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

/// Why a requirement could not be checked (invalid input: exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum GateError {
    /// The design has no `[[requirement]]` tables.
    #[error("the design has no [[requirement]] tables: nothing to check")]
    NoRequirements,
    /// A requirement that cannot be evaluated (an unreachable pose, an unreadable path file,
    /// a set the study refuses).
    #[error("requirement \"{name}\": {message}")]
    Requirement {
        /// The requirement's name.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// The robot of the design could not be built.
    #[error(transparent)]
    Robot(#[from] RobotError),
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
    /// Why the verdict is not `passed` (the violating point, what straddles, what failed).
    pub reason: Option<String>,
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

    /// The report as JSON, schema `robacc-verify/check/1`:
    ///
    /// ```text
    /// {
    ///   "schema": "robacc-verify/check/1", "version": "<tool version>",
    ///   "design": {..}, "robot": "3rpr",
    ///   "verdict": "passed" | "violated" | "undecided", "exit_code": 0 | 1 | 3,
    ///   "counts": {"passed": n, "violated": n, "undecided": n},
    ///   "units": {"pose": {"x": "m", ..}, "joints": ["rad", ..]},
    ///   "requirements": [{
    ///       "name", "measure", "unit": "m" | "rad",
    ///       "max": 2e-5,                     // SI, nearest double of the exact decimal
    ///       "max_text": "20um",              // as written
    ///       "target": {"kind": "poses", "poses": [[..], ..]} | {"kind": "region", "region",
    ///                 "phi"} | {"kind": "tilt", "theta_max", "sigma"} | {"kind": "path",
    ///                 "file"} | {"kind": "line", "from": [..], "to": [..]},
    ///       "eps": [..] | null, "gap": 1e-4,
    ///       "verdict", "lower", "upper", "status", "reason",   // the pose report's shape
    ///       "witness": {"pose": {"x": .., ..}, "offset": [..], "value", "along":
    ///                   {"segment", "fraction"} | null, "pose_index": k | null} | null,
    ///       "failed": [{"extent": [[lo, hi] x3], "along": [segment, [f0, f1]] | null,
    ///                   "reason"}],
    ///       "evaluated": n, "elapsed_s": s}],
    ///   "elapsed_s": s
    /// }
    /// ```
    /// Values are SI (the `unit` of each requirement; pose and joint units in `units`).
    pub fn to_json(&self) -> Value {
        let unit = |a: bool| if a { "rad" } else { "m" };
        let pose_units: serde_json::Map<String, Value> = self
            .pose_labels
            .iter()
            .zip(&self.pose_is_angle)
            .map(|(l, a)| (l.to_string(), unit(*a).into()))
            .collect();
        let pose_obj = |p: &[f64]| -> Value {
            let m: serde_json::Map<String, Value> = self
                .pose_labels
                .iter()
                .zip(p)
                .map(|(l, v)| (l.to_string(), json!(v)))
                .collect();
            Value::Object(m)
        };
        let reqs: Vec<Value> = self
            .results
            .iter()
            .map(|r| {
                let q = &r.requirement;
                let target = match &q.target {
                    Target::Poses(p) => json!({
                        "kind": "poses",
                        "poses": p
                            .iter()
                            .map(|p| p.iter().map(|c| c.f).collect::<Vec<_>>())
                            .collect::<Vec<_>>(),
                    }),
                    Target::Region { region, phi } => {
                        json!({"kind": "region", "region": region, "phi": phi})
                    }
                    Target::Tilt { theta_max, sigma } => {
                        json!({"kind": "tilt", "theta_max": theta_max, "sigma": sigma})
                    }
                    Target::Path { file, .. } => json!({"kind": "path", "file": file}),
                    Target::Line { from, to } => json!({
                        "kind": "line",
                        "from": from.map(|c| c.f),
                        "to": to.map(|c| c.f),
                    }),
                };
                let witness = r.witness.as_ref().map(|w| {
                    json!({
                        "pose": pose_obj(&w.pose),
                        "offset": w.offset,
                        "value": w.value,
                        "along": w.along,
                        "pose_index": w.pose_index,
                    })
                });
                let failed: Vec<Value> = r
                    .failed
                    .iter()
                    .map(|f| {
                        json!({
                            "extent": f.extent,
                            "along": f.along,
                            "reason": f.reason,
                        })
                    })
                    .collect();
                json!({
                    "name": q.name,
                    "measure": q.measure,
                    "unit": r.unit,
                    "max": q.max.f,
                    "max_text": q.max_text,
                    "target": target,
                    "eps": q.eps.map(|e| e.iter().map(|x| x.f).collect::<Vec<_>>()),
                    "gap": q.gap(),
                    "verdict": r.verdict,
                    "lower": r.lower,
                    "upper": r.upper,
                    "status": r.status,
                    "reason": r.reason,
                    "witness": witness,
                    "failed": failed,
                    "evaluated": r.evaluated,
                    "elapsed_s": r.elapsed_s,
                })
            })
            .collect();
        let (p, v, u) = self.counts();
        json!({
            "schema": CHECK_SCHEMA,
            "version": env!("CARGO_PKG_VERSION"),
            "design": &*self.design,
            "robot": self.robot,
            "verdict": self.verdict(),
            "exit_code": self.exit_code(),
            "counts": {"passed": p, "violated": v, "undecided": u},
            "units": {
                "pose": pose_units,
                "joints": self.joint_is_angle.iter().map(|a| unit(*a)).collect::<Vec<_>>(),
            },
            "requirements": reqs,
            "elapsed_s": self.elapsed_s,
        })
    }
}

/// The robot a design describes: the built-in it names (`robot = "3rpr"`, reported under the
/// built-in's name), or the design's own robot.
pub fn robot_of(design: &Design) -> Result<Robot, RobotError> {
    match design.builtin() {
        Some(name) => Robot::by_name(name, None),
        None => Robot::from_design(design.clone()),
    }
}

/// Certifies and decides every requirement, in order (poses of a requirement in parallel on
/// rayon's current pool).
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
pub fn check_one(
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
    if dof != 3 && !matches!(req.target, Target::Poses(_)) {
        return Err(err(unsupported_target(
            req.target.key(),
            dof,
            &robot.pose_labels(),
        )));
    }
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
        (3, target) => {
            let eps = eps_of::<3>(robot, req)?;
            let set = match target {
                Target::Region { region, phi } => {
                    PoseSet::from_texts(robot, Some(region), phi.as_deref(), None, None)
                }
                Target::Tilt { theta_max, sigma } => {
                    PoseSet::from_texts(robot, None, None, Some(theta_max), sigma.as_deref())
                }
                Target::Path { file, resolved } => {
                    let family = Family::from_name(robot.family())
                        .ok_or_else(|| err(format!("unknown family {}", robot.family())))?;
                    let text = std::fs::read_to_string(resolved)
                        .map_err(|e| err(format!("path {file:?}: cannot read the file: {e}")))?;
                    let vertices = parse_path(&text, family)
                        .map_err(|e| err(format!("path {}: {e}", resolved.display())))?;
                    Ok(PoseSet::Path { vertices })
                }
                Target::Line { from, to } => Ok(PoseSet::Path {
                    vertices: vec![*from, *to],
                }),
                Target::Poses(_) => unreachable!("handled above"),
            }
            .map_err(|e| err(e.to_string()))?;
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

fn si_unit(kind: Kind) -> &'static str {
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

/// The reason text of a proved violation.
fn violation_text(req: &Requirement, robot: &Robot, w: &GateWitness, eps: &[Real]) -> String {
    let where_ = match (&w.along, w.pose_index) {
        (Some(a), _) => format!(
            " (segment {}, {} of the way)",
            a.segment + 1,
            format_sig(a.fraction, 4, Round::Nearest)
        ),
        (None, Some(k)) => format!(" (pose {})", k + 1),
        _ => String::new(),
    };
    format!(
        "proved violated: error ≥ {} > max {} at nominal pose {}{where_}, joint offsets {}",
        show(w.value, req, Round::Down),
        show_max(req),
        pose_text(&w.pose, &robot.pose_is_angle()),
        offsets_text(&w.offset, eps)
    )
}

fn straddle_text(req: &Requirement, lower: Option<f64>, upper: Option<f64>) -> String {
    format!(
        "the certified bounds [{}, {}] straddle max {}",
        lower.map_or("–".into(), |l| show(l, req, Round::Down)),
        upper.map_or("–".into(), |u| show(u, req, Round::Up)),
        show_max(req)
    )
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
    let reports = poses
        .par_iter()
        .enumerate()
        .map(|(k, pose)| {
            let request = Request {
                pose: *pose,
                eps,
                options: options.clone(),
                method: Method::Both,
                edges: None,
            };
            robot.certify(&request).map_err(|e| {
                let what = match e {
                    SetupError::Pose(_) | SetupError::Dof { .. } => "",
                    SetupError::Eps { .. } => "eps at ",
                };
                GateError::Requirement {
                    name: req.name.clone(),
                    message: format!(
                        "{what}pose {} {}: {e}",
                        k + 1,
                        pose_text(&pose.map(|c| c.f), &robot.pose_is_angle())
                    ),
                }
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut r = result_of(req);
    r.evaluated = poses.len();
    let mut upper = Some(f64::NEG_INFINITY);
    let mut status = Status::Certified;
    let mut first_failure: Option<String> = None;
    let mut failures = 0usize;
    let mut budget: Option<String> = None;
    for (k, rep) in reports.iter().enumerate() {
        let m = rep
            .measure(req.measure)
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
                    format!(
                        "pose {} {} not certified: {}",
                        k + 1,
                        pose_text(&poses[k].map(|c| c.f), &robot.pose_is_angle()),
                        m.reason.as_deref().unwrap_or("no reason given")
                    )
                });
            }
            (s, Some(u)) => {
                upper = upper.map(|v| v.max(u));
                if s == Status::BudgetExhausted {
                    if status == Status::Certified {
                        status = Status::BudgetExhausted;
                    }
                    budget.get_or_insert_with(|| {
                        format!(
                            "pose {}: {}",
                            k + 1,
                            m.reason.as_deref().unwrap_or("budget exhausted")
                        )
                    });
                }
            }
        }
        if let (Some(l), Some(w)) = (m.lower, &m.witness) {
            if r.lower.is_none_or(|b| l > b) {
                r.lower = Some(l);
                let p = &poses[k];
                r.witness = Some(GateWitness {
                    pose: p.iter().map(|c| c.f).collect(),
                    offset: w.offset.clone(),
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
        Verdict::Violated => r
            .witness
            .as_ref()
            .map(|w| violation_text(req, robot, w, &eps)),
        Verdict::Undecided => Some(match first_failure {
            Some(f) if failures > 1 => format!("{f} (and {} more poses)", failures - 1),
            Some(f) => f,
            None => {
                let s = straddle_text(req, r.lower, r.upper);
                match budget {
                    Some(b) => format!("{s}; {b}"),
                    None => s,
                }
            }
        }),
    };
    Ok(r)
}

fn check_set(
    robot: &Robot,
    req: &Requirement,
    set: PoseSet,
    eps: [Real; 3],
    options: Options,
) -> Result<RequirementResult, GateError> {
    let spec = WorstSpec {
        set,
        eps,
        gap: req.gap(),
        options,
        measures: Some(vec![req.measure.to_string()]),
        // Stop as soon as the requirement is decided.
        threshold: Some(req.max.iv),
    };
    let rep = certify_worst(robot, &spec).map_err(|e| GateError::Requirement {
        name: req.name.clone(),
        message: e.to_string(),
    })?;
    let mut r = result_of(req);
    r.evaluated = rep.cells;
    r.failed.clone_from(&rep.failed);
    let Some(m) = rep.measures.iter().find(|m| m.key == req.measure) else {
        r.reason = Some(format!(
            "the study returned no bound for measure {}",
            req.measure
        ));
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
        Verdict::Violated => r
            .witness
            .as_ref()
            .map(|w| violation_text(req, robot, w, &eps)),
        Verdict::Undecided => Some(if let Some(f) = rep.failed.first() {
            let more = match rep.failed.len() {
                1 => String::new(),
                n => format!(" (and {} more parts)", n - 1),
            };
            format!(
                "no bound for part of the target, {}: {}{more}",
                extent_text(&f.extent, &robot.pose_labels(), &robot.pose_is_angle()),
                f.reason
            )
        } else {
            let s = straddle_text(req, r.lower, m.upper);
            match &m.reason {
                Some(why) if m.status != Status::Certified => format!("{s}; {why}"),
                _ => s,
            }
        }),
    };
    Ok(r)
}

/// The display unit of a requirement: the unit its `max` was written in, or µm / deg for a
/// bare SI number.
pub fn display_unit(req: &Requirement) -> Unit {
    req.max_unit.unwrap_or(match req.kind {
        Kind::Length => Unit::Um,
        Kind::Angle => Unit::Deg,
    })
}

/// The name of a display unit (`µm`, `deg`, `arcsec`, …).
pub fn unit_name(u: Unit) -> &'static str {
    match u {
        Unit::M => "m",
        Unit::Cm => "cm",
        Unit::Mm => "mm",
        Unit::Um => "µm",
        Unit::Rad => "rad",
        Unit::Mrad => "mrad",
        Unit::Urad => "µrad",
        Unit::Deg => "deg",
        Unit::Arcmin => "arcmin",
        Unit::Arcsec => "arcsec",
    }
}

/// The enclosure of the factor from SI to a unit.
fn per_si(u: Unit) -> Interval {
    let p = Interval::point;
    match u {
        Unit::M | Unit::Rad => p(1.0),
        Unit::Cm => p(100.0),
        Unit::Mm | Unit::Mrad => p(1e3),
        Unit::Um | Unit::Urad => p(1e6),
        Unit::Deg => p(180.0) / Interval::PI,
        Unit::Arcmin => p(10_800.0) / Interval::PI,
        Unit::Arcsec => p(648_000.0) / Interval::PI,
    }
}

/// An SI value in a unit, to `digits` significant digits, with the unit name; rounded as
/// `round` says (the conversion is outward rounded, so a printed lower bound is never above
/// the exact converted value and a printed upper bound never below).
pub fn format_in(si: f64, unit: Unit, digits: usize, round: Round) -> String {
    let v = Interval::point(si) * per_si(unit);
    let x = match round {
        Round::Down => v.inf(),
        Round::Up => v.sup(),
        Round::Nearest => v.mid(),
    };
    format!("{} {}", format_sig(x, digits, round), unit_name(unit))
}

/// A bound of a requirement in its display unit (6 significant digits).
fn show(si: f64, req: &Requirement, round: Round) -> String {
    format_in(si, display_unit(req), 6, round)
}

/// `max` as written, with a space before its unit (`20 µm`).
pub fn show_max(req: &Requirement) -> String {
    match req.max_unit {
        Some(u) => {
            let t = req.max_text.trim();
            let split = t
                .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-')))
                .unwrap_or(t.len());
            format!("{} {}", &t[..split], unit_name(u))
        }
        None => format!("{} {}", req.max_text.trim(), si_unit(req.kind)),
    }
}

/// A pose in user units: `(50 mm, 20 mm, 5°)` (any number of coordinates).
pub fn pose_text(p: &[f64], is_angle: &[bool]) -> String {
    let v: Vec<String> = p
        .iter()
        .zip(is_angle)
        .map(|(v, &a)| {
            if a {
                format!("{}°", format_sig(v.to_degrees(), 7, Round::Nearest))
            } else {
                format!("{} mm", format_sig(v * 1e3, 7, Round::Nearest))
            }
        })
        .collect();
    format!("({})", v.join(", "))
}

/// Joint offsets in units of ε: `(+1,-1,+0.37)·ε` (one per joint).
pub fn offsets_text(offset: &[f64], eps: &[Real]) -> String {
    let v: Vec<String> = offset
        .iter()
        .zip(eps)
        .map(|(t, e)| {
            let r = t / e.f;
            if (r - r.round()).abs() <= 1e-9 {
                match r.round() {
                    0.0 => "0".to_string(),
                    k => format!("{k:+}"),
                }
            } else {
                format!("{r:+.3}")
            }
        })
        .collect();
    format!("({})·ε", v.join(","))
}

/// The extent of a failed part: `x ∈ [a, b] mm, y ∈ …`.
fn extent_text(e: &[[f64; 2]; 3], labels: &[&str], is_angle: &[bool]) -> String {
    let v: Vec<String> = (0..3)
        .map(|k| {
            let (s, u) = if is_angle[k] {
                (180.0 / std::f64::consts::PI, "°")
            } else {
                (1e3, " mm")
            };
            format!(
                "{} ∈ [{}, {}]{u}",
                labels[k],
                format_sig(e[k][0] * s, 5, Round::Nearest),
                format_sig(e[k][1] * s, 5, Round::Nearest)
            )
        })
        .collect();
    v.join(", ")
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

    #[test]
    fn values_in_units_round_outward() {
        // 20 µm exactly; 1 arcsec = π/648000 rad.
        assert_eq!(format_in(2e-5, Unit::Um, 6, Round::Nearest), "20 µm");
        let arcsec = std::f64::consts::PI / 648_000.0;
        let down = format_in(arcsec, Unit::Arcsec, 6, Round::Down);
        let up = format_in(arcsec, Unit::Arcsec, 6, Round::Up);
        let num = |s: &str| s.trim_end_matches(" arcsec").parse::<f64>().unwrap();
        // The exact value is 1: a lower bound printed down, an upper bound printed up.
        assert!(num(&down) <= 1.0 && num(&down) >= 1.0 - 1e-5, "{down}");
        assert!(num(&up) >= 1.0 && num(&up) <= 1.0 + 1e-5, "{up}");
        assert_eq!(
            format_in(0.5f64.to_radians(), Unit::Deg, 3, Round::Nearest),
            "0.5 deg"
        );
    }
}
