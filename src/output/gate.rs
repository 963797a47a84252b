//! The accuracy gate's results for people and scripts: the reason of each result in words
//! ([`reason_text`]), the JSON of `check` ([`json()`]), the messages of [`GateError`], and the
//! numbers in the requirement's units (`format_in`, `show_max`, `pose_text`,
//! `offsets_text`). Nothing here computes a bound.

use std::fmt;

use serde_json::{json, Value};

use crate::arith::interval::Interval;
use crate::arith::quantity::{Kind, Unit};
use crate::design::{Requirement, Target};
use crate::output::table::{format_sig, Round};
use crate::solve::problem::SetupError;
use crate::study::gate::{
    si_unit, GateError, GateReport, GateWitness, Reason, RequirementResult, CHECK_SCHEMA,
};

/// Why the verdict of `r` (a result of `report`) is not `passed`, in one line: the violating
/// point, what straddles, what failed.
pub fn reason_text(report: &GateReport, r: &RequirementResult) -> Option<String> {
    let req = &r.requirement;
    let is_angle = &report.pose_is_angle;
    Some(match r.reason.as_ref()? {
        Reason::Violated { eps } => violation_text(req, is_angle, r.witness.as_ref()?, eps),
        Reason::Straddle {
            lower,
            upper,
            pose,
            why,
        } => {
            let s = straddle_text(req, *lower, *upper);
            match (why, pose) {
                (Some(w), Some(k)) => format!("{s}; pose {}: {w}", k + 1),
                (Some(w), None) => format!("{s}; {w}"),
                (None, _) => s,
            }
        }
        Reason::PoseNotCertified {
            index,
            pose,
            why,
            more,
        } => {
            let f = format!(
                "pose {} {} not certified: {why}",
                index + 1,
                pose_text(pose, is_angle)
            );
            match more {
                0 => f,
                n => format!("{f} (and {n} more poses)"),
            }
        }
        Reason::PartFailed { extent, why, more } => {
            let more = match more {
                0 => String::new(),
                n => format!(" (and {n} more parts)"),
            };
            format!(
                "no bound for part of the target, {}: {why}{more}",
                extent_text(extent, &report.pose_labels, is_angle),
            )
        }
        Reason::NoBound => format!("the study returned no bound for measure {}", req.measure),
    })
}

impl fmt::Display for GateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GateError::NoRequirements => {
                write!(
                    f,
                    "the design has no [[requirement]] tables: nothing to check"
                )
            }
            GateError::Requirement { name, message } => {
                write!(f, "requirement \"{name}\": {message}")
            }
            GateError::Pose {
                name,
                index,
                pose,
                is_angle,
                source,
            } => {
                let what = match source {
                    SetupError::Pose(_) | SetupError::Dof { .. } => "",
                    SetupError::Eps { .. } => "eps at ",
                };
                write!(
                    f,
                    "requirement \"{name}\": {what}pose {} {}: {source}",
                    index + 1,
                    pose_text(pose, is_angle)
                )
            }
            GateError::Robot(e) => fmt::Display::fmt(e, f),
        }
    }
}

impl std::error::Error for GateError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            GateError::Pose { source, .. } => Some(source),
            GateError::Robot(e) => e.source(),
            _ => None,
        }
    }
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
pub fn json(report: &GateReport) -> Value {
    let unit = |a: bool| if a { "rad" } else { "m" };
    let pose_units: serde_json::Map<String, Value> = report
        .pose_labels
        .iter()
        .zip(&report.pose_is_angle)
        .map(|(l, a)| (l.to_string(), unit(*a).into()))
        .collect();
    let pose_obj = |p: &[f64]| -> Value {
        let m: serde_json::Map<String, Value> = report
            .pose_labels
            .iter()
            .zip(p)
            .map(|(l, v)| (l.to_string(), json!(v)))
            .collect();
        Value::Object(m)
    };
    let reqs: Vec<Value> = report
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
                Target::Spatial {
                    region,
                    orientation,
                    theta_max,
                    sigma,
                } => json!({
                    "kind": "spatial", "region": region, "orientation": orientation,
                    "theta_max": theta_max, "sigma": sigma,
                }),
                Target::Line { from, to } => json!({
                    "kind": "line",
                    "from": from.iter().map(|c| c.f).collect::<Vec<_>>(),
                    "to": to.iter().map(|c| c.f).collect::<Vec<_>>(),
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
                "reason": reason_text(report, r),
                "witness": witness,
                "failed": failed,
                "evaluated": r.evaluated,
                "elapsed_s": r.elapsed_s,
            })
        })
        .collect();
    let (p, v, u) = report.counts();
    json!({
        "schema": CHECK_SCHEMA,
        "version": env!("CARGO_PKG_VERSION"),
        "design": &*report.design,
        "robot": report.robot,
        "verdict": report.verdict(),
        "exit_code": report.exit_code(),
        "counts": {"passed": p, "violated": v, "undecided": u},
        "units": {
            "pose": pose_units,
            "joints": report.joint_is_angle.iter().map(|a| unit(*a)).collect::<Vec<_>>(),
        },
        "requirements": reqs,
        "elapsed_s": report.elapsed_s,
    })
}

/// The reason text of a proved violation.
fn violation_text(req: &Requirement, is_angle: &[bool], w: &GateWitness, eps: &[f64]) -> String {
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
        pose_text(&w.pose, is_angle),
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

/// The display unit of a requirement: the unit its `max` was written in, or µm / deg for a
/// bare SI number.
pub(crate) fn display_unit(req: &Requirement) -> Unit {
    req.max_unit.unwrap_or(match req.kind {
        Kind::Length => Unit::Um,
        Kind::Angle => Unit::Deg,
    })
}

/// The name of a display unit (`µm`, `deg`, `arcsec`, …).
pub(crate) fn unit_name(u: Unit) -> &'static str {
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
pub(crate) fn format_in(si: f64, unit: Unit, digits: usize, round: Round) -> String {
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
pub(crate) fn show_max(req: &Requirement) -> String {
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
pub(crate) fn pose_text(p: &[f64], is_angle: &[bool]) -> String {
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
pub(crate) fn offsets_text(offset: &[f64], eps: &[f64]) -> String {
    let v: Vec<String> = offset
        .iter()
        .zip(eps)
        .map(|(t, e)| {
            let r = t / e;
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
fn extent_text(e: &[[f64; 2]], labels: &[&str], is_angle: &[bool]) -> String {
    let v: Vec<String> = (0..e.len().min(labels.len()))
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
