//! The report of a worst-case study ([`crate::study::worst`]) as JSON ([`json()`], schema
//! [`WORST_SCHEMA`]) and as a table ([`table`]). Nothing here computes a bound: certified
//! numbers are only converted to display units with outward rounding and printed with
//! directed decimal rounding (a printed lower bound is never above the proved one, a printed
//! upper never below).

use serde_json::{json, Value};

use crate::arith::interval::Interval;
use crate::arith::scalar::Real;
use crate::certify::robots::Robot;
use crate::output::table::{format_sig, Round};
use crate::sets::{Orientation, PoseSet};
use crate::solve::bnb::Status;
use crate::study::worst::{WorstReport, WorstSpec};

/// The JSON schema identifier of a worst-case report.
pub const WORST_SCHEMA: &str = "robacc-verify/region/1";

/// Width of the table (columns).
pub(crate) const WIDTH: usize = 100;

fn si_unit(is_angle: bool) -> &'static str {
    if is_angle {
        "rad"
    } else {
        "m"
    }
}

/// Whether a measure key is an angle.
fn measure_is_angle(key: &str) -> bool {
    key != "position"
}

/// The worst status over the measures.
pub fn overall_status(r: &WorstReport) -> Status {
    if r.measures.iter().any(|m| m.status == Status::NotCertified) {
        Status::NotCertified
    } else if r
        .measures
        .iter()
        .any(|m| m.status == Status::BudgetExhausted)
    {
        Status::BudgetExhausted
    } else {
        Status::Certified
    }
}

fn set_json(robot: &Robot, set: &PoseSet) -> Value {
    match set {
        PoseSet::Planar { region, phi } => json!({
            "kind": "planar", "region": region.text(), "phi": phi.map(|r| r.f),
        }),
        PoseSet::Polar { theta_max, sigma } => json!({
            "kind": "polar", "theta_max": theta_max.f, "phi": [0.0, std::f64::consts::TAU],
            "sigma": sigma.map(|r| r.f),
        }),
        PoseSet::Spatial {
            position,
            orientation,
        } => {
            let mut pos = serde_json::Map::new();
            for (k, l) in ["x", "y", "z"].iter().enumerate() {
                pos.insert(l.to_string(), json!(position[k].map(|r| r.f)));
            }
            let o = match orientation {
                Orientation::Fixed(a) => json!({
                    "kind": "fixed", "phi": a[0].f, "theta": a[1].f, "sigma": a[2].f,
                }),
                Orientation::Cap { theta_max, sigma } => json!({
                    "kind": "cap", "theta_max": theta_max.f,
                    "phi": [0.0, std::f64::consts::TAU], "sigma": sigma.map(|r| r.f),
                }),
            };
            json!({"kind": "spatial", "position": pos, "orientation": o})
        }
        PoseSet::Path { vertices } => {
            let labels = robot.pose_labels();
            let v: Vec<Value> = vertices
                .iter()
                .map(|p| pose_json(&labels, &p.iter().map(|r| r.f).collect::<Vec<f64>>()))
                .collect();
            json!({"kind": "path", "vertices": v})
        }
    }
}

fn pose_json(labels: &[&str], p: &[f64]) -> Value {
    let mut m = serde_json::Map::new();
    for k in 0..labels.len().min(p.len()) {
        m.insert(labels[k].to_string(), json!(p[k]));
    }
    Value::Object(m)
}

/// The enclosure of the exact pose a certificate was made at, per coordinate `[lo, hi]`.
fn enclosure_json(labels: &[&str], p: &[Real]) -> Value {
    let mut m = serde_json::Map::new();
    for k in 0..labels.len().min(p.len()) {
        m.insert(labels[k].to_string(), json!([p[k].iv.inf(), p[k].iv.sup()]));
    }
    Value::Object(m)
}

