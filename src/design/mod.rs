//! Design files: a user's robot as data (the README, "Your own robot: design files").
//!
//! A design file is TOML (or the same structure in JSON) with the top-level keys `family`,
//! optional `name`, optional `eps` (one quantity or a list of three: the default ε of the
//! joints), for `spherical-3rrr` optional `frame`, and exactly three `[[leg]]` tables in
//! joint order with the keys of the family:
//!
//! | family | leg keys |
//! |---|---|
//! | `3rpr` | `base`, `platform`, optional `stroke` (passive leg length) |
//! | `3rpr-prismatic` | `base`, `platform`, optional `stroke` (leg length) |
//! | `3prr` | `guide_origin`, `guide_direction`, `length`, `platform`, optional `mode` (default `"+"`), optional `stroke` |
//! | `3rrr` | `base`, `proximal`, `distal`, `platform`, optional `mode` (default `"+"`), optional `stroke` (angle) |
//! | `spherical-3rrr` | `base_axis`, `zero`, `proximal`, `distal`, `platform_axis`, optional `mode` (default `"+"`) |
//!
//! Values:
//! - quantities are strings with a unit suffix (`"350mm"`, `"90deg"`, `"2e-4"`: bare is SI)
//!   or plain numbers in SI units; both are exact decimals (a TOML number is read from the
//!   text it is written with, never rounded to a double first; JSON numbers go through
//!   serde_json's double, so write them as strings where exactness matters);
//! - planar points and vectors are arrays of two quantities, or (an accepted convenience)
//!   the polar form `{ radius = "0.35", angle = "210deg" }`; for `guide_direction` the polar
//!   form is `{ angle = "120deg" }` (a unit vector). A polar angle that is a whole number of
//!   degrees multiple of 30 gives exact `cos`/`sin` enclosures (`±1/2`, `±√3/2`, …), so the
//!   built-in robots are exact; other angles are enclosed by outward-rounded `sin`/`cos`;
//! - spherical axes are arrays of three dimensionless numbers: decimals, or expressions with
//!   `+ − * /`, parentheses and `sqrt(…)` (`"-1/sqrt(3)"`), enclosed exactly;
//! - `mode` is `"+"` or `"-"`, `stroke` is `[min, max]` with `min < max`.
//!
//! Errors ([`DesignError`]) name the file, line and column, the key path (`leg[2].platform`:
//! legs and components counted from 1), what was expected and what was found.

mod error;
mod expr;
mod node;
pub mod requirement;

use std::ops::Range;
use std::path::Path;

pub use error::{DesignError, DesignErrorKind};
use node::{Entry, Node, V};
pub use requirement::{Requirement, Target};

use crate::arith::interval::Interval;
use crate::arith::quantity::{parse_quantity, Kind, QuantityError};
use crate::arith::scalar::Real;
use crate::model::exact_unit_deg;
use crate::model::gough_stewart::GoughStewartParams;
use crate::model::prr3::{Prr3, Prr3Leg};
use crate::model::rpr3::Rpr3;
use crate::model::rpr3_prismatic::Rpr3Prismatic;
use crate::model::rrr3::{Rrr3, Rrr3Leg};
use crate::model::srrr3_params::{Srrr3Leg, Srrr3Params};

/// The families of design files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Planar 3-RPR, actuated base revolutes.
    Rpr3,
    /// Planar 3-RPR, actuated leg lengths.
    Rpr3Prismatic,
    /// Planar 3-PRR, actuated sliders.
    Prr3,
    /// Planar 3-RRR, actuated base revolutes.
    Rrr3,
    /// Spherical 3-RRR.
    Spherical3rrr,
    /// Gough–Stewart platform (6-UPS), actuated leg lengths.
    GoughStewart,
}

impl Family {
    /// Every family, in documentation order.
    pub const ALL: [Family; 6] = [
        Family::Rpr3,
        Family::Rpr3Prismatic,
        Family::Prr3,
        Family::Rrr3,
        Family::Spherical3rrr,
        Family::GoughStewart,
    ];

    /// The name used in design files.
    pub fn name(self) -> &'static str {
        match self {
            Family::Rpr3 => "3rpr",
            Family::Rpr3Prismatic => "3rpr-prismatic",
            Family::Prr3 => "3prr",
            Family::Rrr3 => "3rrr",
            Family::Spherical3rrr => "spherical-3rrr",
            Family::GoughStewart => "gough-stewart",
        }
    }

    /// The family of a name.
    pub fn from_name(name: &str) -> Option<Family> {
        Family::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The number of legs (and of actuated joints and pose coordinates): 3, or 6 for
    /// `gough-stewart`.
    pub fn legs(self) -> usize {
        match self {
            Family::GoughStewart => 6,
            _ => 3,
        }
    }

    /// The top-level keys of a file of this family.
    fn top_keys(self) -> &'static [&'static str] {
        match self {
            Family::Spherical3rrr => &["family", "name", "eps", "leg", "frame", "requirement"],
            Family::GoughStewart => &[
                "family",
                "name",
                "eps",
                "leg",
                "tool",
                "tool_axis",
                "requirement",
            ],
            _ => &["family", "name", "eps", "leg", "requirement"],
        }
    }

    /// Whether the actuated joints are revolute.
    pub fn joint_is_angle(self) -> bool {
        matches!(self, Family::Rpr3 | Family::Rrr3 | Family::Spherical3rrr)
    }

    /// The default ε of the family when a file gives none (the built-ins' reference values:
    /// 2e-4 rad for the planar revolute families, 10 µm for the prismatic ones, 0.01° for
    /// the spherical one and for `gough-stewart`).
    pub fn default_eps(self) -> Real {
        match self {
            Family::Rpr3 | Family::Rrr3 => Real::decimal("2e-4").expect("literal"),
            Family::Rpr3Prismatic | Family::Prr3 | Family::GoughStewart => {
                Real::decimal("1e-5").expect("literal")
            }
            Family::Spherical3rrr => Real::decimal("0.01").expect("literal").scaled(Real::deg()),
        }
    }

    fn leg_keys(self) -> &'static [&'static str] {
        match self {
            Family::Rpr3 | Family::Rpr3Prismatic | Family::GoughStewart => {
                &["base", "platform", "stroke"]
            }
            Family::Prr3 => &[
                "guide_origin",
                "guide_direction",
                "length",
                "platform",
                "mode",
                "stroke",
            ],
            Family::Rrr3 => &["base", "proximal", "distal", "platform", "mode", "stroke"],
            Family::Spherical3rrr => &[
                "base_axis",
                "zero",
                "proximal",
                "distal",
                "platform_axis",
                "mode",
            ],
        }
    }
}

