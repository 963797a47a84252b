//! `robacc-verify map` and `robacc-verify merge`: drive [`robacc_verify::study::map`] and
//! [`robacc_verify::output`].

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::Args;

use robacc_verify::arith::quantity::{parse_quantity, Kind};
use robacc_verify::certify::robots::{Robot, RobotError};
use robacc_verify::output::journal::{self, Journal};
use robacc_verify::output::{self, plot::deg_text, OutputError};
use robacc_verify::sets::Region;
use robacc_verify::solve::bnb::Options;
use robacc_verify::study::map::{self, Domain, Map, MapError, MapSpec, RunOptions, Shard};

use super::args::{parse_count, parse_duration, parse_eps, parse_number, InputError, MethodArg};
use super::{Failure, Outcome};

pub const MAP_ABOUT: &str = "\
Certify the worst-case accuracy at every node of a grid over a workspace region (planar
robots: --region and --phi) or a Tilt-and-Torsion polar grid (spherical robots such as
agile-eye: --sigma and --theta-max, phi over [0, 360)); not for the hexapod (six joints).
Writes DIR/nodes.csv (one row per node, SI units), DIR/map.json (parameters, summary,
reproducing command) and a PNG and SVG heat map per measure and layer. Finished nodes are
journaled in DIR/journal/ as they complete: after an interruption (Ctrl-C, a kill),
--resume completes the map without recomputing them. --shard K/N computes a deterministic
part; `robacc-verify merge` joins the parts. A design file's [[tolerance]] and [[clearance]]
tables (planar families) are taken: every node is certified over the actuator box × the
tolerance box × the clearance disks (--no-tolerances: the actuators alone).";

/// The flags of `map`.
#[derive(Args, Debug)]
pub struct MapArgs {
    /// Robot: a built-in name (3rpr, 3prr, agile-eye; see `robots list`) or a design file
    /// (a path ending in .toml or .json) of a planar or spherical family. The hexapod (six
    /// joints) has no map: use `pose`, or `check` with a list of poses.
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

    /// Planar region: disk:R[@x,y], box:x0,x1,y0,y1 or polygon:x,y;x,y;... (lengths with
    /// units, bare = m).
    #[arg(long, value_name = "REGION", allow_hyphen_values = true)]
    region: Option<String>,

    /// Planar orientations, a list: one map layer each (e.g. 0deg,10deg; a range a..b is for
    /// `region`). [default: 0deg]
    #[arg(long, value_name = "ANGLES", allow_hyphen_values = true)]
    phi: Option<String>,

    /// Spherical robots: torsions sigma, a list: one polar map each (e.g. 0deg,30deg,60deg;
    /// a range a..b is for `region`).
    #[arg(long, value_name = "ANGLES", allow_hyphen_values = true)]
    sigma: Option<String>,

    /// Spherical robots: largest tilt theta of the polar grid. [default: 90deg]
    #[arg(long = "theta-max", value_name = "ANGLE", allow_hyphen_values = true)]
    theta_max: Option<String>,

    /// Nodes per side (planar) or per polar coordinate (theta and phi).
    #[arg(long, value_name = "N", default_value = "101")]
    grid: String,

    /// Output directory.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,

    /// What to compute at each node.
    #[arg(long, value_enum, default_value_t = MethodArg::Both)]
    method: MethodArg,

    /// Actuator error bound (as for `pose`): one value for every joint or one per joint. A
    /// length for prismatic joints, an angle for revolute ones. [default: the design's eps]
    #[arg(long, value_name = "EPS", allow_hyphen_values = true)]
    eps: Option<String>,

    /// Relative tolerance (0 < tol < 1). [default: 1e-6; 1e-3 over a design's tolerances and
    /// clearances]
    #[arg(long, value_name = "REL", allow_hyphen_values = true)]
    tol: Option<String>,

    /// Ignore the design's [[tolerance]] and [[clearance]] tables: the actuator errors only.
    #[arg(long = "no-tolerances")]
    no_tolerances: bool,

