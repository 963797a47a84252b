//! The accuracy gate's results as JUnit XML ([`junit`]) and as the command line's summary
//! ([`summary`]). Nothing here computes a bound.
//!
//! # JUnit
//! One `<testsuite>` (inside `<testsuites>`), one `<testcase>` per requirement, named after
//! it (`classname` is `robacc-verify.<robot>`):
//! - `passed`: an empty test case (with the certified bound in `<system-out>`);
//! - `violated`: a `<failure type="violated">` whose message is the proved violation (the
//!   bound, the max, the nominal pose and joint offsets of the witness);
//! - `undecided`: an `<error type="undecided">` with the reason. `<error>` rather than
//!   `<skipped>`: GitLab, Jenkins and the GitHub test-report actions show errors as failed
//!   checks (red) but skipped ones as neutral, and an undecided requirement is not a check
//!   that may be ignored; `type` tells it apart from a proved violation.
//!
//! Text and attribute values are escaped by quick-xml; characters that XML 1.0 cannot carry
//! (control characters other than tab, newline and carriage return) are replaced by U+FFFD.

use std::io::Cursor;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;

use crate::output::gate::{display_unit, format_in, reason_text, show_max};
use crate::output::table::{format_sig, Round};
use crate::study::gate::{GateReport, RequirementResult, Verdict};

/// Width of the summary's lines.
pub(crate) const WIDTH: usize = 100;

/// Replaces the characters XML 1.0 cannot carry.
fn xml_safe(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '\t' | '\n' | '\r' => c,
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => '\u{FFFD}',
            c => c,
        })
        .collect()
}

/// The certified bound of a result, in the requirement's unit: `≤ U`, `≥ L` or `[L, U]`.
fn bound_text(r: &RequirementResult) -> String {
    let u = display_unit(&r.requirement);
    let lo = r.lower.map(|l| format_in(l, u, 6, Round::Down));
    let hi = r.upper.map(|h| format_in(h, u, 6, Round::Up));
    match (r.verdict, lo, hi) {
        (Verdict::Passed, _, Some(h)) => format!("≤ {h}"),
        (Verdict::Violated, Some(l), _) => format!("≥ {l}"),
        (_, l, h) => format!(
            "[{}, {}]",
            l.unwrap_or_else(|| "–".into()),
            h.unwrap_or_else(|| "–".into())
        ),
    }
}

/// One line about a result: measure, bound vs max.
fn headline(r: &RequirementResult) -> String {
    format!(
        "{} {} (max {})",
        r.requirement.measure,
        bound_text(r),
        show_max(&r.requirement)
    )
}

/// The JUnit XML of a gate run.
pub fn junit(report: &GateReport) -> String {
    let (_, violated, undecided) = report.counts();
    let tests = report.results.len().to_string();
    let failures = violated.to_string();
    let errors = undecided.to_string();
    let time = format!("{:.3}", report.elapsed_s);
    let suite_name = xml_safe(&format!("robacc-verify check: {}", report.robot));
    let class = xml_safe(&format!("robacc-verify.{}", report.robot));
    let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    // Writing to memory cannot fail.
    let mut ev = |e: Event<'_>| w.write_event(e).expect("writing XML to memory");
    ev(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let counts = |e: &mut BytesStart<'_>| {
        e.push_attribute(("tests", tests.as_str()));
        e.push_attribute(("failures", failures.as_str()));
        e.push_attribute(("errors", errors.as_str()));
        e.push_attribute(("skipped", "0"));
        e.push_attribute(("time", time.as_str()));
    };
    let mut suites = BytesStart::new("testsuites");
    suites.push_attribute(("name", "robacc-verify check"));
    counts(&mut suites);
    ev(Event::Start(suites));
    let mut suite = BytesStart::new("testsuite");
    suite.push_attribute(("name", suite_name.as_str()));
    counts(&mut suite);
    ev(Event::Start(suite));
    for r in &report.results {
        let name = xml_safe(&r.requirement.name);
        let mut case = BytesStart::new("testcase");
        case.push_attribute(("name", name.as_str()));
        case.push_attribute(("classname", class.as_str()));
        let t = format!("{:.3}", r.elapsed_s);
        case.push_attribute(("time", t.as_str()));
        ev(Event::Start(case));
        let head = xml_safe(&headline(r));
        let reason = xml_safe(&reason_text(report, r).unwrap_or_default());
        let body = if reason.is_empty() {
            head.clone()
        } else {
            format!("{head}\n{reason}")
        };
        let tag = match r.verdict {
            Verdict::Passed => "system-out",
            Verdict::Violated => "failure",
            Verdict::Undecided => "error",
        };
        let mut el = BytesStart::new(tag);
        if r.verdict != Verdict::Passed {
            let message = format!(
                "{}: {}",
                r.verdict.as_str(),
                if reason.is_empty() { &head } else { &reason }
            );
            el.push_attribute(("message", message.as_str()));
            el.push_attribute(("type", r.verdict.as_str()));
        }
        ev(Event::Start(el));
        ev(Event::Text(BytesText::new(&body)));
        ev(Event::End(BytesEnd::new(tag)));
        ev(Event::End(BytesEnd::new("testcase")));
    }
    ev(Event::End(BytesEnd::new("testsuite")));
    ev(Event::End(BytesEnd::new("testsuites")));
    let mut out = String::from_utf8(w.into_inner().into_inner()).expect("XML written from str");
    out.push('\n');
    out
}

