//! The README's examples, run: what the README shows is what the binary prints.
//!
//! Conventions in `README.md` (the test reads the file itself):
//!
//! - A ```` ```console ```` block holds commands and their output. A line `$ robacc-verify ARGS`
//!   is a command (a trailing `\` continues it on the next line; `'…'` and `"…"` quote); the
//!   lines after it, up to the next `$` line or the end of the block, are what it prints:
//!   stdout, then stderr. A comment `# exit N` on the command line is its exit code (default
//!   0). Durations (`0.302 ms`, `1.3 s`, `(0.000919 s)`) are masked on both sides; a line
//!   `...` stands for any number of lines (abridged output).
//! - A ```` ```sh ```` block's lines `robacc-verify ARGS` and `cargo run -- ARGS` are run with
//!   the built binary and must exit with 0 (or their `# exit N`); their output is not compared.
//!   `--out DIR` is redirected to a temporary directory and `> FILE` discards the output.
//! - A block directly after `<!-- readme-test: file PATH -->` must be that file, byte for byte.
//! - A block directly after `<!-- readme-test: skip (REASON) -->` is not run; [`SKIPPED`]
//!   lists them, so that skipping another example needs a change here too.
//!
//! Commands run in the repository's root (so `examples/designs/3rrr.toml` resolves), with
//! the binary `cargo test` built.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The first command of every block the README marks `readme-test: skip`, in README order.
const SKIPPED: &[&str] = &[
    // The papers' maps: grids of 101 and 81 nodes, minutes of CPU (tests/map.rs covers maps).
    "robacc-verify map --robot 3rpr --region disk:0.245 --phi 0deg,10deg --grid 101 --direction --out rpr",
    // The Slurm script: a 2001 × 2001 map, for a cluster.
    "robacc-verify map --robot 3rpr --region disk:0.245 --phi 0deg,10deg --grid 2001 --threads $SLURM_CPUS_PER_TASK --shard $SLURM_ARRAY_TASK_ID/16 --out shards/$SLURM_ARRAY_TASK_ID --quiet --resume",
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn readme() -> String {
    std::fs::read_to_string(root().join("README.md")).expect("README.md is readable")
}

/// A fenced block of the README.
#[derive(Debug)]
struct Block {
    /// The info string (`console`, `sh`, ...).
    lang: String,
    /// The block's lines, without the fences.
    lines: Vec<String>,
    /// The README line of the opening fence (1-based), for messages.
    line: usize,
    /// A `readme-test:` marker directly before the fence.
    marker: Option<String>,
}

fn blocks(text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut marker: Option<String> = None;
    let mut lines = text.lines().enumerate();
    while let Some((i, l)) = lines.next() {
        let t = l.trim();
        if let Some(m) = t
            .strip_prefix("<!-- readme-test:")
            .and_then(|m| m.strip_suffix("-->"))
        {
            marker = Some(m.trim().to_string());
            continue;
        }
        if let Some(lang) = t.strip_prefix("```") {
            // A block in a list item is indented: its lines lose the fence's indentation.
            let indent = l.len() - l.trim_start().len();
            let mut body = Vec::new();
            for (_, l) in lines.by_ref() {
                if l.trim_start().starts_with("```") {
                    break;
                }
                let cut = l.len() - l.trim_start().len();
                body.push(l[cut.min(indent)..].to_string());
            }
            out.push(Block {
                lang: lang.trim().to_string(),
                lines: body,
                line: i + 1,
                marker: marker.take(),
            });
            continue;
        }
        if !t.is_empty() {
            // A marker applies to the block right after it (blank lines allowed).
            marker = None;
        }
    }
    out
}

/// Splits a command line into words: `'…'` and `"…"` quote, ` #` starts a comment (returned
/// separately).
fn words(line: &str) -> (Vec<String>, Option<String>) {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut has = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\'' | '"' => {
                has = true;
                for d in chars.by_ref() {
                    if d == c {
                        break;
                    }
                    cur.push(d);
                }
            }
            '#' if !has => {
                let rest: String = chars.collect();
                return (out, Some(rest.trim().to_string()));
            }
            c if c.is_whitespace() => {
                if has {
                    out.push(std::mem::take(&mut cur));
                    has = false;
                }
            }
            c => {
                has = true;
                cur.push(c);
            }
        }
    }
    if has {
        out.push(cur);
    }
    (out, None)
}

/// The exit code a `# exit N` comment asks for (0 without one).
fn exit_code(comment: &Option<String>) -> i32 {
    comment
        .as_deref()
        .and_then(|c| c.strip_prefix("exit "))
        .and_then(|n| n.trim().parse().ok())
        .unwrap_or(0)
}

/// Durations (`0.302 ms`, `1.3 s`, `12 µs`) replaced by `<time>`; lines that had one get their
/// runs of spaces collapsed (a table column of timings is as wide as its values).
fn mask(text: &str) -> String {
    let mut lines = Vec::new();
    for line in text.lines() {
        let (masked, any) = mask_line(line);
        let masked = if any {
            masked.split_whitespace().collect::<Vec<_>>().join(" ")
        } else {
            masked
        };
        lines.push(masked.trim_end().to_string());
    }
    lines.join("\n")
}