/// The geometry of a design, as the input of its family's model.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // built once per design file
pub enum Geometry {
    /// `3rpr`.
    Rpr3(Rpr3),
    /// `3rpr-prismatic`.
    Rpr3Prismatic(Rpr3Prismatic),
    /// `3prr`.
    Prr3(Prr3),
    /// `3rrr`.
    Rrr3(Rrr3),
    /// `spherical-3rrr` (the model is [`crate::model`]'s spherical family).
    Spherical3rrr(Srrr3Params),
    /// `gough-stewart`.
    GoughStewart(GoughStewartParams),
}

/// A value as written in a validated file, for writing it back.
#[derive(Clone, Debug, PartialEq)]
enum Mv {
    Str(String),
    Num(String),
    Array(Vec<Mv>),
    Table(Vec<(String, Mv)>),
}

/// A parsed and validated design file.
#[derive(Clone, Debug)]
pub struct Design {
    /// The family.
    pub family: Family,
    /// The design's name (`name`), if given.
    pub name: Option<String>,
    /// The default ε of the joints (`eps`), if given (SI units; one per joint).
    pub eps: Option<Vec<Real>>,
    /// The geometry (its `eps` fields hold `eps` or the family default).
    pub geometry: Geometry,
    /// The accuracy requirements (`[[requirement]]` tables), in file order; empty when the
    /// file has none.
    pub requirements: Vec<Requirement>,
    /// The built-in robot a requirements-only file names (`robot = "3rpr"`).
    builtin: Option<String>,
    /// Top-level entries other than `leg` and `requirement`, as written (`family` first).
    top: Vec<(String, Mv)>,
    /// The legs' entries, as written.
    legs: Vec<Vec<(String, Mv)>>,
    /// The requirements' entries, as written.
    reqs: Vec<Vec<(String, Mv)>>,
}

impl PartialEq for Design {
    /// Same family, name, ε, geometry and requirements (exact values; the written form may
    /// differ).
    fn eq(&self, other: &Design) -> bool {
        self.family == other.family
            && self.name == other.name
            && self.eps == other.eps
            && self.geometry == other.geometry
            && self.requirements == other.requirements
    }
}

/// An error before the file and line are known.
struct Fail {
    span: Option<Range<usize>>,
    path: String,
    kind: DesignErrorKind,
}

type R<T> = Result<T, Box<Fail>>;

fn fail<T>(node_span: &Option<Range<usize>>, path: &str, kind: DesignErrorKind) -> R<T> {
    Err(Box::new(Fail {
        span: node_span.clone(),
        path: path.to_string(),
        kind,
    }))
}

fn found(n: &Node) -> String {
    match &n.v {
        V::Str(s) => format!("\"{s}\""),
        V::Num(s) => s.clone(),
        other => other.type_name().to_string(),
    }
}

fn expected<T>(n: &Node, path: &str, what: impl Into<String>) -> R<T> {
    fail(
        &n.span,
        path,
        DesignErrorKind::Expected {
            expected: what.into(),
            found: found(n),
        },
    )
}

/// The nearest of `names` to `s` by edit distance, if it is near (at most a third of the
/// length, at least 2 edits allowed).
fn nearest(s: &str, names: &[&str]) -> Option<String> {
    // Ties go to the longer common prefix (`3rr` → `3rrr`, not `3rpr`).
    let prefix = |n: &str| s.chars().zip(n.chars()).take_while(|(a, b)| a == b).count();
    names
        .iter()
        .map(|n| (strsim::levenshtein(s, n), *n))
        .filter(|(d, n)| *d <= (n.len() / 3).max(2))
        .min_by_key(|(d, n)| (*d, usize::MAX - prefix(n)))
        .map(|(_, n)| n.to_string())
}

/// The entries of a table node, after checking that every key is one of `allowed`.
fn table<'a>(n: &'a Node, path: &str, allowed: &[&str]) -> R<&'a [Entry]> {
    let V::Table(entries) = &n.v else {
        return expected(n, path, "a table");
    };
    for e in entries {
        if !allowed.contains(&e.key.as_str()) {
            return fail(
                &e.key_span.clone().or(n.span.clone()),
                &join(path, &e.key),
                DesignErrorKind::UnknownKey {
                    found: e.key.clone(),
                    expected: allowed.join(", "),
                    suggestion: nearest(&e.key, allowed),
                },
            );
        }
    }
    Ok(entries)
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn get<'a>(entries: &'a [Entry], key: &str) -> Option<&'a Node> {
    entries.iter().find(|e| e.key == key).map(|e| &e.node)
}

