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
mod families;
mod fields;
mod node;
pub mod requirement;
pub mod tolerance;
mod written;

use std::path::Path;

pub use error::{DesignError, DesignErrorKind};
pub(crate) use fields::nearest;
pub use requirement::{Requirement, Target};
pub use tolerance::Tolerances;

use families::*;
use fields::*;
use written::*;

use crate::arith::scalar::Real;
use crate::model::exact_unit_deg;
use crate::model::gough_stewart::GoughStewartParams;
use crate::model::prr3::Prr3;
use crate::model::rpr3::Rpr3;
use crate::model::rpr3_prismatic::Rpr3Prismatic;
use crate::model::rrr3::Rrr3;
use crate::model::srrr3_params::Srrr3Params;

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
            Family::Spherical3rrr => &[
                "family",
                "name",
                "eps",
                "leg",
                "frame",
                "requirement",
                "tolerance",
                "clearance",
            ],
            Family::GoughStewart => &[
                "family",
                "name",
                "eps",
                "leg",
                "tool",
                "tool_axis",
                "requirement",
                "tolerance",
                "clearance",
            ],
            _ => &[
                "family",
                "name",
                "eps",
                "leg",
                "requirement",
                "tolerance",
                "clearance",
            ],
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
    /// The geometric tolerances and joint clearances (`[[tolerance]]`, `[[clearance]]`
    /// tables), when the file has any.
    pub tolerances: Option<Tolerances>,
    /// The built-in robot a requirements-only file names (`robot = "3rpr"`).
    builtin: Option<String>,
    /// Top-level entries other than `leg` and `requirement`, as written (`family` first).
    top: Vec<(String, Mv)>,
    /// The legs' entries, as written.
    legs: Vec<Vec<(String, Mv)>>,
    /// The requirements' entries, as written.
    reqs: Vec<Vec<(String, Mv)>>,
    /// The tolerances' and clearances' entries, as written.
    tols: Vec<Vec<(String, Mv)>>,
    clears: Vec<Vec<(String, Mv)>>,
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
            && self.tolerances == other.tolerances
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
    ///
    /// ```
    /// use robacc_verify::{Design, DesignError, Family};
    ///
    /// let design = Design::load(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/designs/3rrr.toml"))?;
    /// assert_eq!(design.family, Family::Rrr3);
    /// assert_eq!(design.name.as_deref(), Some("symmetric 3-RRR"));
    /// // ε as written, `eps = "2e-4"`, for each of the three joints: an enclosure of 2e-4 rad.
    /// let eps = design.default_eps();
    /// assert_eq!(eps.len(), 3);
    /// assert!(eps.iter().all(|e| e.iv.inf() <= 2e-4 && 2e-4 <= e.iv.sup()));
    /// assert!(design.requirements.is_empty());
    ///
    /// // What is wrong, where, and the nearest valid name.
    /// let err = Design::load("no-such-robot.toml").unwrap_err();
    /// assert!(err.to_string().starts_with("no-such-robot.toml: "), "{err}");
    /// let err = Design::from_toml_str("family = \"3rr\"").unwrap_err();
    /// assert!(err.to_string().contains("unknown family \"3rr\""), "{err}");
    /// assert!(err.to_string().ends_with("(did you mean \"3rrr\"?)"), "{err}");
    /// # Ok::<(), DesignError>(())
    /// ```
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
        for (name, tables) in [
            ("tolerance", &self.tols),
            ("clearance", &self.clears),
            ("requirement", &self.reqs),
        ] {
            for t in tables {
                out.push_str(&format!("\n[[{name}]]\n"));
                for (k, v) in t {
                    out.push_str(k);
                    out.push_str(" = ");
                    write_value(v, &mut out);
                    out.push('\n');
                }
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