    /// Absolute tolerance on upper - lower (SI), >= 0.
    #[arg(
        long = "abs-tol",
        value_name = "X",
        default_value = "0",
        allow_hyphen_values = true
    )]
    abs_tol: String,

    /// Branch-and-bound budget: boxes per measure and node. [default: 200000] (Over a design's
    /// tolerances the certificate's own budget applies: 64 pieces per measure and node.)
    #[arg(long = "max-boxes", value_name = "N", allow_hyphen_values = true)]
    max_boxes: Option<String>,

    /// Branch-and-bound budget: time per measure and node. [default: 30s]
    #[arg(long = "max-time", value_name = "TIME", allow_hyphen_values = true)]
    max_time: Option<String>,

    /// Also compute the direction diagnostic (certified variation of the direction of
    /// dX/dq_k) at each node, with its maps.
    #[arg(long)]
    direction: bool,

    /// Worker threads. [default: all cores]
    #[arg(long, value_name = "K")]
    threads: Option<String>,

    /// Compute only part K of N (1-based) of the nodes; join the parts with `merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,

    /// Complete an interrupted run in --out (same arguments), reusing its finished nodes.
    #[arg(long)]
    resume: bool,

    /// No progress bar.
    #[arg(long)]
    quiet: bool,

    /// Write nodes.csv and map.json only.
    #[arg(long = "no-plots")]
    no_plots: bool,
}

/// The flags of `merge`.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The output directories of the shards (`map --shard K/N --out DIR`).
    #[arg(required = true, value_name = "DIR")]
    dirs: Vec<PathBuf>,

    /// Output directory of the merged map.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,

    /// Write nodes.csv and map.json only.
    #[arg(long = "no-plots")]
    no_plots: bool,
}

static CANCEL: AtomicBool = AtomicBool::new(false);

/// A list of angles `a,b,...` (the layers of a map); a range `a..b` is refused with what a map
/// takes instead (a range is a region study's).
fn angles(text: &str, arg: &'static str) -> Result<Vec<f64>, InputError> {
    if text.contains("..") {
        return Err(InputError::new(
            arg,
            format!(
                "{:?}: a map takes a list of layers (e.g. 0deg,10deg), one map each; a range \
                 a..b is for `region`, which covers every value from a to b",
                text.trim()
            ),
        ));
    }
    text.split(',')
        .map(|t| {
            parse_quantity(t.trim(), Kind::Angle)
                .map(|r| r.f)
                .map_err(|e| InputError::new(arg, format!("{:?}: {e}", t.trim())))
        })
        .collect()
}

/// Whether the map is certified over the design's tolerances and clearances.
fn uses_sources(a: &MapArgs, robot: &Robot) -> bool {
    !a.no_tolerances && robot.has_tolerances()
}

/// `--tol` as given, or its default (1e-6; 1e-3 over all sources, as for `pose`).
fn tol_text(a: &MapArgs, sources: bool) -> String {
    a.tol
        .clone()
        .unwrap_or_else(|| if sources { "1e-3" } else { "1e-6" }.to_string())
}

/// The canonical command (flags in a fixed order, as written, `--tol` with its default;
/// without --out, --threads, --shard, --resume, --quiet, --no-plots).
fn command(a: &MapArgs, sources: bool) -> String {
    let mut c = vec![
        "robacc-verify map".to_string(),
        format!("--robot {}", a.robot.trim()),
    ];
    let mut opt = |flag: &str, v: &Option<String>| {
        if let Some(v) = v {
            c.push(format!("{flag} '{}'", v.trim()));
        }
    };
    opt("--working-mode", &a.working_mode);
    opt("--region", &a.region);
    opt("--phi", &a.phi);
    opt("--sigma", &a.sigma);
    opt("--theta-max", &a.theta_max);
    opt("--grid", &Some(a.grid.clone()));
    opt("--eps", &a.eps);
    opt("--tol", &Some(tol_text(a, sources)));
    opt("--abs-tol", &Some(a.abs_tol.clone()));
    opt("--max-boxes", &a.max_boxes);
    opt("--max-time", &a.max_time);
    let m = match a.method {
        MethodArg::Corners => "corners",
        MethodArg::Certify => "certify",
        MethodArg::Both => "both",
    };
    c.push(format!("--method {m}"));
    if a.direction {
        c.push("--direction".into());
    }
    if a.no_tolerances {
        c.push("--no-tolerances".into());
    }
    c.join(" ")
}

/// The robot, a built-in name or a design file (without its tolerances and clearances with
/// `--no-tolerances`); a map is for the 3-DOF families (planar and spherical), so a robot with
/// another number of joints is refused here, before anything.
fn robot_of(name: &str, mode: Option<&str>, no_tolerances: bool) -> Result<Robot, InputError> {
    let robot = Robot::resolve(name.trim(), mode).map_err(|e| {
        let arg = match e {
            RobotError::WorkingMode(_) | RobotError::NoWorkingModes(_) => "--working-mode",
            _ => "--robot",
        };
        InputError::new(arg, e)
    })?;
    let robot = if no_tolerances {
        robot.with_tolerances(None)
    } else {
        robot
    };
    if robot.dof() != 3 {
        return Err(InputError::new(
            "--robot",
            format!(
                "robot {} ({}) has {} joints: maps are for the planar and spherical (3-DOF) \
                 families; for it use `pose`, or `check` with a list of poses",
                robot.name(),
                robot.family(),
                robot.dof()
            ),
        ));
    }
    Ok(robot)
}