fn require<'a>(
    entries: &'a [Entry],
    table: &Node,
    path: &str,
    key: &str,
    what: &str,
) -> R<&'a Node> {
    get(entries, key).ok_or_else(|| {
        Box::new(Fail {
            span: table.span.clone(),
            path: path.to_string(),
            kind: DesignErrorKind::MissingKey {
                key: key.to_string(),
                expected: what.to_string(),
            },
        })
    })
}

/// A quantity of a kind.
fn quantity(n: &Node, path: &str, kind: Kind) -> R<Real> {
    let text = match &n.v {
        V::Str(s) | V::Num(s) => s,
        _ => return expected(n, path, kind.to_string()),
    };
    parse_quantity(text, kind).or_else(|e| {
        let kind_err = match e {
            QuantityError::WrongKind { found: f, .. } => DesignErrorKind::Expected {
                expected: kind.to_string(),
                found: format!("{} ({})", found(n), f.noun()),
            },
            QuantityError::UnknownUnit { unit, .. } => DesignErrorKind::Expected {
                expected: kind.to_string(),
                found: format!("{} (unknown unit \"{unit}\")", found(n)),
            },
            _ => DesignErrorKind::Expected {
                expected: kind.to_string(),
                found: found(n),
            },
        };
        fail(&n.span, path, kind_err)
    })
}

/// A quantity that must be `> 0`.
fn positive(n: &Node, path: &str, kind: Kind) -> R<Real> {
    let r = quantity(n, path, kind)?;
    if !(r.iv.inf() > 0.0) {
        return fail(
            &n.span,
            path,
            DesignErrorKind::NotPositive {
                expected: kind.to_string(),
                found: found(n),
            },
        );
    }
    Ok(r)
}

/// The items of an array of exactly `len` values.
fn array<'a>(n: &'a Node, path: &str, len: usize, what: &str) -> R<&'a [Node]> {
    match &n.v {
        V::Array(items) if items.len() == len => Ok(items),
        V::Array(items) => fail(
            &n.span,
            path,
            DesignErrorKind::Expected {
                expected: what.to_string(),
                found: format!("an array of {} values", items.len()),
            },
        ),
        _ => expected(n, path, what),
    }
}

fn item_path(path: &str, k: usize) -> String {
    format!("{path}[{}]", k + 1)
}

/// `(cos a, sin a)` of a polar angle: exact for whole multiples of 30°, else enclosed.
fn unit_of(n: &Node, path: &str) -> R<([Real; 2], bool)> {
    let a = quantity(n, path, Kind::Angle)?;
    if let V::Str(s) | V::Num(s) = &n.v {
        let t = s.trim();
        if let Some(num) = t.strip_suffix("deg").or_else(|| t.strip_suffix('°')) {
            if let Ok(k) = num.trim().parse::<i64>() {
                if let Some(u) = exact_unit_deg(k) {
                    return Ok((u, true));
                }
            }
        }
    }
    let (s, c) = a.iv.sin_cos();
    let (sf, cf) = a.f.sin_cos();
    Ok(([Real { iv: c, f: cf }, Real { iv: s, f: sf }], false))
}

/// A planar point: two lengths, or `{ radius, angle }`.
fn point(n: &Node, path: &str) -> R<[Real; 2]> {
    const WHAT: &str =
        "a point: an array of two lengths, or { radius = <length>, angle = <angle> }";
    if let V::Table(_) = &n.v {
        let e = table(n, path, &["radius", "angle"])?;
        let r = quantity(
            require(e, n, path, "radius", "a length")?,
            &join(path, "radius"),
            Kind::Length,
        )?;
        let (u, _) = unit_of(
            require(e, n, path, "angle", "an angle")?,
            &join(path, "angle"),
        )?;
        return Ok([r.scaled(u[0]), r.scaled(u[1])]);
    }
    let items = array(n, path, 2, WHAT)?;
    Ok([
        quantity(&items[0], &item_path(path, 0), Kind::Length)?,
        quantity(&items[1], &item_path(path, 1), Kind::Length)?,
    ])
}

/// A planar direction: two numbers of any common unit (lengths), or `{ angle }` (unit).
fn direction(n: &Node, path: &str) -> R<([Real; 2], bool)> {
    const WHAT: &str = "a direction: an array of two lengths, or { angle = <angle> }";
    if let V::Table(_) = &n.v {
        let e = table(n, path, &["angle"])?;
        return unit_of(
            require(e, n, path, "angle", "an angle")?,
            &join(path, "angle"),
        );
    }
    let items = array(n, path, 2, WHAT)?;
    let v = [
        quantity(&items[0], &item_path(path, 0), Kind::Length)?,
        quantity(&items[1], &item_path(path, 1), Kind::Length)?,
    ];
    if v.iter().all(|c| c.iv.contains(0.0)) {
        return fail(
            &n.span,
            path,
            DesignErrorKind::Degenerate("the guide direction has length 0".into()),
        );
    }
    Ok((v, false))
}

/// A dimensionless number (decimal or expression).
fn number(n: &Node, path: &str) -> R<Real> {
    const WHAT: &str = "a number (a decimal, or an expression such as \"-1/sqrt(3)\")";
    match &n.v {
        V::Str(s) | V::Num(s) => match expr::eval(s) {
            Some(r) => Ok(r),
            None => expected(n, path, WHAT),
        },
        _ => expected(n, path, WHAT),
    }
}

/// A 3-vector of dimensionless numbers, not zero.
fn vec3(n: &Node, path: &str) -> R<[Real; 3]> {
    let items = array(n, path, 3, "an array of three numbers")?;
    let v = [
        number(&items[0], &item_path(path, 0))?,
        number(&items[1], &item_path(path, 1))?,
        number(&items[2], &item_path(path, 2))?,
    ];
    if v.iter().all(|c| c.iv.contains(0.0)) {
        return fail(
            &n.span,
            path,
            DesignErrorKind::Degenerate("the vector has length 0".into()),
        );
    }
    Ok(v)
}

