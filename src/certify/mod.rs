//! Certifying one nominal pose: both measures, the float corner value beside each, and the
//! cross-check between them. Returns a [`PoseReport`] (serialisable; the binary prints it).

pub mod robots;
pub mod sources;
pub mod summary;

use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use crate::arith::interval::Interval;
use crate::arith::scalar::Real;
use crate::model::measure::Measure;
use crate::model::{Model, PoseError};
use crate::solve::bnb::{maximise, Options, Stats, Status};
use crate::solve::corners::{FloatKinematics, SampleMax};
use crate::solve::fastpath::{analyse, Condition, FastPath};
use crate::solve::problem::{Problem, SetupError};

/// Which computations to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Float corner values only (with the fast-path proof when available).
    Corners,
    /// Branch-and-bound certificate only.
    Certify,
    /// Both, cross-checked (default).
    #[default]
    Both,
}

/// What to certify and how.
#[derive(Clone, Debug)]
pub struct Request<const N: usize> {
    /// Nominal pose, user-facing coordinates, exact values.
    pub pose: [Real; N],
    /// Input error bound per joint, exact values.
    pub eps: [Real; N],
    /// Branch-and-bound options.
    pub options: Options,
    /// Which computations to run.
    pub method: Method,
    /// Also sample this many interior points on every edge of the box (paper's method).
    pub edges: Option<usize>,
}

impl<const N: usize> Request<N> {
    /// A request with the default options (relative tolerance 1e-6, no absolute tolerance,
    /// budgets of 200 000 boxes and 30 s per measure), the default method
    /// ([`Method::Both`]: the corner fast path, branch and bound where it cannot prove the
    /// corners exact) and no edge sampling.
    ///
    /// ```
    /// use robacc_verify::{Real, Request};
    /// let req = Request::new([Real::decimal("0.05").unwrap(); 3], [Real::decimal("2e-4").unwrap(); 3]);
    /// assert_eq!(req.options.rel_tol, 1e-6);
    /// ```
    pub fn new(pose: [Real; N], eps: [Real; N]) -> Request<N> {
        Request {
            pose,
            eps,
            options: Options::default(),
            method: Method::default(),
            edges: None,
        }
    }
}

/// A point of the input-error box and the verified value there.
///
/// **`offset` is authoritative**: the witness is the point `q = q0 + offset` with `q0` the
/// *exact* nominal joints (the exact inverse kinematics of the pose as written) and `offset`
/// exactly the doubles given, each inside the exact box `|offset_k| ≤ ε_k`; `value` is a
/// guaranteed lower bound of the measure there. `q` is that point rounded to doubles, for
/// reading only: at a tiny ε the error at the rounded `q` can differ from `value` in the
/// leading digits.
#[derive(Clone, Debug, Serialize)]
pub struct Witness {
    /// Joint values `q0 + offset`, rounded to doubles (estimates of the exact point).
    pub q: Vec<f64>,
    /// Joint offsets from the exact nominal joints (exact doubles, inside the exact box).
    pub offset: Vec<f64>,
    /// Guaranteed lower bound of the measure at this point (SI).
    pub value: f64,
}

/// How the corner method compares with the certificate (the fast-path verdict).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Agreement {
    /// Proved by interval tests over the whole box: the maximum is at a corner, and the
    /// verified corner value is the certificate.
    CornersExact,
    /// Not proved, but the certified maximum is within the tolerance of the corner value.
    CornersAgree,
    /// The certified lower bound exceeds the corner value by more than the tolerance:
    /// the maximum is not at a corner and the corner method underestimates it.
    CornersUnderestimate,
    /// A certificate was attempted but the tolerance is not met (`budget_exhausted`): the
    /// corner value lies inside the proved `[lower, upper]`, whose gap is too wide to say
    /// whether the corners are the maximum. The gap is in the measure's `gap` / `rel_gap`.
    Undecided,
    /// Not proved and no certificate to compare with (`--method corners`).
    Unverified,
}

