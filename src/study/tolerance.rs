//! The inverse question: the largest scale factor `s` of the error sources (ε, the
//! tolerances, the clearances, or all of them) such that the certified upper bounds meet
//! every requirement, as a certified bracket `[s_ok, s_fail]`.
//!
//! The sets of sources are nested in `s` (each radius is `s` times the design's), so the
//! true maximum of each measure is non-decreasing in `s`: if every requirement is proved to
//! hold at `s_ok` (certified upper bounds `≤ max`) and one is proved violated at `s_fail`
//! (a verified lower bound `> max`, attained at a reported point), the largest admissible
//! scale lies in `[s_ok, s_fail]`. Bisection over certificates narrows the bracket; a scale
//! where neither is proved is certified again with a tighter gap, and if still undecided
//! the bracket stops there. A requirement over a set of poses (a region, a path) is decided
//! at each scale by the study over every source ([`certify_worst`] with the scaled sources
//! and the requirement's max as threshold): proved to hold when its upper bound over the
//! whole set is within the max, violated when a verified lower bound (a pose of the set and
//! a point of the sources) is above it.

use serde::Serialize;

use crate::arith::scalar::Real;
use crate::certify::robots::Robot;
use crate::certify::sources::SourcesReport;
use crate::design::{Requirement, Target};
use crate::sets::PoseSet;
use crate::solve::bnb::Options;
use crate::solve::sources::{ScaleWhat, SourceOptions, Sources, SourcesError};
use crate::study::worst::{certify_worst, set_of_target, WorstSpec};
use std::time::Duration;

/// Why a bracket cannot be computed.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum ScaleError {
    /// No requirement to meet.
    #[error("the design has no [[requirement]] tables: nothing to meet")]
    NoRequirements,
    /// A requirement whose set of poses cannot be read or studied.
    #[error("requirement \"{0}\": {1}")]
    Target(String, String),
    /// The robot's family has no tolerance support.
    #[error("tolerances and clearances are not supported for the {0} family yet")]
    Family(String),
    /// The sources or a pose are invalid.
    #[error("{0}")]
    Sources(#[from] SourcesError),
    /// The ratio of a per-joint allocation.
    #[error("ratio: expected {0} positive finite numbers")]
    Ratio(usize),
}

/// One requirement at one pose, decided at a scale.
#[derive(Clone, Debug, Serialize)]
pub struct Decided {
    /// The requirement's name.
    pub requirement: String,
    /// Its measure.
    pub measure: &'static str,
    /// Its pose (SI).
    pub pose: Vec<f64>,
    /// Its maximum (SI).
    pub max: f64,
    /// The certified bounds at this scale.
    pub lower: Option<f64>,
    /// See `lower`.
    pub upper: Option<f64>,
}

/// The result.
#[derive(Clone, Debug, Serialize)]
pub struct ScaleBracket {
    /// What is scaled (`eps`, `tolerances`, `clearances`, `all`).
    pub scale: &'static str,
    /// The largest scale proved to meet every requirement (`None`: not even the smallest
    /// tried).
    pub s_ok: Option<f64>,
    /// The smallest scale proved to violate one (`None`: none found, e.g. the branch proof
    /// fails before a violation is proved).
    pub s_fail: Option<f64>,
    /// Whether the bracket reached the requested relative width.
    pub converged: bool,
    /// Why not, when it did not.
    pub reason: Option<String>,
    /// Certificates computed.
    pub certificates: usize,
    /// The per-joint ε at `s_ok` (scaling ε or all), SI.
    pub eps_at_ok: Option<Vec<f64>>,
    /// Every requirement's bounds at `s_ok`.
    pub at_ok: Vec<Decided>,
    /// The violated requirement's bounds at `s_fail` (lower above max), and its point.
    pub at_fail: Option<Decided>,
    /// Where the violation at `s_fail` is attained (the lower bound's point, SI: joints, then
    /// the perturbations as in the pose report's witness).
    pub fail_witness: Option<serde_json::Value>,
}

/// The verdict at one scale.
enum Verdict {
    Holds(Vec<Decided>),
    Violated(Decided, Option<serde_json::Value>),
    Undecided,
}

/// What to scale, by its CLI spelling.
pub fn scale_name(w: ScaleWhat) -> &'static str {
    match w {
        ScaleWhat::Eps => "eps",
        ScaleWhat::Tolerances => "tolerances",
        ScaleWhat::Clearances => "clearances",
        ScaleWhat::All => "all",
    }
}

