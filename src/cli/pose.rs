//! `robacc-verify pose`: one nominal pose certified. [`PoseArgs`] mirrors the flags as
//! written, [`PoseConfig::from_args`] validates them into a library [`Request`].

use clap::Args;

use robacc_verify::arith::quantity::{parse_quantity_any, Kind};
use robacc_verify::certify::robots::{Robot, RobotError};
use robacc_verify::certify::{PoseReport, Request};
use robacc_verify::output::table;
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::solve::problem::SetupError;
use robacc_verify::solve::sources::{SourceOptions, SourcesError};
use robacc_verify::Real;
use robacc_verify::SiUnit;

use super::args::{
    parse_count, parse_duration, parse_eps, parse_number, parse_pose, Format, InputError, MethodArg,
};
use super::{write_stdout, Failure, Outcome};

pub const POSE_ABOUT: &str = "\
Certify the worst-case accuracy of a robot at one nominal pose: guaranteed bounds
[lower, upper] on the maximum position/orientation error (planar robots) or tilt/torsion
error (agile-eye), or position/tilt/torsion error (hexapod), over every actuator error
|q_i - q0_i| <= eps_i.

Every quantity (--pose, --eps, --abs-tol) takes unit suffixes: lengths m, cm, mm, um (or
µm); angles rad, mrad, urad (or µrad), deg (or °), arcmin, arcsec. Bare numbers are SI
(metres, radians). Values are used exactly as written in decimal (0.05 is not rounded to a
double). An angle no one could mean is refused: |phi| > 360deg for planar robots; for
agile-eye and the hexapod theta outside [0, 180deg] or |phi|, |sigma| > 360deg (so --pose
0.05,-0.03,10 is an error: 10 rad = 573 deg; write 10deg for degrees).

The table shows positions in µm and angles in degrees and arcsec, with the digits the gap
between the bounds justifies (--digits N to choose); JSON (--format json) keeps SI units
(a `units` object names them) and full precision.";

/// The flags of `pose`, as written (validated by [`PoseConfig::from_args`]).
#[derive(Args, Debug)]
pub struct PoseArgs {
    /// Robot: a built-in name (3rpr, 3prr, agile-eye, hexapod; see `robots list`) or a design
    /// file (a path ending in .toml or .json) of any family (3rpr, 3rpr-prismatic, 3prr, 3rrr,
    /// spherical-3rrr, gough-stewart).
    #[arg(long, value_name = "NAME|FILE")]
    robot: String,

    /// Nominal pose, one value per coordinate: x,y,phi for the planar robots (3rpr, 3prr,
    /// 3rrr; e.g. 0.05,-0.03,10deg); Tilt-and-Torsion angles phi,theta,sigma for the
    /// spherical ones (agile-eye; e.g. 30deg,20deg,60deg); x,y,z,phi,theta,sigma for the
    /// hexapod (e.g. 0,0,0.5,0,0,0).
    #[arg(long, value_name = "POSE", allow_hyphen_values = true)]
    pose: String,

    /// Actuator error bound: one value for every joint or one per joint (comma-separated: 3,
    /// or 6 for the hexapod). A length for prismatic joints (3prr, 3rpr-prismatic, the
    /// hexapod's legs), an angle for revolute ones. [default: the design's eps; built-ins:
    /// 3rpr 2e-4 rad, 3prr 10um, agile-eye 0.01deg, hexapod 10um]
    #[arg(long, value_name = "EPS", allow_hyphen_values = true)]
    eps: Option<String>,

    /// Relative tolerance: certified when upper - lower <= tol * upper (0 < tol < 1).
    /// [default: 1e-6; 1e-3 over a design's tolerances and clearances]
    #[arg(long, value_name = "REL", allow_hyphen_values = true)]
    tol: Option<String>,

    /// Ignore the design's [[tolerance]] and [[clearance]] tables: the actuator errors only.
    #[arg(long = "no-tolerances")]
    no_tolerances: bool,