fn mode(n: Option<&Node>, path: &str) -> R<i8> {
    let Some(n) = n else { return Ok(1) };
    match &n.v {
        V::Str(s) if s == "+" => Ok(1),
        V::Str(s) if s == "-" => Ok(-1),
        _ => expected(n, path, "\"+\" or \"-\""),
    }
}

fn stroke(n: Option<&Node>, path: &str, kind: Kind) -> R<Option<[Real; 2]>> {
    let Some(n) = n else { return Ok(None) };
    let what = format!("[min, max]: an array of two quantities, {kind}");
    let items = array(n, path, 2, &what)?;
    let lo = quantity(&items[0], &item_path(path, 0), kind)?;
    let hi = quantity(&items[1], &item_path(path, 1), kind)?;
    if !(lo.iv.sup() < hi.iv.inf()) {
        return fail(
            &n.span,
            path,
            DesignErrorKind::Expected {
                expected: "[min, max] with min < max".into(),
                found: format!("[{}, {}]", found(&items[0]), found(&items[1])),
            },
        );
    }
    Ok(Some([lo, hi]))
}

/// Whether two points certainly differ (some coordinate's difference excludes 0).
fn differ<const K: usize>(a: &[Real; K], b: &[Real; K]) -> bool {
    (0..K).any(|k| !(a[k].iv - b[k].iv).contains(0.0))
}

/// Pairwise distinct points, or a degenerate-geometry error naming them.
fn distinct(points: &[[Real; 2]; 3], what: &str, letter: &str, legs: &[&Node]) -> R<()> {
    for i in 0..3 {
        for j in i + 1..3 {
            if !differ(&points[i], &points[j]) {
                return fail(
                    &legs[j].span,
                    &format!("leg[{}]", j + 1),
                    DesignErrorKind::Degenerate(format!(
                        "{what} {letter}{} and {letter}{} coincide",
                        i + 1,
                        j + 1
                    )),
                );
            }
        }
    }
    Ok(())
}

fn mirror(n: &Node) -> Mv {
    match &n.v {
        V::Str(s) => Mv::Str(s.clone()),
        V::Num(s) => Mv::Num(s.clone()),
        V::Array(a) => Mv::Array(a.iter().map(mirror).collect()),
        V::Table(t) => Mv::Table(t.iter().map(|e| (e.key.clone(), mirror(&e.node))).collect()),
        // Validation accepts no other value where a mirror is taken.
        V::Bool(b) => Mv::Str(b.to_string()),
        V::Other(t) => Mv::Str(t.to_string()),
    }
}

/// The top-level keys accepted before the family is known (the family's own list is checked
/// next); a `gough-stewart` file is checked against its own list from the start.
const TOP_KEYS: &[&str] = &["family", "name", "eps", "leg", "frame", "requirement"];
/// A requirements-only file: a built-in robot and its requirements.
const BUILTIN_TOP_KEYS: &[&str] = &["robot", "requirement"];

/// Where a file was read from: its directory (requirement paths are relative to it) and
/// its text (for the line of each requirement).
struct Source<'a> {
    dir: Option<&'a Path>,
    text: Option<&'a str>,
}