impl Agreement {
    /// The JSON spelling.
    pub fn as_str(&self) -> &'static str {
        match self {
            Agreement::CornersExact => "corners_exact",
            Agreement::CornersAgree => "corners_agree",
            Agreement::CornersUnderestimate => "corners_underestimate",
            Agreement::Undecided => "undecided",
            Agreement::Unverified => "unverified",
        }
    }
}

/// The corner fast path of one measure, as reported.
#[derive(Clone, Debug, Serialize)]
pub struct FastPathReport {
    /// The float corner maximum (the paper's method); the same value as
    /// [`MeasureReport::corner`], shared.
    pub corner: Option<Arc<SampleMax>>,
    /// The float maximum over edge samples (`--edges N`); boxed, as it is rare (a small
    /// report stays within the allocator's fast path).
    pub edges: Option<Box<SampleMax>>,
    /// The verdict.
    pub verdict: Agreement,
    /// The interval tests behind `corners_exact`.
    pub conditions: Vec<Condition>,
    /// Certified upper bounds of the variation of the direction of `∂X/∂q_k` over the box
    /// (deg), per joint (position and tilt).
    pub direction_variation_deg: Option<Vec<Option<f64>>>,
    /// When the certified maximum exceeds the corner value: by how much (SI): the certified
    /// lower bound minus the float corner value ([`FastPathReport::corner`], an estimate), so
    /// an estimate of the excess, not a bound.
    pub shortfall: Option<f64>,
    /// When the corners underestimate: the interior point where the larger value is attained
    /// (boxed, as it is rare).
    pub interior_witness: Option<Box<Witness>>,
}

/// The report of one measure.
///
/// Serialised as one entry of the pose report's `measures` object (see [`PoseReport`] for the
/// schema). Every value is in the measure's SI [`MeasureReport::unit`].
#[derive(Clone, Debug, Serialize)]
pub struct MeasureReport {
    /// Measure key (`position`, `orientation`, `tilt`, `torsion`).
    #[serde(skip)]
    pub key: &'static str,
    /// SI unit of the values: `m` or `rad`.
    pub unit: &'static str,
    /// Guaranteed lower bound of the maximum (SI), `None` when not computed.
    pub lower: Option<f64>,
    /// Guaranteed upper bound of the maximum (SI), `None` when none is proved.
    pub upper: Option<f64>,
    /// `upper − lower`, rounded up (SI), when both exist.
    pub gap: Option<f64>,
    /// `(upper − lower) / upper`, rounded up, when both exist and `upper > 0`.
    pub rel_gap: Option<f64>,
    /// Status of the bound.
    pub status: Status,
    /// Why it is not certified, or which budget ran out (one line, in the designer's terms).
    pub reason: Option<String>,
    /// The technical detail behind `reason` (which proof step failed, with its numbers).
    pub reason_detail: Option<String>,
    /// Where the lower bound is attained.
    pub witness: Option<Witness>,
    /// The float corner maximum (the paper's method), with its corner (shared with
    /// [`FastPathReport::corner`]).
    pub corner: Option<Arc<SampleMax>>,
    /// The corner fast path and its cross-check with the certificate.
    pub fast_path: FastPathReport,
    /// Branch-and-bound counters.
    pub stats: Stats,
}

impl MeasureReport {
    /// Sets `lower` and `upper` and the gaps derived from them (rounded up).
    fn set_bounds(&mut self, lower: Option<f64>, upper: Option<f64>) {
        self.lower = lower;
        self.upper = upper;
        (self.gap, self.rel_gap) = match (lower, upper) {
            (Some(l), Some(u)) => {
                let g = Interval::point(u) - Interval::point(l);
                let rel = (u > 0.0).then(|| (g / Interval::point(u)).sup());
                (Some(g.sup()), rel)
            }
            _ => (None, None),
        };
    }
}

/// The JSON schema identifier of [`PoseReport`]; bumped on any incompatible change.
pub const POSE_SCHEMA: &str = "robacc-verify/pose/1";

