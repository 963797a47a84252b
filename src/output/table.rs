//! Human-readable reports of a [`PoseReport`]. Library code never prints: every function
//! here returns a `String`, and the binary decides where it goes.
//!
//! Units: positions in µm, angles in degrees and seconds of arc, pose lengths in mm. Certified
//! bounds are converted with outward-rounded interval arithmetic and printed with directed
//! decimal rounding (a printed lower bound is never above the proved one, a printed upper bound
//! never below), to the digits the gap between them justifies (3 to 12
//! significant digits, or as asked). Corner values are float estimates and are printed to the
//! nearest digit. Every line fits 100 columns.

use std::fmt::Write as _;
use std::time::Duration;

use crate::arith::interval::Interval;
use crate::certify::{Agreement, MeasureReport, Method, PoseReport};
use crate::solve::bnb::Status;

/// The most significant digits the table shows by default (enough that a relative gap of
/// 1e-9 shows in the digits); fewer when the gap does not justify them.
pub(crate) const BOUND_DIGITS: usize = 12;

/// Significant digits of pose, ε and joint values in the header.
const INPUT_DIGITS: usize = 10;

/// Which way a printed decimal may differ from the double it shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Round {
    /// The printed decimal is `≤` the value (for lower bounds).
    Down,
    /// The printed decimal is `≥` the value (for upper bounds).
    Up,
    /// The nearest decimal (for estimates).
    Nearest,
}

/// `x` to `digits` significant digits (trailing zeros dropped), rounded as `round` says.
/// Plain notation for magnitudes in `[1e-5, 1e10)`, scientific notation otherwise.
pub fn format_sig(x: f64, digits: usize, round: Round) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = digits.clamp(1, 17);
    let s = format!("{:.*e}", digits - 1, x);
    let (mant, exp) = s.split_once('e').expect("`{:e}` has an exponent");
    let neg = mant.starts_with('-');
    let mut m: u64 = mant
        .chars()
        .filter(char::is_ascii_digit)
        .collect::<String>()
        .parse()
        .expect("at most 17 digits");
    let e10 = exp.parse::<i32>().expect("integer exponent") - (digits as i32 - 1);
    // The printed decimal is ±m·10^e10; compare it with x exactly through its enclosure.
    let decimal =
        |m: u64| Interval::from_decimal(&format!("{}{m}e{e10}", if neg { "-" } else { "" }));
    match round {
        Round::Down if decimal(m).is_none_or(|d| d.sup() > x) => {
            if neg {
                m += 1
            } else {
                m -= 1
            }
        }
        Round::Up if decimal(m).is_none_or(|d| d.inf() < x) => {
            if neg {
                m -= 1
            } else {
                m += 1
            }
        }
        _ => {}
    }
    decimal_text(neg, m, e10)
}

/// The text of `±m·10^e10`.
fn decimal_text(neg: bool, m: u64, e10: i32) -> String {
    if m == 0 {
        return "0".into();
    }
    let d = m.to_string();
    let n = d.len() as i32;
    let lead = e10 + n - 1;
    let body = if (-5..10).contains(&lead) {
        if e10 >= 0 {
            format!("{d}{}", "0".repeat(e10 as usize))
        } else {
            let point = n + e10;
            let s = if point > 0 {
                format!("{}.{}", &d[..point as usize], &d[point as usize..])
            } else {
                format!("0.{}{d}", "0".repeat((-point) as usize))
            };
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        }
    } else {
        let (h, t) = d.split_at(1);
        let t = t.trim_end_matches('0');
        if t.is_empty() {
            format!("{h}e{lead}")
        } else {
            format!("{h}.{t}e{lead}")
        }
    };
    if neg {
        format!("-{body}")
    } else {
        body
    }
}

/// A display unit: name and the enclosure of its factor from SI.
#[derive(Clone, Copy)]
struct DisplayUnit {
    name: &'static str,
    per_si: Interval,
}

fn micrometres() -> DisplayUnit {
    DisplayUnit {
        name: "µm",
        per_si: Interval::point(1e6),
    }
}
fn millimetres() -> DisplayUnit {
    DisplayUnit {
        name: "mm",
        per_si: Interval::point(1e3),
    }
}
fn degrees() -> DisplayUnit {
    DisplayUnit {
        name: "deg",
        per_si: Interval::point(180.0) / Interval::PI,
    }
}
fn arcseconds() -> DisplayUnit {
    DisplayUnit {
        name: "arcsec",
        per_si: Interval::point(648_000.0) / Interval::PI,
    }
}