fn spec_of(a: &MapArgs, robot: &Robot) -> Result<MapSpec, InputError> {
    let domain = match (&a.region, &a.sigma) {
        (Some(_), Some(_)) => {
            return Err(InputError::new(
                "--sigma",
                "give --region (planar) or --sigma (spherical), not both",
            ))
        }
        (Some(r), None) => {
            if a.theta_max.is_some() {
                return Err(InputError::new("--theta-max", "applies to --sigma maps"));
            }
            let region = Region::parse(r).map_err(|e| InputError::new("--region", e))?;
            let phi = angles(a.phi.as_deref().unwrap_or("0deg"), "--phi")?;
            Domain::Planar { region, phi }
        }
        (None, Some(s)) => {
            if a.phi.is_some() {
                return Err(InputError::new(
                    "--phi",
                    "a polar map runs over phi in [0, 360): give --sigma and --theta-max",
                ));
            }
            let sigma = angles(s, "--sigma")?;
            let theta_max = match &a.theta_max {
                Some(t) => {
                    parse_quantity(t.trim(), Kind::Angle)
                        .map_err(|e| InputError::new("--theta-max", e))?
                        .f
                }
                None => 90f64.to_radians(),
            };
            Domain::Polar { theta_max, sigma }
        }
        (None, None) => {
            return Err(InputError::new(
                "--region",
                "give --region (planar robots) or --sigma (spherical robots)",
            ))
        }
    };
    let grid = parse_count(&a.grid, "--grid", map::MAX_GRID)?;
    let eps = match &a.eps {
        Some(t) => parse_eps(robot, t)?,
        None => robot.default_eps(),
    };
    let eps: [robacc_verify::Real; 3] = eps.try_into().map_err(|_| {
        InputError::new(
            "--robot",
            format!(
                "robot {} has {} degrees of freedom: maps are for the planar and spherical \
                 (3-DOF) families",
                robot.name(),
                robot.dof()
            ),
        )
    })?;
    let defaults = Options::default();
    let sources = uses_sources(a, robot);
    let rel_tol = parse_number(
        &tol_text(a, sources),
        "--tol",
        "a finite number in (0, 1)",
        |x| x > 0.0 && x < 1.0,
    )?;
    let abs_tol = parse_number(&a.abs_tol, "--abs-tol", "a finite number >= 0", |x| {
        x >= 0.0
    })?;
    let max_boxes = match &a.max_boxes {
        Some(t) => parse_count(t, "--max-boxes", usize::MAX)?,
        None => defaults.max_boxes,
    };
    let max_time = match &a.max_time {
        Some(t) => parse_duration(t)?,
        None => defaults.max_time,
    };
    Ok(MapSpec {
        domain,
        grid,
        eps,
        options: Options {
            rel_tol,
            abs_tol,
            max_boxes,
            max_time,
            direction_diagnostic: a.direction,
            ..defaults
        },
        method: a.method.into(),
        command: command(a, sources),
    })
}

fn map_failure(e: MapError, arg: &'static str) -> Failure {
    match e {
        MapError::Spec(m) | MapError::Robot(m) | MapError::Mismatch(m) => {
            Failure::Input(InputError::new(arg, m))
        }
        e => Failure::Internal(e.to_string()),
    }
}

/// The flag a message starts with (`--grid must be ...`), and the rest.
fn flag_of(m: &str) -> (&'static str, String) {
    for f in [
        "--grid",
        "--phi",
        "--sigma",
        "--theta-max",
        "--region",
        "--method",
        "--direction",
    ] {
        if let Some(rest) = m.strip_prefix(f) {
            return (f, rest.trim_start_matches([' ', ':']).to_string());
        }
    }
    ("--region", m.to_string())
}

fn out_failure(e: OutputError) -> Failure {
    Failure::Internal(e.to_string())
}

