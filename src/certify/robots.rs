//! The robots: every robot is a design ([`crate::design`]): the built-ins are embedded design
//! files ([`Robot::by_name`]), a user's robot is a design file ([`Robot::from_design`],
//! [`Robot::resolve`]).

use crate::arith::scalar::Real;
use crate::certify::{certify_pose_in, PoseReport, ReportContext, Request};
use crate::design::{builtin, Design, DesignError, Family, Geometry};
use crate::model::{
    gough_stewart::GoughStewart, prr3::Prr3, rpr3::Rpr3, rpr3_prismatic::Rpr3Prismatic, rrr3::Rrr3,
    srrr3::Srrr3, Model,
};
use crate::solve::problem::SetupError;

/// The model of a robot, by family: what the solver runs.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // built once per robot, read in place
pub enum Kinematics {
    /// 3-RPR planar robot, actuated base revolutes.
    Rpr3(Rpr3),
    /// 3-RPR planar robot, actuated leg lengths.
    Rpr3Prismatic(Rpr3Prismatic),
    /// 3-PRR planar robot.
    Prr3(Prr3),
    /// 3-RRR planar robot.
    Rrr3(Rrr3),
    /// Spherical 3-RRR (the Agile Eye is one).
    Srrr3(Srrr3),
    /// Gough–Stewart platform, 6-UPS (the hexapod is one).
    GoughStewart(GoughStewart),
}

/// A robot: a validated design and its model.
#[derive(Clone, Debug)]
pub struct Robot {
    kinematics: Kinematics,
    /// The design it was built from (`None` only for [`Robot::from_kinematics`]).
    design: Option<Box<Design>>,
    /// The name reported: the built-in's name, or the design's `name` (else
    /// `<family> design`).
    label: String,
    /// [`Robot::design_json`], made once (every report shares it).
    design_json: std::sync::Arc<serde_json::Value>,
    /// [`Robot::working_mode`], made once.
    mode_text: Option<String>,
    /// The report fields that depend only on the robot, made once (every report shares them).
    report: ReportContext,
}

/// Names accepted by [`Robot::by_name`] (see also [`crate::design::BUILTIN`]).
pub const ROBOT_NAMES: &[&str] = &["3rpr", "3prr", "agile-eye", "hexapod"];

/// Why a robot could not be built.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum RobotError {
    /// Unknown name: the nearest built-in name if one is near, and whether a design file
    /// would have been accepted in its place ([`Robot::resolve`], not [`Robot::by_name`]).
    #[error(
        "unknown robot '{name}'{} (known: {}{})",
        suggestion.as_ref().map_or(String::new(), |s| format!(": did you mean {s}?")),
        ROBOT_NAMES.join(", "),
        if *design_files { "; or a design file ending in .toml or .json" } else { "" }
    )]
    Unknown {
        /// The name as written.
        name: String,
        /// The nearest built-in name, if one is near.
        suggestion: Option<String>,
        /// Whether a design file is accepted where the name was.
        design_files: bool,
    },
    /// Bad working mode.
    #[error("invalid working mode '{0}': expected three signs such as +,+,+ or +,-,+")]
    WorkingMode(String),
    /// The robot has a single working mode.
    #[error(
        "robot '{0}' has a single working mode; --working-mode applies to the families with a \
         mode per leg (3prr, 3rrr, spherical-3rrr)"
    )]
    NoWorkingModes(String),
    /// A design file that cannot be read or is invalid.
    #[error("{0}")]
    Design(#[from] DesignError),
    /// A design whose geometry the family's model rejects (e.g. a degenerate axis).
    #[error("{0}")]
    Geometry(String),
}

impl RobotError {
    /// [`RobotError::Unknown`] for `name`, with the nearest built-in name.
    fn unknown(name: &str, design_files: bool) -> RobotError {
        let key = name.trim().to_ascii_lowercase();
        RobotError::Unknown {
            name: name.to_string(),
            suggestion: crate::design::nearest(&key, ROBOT_NAMES),
            design_files,
        }
    }
}

macro_rules! dispatch {
    ($self:expr, $m:ident => $e:expr) => {
        match &$self.kinematics {
            Kinematics::Rpr3($m) => $e,
            Kinematics::Rpr3Prismatic($m) => $e,
            Kinematics::Prr3($m) => $e,
            Kinematics::Rrr3($m) => $e,
            Kinematics::Srrr3($m) => $e,
            Kinematics::GoughStewart($m) => $e,
        }
    };
}

/// The same request at another `N` (`None` unless the sizes agree).
fn recast<const A: usize, const B: usize>(req: &Request<A>) -> Option<Request<B>> {
    Some(Request {
        pose: req.pose.as_slice().try_into().ok()?,
        eps: req.eps.as_slice().try_into().ok()?,
        options: req.options.clone(),
        method: req.method,
        edges: req.edges,
    })
}

