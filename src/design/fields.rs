//! Reading one field of a design file: quantities, points, directions, modes and strokes,
//! each checked and located (file, key path, span) for the error message.

use std::ops::Range;

use super::node::{Entry, Node, V};
use super::*;
use crate::arith::quantity::{parse_quantity, Kind, QuantityError};
use crate::arith::scalar::Real;

/// An error before the file and line are known.
pub(super) struct Fail {
    pub(super) span: Option<Range<usize>>,
    pub(super) path: String,
    pub(super) kind: DesignErrorKind,
}

pub(super) type R<T> = Result<T, Box<Fail>>;

pub(super) fn fail<T>(node_span: &Option<Range<usize>>, path: &str, kind: DesignErrorKind) -> R<T> {
    Err(Box::new(Fail {
        span: node_span.clone(),
        path: path.to_string(),
        kind,
    }))
}

pub(super) fn found(n: &Node) -> String {
    match &n.v {
        V::Str(s) => format!("\"{s}\""),
        V::Num(s) => s.clone(),
        other => other.type_name().to_string(),
    }
}

pub(super) fn expected<T>(n: &Node, path: &str, what: impl Into<String>) -> R<T> {
    fail(
        &n.span,
        path,
        DesignErrorKind::Expected {
            expected: what.into(),
            found: found(n),
        },
    )
}

/// The nearest of `names` to `s` by edit distance, if it is near (at most a third of the
/// length, at least 2 edits allowed).
pub(crate) fn nearest(s: &str, names: &[&str]) -> Option<String> {
    // Ties go to the longer common prefix (`3rr` → `3rrr`, not `3rpr`).
    let prefix = |n: &str| s.chars().zip(n.chars()).take_while(|(a, b)| a == b).count();
    names
        .iter()
        .map(|n| (strsim::levenshtein(s, n), *n))
        .filter(|(d, n)| *d <= (n.len() / 3).max(2))
        .min_by_key(|(d, n)| (*d, usize::MAX - prefix(n)))
        .map(|(_, n)| n.to_string())
}

/// The entries of a table node, after checking that every key is one of `allowed`.
pub(super) fn table<'a>(n: &'a Node, path: &str, allowed: &[&str]) -> R<&'a [Entry]> {
    let V::Table(entries) = &n.v else {
        return expected(n, path, "a table");
    };
    for e in entries {
        if !allowed.contains(&e.key.as_str()) {
            return fail(
                &e.key_span.clone().or(n.span.clone()),
                &join(path, &e.key),
                DesignErrorKind::UnknownKey {
                    found: e.key.clone(),
                    expected: allowed.join(", "),
                    suggestion: nearest(&e.key, allowed),
                },
            );
        }
    }
    Ok(entries)
}

pub(super) fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

pub(super) fn get<'a>(entries: &'a [Entry], key: &str) -> Option<&'a Node> {
    entries.iter().find(|e| e.key == key).map(|e| &e.node)
}

pub(super) fn require<'a>(
    entries: &'a [Entry],
    table: &Node,
    path: &str,
    key: &str,
    what: &str,
) -> R<&'a Node> {
    get(entries, key).ok_or_else(|| {
        Box::new(Fail {
            span: table.span.clone(),
            path: path.to_string(),
            kind: DesignErrorKind::MissingKey {
                key: key.to_string(),
                expected: what.to_string(),
            },
        })
    })
}

/// A quantity of a kind.
pub(super) fn quantity(n: &Node, path: &str, kind: Kind) -> R<Real> {
    let text = match &n.v {
        V::Str(s) | V::Num(s) => s,
        _ => return expected(n, path, kind.to_string()),
    };
    parse_quantity(text, kind).or_else(|e| {
        let kind_err = match e {
            QuantityError::WrongKind { found: f, .. } => DesignErrorKind::Expected {
                expected: kind.to_string(),
                found: format!("{} ({})", found(n), f.noun()),
            },
            QuantityError::UnknownUnit { unit, .. } => DesignErrorKind::Expected {
                expected: kind.to_string(),
                found: format!("{} (unknown unit \"{unit}\")", found(n)),
            },
            _ => DesignErrorKind::Expected {
                expected: kind.to_string(),
                found: found(n),
            },
        };
        fail(&n.span, path, kind_err)
    })
}

/// A quantity that must be `> 0`.
pub(super) fn positive(n: &Node, path: &str, kind: Kind) -> R<Real> {
    let r = quantity(n, path, kind)?;
    if !(r.iv.inf() > 0.0) {
        return fail(
            &n.span,
            path,
            DesignErrorKind::NotPositive {
                expected: kind.to_string(),
                found: found(n),
            },
        );
    }
    Ok(r)
}

/// The items of an array of exactly `len` values.
pub(super) fn array<'a>(n: &'a Node, path: &str, len: usize, what: &str) -> R<&'a [Node]> {
    match &n.v {
        V::Array(items) if items.len() == len => Ok(items),
        V::Array(items) => fail(
            &n.span,
            path,
            DesignErrorKind::Expected {
                expected: what.to_string(),
                found: format!("an array of {} values", items.len()),
            },
        ),
        _ => expected(n, path, what),
    }
}

pub(super) fn item_path(path: &str, k: usize) -> String {
    format!("{path}[{}]", k + 1)
}