/// The report as JSON (schema [`WORST_SCHEMA`]), SI units throughout (a `units` object names
/// them):
/// ```text
/// { "schema": "robacc-verify/region/1", "version", "design", "robot", "working_mode",
///   "units": {"pose": {"x": "m", ..}, "joints": [..], "measures": {"position": "m", ..}},
///   "set": {"kind": "planar", "region", "phi"} | {"kind": "polar", "theta_max", "phi",
///          "sigma"} | {"kind": "spatial", "position": {"x": [a, b], "y", "z"},
///          "orientation": {"kind": "fixed", "phi", "theta", "sigma"} | {"kind": "cap",
///          "theta_max", "phi", "sigma"}} | {"kind": "path", "vertices": [{"x": .., ..}, ..]},
///   "eps": [..], "sources": {"tolerances": [{"name", "value", "unit"}], "clearances": [..]}
///   | null (the design's tolerances and clearances, when the study is over them),
///   "gap": 1e-4, "status": "certified" | "budget_exhausted" | "not_certified",
///   "measures": {"<key>": {"unit", "lower", "upper", "gap", "rel_gap", "status", "reason",
///       "witness": {"pose": {"x": ..}, "pose_enclosure": {"x": [lo, hi], ..},
///                   "offset": [..], "sources": {"joints", "parameters", "clearances"}
///                   | null (with tolerances: the whole point of the sources), "value",
///                   "along": {"segment", "fraction"} | null} | null}},
///   "failed": [{"extent": {"x": [lo, hi], ..}, "along": {"segment", "fraction": [f0, f1]}
///               | null, "reason"}],
///   "cells": 1234, "discarded": 12, "faces": 3, "elapsed_s": 1.5 }
/// ```
/// `upper` is over the set minus the `failed` parts; `null` bounds claim nothing. The
/// witness's `pose` is the nearest doubles of the pose its certificate was made at, for
/// reading; `pose_enclosure` encloses that exact pose (a polygon vertex, a path point `v + f·(w
/// − v)`), which is in the set even where its nearest double may lie an ulp outside it.
pub fn json(robot: &Robot, spec: &WorstSpec, r: &WorstReport) -> Value {
    let labels = robot.pose_labels();
    let pose_units: serde_json::Map<String, Value> = labels
        .iter()
        .zip(robot.pose_is_angle())
        .map(|(l, a)| (l.to_string(), si_unit(a).into()))
        .collect();
    let joints: Vec<&str> = robot.joint_is_angle().iter().map(|a| si_unit(*a)).collect();
    let mut munits = serde_json::Map::new();
    let mut measures = serde_json::Map::new();
    for m in &r.measures {
        let unit = si_unit(measure_is_angle(&m.key));
        munits.insert(m.key.clone(), unit.into());
        let (gap, rel_gap) = match (m.lower, m.upper) {
            (Some(l), Some(u)) => {
                let g = Interval::point(u) - Interval::point(l);
                let rel = (u > 0.0).then(|| (g / Interval::point(u)).sup());
                (Some(g.sup()), rel)
            }
            _ => (None, None),
        };
        let witness = m.witness.as_ref().map(|w| {
            let sources = match (&spec.sources, &w.sources) {
                (Some(s), Some(e)) => robot.sources_witness(s, e),
                _ => None,
            };
            json!({
                "pose": pose_json(&labels, &w.pose),
                "pose_enclosure": enclosure_json(&labels, &w.exact),
                "offset": w.offsets,
                "sources": sources,
                "value": w.value,
                "along": w.along.as_ref().map(|a| json!({
                    "segment": a.segment, "fraction": a.fraction,
                })),
            })
        });
        measures.insert(
            m.key.clone(),
            json!({
                "unit": unit,
                "lower": m.lower,
                "upper": m.upper,
                "upper_proved_part": m.upper_proved_part,
                "gap": gap,
                "rel_gap": rel_gap,
                "status": m.status,
                "reason": m.reason,
                "witness": witness,
            }),
        );
    }
    let failed: Vec<Value> = r
        .failed
        .iter()
        .map(|f| {
            let mut e = serde_json::Map::new();
            for (l, x) in labels.iter().zip(&f.extent) {
                e.insert(l.to_string(), json!(x));
            }
            json!({
                "extent": e,
                "along": f.along.map(|(s, fr)| json!({"segment": s, "fraction": fr})),
                "reason": f.reason,
            })
        })
        .collect();
    json!({
        "schema": WORST_SCHEMA,
        "version": env!("CARGO_PKG_VERSION"),
        "design": robot.design_json(),
        "robot": robot.name(),
        "working_mode": robot.working_mode(),
        "units": {"pose": pose_units, "joints": joints, "measures": munits},
        "set": set_json(robot, &spec.set),
        "eps": spec.eps.iter().map(|e| e.f).collect::<Vec<f64>>(),
        "sources": spec.sources.as_ref().and_then(|s| robot.named_sources(s)),
        "gap": spec.gap,
        "status": overall_status(r),
        "measures": measures,
        "failed": failed,
        "cells": r.cells,
        "discarded": r.discarded,
        "faces": r.faces,
        "elapsed_s": r.elapsed_s,
    })
}

