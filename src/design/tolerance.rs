//! `[[tolerance]]` and `[[clearance]]` tables: geometric tolerances of the family's
//! parameters and clearances of its passive joints, resolved against the model's lists
//! ([`crate::model::Model::geometric_parameters`], [`crate::model::Model::clearance_joints`]).
//!
//! ```toml
//! [[tolerance]]
//! parameter = "base"        # every leg's base point: the default of a kind
//! within = "10um"
//! [[tolerance]]
//! parameter = "leg.2.base"  # one parameter (both components) overrides its kind's default
//! within = "20um"
//! [[tolerance]]
//! parameter = "leg.2.base.x" # one component overrides its parameter's
//! within = "5um"
//! [[clearance]]
//! joint = "platform"        # or "leg.1.platform"
//! radius = "5um"
//! ```

use super::node::{Node, V};
use super::*;
use crate::arith::quantity::Kind;
use crate::model::{ClearanceJoint, GeoParam, Model};

/// The tolerances and clearances of a design, resolved per component and per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Tolerances {
    /// The family's geometric parameters, in the model's order.
    pub params: Vec<GeoParam>,
    /// The tolerance of each of their components, in order (zero: exact), SI units.
    pub within: Vec<Real>,
    /// The family's clearance joints.
    pub joints: Vec<ClearanceJoint>,
    /// The clearance radius of each joint (zero: none), metres.
    pub clearance: Vec<Real>,
}

impl Tolerances {
    /// Whether any tolerance or clearance is non-zero.
    pub fn any(&self) -> bool {
        self.within
            .iter()
            .chain(&self.clearance)
            .any(|r| r.iv.sup() > 0.0)
    }
}

/// The parameters and clearance joints of a geometry's model (empty for the families
/// without tolerance support).
pub fn source_lists(g: &Geometry) -> (Vec<GeoParam>, Vec<ClearanceJoint>) {
    match g {
        Geometry::Rpr3(m) => (m.geometric_parameters(), m.clearance_joints()),
        Geometry::Rpr3Prismatic(m) => (m.geometric_parameters(), m.clearance_joints()),
        Geometry::Prr3(m) => (m.geometric_parameters(), m.clearance_joints()),
        Geometry::Rrr3(m) => (m.geometric_parameters(), m.clearance_joints()),
        Geometry::GoughStewart(_) => (
            crate::model::gough_stewart::parameters(),
            crate::model::gough_stewart::clearance_joints(),
        ),
        Geometry::Spherical3rrr(p) => crate::model::srrr3::Srrr3::new(p.clone())
            .map(|m| (m.geometric_parameters(), m.clearance_joints()))
            .unwrap_or_default(),
    }
}

fn nonneg(n: &Node, path: &str, kind: Kind) -> R<Real> {
    let r = quantity(n, path, kind)?;
    if !(r.iv.inf() >= 0.0) || !r.f.is_finite() {
        return fail(
            &n.span,
            path,
            DesignErrorKind::Expected {
                expected: format!("{kind} >= 0"),
                found: found(n),
            },
        );
    }
    Ok(r)
}

/// One table's target: `(level, indices)` — level 0 a kind, 1 a parameter or joint, 2 a
/// component; indices into the component (or joint) list.
type Target = (u8, Vec<usize>);

type Entries = Vec<(String, Mv)>;

/// The tolerances and the tables as written (tolerances, clearances).
type Parsed = (Tolerances, Vec<Entries>, Vec<Entries>);

