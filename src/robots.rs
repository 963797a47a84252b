//! The built-in robots by name: the only place that lists them.

use crate::certify::{certify_pose, PoseReport, Request};
use crate::model::{agile_eye::AgileEye, prr3::Prr3, rpr3::Rpr3, Model};
use crate::problem::SetupError;
use crate::scalar::Real;

/// A built-in robot.
#[derive(Clone, Debug)]
pub enum Robot {
    /// 3-RPR planar robot.
    Rpr3(Rpr3),
    /// 3-PRR planar robot.
    Prr3(Prr3),
    /// Agile Eye spherical wrist.
    AgileEye(AgileEye),
}

/// Names accepted by [`Robot::by_name`].
pub const ROBOT_NAMES: &[&str] = &["3rpr", "3prr", "agile-eye"];

/// Why a robot could not be built.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum RobotError {
    /// Unknown name.
    #[error("unknown robot '{0}' (known: 3rpr, 3prr, agile-eye)")]
    Unknown(String),
    /// Bad working mode.
    #[error("invalid working mode '{0}': expected three signs such as +,+,+ or +,-,+")]
    WorkingMode(String),
    /// The robot has a single working mode.
    #[error("robot '{0}' has a single working mode; --working-mode applies to agile-eye")]
    NoWorkingModes(String),
}

macro_rules! dispatch {
    ($self:expr, $m:ident => $e:expr) => {
        match $self {
            Robot::Rpr3($m) => $e,
            Robot::Prr3($m) => $e,
            Robot::AgileEye($m) => $e,
        }
    };
}

impl Robot {
    /// Builds a robot by name, with an optional working mode (`+,+,+`).
    pub fn by_name(name: &str, working_mode: Option<&str>) -> Result<Robot, RobotError> {
        let r = match name.to_ascii_lowercase().as_str() {
            "3rpr" | "3-rpr" => Robot::Rpr3(Rpr3::default()),
            "3prr" | "3-prr" => Robot::Prr3(Prr3::default()),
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

    /// The design that is certified, as reported in JSON: `{"name", "family",
    /// "working_mode"}` (the working mode `null` for robots with a single one).
    pub fn design_json(&self) -> serde_json::Value {
        let family = match self {
            Robot::Rpr3(_) => "3rpr",
            Robot::Prr3(_) => "3prr",
            Robot::AgileEye(_) => "spherical-3rrr",
        };
        serde_json::json!({
            "name": self.name(),
            "family": family,
            "working_mode": self.working_mode(),
        })
    }

    /// Certifies one pose (see [`certify_pose`] for what is an error and what a report).
    pub fn certify(&self, req: &Request<3>) -> Result<PoseReport, SetupError> {
        let mut r = dispatch!(self, m => certify_pose(m, req))?;
        r.working_mode = self.working_mode();
        r.design = self.design_json();
        Ok(r)
    }
}