impl Robot {
    /// A built-in robot by name (`3rpr`, `3prr`, `agile-eye`, `hexapod`), from its embedded
    /// design file, with an optional working mode (`+,-,+`: one sign per leg, for the
    /// families that have a mode per leg). A design file is not a name: see
    /// [`Robot::resolve`].
    pub fn by_name(name: &str, working_mode: Option<&str>) -> Result<Robot, RobotError> {
        let key = match name.trim().to_ascii_lowercase().as_str() {
            "3rpr" | "3-rpr" => "3rpr",
            "3prr" | "3-prr" => "3prr",
            "agile-eye" | "agileeye" | "agile_eye" => "agile-eye",
            "hexapod" | "gough-stewart-hexapod" => "hexapod",
            _ => return Err(RobotError::unknown(name, false)),
        };
        let text = builtin(key).ok_or_else(|| RobotError::unknown(name, false))?;
        let mut r = Robot::from_design(Design::from_toml_str(text)?)?;
        r.label = key.to_string();
        if let Kinematics::Srrr3(m) = &r.kinematics {
            r.kinematics = Kinematics::Srrr3(m.clone().with_name("agile-eye"));
        }
        if let Kinematics::GoughStewart(m) = &r.kinematics {
            r.kinematics = Kinematics::GoughStewart(m.clone().with_name("hexapod"));
        }
        let r = r.with_design_json();
        match working_mode {
            Some(w) => r.with_working_mode(w),
            None => Ok(r),
        }
    }

    /// The same robot with the tolerances and clearances `tol` in its design (a built-in
    /// robot checked with a requirements file `robot = "3rpr"` takes the file's).
    pub fn with_tolerances(mut self, tol: Option<crate::design::Tolerances>) -> Robot {
        if let Some(d) = self.design.as_mut() {
            d.tolerances = tol;
        }
        self
    }

    /// The robot of a design.
    pub fn from_design(design: Design) -> Result<Robot, RobotError> {
        let kinematics = match &design.geometry {
            Geometry::Rpr3(m) => Kinematics::Rpr3(m.clone()),
            Geometry::Rpr3Prismatic(m) => Kinematics::Rpr3Prismatic(m.clone()),
            Geometry::Prr3(m) => Kinematics::Prr3(m.clone()),
            Geometry::Rrr3(m) => Kinematics::Rrr3(m.clone()),
            Geometry::Spherical3rrr(p) => Kinematics::Srrr3(
                Srrr3::new(p.clone())
                    .map_err(|e| RobotError::Geometry(format!("{}: {e}", design_label(&design))))?
                    .with_reference_eps(design.default_eps()[0]),
            ),
            Geometry::GoughStewart(p) => Kinematics::GoughStewart(
                GoughStewart::new(p.clone())
                    .map_err(|e| RobotError::Geometry(format!("{}: {e}", design_label(&design))))?,
            ),
        };
        let label = design_label(&design);
        Ok(Robot {
            kinematics,
            design: Some(Box::new(design)),
            label,
            design_json: Default::default(),
            mode_text: None,
            report: ReportContext::default(),
        }
        .with_design_json())
    }

    /// A robot from a model built in code (no design file behind it: `design` is reported
    /// as `null` and the working mode cannot be changed). For tests and studies over
    /// generated geometries.
    #[doc(hidden)]
    pub fn from_kinematics(kinematics: Kinematics, name: &str) -> Robot {
        Robot {
            kinematics,
            design: None,
            label: name.to_string(),
            design_json: Default::default(),
            mode_text: None,
            report: ReportContext::default(),
        }
        .with_design_json()
    }

    /// Fills the cached [`Robot::design_json`] (after any change of label, mode or design).
    fn with_design_json(mut self) -> Robot {
        self.mode_text = self.mode_from_model();
        self.design_json = std::sync::Arc::new(serde_json::json!({
            "name": self.name(),
            "family": self.family(),
            "working_mode": self.working_mode(),
            "file": self.design.as_ref().map(|d| d.to_toml_string()),
        }));
        self.report = dispatch!(self, m => ReportContext::of_model(m));
        self.report.robot = self.label.as_str().into();
        self.report.working_mode = self.mode_text.as_deref().map(Into::into);
        self.report.design = self.design_json.clone();
        self
    }

