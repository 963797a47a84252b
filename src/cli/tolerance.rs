//! `robacc-verify tolerance`: the largest scale of the error sources that meets a design's
//! requirements, as a certified bracket ([`robacc_verify::study::tolerance`]).

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use robacc_verify::design::Design;
use robacc_verify::output::table;
use robacc_verify::solve::sources::ScaleWhat;
use robacc_verify::study::tolerance::{tolerance_bracket, with_eps_ratio, ScaleError};

use super::args::{parse_number, Format, InputError};
use super::{write_stdout, Failure, Outcome};

pub const TOLERANCE_ABOUT: &str = "\
The inverse question: the largest scale factor s of the error sources (--scale: the
actuator errors eps, the design's geometric tolerances, its joint clearances, or all of
them) such that the certified upper bounds meet every [[requirement]] of the design file
(targets given as `poses`), as a certified bracket [s_ok, s_fail]: at s_ok every
requirement is proved to hold, at s_fail a verified lower bound (attained at a reported
point of all the sources) proves one violated. The sets of sources are nested in s, so the
largest admissible scale lies in the bracket; it is narrowed by bisection to --rel.
--ratio r1,r2,r3 allocates eps per joint in that ratio (eps_i = r_i * eps_1 of the
design) and scales it (--scale eps is implied): the answer is the largest eps per joint.";

/// The exit codes of `tolerance` (keep in step with the README).
pub const TOLERANCE_EXIT_CODES: &str = "\
Exit codes:
  0  a bracket [s_ok, s_fail] of the requested relative width was found
  3  no converged bracket (s_ok or s_fail missing, or a scale neither proved nor refuted);
     the partial bracket is printed and stderr says why
  2  invalid input (bad design file, no requirement, a target other than poses, a family
     without tolerance support, bad option); nothing on stdout, one line on stderr
  1  internal error (a bug)";

/// What `--scale` scales.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ScaleArg {
    /// The actuator errors ε.
    Eps,
    /// The geometric tolerances.
    Tolerances,
    /// The joint clearances.
    Clearances,
    /// All of them together.
    All,
}

/// The flags of `tolerance`.
#[derive(Args, Debug)]
pub struct ToleranceArgs {
    /// The design file with [[tolerance]], [[clearance]] and [[requirement]] tables (.toml
    /// or .json; `robot = "3rpr"` for a built-in).
    #[arg(value_name = "FILE")]
    file: PathBuf,

    /// What the scale factor multiplies.
    #[arg(long, value_enum, default_value_t = ScaleArg::All)]
    scale: ScaleArg,

    /// Relative width of the bracket: stop when s_fail - s_ok <= REL * s_ok (0 < REL < 1).
    #[arg(
        long,
        value_name = "REL",
        default_value = "0.01",
        allow_hyphen_values = true
    )]
    rel: String,

    /// Per-joint eps allocation: positive ratios r1,r2,r3 (eps_i = r_i * eps_1); implies
    /// --scale eps.
    #[arg(long, value_name = "R1,R2,R3", allow_hyphen_values = true)]
    ratio: Option<String>,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

pub fn run_tolerance(a: &ToleranceArgs) -> Result<Outcome, Failure> {
    let in_file = |e: &dyn std::fmt::Display| InputError::in_file(&a.file, e);
    let design = Design::load(&a.file).map_err(|e| in_file(&e))?;
    let rel = parse_number(&a.rel, "--rel", "a finite number in (0, 1)", |x| {
        x > 0.0 && x < 1.0
    })?;
    let requirements = design.requirements.clone();
    let robot = robacc_verify::study::gate::robot_of(&design).map_err(|e| in_file(&e))?;
    let mut what = match a.scale {
        ScaleArg::Eps => ScaleWhat::Eps,
        ScaleArg::Tolerances => ScaleWhat::Tolerances,
        ScaleArg::Clearances => ScaleWhat::Clearances,
        ScaleArg::All => ScaleWhat::All,
    };
    let Some(mut base) = robot.sources(&robot.default_eps(), None) else {
        return Err(in_file(&ScaleError::Family(robot.family().to_string())).into());
    };
    if let Some(text) = &a.ratio {
        let r: Result<Vec<f64>, _> = text.split(',').map(|t| t.trim().parse::<f64>()).collect();
        let r = r.map_err(|_| {
            InputError::new(
                "--ratio",
                format!("expected r1,r2,r3 (numbers), got {text:?}"),
            )
        })?;
        base = with_eps_ratio(&base, &r).map_err(|e| InputError::new("--ratio", e))?;
        what = ScaleWhat::Eps;
    }
    let b = tolerance_bracket(&robot, &base, &requirements, what, rel).map_err(|e| match e {
        ScaleError::Ratio(_) => InputError::new("--ratio", e),
        other => in_file(&other),
    })?;
    let text = match a.format {
        Format::Table => table::bracket_table(&b),
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&b)
                .map_err(|e| Failure::Internal(format!("cannot serialise the bracket: {e}")))?;
            s.push('\n');
            s
        }
    };
    write_stdout(&text)?;
    if b.converged {
        Ok(Outcome::Certified)
    } else {
        Ok(Outcome::Undecided(
            b.reason
                .clone()
                .unwrap_or_else(|| "the bracket did not converge".into()),
        ))
    }
}
