//! Accuracy requirements of a design file: the `[[requirement]]` tables that the accuracy gate
//! (`robacc-verify check`, [`crate::study::gate`]) certifies.
//!
//! ```toml
//! [[requirement]]
//! name = "position over the working disk"
//! measure = "position"          # a measure of the robot: position, orientation (planar),
//!                               # tilt, torsion (spherical)
//! max = "20um"                  # the largest error allowed, with the measure's kind of unit
//! region = "disk:0.2"           # exactly one target (see below)
//! phi = "0deg..10deg"
//! eps = "2e-4"                  # optional: ε of the joints (default: the design's)
//! gap = 1e-4                    # optional: relative gap of the certificates (default 1e-4)
//! ```
//!
//! Targets (exactly one):
//! - `region` (`disk:R[@x,y]`, `box:x0,x1,y0,y1`, `polygon:x,y;...`) with optional `phi`
//!   (`a..b` or one angle, default `0`): planar robots, every position of the region at
//!   every orientation of the range;
//! - `theta_max` (an angle in `(0°, 180°)`) with optional `sigma` (`a..b` or one angle,
//!   default `0`): spherical robots, every Tilt-and-Torsion orientation with tilt
//!   `θ ≤ theta_max`, any azimuth and torsion in the range;
//! - `poses = [["10mm", "0", "5deg"], ...]`: these nominal poses (the robot's pose
//!   coordinates, as for `pose --pose`: three, or six for `gough-stewart`,
//!   `[x, y, z, phi, theta, sigma]`);
//! - `path = "paths/pick.csv"`: the polyline through the poses of a CSV file (one pose per
//!   line, as for `--pose`; `#` comments, blank lines and a header line naming the pose
//!   coordinates are skipped; at least two poses), relative to the design file;
//! - `line = "POSE..POSE"`: the straight segment between two poses (`"0,0,0..50mm,0,10deg"`).
//!
//! A requirement holds when the certified maximum of the measure over every nominal pose of
//! the target and every joint error in its box is at most `max`.
//!
//! Robots of six joints (`gough-stewart`, the built-in `hexapod`: measures `position`, `tilt`,
//! `torsion`) take `region = "box:x0,x1,y0,y1,z0,z1"` (`x0 = x1` for one value) with either
//! `orientation = "φ,θ,σ"` (one orientation, default `0,0,0`) or `theta_max` with optional
//! `sigma` (every orientation of that Tilt-and-Torsion cap), and `poses`, `path`, `line` of
//! six coordinates. `eps` is then one quantity or an array of six.

use std::ops::Deref;
use std::path::{Path, PathBuf};

use super::node::{Node, V};
use super::{
    array, expected, fail, found, get, item_path, join, nearest, positive, quantity, require,
    table, DesignErrorKind, Family, Mv, R,
};
use crate::arith::quantity::{parse_list, Kind, ListError, Unit};
use crate::arith::scalar::Real;
use crate::model::gough_stewart::HEXAPOD_LABELS;
use crate::sets::{parse_range, Region};

/// The default relative gap of the certificates behind a requirement.
pub const DEFAULT_GAP: f64 = 1e-4;

/// The keys of a `[[requirement]]` table.
const KEYS: &[&str] = &[
    "name",
    "measure",
    "max",
    "region",
    "phi",
    "theta_max",
    "sigma",
    "orientation",
    "poses",
    "path",
    "line",
    "eps",
    "gap",
];