/// The report of one pose.
///
/// # JSON (`--format json`), schema `robacc-verify/pose/1`
/// Every number is in SI units, and a `units` object says which: `units.pose` per pose
/// coordinate, `units.joints` per joint (for `eps`, `q0` and every `q` / `offset` of a witness,
/// corner or edge sample), `units.measures` per measure (for every value inside that measure:
/// `lower`, `upper`, `gap`, `witness.value`, `corner.value`, `fast_path.shortfall`, …; the
/// measure also repeats its own `unit`). Dimensionless numbers (`rel_tol`, `rel_gap`, counts)
/// and durations (`elapsed_s`, always seconds, named so everywhere) carry no unit.
///
/// ```text
/// {
///   "schema": "robacc-verify/pose/1",
///   "version": "<tool version>",
///   "design": {"name": .., "family": .., "working_mode": ..|null},   // what was certified
///   "robot": "3rpr", "working_mode": "+,+,+" (agile-eye only),
///   "units": {"pose": {"x": "m", ..}, "joints": ["rad", ..], "measures": {"position": "m", ..}},
///   "pose": {"x": 0.05, ..},            // nominal pose as given (nearest doubles)
///   "eps": [2e-4, 2e-4, 2e-4],          // ε per joint
///   "q0": [..] | null,                  // nominal joints (estimates); null: no inverse kinematics
///   "rel_tol": 1e-6,
///   "abs_tol": 0, "abs_tol_unit": "m" | "rad" | null   // null: applies to every measure
///   "method": "corners" | "certify" | "both",
///   "status": "certified" | "budget_exhausted" | "not_certified",  // worst over measures
///   "branch_proved": bool, "branch_reason": str|null, "branch_reason_detail": str|null,
///   "measures": {"<key>": {
///       "unit", "lower", "upper", "gap", "rel_gap",     // bounds: null when none is claimed
///       "status", "reason", "reason_detail",
///       "witness": {"q", "offset", "value"} | null,    // offset authoritative (see Witness)
///       "corner": {"value", "offset", "q", "signs", "points"} | null,   // float estimate
///       "fast_path": {"verdict", "conditions", "shortfall", ..},
///       "stats": {"boxes", "monotone", "convex", "bisected", "elapsed_s"}}},
///   "elapsed_s": 0.0012
/// }
/// ```
/// `status` semantics: `certified`: `lower ≤ max ≤ upper` proved and the gap meets the
/// tolerance; `budget_exhausted`: `lower ≤ max ≤ upper` proved (both finite), the gap does
/// not meet the tolerance (`fast_path.verdict` is then `undecided` unless the corners are
/// proved to underestimate); `not_certified`: no bound is claimed (`lower` and `upper` null),
/// `reason` says why — also for a pose exactly on a singularity, which is a report, not an
/// error.
///
/// The fields that depend only on the robot (`robot`, `design`, `working_mode`, the labels
/// and kinds of the pose coordinates and joints) are shared (`Arc`): a robot makes them once
/// and every report points to them.
#[derive(Clone, Debug)]
pub struct PoseReport {
    /// Robot name.
    pub robot: Arc<str>,
    /// The design that was certified (name, family, working mode), as JSON; `Null` when
    /// certified from a bare model (set by [`crate::certify::robots::Robot::certify`]).
    pub design: Arc<serde_json::Value>,
    /// Working mode, for robots that have several.
    pub working_mode: Option<Arc<str>>,
    /// Names of the pose coordinates.
    pub pose_labels: Arc<[&'static str]>,
    /// Which pose coordinates are angles.
    pub pose_is_angle: Arc<[bool]>,
    /// Which joints are revolute.
    pub joint_is_angle: Arc<[bool]>,
    /// Nominal pose (SI), per coordinate in the order of `pose_labels` (JSON: an object by
    /// coordinate name).
    pub pose: Vec<f64>,
    /// Input error bound (SI) of the first joint (all joints, unless `eps_per_joint` differ).
    pub eps: f64,
    /// Input error bound per joint (SI).
    pub eps_per_joint: Vec<f64>,
    /// Nominal joint values (SI, estimates); empty when the pose has no inverse kinematics
    /// (a pose exactly on a singularity).
    pub q0: Vec<f64>,
    /// Relative tolerance used.
    pub rel_tol: f64,
    /// Absolute tolerance used (SI, in `abs_tol_unit`).
    pub abs_tol: f64,
    /// The measures' unit `abs_tol` applies to (`m` or `rad`); `None`: every measure.
    pub abs_tol_unit: Option<&'static str>,
    /// Method used.
    pub method: Method,
    /// Whether the solution branch was proved, and if not why.
    pub branch_proved: bool,
    /// Why the branch could not be proved, in the designer's terms.
    pub branch_reason: Option<String>,
    /// The technical detail behind `branch_reason`.
    pub branch_reason_detail: Option<String>,
    /// Per measure, in report order.
    pub measures: Vec<MeasureReport>,
    /// Worst status over the measures.
    pub status: Status,
    /// Wall time of the whole pose (s).
    pub elapsed_s: f64,
}

fn si_unit(is_angle: bool) -> &'static str {
    if is_angle {
        "rad"
    } else {
        "m"
    }
}