fn mask_line(line: &str) -> (String, bool) {
    let b: Vec<char> = line.chars().collect();
    let mut out = String::new();
    let mut any = false;
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_alphanumeric()));
        if starts {
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == '.') {
                j += 1;
            }
            if j < b.len() && b[j] == 'e' && j + 1 < b.len() {
                let mut k = j + 1;
                if b[k] == '-' || b[k] == '+' {
                    k += 1;
                }
                if k < b.len() && b[k].is_ascii_digit() {
                    j = k;
                    while j < b.len() && b[j].is_ascii_digit() {
                        j += 1;
                    }
                }
            }
            let mut k = j;
            if k < b.len() && b[k] == ' ' {
                k += 1;
            }
            let unit_end = ["ms", "µs", "us", "ns", "s"].iter().find_map(|u| {
                let u: Vec<char> = u.chars().collect();
                let end = k + u.len();
                (end <= b.len()
                    && b[k..end] == u[..]
                    && (end == b.len() || !b[end].is_alphanumeric()))
                .then_some(end)
            });
            if let Some(end) = unit_end {
                out.push_str("<time>");
                any = true;
                i = end;
                continue;
            }
            out.extend(&b[i..j]);
            i = j;
            continue;
        }
        out.push(b[i]);
        i += 1;
    }
    (out, any)
}

/// Whether `actual` matches `expected`, where an expected line `...` matches any number of
/// lines.
fn matches(expected: &[&str], actual: &[&str]) -> bool {
    match expected.split_first() {
        None => actual.is_empty(),
        Some((&"...", rest)) => (0..=actual.len()).any(|k| matches(rest, &actual[k..])),
        Some((e, rest)) => actual
            .split_first()
            .is_some_and(|(a, arest)| a == e && matches(rest, arest)),
    }
}

static DIRS: AtomicUsize = AtomicUsize::new(0);

fn temp_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "robacc-readme-{}-{}",
        std::process::id(),
        DIRS.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a temporary directory");
    d
}

/// One command of the README.
struct Run {
    readme_line: usize,
    args: Vec<String>,
    code: i32,
    /// The output shown (console blocks), or `None` (sh blocks).
    shows: Option<Vec<String>>,
}

impl Run {
    fn text(&self) -> String {
        format!("robacc-verify {}", self.args.join(" "))
    }
}

/// The commands of a block, with continuation lines joined.
fn commands(b: &Block) -> Vec<Run> {
    let mut out: Vec<Run> = Vec::new();
    let mut i = 0;
    while i < b.lines.len() {
        let (mut line, prefix) = match b.lang.as_str() {
            "console" => match b.lines[i].strip_prefix("$ ") {
                Some(l) => (l.to_string(), true),
                None => {
                    if let Some(r) = out.last_mut() {
                        if let Some(s) = r.shows.as_mut() {
                            s.push(b.lines[i].clone());
                        }
                    }
                    i += 1;
                    continue;
                }
            },
            _ => (b.lines[i].trim().to_string(), false),
        };
        let start = i;
        while line.trim_end().ends_with('\\') && i + 1 < b.lines.len() {
            line = line.trim_end().trim_end_matches('\\').to_string();
            i += 1;
            line.push(' ');
            line.push_str(b.lines[i].trim());
        }
        i += 1;
        let (w, comment) = words(&line);
        let args = match w.first().map(String::as_str) {
            Some("robacc-verify") => w[1..].to_vec(),
            Some("cargo") if w.get(1).map(String::as_str) == Some("run") => {
                match w.iter().position(|a| a == "--") {
                    // Only the binary with its default features (not `--example`).
                    Some(p) if p == 2 => w[p + 1..].to_vec(),
                    _ => continue,
                }
            }
            _ => {
                assert!(
                    !prefix,
                    "README.md:{}: a console command must be `$ robacc-verify …`",
                    b.line + 1 + start
                );
                continue;
            }
        };
        out.push(Run {
            readme_line: b.line + 1 + start,
            args,
            code: exit_code(&comment),
            shows: prefix.then(Vec::new),
        });
    }
    out
}

