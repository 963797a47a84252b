//! The crate's one structural rule: imports only go down the layers (README, "Layout").
//!
//! Reads every `.rs` file under `src/`, takes the `crate::…` paths of its code (comments and
//! `#[cfg(test)]` modules left out) and checks that each names a module of the same layer or
//! of a lower one, and that the modules' imports have no circle (a module and its own
//! submodules using each other is ordinary Rust, not a circle). The command line (`src/cli/`)
//! is a separate crate on top: it may use the library's modules, the library never uses it.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::Path;

/// The layers, lowest first: a module may import its own layer and the ones before it.
const LAYERS: &[&str] = &[
    "arith", "model", "sets", "design", "solve", "certify", "study", "output",
];

type Module = Vec<String>;

fn rs_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a file: `src/solve/problem/mod.rs` → `[solve, problem]`.
fn module_of(src: &Path, file: &Path) -> Module {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut m: Module = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if m.last().is_some_and(|l| l == "mod") {
        m.pop();
    }
    if m == ["lib"] {
        m.clear();
    }
    m
}

/// The code of a file without comments and `#[cfg(test)] mod … { … }` blocks.
fn code_of(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find("#[cfg(test)]") {
        let after = &rest[i + "#[cfg(test)]".len()..];
        let t = after.trim_start();
        let is_mod = t.starts_with("mod ") || t.starts_with("pub mod ");
        out.push_str(&rest[..i]);
        if is_mod && t.split('{').next().is_some_and(|h| !h.contains(';')) {
            let open = i + "#[cfg(test)]".len() + after.find('{').unwrap();
            let mut depth = 0usize;
            let mut end = rest.len();
            for (k, c) in rest[open..].char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = open + k + 1;
                            break;
                        }
                    }
                    _ => {}
                }
            }
            rest = &rest[end..];
        } else {
            out.push_str("#[cfg(test)]");
            rest = after;
        }
    }
    out.push_str(rest);
    out.lines()
        .map(|l| match l.find("//") {
            Some(k) => &l[..k],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The module paths some code names: `crate::a::b::…` as `[a, b, …]`, and
/// `super::…` (any number of them) resolved from the module `m` (group imports
/// `crate::{a, b}` are not used in this crate; the test refuses them so that none slips past).
fn crate_paths_in(code: &str, m: &[String]) -> Vec<Vec<String>> {
    assert!(
        !code.contains("crate::{") && !code.contains("super::{super"),
        "write one `use crate::layer::…` line per module (the layer test reads them)"
    );
    let mut out = Vec::new();
    let b = code.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut i = 0;
    while i < b.len() {
        let starts = |s: &str| b[i..].starts_with(s.as_bytes());
        let at_word_start = i == 0 || !(word(b[i - 1]) || b[i - 1] == b'$' || b[i - 1] == b':');
        if !(at_word_start && (starts("crate::") || starts("super::"))) {
            i += 1;
            continue;
        }
        let mut segs = Vec::new();
        let mut j = i;
        loop {
            let start = j;
            while j < b.len() && word(b[j]) {
                j += 1;
            }
            if j == start {
                break;
            }
            segs.push(code[start..j].to_string());
            if b[j..].starts_with(b"::") {
                j += 2;
            } else {
                break;
            }
        }
        i = j.max(i + 1);
        let path = if segs[0] == "crate" {
            segs[1..].to_vec()
        } else {
            let ups = segs.iter().take_while(|s| *s == "super").count();
            if ups > m.len() {
                continue;
            }
            let mut p = m[..m.len() - ups].to_vec();
            p.extend(segs[ups..].iter().cloned());
            p
        };
        out.push(path);
    }
    out
}

fn crate_paths(code: &str) -> Vec<Vec<String>> {
    crate_paths_in(code, &[])
}

/// The longest module that is a prefix of `path`.
fn resolve(mods: &BTreeSet<Module>, path: &[String]) -> Option<Module> {
    (1..=path.len())
        .rev()
        .map(|n| path[..n].to_vec())
        .find(|m| mods.contains(m))
}

fn layer(m: &Module) -> Option<usize> {
    m.first()
        .and_then(|top| LAYERS.iter().position(|l| l == top))
}

fn graph() -> BTreeMap<Module, BTreeSet<Module>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rs_files(&src, &mut files);
    files.retain(|f| !f.starts_with(src.join("cli")));
    let mods: BTreeSet<Module> = files.iter().map(|f| module_of(&src, f)).collect();
    let mut edges: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for f in &files {
        let m = module_of(&src, f);
        let code = code_of(&fs::read_to_string(f).unwrap());
        let e = edges.entry(m.clone()).or_default();
        // A module holds its submodules (`mod x;`, `pub use x::…`): an edge to each child.
        for c in mods
            .iter()
            .filter(|c| c.len() == m.len() + 1 && c.starts_with(&m))
        {
            if !m.is_empty() {
                e.insert(c.clone());
            }
        }
        for p in crate_paths_in(&code, &m) {
            if let Some(t) = resolve(&mods, &p) {
                if t != m && !t.is_empty() {
                    e.insert(t);
                }
            }
        }
    }
    edges
}

#[test]
fn every_module_is_in_a_layer() {
    for m in graph().keys() {
        assert!(
            m.is_empty() || layer(m).is_some(),
            "src/{} is in no layer of {LAYERS:?}",
            m.join("/")
        );
    }
}

#[test]
fn imports_only_go_down() {
    let mut up = Vec::new();
    for (m, targets) in graph() {
        let Some(lm) = layer(&m) else { continue };
        for t in targets {
            if layer(&t).is_some_and(|lt| lt > lm) {
                up.push(format!("{} -> {}", m.join("/"), t.join("/")));
            }
        }
    }
    assert!(
        up.is_empty(),
        "imports that go up a layer:\n{}",
        up.join("\n")
    );
}

#[test]
fn no_circle_of_imports() {
    let g = graph();
    // Reachability by depth-first search from every module; a circle is a pair of modules
    // that reach each other, neither inside the other.
    let reach = |from: &Module| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.clone()];
        while let Some(m) = stack.pop() {
            for t in g.get(&m).into_iter().flatten() {
                if seen.insert(t.clone()) {
                    stack.push(t.clone());
                }
            }
        }
        seen
    };
    let all: BTreeMap<&Module, BTreeSet<Module>> = g.keys().map(|m| (m, reach(m))).collect();
    // The strongly connected classes; one whose modules all lie inside one of them (a
    // module and its submodules) is ordinary Rust.
    let mut circles = Vec::new();
    let mut done = BTreeSet::new();
    for (a, ra) in &all {
        if done.contains(*a) {
            continue;
        }
        let class: Vec<&Module> = std::iter::once(*a)
            .chain(
                ra.iter()
                    .filter(|b| all.get(b).is_some_and(|rb| rb.contains(*a))),
            )
            .collect();
        let class: BTreeSet<&Module> = class.into_iter().collect();
        done.extend(class.iter().map(|m| (*m).clone()));
        let internal = class.iter().any(|r| class.iter().all(|x| x.starts_with(r)));
        if class.len() > 1 && !internal {
            let names: Vec<String> = class.iter().map(|m| m.join("/")).collect();
            circles.push(names.join(", "));
        }
    }
    assert!(circles.is_empty(), "circles:\n{}", circles.join("\n"));
}

/// The test itself: it sees an upward import and a group import (mutation checks).
#[test]
fn the_reader_sees_imports() {
    let code = code_of(
        "use crate::study::map::Node; // crate::output::x\n#[cfg(test)]\nmod tests {\n    use crate::cli::x;\n}\nfn f() { crate::arith::ad::g(); }",
    );
    let p = crate_paths(&code);
    assert_eq!(
        p,
        vec![
            vec!["study".to_string(), "map".into(), "Node".into()],
            vec!["arith".to_string(), "ad".into(), "g".into()]
        ]
    );
    assert!(std::panic::catch_unwind(|| crate_paths("use crate::{a, b};")).is_err());
    let m = vec!["study".to_string(), "worst".into(), "engine".into()];
    assert_eq!(
        crate_paths_in("use super::super::map::Node; use super::PoseSet;", &m),
        vec![
            vec!["study".to_string(), "map".into(), "Node".into()],
            vec!["study".to_string(), "worst".into(), "PoseSet".into()]
        ]
    );
}