impl Serialize for PoseReport {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        struct Measures<'a>(&'a [MeasureReport]);
        impl Serialize for Measures<'_> {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_map(self.0.iter().map(|m| (m.key, m)))
            }
        }
        let pose_units: serde_json::Map<String, serde_json::Value> = self
            .pose_labels
            .iter()
            .zip(self.pose_is_angle.iter())
            .map(|(l, a)| (l.to_string(), si_unit(*a).into()))
            .collect();
        let joint_units: Vec<&str> = self.joint_is_angle.iter().map(|a| si_unit(*a)).collect();
        let measure_units: serde_json::Map<String, serde_json::Value> = self
            .measures
            .iter()
            .map(|m| (m.key.to_string(), m.unit.into()))
            .collect();
        let units = serde_json::json!({
            "pose": pose_units,
            "joints": joint_units,
            "measures": measure_units,
        });
        let pose: serde_json::Map<String, serde_json::Value> = self
            .pose_labels
            .iter()
            .zip(&self.pose)
            .map(|(l, v)| (l.to_string(), serde_json::Value::from(*v)))
            .collect();
        let mut map = s.serialize_map(None)?;
        map.serialize_entry("schema", POSE_SCHEMA)?;
        map.serialize_entry("version", env!("CARGO_PKG_VERSION"))?;
        map.serialize_entry("design", &self.design)?;
        map.serialize_entry("robot", &self.robot)?;
        if let Some(w) = &self.working_mode {
            map.serialize_entry("working_mode", w)?;
        }
        map.serialize_entry("units", &units)?;
        map.serialize_entry("pose", &pose)?;
        map.serialize_entry("eps", &self.eps_per_joint)?;
        map.serialize_entry("q0", &(!self.q0.is_empty()).then_some(&self.q0))?;
        map.serialize_entry("rel_tol", &self.rel_tol)?;
        map.serialize_entry("abs_tol", &self.abs_tol)?;
        map.serialize_entry("abs_tol_unit", &self.abs_tol_unit)?;
        map.serialize_entry("method", &self.method)?;
        map.serialize_entry("status", &self.status)?;
        map.serialize_entry("branch_proved", &self.branch_proved)?;
        map.serialize_entry("branch_reason", &self.branch_reason)?;
        map.serialize_entry("branch_reason_detail", &self.branch_reason_detail)?;
        map.serialize_entry("measures", &Measures(&self.measures))?;
        map.serialize_entry("elapsed_s", &self.elapsed_s)?;
        map.end()
    }
}

impl PoseReport {
    /// The report of a measure by key.
    pub fn measure(&self, key: &str) -> Option<&MeasureReport> {
        self.measures.iter().find(|m| m.key == key)
    }

    /// The nominal pose coordinate `label` (SI), if the robot has it.
    pub fn pose_value(&self, label: &str) -> Option<f64> {
        let k = self.pose_labels.iter().position(|l| *l == label)?;
        self.pose.get(k).copied()
    }
}