/// The set of nominal poses a requirement is about.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// Planar robots: every position of `region` at every orientation of `phi` (texts as
    /// written, validated; [`crate::sets::PoseSet::from_texts`] reads them).
    Region {
        /// `disk:R[@x,y]`, `box:x0,x1,y0,y1` or `polygon:x,y;...`.
        region: String,
        /// `a..b` or one angle; `None`: `0`.
        phi: Option<String>,
    },
    /// Spherical robots: every Tilt-and-Torsion orientation with tilt `θ ≤ theta_max`
    /// (texts as written, validated).
    Tilt {
        /// The largest tilt, an angle in `(0°, 180°)`.
        theta_max: String,
        /// `a..b` or one angle; `None`: `0`.
        sigma: Option<String>,
    },
    /// Robots of six pose coordinates (`gough-stewart`): every position of the box `region`
    /// (`box:x0,x1,y0,y1,z0,z1`) at the orientation `orientation` (`φ,θ,σ`; `None` and no
    /// cap: `0,0,0`) or at every orientation of the Tilt-and-Torsion cap `theta_max`,
    /// `sigma` (texts as written, validated; [`crate::sets::PoseSet::from_texts_oriented`]
    /// reads them).
    Spatial {
        /// `box:x0,x1,y0,y1,z0,z1`.
        region: String,
        /// One orientation `φ,θ,σ`.
        orientation: Option<String>,
        /// The cap's largest tilt.
        theta_max: Option<String>,
        /// The cap's torsion range.
        sigma: Option<String>,
    },
    /// These nominal poses (exact values, the robot's pose coordinates in SI units: three
    /// per pose, or six for `gough-stewart`).
    Poses(Vec<Vec<Real>>),
    /// The polyline through the poses of a CSV file (`parse_path`), read when the
    /// requirement is checked.
    Path {
        /// The file name as written.
        file: String,
        /// The file to read: `file` relative to the design file's directory (when the design
        /// was loaded from a file), else as written.
        resolved: PathBuf,
    },
    /// The straight segment between two poses (exact values, SI: three coordinates, or six
    /// for `gough-stewart`).
    Line {
        /// Start.
        from: Vec<Real>,
        /// End.
        to: Vec<Real>,
    },
}

impl Target {
    /// The key the target is written with: `region`, `theta_max`, `poses`, `path`, `line`.
    pub fn key(&self) -> &'static str {
        match self {
            Target::Region { .. } | Target::Spatial { .. } => "region",
            Target::Tilt { .. } => "theta_max",
            Target::Poses(_) => "poses",
            Target::Path { .. } => "path",
            Target::Line { .. } => "line",
        }
    }
}

/// The pose coordinates of a six-coordinate family, to validate its sets' texts.
struct SixCoordinates(&'static str);

impl crate::sets::PoseCoordinates for SixCoordinates {
    fn name(&self) -> &str {
        self.0
    }
    fn pose_is_angle(&self) -> Vec<bool> {
        vec![false, false, false, true, true, true]
    }
}

/// `three`, `six`, or the number.
pub(crate) fn count_word(n: usize) -> String {
    match n {
        3 => "three".into(),
        6 => "six".into(),
        n => n.to_string(),
    }
}

/// The most joints of a robot (the Gough–Stewart platforms have six).
const MAX_JOINTS: usize = 6;

/// ε of the joints of a requirement: one exact value per joint (three, or six for
/// `gough-stewart`). Reads as a slice (`eps[1]`, `eps.len()`, `eps.iter()`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointEps {
    len: usize,
    values: [Real; MAX_JOINTS],
}

impl JointEps {
    /// The ε of `values` (one per joint); `None` unless there are 1 to 6.
    pub fn new(values: &[Real]) -> Option<JointEps> {
        let first = *values.first()?;
        if values.len() > MAX_JOINTS {
            return None;
        }
        let mut v = [first; MAX_JOINTS];
        v[..values.len()].copy_from_slice(values);
        Some(JointEps {
            len: values.len(),
            values: v,
        })
    }

    /// The values, one per joint.
    pub fn as_slice(&self) -> &[Real] {
        &self.values[..self.len]
    }

    /// The values as an array of `N` (`None` unless there are `N` joints).
    pub fn to_array<const N: usize>(&self) -> Option<[Real; N]> {
        self.as_slice().try_into().ok()
    }
}

impl Deref for JointEps {
    type Target = [Real];
    fn deref(&self) -> &[Real] {
        self.as_slice()
    }
}

/// One accuracy requirement.
#[derive(Clone, Debug)]
pub struct Requirement {
    /// Its name (unique in the file).
    pub name: String,
    /// The measure key (`position`, `orientation`, `tilt`, `torsion`).
    pub measure: &'static str,
    /// Whether the measure is a length or an angle.
    pub kind: Kind,
    /// The largest error allowed: the enclosure of the exact decimal written, in SI units.
    pub max: Real,
    /// `max` as written (`"20um"`).
    pub max_text: String,
    /// The unit `max` was written in (`None`: a bare SI number).
    pub max_unit: Option<Unit>,
    /// The nominal poses.
    pub target: Target,
    /// ε of the joints for this requirement, one per joint (`None`: the design's default).
    pub eps: Option<JointEps>,
    /// The relative gap of its certificates (`None`: [`DEFAULT_GAP`]).
    pub gap: Option<f64>,
    /// The line of the file its table starts at (TOML files only).
    pub line: Option<usize>,
}