fn build(root: &Node, src: &Source<'_>) -> R<Design> {
    let V::Table(entries) = &root.v else {
        return expected(root, "", "a table");
    };
    let line_of = |span: &Option<Range<usize>>| {
        src.text
            .zip(span.as_ref())
            .map(|(t, s)| node::line_col(t, s.start).0)
    };
    if let Some(robot_n) = get(entries, "robot") {
        // `robot = "3rpr"` and requirements: the built-in's design, with the file's
        // requirements.
        let top = table(root, "", BUILTIN_TOP_KEYS)?;
        let names: Vec<&str> = BUILTIN.iter().map(|b| b.0).collect();
        let V::Str(name) = &robot_n.v else {
            return expected(robot_n, "robot", "a built-in robot name (a string)");
        };
        let Some(text) = builtin(name.trim()) else {
            return fail(
                &robot_n.span,
                "robot",
                DesignErrorKind::UnknownName {
                    what: "robot",
                    found: name.clone(),
                    expected: names.join(", "),
                    suggestion: nearest(name.trim(), &names),
                },
            );
        };
        let inner = node::from_toml(text).expect("built-in designs are valid TOML");
        let mut d = build(
            &inner,
            &Source {
                dir: None,
                text: None,
            },
        )
        .unwrap_or_else(|_| panic!("built-in design {name} is valid"));
        let (reqs, mirrors) =
            requirement::parse_all(get(top, "requirement"), d.family, src.dir, &line_of)?;
        d.requirements = reqs;
        d.reqs = mirrors;
        d.builtin = Some(name.trim().to_string());
        return Ok(d);
    }
    let named = entries
        .iter()
        .find(|e| e.key == "family")
        .and_then(|e| match &e.node.v {
            V::Str(f) => Family::from_name(f),
            _ => None,
        });
    let first = match named {
        Some(Family::GoughStewart) => Family::GoughStewart.top_keys(),
        _ => TOP_KEYS,
    };
    let top = table(root, "", first)?;
    let fam_node = require(top, root, "", "family", "the robot's family")?;
    let names: Vec<&str> = Family::ALL.iter().map(|f| f.name()).collect();
    let family = match &fam_node.v {
        V::Str(s) => Family::from_name(s).map_or_else(
            || {
                fail(
                    &fam_node.span,
                    "family",
                    DesignErrorKind::UnknownFamily {
                        found: s.clone(),
                        expected: names.join(", "),
                        suggestion: nearest(s, &names),
                    },
                )
            },
            Ok,
        )?,
        _ => return expected(fam_node, "family", "a family name (a string)"),
    };
    table(root, "", family.top_keys())?;
    let n = family.legs();
    let name = match get(top, "name") {
        None => None,
        Some(Node { v: V::Str(s), .. }) => Some(s.clone()),
        Some(n) => return expected(n, "name", "a string"),
    };
    let jkind = Kind::of(family.joint_is_angle());
    let leg_tables = format!("{} [[leg]] tables", if n == 6 { "six" } else { "three" });
    let eps = match get(top, "eps") {
        None => None,
        Some(node @ Node { v: V::Array(_), .. }) => {
            let what = format!(
                "one quantity, or an array of {}",
                if n == 6 { "six" } else { "three" }
            );
            let items = array(node, "eps", n, &what)?;
            let mut v = Vec::with_capacity(n);
            for (k, it) in items.iter().enumerate() {
                v.push(positive(it, &format!("eps[{}]", k + 1), jkind)?);
            }
            Some(v)
        }
        Some(node) => Some(vec![positive(node, "eps", jkind)?; n]),
    };
    let eps_all = eps.clone().unwrap_or(vec![family.default_eps(); n]);
    let eps3 = [eps_all[0], eps_all[1], eps_all[2]];
    let legs_node = require(top, root, "", "leg", &leg_tables)?;
    let V::Array(legs) = &legs_node.v else {
        return expected(legs_node, "leg", leg_tables);
    };
    if legs.len() != n {
        return fail(
            &legs_node.span,
            "leg",
            DesignErrorKind::LegCount {
                expected: n,
                found: legs.len(),
            },
        );
    }
    let keys = family.leg_keys();
    let mut entries = Vec::with_capacity(n);
    for (i, l) in legs.iter().enumerate() {
        entries.push(table(l, &format!("leg[{}]", i + 1), keys)?);
    }
    let legs_ref: Vec<&Node> = legs.iter().collect();
    let p = |i: usize, key: &str| format!("leg[{}].{key}", i + 1);
    let req = |i: usize, key: &str, what: &str| {
        require(entries[i], &legs[i], &format!("leg[{}]", i + 1), key, what)
    };
    // The per-leg values of the planar families: a required point, a required positive
    // length, the optional mode and stroke of leg `i`.
    let leg_point = |i: usize, key: &str, what: &str| point(req(i, key, what)?, &p(i, key));
    let leg_length =
        |i: usize, key: &str, what: &str| positive(req(i, key, what)?, &p(i, key), Kind::Length);
    let leg_mode = |i: usize| mode(get(entries[i], "mode"), &p(i, "mode"));
    let leg_stroke = |i: usize, kind| stroke(get(entries[i], "stroke"), &p(i, "stroke"), kind);
    let geometry = match family {
        Family::Rpr3 | Family::Rpr3Prismatic => {
            let mut base = [[Real::from_f64(0.0); 2]; 3];
            let mut platform = base;
            let mut strokes = [None; 3];
            for i in 0..3 {
                base[i] = leg_point(i, "base", "the base point A_i")?;
                platform[i] = leg_point(i, "platform", "the platform point b_i")?;
                strokes[i] = leg_stroke(i, Kind::Length)?;
            }
            distinct(&base, "base points", "A", &legs_ref)?;
            distinct(&platform, "platform points", "b", &legs_ref)?;
            if family == Family::Rpr3 {
                Geometry::Rpr3(Rpr3 {
                    base,
                    platform,
                    stroke: strokes,
                    eps: eps3,
                })
            } else {
                Geometry::Rpr3Prismatic(Rpr3Prismatic {
                    base,
                    platform,
                    stroke: strokes,
                    eps: eps3,
                })
            }
        }
        Family::Prr3 => {
            let mut out = Vec::with_capacity(3);
            for i in 0..3 {
                let (dir, unit) = direction(
                    req(i, "guide_direction", "the guide direction t_i")?,
                    &p(i, "guide_direction"),
                )?;
                out.push(Prr3Leg {
                    guide_origin: leg_point(i, "guide_origin", "the guide origin G_i")?,
                    guide_direction: dir,
                    direction_is_unit: unit,
                    length: leg_length(i, "length", "the link length L_i")?,
                    platform: leg_point(i, "platform", "the platform joint c_i")?,
                    mode: leg_mode(i)?,
                    stroke: leg_stroke(i, Kind::Length)?,
                });
            }
            let platform = [0, 1, 2].map(|i| out[i].platform);
            distinct(&platform, "platform joints", "c", &legs_ref)?;
            let legs: [Prr3Leg; 3] = out.try_into().expect("three legs");
            Geometry::Prr3(Prr3 { legs, eps: eps3 })
        }
        Family::Rrr3 => {
            let mut out = Vec::with_capacity(3);
            for i in 0..3 {
                out.push(Rrr3Leg {
                    base: leg_point(i, "base", "the base joint A_i")?,
                    proximal: leg_length(i, "proximal", "the proximal link length l1_i")?,
                    distal: leg_length(i, "distal", "the distal link length l2_i")?,
                    platform: leg_point(i, "platform", "the platform joint b_i")?,
                    mode: leg_mode(i)?,
                    stroke: leg_stroke(i, Kind::Angle)?,
                });
            }
            let base = [0, 1, 2].map(|i| out[i].base);
            distinct(&base, "base joints", "A", &legs_ref)?;
            let platform = [0, 1, 2].map(|i| out[i].platform);
            distinct(&platform, "platform joints", "b", &legs_ref)?;
            let legs: [Rrr3Leg; 3] = out.try_into().expect("three legs");
            Geometry::Rrr3(Rrr3 { legs, eps: eps3 })
        }
        Family::Spherical3rrr => Geometry::Spherical3rrr(spherical(top, &entries, legs)?),
        Family::GoughStewart => {
            Geometry::GoughStewart(gough_stewart(top, root, &entries, legs, &eps_all)?)
        }
    };
    let (requirements, reqs) =
        requirement::parse_all(get(top, "requirement"), family, src.dir, &line_of)?;
    let mut top_m: Vec<(String, Mv)> = vec![("family".into(), mirror(fam_node))];
    top_m.extend(
        top.iter()
            .filter(|e| !matches!(e.key.as_str(), "family" | "leg" | "requirement"))
            .map(|e| (e.key.clone(), mirror(&e.node))),
    );
    let legs_m = entries
        .iter()
        .map(|es| {
            es.iter()
                .map(|e| (e.key.clone(), mirror(&e.node)))
                .collect()
        })
        .collect();
    Ok(Design {
        family,
        name,
        eps,
        geometry,
        requirements,
        builtin: None,
        top: top_m,
        legs: legs_m,
        reqs,
    })
}