/// A measure value in display units (µm or degrees), rounded as `round` says (the unit
/// conversion outward-rounded first).
fn shown(si: f64, is_angle: bool, round: Round, digits: usize) -> String {
    let f = if is_angle {
        Interval::point(180.0) / Interval::PI
    } else {
        Interval::point(1e6)
    };
    let v = Interval::point(si) * f;
    let x = match round {
        Round::Down => v.inf(),
        Round::Up => v.sup(),
        Round::Nearest => v.mid(),
    };
    let unit = if is_angle { "deg" } else { "µm" };
    format!("{} {unit}", format_sig(x, digits, round))
}

/// A pose coordinate for reading (mm or degrees, nearest).
fn coord(v: f64, is_angle: bool) -> String {
    if is_angle {
        format!("{} deg", format_sig(v.to_degrees(), 6, Round::Nearest))
    } else {
        format!("{} mm", format_sig(v * 1e3, 6, Round::Nearest))
    }
}

fn status_text(s: Status) -> &'static str {
    match s {
        Status::Certified => "certified",
        Status::BudgetExhausted => "budget exhausted",
        Status::NotCertified => "NOT certified",
    }
}

/// Wraps `text` to [`WIDTH`] columns with `indent` spaces after the first line.
fn wrap(text: &str, indent: usize) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for w in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + w.chars().count() > WIDTH {
            out.push_str(&line);
            out.push('\n');
            line = " ".repeat(indent);
        } else if !line.is_empty() && !line.ends_with(' ') {
            line.push(' ');
        }
        line.push_str(w);
    }
    out.push_str(&line);
    out.push('\n');
    out
}