impl PartialEq for Requirement {
    /// Every field but [`Requirement::line`] (where the table was written).
    fn eq(&self, o: &Requirement) -> bool {
        self.name == o.name
            && self.measure == o.measure
            && self.kind == o.kind
            && self.max == o.max
            && self.max_text == o.max_text
            && self.max_unit == o.max_unit
            && self.target == o.target
            && self.eps == o.eps
            && self.gap == o.gap
    }
}

impl Requirement {
    /// The relative gap of its certificates (`gap`, or [`DEFAULT_GAP`]).
    pub fn gap(&self) -> f64 {
        self.gap.unwrap_or(DEFAULT_GAP)
    }
}

/// The measures of a family: key and kind, in report order.
pub(crate) fn measures_of(family: Family) -> &'static [(&'static str, Kind)] {
    match family {
        Family::Spherical3rrr => &[("tilt", Kind::Angle), ("torsion", Kind::Angle)],
        Family::GoughStewart => &[
            ("position", Kind::Length),
            ("tilt", Kind::Angle),
            ("torsion", Kind::Angle),
        ],
        _ => &[("position", Kind::Length), ("orientation", Kind::Angle)],
    }
}

/// The pose coordinates of a family: names and kinds (the `--pose` order; three, or six for
/// `gough-stewart`).
pub(crate) fn pose_coordinates(family: Family) -> (&'static [&'static str], &'static [Kind]) {
    use Kind::{Angle, Length};
    match family {
        Family::Spherical3rrr => (&["phi", "theta", "sigma"], &[Angle; 3]),
        Family::GoughStewart => (
            &HEXAPOD_LABELS,
            &[Length, Length, Length, Angle, Angle, Angle],
        ),
        _ => (&["x", "y", "phi"], &[Length, Length, Angle]),
    }
}

/// The unit suffix of a quantity as written (`"20um"` → `um`), if any.
fn unit_of_text(text: &str) -> Option<Unit> {
    let t = text.trim();
    let split =
        t.find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-')))?;
    Unit::parse(t[split..].trim())
}

/// A string value.
fn string<'a>(n: &'a Node, path: &str, what: &str) -> R<&'a str> {
    match &n.v {
        V::Str(s) => Ok(s),
        _ => expected(n, path, what),
    }
}

fn invalid<T>(n: &Node, path: &str, message: String) -> R<T> {
    fail(&n.span, path, DesignErrorKind::Requirement(message))
}

/// The quantities of a pose (an array, one per coordinate), exact.
fn pose_array(n: &Node, path: &str, labels: &[&str], kinds: &[Kind]) -> R<Vec<Real>> {
    let what = format!(
        "a pose: an array of {} quantities ({})",
        count_word(labels.len()),
        labels.join(", ")
    );
    let items = array(n, path, labels.len(), &what)?;
    items
        .iter()
        .zip(kinds)
        .enumerate()
        .map(|(k, (item, &kind))| quantity(item, &item_path(path, k), kind))
        .collect()
}

/// A pose of three coordinates written `x,y,phi` (one quantity per coordinate); the message
/// names the coordinate.
fn pose_text(text: &str, labels: &[&str], kinds: &[Kind]) -> Result<Vec<Real>, String> {
    let v = parse_list(text, kinds).map_err(|e| match e {
        ListError::Empty => format!("empty pose; expected {}", labels.join(",")),
        ListError::Count { expected, found } => format!(
            "expected {expected} comma-separated values ({}), got {found}",
            labels.join(",")
        ),
        ListError::Item { position, source } => {
            format!("coordinate {position} ({}): {source}", labels[position - 1])
        }
    })?;
    Ok(v)
}

/// Parses the poses of a path file: one pose per line as for `--pose` (`x,y,phi` or
/// `phi,theta,sigma`, unit suffixes allowed, bare numbers SI); blank lines, lines starting
/// with `#` and a first line naming the coordinates (`x,y,phi`) are skipped. At least two
/// poses. Returns the poses (exact values, SI) or a message `line N: ...`.
pub(crate) fn parse_path(text: &str, family: Family) -> Result<Vec<Vec<Real>>, String> {
    let (labels, kinds) = pose_coordinates(family);
    let mut out = Vec::new();
    let mut first = true;
    for (k, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let header = t.split(',').map(str::trim).eq(labels.iter().copied());
        if std::mem::take(&mut first) && header {
            continue;
        }
        let p = pose_text(t, labels, kinds).map_err(|e| format!("line {}: {e}", k + 1))?;
        out.push(p);
    }
    if out.len() < 2 {
        return Err(format!(
            "a path needs at least two poses ({}), found {}",
            labels.join(","),
            out.len()
        ));
    }
    Ok(out)
}