/// What one requirement is decided over: a nominal pose, or a set of them.
enum Item<'a> {
    Pose(&'a Requirement, Vec<Real>),
    Set(&'a Requirement, PoseSet),
}

/// Cells of a set's study at one scale ([`certify_worst`]; its bounds are sound whatever
/// the budget, an undecided scale ends the bracket).
const SET_CELLS: usize = 20_000;
/// Wall time of a set's study at one scale.
const SET_TIME: Duration = Duration::from_secs(60);

/// The requirements' poses and sets, checked.
fn targets<'a>(robot: &Robot, reqs: &'a [Requirement]) -> Result<Vec<Item<'a>>, ScaleError> {
    if reqs.is_empty() {
        return Err(ScaleError::NoRequirements);
    }
    let mut out = Vec::new();
    for r in reqs {
        match &r.target {
            Target::Poses(poses) => {
                for p in poses {
                    // The pose's length is checked against the robot by the certificate.
                    out.push(Item::Pose(r, p.clone()));
                }
            }
            t => {
                let set = set_of_target(robot, t)
                    .map_err(|m| ScaleError::Target(r.name.clone(), m))?
                    .ok_or_else(|| ScaleError::Target(r.name.clone(), "no set".into()))?;
                out.push(Item::Set(r, set));
            }
        }
    }
    Ok(out)
}

