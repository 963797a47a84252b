//! What the subcommands share: the argument error, the output format, `--method`, and the
//! parsers of poses, ε, plain numbers, counts and durations.

use std::fmt;
use std::time::Duration;

use clap::ValueEnum;

use robacc_verify::arith::quantity::{parse_list, parse_quantity, Kind, ListError};
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::Method;
use robacc_verify::output::table;
use robacc_verify::Real;

/// Output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable table (µm, degrees, arcsec).
    Table,
    /// The full report as JSON (SI units).
    Json,
}

/// Invalid input: which argument and what is wrong.
#[derive(Debug)]
pub struct InputError {
    pub arg: &'static str,
    pub message: String,
}

impl InputError {
    pub fn new(arg: &'static str, message: impl fmt::Display) -> InputError {
        InputError {
            arg,
            message: message.to_string(),
        }
    }
}

impl InputError {
    /// An error about an input file: the message as it is when it starts with the file's
    /// path (`gate.toml:36:11: …`), else prefixed with the path (not with `FILE`).
    pub fn in_file(file: &std::path::Path, message: impl fmt::Display) -> InputError {
        let path = file.display().to_string();
        let m = message.to_string();
        InputError {
            arg: "",
            message: if m.starts_with(&path) {
                m
            } else {
                format!("{path}: {m}")
            },
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.arg.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.arg, self.message)
        }
    }
}

/// A plain finite number satisfying `ok`.
pub fn parse_number(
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
pub fn parse_count(text: &str, arg: &'static str, max: usize) -> Result<usize, InputError> {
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
pub fn parse_duration(text: &str) -> Result<Duration, InputError> {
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

/// `--method` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Corner fast path only: certified where the maximum is proved at a corner.
    Corners,
    /// Branch and bound only.
    Certify,
    /// Fast path, branch and bound where the corners are not proved exact, cross-check.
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
            table::format_sig(deg, 3, table::Round::Nearest)
        )
    } else {
        w.to_string()
    };
    Err(InputError::new(
        "--pose",
        format!("{label}: {value} is not a plausible angle (expected {range}){hint}"),
    ))
}

pub fn parse_pose(robot: &Robot, text: &str) -> Result<Vec<Real>, InputError> {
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
pub fn parse_eps(robot: &Robot, text: &str) -> Result<Vec<Real>, InputError> {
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
}
