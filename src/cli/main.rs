//! `robacc-verify`: the command line over the `robacc_verify` library.
//!
//! One file a subcommand (`pose`, `robots`, `map` and `merge`, `region` and `path`,
//! `check`); `args` holds what they share (the argument errors and number parsers). Each
//! subcommand's arguments are handled in two stages: a clap struct mirrors the flags as
//! written, and a validation step turns them into a library request (every problem is an
//! [`InputError`] naming its argument). [`run`] dispatches; `main` maps the outcome to the
//! exit code in one `match`.

use std::io::{self, Write};
use std::process::ExitCode;

use clap::{Command as ClapCommand, CommandFactory, FromArgMatches, Parser, Subcommand};

mod args;
mod check;
mod map;
mod pose;
mod robots;
mod tolerance;
mod worst;

use args::InputError;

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
    #[command(long_about = pose::POSE_ABOUT, after_help = EXIT_CODES)]
    Pose(pose::PoseArgs),
    /// The built-in robots: `robots list`, `robots show NAME` (prints its design file).
    Robots {
        #[command(subcommand)]
        what: robots::RobotsCommand,
    },
    /// Certified accuracy map of a workspace (a grid of poses).
    #[command(long_about = map::MAP_ABOUT, after_help = EXIT_CODES)]
    Map(Box<map::MapArgs>),
    /// Join the shards of a map (`map --shard K/N`) into one map and its plots.
    Merge(map::MergeArgs),
    /// Certified worst case over a whole region of nominal poses.
    #[command(long_about = worst::REGION_ABOUT, after_help = EXIT_CODES)]
    Region(Box<worst::RegionArgs>),
    /// Certified worst case along a continuous path of nominal poses.
    #[command(long_about = worst::PATH_ABOUT, after_help = EXIT_CODES)]
    Path(Box<worst::PathArgs>),
    /// The accuracy gate: certify and decide the [[requirement]]s of a design file.
    #[command(long_about = check::CHECK_ABOUT, after_help = check::CHECK_EXIT_CODES)]
    Check(check::CheckArgs),
    /// The largest scale of the error sources that meets the requirements (certified bracket).
    #[command(long_about = tolerance::TOLERANCE_ABOUT, after_help = tolerance::TOLERANCE_EXIT_CODES)]
    Tolerance(tolerance::ToleranceArgs),
}

/// The width `--help` is laid out for (clap is built without its `wrap_help` feature).
const HELP_WIDTH: usize = 100;

/// `text` broken at spaces into lines of at most `width` characters (a longer word, or
/// `[default: x]`, stays whole); line breaks already in it are kept.
fn wrap_text(text: &str, width: usize) -> String {
    // `[default: x]` stays on one line.
    let text = text.replace("[default: ", "[default:\u{a0}");
    let mut out = Vec::new();
    for line in text.lines() {
        let mut cur = String::new();
        for word in line.split(' ').filter(|w| !w.is_empty()) {
            if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > width {
                out.push(std::mem::take(&mut cur));
            }
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(word);
        }
        out.push(cur);
    }
    out.join("\n").replace('\u{a0}', " ")
}

/// `cmd` and its subcommands with every argument's help wrapped to fit `width` columns: the
/// long help (`--help`) is indented by 10 columns, the short one (`-h`) starts after the
/// widest flag.
fn wrapped(cmd: ClapCommand, width: usize) -> ClapCommand {
    let flag_width = cmd
        .get_arguments()
        .map(|a| {
            let names = a.get_long().map_or(0, |l| l.len() + 2) + 4;
            let value = a
                .get_value_names()
                .map_or(0, |v| v.iter().map(|n| n.len() + 3).sum());
            6 + names + value
        })
        .max()
        .unwrap_or(0);
    let short_width = width.saturating_sub(flag_width + 2).max(40);
    let cmd = cmd.mut_args(|a| {
        // `-h` appends ` [default: …]` and ` [possible values: …]` to the last line: when they
        // would not fit, they go on a line of their own.
        let defaults: Vec<String> = a
            .get_default_values()
            .iter()
            .map(|v| v.to_string_lossy().into_owned())
            .collect();
        let values: Vec<String> = a
            .get_possible_values()
            .iter()
            .map(|v| v.get_name().to_string())
            .collect();
        let mut suffix = 0;
        if !defaults.is_empty() {
            suffix += " [default: ]".len() + defaults.join(", ").len();
        }
        if !values.is_empty() {
            suffix += " [possible values: ]".len() + values.join(", ").len();
        }
        let help = a.get_help().map(|h| {
            let mut t = wrap_text(&h.to_string(), short_width);
            let last = t.rsplit('\n').next().map_or(0, |l| l.chars().count());
            if a.get_action().takes_values() && suffix > 0 && last + suffix > short_width {
                t.push('\n');
            }
            t
        });
        let long = a
            .get_long_help()
            .or(a.get_help())
            .map(|h| wrap_text(&h.to_string(), width - 10));
        let a = match help {
            Some(h) => a.help(h),
            None => a,
        };
        match long {
            Some(h) => a.long_help(h),
            None => a,
        }
    });
    let names: Vec<String> = cmd
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect();
    names
        .iter()
        .fold(cmd, |cmd, n| cmd.mut_subcommand(n, |c| wrapped(c, width)))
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
        Command::Pose(args) => pose::run_pose(&args),
        Command::Robots { what } => robots::run_robots(&what),
        Command::Map(args) => map::run_map(&args),
        Command::Merge(args) => map::run_merge(&args),
        Command::Region(args) => worst::run_region(&args),
        Command::Path(args) => worst::run_path(&args),
        Command::Check(args) => check::run_check(&args),
        Command::Tolerance(args) => tolerance::run_tolerance(&args),
    }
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
    let cli = match Cli::from_arg_matches(&wrapped(Cli::command(), HELP_WIDTH).get_matches()) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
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
    fn the_command_line_is_well_formed() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
        wrapped(Cli::command(), HELP_WIDTH).debug_assert();
    }
}