/// Runs one command; `Err` says what differs.
fn run(r: &Run) -> Result<(), String> {
    let mut args = Vec::new();
    let mut it = r.args.iter();
    let tmp = temp_dir();
    let out_dir = tmp.join("out").display().to_string();
    // The README's `--out` directory, written where the output names the temporary one.
    let mut shown_dir = None;
    while let Some(a) = it.next() {
        match a.as_str() {
            ">" => {
                it.next();
            }
            "--out" => {
                shown_dir = it.next().cloned();
                args.push("--out".to_string());
                args.push(out_dir.clone());
            }
            _ => args.push(a.clone()),
        }
    }
    let out = Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args(&args)
        .current_dir(root())
        .output()
        .map_err(|e| format!("cannot run the binary: {e}"))?;
    let _ = std::fs::remove_dir_all(&tmp);
    let named = |b: &[u8]| {
        let t = String::from_utf8_lossy(b).into_owned();
        match &shown_dir {
            Some(d) => t.replace(&out_dir, d),
            None => t,
        }
    };
    let (stdout, stderr) = (named(&out.stdout), named(&out.stderr));
    let head = format!("README.md:{}: {}", r.readme_line, r.text());
    if stderr.contains("panicked") {
        return Err(format!("{head}\npanicked:\n{stderr}"));
    }
    if out.status.code() != Some(r.code) {
        return Err(format!(
            "{head}\nexit status {} (the README says {})\n--- stdout ---\n{stdout}--- stderr ---\n{stderr}",
            out.status, r.code
        ));
    }
    if let Some(shows) = &r.shows {
        let actual = mask(&format!("{stdout}{stderr}"));
        let expected = mask(&shows.join("\n"));
        let (a, e): (Vec<&str>, Vec<&str>) = (
            actual.trim_end().lines().collect(),
            expected.trim_end().lines().collect(),
        );
        if !matches(&e, &a) {
            let first = e
                .iter()
                .zip(&a)
                .position(|(x, y)| x != y && *x != "...")
                .unwrap_or(e.len().min(a.len()));
            return Err(format!(
                "{head}\nprints something else than the README shows (first difference at \
                 output line {}):\n--- README (masked) ---\n{expected}\n--- binary (masked) ---\n{actual}",
                first + 1
            ));
        }
    }
    Ok(())
}

#[test]
fn the_readme_commands_print_what_the_readme_shows() {
    let text = readme();
    let mut skipped = Vec::new();
    let mut runs = Vec::new();
    for b in blocks(&text) {
        if !matches!(b.lang.as_str(), "console" | "sh") {
            continue;
        }
        let cmds = commands(&b);
        if let Some(m) = &b.marker {
            if m.starts_with("skip") {
                skipped.push(cmds.first().map(Run::text).unwrap_or_default());
                continue;
            }
        }
        runs.extend(cmds);
    }
    assert_eq!(
        skipped, SKIPPED,
        "the README's skipped examples are not the ones this test lists"
    );
    let consoles = runs.iter().filter(|r| r.shows.is_some()).count();
    assert!(
        consoles >= 8 && runs.len() >= 15,
        "{consoles} console commands, {} in all: the README lost its examples?",
        runs.len()
    );
    let failures: Vec<String> = std::thread::scope(|s| {
        let half = runs.len().div_ceil(2);
        let handles: Vec<_> = runs
            .chunks(half)
            .map(|part| {
                s.spawn(move || part.iter().filter_map(|r| run(r).err()).collect::<Vec<_>>())
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("no panic"))
            .collect()
    });
    assert!(
        failures.is_empty(),
        "{} of {} README commands differ from the README:\n\n{}",
        failures.len(),
        runs.len(),
        failures.join("\n\n")
    );
}

#[test]
fn the_files_the_readme_shows_are_the_files() {
    let text = readme();
    let mut n = 0;
    for b in blocks(&text) {
        let Some(path) = b.marker.as_deref().and_then(|m| m.strip_prefix("file ")) else {
            continue;
        };
        n += 1;
        let file = std::fs::read_to_string(root().join(path.trim()))
            .unwrap_or_else(|e| panic!("README.md:{}: {path}: {e}", b.line));
        let shown = b.lines.join("\n") + "\n";
        assert_eq!(
            shown, file,
            "README.md:{}: the block shows something else than {path}",
            b.line
        );
    }
    assert!(n >= 1, "the README shows no file (readme-test: file)");
}

#[test]
fn masking_hides_durations_only() {
    assert_eq!(
        mask("status: certified (every measure); 0.302 ms"),
        "status: certified (every measure); <time>"
    );
    assert_eq!(
        mask("VIOLATED: 0 passed (0.000919 s)"),
        "VIOLATED: 0 passed (<time>)"
    );
    assert_eq!(mask("| a | 1.3 s  |  x"), "| a | <time> | x");
    assert_eq!(mask("took 12µs, 2e-3 s"), "took <time>, <time>");
    // Not durations: lengths, counts, words starting with s, names with digits.
    for keep in [
        "error ≥ 115.85 µm > max 100 µm",
        "8 338 parts, 3 segments",
        "robot 3rpr: 1 requirement",
        "ε 0.0002 rad = 41.25296125 arcsec",
        "position [µm] 78.8117914868",
    ] {
        assert_eq!(mask(keep), keep);
    }
    assert!(matches(&["a", "...", "d"], &["a", "b", "c", "d"]));
    assert!(matches(&["a", "...", "d"], &["a", "d"]));
    assert!(!matches(&["a", "...", "d"], &["a", "b"]));
    assert!(!matches(&["a", "b"], &["a", "c"]));
    let (w, c) = words(r#"robacc-verify map --region 'polygon:0,0.3;1,2' --out x   # exit 3"#);
    assert_eq!(
        w,
        [
            "robacc-verify",
            "map",
            "--region",
            "polygon:0,0.3;1,2",
            "--out",
            "x"
        ]
    );
    assert_eq!(exit_code(&c), 3);
}