/// `(cos a, sin a)` of a polar angle: exact for whole multiples of 30°, else enclosed.
pub(super) fn unit_of(n: &Node, path: &str) -> R<([Real; 2], bool)> {
    let a = quantity(n, path, Kind::Angle)?;
    if let V::Str(s) | V::Num(s) = &n.v {
        let t = s.trim();
        if let Some(num) = t.strip_suffix("deg").or_else(|| t.strip_suffix('°')) {
            if let Ok(k) = num.trim().parse::<i64>() {
                if let Some(u) = exact_unit_deg(k) {
                    return Ok((u, true));
                }
            }
        }
    }
    let (s, c) = a.iv.sin_cos();
    let (sf, cf) = a.f.sin_cos();
    Ok(([Real { iv: c, f: cf }, Real { iv: s, f: sf }], false))
}

/// A planar point: two lengths, or `{ radius, angle }`.
pub(super) fn point(n: &Node, path: &str) -> R<[Real; 2]> {
    const WHAT: &str =
        "a point: an array of two lengths, or { radius = <length>, angle = <angle> }";
    if let V::Table(_) = &n.v {
        let e = table(n, path, &["radius", "angle"])?;
        let r = quantity(
            require(e, n, path, "radius", "a length")?,
            &join(path, "radius"),
            Kind::Length,
        )?;
        let (u, _) = unit_of(
            require(e, n, path, "angle", "an angle")?,
            &join(path, "angle"),
        )?;
        return Ok([r.scaled(u[0]), r.scaled(u[1])]);
    }
    let items = array(n, path, 2, WHAT)?;
    Ok([
        quantity(&items[0], &item_path(path, 0), Kind::Length)?,
        quantity(&items[1], &item_path(path, 1), Kind::Length)?,
    ])
}

/// A planar direction: two numbers of any common unit (lengths), or `{ angle }` (unit).
pub(super) fn direction(n: &Node, path: &str) -> R<([Real; 2], bool)> {
    const WHAT: &str = "a direction: an array of two lengths, or { angle = <angle> }";
    if let V::Table(_) = &n.v {
        let e = table(n, path, &["angle"])?;
        return unit_of(
            require(e, n, path, "angle", "an angle")?,
            &join(path, "angle"),
        );
    }
    let items = array(n, path, 2, WHAT)?;
    let v = [
        quantity(&items[0], &item_path(path, 0), Kind::Length)?,
        quantity(&items[1], &item_path(path, 1), Kind::Length)?,
    ];
    if v.iter().all(|c| c.iv.contains(0.0)) {
        return fail(
            &n.span,
            path,
            DesignErrorKind::Degenerate("the guide direction has length 0".into()),
        );
    }
    Ok((v, false))
}

/// A dimensionless number (decimal or expression).
pub(super) fn number(n: &Node, path: &str) -> R<Real> {
    const WHAT: &str = "a number (a decimal, or an expression such as \"-1/sqrt(3)\")";
    match &n.v {
        V::Str(s) | V::Num(s) => match expr::eval(s) {
            Some(r) => Ok(r),
            None => expected(n, path, WHAT),
        },
        _ => expected(n, path, WHAT),
    }
}

/// A 3-vector of dimensionless numbers, not zero.
pub(super) fn vec3(n: &Node, path: &str) -> R<[Real; 3]> {
    let items = array(n, path, 3, "an array of three numbers")?;
    let v = [
        number(&items[0], &item_path(path, 0))?,
        number(&items[1], &item_path(path, 1))?,
        number(&items[2], &item_path(path, 2))?,
    ];
    if v.iter().all(|c| c.iv.contains(0.0)) {
        return fail(
            &n.span,
            path,
            DesignErrorKind::Degenerate("the vector has length 0".into()),
        );
    }
    Ok(v)
}

pub(super) fn mode(n: Option<&Node>, path: &str) -> R<i8> {
    let Some(n) = n else { return Ok(1) };
    match &n.v {
        V::Str(s) if s == "+" => Ok(1),
        V::Str(s) if s == "-" => Ok(-1),
        _ => expected(n, path, "\"+\" or \"-\""),
    }
}

pub(super) fn stroke(n: Option<&Node>, path: &str, kind: Kind) -> R<Option<[Real; 2]>> {
    let Some(n) = n else { return Ok(None) };
    let what = format!("[min, max]: an array of two quantities, {kind}");
    let items = array(n, path, 2, &what)?;
    let lo = quantity(&items[0], &item_path(path, 0), kind)?;
    let hi = quantity(&items[1], &item_path(path, 1), kind)?;
    if !(lo.iv.sup() < hi.iv.inf()) {
        return fail(
            &n.span,
            path,
            DesignErrorKind::Expected {
                expected: "[min, max] with min < max".into(),
                found: format!("[{}, {}]", found(&items[0]), found(&items[1])),
            },
        );
    }
    Ok(Some([lo, hi]))
}

/// Whether two points certainly differ (some coordinate's difference excludes 0).
pub(super) fn differ<const K: usize>(a: &[Real; K], b: &[Real; K]) -> bool {
    (0..K).any(|k| !(a[k].iv - b[k].iv).contains(0.0))
}

/// Pairwise distinct points, or a degenerate-geometry error naming them.
pub(super) fn distinct(points: &[[Real; 2]; 3], what: &str, letter: &str, legs: &[&Node]) -> R<()> {
    for i in 0..3 {
        for j in i + 1..3 {
            if !differ(&points[i], &points[j]) {
                return fail(
                    &legs[j].span,
                    &format!("leg[{}]", j + 1),
                    DesignErrorKind::Degenerate(format!(
                        "{what} {letter}{} and {letter}{} coincide",
                        i + 1,
                        j + 1
                    )),
                );
            }
        }
    }
    Ok(())
}