/// The parts of a [`PoseReport`] that depend only on the robot, made once per robot and
/// shared by all its reports (cloning it copies pointers, it allocates nothing).
#[derive(Clone, Debug, Default)]
pub(crate) struct ReportContext {
    /// [`PoseReport::robot`].
    pub(crate) robot: Arc<str>,
    /// [`PoseReport::design`].
    pub(crate) design: Arc<serde_json::Value>,
    /// [`PoseReport::working_mode`].
    pub(crate) working_mode: Option<Arc<str>>,
    /// [`PoseReport::pose_labels`].
    pub(crate) pose_labels: Arc<[&'static str]>,
    /// [`PoseReport::pose_is_angle`].
    pub(crate) pose_is_angle: Arc<[bool]>,
    /// [`PoseReport::joint_is_angle`].
    pub(crate) joint_is_angle: Arc<[bool]>,
}

impl ReportContext {
    /// The context of a bare model: its name, no design (`null`), no working mode.
    pub(crate) fn of_model<M: Model<N>, const N: usize>(model: &M) -> ReportContext {
        ReportContext {
            robot: model.name().into(),
            design: Arc::new(serde_json::Value::Null),
            working_mode: None,
            pose_labels: model.pose_labels().to_vec().into(),
            pose_is_angle: model.pose_is_angle().to_vec().into(),
            joint_is_angle: model.joint_is_angle().to_vec().into(),
        }
    }
}

/// Certifies the measures of `model` at one nominal pose.
///
/// # Errors and reports
/// Invalid input is an error ([`SetupError`]): ε not positive and finite, a pose coordinate
/// not finite, a pose the legs cannot reach. Everything that is a fact about the robot at a
/// valid pose is a report: a pose exactly on a singularity (no inverse kinematics there, so
/// `q0` is empty), a Type 2 singular nominal pose, or a branch that cannot be proved all give
/// a [`PoseReport`] with status `not_certified`, the reason, and no bounds.
pub fn certify_pose<M: Model<N>, const N: usize>(
    model: &M,
    req: &Request<N>,
) -> Result<PoseReport, SetupError> {
    certify_pose_in(
        model,
        req,
        &ReportContext::of_model(model),
        model.measures(),
    )
}

/// [`certify_pose`] for the given measures of the model only (in that order): the report
/// holds those; the others are not computed.
pub(crate) fn certify_pose_of<M: Model<N>, const N: usize>(
    model: &M,
    req: &Request<N>,
    measures: &[Measure],
) -> Result<PoseReport, SetupError> {
    certify_pose_in(model, req, &ReportContext::of_model(model), measures)
}

/// [`certify_pose`] with the robot's report fields made beforehand (`ctx`, shared by every
/// report of the robot), for the measures `measures` of the model.
pub(crate) fn certify_pose_in<M: Model<N>, const N: usize>(
    model: &M,
    req: &Request<N>,
    ctx: &ReportContext,
    measures: &[Measure],
) -> Result<PoseReport, SetupError> {
    let start = Instant::now();
    let p = match Problem::new(model, &req.pose, &req.eps) {
        Ok(p) => p,
        Err(SetupError::Pose(PoseError::Singular(why))) => {
            return Ok(singular_report(measures, req, ctx, &why, start));
        }
        Err(e) => return Err(e),
    };
    let q0 = p.q0();
    let fast = if req.method == Method::Certify {
        None
    } else {
        analyse(&p, measures, &req.options)
    };
    // `l <= u` as well: an inverted pair (never expected) is not a certificate.
    let tol_ok = |m: &Measure, l: f64, u: f64| {
        l <= u && u - l <= (req.options.rel_tol * u).max(req.options.abs_tol_of(m))
    };
    // Where the fast path certifies every measure, its verified corners also give the corner
    // values (the midpoints of their enclosures): the float corner solves are not repeated.
    let all_fast = fast.as_ref().is_some_and(|f| {
        f.len() == measures.len()
            && f.iter().zip(measures).all(|(f, m)| {
                f.certified.is_some_and(|[l, u]| tol_ok(m, l, u)) && f.certified_corner.is_some()
            })
    });
    let want_edges = req.edges.is_some_and(|m| m > 0);
    let fk = (!all_fast || want_edges)
        .then(|| FloatKinematics::from_problem(&p))
        .flatten();
    let mut float_corners = match (all_fast, fk.as_ref()) {
        (false, Some(f)) => Some(f.corners(measures).into_iter()),
        _ => None,
    };
    let mut edges = match (req.edges, fk.as_ref()) {
        (Some(m), Some(f)) if m > 0 => Some(f.edges(measures, m).into_iter()),
        _ => None,
    };
    let witness_of = |t: [f64; N], value: f64| Witness {
        q: (0..N).map(|k| q0[k] + t[k]).collect(),
        offset: t.to_vec(),
        value,
    };
    let mut reports = Vec::with_capacity(measures.len());
    let mut fast = fast.map(|f| f.into_iter());
    for m in measures {
        let mut fp = fast.as_mut().and_then(|f| f.next());
        let corner = if all_fast {
            fp.as_mut().and_then(|f| verified_corner_value(f, &p, &q0))
        } else {
            float_corners.as_mut().and_then(|c| c.next()).flatten()
        };
        let mut r = empty_measure(m, corner);
        r.fast_path.edges = edges
            .as_mut()
            .and_then(|e| e.next())
            .flatten()
            .map(Box::new);
        // The fast path's certificate, when the corners are proved exact and tight enough.
        let corners_exact = fp.as_ref().is_some_and(|f| f.corners_exact);
        let fast_cert = fp.and_then(|f| {
            r.fast_path.conditions = f.conditions;
            r.fast_path.direction_variation_deg = f.direction_variation_deg;
            let [l, u] = f.certified?;
            // The certified corner's signs: still in `f`, or moved into the corner value.
            let signs = match &f.certified_corner {
                Some(s) => s.as_bytes(),
                None if all_fast => r.corner.as_ref()?.signs.as_bytes(),
                None => return None,
            };
            let plus: [bool; N] = std::array::from_fn(|k| signs.get(k) == Some(&b'+'));
            tol_ok(m, l, u).then_some((l, u, plus))
        });
        if let Some((l, u, plus)) = fast_cert.filter(|_| req.method != Method::Certify) {
            let t: [f64; N] = std::array::from_fn(|k| {
                let e = p.eps_inner[k];
                if plus[k] {
                    e
                } else {
                    -e
                }
            });
            r.set_bounds(Some(l), Some(u));
            r.status = Status::Certified;
            r.witness = Some(witness_of(t, l));
            r.fast_path.verdict = Agreement::CornersExact;
        } else if req.method == Method::Corners {
            match &p.root {
                Err(why) => {
                    r.reason = Some(why.clone());
                    r.reason_detail = p.branch_detail.clone();
                }
                Ok(_) => {
                    r.reason = Some(
                        "the corner method could not prove that the maximum is at a corner \
                         (run with --method both to certify it by branch and bound)"
                            .into(),
                    )
                }
            }
        } else {
            branch_and_bound(&p, m, req, corners_exact, &mut r, witness_of);
        }
        reports.push(r);
    }
    let status = overall_status(&reports);
    let mut rep = base_report(req, ctx, q0.to_vec(), reports, status);
    rep.branch_proved = p.root.is_ok();
    rep.branch_reason = p.root.as_ref().err().cloned();
    rep.branch_reason_detail = p.branch_detail.clone();
    rep.elapsed_s = start.elapsed().as_secs_f64();
    Ok(rep)
}

/// The corner value of a measure the fast path certified, from its verified corner (the
/// midpoint estimate of its enclosure; its signs moved out of `f`, not copied).
fn verified_corner_value<M: Model<N>, const N: usize>(
    f: &mut FastPath,
    p: &Problem<'_, M, N>,
    q0: &[f64; N],
) -> Option<SampleMax> {
    let [l, _] = f.certified?;
    let signs = f.certified_corner.take()?;
    let t: Vec<f64> = signs
        .bytes()
        .zip(&p.eps)
        .map(|(c, e)| if c == b'+' { e.f } else { -e.f })
        .collect();
    Some(SampleMax {
        value: f.corner_estimate.unwrap_or(l),
        q: t.iter().zip(q0).map(|(t, q)| q + t).collect(),
        offset: t,
        signs,
        points: 1 << N,
    })
}

/// The branch and bound of measure `m` into its report `r`, and the cross-check of its
/// result against the corner value (`corners_exact`: the fast path proved the corners exact
/// without a certificate tight enough).
fn branch_and_bound<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    m: &Measure,
    req: &Request<N>,
    corners_exact: bool,
    r: &mut MeasureReport,
    witness_of: impl Fn([f64; N], f64) -> Witness,
) {
    let b = maximise(p, *m, &req.options);
    r.status = b.status;
    r.reason = b.reason.clone();
    if b.status == Status::NotCertified && p.root.is_err() {
        r.reason_detail = p.branch_detail.clone();
    }
    r.stats = b.stats;
    if b.status == Status::NotCertified {
        return;
    }
    let (mut lower, mut witness) = (b.lower, b.witness);
    if b.status == Status::BudgetExhausted {
        // The verified corners are lower bounds too: keep the best one.
        if let Some((v, t)) = best_verified_corner(p, m) {
            if v > lower {
                (lower, witness) = (v, Some(t));
            }
        }
    }
    r.set_bounds(Some(lower), b.upper.is_finite().then_some(b.upper));
    r.witness = witness.map(|t| witness_of(t, lower));
    if let Some(c) = &r.corner {
        let tol = (req.options.rel_tol * b.upper).max(req.options.abs_tol_of(m));
        if lower > c.value + tol {
            // Proved either way: the maximum is at least `lower`.
            r.fast_path.verdict = Agreement::CornersUnderestimate;
            r.fast_path.shortfall = Some(lower - c.value);
            r.fast_path.interior_witness = r.witness.clone().map(Box::new);
        } else if corners_exact {
            r.fast_path.verdict = Agreement::CornersExact;
        } else if b.status == Status::Certified {
            r.fast_path.verdict = Agreement::CornersAgree;
        } else {
            r.fast_path.verdict = Agreement::Undecided;
        }
    }
}