fn cross(a: &[Real; 3], b: &[Real; 3]) -> [Interval; 3] {
    [
        a[1].iv * b[2].iv - a[2].iv * b[1].iv,
        a[2].iv * b[0].iv - a[0].iv * b[2].iv,
        a[0].iv * b[1].iv - a[1].iv * b[0].iv,
    ]
}

fn dot(a: &[Real; 3], b: &[Real; 3]) -> Interval {
    a[0].iv * b[0].iv + a[1].iv * b[1].iv + a[2].iv * b[2].iv
}

fn spherical(top: &[Entry], entries: &[&[Entry]], legs: &[Node]) -> R<Srrr3Params> {
    let one = Real::from_f64(1.0);
    let zero = Real::from_f64(0.0);
    let frame = match get(top, "frame") {
        None => [[one, zero, zero], [zero, one, zero], [zero, zero, one]],
        Some(n) => {
            let items = array(n, "frame", 3, "three axes [x_S, y_S, z_S]")?;
            let f = [
                vec3(&items[0], "frame[1]")?,
                vec3(&items[1], "frame[2]")?,
                vec3(&items[2], "frame[3]")?,
            ];
            for (a, b) in [(0, 1), (0, 2), (1, 2)] {
                if !dot(&f[a], &f[b]).contains(0.0) {
                    return fail(
                        &n.span,
                        "frame",
                        DesignErrorKind::Degenerate(format!(
                            "the frame axes {} and {} are not orthogonal",
                            a + 1,
                            b + 1
                        )),
                    );
                }
            }
            let c = cross(&f[0], &f[1]);
            let det = c[0] * f[2][0].iv + c[1] * f[2][1].iv + c[2] * f[2][2].iv;
            if !(det.inf() > 0.0) {
                return fail(
                    &n.span,
                    "frame",
                    DesignErrorKind::Degenerate("the frame is not right-handed".into()),
                );
            }
            f
        }
    };
    let mut out = Vec::with_capacity(3);
    for i in 0..3 {
        let path = format!("leg[{}]", i + 1);
        let p = |k: &str| format!("{path}.{k}");
        let e = entries[i];
        let req = |k: &str, what: &str| require(e, &legs[i], &path, k, what);
        let base_axis = vec3(req("base_axis", "the base axis u_i")?, &p("base_axis"))?;
        let zero_n = req("zero", "the zero direction x_i")?;
        let zero_dir = vec3(zero_n, &p("zero"))?;
        if cross(&base_axis, &zero_dir).iter().all(|c| c.contains(0.0)) {
            return fail(
                &zero_n.span,
                &p("zero"),
                DesignErrorKind::Degenerate(
                    "the zero direction is parallel to the base axis".into(),
                ),
            );
        }
        out.push(Srrr3Leg {
            base_axis,
            zero: zero_dir,
            proximal: positive(
                req("proximal", "the proximal link angle")?,
                &p("proximal"),
                Kind::Angle,
            )?,
            distal: positive(
                req("distal", "the distal link angle")?,
                &p("distal"),
                Kind::Angle,
            )?,
            platform_axis: vec3(
                req("platform_axis", "the platform axis v_i")?,
                &p("platform_axis"),
            )?,
            mode: mode(get(e, "mode"), &p("mode"))?,
        });
    }
    Ok(Srrr3Params {
        frame,
        legs: out.try_into().expect("three legs"),
    })
}

/// A spatial point: three lengths, or `{ radius, angle, z }` (`z` optional, default 0).
fn point3(n: &Node, path: &str) -> R<[Real; 3]> {
    const WHAT: &str = "a point: an array of three lengths, or { radius = <length>, angle = \
                        <angle>, z = <length> }";
    if let V::Table(_) = &n.v {
        let e = table(n, path, &["radius", "angle", "z"])?;
        let r = quantity(
            require(e, n, path, "radius", "a length")?,
            &join(path, "radius"),
            Kind::Length,
        )?;
        let (u, _) = unit_of(
            require(e, n, path, "angle", "an angle")?,
            &join(path, "angle"),
        )?;
        let z = match get(e, "z") {
            Some(z) => quantity(z, &join(path, "z"), Kind::Length)?,
            None => Real::from_f64(0.0),
        };
        return Ok([r.scaled(u[0]), r.scaled(u[1]), z]);
    }
    let items = array(n, path, 3, WHAT)?;
    Ok([
        quantity(&items[0], &item_path(path, 0), Kind::Length)?,
        quantity(&items[1], &item_path(path, 1), Kind::Length)?,
        quantity(&items[2], &item_path(path, 2), Kind::Length)?,
    ])
}

