//! The robots: the built-ins by name (embedded design files, see [`crate::design`]), and any
//! design file of a supported family ([`Robot::from_design`], [`Robot::resolve`]).

use crate::certify::{certify_pose, PoseReport, Request};
use crate::design::{builtin, Design, DesignError, Geometry};
use crate::model::{
    agile_eye::AgileEye, prr3::Prr3, rpr3::Rpr3, rpr3_prismatic::Rpr3Prismatic, rrr3::Rrr3, Model,
};
use crate::problem::SetupError;
use crate::scalar::Real;

/// A robot of one of the supported families.
#[derive(Clone, Debug)]
pub enum Robot {
    /// 3-RPR planar robot, actuated base revolutes.
    Rpr3(Rpr3),
    /// 3-RPR planar robot, actuated leg lengths.
    Rpr3Prismatic(Rpr3Prismatic),
    /// 3-PRR planar robot.
    Prr3(Prr3),
    /// 3-RRR planar robot.
    Rrr3(Rrr3),
    /// Agile Eye spherical wrist.
    AgileEye(AgileEye),
}

/// Names accepted by [`Robot::by_name`].
pub const ROBOT_NAMES: &[&str] = &["3rpr", "3prr", "agile-eye"];

/// Why a robot could not be built.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum RobotError {
    /// Unknown name.
    #[error("unknown robot '{0}' (known: 3rpr, 3prr, agile-eye; or a design file ending in .toml or .json)")]
    Unknown(String),
    /// Bad working mode.
    #[error("invalid working mode '{0}': expected three signs such as +,+,+ or +,-,+")]
    WorkingMode(String),
    /// The robot has a single working mode.
    #[error("robot '{0}' has a single working mode; --working-mode applies to agile-eye")]
    NoWorkingModes(String),
    /// A design file that cannot be read or is invalid.
    #[error("{0}")]
    Design(#[from] DesignError),
    /// A valid design of a family that cannot be certified yet.
    #[error("{0}")]
    Unsupported(String),
}

macro_rules! dispatch {
    ($self:expr, $m:ident => $e:expr) => {
        match $self {
            Robot::Rpr3($m) => $e,
            Robot::Rpr3Prismatic($m) => $e,
            Robot::Prr3($m) => $e,
            Robot::Rrr3($m) => $e,
            Robot::AgileEye($m) => $e,
        }
    };
}

impl Robot {
    /// Builds a robot by name, with an optional working mode (`+,+,+`).
    pub fn by_name(name: &str, working_mode: Option<&str>) -> Result<Robot, RobotError> {
        let r = match name.to_ascii_lowercase().as_str() {
            "3rpr" | "3-rpr" => Robot::builtin_design("3rpr")?,
            "3prr" | "3-prr" => Robot::builtin_design("3prr")?,
            "agile-eye" | "agileeye" | "agile_eye" => Robot::AgileEye(AgileEye::default()),
            _ => return Err(RobotError::Unknown(name.to_string())),
        };
        match (r, working_mode) {
            (Robot::AgileEye(_), Some(w)) => {
                let mode = AgileEye::parse_mode(w)
                    .ok_or_else(|| RobotError::WorkingMode(w.to_string()))?;
                Ok(Robot::AgileEye(AgileEye { mode }))
            }
            (_, Some(_)) => Err(RobotError::NoWorkingModes(name.to_string())),
            (r, None) => Ok(r),
        }
    }

    /// A built-in planar robot from its embedded design file.
    fn builtin_design(name: &str) -> Result<Robot, RobotError> {
        let text = builtin(name).ok_or_else(|| RobotError::Unknown(name.to_string()))?;
        Robot::from_design(Design::from_toml_str(text)?)
    }

    /// The robot of a design.
    pub fn from_design(design: Design) -> Result<Robot, RobotError> {
        Ok(match design.geometry {
            Geometry::Rpr3(m) => Robot::Rpr3(m),
            Geometry::Rpr3Prismatic(m) => Robot::Rpr3Prismatic(m),
            Geometry::Prr3(m) => Robot::Prr3(m),
            Geometry::Rrr3(m) => Robot::Rrr3(m),
            Geometry::Spherical3rrr(_) => {
                return Err(RobotError::Unsupported(
                    "spherical-3rrr designs cannot be certified yet (the built-in agile-eye can)"
                        .into(),
                ))
            }
        })
    }

    /// A built-in robot by name, or the robot of a design file (a path ending in `.toml` or
    /// `.json`), with an optional working mode (`+,+,+`, agile-eye only).
    pub fn resolve(name_or_path: &str, working_mode: Option<&str>) -> Result<Robot, RobotError> {
        let t = name_or_path.trim();
        let lower = t.to_ascii_lowercase();
        if lower.ends_with(".toml") || lower.ends_with(".json") {
            let r = Robot::from_design(Design::load(t)?)?;
            if working_mode.is_some() {
                return Err(RobotError::NoWorkingModes(r.name().to_string()));
            }
            return Ok(r);
        }
        Robot::by_name(t, working_mode)
    }

    /// The default ε of each joint (the design's `eps`, or the robot's reference value).
    pub fn default_eps(&self) -> [Real; 3] {
        match self {
            Robot::Rpr3(m) => m.eps,
            Robot::Rpr3Prismatic(m) => m.eps,
            Robot::Prr3(m) => m.eps,
            Robot::Rrr3(m) => m.eps,
            Robot::AgileEye(m) => [m.reference_eps(); 3],
        }
    }

    /// Short name.
    pub fn name(&self) -> &'static str {
        dispatch!(self, m => m.name())
    }
    /// Pose coordinate names.
    pub fn pose_labels(&self) -> [&'static str; 3] {
        dispatch!(self, m => m.pose_labels())
    }
    /// Which pose coordinates are angles.
    pub fn pose_is_angle(&self) -> [bool; 3] {
        dispatch!(self, m => m.pose_is_angle())
    }
    /// Which joints are revolute.
    pub fn joint_is_angle(&self) -> [bool; 3] {
        dispatch!(self, m => m.joint_is_angle())
    }
    /// The robot's reference ε.
    pub fn reference_eps(&self) -> Real {
        dispatch!(self, m => m.reference_eps())
    }
    /// Working mode text, if the robot has several.
    pub fn working_mode(&self) -> Option<String> {
        match self {
            Robot::AgileEye(a) => Some(
                a.mode
                    .iter()
                    .map(|s| if *s > 0 { "+" } else { "-" })
                    .collect::<Vec<_>>()
                    .join(","),
            ),
            _ => None,
        }
    }

    /// Certifies one pose.
    pub fn certify(&self, req: &Request<3>) -> Result<PoseReport, SetupError> {
        let mut r = dispatch!(self, m => certify_pose(m, req))?;
        r.working_mode = self.working_mode();
        Ok(r)
    }
}