    /// Absolute tolerance on upper - lower, >= 0: a length (e.g. 1um) applies to the position
    /// error, an angle (e.g. 1arcsec) to the angular errors, a bare number (SI: m or rad) to
    /// every measure.
    #[arg(
        long = "abs-tol",
        value_name = "X",
        default_value = "0",
        allow_hyphen_values = true
    )]
    abs_tol: String,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,

    /// Significant digits of the bounds in the table (1 to 17). [default: what the gap
    /// between lower and upper justifies, 3 to 12]
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    digits: Option<String>,

    /// What to compute.
    #[arg(long, value_enum, default_value_t = MethodArg::Both)]
    method: MethodArg,

    /// Also sample N interior points on every edge of the input-error box (the papers'
    /// float fallback; reported beside the certificate).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    edges: Option<String>,

    /// Working mode, one sign per leg such as +,-,+, for the families with a mode per leg
    /// (3prr, 3rrr, spherical-3rrr such as agile-eye). [default: the design's]
    #[arg(
        long = "working-mode",
        value_name = "SIGNS",
        allow_hyphen_values = true
    )]
    working_mode: Option<String>,

    /// Branch-and-bound budget: maximum number of boxes per measure. [default: 200000]
    #[arg(long = "max-boxes", value_name = "N", allow_hyphen_values = true)]
    max_boxes: Option<String>,

    /// Branch-and-bound budget: maximum time per measure, e.g. 30s, 500ms, 2min (a bare
    /// number is in seconds). [default: 30s]
    #[arg(long = "max-time", value_name = "TIME", allow_hyphen_values = true)]
    max_time: Option<String>,
}

/// Validated `pose` arguments.
struct PoseConfig {
    robot: Robot,
    /// Whether the design's tolerances and clearances are used.
    sources: bool,
    /// The request, with `robot.dof()` pose coordinates and ε values.
    request: Request<3>,
    /// The pose and ε when the robot has 6 joints (`request` then holds their first three).
    six: Option<([Real; 6], [Real; 6])>,
    format: Format,
    digits: Option<usize>,
}

impl PoseConfig {
    fn from_args(a: &PoseArgs) -> Result<PoseConfig, InputError> {
        let robot = Robot::resolve(a.robot.trim(), a.working_mode.as_deref()).map_err(|e| {
            let arg = match e {
                RobotError::WorkingMode(_) | RobotError::NoWorkingModes(_) => "--working-mode",
                _ => "--robot",
            };
            InputError::new(arg, e)
        })?;
        let pose = parse_pose(&robot, &a.pose)?;
        let eps = match &a.eps {
            Some(text) => parse_eps(&robot, text)?,
            None => robot.default_eps(),
        };
        let defaults = Options::default();
        let sources = !a.no_tolerances && robot.has_tolerances();
        if sources && matches!(a.method, MethodArg::Corners) {
            return Err(InputError::new(
                "--method",
                "the corner method is for the actuator box alone; over the design's tolerances \
                 and clearances the bound is certified (--method certify or both), or give \
                 --no-tolerances for the actuators' corners",
            ));
        }
        if sources && a.edges.is_some() {
            return Err(InputError::new(
                "--edges",
                "the edge samples are of the actuator box alone; give --no-tolerances for them",
            ));
        }
        let tol_text = a
            .tol
            .clone()
            .unwrap_or_else(|| if sources { "1e-3" } else { "1e-6" }.to_string());
        let rel_tol = parse_number(&tol_text, "--tol", "a finite number in (0, 1)", |x| {
            x > 0.0 && x < 1.0
        })?;
        let (abs_tol, abs_tol_unit) = parse_abs_tol(&a.abs_tol)?;
        let digits = a
            .digits
            .as_deref()
            .map(|t| parse_count(t, "--digits", 17))
            .transpose()?;
        let max_boxes = match &a.max_boxes {
            Some(t) => parse_count(t, "--max-boxes", usize::MAX)?,
            None => defaults.max_boxes,
        };
        let max_time = match &a.max_time {
            Some(t) => parse_duration(t)?,
            None => defaults.max_time,
        };
        let edges = a
            .edges
            .as_deref()
            .map(|t| parse_count(t, "--edges", MAX_EDGES))
            .transpose()?;
        let arr3 = |v: &[Real]| [v[0], v[1], v[2]];
        let six = match (
            <[Real; 6]>::try_from(&pose[..]),
            <[Real; 6]>::try_from(&eps[..]),
        ) {
            (Ok(p), Ok(e)) => Some((p, e)),
            _ => None,
        };
        Ok(PoseConfig {
            robot,
            sources,
            six,
            request: Request {
                pose: arr3(&pose),
                eps: arr3(&eps),
                options: Options {
                    rel_tol,
                    abs_tol,
                    abs_tol_unit,
                    max_boxes,
                    max_time,
                    ..defaults
                },
                method: a.method.into(),
                edges,
            },
            format: a.format,
            digits,
        })
    }
}