/// The entries of one table, as written.
type Entries = Vec<(String, Mv)>;

/// The requirements of a design file (`requirement`: an array of tables), validated for a
/// robot of `family`; `dir` is the design file's directory (paths are relative to it).
pub(super) fn parse_all(
    node: Option<&Node>,
    family: Family,
    dir: Option<&Path>,
    line_of: &dyn Fn(&Option<std::ops::Range<usize>>) -> Option<usize>,
) -> R<(Vec<Requirement>, Vec<Entries>)> {
    let Some(node) = node else {
        return Ok((Vec::new(), Vec::new()));
    };
    let V::Array(tables) = &node.v else {
        return expected(node, "requirement", "[[requirement]] tables");
    };
    let mut out: Vec<Requirement> = Vec::with_capacity(tables.len());
    let mut mirrors = Vec::with_capacity(tables.len());
    for (i, t) in tables.iter().enumerate() {
        let path = format!("requirement[{}]", i + 1);
        let r = parse_one(t, &path, family, dir, line_of)?;
        if let Some(j) = out.iter().position(|o| o.name == r.name) {
            let entries = table(t, &path, KEYS)?;
            let n = get(entries, "name").unwrap_or(t);
            return invalid(
                n,
                &join(&path, "name"),
                format!(
                    "duplicate requirement name \"{}\" (also requirement[{}])",
                    r.name,
                    j + 1
                ),
            );
        }
        out.push(r);
        let entries = table(t, &path, KEYS)?;
        mirrors.push(
            entries
                .iter()
                .map(|e| (e.key.clone(), super::mirror(&e.node)))
                .collect(),
        );
    }
    Ok((out, mirrors))
}