impl DisplayUnit {
    /// An SI value in this unit, printed rounded as `round` says (the conversion is
    /// outward rounded, so directed rounding holds for the exact converted value).
    fn show(self, si: f64, digits: usize, round: Round) -> String {
        let v = Interval::point(si) * self.per_si;
        let x = match round {
            Round::Down => v.inf(),
            Round::Up => v.sup(),
            Round::Nearest => si * self.per_si.mid(),
        };
        format_sig(x, digits, round)
    }
}

/// The display units of a measure: µm for positions, degrees then arcsec for angles.
fn units_of(m: &MeasureReport) -> Vec<DisplayUnit> {
    if m.key == "position" {
        vec![micrometres()]
    } else {
        vec![degrees(), arcseconds()]
    }
}

/// `+-0` corner signs as `(+,-,0)`.
fn signs_text(signs: &str) -> String {
    let v: Vec<String> = signs.chars().map(String::from).collect();
    format!("({})", v.join(","))
}

/// Joint offsets in units of ε: `(+1,-1,+0.37)`.
fn offsets_in_eps(offset: &[f64], eps: &[f64]) -> String {
    let v: Vec<String> = offset
        .iter()
        .zip(eps)
        .map(|(t, e)| {
            let r = t / e;
            if (r - r.round()).abs() <= 1e-9 {
                let k = r.round();
                if k == 0.0 {
                    "0".to_string()
                } else {
                    format!("{k:+}")
                }
            } else {
                let s = format!("{r:+.3}");
                s.trim_end_matches('0').to_string()
            }
        })
        .collect();
    format!("({})", v.join(","))
}

