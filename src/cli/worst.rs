//! `robacc-verify region` and `robacc-verify path`: drive [`robacc_verify::study::worst`] and
//! print with [`robacc_verify::output::worst`].

use clap::Args;

use robacc_verify::certify::robots::{Robot, RobotError};
use robacc_verify::output::worst::{json, overall_status, table};
use robacc_verify::sets::{PoseSet, SetError};
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::study::worst::{
    certify_worst, parse_path_csv, WorstError, WorstReport, WorstSpec,
};

use super::args::{
    parse_count, parse_duration, parse_eps, parse_number, parse_pose, Format, InputError,
};
use super::{write_stdout, Failure, Outcome};

pub const REGION_ABOUT: &str = "\
Certify the worst case over a whole region of nominal poses: guaranteed bounds
[lower, upper] on each measure's maximum over every nominal pose of the region and every
actuator error |q_i - q0_i| <= eps_i, with the worst pose and joint errors found (the
witness of lower). Planar robots: --region (disk:R[@x,y], box:x0,x1,y0,y1, polygon:x,y;...)
and --phi a..b; spherical robots: --theta-max and --sigma a..b (phi over [0, 360)); robots of
six pose coordinates (hexapod, gough-stewart): --region box:x0,x1,y0,y1,z0,z1 (x0 = x1 for
one value) with --orientation phi,theta,sigma (default 0,0,0) or --theta-max and --sigma.
Parts of the region where the assembly branch or the absence of singularities cannot be
proved are reported with their extent; no bound is claimed for them (status not certified).
A design file's [[tolerance]] and [[clearance]] tables are included (--no-tolerances: the
actuator errors alone).";

pub const PATH_ABOUT: &str = "\
Certify the worst case along a continuous path of nominal poses: a polyline given as a CSV
file (--path: a header naming the pose coordinates, e.g. x,y,phi, then one vertex per line,
values with optional units) or one segment (--line POSE..POSE, poses written as for
`pose --pose`; six coordinates x,y,z,phi,theta,sigma for the hexapod). The witness says
where along the path (segment and fraction). A design file's [[tolerance]] and [[clearance]]
tables are included (--no-tolerances: the actuator errors alone).";

/// Flags shared by `region` and `path`.
#[derive(Args, Debug)]
pub struct Common {
    /// Robot: a built-in name (3rpr, 3prr, agile-eye, hexapod; see `robots list`) or a design
    /// file (a path ending in .toml or .json).
    #[arg(long, value_name = "NAME|FILE")]
    robot: String,

    /// Working mode, one sign per leg such as +,-,+, for the families with a mode per leg
    /// (3prr, 3rrr, spherical-3rrr such as agile-eye). [default: the design's]
    #[arg(
        long = "working-mode",
        value_name = "SIGNS",
        allow_hyphen_values = true
    )]
    working_mode: Option<String>,

    /// Actuator error bound (as for `pose`): one value for every joint or one per joint. A
    /// length for prismatic joints, an angle for revolute ones. [default: the design's eps]
    #[arg(long, value_name = "EPS", allow_hyphen_values = true)]
    eps: Option<String>,

    /// Relative gap: certified when upper - lower <= gap * upper (0 < gap < 1).
    #[arg(
        long,
        value_name = "REL",
        default_value = "1e-4",
        allow_hyphen_values = true
    )]
    gap: String,

    /// Budget: cells of nominal poses processed per measure (each measure is studied on its
    /// own; the result is deterministic given it).
    #[arg(long = "max-cells", value_name = "N", default_value = "20000")]
    max_cells: String,

    /// Budget: wall time (e.g. 60s, 2min).
    #[arg(long = "max-time", value_name = "DURATION", default_value = "60s")]
    max_time: String,

    /// The measures to certify, comma-separated (e.g. position or tilt,torsion): the study
    /// then refines only for them. [default: every measure of the robot]
    #[arg(long, value_name = "KEYS")]
    measures: Option<String>,

    /// Ignore the design's [[tolerance]] and [[clearance]] tables: the actuator errors only.
    #[arg(long = "no-tolerances")]
    no_tolerances: bool,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,

    /// Worker threads. [default: all cores]
    #[arg(long, value_name = "N")]
    threads: Option<String>,
}

/// The flags of `region`.
#[derive(Args, Debug)]
pub struct RegionArgs {
    #[command(flatten)]
    common: Common,

    /// The positions. Planar robots: disk:R[@x,y], box:x0,x1,y0,y1 or polygon:x,y;x,y;...;
    /// six-coordinate robots: box:x0,x1,y0,y1,z0,z1 (x0 = x1 for one value).
    #[arg(long, value_name = "REGION", allow_hyphen_values = true)]
    region: Option<String>,

    /// Six-coordinate robots: one orientation phi,theta,sigma (Tilt-and-Torsion angles, e.g.
    /// 0,5deg,0). [default: 0,0,0; or a cap with --theta-max]
    #[arg(long, value_name = "PHI,THETA,SIGMA", allow_hyphen_values = true)]
    orientation: Option<String>,

    /// Planar robots: the orientation range a..b (or one angle), every value from a to b (a
    /// list of layers a,b is for `map`). [default: 0]
    #[arg(long, value_name = "A..B", allow_hyphen_values = true)]
    phi: Option<String>,

    /// Spherical and six-coordinate robots: the largest tilt theta (e.g. 60deg).
    #[arg(long = "theta-max", value_name = "ANGLE")]
    theta_max: Option<String>,

    /// Spherical and six-coordinate robots: the torsion range a..b (or one angle), with
    /// --theta-max. [default: 0]
    #[arg(long, value_name = "A..B", allow_hyphen_values = true)]
    sigma: Option<String>,
}