/// The `gough-stewart` geometry: six legs with `base`, `platform`, optional `stroke`; top-level
/// optional `tool` (a point, default the origin) and `tool_axis` (three numbers, default z).
fn gough_stewart(
    top: &[Entry],
    root: &Node,
    entries: &[&[Entry]],
    legs: &[Node],
    eps: &[Real],
) -> R<GoughStewartParams> {
    let zero = Real::from_f64(0.0);
    let mut base = [[zero; 3]; 6];
    let mut platform = base;
    let mut strokes = [None; 6];
    for i in 0..6 {
        let path = format!("leg[{}]", i + 1);
        let p = |k: &str| format!("{path}.{k}");
        let e = entries[i];
        let req = |k: &str, what: &str| require(e, &legs[i], &path, k, what);
        base[i] = point3(req("base", "the base joint A_i")?, &p("base"))?;
        platform[i] = point3(req("platform", "the platform joint b_i")?, &p("platform"))?;
        strokes[i] = stroke(get(e, "stroke"), &p("stroke"), Kind::Length)?;
        if let Some([lo, _]) = strokes[i] {
            if !(lo.iv.inf() >= 0.0) {
                return fail(
                    &get(e, "stroke").and_then(|n| n.span.clone()),
                    &p("stroke"),
                    DesignErrorKind::Degenerate("a leg length stroke must be >= 0".into()),
                );
            }
        }
    }
    for (pts, what, letter) in [
        (&base, "base joints", "A"),
        (&platform, "platform joints", "b"),
    ] {
        for i in 0..6 {
            for j in i + 1..6 {
                if !differ(&pts[i], &pts[j]) {
                    return fail(
                        &legs[j].span,
                        &format!("leg[{}]", j + 1),
                        DesignErrorKind::Degenerate(format!(
                            "{what} {letter}{} and {letter}{} coincide",
                            i + 1,
                            j + 1
                        )),
                    );
                }
            }
        }
    }
    let tool = match get(top, "tool") {
        Some(n) => point3(n, "tool")?,
        None => [zero; 3],
    };
    let tool_axis = match get(top, "tool_axis") {
        Some(n) => vec3(n, "tool_axis")?,
        None => [zero, zero, Real::from_f64(1.0)],
    };
    let _ = root;
    Ok(GoughStewartParams {
        base,
        platform,
        stroke: strokes,
        tool,
        tool_axis,
        eps: std::array::from_fn(|i| eps[i]),
    })
}

fn write_value(v: &Mv, out: &mut String) {
    match v {
        Mv::Str(s) => out.push_str(&toml::Value::String(s.clone()).to_string()),
        Mv::Num(s) => out.push_str(s),
        Mv::Array(items) => {
            out.push('[');
            for (k, x) in items.iter().enumerate() {
                if k > 0 {
                    out.push_str(", ");
                }
                write_value(x, out);
            }
            out.push(']');
        }
        Mv::Table(entries) => {
            out.push_str("{ ");
            for (k, (key, x)) in entries.iter().enumerate() {
                if k > 0 {
                    out.push_str(", ");
                }
                out.push_str(key);
                out.push_str(" = ");
                write_value(x, out);
            }
            out.push_str(" }");
        }
    }
}

impl Design {
    /// Parses and validates a TOML design file.
    ///
    /// ```
    /// use robacc_verify::arith::quantity::{parse_list, Kind};
    /// use robacc_verify::{Design, Request, Robot, Status};
    ///
    /// let text = include_str!("../../examples/designs/3rrr.toml");
    /// let robot = Robot::from_design(Design::from_toml_str(text).unwrap()).unwrap();
    /// let pose = parse_list("20mm,-10mm,5deg", &[Kind::Length, Kind::Length, Kind::Angle]).unwrap();
    /// let req = Request::new([pose[0], pose[1], pose[2]], robot.default_eps_n().unwrap());
    /// let report = robot.certify(&req).unwrap();
    /// assert!(report.measures.iter().all(|m| m.status == Status::Certified));
    ///
    /// // A broken file: one message with the line, the column and the key.
    /// let bad = text.replacen("distal = \"0.25\"", "distal = \"10deg\"", 1);
    /// let err = Design::from_toml_str(&bad).unwrap_err().to_string();
    /// assert!(err.starts_with("line 11, column 10: leg[1].distal: expected a length"), "{err}");
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Design, DesignError> {
        Design::parse_toml(text, None)
    }

    /// Parses and validates a JSON design file (the same structure as the TOML form: an
    /// object with `family`, …, and `leg` an array of three objects).
    pub fn from_json_str(text: &str) -> Result<Design, DesignError> {
        Design::parse_json(text, None)
    }

    /// Reads a design file, TOML or JSON by its extension; errors name the file.
    pub fn load(path: impl AsRef<Path>) -> Result<Design, DesignError> {
        let path = path.as_ref();
        let file = Some(path.display().to_string());
        let err = |kind| DesignError {
            file: file.clone(),
            position: None,
            path: String::new(),
            kind: Box::new(kind),
        };
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if !matches!(ext.as_deref(), Some("toml" | "json")) {
            return Err(err(DesignErrorKind::Extension));
        }
        let text =
            std::fs::read_to_string(path).map_err(|e| err(DesignErrorKind::Io(e.to_string())))?;
        let dir = path.parent();
        if ext.as_deref() == Some("json") {
            Design::parse_json_in(&text, file, dir)
        } else {
            Design::parse_toml_in(&text, file, dir)
        }
    }