/// The report as a table of at most 100 columns: positions in µm, angles in degrees,
/// the witness pose in mm and degrees.
pub fn table(robot: &Robot, spec: &WorstSpec, r: &WorstReport) -> String {
    let labels = robot.pose_labels();
    let angles = robot.pose_is_angle();
    let mut out = String::new();
    let set = match &spec.set {
        PoseSet::Planar { region, phi } => format!(
            "region {}, phi {}..{} deg",
            region.text(),
            format_sig(phi[0].f.to_degrees(), 6, Round::Nearest),
            format_sig(phi[1].f.to_degrees(), 6, Round::Nearest)
        ),
        PoseSet::Polar { theta_max, sigma } => format!(
            "theta <= {} deg, phi 0..360 deg, sigma {}..{} deg",
            format_sig(theta_max.f.to_degrees(), 6, Round::Nearest),
            format_sig(sigma[0].f.to_degrees(), 6, Round::Nearest),
            format_sig(sigma[1].f.to_degrees(), 6, Round::Nearest)
        ),
        PoseSet::Spatial {
            position,
            orientation,
        } => {
            let mm = |r: &Real| format_sig(r.f * 1e3, 6, Round::Nearest);
            let deg = |r: &Real| format_sig(r.f.to_degrees(), 6, Round::Nearest);
            let ranges: Vec<String> = ["x", "y", "z"]
                .iter()
                .zip(position)
                .map(|(l, r)| {
                    if r[0] == r[1] {
                        format!("{l} {} mm", mm(&r[0]))
                    } else {
                        format!("{l} {}..{} mm", mm(&r[0]), mm(&r[1]))
                    }
                })
                .collect();
            let o = match orientation {
                Orientation::Fixed(a) => format!(
                    "orientation (phi, theta, sigma) = ({}, {}, {}) deg",
                    deg(&a[0]),
                    deg(&a[1]),
                    deg(&a[2])
                ),
                Orientation::Cap { theta_max, sigma } => format!(
                    "theta <= {} deg, phi 0..360 deg, sigma {}..{} deg",
                    deg(theta_max),
                    deg(&sigma[0]),
                    deg(&sigma[1])
                ),
            };
            format!("{}, {o}", ranges.join(", "))
        }
        PoseSet::Path { vertices } => {
            let (n, s) = (vertices.len(), vertices.len().saturating_sub(1));
            format!(
                "path of {n} {} ({s} {})",
                if n == 1 { "vertex" } else { "vertices" },
                if s == 1 { "segment" } else { "segments" }
            )
        }
    };
    out.push_str(&wrap(
        &format!(
            "robacc-verify worst case: {}, {set}, relative gap {}",
            robot.name(),
            spec.gap
        ),
        2,
    ));
    let ej: Vec<String> = spec
        .eps
        .iter()
        .zip(robot.joint_is_angle())
        .map(|(e, a)| {
            if a {
                format!("{} rad", format_sig(e.f, 6, Round::Nearest))
            } else {
                format!("{} µm", format_sig(e.f * 1e6, 6, Round::Nearest))
            }
        })
        .collect();
    out.push_str(&format!("eps: {}\n", ej.join(", ")));
    if let Some(n) = spec.sources.as_ref().and_then(|s| robot.named_sources(s)) {
        out.push_str(&format!(
            "all error sources: actuators, {} tolerances, {} clearances (--no-tolerances: \
             actuators alone)\n",
            n.tolerances.len(),
            n.clearances.len()
        ));
    }
    out.push('\n');
    out.push_str(&format!(
        "{:<12} {:<18} {:<18} {:<10} {}\n",
        "measure", "lower", "upper", "rel gap", "status"
    ));
    for m in &r.measures {
        let a = measure_is_angle(&m.key);
        let lo = m.lower.map_or("-".into(), |l| shown(l, a, Round::Down, 9));
        let up = m.upper.map_or("-".into(), |u| shown(u, a, Round::Up, 9));
        let rel = match (m.lower, m.upper) {
            (Some(l), Some(u)) if u > 0.0 => {
                let g = (Interval::point(u) - Interval::point(l)) / Interval::point(u);
                format_sig(g.sup(), 2, Round::Up)
            }
            _ => "-".into(),
        };
        out.push_str(&format!(
            "{:<12} {:<18} {:<18} {:<10} {}\n",
            m.key,
            lo,
            up,
            rel,
            status_text(m.status)
        ));
    }
    out.push('\n');
    for m in &r.measures {
        if let Some(w) = &m.witness {
            let p: Vec<String> = (0..labels.len().min(w.pose.len()))
                .map(|k| format!("{} {}", labels[k], coord(w.pose[k], angles[k])))
                .collect();
            let along = w.along.as_ref().map_or(String::new(), |a| {
                format!(
                    " (segment {}, {}% along)",
                    a.segment + 1,
                    format_sig(a.fraction * 100.0, 4, Round::Nearest)
                )
            });
            let t: Vec<String> = w
                .offsets
                .iter()
                .zip(&spec.eps)
                .map(|(t, e)| format_sig(t / e.f, 4, Round::Nearest))
                .collect();
            let more = if w.sources.is_some() {
                "; perturbations in the JSON"
            } else {
                ""
            };
            out.push_str(&wrap(
                &format!(
                    "worst {}: at {}{along}; joint offsets ({}) eps{more}",
                    m.key,
                    p.join(", "),
                    t.join(", ")
                ),
                2,
            ));
        }
        if let (None, Some(u)) = (m.upper, m.upper_proved_part) {
            let a = measure_is_angle(&m.key);
            out.push_str(&wrap(
                &format!(
                    "{}: at most {} over the proved part only (no bound over the set)",
                    m.key,
                    shown(u, a, Round::Up, 9)
                ),
                2,
            ));
        }
        if let Some(why) = &m.reason {
            out.push_str(&wrap(&format!("{}: {why}", m.key), 2));
        }
    }
    if !r.failed.is_empty() {
        out.push_str(&wrap(
            &format!(
                "{} part(s) of the set could not be proved (no bound claimed there), e.g.:",
                r.failed.len()
            ),
            2,
        ));
        for f in r.failed.iter().take(5) {
            let e: Vec<String> = (0..labels.len().min(f.extent.len()))
                .map(|k| {
                    format!(
                        "{} {}..{}",
                        labels[k],
                        coord(f.extent[k][0], angles[k]),
                        coord(f.extent[k][1], angles[k])
                    )
                })
                .collect();
            out.push_str(&wrap(&format!("  {}: {}", e.join(", "), f.reason), 4));
        }
    }
    let mut notes = Vec::new();
    if r.discarded > 0 {
        notes.push(format!("{} set aside: no maximiser", r.discarded));
    }
    if r.faces > 0 {
        notes.push(format!("{} reduced to a face of the set", r.faces));
    }
    let discarded = if notes.is_empty() {
        String::new()
    } else {
        format!(" ({}; by monotonicity)", notes.join(", "))
    };
    out.push_str(&format!(
        "cells: {}{discarded}, elapsed: {:.2} s\n",
        r.cells, r.elapsed_s
    ));
    out
}