/// `--abs-tol`: a quantity of either kind (its unit says which measures it applies to) or a
/// bare SI number (every measure); the lower end of its enclosure (a gap within it is within
/// the tolerance as written).
fn parse_abs_tol(text: &str) -> Result<(f64, Option<SiUnit>), InputError> {
    let (r, kind) = parse_quantity_any(text).map_err(|e| InputError::new("--abs-tol", e))?;
    if !(r.iv.inf() >= 0.0) {
        return Err(InputError::new(
            "--abs-tol",
            format!("must be >= 0, got {:?}", text.trim()),
        ));
    }
    let unit = kind.map(|k| match k {
        Kind::Length => SiUnit::Length,
        Kind::Angle => SiUnit::Angle,
    });
    Ok((r.iv.inf().max(0.0), unit))
}

/// Largest accepted `--edges` (12 edges × N float solves).
const MAX_EDGES: usize = 100_000;

pub fn run_pose(args: &PoseArgs) -> Result<Outcome, Failure> {
    let cfg = PoseConfig::from_args(args)?;
    if cfg.sources {
        return run_sources(&cfg);
    }
    // A pose on a singularity, or a branch that cannot be proved, is a report (not
    // certified), not an error: only invalid input is.
    let result = match cfg.six {
        Some((pose, eps)) => cfg.robot.certify(&Request {
            pose,
            eps,
            options: cfg.request.options.clone(),
            method: cfg.request.method,
            edges: cfg.request.edges,
        }),
        None => cfg.robot.certify(&cfg.request),
    };
    let report = match result {
        Ok(r) => r,
        Err(e @ SetupError::Pose(_)) => return Err(InputError::new("--pose", e).into()),
        Err(e @ (SetupError::Eps { .. } | SetupError::Dof { .. })) => {
            return Err(InputError::new("--eps", e).into())
        }
    };
    let text = match cfg.format {
        Format::Table => table::table_with(&report, cfg.digits),
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&report)
                .map_err(|e| Failure::Internal(format!("cannot serialise the report: {e}")))?;
            s.push('\n');
            s
        }
    };
    write_stdout(&text)?;
    Ok(outcome_of(&report))
}

/// `pose` over the design's tolerances and clearances too.
fn run_sources(cfg: &PoseConfig) -> Result<Outcome, Failure> {
    let r = &cfg.request;
    let (pose, eps): (&[Real], &[Real]) = match &cfg.six {
        Some((p, e)) => (p, e),
        None => (&r.pose, &r.eps),
    };
    let Some(sources) = cfg.robot.sources(eps, None) else {
        return Err(InputError::new(
            "--robot",
            "tolerances and clearances are not supported for this family yet",
        )
        .into());
    };
    let opts = SourceOptions {
        rel_tol: r.options.rel_tol,
        abs_tol: r.options.abs_tol,
        ..SourceOptions::default()
    };
    let report = cfg
        .robot
        .certify_sources(pose, &sources, &opts)
        .map_err(|e| match e {
            SourcesError::Setup(s @ SetupError::Pose(_)) => InputError::new("--pose", s),
            other => InputError::new("--eps", other),
        })?;
    let text = match cfg.format {
        Format::Table => table::sources_table(&report),
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&report)
                .map_err(|e| Failure::Internal(format!("cannot serialise the report: {e}")))?;
            s.push('\n');
            s
        }
    };
    write_stdout(&text)?;
    if report.status_value == Status::Certified {
        return Ok(Outcome::Certified);
    }
    let why: Vec<String> = report
        .measures
        .iter()
        .filter(|m| m.status_value != Status::Certified)
        .map(|m| {
            format!(
                "{} {}: {}",
                m.key,
                m.status,
                m.reason.as_deref().unwrap_or("no reason given")
            )
        })
        .collect();
    Ok(Outcome::NotCertified(why.join("; ")))
}

/// Certified, or a one-line explanation of what is not.
fn outcome_of(r: &PoseReport) -> Outcome {
    if r.status == Status::Certified {
        return Outcome::Certified;
    }
    let why = if !r.branch_proved {
        r.branch_reason
            .as_deref()
            .unwrap_or("the solution branch is not proved (no reason given)")
            .to_string()
    } else {
        let v: Vec<String> = r
            .measures
            .iter()
            .filter(|m| m.status != Status::Certified)
            .map(|m| {
                format!(
                    "{} {}: {}",
                    m.key,
                    m.status.as_str(),
                    m.reason.as_deref().unwrap_or("no reason given")
                )
            })
            .collect();
        v.join("; ")
    };
    Outcome::NotCertified(why.replace('\n', " "))
}
