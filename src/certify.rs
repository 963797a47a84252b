//! Certifying one nominal pose: both measures, the float corner value beside each, and the
//! cross-check between them. Returns a [`PoseReport`] (serialisable; the binary prints it).

use std::time::Instant;

use serde::Serialize;

use crate::bnb::{maximise, Options, Stats, Status};
use crate::corners::{FloatKinematics, SampleMax};
use crate::fastpath::{analyse, Condition};
use crate::model::Model;
use crate::problem::{Problem, SetupError};
use crate::scalar::Real;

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

/// A point of the input-error box and the verified value there.
#[derive(Clone, Debug, Serialize)]
pub struct Witness {
    /// Joint values `q = q0 + offset` (estimates of the exact values).
    pub q: Vec<f64>,
    /// Joint offsets from the nominal joints, inside the exact box.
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
            Agreement::Unverified => "unverified",
        }
    }
}

/// The corner fast path of one measure, as reported.
#[derive(Clone, Debug, Serialize)]
pub struct FastPathReport {
    /// The float corner maximum (the paper's method).
    pub corner: Option<SampleMax>,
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
    /// When the certified maximum exceeds the corner value: by how much (SI, a guaranteed
    /// lower bound of the excess, from the certified lower bound).
    pub shortfall: Option<f64>,
    /// When the corners underestimate: the interior point where the larger value is attained
    /// (boxed, as it is rare).
    pub interior_witness: Option<Box<Witness>>,
}

/// The report of one measure.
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
    /// Status of the bound.
    pub status: Status,
    /// Why it is not certified, or which budget ran out.
    pub reason: Option<String>,
    /// Where the lower bound is attained.
    pub witness: Option<Witness>,
    /// The float corner maximum (the paper's method), with its corner.
    pub corner: Option<SampleMax>,
    /// The corner fast path and its cross-check with the certificate.
    pub fast_path: FastPathReport,
    /// Branch-and-bound counters.
    pub stats: Stats,
}

/// The report of one pose.
#[derive(Clone, Debug, Serialize)]
pub struct PoseReport {
    /// Robot name.
    pub robot: String,
    /// Working mode, for robots that have several.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub working_mode: Option<String>,
    /// Names of the pose coordinates.
    #[serde(skip)]
    pub pose_labels: Vec<&'static str>,
    /// Which pose coordinates are angles.
    #[serde(skip)]
    pub pose_is_angle: Vec<bool>,
    /// Which joints are revolute.
    #[serde(skip)]
    pub joint_is_angle: Vec<bool>,
    /// Nominal pose (SI), by coordinate name.
    pub pose: serde_json::Map<String, serde_json::Value>,
    /// Input error bound (SI) of the first joint (all joints, unless `eps_per_joint` differ).
    pub eps: f64,
    /// Input error bound per joint (SI).
    pub eps_per_joint: Vec<f64>,
    /// Nominal joint values (SI, estimates).
    pub q0: Vec<f64>,
    /// Relative tolerance used.
    pub rel_tol: f64,
    /// Absolute tolerance used.
    pub abs_tol: f64,
    /// Method used.
    pub method: Method,
    /// Whether the solution branch was proved, and if not why.
    pub branch_proved: bool,
    /// Why the branch could not be proved.
    pub branch_reason: Option<String>,
    /// Per measure, in report order.
    #[serde(serialize_with = "ser_measures")]
    pub measures: Vec<MeasureReport>,
    /// Worst status over the measures.
    pub status: Status,
    /// Wall time of the whole pose (s).
    pub elapsed_s: f64,
}

fn ser_measures<S: serde::Serializer>(m: &[MeasureReport], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeMap;
    let mut map = s.serialize_map(Some(m.len()))?;
    for r in m {
        map.serialize_entry(r.key, r)?;
    }
    map.end()
}

impl PoseReport {
    /// The report of a measure by key.
    pub fn measure(&self, key: &str) -> Option<&MeasureReport> {
        self.measures.iter().find(|m| m.key == key)
    }
}