fn parse_one(
    t: &Node,
    path: &str,
    family: Family,
    dir: Option<&Path>,
    line_of: &dyn Fn(&Option<std::ops::Range<usize>>) -> Option<usize>,
) -> R<Requirement> {
    let e = table(t, path, KEYS)?;
    let p = |k: &str| join(path, k);
    let name_n = require(e, t, path, "name", "the requirement's name")?;
    let name = string(name_n, &p("name"), "a string")?.to_string();
    if name.trim().is_empty() {
        return invalid(name_n, &p("name"), "the name is empty".into());
    }
    let measure_n = require(e, t, path, "measure", "a measure of the robot")?;
    let measures = measures_of(family);
    let keys: Vec<&str> = measures.iter().map(|m| m.0).collect();
    let m_text = string(measure_n, &p("measure"), "a measure name (a string)")?;
    let Some(&(measure, kind)) = measures.iter().find(|m| m.0 == m_text.trim()) else {
        return fail(
            &measure_n.span,
            &p("measure"),
            DesignErrorKind::UnknownName {
                what: "measure",
                found: m_text.to_string(),
                expected: keys.join(", "),
                suggestion: nearest(m_text.trim(), &keys),
            },
        );
    };
    let max_n = require(
        e,
        t,
        path,
        "max",
        &format!("the largest error allowed, {kind}"),
    )?;
    let max = positive(max_n, &p("max"), kind)?;
    let max_text = match &max_n.v {
        V::Str(s) | V::Num(s) => s.trim().to_string(),
        _ => found(max_n),
    };
    let max_unit = unit_of_text(&max_text);

    let jkind = Kind::of(family.joint_is_angle());
    let joints = family.legs();
    let eps = match get(e, "eps") {
        None => None,
        Some(n @ Node { v: V::Array(_), .. }) => {
            let what = format!("one quantity, or an array of {}", count_word(joints));
            let items = array(n, &p("eps"), joints, &what)?;
            let v = items
                .iter()
                .enumerate()
                .map(|(k, item)| positive(item, &item_path(&p("eps"), k), jkind))
                .collect::<R<Vec<_>>>()?;
            JointEps::new(&v)
        }
        Some(n) => JointEps::new(&vec![positive(n, &p("eps"), jkind)?; joints]),
    };
    let gap = match get(e, "gap") {
        None => None,
        Some(n) => {
            const WHAT: &str = "a relative gap: a number in (0, 1)";
            let g = match &n.v {
                V::Num(s) | V::Str(s) => s.trim().parse::<f64>().ok(),
                _ => None,
            };
            match g {
                Some(g) if g > 0.0 && g < 1.0 => Some(g),
                _ => return expected(n, &p("gap"), WHAT),
            }
        }
    };

    // The target: exactly one of region, theta_max, poses, path, line.
    let spherical = family == Family::Spherical3rrr;
    // In the order written (the second one is reported).
    let targets: Vec<&str> = e
        .iter()
        .map(|x| x.key.as_str())
        .filter(|k| ["region", "theta_max", "poses", "path", "line"].contains(k))
        .collect();
    let (labels, kinds) = pose_coordinates(family);
    // Robots of six pose coordinates: a region of positions with an orientation or a cap of
    // orientations (theta_max goes with the region there).
    let six = labels.len() == 6;
    let targets: Vec<&str> = if six {
        targets.into_iter().filter(|k| *k != "theta_max").collect()
    } else {
        targets
    };
    let choices = if six {
        "region (box:x0,x1,y0,y1,z0,z1 with orientation, or theta_max and sigma), poses, path \
         or line"
    } else if spherical {
        "theta_max (with sigma), poses, path or line"
    } else {
        "region (with phi), poses, path or line"
    };
    match targets.as_slice() {
        [] => return invalid(t, path, format!("no target: give exactly one of {choices}")),
        [_] => {}
        [a, b, ..] => {
            let n = get(e, b).unwrap_or(t);
            return invalid(
                n,
                &p(b),
                format!("two targets ({a} and {b}): give exactly one of {choices}"),
            );
        }
    }
    let extras: &[(&str, &str)] = if six {
        &[
            ("orientation", "region"),
            ("theta_max", "region"),
            ("sigma", "theta_max"),
        ]
    } else {
        &[("phi", "region"), ("sigma", "theta_max")]
    };
    for &(extra, with) in extras {
        if let Some(n) = get(e, extra) {
            if get(e, with).is_none() {
                return invalid(n, &p(extra), format!("{extra} goes with {with}"));
            }
        }
    }
    for k in ["phi", "orientation"] {
        let applies = if k == "phi" { !six } else { six };
        if let (Some(n), false) = (get(e, k), applies) {
            let msg = if six {
                "phi does not apply to a robot of six pose coordinates: give orientation \
                 (φ,θ,σ) or theta_max (and sigma) with the region"
            } else {
                "orientation (φ,θ,σ) is for robots of six pose coordinates"
            };
            return invalid(n, &p(k), msg.into());
        }
    }
    let text_of = |k: &str| -> R<Option<(&Node, String)>> {
        match get(e, k) {
            None => Ok(None),
            Some(n) => Ok(Some((n, string(n, &p(k), "a string")?.to_string()))),
        }
    };
    let target = match targets[0] {
        "region" if six => {
            let (rn, region) = text_of("region")?.expect("present");
            let orientation = text_of("orientation")?;
            let theta_max = text_of("theta_max")?;
            let sigma = text_of("sigma")?;
            let coords = SixCoordinates(family.name());
            if let Err(err) = crate::sets::PoseSet::from_texts_oriented(
                &coords,
                Some(&region),
                None,
                theta_max.as_ref().map(|x| x.1.as_str()),
                sigma.as_ref().map(|x| x.1.as_str()),
                orientation.as_ref().map(|x| x.1.as_str()),
            ) {
                // The entry the message is about.
                let m = err.to_string();
                let (n, k) = [
                    ("orientation", &orientation),
                    ("theta_max", &theta_max),
                    ("sigma", &sigma),
                ]
                .into_iter()
                .find_map(|(k, v)| v.as_ref().filter(|_| m.starts_with(k)).map(|v| (v.0, k)))
                .unwrap_or((rn, "region"));
                return invalid(n, &p(k), m);
            }
            Target::Spatial {
                region,
                orientation: orientation.map(|x| x.1),
                theta_max: theta_max.map(|x| x.1),
                sigma: sigma.map(|x| x.1),
            }
        }
        "region" | "theta_max" if (targets[0] == "region") == spherical => {
            let k = targets[0];
            let n = get(e, k).unwrap_or(t);
            let msg = if spherical {
                format!(
                    "a {} robot is spherical: give theta_max (and sigma), not a region",
                    family.name()
                )
            } else {
                format!(
                    "a {} robot is planar: give a region (and phi), not theta_max",
                    family.name()
                )
            };
            return invalid(n, &p(k), msg);
        }
        "region" => {
            let (rn, region) = text_of("region")?.expect("present");
            if let Err(err) = Region::parse(&region) {
                return invalid(rn, &p("region"), err.to_string());
            }
            let phi = match text_of("phi")? {
                None => None,
                Some((n, s)) => {
                    if let Err(err) = parse_range(&s, Kind::Angle, "phi") {
                        return invalid(n, &p("phi"), err.to_string());
                    }
                    Some(s)
                }
            };
            Target::Region { region, phi }
        }
        "theta_max" => {
            let (tn, theta_max) = text_of("theta_max")?.expect("present");
            let v = quantity(tn, &p("theta_max"), Kind::Angle)?;
            if !(v.iv.inf() > 0.0 && v.iv.sup() < std::f64::consts::PI) {
                return invalid(
                    tn,
                    &p("theta_max"),
                    format!("the largest tilt must be in (0°, 180°), found \"{theta_max}\""),
                );
            }
            let sigma = match text_of("sigma")? {
                None => None,
                Some((n, s)) => {
                    if let Err(err) = parse_range(&s, Kind::Angle, "sigma") {
                        return invalid(n, &p("sigma"), err.to_string());
                    }
                    Some(s)
                }
            };
            Target::Tilt { theta_max, sigma }
        }
        "poses" => {
            let n = get(e, "poses").expect("present");
            let what = format!(
                "an array of poses, each an array of {} quantities ({})",
                count_word(labels.len()),
                labels.join(", ")
            );
            let V::Array(items) = &n.v else {
                return expected(n, &p("poses"), what);
            };
            if items.is_empty() {
                return invalid(n, &p("poses"), "no poses: give at least one".into());
            }
            let mut poses = Vec::with_capacity(items.len());
            for (k, item) in items.iter().enumerate() {
                poses.push(pose_array(item, &item_path(&p("poses"), k), labels, kinds)?);
            }
            Target::Poses(poses)
        }
        "path" => {
            let (n, file) = text_of("path")?.expect("present");
            if file.trim().is_empty() {
                return invalid(n, &p("path"), "the file name is empty".into());
            }
            let resolved = match dir {
                Some(d) => d.join(file.trim()),
                None => PathBuf::from(file.trim()),
            };
            Target::Path { file, resolved }
        }
        _ => {
            let (n, text) = text_of("line")?.expect("present");
            let Some((a, b)) = text.split_once("..") else {
                return invalid(
                    n,
                    &p("line"),
                    format!(
                        "expected two poses POSE..POSE ({0}..{0}), found \"{text}\"",
                        labels.join(",")
                    ),
                );
            };
            let end = |s: &str, which: &str| {
                pose_text(s, labels, kinds)
                    .or_else(|m| invalid(n, &p("line"), format!("{which} pose: {m}")))
            };
            let from = end(a, "first")?;
            let to = end(b, "second")?;
            Target::Line { from, to }
        }
    };
    Ok(Requirement {
        name,
        measure,
        kind,
        max,
        max_text,
        max_unit,
        target,
        eps,
        gap,
        line: line_of(&t.span),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_of_max_texts() {
        assert_eq!(unit_of_text("20um"), Some(Unit::Um));
        assert_eq!(unit_of_text("0.01 deg"), Some(Unit::Deg));
        assert_eq!(unit_of_text("30arcsec"), Some(Unit::Arcsec));
        assert_eq!(unit_of_text("2e-5"), None);
    }

    #[test]
    fn path_files_parse_with_header_comments_and_units() {
        let text = "# pick and place\nx,y,phi\n0,0,0\n\n10mm, -5mm, 5deg\n";
        let v = parse_path(text, Family::Rpr3).unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[1][0], Real::decimal("0.01").unwrap());
        assert_eq!(v[1][1], Real::decimal("-0.005").unwrap());
        assert!((v[1][2].f - 5f64.to_radians()).abs() < 1e-16);
        let e = parse_path("0,0,0\n1,2\n", Family::Rpr3).unwrap_err();
        assert_eq!(
            e,
            "line 2: expected 3 comma-separated values (x,y,phi), got 2"
        );
        let e = parse_path("0,0,0\n", Family::Rpr3).unwrap_err();
        assert_eq!(e, "a path needs at least two poses (x,y,phi), found 1");
        // A header is only skipped as the first line.
        assert!(parse_path("0,0,0\nx,y,phi\n1,1,1deg", Family::Rpr3).is_err());
        let e = parse_path("0,0,0\n0,10mm,0", Family::Spherical3rrr).unwrap_err();
        assert!(e.starts_with("line 2: coordinate 2 (theta)"), "{e}");
    }
}
