//! `robacc-verify`: the command line over the `robacc_verify` library.
//!
//! Arguments are handled in two stages: [`PoseArgs`] mirrors the flags as written, and
//! [`PoseConfig::from_args`] validates them into a library [`Request`] (every problem is an
//! [`InputError`] naming its argument). [`run`] certifies and prints; `main` maps the outcome
//! to the exit code in one `match`.

use std::fmt;
use std::io::{self, Write};
use std::process::ExitCode;
use std::time::Duration;

use clap::{Args, Parser, Subcommand, ValueEnum};

use robacc_verify::bnb::{Options, Status};
use robacc_verify::certify::{Method, PoseReport, Request};
use robacc_verify::measure::Unit;
use robacc_verify::problem::SetupError;
use robacc_verify::quantity::{parse_list, parse_quantity, parse_quantity_any, Kind, ListError};
use robacc_verify::report;
use robacc_verify::robots::{Robot, RobotError};
use robacc_verify::Real;

mod cli_check;
mod cli_map;
mod cli_worst;

/// The exit codes, shown by `--help` (keep in step with the README).
const EXIT_CODES: &str = "\
Exit codes:
  0  every measure certified
  3  some measure not certified (e.g. the pose is on a singularity or one may be within
     reach) or budget exhausted (bounds proved, tolerance not met); the report is always
     printed (with --format json: one JSON document with the status and the reason), and
     one line on stderr says why. With --method corners the same rule applies: 0 only
     where the corner fast path certifies every measure.
  2  invalid input (malformed number or unit, NaN, eps <= 0, an angle no one could mean,
     unknown robot, unreachable pose, bad option); nothing on stdout, one line on stderr
     names the argument
  1  internal error (a bug)
`check` (the accuracy gate) has its own: 0 passed, 1 violated, 3 undecided, 2 invalid
input (see `robacc-verify check --help`).";

const POSE_ABOUT: &str = "\
Certify the worst-case accuracy of a robot at one nominal pose: guaranteed bounds
[lower, upper] on the maximum position/orientation error (planar robots) or tilt/torsion
error (agile-eye) over every actuator error |q_i - q0_i| <= eps_i.

Every quantity (--pose, --eps, --abs-tol) takes unit suffixes: lengths m, cm, mm, um (or
µm); angles rad, mrad, urad (or µrad), deg (or °), arcmin, arcsec. Bare numbers are SI
(metres, radians). Values are used exactly as written in decimal (0.05 is not rounded to a
double). An angle no one could mean is refused: |phi| > 360deg for planar robots; for
agile-eye theta outside [0, 180deg] or |phi|, |sigma| > 360deg (so --pose 0.05,-0.03,10 is
an error: 10 rad = 573 deg; write 10deg for degrees).

The table shows positions in µm and angles in degrees and arcsec, with the digits the gap
between the bounds justifies (--digits N to choose); JSON (--format json) keeps SI units
(a `units` object names them) and full precision.";

/// Certified worst-case accuracy of parallel robots under bounded actuator errors.
#[derive(Parser, Debug)]
#[command(name = "robacc-verify", version, after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Certify the worst-case accuracy at one nominal pose.
    #[command(long_about = POSE_ABOUT, after_help = EXIT_CODES)]
    Pose(PoseArgs),
    /// The built-in robots: `robots list`, `robots show NAME` (prints its design file).
    Robots {
        #[command(subcommand)]
        what: RobotsCommand,
    },
    /// Certified accuracy map of a workspace (a grid of poses).
    #[command(long_about = cli_map::MAP_ABOUT, after_help = EXIT_CODES)]
    Map(Box<cli_map::MapArgs>),
    /// Join the shards of a map (`map --shard K/N`) into one map and its plots.
    Merge(cli_map::MergeArgs),
    /// Certified worst case over a whole region of nominal poses.
    #[command(long_about = cli_worst::REGION_ABOUT, after_help = EXIT_CODES)]
    Region(Box<cli_worst::RegionArgs>),
    /// Certified worst case along a continuous path of nominal poses.
    #[command(long_about = cli_worst::PATH_ABOUT, after_help = EXIT_CODES)]
    Path(Box<cli_worst::PathArgs>),
    /// The accuracy gate: certify and decide the [[requirement]]s of a design file.
    #[command(long_about = cli_check::CHECK_ABOUT, after_help = cli_check::CHECK_EXIT_CODES)]
    Check(cli_check::CheckArgs),
}

#[derive(Subcommand, Debug)]
enum RobotsCommand {
    /// List the built-in robots, one line each.
    List,
    /// Print a built-in robot as a design file to copy and edit.
    Show {
        /// A built-in robot name (see `robots list`).
        name: String,
    },
}

