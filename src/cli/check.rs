//! `robacc-verify check`: the accuracy gate over [`robacc_verify::study::gate`] and
//! [`robacc_verify::output::junit`].

use std::path::PathBuf;

use clap::Args;

use robacc_verify::design::Design;
use robacc_verify::output::gate::{self as gate_text, reason_text};
use robacc_verify::output::junit;
use robacc_verify::solve::bnb::Options;
use robacc_verify::study::gate::{self, GateOptions, Verdict};

use super::args::{parse_count, parse_duration, Format, InputError};
use super::{write_stdout, Failure, Outcome};

pub const CHECK_ABOUT: &str = "\
Certify every [[requirement]] of a design file and decide it: passed when the certified
upper bound of the measure's maximum over the requirement's poses (a region, a list of
poses, a path or a line) is at most max, violated when a verified lower bound exceeds max
(the violating nominal pose and joint errors are printed), undecided otherwise (the bounds
straddle max, a singularity may be within reach, a budget ran out; the reason is printed).
A built-in robot is checked with a file holding `robot = \"3rpr\"` and the requirements.
The hexapod (six joints) takes region = \"box:x0,x1,y0,y1,z0,z1\" with orientation =
\"phi,theta,sigma\" or theta_max (and sigma), and poses, paths and lines of six coordinates.";

/// The exit codes of `check` (keep in step with the README).
pub const CHECK_EXIT_CODES: &str = "\
Exit codes:
  0  every requirement passed (proved to hold)
  1  some requirement violated (proved: the witness is printed); also an internal error
     (a bug), which stderr says
  3  none violated, some undecided (the reason is printed)
  2  invalid input (bad design file or requirement, unreadable path file, unreachable
     pose, bad option); nothing on stdout, one line on stderr";

/// The flags of `check`.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// The design file with [[requirement]] tables (.toml or .json).
    #[arg(value_name = "FILE")]
    file: PathBuf,

    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,

    /// Also write the results as JUnit XML (one test case per requirement) to this file.
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,

    /// Worker threads. [default: all cores]
    #[arg(long, value_name = "K")]
    threads: Option<String>,

    /// Budget per certificate: boxes per pose and measure (poses), cells per study (regions,
    /// paths). [default: 200000]
    #[arg(long = "max-boxes", value_name = "N", allow_hyphen_values = true)]
    max_boxes: Option<String>,

    /// Budget per certificate: time per pose and measure (poses), per study (regions,
    /// paths), e.g. 30s. [default: 30s]
    #[arg(long = "max-time", value_name = "TIME", allow_hyphen_values = true)]
    max_time: Option<String>,
}

pub fn run_check(a: &CheckArgs) -> Result<Outcome, Failure> {
    let in_file = |e: &dyn std::fmt::Display| InputError::in_file(&a.file, e);
    let design = Design::load(&a.file).map_err(|e| in_file(&e))?;
    if design.requirements.is_empty() {
        return Err(in_file(&"no [[requirement]] tables: nothing to check").into());
    }
    let robot = gate::robot_of(&design).map_err(|e| in_file(&e))?;
    let defaults = Options::default();
    let options = Options {
        max_boxes: match &a.max_boxes {
            Some(t) => parse_count(t, "--max-boxes", usize::MAX)?,
            None => defaults.max_boxes,
        },
        max_time: match &a.max_time {
            Some(t) => parse_duration(t)?,
            None => defaults.max_time,
        },
        ..defaults
    };
    let threads = a
        .threads
        .as_deref()
        .map(|t| parse_count(t, "--threads", 4096))
        .transpose()?;
    let opts = GateOptions { options };
    let run = || gate::check(&robot, &design.requirements, &opts);
    let result = match threads {
        Some(k) => rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .map_err(|e| Failure::Internal(format!("cannot start {k} threads: {e}")))?
            .install(run),
        None => run(),
    };
    let report = result.map_err(|e| in_file(&e))?;
    let text = match a.format {
        Format::Table => junit::summary(&report),
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&gate_text::json(&report))
                .map_err(|e| Failure::Internal(format!("cannot serialise the report: {e}")))?;
            s.push('\n');
            s
        }
    };
    if let Some(path) = &a.junit {
        std::fs::write(path, junit::junit(&report)).map_err(|e| {
            InputError::new("--junit", format!("cannot write {}: {e}", path.display()))
        })?;
    }
    write_stdout(&text)?;
    let first = |v: Verdict| {
        report
            .results
            .iter()
            .find(|r| r.verdict == v)
            .map(|r| {
                format!(
                    "requirement \"{}\": {}",
                    r.requirement.name,
                    reason_text(&report, r)
                        .as_deref()
                        .unwrap_or("no reason given")
                )
            })
            .unwrap_or_default()
    };
    let (_, v, u) = report.counts();
    Ok(match report.verdict() {
        Verdict::Passed => Outcome::Certified,
        Verdict::Violated => Outcome::Violated(format!(
            "{v} requirement{} violated; {}",
            if v == 1 { "" } else { "s" },
            first(Verdict::Violated)
        )),
        Verdict::Undecided => Outcome::Undecided(format!(
            "{u} requirement{} undecided; {}",
            if u == 1 { "" } else { "s" },
            first(Verdict::Undecided)
        )),
    })
}