    /// A built-in robot by name, or the robot of a design file (a path ending in `.toml` or
    /// `.json`), with an optional working mode (`+,-,+`).
    ///
    /// ```
    /// use robacc_verify::{Robot, RobotError};
    ///
    /// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/designs/3rrr.toml");
    /// let robot = Robot::resolve(file, None)?;
    /// assert_eq!((robot.name(), robot.family(), robot.dof()), ("symmetric 3-RRR", "3rrr", 3));
    /// assert_eq!(robot.working_mode().as_deref(), Some("+,+,+"));
    /// let other = Robot::resolve(file, Some("+,-,+"))?;
    /// assert_eq!(other.working_mode().as_deref(), Some("+,-,+"));
    /// assert_eq!(Robot::resolve("3rpr", None)?.name(), "3rpr");
    /// // A near miss is named, with the nearest built-in.
    /// assert_eq!(
    ///     Robot::resolve("3rp", None).unwrap_err().to_string(),
    ///     "unknown robot '3rp': did you mean 3rpr? (known: 3rpr, 3prr, agile-eye, hexapod; \
    ///      or a design file ending in .toml or .json)"
    /// );
    /// # Ok::<(), RobotError>(())
    /// ```
    pub fn resolve(name_or_path: &str, working_mode: Option<&str>) -> Result<Robot, RobotError> {
        let t = name_or_path.trim();
        let lower = t.to_ascii_lowercase();
        if lower.ends_with(".toml") || lower.ends_with(".json") {
            let r = Robot::from_design(Design::load(t)?)?;
            return match working_mode {
                Some(w) => r.with_working_mode(w),
                None => Ok(r),
            };
        }
        Robot::by_name(t, working_mode).map_err(|e| match e {
            RobotError::Unknown { .. } => RobotError::unknown(t, true),
            e => e,
        })
    }

    /// The same robot in another working mode (`+,-,+`: the IK root of each leg), for the
    /// families with a mode per leg (`3prr`, `3rrr`, `spherical-3rrr`).
    pub fn with_working_mode(self, text: &str) -> Result<Robot, RobotError> {
        let Some(design) = self.design.as_deref().filter(|d| {
            matches!(
                d.family,
                Family::Prr3 | Family::Rrr3 | Family::Spherical3rrr
            )
        }) else {
            return Err(RobotError::NoWorkingModes(self.label.clone()));
        };
        let modes = parse_mode(text).ok_or_else(|| RobotError::WorkingMode(text.to_string()))?;
        let design = design.with_modes(modes)?;
        let mut r = Robot::from_design(design)?;
        r.label = self.label;
        if let (Kinematics::Srrr3(new), Kinematics::Srrr3(old)) = (&r.kinematics, &self.kinematics)
        {
            r.kinematics = Kinematics::Srrr3(new.clone().with_name(old.name()));
        }
        Ok(r.with_design_json())
    }

    /// The model, by family, for the code that runs the solver on it directly: the studies,
    /// and the project's tests, benches and examples. Hidden from the documentation like the
    /// `model` module its type comes from (not a stable API).
    #[doc(hidden)]
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// The design that is certified (`None` for a robot built from a model in code).
    pub fn design(&self) -> Option<&Design> {
        self.design.as_deref()
    }

    /// Whether the design has geometric tolerances or joint clearances (a `[[tolerance]]` or
    /// `[[clearance]]` table with a non-zero value).
    pub fn has_tolerances(&self) -> bool {
        self.design()
            .and_then(|d| d.tolerances.as_ref())
            .is_some_and(|t| t.any())
    }

    /// The default ε of each joint (the design's `eps`, or the family's reference value):
    /// [`Robot::dof`] values.
    pub fn default_eps(&self) -> Vec<Real> {
        match &self.design {
            Some(d) => d.default_eps(),
            None => vec![dispatch!(self, m => m.reference_eps()); self.dof()],
        }
    }

    /// [`Robot::default_eps`] as an array for a [`Request`] of `N` joints (`None` when the
    /// robot does not have `N` joints).
    pub fn default_eps_n<const N: usize>(&self) -> Option<[Real; N]> {
        self.default_eps().try_into().ok()
    }

    /// The number of actuated joints, which is also the number of pose coordinates (3, or 6
    /// for a Gough–Stewart platform).
    pub fn dof(&self) -> usize {
        match &self.kinematics {
            Kinematics::GoughStewart(_) => 6,
            _ => 3,
        }
    }