/// The flags of `pose`, as written (validated by [`PoseConfig::from_args`]).
#[derive(Args, Debug)]
struct PoseArgs {
    /// Robot: a built-in name (3rpr, 3prr, agile-eye; see `robots list`) or a design file
    /// (a path ending in .toml or .json).
    #[arg(long, value_name = "NAME|FILE")]
    robot: String,

    /// Nominal pose: x,y,phi for 3rpr and 3prr (e.g. 0.05,-0.03,10deg); Tilt-and-Torsion
    /// angles phi,theta,sigma for agile-eye (e.g. 30deg,20deg,60deg).
    #[arg(long, value_name = "P1,P2,P3", allow_hyphen_values = true)]
    pose: String,

    /// Actuator error bound: one value for every joint, or three comma-separated values. A
    /// length for prismatic joints (3prr), an angle for revolute ones. [default: the robot's
    /// reference value: 3rpr 2e-4 rad, 3prr 10um, agile-eye 0.01deg]
    #[arg(long, value_name = "EPS", allow_hyphen_values = true)]
    eps: Option<String>,

    /// Relative tolerance: certified when upper - lower <= tol * upper (0 < tol < 1).
    #[arg(
        long,
        value_name = "REL",
        default_value = "1e-6",
        allow_hyphen_values = true
    )]
    tol: String,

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

    /// Working mode of agile-eye: three signs such as +,+,+ or +,-,+. [default: +,+,+]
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

/// Output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    /// Human-readable table (µm, degrees, arcsec).
    Table,
    /// The full report as JSON (SI units).
    Json,
}

/// `--method` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum MethodArg {
    /// Corner fast path only: certified where the interval tests prove the maximum is at a
    /// corner, otherwise just the float corner values.
    Corners,
    /// Branch and bound only.
    Certify,
    /// Fast path, then branch and bound where it does not prove the corners exact, and the
    /// cross-check between them.
    Both,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Method {
        match m {
            MethodArg::Corners => Method::Corners,
            MethodArg::Certify => Method::Certify,
            MethodArg::Both => Method::Both,
        }
    }
}

/// Invalid input: which argument and what is wrong.
#[derive(Debug)]
struct InputError {
    arg: &'static str,
    message: String,
}

impl InputError {
    fn new(arg: &'static str, message: impl fmt::Display) -> InputError {
        InputError {
            arg,
            message: message.to_string(),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.arg, self.message)
    }
}