/// The report's status: `not_certified` if any measure is, else `budget_exhausted` if any
/// is, else `certified`.
fn overall_status(reports: &[MeasureReport]) -> Status {
    if reports.iter().any(|r| r.status == Status::NotCertified) {
        Status::NotCertified
    } else if reports.iter().any(|r| r.status == Status::BudgetExhausted) {
        Status::BudgetExhausted
    } else {
        Status::Certified
    }
}

/// The largest guaranteed lower bound of `m` over the `2ⁿ` corners of the exact box (at
/// `±eps_inner`), with its offsets; `None` if no corner can be enclosed. The enclosures are
/// the problem's memoised vertex enclosures, shared with the branch and bound.
pub(crate) fn best_verified_corner<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    m: &Measure,
) -> Option<(f64, [f64; N])> {
    let root = p.root.as_ref().ok()?;
    let mut best: Option<(f64, [f64; N])> = None;
    for mask in 0..1usize << N {
        let t: [f64; N] = std::array::from_fn(|k| {
            if mask >> k & 1 == 1 {
                p.eps_inner[k]
            } else {
                -p.eps_inner[k]
            }
        });
        let Some(x) = p.enclose_point(&t.map(Interval::point), root) else {
            continue;
        };
        let s = m.merit(&x);
        if !s.is_bounded_nonempty() {
            continue;
        }
        let v = m.value(Interval::point(s.inf().max(0.0))).inf().max(0.0);
        if best.is_none_or(|(b, _)| v > b) {
            best = Some((v, t));
        }
    }
    best
}