    /// The name reported: a built-in's name, a design's `name`, or its family.
    pub fn name(&self) -> &str {
        &self.label
    }
    /// The family's name (`3rpr`, `spherical-3rrr`, …).
    pub fn family(&self) -> &'static str {
        match &self.kinematics {
            Kinematics::Rpr3(_) => Family::Rpr3,
            Kinematics::Rpr3Prismatic(_) => Family::Rpr3Prismatic,
            Kinematics::Prr3(_) => Family::Prr3,
            Kinematics::Rrr3(_) => Family::Rrr3,
            Kinematics::Srrr3(_) => Family::Spherical3rrr,
            Kinematics::GoughStewart(_) => Family::GoughStewart,
        }
        .name()
    }
    /// Pose coordinate names ([`Robot::dof`] of them).
    pub fn pose_labels(&self) -> Vec<&'static str> {
        dispatch!(self, m => m.pose_labels().to_vec())
    }
    /// Which pose coordinates are angles.
    pub fn pose_is_angle(&self) -> Vec<bool> {
        dispatch!(self, m => m.pose_is_angle().to_vec())
    }
    /// Which joints are revolute.
    pub fn joint_is_angle(&self) -> Vec<bool> {
        dispatch!(self, m => m.joint_is_angle().to_vec())
    }
    /// The robot's reference ε (the first joint's default ε).
    pub fn reference_eps(&self) -> Real {
        self.default_eps()[0]
    }
    /// Working mode text (`+,-,+`), for the families with a mode per leg.
    pub fn working_mode(&self) -> Option<String> {
        self.mode_text.clone()
    }

    fn mode_from_model(&self) -> Option<String> {
        let modes = match &self.kinematics {
            Kinematics::Prr3(m) => Some(m.legs.each_ref().map(|l| l.mode)),
            Kinematics::Rrr3(m) => Some(m.legs.each_ref().map(|l| l.mode)),
            Kinematics::Srrr3(m) => Some(m.params().legs.each_ref().map(|l| l.mode)),
            Kinematics::Rpr3(_) | Kinematics::Rpr3Prismatic(_) | Kinematics::GoughStewart(_) => {
                None
            }
        };
        modes.map(|m| {
            m.iter()
                .map(|s| if *s > 0 { "+" } else { "-" })
                .collect::<Vec<_>>()
                .join(",")
        })
    }

    /// The design that is certified, as reported in JSON: `{"name", "family",
    /// "working_mode", "file"}`, `file` being the design file (TOML text) that reproduces it.
    pub fn design_json(&self) -> &serde_json::Value {
        &self.design_json
    }

    /// Certifies one pose (see [`crate::certify::certify_pose`] for what is an error and what
    /// a report).
    ///
    /// ```
    /// use robacc_verify::{Real, Request, Robot, Status};
    ///
    /// let robot = Robot::by_name("agile-eye", Some("+,-,+")).unwrap();
    /// // Tilt-and-Torsion angles (φ, θ, σ) of the symmetric frame.
    /// let pose = [30.0, 20.0, 60.0].map(Real::degrees);
    /// let report = robot.certify(&Request::new(pose, robot.default_eps_n().unwrap())).unwrap();
    /// let tilt = report.measure("tilt").unwrap();
    /// assert_eq!(tilt.status, Status::Certified);
    /// // The witness: the joint offsets where the lower bound is attained, inside the box.
    /// let w = tilt.witness.as_ref().unwrap();
    /// assert!(w.offset.iter().zip(&report.eps_per_joint).all(|(t, e)| t.abs() <= *e));
    /// ```
    ///
    /// A request of `N` joints for a robot that does not have [`Robot::dof`] `= N` joints is
    /// the error [`SetupError::Dof`].
    pub fn certify<const N: usize>(&self, req: &Request<N>) -> Result<PoseReport, SetupError> {
        let wrong = || SetupError::Dof {
            robot: self.label.clone(),
            dof: self.dof(),
            found: N,
        };
        macro_rules! run {
            ($m:expr, $n:literal) => {
                certify_pose_in(
                    $m,
                    &recast::<N, $n>(req).ok_or_else(wrong)?,
                    &self.report,
                    $m.measures(),
                )
            };
        }
        match &self.kinematics {
            Kinematics::Rpr3(m) => run!(m, 3),
            Kinematics::Rpr3Prismatic(m) => run!(m, 3),
            Kinematics::Prr3(m) => run!(m, 3),
            Kinematics::Rrr3(m) => run!(m, 3),
            Kinematics::Srrr3(m) => run!(m, 3),
            Kinematics::GoughStewart(m) => run!(m, 6),
        }
    }
}

/// The reported name of a design: its `name`, or `<family> design` (never a built-in's
/// name, which outputs may rely on, e.g. to draw the built-in 3-RPR's singular circle).
fn design_label(d: &Design) -> String {
    d.name
        .clone()
        .unwrap_or_else(|| format!("{} design", d.family.name()))
}

/// Parses a working mode such as `+,-,+` (or `+-+`).
fn parse_mode(text: &str) -> Option<[i8; 3]> {
    let signs: Vec<i8> = text
        .chars()
        .filter(|c| !c.is_whitespace() && *c != ',')
        .map(|c| match c {
            '+' => Some(1),
            '-' => Some(-1),
            _ => None,
        })
        .collect::<Option<_>>()?;
    (signs.len() == 3).then(|| [signs[0], signs[1], signs[2]])
}

impl crate::sets::PoseCoordinates for Robot {
    fn name(&self) -> &str {
        Robot::name(self)
    }
    fn pose_is_angle(&self) -> Vec<bool> {
        Robot::pose_is_angle(self)
    }
}