/// Validated `pose` arguments.
struct PoseConfig {
    robot: Robot,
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
        let rel_tol = parse_number(&a.tol, "--tol", "a finite number in (0, 1)", |x| {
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
fn parse_abs_tol(text: &str) -> Result<(f64, Option<Unit>), InputError> {
    let (r, kind) = parse_quantity_any(text).map_err(|e| InputError::new("--abs-tol", e))?;
    if !(r.iv.inf() >= 0.0) {
        return Err(InputError::new(
            "--abs-tol",
            format!("must be >= 0, got {:?}", text.trim()),
        ));
    }
    let unit = kind.map(|k| match k {
        Kind::Length => Unit::Length,
        Kind::Angle => Unit::Angle,
    });
    Ok((r.iv.inf().max(0.0), unit))
}

/// `2π`, rounded up (the plausible range of a bare angle is `|a| ≤ 2π`).
const TWO_PI_UP: f64 = 6.283_185_307_179_587;
/// `π`, rounded up.
const PI_UP: f64 = 3.141_592_653_589_794;

/// Refuses an angle of the pose no one could have meant: `|a| > 2π`, or for the tilt
/// `theta` of Tilt-and-Torsion angles, outside `[0, π]`. A bare number gets the hint to write
/// degrees when that reading would be plausible.
fn check_angle(label: &str, written: &str, v: Real) -> Result<(), InputError> {
    let (lo, hi, range) = if label == "theta" {
        (0.0, PI_UP, "[0, 180deg]")
    } else {
        (-TWO_PI_UP, TWO_PI_UP, "[-360deg, 360deg]")
    };
    if v.iv.sup() >= lo && v.iv.inf() <= hi {
        return Ok(());
    }
    let w = written.trim();
    let bare = w.parse::<f64>().is_ok();
    let deg = v.f.to_degrees();
    let as_deg = w.parse::<f64>().map(f64::to_radians).ok();
    let hint = match as_deg {
        Some(r) if bare && r >= lo && r <= hi => format!("; write {w}deg for degrees"),
        _ => String::new(),
    };
    let value = if bare {
        format!(
            "{w} rad = {} deg",
            report::format_sig(deg, 3, report::Round::Nearest)
        )
    } else {
        w.to_string()
    };
    Err(InputError::new(
        "--pose",
        format!("{label}: {value} is not a plausible angle (expected {range}){hint}"),
    ))
}

/// Largest accepted `--edges` (12 edges × N float solves).
const MAX_EDGES: usize = 100_000;

fn parse_pose(robot: &Robot, text: &str) -> Result<Vec<Real>, InputError> {
    let labels = robot.pose_labels();
    let kinds: Vec<Kind> = robot.pose_is_angle().into_iter().map(Kind::of).collect();
    let names = labels.join(",");
    let items: Vec<&str> = text.split(',').collect();
    let v = parse_list(text, &kinds).map_err(|e| {
        InputError::new(
            "--pose",
            match e {
                ListError::Empty => format!("empty value; expected {names}"),
                ListError::Count { expected, found } => {
                    format!("expected {expected} comma-separated values ({names}), got {found}")
                }
                ListError::Item { position, source } => {
                    format!("coordinate {position} ({}): {source}", labels[position - 1])
                }
            },
        )
    })?;
    for k in 0..kinds.len() {
        if kinds[k] == Kind::Angle {
            check_angle(labels[k], items[k], v[k])?;
        }
    }
    Ok(v)
}

/// ε: one value for every joint or one per joint, each positive.
fn parse_eps(robot: &Robot, text: &str) -> Result<Vec<Real>, InputError> {
    let kinds: Vec<Kind> = robot.joint_is_angle().into_iter().map(Kind::of).collect();
    let n = kinds.len();
    let items: Vec<&str> = text.split(',').collect();
    let positive = |r: Real, item: &str| {
        if r.iv.sup() <= 0.0 {
            Err(format!("must be positive, got {}", item.trim()))
        } else if !(r.iv.inf() > 0.0 && r.f > 0.0) {
            Err(format!("is too small, got {}", item.trim()))
        } else {
            Ok(r)
        }
    };
    let err = |m: String| InputError::new("--eps", m);
    if items.len() == 1 && kinds.iter().all(|k| *k == kinds[0]) {
        let r = parse_quantity(text, kinds[0]).map_err(|e| err(e.to_string()))?;
        let r = positive(r, text).map_err(err)?;
        return Ok(vec![r; n]);
    }
    let v = parse_list(text, &kinds).map_err(|e| {
        err(match e {
            ListError::Count { found, .. } => {
                format!("expected 1 or {n} comma-separated values, got {found}")
            }
            ListError::Item { position, source } => format!("joint {position}: {source}"),
            ListError::Empty => "empty value".to_string(),
        })
    })?;
    let mut out = v.clone();
    for k in 0..n {
        out[k] = positive(v[k], items[k]).map_err(|m| err(format!("joint {}: {m}", k + 1)))?;
    }
    Ok(out)
}

/// A plain finite number satisfying `ok`.
fn parse_number(
    text: &str,
    arg: &'static str,
    what: &str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, InputError> {
    let t = text.trim();
    match t.parse::<f64>() {
        Ok(x) if x.is_finite() && ok(x) => Ok(x),
        _ => Err(InputError::new(arg, format!("must be {what}, got {t:?}"))),
    }
}

/// A positive integer at most `max`.
fn parse_count(text: &str, arg: &'static str, max: usize) -> Result<usize, InputError> {
    let t = text.trim();
    match t.parse::<usize>() {
        Ok(n) if n >= 1 && n <= max => Ok(n),
        Ok(n) if n > max => Err(InputError::new(
            arg,
            format!("must be at most {max}, got {n}"),
        )),
        _ => Err(InputError::new(
            arg,
            format!("must be a positive integer, got {t:?}"),
        )),
    }
}

/// A positive duration: `30s`, `500ms`, `2min`, `1h`, or a bare number of seconds.
fn parse_duration(text: &str) -> Result<Duration, InputError> {
    let t = text.trim();
    let bad = || {
        InputError::new(
            "--max-time",
            format!("must be a positive duration such as 30s, 500ms or 2min, got {t:?}"),
        )
    };
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-')))
        .unwrap_or(t.len());
    let (num, unit) = (&t[..split], t[split..].trim());
    let scale = match unit {
        "" | "s" => 1.0,
        "ms" => 1e-3,
        "min" => 60.0,
        "h" => 3600.0,
        _ => return Err(bad()),
    };
    let x: f64 = num.parse().map_err(|_| bad())?;
    let secs = x * scale;
    if !(secs.is_finite() && secs > 0.0) {
        return Err(bad());
    }
    Duration::try_from_secs_f64(secs).map_err(|_| bad())
}

/// What a run established.
enum Outcome {
    /// Every measure certified.
    Certified,
    /// Something is not certified (or a budget ran out): why, in one line.
    NotCertified(String),
    /// `check`: some requirement is proved violated (exit 1): which, in one line.
    Violated(String),
    /// `check`: none violated, some undecided (exit 3): which and why, in one line.
    Undecided(String),
}

/// Why a run failed.
enum Failure {
    /// Invalid input.
    Input(InputError),
    /// A bug or an I/O failure other than a closed pipe.
    Internal(String),
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Failure {
        Failure::Input(e)
    }
}

fn run(cli: Cli) -> Result<Outcome, Failure> {
    match cli.command {
        Command::Pose(args) => run_pose(&args),
        Command::Robots { what } => run_robots(&what),
        Command::Map(args) => cli_map::run_map(&args),
        Command::Merge(args) => cli_map::run_merge(&args),
        Command::Region(args) => cli_worst::run_region(&args),
        Command::Path(args) => cli_worst::run_path(&args),
        Command::Check(args) => cli_check::run_check(&args),
    }
}

/// `robots list` / `robots show NAME`.
fn run_robots(what: &RobotsCommand) -> Result<Outcome, Failure> {
    use robacc_verify::design::{builtin, Design, BUILTIN};
    let text = match what {
        RobotsCommand::List => BUILTIN
            .iter()
            .map(|(name, about, _)| format!("{name:<12} {about}\n"))
            .collect(),
        RobotsCommand::Show { name } => {
            let file = builtin(name.trim()).ok_or_else(|| {
                let known: Vec<&str> = BUILTIN.iter().map(|b| b.0).collect();
                InputError::new(
                    "NAME",
                    format!("unknown robot '{name}' (known: {})", known.join(", ")),
                )
            })?;
            let d = Design::from_toml_str(file)
                .map_err(|e| Failure::Internal(format!("built-in design {name}: {e}")))?;
            d.to_toml_string()
        }
    };
    write_stdout(&text)?;
    Ok(Outcome::Certified)
}

fn run_pose(args: &PoseArgs) -> Result<Outcome, Failure> {
    let cfg = PoseConfig::from_args(args)?;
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
        Format::Table => report::table_with(&report, cfg.digits),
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

/// Writes the report; a closed pipe (`| head`) is not an error.
fn write_stdout(text: &str) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => Err(Failure::Internal(format!(
            "cannot write the report to stdout: {e}"
        ))),
        _ => Ok(()),
    }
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

/// One line on stderr, prefixed with the program name (a failing stderr is ignored).
fn say(line: &str) {
    let _ = writeln!(io::stderr(), "robacc-verify: {}", line.replace('\n', " "));
}

fn main() -> ExitCode {
    // A panic is a bug: report it in one line and exit 1 (no backtrace noise for users).
    std::panic::set_hook(Box::new(|info| {
        let payload = info.payload();
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown cause".to_string());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        say(&format!(
            "internal error (a bug, please report it): {msg}{at}"
        ));
    }));
    let cli = Cli::parse();
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(cli)));
    match result {
        Ok(Ok(Outcome::Certified)) => ExitCode::SUCCESS,
        Ok(Ok(Outcome::NotCertified(why))) => {
            say(&format!("not certified: {why}"));
            ExitCode::from(3)
        }
        Ok(Ok(Outcome::Violated(why))) => {
            say(&format!("violated: {why}"));
            ExitCode::from(1)
        }
        Ok(Ok(Outcome::Undecided(why))) => {
            say(&format!("undecided: {why}"));
            ExitCode::from(3)
        }
        Ok(Err(Failure::Input(e))) => {
            say(&format!("error: {e}"));
            ExitCode::from(2)
        }
        Ok(Err(Failure::Internal(e))) => {
            say(&format!("internal error: {e}"));
            ExitCode::from(1)
        }
        Err(_) => ExitCode::from(1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations() {
        assert_eq!(parse_duration("30s").unwrap(), Duration::from_secs(30));
        assert_eq!(parse_duration("500ms").unwrap(), Duration::from_millis(500));
        assert_eq!(parse_duration("2min").unwrap(), Duration::from_secs(120));
        assert_eq!(parse_duration("1.5").unwrap(), Duration::from_millis(1500));
        for bad in ["", "0", "-1s", "nan", "inf", "1e400s", "5 parsecs", "s"] {
            let e = parse_duration(bad).unwrap_err();
            assert_eq!(e.arg, "--max-time", "{bad:?}");
        }
    }

    #[test]
    fn counts_and_numbers() {
        assert_eq!(parse_count("12", "--edges", 100).unwrap(), 12);
        assert!(parse_count("0", "--edges", 100).is_err());
        assert!(parse_count("101", "--edges", 100).is_err());
        assert!(parse_count("-3", "--edges", 100).is_err());
        let tol = |t: &str| parse_number(t, "--tol", "in (0, 1)", |x| x > 0.0 && x < 1.0);
        assert_eq!(tol("1e-9").unwrap(), 1e-9);
        for bad in ["0", "1", "NaN", "inf", "-1e-6", "x"] {
            assert_eq!(
                tol(bad).unwrap_err().to_string(),
                format!("--tol: must be in (0, 1), got {bad:?}")
            );
        }
    }

    #[test]
    fn the_command_line_is_well_formed() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