/// The flags of `path`.
#[derive(Args, Debug)]
pub struct PathArgs {
    #[command(flatten)]
    common: Common,

    /// A CSV file of poses (a polyline in pose space).
    #[arg(long, value_name = "FILE", conflicts_with = "line")]
    path: Option<String>,

    /// One straight segment POSE..POSE (e.g. 0,0,0..0.1,0.05,10deg).
    #[arg(long, value_name = "POSE..POSE", allow_hyphen_values = true)]
    line: Option<String>,
}

/// The option a set-description error is about.
fn set_arg(e: &SetError) -> &'static str {
    let t = e.to_string();
    for (needle, arg) in [
        ("phi", "--phi"),
        ("sigma", "--sigma"),
        ("theta_max", "--theta-max"),
        ("orientation", "--orientation"),
        ("give either an orientation", "--orientation"),
        ("robot ", "--robot"),
    ] {
        if t.starts_with(needle) {
            return arg;
        }
    }
    "--region"
}

/// The robot, a built-in name or a design file.
fn robot_of(c: &Common) -> Result<Robot, InputError> {
    let robot = Robot::resolve(c.robot.trim(), c.working_mode.as_deref()).map_err(|e| {
        let arg = match e {
            RobotError::WorkingMode(_) | RobotError::NoWorkingModes(_) => "--working-mode",
            _ => "--robot",
        };
        InputError::new(arg, e)
    })?;
    Ok(robot)
}

fn spec_of(c: &Common, robot: &Robot, set: PoseSet) -> Result<WorstSpec, InputError> {
    let eps = match &c.eps {
        Some(t) => parse_eps(robot, t)?,
        None => robot.default_eps(),
    };
    let gap = parse_number(&c.gap, "--gap", "a finite number in (0, 1)", |x| {
        x > 0.0 && x < 1.0
    })?;
    let max_boxes = parse_count(&c.max_cells, "--max-cells", usize::MAX)?;
    let max_time = parse_duration(&c.max_time)?;
    // With the design's tolerances and clearances: over every source.
    let sources = if robot.has_tolerances() && !c.no_tolerances {
        Some(robot.sources(&eps, None).ok_or_else(|| {
            InputError::new(
                "--robot",
                "tolerances and clearances are not supported for this family",
            )
        })?)
    } else {
        None
    };
    Ok(WorstSpec {
        set,
        eps,
        gap,
        options: Options {
            max_boxes,
            max_time,
            ..Options::default()
        },
        measures: c
            .measures
            .as_ref()
            .map(|t| t.split(',').map(|k| k.trim().to_string()).collect()),
        threshold: None,
        sources,
    })
}

fn run_spec(c: &Common, robot: &Robot, spec: &WorstSpec) -> Result<Outcome, Failure> {
    let threads = c
        .threads
        .as_deref()
        .map(|t| parse_count(t, "--threads", 4096))
        .transpose()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| Failure::Internal(format!("cannot start the worker threads: {e}")))?;
    let report = pool
        .install(|| certify_worst(robot, spec))
        .map_err(|e| match e {
            WorstError::Robot(_) => InputError::new("--robot", e),
            WorstError::Spec(ref m) if m.starts_with("unknown measure") => {
                InputError::new("--measures", e)
            }
            WorstError::Spec(_) => InputError::new("--eps", e),
        })?;
    let text = match c.format {
        Format::Table => table(robot, spec, &report),
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&json(robot, spec, &report))
                .map_err(|e| Failure::Internal(format!("cannot serialise the report: {e}")))?;
            s.push('\n');
            s
        }
    };
    write_stdout(&text)?;
    Ok(outcome_of(&report))
}

fn outcome_of(r: &WorstReport) -> Outcome {
    if overall_status(r) == Status::Certified {
        return Outcome::Certified;
    }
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
    Outcome::NotCertified(v.join("; "))
}

/// `region`.
pub fn run_region(a: &RegionArgs) -> Result<Outcome, Failure> {
    let robot = robot_of(&a.common)?;
    let set = PoseSet::from_texts_oriented(
        &robot,
        a.region.as_deref(),
        a.phi.as_deref(),
        a.theta_max.as_deref(),
        a.sigma.as_deref(),
        a.orientation.as_deref(),
    )
    .map_err(|e| InputError::new(set_arg(&e), e))?;
    let spec = spec_of(&a.common, &robot, set)?;
    run_spec(&a.common, &robot, &spec)
}

/// `path`.
pub fn run_path(a: &PathArgs) -> Result<Outcome, Failure> {
    let robot = robot_of(&a.common)?;
    let vertices = match (&a.path, &a.line) {
        (Some(file), None) => {
            let text = std::fs::read_to_string(file)
                .map_err(|e| InputError::new("--path", format!("cannot read {file:?}: {e}")))?;
            parse_path_csv(&robot, &text)
                .map_err(|e| InputError::new("--path", format!("{file}: {e}")))?
        }
        (None, Some(line)) => {
            let (p, q) = line.split_once("..").ok_or_else(|| {
                InputError::new("--line", format!("expected POSE..POSE, got {line:?}"))
            })?;
            let rename = |e: InputError| InputError::new("--line", e.message);
            let p = parse_pose(&robot, p).map_err(rename)?;
            let q = parse_pose(&robot, q).map_err(rename)?;
            vec![p, q]
        }
        _ => {
            return Err(
                InputError::new("--path", "give a path file (--path) or --line POSE..POSE").into(),
            )
        }
    };
    let spec = spec_of(&a.common, &robot, PoseSet::Path { vertices })?;
    run_spec(&a.common, &robot, &spec)
}