/// `text` wrapped at [`WIDTH`] columns, every line indented by `indent` spaces.
fn wrap(text: &str, indent: usize) -> String {
    let mut out = String::new();
    let mut line = " ".repeat(indent);
    for word in text.split_whitespace() {
        let len = line.chars().count();
        if len > indent && len + 1 + word.chars().count() > WIDTH {
            out.push_str(&line);
            out.push('\n');
            line = " ".repeat(indent);
        } else if len > indent {
            line.push(' ');
        }
        line.push_str(word);
    }
    out.push_str(&line);
    out.push('\n');
    out
}

/// `s` cut to `n` characters (with `…` when cut).
fn fit(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(n.saturating_sub(1)).collect();
        t.push('…');
        t
    }
}

/// The human summary of a gate run, at most 100 columns: a header line, then one line
/// per requirement (verdict, name, measure, certified bound vs max in the requirement's unit)
/// and, for requirements that did not pass, the reason or the violating witness on the
/// following indented lines; a closing line with the counts and the overall verdict.
pub fn summary(report: &GateReport) -> String {
    let mut out = String::new();
    let n = report.results.len();
    out.push_str(&fit(
        &format!(
            "robot {}: {n} requirement{}",
            report.robot,
            if n == 1 { "" } else { "s" }
        ),
        WIDTH,
    ));
    out.push('\n');
    let name_w = report
        .results
        .iter()
        .map(|r| r.requirement.name.chars().count())
        .max()
        .unwrap_or(0)
        .clamp(8, 36);
    for r in &report.results {
        let verdict = r.verdict.as_str().to_uppercase();
        let line = format!(
            "{verdict:<9}  {:<name_w$}  {}",
            fit(&r.requirement.name.replace(['\n', '\r'], " "), name_w),
            headline(r)
        );
        out.push_str(&fit(&line, WIDTH));
        out.push('\n');
        if let Some(why) = reason_text(report, r) {
            out.push_str(&wrap(&why, 11));
        }
    }
    let (p, v, u) = report.counts();
    out.push_str(&format!(
        "{}: {p} passed, {v} violated, {u} undecided ({} s)\n",
        report.verdict().as_str().to_uppercase(),
        format_sig(report.elapsed_s, 3, Round::Nearest)
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn characters_xml_cannot_carry_are_replaced() {
        assert_eq!(
            xml_safe("a\u{1}b\tc\nd\u{1f}\u{FFFE}é"),
            "a\u{FFFD}b\tc\nd\u{FFFD}\u{FFFD}é"
        );
    }

    #[test]
    fn long_texts_wrap_and_names_are_cut() {
        let w = wrap(&"word ".repeat(60), 11);
        assert!(w
            .lines()
            .all(|l| l.chars().count() <= WIDTH && l.starts_with("           ")));
        assert_eq!(w.split_whitespace().count(), 60);
        assert_eq!(fit("abcdef", 4), "abc…");
        assert_eq!(fit("abc", 4), "abc");
    }
}