/// A measure report with nothing computed yet (not certified, no bounds).
fn empty_measure(m: &Measure, corner: Option<SampleMax>) -> MeasureReport {
    let corner = corner.map(Arc::new);
    MeasureReport {
        key: m.key(),
        unit: match m.unit() {
            crate::model::measure::SiUnit::Length => "m",
            crate::model::measure::SiUnit::Angle => "rad",
        },
        lower: None,
        upper: None,
        gap: None,
        rel_gap: None,
        status: Status::NotCertified,
        reason: None,
        reason_detail: None,
        witness: None,
        corner: corner.clone(),
        fast_path: FastPathReport {
            corner,
            edges: None,
            verdict: Agreement::Unverified,
            conditions: Vec::new(),
            direction_variation_deg: None,
            shortfall: None,
            interior_witness: None,
        },
        stats: Stats::default(),
    }
}

/// The report fields that depend only on the request (branch and timing left to the caller).
fn base_report<const N: usize>(
    req: &Request<N>,
    ctx: &ReportContext,
    q0: Vec<f64>,
    measures: Vec<MeasureReport>,
    status: Status,
) -> PoseReport {
    PoseReport {
        robot: ctx.robot.clone(),
        design: ctx.design.clone(),
        working_mode: ctx.working_mode.clone(),
        pose_labels: ctx.pose_labels.clone(),
        pose_is_angle: ctx.pose_is_angle.clone(),
        joint_is_angle: ctx.joint_is_angle.clone(),
        pose: req.pose.iter().map(|p| p.f).collect(),
        eps: req.eps[0].f,
        eps_per_joint: req.eps.iter().map(|e| e.f).collect(),
        q0,
        rel_tol: req.options.rel_tol,
        abs_tol: req.options.abs_tol,
        abs_tol_unit: req.options.abs_tol_unit.map(|u| match u {
            crate::model::measure::SiUnit::Length => "m",
            crate::model::measure::SiUnit::Angle => "rad",
        }),
        method: req.method,
        branch_proved: false,
        branch_reason: None,
        branch_reason_detail: None,
        measures,
        status,
        elapsed_s: 0.0,
    }
}