    fn parse_toml(text: &str, file: Option<String>) -> Result<Design, DesignError> {
        Design::parse_toml_in(text, file, None)
    }

    fn parse_json(text: &str, file: Option<String>) -> Result<Design, DesignError> {
        Design::parse_json_in(text, file, None)
    }

    fn parse_toml_in(
        text: &str,
        file: Option<String>,
        dir: Option<&Path>,
    ) -> Result<Design, DesignError> {
        let root = node::from_toml(text).map_err(|(message, span)| DesignError {
            file: file.clone(),
            position: span.map(|s| node::line_col(text, s.start)),
            path: String::new(),
            kind: Box::new(DesignErrorKind::Syntax {
                format: "TOML",
                message: message.trim().to_string(),
            }),
        })?;
        let src = Source {
            dir,
            text: Some(text),
        };
        build(&root, &src).map_err(|f| DesignError {
            file,
            position: f.span.map(|s| node::line_col(text, s.start)),
            path: f.path,
            kind: Box::new(f.kind),
        })
    }

    fn parse_json_in(
        text: &str,
        file: Option<String>,
        dir: Option<&Path>,
    ) -> Result<Design, DesignError> {
        let root = node::from_json(text).map_err(|(message, line, col)| DesignError {
            file: file.clone(),
            position: (line > 0).then_some((line, col)),
            path: String::new(),
            kind: Box::new(DesignErrorKind::Syntax {
                format: "JSON",
                message,
            }),
        })?;
        build(&root, &Source { dir, text: None }).map_err(|f| DesignError {
            file,
            position: None,
            path: f.path,
            kind: Box::new(f.kind),
        })
    }

    /// The design as a TOML design file (values as they were written, requirements last),
    /// which parses back to the same design. A requirements-only file (`robot = "3rpr"`) is
    /// written out in full: the built-in's design file and the requirements.
    pub fn to_toml_string(&self) -> String {
        let mut out = String::new();
        for (k, v) in &self.top {
            out.push_str(k);
            out.push_str(" = ");
            write_value(v, &mut out);
            out.push('\n');
        }
        for leg in &self.legs {
            out.push_str("\n[[leg]]\n");
            for (k, v) in leg {
                out.push_str(k);
                out.push_str(" = ");
                write_value(v, &mut out);
                out.push('\n');
            }
        }
        for req in &self.reqs {
            out.push_str("\n[[requirement]]\n");
            for (k, v) in req {
                out.push_str(k);
                out.push_str(" = ");
                write_value(v, &mut out);
                out.push('\n');
            }
        }
        out
    }

    /// The built-in robot a requirements-only file names (`robot = "3rpr"`), if it is one.
    pub fn builtin(&self) -> Option<&str> {
        self.builtin.as_deref()
    }

    /// The working mode of each leg (the IK root `s_i = ±1`), for the families that have one
    /// per leg (`3prr`, `3rrr`, `spherical-3rrr`).
    pub fn modes(&self) -> Option<[i8; 3]> {
        match &self.geometry {
            Geometry::Prr3(m) => Some(m.legs.each_ref().map(|l| l.mode)),
            Geometry::Rrr3(m) => Some(m.legs.each_ref().map(|l| l.mode)),
            Geometry::Spherical3rrr(p) => Some(p.legs.each_ref().map(|l| l.mode)),
            Geometry::Rpr3(_) | Geometry::Rpr3Prismatic(_) | Geometry::GoughStewart(_) => None,
        }
    }

    /// The same design with the working mode of each leg replaced (`±1`), validated again
    /// (the written form gets `mode = "+"` or `"-"` in every leg).
    pub fn with_modes(&self, modes: [i8; 3]) -> Result<Design, DesignError> {
        let mut d = self.clone();
        for (leg, s) in d.legs.iter_mut().zip(modes) {
            let v = Mv::Str(if s > 0 { "+" } else { "-" }.to_string());
            match leg.iter_mut().find(|(k, _)| k == "mode") {
                Some(entry) => entry.1 = v,
                None => leg.push(("mode".to_string(), v)),
            }
        }
        let mut out = Design::from_toml_str(&d.to_toml_string())?;
        // Paths of requirements stay relative to the file the design was read from.
        out.requirements.clone_from(&self.requirements);
        Ok(out)
    }

    /// The default ε of the joints: `eps` of the file, or the family's default.
    pub fn default_eps(&self) -> Vec<Real> {
        self.eps
            .clone()
            .unwrap_or_else(|| vec![self.family.default_eps(); self.family.legs()])
    }
}

/// The built-in robots as embedded design files: `(name, one-line description, file)`.
pub const BUILTIN: &[(&str, &str, &str)] = &[
    (
        "3rpr",
        "3-RPR planar robot, actuated base revolutes (planar accuracy paper)",
        include_str!("builtin/3rpr.toml"),
    ),
    (
        "3prr",
        "3-PRR planar robot, actuated sliders (planar accuracy paper)",
        include_str!("builtin/3prr.toml"),
    ),
    (
        "agile-eye",
        "Agile Eye spherical wrist, a spherical 3-RRR (rotational-error paper)",
        include_str!("builtin/agile-eye.toml"),
    ),
    (
        "hexapod",
        "Gough-Stewart hexapod, 6-UPS with actuated leg lengths",
        include_str!("builtin/hexapod.toml"),
    ),
];

/// The embedded design file of a built-in robot.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|b| b.0 == name).map(|b| b.2)
}

#[cfg(test)]
mod tests;