/// One line per measure and layer on stdout, and the outcome.
fn finish(m: &Map, dir: &std::path::Path) -> Result<Outcome, Failure> {
    let mut text = String::new();
    if let Some(s) = &m.params.sources {
        text.push_str(&format!(
            "all error sources: actuators, {} tolerances, {} clearances (--no-tolerances: \
             actuators alone)\n",
            s.tolerances.len(),
            s.clearances.len()
        ));
    }
    let lname = m.params.domain().map(|d| d.layer_name()).unwrap_or("layer");
    for s in m.summary() {
        let (f, u) = if s.measure == "position" {
            (1e6, "µm")
        } else {
            (180.0 / std::f64::consts::PI, "deg")
        };
        let up = s
            .upper_max
            .map_or("none".to_string(), |v| format!("{:.6} {u}", v * f));
        text.push_str(&format!(
            "{} {lname}={}deg: {} nodes, {} certified ({:.2}%), {} refused, max upper bound {up}\n",
            s.measure,
            deg_text(s.layer_rad),
            s.nodes,
            s.certified,
            100.0 * s.certified_share,
            s.refused
        ));
    }
    text.push_str(&format!("written to {}\n", dir.display()));
    super::write_stdout(&text)?;
    if m.all_certified() {
        Ok(Outcome::Certified)
    } else {
        let bad = m
            .nodes
            .iter()
            .filter(|r| {
                r.refused.is_some()
                    || r.measures
                        .iter()
                        .any(|c| c.status != robacc_verify::solve::bnb::Status::Certified)
            })
            .count();
        Ok(Outcome::NotCertified(format!(
            "{bad} of {} nodes are not certified in every measure (refused, singular or budget); see {}",
            m.nodes.len(),
            dir.join("map.json").display()
        )))
    }
}

pub fn run_map(a: &MapArgs) -> Result<Outcome, Failure> {
    let robot = robot_of(&a.robot, a.working_mode.as_deref(), a.no_tolerances)?;
    let spec = spec_of(a, &robot)?;
    let threads = a
        .threads
        .as_deref()
        .map(|t| parse_count(t, "--threads", 4096))
        .transpose()?;
    let shard = match &a.shard {
        Some(s) => Shard::parse(s).map_err(|e| InputError::new("--shard", e))?,
        None => Shard::default(),
    };
    // Validate before starting anything (the messages name their flag).
    spec.parameters(&robot).map_err(|e| match e {
        MapError::Robot(m) => Failure::Input(InputError::new("--robot", m)),
        MapError::Spec(m) => {
            let (flag, rest) = flag_of(&m);
            Failure::Input(InputError::new(flag, rest))
        }
        e => map_failure(e, "--out"),
    })?;
    let _ = ctrlc::set_handler(|| CANCEL.store(true, Ordering::SeqCst));
    let show = !a.quiet && std::io::stderr().is_terminal();
    let bar = indicatif::ProgressBar::hidden();
    if show {
        bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} nodes, {rate}, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .with_key(
                "rate",
                |st: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{:.0} nodes/s", st.per_sec());
                },
            )
            .progress_chars("=> "),
        );
    }
    let progress = |p: map::Progress| {
        bar.set_length(p.total as u64);
        bar.set_position(p.done as u64);
    };
    let opts = RunOptions {
        threads,
        shard,
        cancel: Some(&CANCEL),
        progress: Some(&progress),
    };
    let result = spec
        .parameters(&robot)
        .and_then(|params| Journal::open(&a.out, &params, shard, a.resume))
        .and_then(|mut j| map::run_stored(&robot, &spec, &opts, &mut j));
    bar.finish_and_clear();
    let m = match result {
        Ok(m) => m,
        Err(e @ MapError::Interrupted { .. }) => {
            return Ok(Outcome::NotCertified(format!(
                "{e} (partial result in {})",
                journal::journal_dir(&a.out).display()
            )))
        }
        Err(e) => return Err(map_failure(e, if a.resume { "--resume" } else { "--out" })),
    };
    output::write_map(&m, &a.out, !a.no_plots && shard.n == 1).map_err(out_failure)?;
    finish(&m, &a.out)
}

pub fn run_merge(a: &MergeArgs) -> Result<Outcome, Failure> {
    let parts = a
        .dirs
        .iter()
        .map(|d| journal::load(d))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| match e {
            MapError::Io { .. } | MapError::Format { .. } => {
                Failure::Input(InputError::new("DIR", e))
            }
            e => map_failure(e, "DIR"),
        })?;
    let m = map::merge(parts).map_err(|e| map_failure(e, "DIR"))?;
    output::write_map(&m, &a.out, !a.no_plots).map_err(out_failure)?;
    finish(&m, &a.out)
}