/// The report of a pose exactly on a singularity (or within rounding of one): no inverse
/// kinematics, no branch, no bound; every measure `not_certified` with the reason.
fn singular_report<const N: usize>(
    measures: &[Measure],
    req: &Request<N>,
    ctx: &ReportContext,
    why: &str,
    start: Instant,
) -> PoseReport {
    let reason = format!("the nominal pose is on a singularity: {why}");
    let measures = measures
        .iter()
        .map(|m| {
            let mut r = empty_measure(m, None);
            r.reason = Some(reason.clone());
            r
        })
        .collect();
    let mut rep = base_report(req, ctx, Vec::new(), measures, Status::NotCertified);
    rep.branch_reason = Some(reason);
    rep.elapsed_s = start.elapsed().as_secs_f64();
    rep
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The measure reports of a pose are one allocation (`Vec<MeasureReport>`); glibc's
    /// thread cache serves requests up to 1032 bytes without locking or coalescing, and a
    /// larger one (as two reports of 520 bytes were, with the corner value stored twice)
    /// costs several hundred instructions more per certificate in `malloc`/`free`. Two
    /// measures (every built-in) must fit.
    #[test]
    fn two_measures_fit_the_cache() {
        let size = std::mem::size_of::<MeasureReport>();
        assert!(2 * size <= 1032, "MeasureReport is {size} bytes");
    }

    /// The pose is kept as numbers in label order and written as an object by label.
    #[test]
    fn pose_by_label() {
        let model = crate::model::prr3::Prr3::default();
        let d = |s: &str| Real::decimal(s).unwrap();
        let req = Request::new([d("0.1"), d("-0.02"), d("0.05")], model.eps);
        let rep = certify_pose(&model, &req).unwrap();
        assert_eq!(&*rep.pose_labels, &["x", "y", "phi"]);
        assert_eq!(rep.pose, vec![0.1, -0.02, 0.05]);
        assert_eq!(rep.pose_value("y"), Some(-0.02));
        assert_eq!(rep.pose_value("z"), None);
        let v = serde_json::to_value(&rep).unwrap();
        assert_eq!(
            v["pose"],
            serde_json::json!({"x": 0.1, "y": -0.02, "phi": 0.05})
        );
        assert_eq!(
            v["units"]["pose"],
            serde_json::json!({"x": "m", "y": "m", "phi": "rad"})
        );
        assert_eq!(v["robot"], "3prr");
        assert!(v["design"].is_null());
    }
}