/// Parses the `[[tolerance]]` and `[[clearance]]` arrays; `None` when the file has neither.
pub(super) fn parse(
    tol: Option<&Node>,
    clear: Option<&Node>,
    family: Family,
    geometry: &Geometry,
) -> R<Option<Parsed>> {
    if tol.is_none() && clear.is_none() {
        return Ok(None);
    }
    let (params, joints) = source_lists(geometry);
    if params.is_empty() {
        let (n, key) = match (tol, clear) {
            (Some(n), _) => (n, "tolerance"),
            (None, Some(n)) => (n, "clearance"),
            _ => unreachable!("one of them is present"),
        };
        return fail(
            &n.span,
            key,
            DesignErrorKind::Requirement(format!(
                "tolerances and clearances are not supported for the {} family yet (supported: \
                 3rpr, 3rpr-prismatic, 3prr, 3rrr, spherical-3rrr, gough-stewart)",
                family.name()
            )),
        );
    }
    // Components: (parameter index, component index) in order.
    let mut comps = Vec::new();
    for (p, par) in params.iter().enumerate() {
        for c in 0..par.components.len() {
            comps.push((p, c));
        }
    }
    let mut within = vec![Real::from_f64(0.0); comps.len()];
    let mut clearance = vec![Real::from_f64(0.0); joints.len()];
    // Legs: the parameters of the first kind, one per leg.
    let legs = params.iter().filter(|p| p.kind == params[0].kind).count();
    let comp_name = |k: usize| {
        let (p, c) = comps[k];
        let par = &params[p];
        if par.components.len() == 1 {
            par.name.clone()
        } else {
            format!("{}.{}", par.name, par.components[c])
        }
    };
    // Tolerances.
    let mut tol_m = Vec::new();
    if let Some(node) = tol {
        let V::Array(tables) = &node.v else {
            return expected(node, "tolerance", "[[tolerance]] tables");
        };
        let mut kinds: Vec<&str> = params.iter().map(|p| p.kind).collect();
        kinds.dedup();
        kinds.sort_unstable();
        kinds.dedup();
        let mut names: Vec<String> = kinds.iter().map(|s| s.to_string()).collect();
        names.extend(params.iter().map(|p| p.name.clone()));
        names.extend((0..comps.len()).map(comp_name));
        names.sort();
        names.dedup();
        let mut seen: Vec<(Target, usize)> = Vec::new();
        let mut parsed: Vec<(Target, Real)> = Vec::new();
        for (i, t) in tables.iter().enumerate() {
            let path = format!("tolerance[{}]", i + 1);
            let entries = table(t, &path, &["parameter", "within"])?;
            let pn = require(
                entries,
                t,
                &path,
                "parameter",
                "a parameter name such as \"leg.2.base\", or a kind such as \"base\"",
            )?;
            let V::Str(name) = &pn.v else {
                return expected(pn, &join(&path, "parameter"), "a parameter name (a string)");
            };
            let name = name.trim();
            let target: Target = if kinds.contains(&name) {
                (
                    0,
                    (0..comps.len())
                        .filter(|&k| params[comps[k].0].kind == name)
                        .collect(),
                )
            } else if let Some(p) = params.iter().position(|p| p.name == name) {
                (1, (0..comps.len()).filter(|&k| comps[k].0 == p).collect())
            } else if let Some(k) = (0..comps.len()).find(|&k| comp_name(k) == name) {
                (2, vec![k])
            } else {
                let refs: Vec<&str> = names.iter().map(String::as_str).collect();
                return fail(
                    &pn.span,
                    &join(&path, "parameter"),
                    DesignErrorKind::UnknownName {
                        what: "parameter",
                        found: name.to_string(),
                        expected: format!(
                            "a kind ({}), a parameter leg.<1-{legs}>.<kind>, or a component \
                             such as {}",
                            kinds.join(", "),
                            comp_name(0)
                        ),
                        suggestion: nearest(name, &refs),
                    },
                );
            };
            if let Some((_, j)) = seen.iter().find(|(tg, _)| *tg == target) {
                return fail(
                    &pn.span,
                    &join(&path, "parameter"),
                    DesignErrorKind::Requirement(format!(
                        "duplicate tolerance of \"{name}\" (also tolerance[{}])",
                        j + 1
                    )),
                );
            }
            seen.push((target.clone(), i));
            let kind = Kind::of(params[comps[target.1[0]].0].angle);
            let wn = require(entries, t, &path, "within", "the tolerance, e.g. \"20um\"")?;
            let w = nonneg(wn, &join(&path, "within"), kind)?;
            parsed.push((target, w));
            tol_m.push(
                entries
                    .iter()
                    .map(|e| (e.key.clone(), mirror(&e.node)))
                    .collect(),
            );
        }
        for level in 0..3 {
            for ((lv, ks), w) in &parsed {
                if *lv == level {
                    for &k in ks {
                        within[k] = *w;
                    }
                }
            }
        }
    }
    // Clearances.
    let mut clear_m = Vec::new();
    if let (Some(node), true) = (clear, joints.is_empty()) {
        return fail(
            &node.span,
            "clearance",
            DesignErrorKind::Requirement(format!(
                "the {} family has no joints with a clearance (its joint axes all pass through \
                 the centre of rotation; a displaced joint is not modelled): give its \
                 tolerances only",
                family.name()
            )),
        );
    }
    if let Some(node) = clear {
        let V::Array(tables) = &node.v else {
            return expected(node, "clearance", "[[clearance]] tables");
        };
        let mut kinds: Vec<&str> = joints.iter().map(|j| j.kind).collect();
        kinds.sort_unstable();
        kinds.dedup();
        let mut names: Vec<String> = kinds.iter().map(|s| s.to_string()).collect();
        names.extend(joints.iter().map(|j| j.name.clone()));
        let mut seen: Vec<(Target, usize)> = Vec::new();
        let mut parsed: Vec<(Target, Real)> = Vec::new();
        for (i, t) in tables.iter().enumerate() {
            let path = format!("clearance[{}]", i + 1);
            let entries = table(t, &path, &["joint", "radius"])?;
            let jn = require(
                entries,
                t,
                &path,
                "joint",
                "a passive joint such as \"leg.1.platform\", or a kind such as \"platform\"",
            )?;
            let V::Str(name) = &jn.v else {
                return expected(jn, &join(&path, "joint"), "a joint name (a string)");
            };
            let name = name.trim();
            let target: Target = if kinds.contains(&name) {
                (
                    0,
                    (0..joints.len())
                        .filter(|&k| joints[k].kind == name)
                        .collect(),
                )
            } else if let Some(k) = joints.iter().position(|j| j.name == name) {
                (1, vec![k])
            } else {
                let refs: Vec<&str> = names.iter().map(String::as_str).collect();
                return fail(
                    &jn.span,
                    &join(&path, "joint"),
                    DesignErrorKind::UnknownName {
                        what: "joint",
                        found: name.to_string(),
                        expected: format!(
                            "a kind ({}) or a joint leg.<1-{legs}>.<kind>",
                            kinds.join(", ")
                        ),
                        suggestion: nearest(name, &refs),
                    },
                );
            };
            if let Some((_, j)) = seen.iter().find(|(tg, _)| *tg == target) {
                return fail(
                    &jn.span,
                    &join(&path, "joint"),
                    DesignErrorKind::Requirement(format!(
                        "duplicate clearance of \"{name}\" (also clearance[{}])",
                        j + 1
                    )),
                );
            }
            seen.push((target.clone(), i));
            let rn = require(
                entries,
                t,
                &path,
                "radius",
                "the clearance radius, e.g. \"5um\"",
            )?;
            let r = nonneg(rn, &join(&path, "radius"), Kind::Length)?;
            parsed.push((target, r));
            clear_m.push(
                entries
                    .iter()
                    .map(|e| (e.key.clone(), mirror(&e.node)))
                    .collect(),
            );
        }
        for level in 0..2 {
            for ((lv, ks), r) in &parsed {
                if *lv == level {
                    for &k in ks {
                        clearance[k] = *r;
                    }
                }
            }
        }
    }
    Ok(Some((
        Tolerances {
            params,
            within,
            joints,
            clearance,
        },
        tol_m,
        clear_m,
    )))
}