/// Certifies the measures of `model` at one nominal pose.
pub fn certify_pose<M: Model<N>, const N: usize>(
    model: &M,
    req: &Request<N>,
) -> Result<PoseReport, SetupError> {
    let start = Instant::now();
    let measures = model.measures();
    let p = Problem::new(model, &req.pose, &req.eps)?;
    let q0 = p.q0();
    let fast = if req.method == Method::Certify {
        None
    } else {
        analyse(&p, measures, &req.options)
    };
    // `l <= u` as well: an inverted pair (never expected) is not a certificate.
    let tol_ok =
        |l: f64, u: f64| l <= u && u - l <= (req.options.rel_tol * u).max(req.options.abs_tol);
    // Where the fast path certifies every measure, its verified corners also give the corner
    // values (the midpoints of their enclosures): the float corner solves are not repeated.
    let from_fast: Option<Vec<Option<SampleMax>>> = fast.as_ref().and_then(|f| {
        f.iter()
            .map(|f| {
                let [l, _] = f.certified.filter(|[l, u]| tol_ok(*l, *u))?;
                let signs = f.certified_corner.clone()?;
                let t: Vec<f64> = signs
                    .bytes()
                    .zip(&p.eps)
                    .map(|(c, e)| if c == b'+' { e.f } else { -e.f })
                    .collect();
                Some(Some(SampleMax {
                    value: f.corner_estimate.unwrap_or(l),
                    q: t.iter().zip(&q0).map(|(t, q)| q + t).collect(),
                    offset: t,
                    signs,
                    points: 1 << N,
                }))
            })
            .collect()
    });
    let fk = (from_fast.is_none() || req.edges.is_some_and(|m| m > 0))
        .then(|| FloatKinematics::from_problem(&p))
        .flatten();
    let corners = from_fast.unwrap_or_else(|| {
        fk.as_ref()
            .map(|f| f.corners(measures))
            .unwrap_or_else(|| vec![None; measures.len()])
    });
    let edges = match (req.edges, fk.as_ref()) {
        (Some(m), Some(f)) if m > 0 => f.edges(measures, m),
        _ => vec![None; measures.len()],
    };
    let witness_of = |t: [f64; N], value: f64| Witness {
        q: (0..N).map(|k| q0[k] + t[k]).collect(),
        offset: t.to_vec(),
        value,
    };
    let mut reports = Vec::with_capacity(measures.len());
    let mut fast = fast.map(|f| f.into_iter());
    let mut corners = corners.into_iter();
    let mut edges = edges.into_iter();
    for m in measures {
        let fp = fast.as_mut().and_then(|f| f.next());
        let corner = corners.next().flatten();
        let mut r = MeasureReport {
            key: m.key(),
            unit: match m.unit() {
                crate::measure::Unit::Length => "m",
                crate::measure::Unit::Angle => "rad",
            },
            lower: None,
            upper: None,
            status: Status::NotCertified,
            reason: None,
            witness: None,
            corner: corner.clone(),
            fast_path: FastPathReport {
                corner,
                edges: edges.next().flatten().map(Box::new),
                verdict: Agreement::Unverified,
                conditions: Vec::new(),
                direction_variation_deg: None,
                shortfall: None,
                interior_witness: None,
            },
            stats: Stats::default(),
        };
        // The fast path's certificate, when the corners are proved exact and tight enough.
        let corners_exact = fp.as_ref().is_some_and(|f| f.corners_exact);
        let fast_cert = fp.and_then(|f| {
            r.fast_path.conditions = f.conditions;
            r.fast_path.direction_variation_deg = f.direction_variation_deg;
            let [l, u] = f.certified?;
            let corner = f.certified_corner?;
            tol_ok(l, u).then_some((l, u, corner))
        });
        if let Some((l, u, corner)) = fast_cert.filter(|_| req.method != Method::Certify) {
            let t: [f64; N] = std::array::from_fn(|k| {
                let e = p.eps_inner[k];
                if corner.as_bytes()[k] == b'+' {
                    e
                } else {
                    -e
                }
            });
            r.lower = Some(l);
            r.upper = Some(u);
            r.status = Status::Certified;
            r.witness = Some(witness_of(t, l));
            r.fast_path.verdict = Agreement::CornersExact;
        } else if req.method == Method::Corners {
            r.reason = Some(match &p.root {
                Err(why) => why.clone(),
                Ok(_) => "the corner method could not prove that the maximum is at a corner \
                          (run with --method both to certify it by branch and bound)"
                    .into(),
            });
        } else {
            let b = maximise(&p, *m, &req.options);
            r.status = b.status;
            r.reason = b.reason.clone();
            r.stats = b.stats;
            if b.status != Status::NotCertified {
                r.lower = Some(b.lower);
                r.upper = b.upper.is_finite().then_some(b.upper);
                r.witness = b.witness.map(|t| witness_of(t, b.lower));
                if let Some(c) = &r.corner {
                    let tol = (req.options.rel_tol * b.upper).max(req.options.abs_tol);
                    if b.lower > c.value + tol {
                        r.fast_path.verdict = Agreement::CornersUnderestimate;
                        r.fast_path.shortfall = Some(b.lower - c.value);
                        r.fast_path.interior_witness = r.witness.clone().map(Box::new);
                    } else if corners_exact {
                        r.fast_path.verdict = Agreement::CornersExact;
                    } else {
                        r.fast_path.verdict = Agreement::CornersAgree;
                    }
                }
            }
        }
        reports.push(r);
    }
    let status = if reports.iter().any(|r| r.status == Status::NotCertified) {
        Status::NotCertified
    } else if reports.iter().any(|r| r.status == Status::BudgetExhausted) {
        Status::BudgetExhausted
    } else {
        Status::Certified
    };
    let labels = model.pose_labels();
    let mut pose = serde_json::Map::new();
    for k in 0..N {
        pose.insert(labels[k].to_string(), serde_json::json!(req.pose[k].f));
    }
    Ok(PoseReport {
        robot: model.name().to_string(),
        working_mode: None,
        pose_labels: labels.to_vec(),
        pose_is_angle: model.pose_is_angle().to_vec(),
        joint_is_angle: model.joint_is_angle().to_vec(),
        pose,
        eps: req.eps[0].f,
        eps_per_joint: req.eps.iter().map(|e| e.f).collect(),
        q0: q0.to_vec(),
        rel_tol: req.options.rel_tol,
        abs_tol: req.options.abs_tol,
        method: req.method,
        branch_proved: p.root.is_ok(),
        branch_reason: p.root.as_ref().err().cloned(),
        measures: reports,
        status,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}