fn duration_text(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 1.0 {
        format!("{:.3} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

fn status_text(s: Status) -> &'static str {
    match s {
        Status::Certified => "certified",
        Status::NotCertified => "NOT certified",
        Status::BudgetExhausted => "budget exhausted",
    }
}

/// Left-aligned columns separated by two spaces (widths in characters, so `µ` counts one).
fn grid(rows: &[Vec<String>]) -> String {
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let width: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for r in rows {
        let mut line = String::new();
        for (c, cell) in r.iter().enumerate() {
            line.push_str(cell);
            line.extend(std::iter::repeat_n(
                ' ',
                width[c] - cell.chars().count() + 2,
            ));
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// A value of the pose or of a joint in user units: mm or degrees.
fn user_value(si: f64, is_angle: bool) -> String {
    if is_angle {
        format!("{}°", degrees().show(si, INPUT_DIGITS, Round::Nearest))
    } else {
        format!(
            "{} mm",
            millimetres().show(si, INPUT_DIGITS, Round::Nearest)
        )
    }
}

/// ε of one joint: µm for prismatic joints; rad, degrees and arcsec for revolute ones.
fn eps_text(si: f64, is_angle: bool) -> String {
    if is_angle {
        format!(
            "{} rad = {}° = {} arcsec",
            format_sig(si, INPUT_DIGITS, Round::Nearest),
            degrees().show(si, INPUT_DIGITS, Round::Nearest),
            arcseconds().show(si, INPUT_DIGITS, Round::Nearest)
        )
    } else {
        format!(
            "{} µm",
            micrometres().show(si, INPUT_DIGITS, Round::Nearest)
        )
    }
}

/// Width the table keeps to (every line of [`table`] is at most this many characters with
/// up to 12 significant digits).
pub(crate) const WIDTH: usize = 100;

/// The default number of significant digits of a measure's bounds: enough that the printed
/// lower and upper bounds differ in the last digit or two (`⌈−log₁₀ rel_gap⌉ + 1`), at least
/// 3 and at most [`BOUND_DIGITS`].
pub(crate) fn justified_digits(m: &MeasureReport) -> usize {
    match (m.lower, m.upper) {
        (Some(l), Some(u)) if u > 0.0 && u >= l => {
            let rel = (u - l) / u;
            if rel <= 0.0 {
                BOUND_DIGITS
            } else {
                let d = (-rel.log10()).ceil() + 1.0;
                (d.max(3.0) as usize).min(BOUND_DIGITS)
            }
        }
        _ => 6,
    }
}

/// The bound rows of one measure, one per display unit: label with unit, lower, upper,
/// relative gap, status, boxes, time (the rows after the first repeat the bounds only).
fn bound_rows(m: &MeasureReport, digits: usize) -> Vec<Vec<String>> {
    let dash = || "–".to_string();
    let mut rows = Vec::new();
    for (i, u) in units_of(m).into_iter().enumerate() {
        let lower = m
            .lower
            .map_or_else(dash, |l| u.show(l, digits, Round::Down));
        let upper = m.upper.map_or_else(dash, |v| u.show(v, digits, Round::Up));
        let label = if i == 0 {
            format!("{} [{}]", m.key, u.name)
        } else {
            format!("  [{}]", u.name)
        };
        if i > 0 {
            rows.push(vec![label, lower, upper]);
            continue;
        }
        let rel_gap = m.rel_gap.map_or_else(dash, |g| format_sig(g, 2, Round::Up));
        let fast = m.stats.boxes == 0 && m.fast_path.verdict == Agreement::CornersExact;
        rows.push(vec![
            label,
            lower,
            upper,
            rel_gap,
            status_text(m.status).to_string(),
            if fast {
                "fast path".to_string()
            } else if m.stats.boxes == 0 {
                dash()
            } else {
                m.stats.boxes.to_string()
            },
            if m.stats.boxes == 0 {
                dash()
            } else {
                duration_text(m.stats.elapsed)
            },
        ]);
    }
    rows
}

/// The corner row of one measure (first display unit): label, float corner value, its corner,
/// the cross-check with the certificate, the witness of the lower bound in units of ε.
fn corner_row(r: &PoseReport, m: &MeasureReport, digits: usize) -> Vec<String> {
    let dash = || "–".to_string();
    let u = units_of(m)[0];
    let corner = m
        .corner
        .as_ref()
        .map_or_else(dash, |c| u.show(c.value, digits, Round::Nearest));
    let check = match (m.fast_path.verdict, m.fast_path.shortfall) {
        (Agreement::CornersUnderestimate, Some(s)) => format!(
            "UNDERESTIMATE by {} {}",
            u.show(s, 3, Round::Nearest),
            u.name
        ),
        (Agreement::CornersUnderestimate, None) => "UNDERESTIMATE".to_string(),
        (Agreement::CornersAgree, _) => "agree".to_string(),
        (Agreement::CornersExact, _) => "exact (proved)".to_string(),
        (Agreement::Undecided, _) => "undecided (gap too wide)".to_string(),
        (Agreement::Unverified, _) => "unverified".to_string(),
    };
    vec![
        format!("{} [{}]", m.key, u.name),
        corner,
        m.corner
            .as_ref()
            .map_or_else(dash, |c| signs_text(&c.signs)),
        check,
        m.witness
            .as_ref()
            .map_or_else(dash, |w| offsets_in_eps(&w.offset, &r.eps_per_joint)),
    ]
}

/// `text` wrapped at [`WIDTH`] columns (continuation lines indented by `indent` spaces).
fn wrap(text: &str, indent: usize) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let len = line.chars().count();
        if len > 0 && len + 1 + word.chars().count() > WIDTH {
            out.push_str(&line);
            out.push('\n');
            line = " ".repeat(indent);
        } else if len > 0 && !line.chars().all(|c| c == ' ') {
            line.push(' ');
        }
        line.push_str(word);
    }
    out.push_str(&line);
    out.push('\n');
    out
}

/// The human-readable table of one pose, at most 100 columns wide, with the digits the
/// gap between the bounds justifies — see [`table_with`].
pub fn table(report: &PoseReport) -> String {
    table_with(report, None)
}

/// Width left for a header value within 100 columns (the label column is 11 to 14 wide).
const HEAD_VALUE_WIDTH: usize = 86;

/// A header row of comma-separated items in `open … close`, continued on further rows when it
/// would not fit in [`HEAD_VALUE_WIDTH`] (six joints); one row, as before, when it fits.
fn push_wrapped(
    head: &mut Vec<Vec<String>>,
    label: &str,
    items: &[String],
    open: &str,
    close: &str,
) {
    let one = format!("{open}{}{close}", items.join(", "));
    if one.chars().count() <= HEAD_VALUE_WIDTH || items.len() < 2 {
        head.push(vec![label.into(), one]);
        return;
    }
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::from(open);
    for (k, it) in items.iter().enumerate() {
        let last = k + 1 == items.len();
        let piece = if last {
            format!("{it}{close}")
        } else {
            format!("{it},")
        };
        let sep = if cur.chars().count() > open.len() {
            " "
        } else {
            ""
        };
        if cur.chars().count() + sep.len() + piece.chars().count() > HEAD_VALUE_WIDTH
            && cur.chars().count() > open.len()
        {
            lines.push(cur);
            cur = format!("{}{piece}", " ".repeat(open.len()));
        } else {
            cur.push_str(sep);
            cur.push_str(&piece);
        }
    }
    lines.push(cur);
    for (k, l) in lines.into_iter().enumerate() {
        head.push(vec![if k == 0 { label.into() } else { String::new() }, l]);
    }
}

/// The human-readable table of one pose: a header with the robot, working mode, pose (mm and
/// degrees), ε and nominal joints; the certified bounds per measure (one row per display unit,
/// the unit in the row's label), their relative gap, status, boxes and time; the float corner
/// values beside them with their corner, the cross-check and the witness in units of ε; then
/// a line for every measure that is not certified and for an unproved solution branch.
/// `digits` overrides the significant digits of the bounds and corner values (JSON keeps full
/// precision).
pub fn table_with(report: &PoseReport, digits: Option<usize>) -> String {
    let r = report;
    let mut out = String::new();
    let mut head: Vec<Vec<String>> = vec![vec!["robot".into(), r.robot.to_string()]];
    if let Some(w) = &r.working_mode {
        head.push(vec!["working mode".into(), format!("({w})")]);
    }
    let pose: Vec<String> = r
        .pose_labels
        .iter()
        .zip(r.pose_is_angle.iter())
        .map(|(label, is_angle)| {
            let si = r.pose_value(label).unwrap_or(f64::NAN);
            format!("{label} = {}", user_value(si, *is_angle))
        })
        .collect();
    push_wrapped(&mut head, "pose", &pose, "", "");
    let joint_angle = |k: usize| r.joint_is_angle.get(k).copied().unwrap_or(true);
    let same_eps = r.eps_per_joint.iter().all(|e| *e == r.eps);
    let same_kind = r.joint_is_angle.iter().all(|a| *a == joint_angle(0));
    if same_eps && same_kind {
        head.push(vec![
            "ε".into(),
            format!("{} (every joint)", eps_text(r.eps, joint_angle(0))),
        ]);
    } else {
        for (k, e) in r.eps_per_joint.iter().enumerate() {
            head.push(vec![
                if k == 0 { "ε".into() } else { String::new() },
                format!("joint {}: {}", k + 1, eps_text(*e, joint_angle(k))),
            ]);
        }
    }
    if r.q0.is_empty() {
        head.push(vec!["q0".into(), "– (no inverse kinematics)".into()]);
    } else {
        let q0: Vec<String> =
            r.q0.iter()
                .enumerate()
                .map(|(k, q)| user_value(*q, joint_angle(k)))
                .collect();
        push_wrapped(&mut head, "q0", &q0, "(", ")");
    }
    let abs_unit = match r.abs_tol_unit {
        Some("m") => " m (position)",
        Some(_) => " rad (angles)",
        None => " (SI, every measure)",
    };
    head.push(vec![
        "tolerance".into(),
        format!(
            "relative {}, absolute {}{abs_unit}",
            format_sig(r.rel_tol, 6, Round::Nearest),
            format_sig(r.abs_tol, 6, Round::Nearest)
        ),
    ]);
    let method = match r.method {
        Method::Corners => "corners (fast path only: certified where the corner proof succeeds)",
        Method::Certify => "certify (branch and bound only)",
        Method::Both => "both (certificate and corner values, cross-checked)",
    };
    head.push(vec!["method".into(), method.into()]);
    let branch = if r.branch_proved {
        "proved (unique solution branch through the nominal pose)".to_string()
    } else {
        "NOT proved (see below): no bound is claimed".to_string()
    };
    head.push(vec!["branch".into(), branch]);
    out.push_str(&grid(&head));
    out.push('\n');

    let digits_of = |m: &MeasureReport| digits.unwrap_or_else(|| justified_digits(m));
    let mut rows = vec![[
        "certified",
        "lower",
        "upper",
        "rel gap",
        "status",
        "boxes",
        "time",
    ]
    .map(String::from)
    .to_vec()];
    for m in &r.measures {
        rows.extend(bound_rows(m, digits_of(m)));
    }
    out.push_str(&grid(&rows));
    out.push('\n');
    let mut rows = vec![
        ["corner method", "corner", "at", "cross-check", "witness/ε"]
            .map(String::from)
            .to_vec(),
    ];
    for m in &r.measures {
        rows.push(corner_row(r, m, digits_of(m)));
    }
    out.push_str(&grid(&rows));
    out.push('\n');

    // Notes: every measure that is not certified, an unproved branch, edge samples.
    let mut notes = Vec::new();
    if !r.branch_proved {
        notes.push(format!(
            "solution branch NOT proved: {}",
            r.branch_reason.as_deref().unwrap_or("no reason given")
        ));
    }
    {
        for m in r.measures.iter().filter(|m| m.status != Status::Certified) {
            let why = match (&m.reason, &r.branch_reason) {
                (Some(a), Some(b)) if a == b => "the solution branch is not proved".to_string(),
                (Some(a), _) => a.clone(),
                (None, _) => "no reason given".to_string(),
            };
            let tail = if m.status == Status::BudgetExhausted {
                " (the bounds shown are proved, but their gap exceeds the tolerance)"
            } else {
                ""
            };
            notes.push(format!("{}: {}: {why}{tail}", m.key, status_text(m.status)));
        }
    }
    for m in &r.measures {
        if let Some(e) = &m.fast_path.edges {
            let units: Vec<String> = units_of(m)
                .iter()
                .map(|u| {
                    format!(
                        "{} {}",
                        u.show(e.value, digits_of(m), Round::Nearest),
                        u.name
                    )
                })
                .collect();
            notes.push(format!(
                "{}: edge samples ({} points): max {} at {}",
                m.key,
                e.points,
                units.join(" = "),
                offsets_in_eps(&e.offset, &r.eps_per_joint)
            ));
        }
    }
    for n in &notes {
        out.push_str(&wrap(n, 2));
    }
    let overall = match r.status {
        Status::Certified => "certified (every measure)",
        Status::BudgetExhausted => "budget exhausted (bounds proved, tolerance not met)",
        Status::NotCertified => "NOT certified",
    };
    let _ = writeln!(
        out,
        "status: {overall}; {}",
        duration_text(Duration::from_secs_f64(r.elapsed_s.max(0.0)))
    );
    out.push_str(&wrap(
        "lower/upper: certified bounds (rounded outward); corner: float estimate at the worst \
         corner; witness: q − q0 of the lower bound, in units of ε",
        2,
    ));
    out
}

/// A value of a measure in its display unit (µm, or degrees), rounded as `round` says.
fn measure_value(key: &str, si: f64, digits: usize, round: Round) -> String {
    if key == "position" {
        format!("{} µm", micrometres().show(si, digits, round))
    } else {
        format!("{}°", degrees().show(si, digits, round))
    }
}

/// `head` then the items separated by commas, broken into lines of at most [`WIDTH`]
/// characters (continuation lines indented by 4).
fn lines_of(head: &str, items: &[String]) -> String {
    let mut out = String::new();
    let mut line = head.to_string();
    for (k, it) in items.iter().enumerate() {
        let piece = if k + 1 < items.len() {
            format!("{it},")
        } else {
            it.clone()
        };
        if line.chars().count() + 1 + piece.chars().count() > WIDTH && !line.trim().is_empty() {
            out.push_str(line.trim_end());
            out.push('\n');
            line = "    ".to_string();
        } else if !line.ends_with(' ') {
            line.push(' ');
        }
        line.push_str(&piece);
    }
    out.push_str(line.trim_end());
    out.push('\n');
    out
}

/// The tolerances for the table, grouped: the components of a parameter with one value
/// (`leg.1.base.x`, `.y` → `leg.1.base`), then a kind whose parameters all have one value on
/// every leg (`leg.1.base` … `leg.6.base` → `base (every leg)`).
fn grouped_tolerances(tolerances: &[(String, f64)]) -> Vec<(String, f64)> {
    let mut params: Vec<(String, f64, bool)> = Vec::new();
    for (name, v) in tolerances {
        let base = [".x", ".y", ".z", ".a", ".b"]
            .iter()
            .find_map(|s| name.strip_suffix(s))
            .unwrap_or(name)
            .to_string();
        match params.last_mut() {
            Some((n, w, same)) if *n == base => *same &= *w == *v,
            _ => params.push((base, *v, true)),
        }
    }
    // A parameter whose components differ is listed component by component.
    let mut out: Vec<(String, f64)> = Vec::new();
    for (n, v, same) in &params {
        if *same {
            out.push((n.clone(), *v));
        } else {
            out.extend(
                tolerances
                    .iter()
                    .filter(|(c, _)| c.rsplit_once('.').is_some_and(|(p, _)| p == n))
                    .cloned(),
            );
        }
    }
    by_kind(out)
}

/// Named values of legs grouped by kind when a kind has one value on every leg
/// (`leg.1.base` … `leg.6.base` → `base (every leg)`).
fn by_kind(out: Vec<(String, f64)>) -> Vec<(String, f64)> {
    let leg_of = |n: &str| -> Option<(String, String)> {
        let rest = n.strip_prefix("leg.")?;
        let (leg, kind) = rest.split_once('.')?;
        Some((leg.to_string(), kind.to_string()))
    };
    let mut legs: Vec<String> = out
        .iter()
        .filter_map(|(n, _)| leg_of(n))
        .map(|l| l.0)
        .collect();
    legs.sort();
    legs.dedup();
    if legs.len() < 2 || out.iter().any(|(n, _)| leg_of(n).is_none()) {
        return out;
    }
    let mut kinds: Vec<(String, Vec<f64>)> = Vec::new();
    for (n, v) in &out {
        let (_, kind) = leg_of(n).expect("checked");
        match kinds.iter_mut().find(|(k, _)| *k == kind) {
            Some((_, vs)) => vs.push(*v),
            None => kinds.push((kind, vec![*v])),
        }
    }
    let mut grouped = Vec::new();
    for (n, v) in &out {
        let (_, kind) = leg_of(n).expect("checked");
        let vs = &kinds.iter().find(|(k, _)| *k == kind).expect("present").1;
        if vs.len() == legs.len() && vs.iter().all(|w| w == v) {
            let label = format!("{kind} (every leg)");
            if !grouped.iter().any(|(g, _): &(String, f64)| *g == label) {
                grouped.push((label, *v));
            }
        } else {
            grouped.push((n.clone(), *v));
        }
    }
    grouped
}

/// The table of a certificate over all error sources: the sources, the bounds, the
/// breakdown per source and the worst-case point.
pub fn sources_table(r: &crate::certify::sources::SourcesReport) -> String {
    let mut out = String::new();
    let pose: Vec<String> = r
        .pose
        .iter()
        .map(|p| format_sig(*p, 10, Round::Nearest))
        .collect();
    out.push_str(&format!(
        "robot: {}   pose (SI): ({})\nall error sources:\n",
        r.robot,
        pose.join(", ")
    ));
    let eps: Vec<String> = r
        .eps
        .iter()
        .map(|e| format_sig(*e, 6, Round::Nearest))
        .collect();
    out.push_str(&format!("  actuators: eps = ({}) (SI)\n", eps.join(", ")));
    let tols = grouped_tolerances(&r.tolerances);
    if !tols.is_empty() {
        let t: Vec<String> = tols
            .iter()
            .map(|(n, v)| format!("{n} ±{}", format_sig(*v, 6, Round::Nearest)))
            .collect();
        out.push_str(&lines_of("  tolerances (SI): ", &t));
    }
    if !r.clearances.is_empty() {
        let c: Vec<String> = by_kind(r.clearances.clone())
            .iter()
            .map(|(n, v)| format!("{n} {} µm", micrometres().show(*v, 6, Round::Nearest)))
            .collect();
        out.push_str(&lines_of("  clearances (radius): ", &c));
    }
    if let Some(why) = &r.branch_reason {
        out.push_str(&wrap(&format!("branch NOT proved: {why}"), 2));
        out.push('\n');
    }
    out.push('\n');
    let mut rows = vec![vec![
        "measure".to_string(),
        "lower".to_string(),
        "upper".to_string(),
        "status".to_string(),
        "pieces".to_string(),
    ]];
    for m in &r.measures {
        let digits = match (m.lower, m.upper) {
            (Some(l), Some(u)) if u > 0.0 && u > l => {
                ((-((u - l) / u).log10()).ceil() as usize + 1).clamp(3, 12)
            }
            _ => 6,
        };
        rows.push(vec![
            m.key.to_string(),
            m.lower
                .map_or("-".into(), |v| measure_value(m.key, v, digits, Round::Down)),
            m.upper
                .map_or("-".into(), |v| measure_value(m.key, v, digits, Round::Up)),
            status_text(m.status_value).to_string(),
            m.pieces.to_string(),
        ]);
    }
    out.push_str(&grid(&rows));
    for m in &r.measures {
        if let Some(why) = &m.reason {
            out.push_str(&wrap(&format!("{}: {why}", m.key), 2));
            out.push('\n');
        }
    }
    // Breakdown.
    if r.measures.iter().any(|m| m.breakdown.is_some()) {
        out.push_str(
            "\nwhich source matters (first-order share of each source alone, exact over its own\n\
             set; remainder = upper - first order of all together):\n",
        );
        let mut rows = vec![std::iter::once("source".to_string())
            .chain(r.measures.iter().map(|m| m.key.to_string()))
            .collect::<Vec<_>>()];
        let n = r
            .measures
            .iter()
            .filter_map(|m| m.breakdown.as_ref())
            .map(|b| b.shares.len())
            .max()
            .unwrap_or(0);
        let cell = |m: &crate::certify::sources::SourcesMeasure, v: f64| {
            if v.is_finite() {
                measure_value(m.key, v, 4, Round::Up)
            } else {
                "-".into()
            }
        };
        for i in 0..n {
            let mut row = vec![r
                .measures
                .iter()
                .find_map(|m| m.breakdown.as_ref().and_then(|b| b.shares.get(i)))
                .map_or(String::new(), |s| s.source.clone())];
            for m in &r.measures {
                row.push(
                    m.breakdown
                        .as_ref()
                        .and_then(|b| b.shares.get(i))
                        .map_or("-".into(), |s| cell(m, s.first_order)),
                );
            }
            rows.push(row);
        }
        let mut all = vec!["all, first order".to_string()];
        let mut rem = vec!["remainder".to_string()];
        for m in &r.measures {
            all.push(
                m.breakdown
                    .as_ref()
                    .map_or("-".into(), |b| cell(m, b.first_order)),
            );
            rem.push(m.breakdown.as_ref().map_or("-".into(), |b| {
                if b.remainder.is_finite() {
                    let s = if b.remainder < 0.0 { "-" } else { "+" };
                    format!(
                        "{s}{}",
                        measure_value(m.key, b.remainder.abs(), 2, Round::Up)
                    )
                } else {
                    "-".into()
                }
            }));
        }
        rows.push(all);
        rows.push(rem);
        out.push_str(&grid(&rows));
    }
    for m in &r.measures {
        if let Some(w) = &m.witness {
            let j: Vec<String> = w
                .joints
                .iter()
                .zip(&r.eps)
                .map(|(t, e)| format_sig(t / e, 3, Round::Nearest))
                .collect();
            out.push_str(&format!(
                "worst {} (the lower bound) at joints ({}) x eps; perturbations in the JSON\n",
                m.key,
                j.join(", ")
            ));
        }
    }
    out.push_str(&format!(
        "time: {}\n",
        duration_text(Duration::from_secs_f64(r.elapsed_s))
    ));
    out
}

/// The table of a tolerance bracket.
pub fn bracket_table(b: &crate::study::tolerance::ScaleBracket) -> String {
    let mut out = String::new();
    let s = |v: Option<f64>| v.map_or("-".to_string(), |x| format_sig(x, 6, Round::Nearest));
    out.push_str(&format!(
        "largest scale of {} meeting every requirement: s in [{}, {}]{}\n",
        b.scale,
        s(b.s_ok),
        s(b.s_fail),
        if b.converged { "" } else { " (not converged)" }
    ));
    out.push_str("  s_ok: every requirement proved to hold (certified upper <= max)\n");
    out.push_str("  s_fail: one proved violated (verified lower > max, at a reported point)\n");
    if let Some(e) = &b.eps_at_ok {
        let v: Vec<String> = e.iter().map(|x| format_sig(*x, 6, Round::Down)).collect();
        out.push_str(&format!(
            "  eps per joint at s_ok (SI): ({})\n",
            v.join(", ")
        ));
    }
    let mut rows = vec![vec![
        "at".to_string(),
        "requirement".to_string(),
        "max".to_string(),
        "lower".to_string(),
        "upper".to_string(),
    ]];
    let row = |at: &str, d: &crate::study::tolerance::Decided| {
        vec![
            at.to_string(),
            d.requirement.clone(),
            measure_value(d.measure, d.max, 6, Round::Nearest),
            d.lower
                .map_or("-".into(), |v| measure_value(d.measure, v, 6, Round::Down)),
            d.upper
                .map_or("-".into(), |v| measure_value(d.measure, v, 6, Round::Up)),
        ]
    };
    for d in &b.at_ok {
        rows.push(row("s_ok", d));
    }
    if let Some(d) = &b.at_fail {
        rows.push(row("s_fail", d));
    }
    out.push_str(&grid(&rows));
    if let Some(why) = &b.reason {
        out.push_str(&wrap(&format!("note: {why}"), 2));
        out.push('\n');
    }
    out.push_str(&format!("certificates: {}\n", b.certificates));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::scalar::Real;
    use crate::certify::robots::Robot;
    use crate::certify::Request;
    use crate::solve::bnb::Options;

    fn d(s: &str) -> Real {
        Real::decimal(s).unwrap()
    }

    fn report(robot: &str, pose: [Real; 3], eps: Real, method: Method) -> PoseReport {
        let robot = Robot::by_name(robot, None).unwrap();
        let req = Request {
            pose,
            eps: [eps; 3],
            options: Options::default(),
            method,
            edges: None,
        };
        robot.certify(&req).unwrap()
    }

    #[test]
    fn directed_rounding_brackets_the_value() {
        assert_eq!(format_sig(1.0 / 3.0, 3, Round::Down), "0.333");
        assert_eq!(format_sig(1.0 / 3.0, 3, Round::Up), "0.334");
        assert_eq!(format_sig(-1.0 / 3.0, 3, Round::Down), "-0.334");
        assert_eq!(format_sig(-1.0 / 3.0, 3, Round::Up), "-0.333");
        assert_eq!(format_sig(2.0 / 3.0, 3, Round::Nearest), "0.667");
        // The double 0.1 is a little above the decimal 0.1.
        assert_eq!(format_sig(0.1, 12, Round::Down), "0.1");
        assert_eq!(format_sig(0.1, 12, Round::Up), "0.100000000001");
        assert_eq!(format_sig(0.25, 12, Round::Up), "0.25");
        assert_eq!(format_sig(1e-6, 6, Round::Nearest), "1e-6");
        assert_eq!(format_sig(1.5e-12, 2, Round::Nearest), "1.5e-12");
        assert_eq!(format_sig(1.25, 3, Round::Up), "1.25");
        assert_eq!(format_sig(1.25, 3, Round::Down), "1.25");
        assert_eq!(format_sig(123456.0, 3, Round::Up), "124000");
        assert_eq!(format_sig(9.9996, 4, Round::Up), "10");
        assert_eq!(format_sig(0.0, 4, Round::Up), "0");
        let mut x = 0.123_456_789_f64;
        for _ in 0..2000 {
            x = (x * 7.77 + 0.1).fract() * 10f64.powi((x * 40.0) as i32 - 20);
            for digits in [1, 2, 5, 12, 17] {
                let lo: f64 = format_sig(x, digits, Round::Down).parse().unwrap();
                let hi: f64 = format_sig(x, digits, Round::Up).parse().unwrap();
                assert!(lo <= x && x <= hi, "{x:e} {digits}: {lo:e} {hi:e}");
                let ulp = 10f64.powi(x.abs().log10().floor() as i32 - digits as i32 + 1);
                assert!(hi - lo <= 1.0001 * ulp, "{x:e} {digits}: {lo:e} {hi:e}");
            }
        }
    }

    #[test]
    fn offsets_in_units_of_eps() {
        assert_eq!(
            offsets_in_eps(&[2e-4, -2e-4, 0.74e-4], &[2e-4; 3]),
            "(+1,-1,+0.37)"
        );
        assert_eq!(
            offsets_in_eps(&[0.0, -1e-4, 2e-4], &[2e-4; 3]),
            "(0,-0.5,+1)"
        );
        assert_eq!(signs_text("+-+"), "(+,-,+)");
    }

    #[test]
    fn planar_table_shows_units_status_and_corners() {
        let deg = |s: &str| d(s).scaled(Real::deg());
        let r = report(
            "3rpr",
            [d("0.05"), d("0.02"), deg("0")],
            d("2e-4"),
            Method::Both,
        );
        let t = table(&r);
        for want in [
            "robot",
            "3rpr",
            "x = 50 mm",
            "y = 20 mm",
            "phi = 0°",
            "rad",
            "arcsec",
            "µm",
            "certified",
            "position",
            "orientation",
            "(+,-,+)",
            "exact (proved)",
            "position [µm]",
            "orientation [deg]",
            "(+1,-1,+1)",
            "deg",
            "status: certified",
        ] {
            assert!(t.contains(want), "missing {want:?} in\n{t}");
        }
        assert!(!t.contains("NOT"), "{t}");
        // Position 8.12693516563e-05 m = 81.2693516563 µm: enough digits to see 1e-9.
        assert!(t.contains("81.269351656"), "{t}");
        // Orientation 5.000000525e-4 rad in degrees and arcsec.
        assert!(t.contains("0.028647892"), "{t}");
        assert!(t.contains("103.1324139"), "{t}");
    }

    #[test]
    fn prismatic_eps_in_micrometres_and_corners_only() {
        let r = report(
            "3prr",
            [d("0.1"), d("0"), d("0")],
            d("1e-5"),
            Method::Corners,
        );
        let t = table(&r);
        for want in [
            "3prr",
            "10 µm (every joint)",
            "corners (fast path only",
            "100 mm",
        ] {
            assert!(t.contains(want), "missing {want:?} in\n{t}");
        }
        assert!(t.contains("(+,+,-)"), "{t}");
    }

    #[test]
    fn agile_eye_table_has_working_mode_and_degrees() {
        let deg = |s: &str| d(s).scaled(Real::deg());
        let r = report(
            "agile-eye",
            [deg("60"), deg("25"), deg("45")],
            deg("0.01"),
            Method::Both,
        );
        let t = table(&r);
        for want in [
            "working mode",
            "(+,+,+)",
            "phi = 60°",
            "theta = 25°",
            "sigma = 45°",
            "0.01°",
            "36 arcsec",
            "tilt",
            "torsion",
            "(+,-,+)",
            "(-,-,-)",
        ] {
            assert!(t.contains(want), "missing {want:?} in\n{t}");
        }
    }
}