fn decide(
    robot: &Robot,
    base: &Sources,
    what: ScaleWhat,
    s: f64,
    items: &[Item<'_>],
    rel_tol: f64,
    count: &mut usize,
) -> Result<Verdict, ScaleError> {
    let scaled = base.scaled(what, Real::from_f64(s));
    let mut holds = Vec::new();
    let mut undecided = false;
    // One certificate per pose (shared by the requirements there).
    let mut cache: Vec<(Vec<Real>, SourcesReport)> = Vec::new();
    for item in items {
        let (req, pose) = match item {
            Item::Pose(req, pose) => (*req, pose),
            Item::Set(req, set) => {
                match decide_set(robot, &scaled, req, set, rel_tol, count)? {
                    Verdict::Holds(d) => holds.extend(d),
                    Verdict::Undecided => undecided = true,
                    v @ Verdict::Violated(..) => return Ok(v),
                }
                continue;
            }
        };
        let rep = match cache.iter().find(|(p, _)| p == pose) {
            Some((_, r)) => r.clone(),
            None => {
                let opts = SourceOptions {
                    rel_tol,
                    ..SourceOptions::default()
                };
                *count += 1;
                let r = robot.certify_sources(pose, &scaled, &opts)?;
                cache.push((pose.clone(), r.clone()));
                r
            }
        };
        let Some(m) = rep.measure(req.measure) else {
            continue;
        };
        let max = req.max.iv.inf();
        let d = Decided {
            requirement: req.name.clone(),
            measure: req.measure,
            pose: pose.iter().map(|p| p.f).collect(),
            max: req.max.f,
            lower: m.lower,
            upper: m.upper,
        };
        // Violated: a verified lower bound above the exact max (above its enclosure).
        if m.lower.is_some_and(|l| l > req.max.iv.sup()) {
            let w = m
                .witness
                .as_ref()
                .and_then(|w| serde_json::to_value(w).ok());
            return Ok(Verdict::Violated(d, w));
        }
        if m.upper.is_some_and(|u| u <= max) {
            holds.push(d);
        } else {
            undecided = true;
        }
    }
    Ok(if undecided {
        Verdict::Undecided
    } else {
        Verdict::Holds(holds)
    })
}

/// A requirement over a set of poses at the scaled sources: the study over every source
/// ([`certify_worst`], stopping once decided against the requirement's max).
fn decide_set(
    robot: &Robot,
    sources: &Sources,
    req: &Requirement,
    set: &PoseSet,
    rel_tol: f64,
    count: &mut usize,
) -> Result<Verdict, ScaleError> {
    let spec = WorstSpec {
        set: set.clone(),
        eps: sources.radius[..sources.joints].to_vec(),
        gap: rel_tol,
        options: Options {
            max_boxes: SET_CELLS,
            max_time: SET_TIME,
            ..Options::default()
        },
        measures: Some(vec![req.measure.to_string()]),
        threshold: Some(req.max.iv),
        sources: Some(sources.clone()),
    };
    *count += 1;
    let rep = certify_worst(robot, &spec)
        .map_err(|e| ScaleError::Target(req.name.clone(), e.to_string()))?;
    let Some(m) = rep.measures.iter().find(|m| m.key == req.measure) else {
        return Ok(Verdict::Undecided);
    };
    let witness = m.witness.as_ref();
    let d = Decided {
        requirement: req.name.clone(),
        measure: req.measure,
        pose: witness.map_or_else(Vec::new, |w| w.pose.clone()),
        max: req.max.f,
        lower: m.lower,
        upper: m.upper,
    };
    if m.lower.is_some_and(|l| l > req.max.iv.sup()) {
        let w = witness.map(|w| {
            serde_json::json!({
                "pose": w.pose,
                "sources": w.sources.as_ref().and_then(|e| robot.sources_witness(sources, e)),
            })
        });
        return Ok(Verdict::Violated(d, w));
    }
    Ok(if m.upper.is_some_and(|u| u <= req.max.iv.inf()) {
        Verdict::Holds(vec![d])
    } else {
        Verdict::Undecided
    })
}

/// The certified bracket `[s_ok, s_fail]` of the largest scale of `what` (applied to the
/// sources `base`, e.g. [`Robot::sources`]) such that every requirement holds, to a relative
/// width `rel` (e.g. 0.01).
pub fn tolerance_bracket(
    robot: &Robot,
    base: &Sources,
    reqs: &[Requirement],
    what: ScaleWhat,
    rel: f64,
) -> Result<ScaleBracket, ScaleError> {
    let items = targets(robot, reqs)?;
    let mut count = 0;
    let mut out = ScaleBracket {
        scale: scale_name(what),
        s_ok: None,
        s_fail: None,
        converged: false,
        reason: None,
        certificates: 0,
        eps_at_ok: None,
        at_ok: Vec::new(),
        at_fail: None,
        fail_witness: None,
    };
    let gap = (rel * 0.1).clamp(1e-6, 1e-3);
    let step = |s: f64, out: &mut ScaleBracket, count: &mut usize| -> Result<bool, ScaleError> {
        // A scale where neither is proved: certify again with tighter gaps.
        for g in [gap, gap * 0.01] {
            match decide(robot, base, what, s, &items, g, count)? {
                Verdict::Holds(d) => {
                    if out.s_ok.is_none_or(|o| s > o) {
                        out.s_ok = Some(s);
                        out.at_ok = d;
                    }
                    return Ok(true);
                }
                Verdict::Violated(d, w) => {
                    if out.s_fail.is_none_or(|f| s < f) {
                        out.s_fail = Some(s);
                        out.at_fail = Some(d);
                        out.fail_witness = w;
                    }
                    return Ok(true);
                }
                Verdict::Undecided => {}
            }
        }
        Ok(false)
    };
    // Initial bracket: from s = 1, doubling or halving.
    let mut s = 1.0;
    if !step(s, &mut out, &mut count)? {
        out.reason = Some("neither proved nor refuted at s = 1".into());
    }
    for _ in 0..40 {
        match (out.s_ok, out.s_fail) {
            (Some(_), Some(_)) => break,
            (Some(o), None) => s = o * 2.0,
            (None, Some(f)) => s = f * 0.5,
            (None, None) => break,
        }
        if !step(s, &mut out, &mut count)? {
            out.reason = Some(format!("neither proved nor refuted at s = {s}"));
            break;
        }
    }
    if out.s_fail.is_none() && out.s_ok.is_some() && out.reason.is_none() {
        out.reason = Some("no violation found (the branch proof failed first)".into());
    }
    // Bisection.
    while let (Some(o), Some(f)) = (out.s_ok, out.s_fail) {
        if f - o <= rel * o {
            out.converged = true;
            break;
        }
        let m = 0.5 * (o + f);
        if !step(m, &mut out, &mut count)? {
            out.reason = Some(format!(
                "neither proved nor refuted at s = {m} (the bounds straddle a requirement's max)"
            ));
            break;
        }
    }
    if let (Some(o), ScaleWhat::Eps | ScaleWhat::All) = (out.s_ok, what) {
        let scaled = base.scaled(what, Real::from_f64(o));
        out.eps_at_ok = Some(scaled.radius[..scaled.joints].iter().map(|r| r.f).collect());
    }
    out.certificates = count;
    Ok(out)
}

/// The sources of `base` with the per-joint ε replaced by `ratio_i · ε_1` (`ε_1` the
/// base's first joint's): the allocation whose common scale [`tolerance_bracket`] finds with
/// [`ScaleWhat::Eps`].
pub fn with_eps_ratio(base: &Sources, ratio: &[f64]) -> Result<Sources, ScaleError> {
    let n = base.joints;
    if ratio.len() != n || !ratio.iter().all(|r| r.is_finite() && *r > 0.0) {
        return Err(ScaleError::Ratio(n));
    }
    let mut out = base.clone();
    let e1 = base.radius[0];
    for (k, r) in ratio.iter().enumerate() {
        out.radius[k] = e1.scaled(Real::from_f64(*r));
    }
    Ok(out)
}
