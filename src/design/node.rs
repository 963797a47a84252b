//! A design file as a tree of values with source spans, from TOML (with spans, through
//! toml's spanned document parser) or JSON (without spans: serde_json keeps none).

use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// A value of the file, with the byte range it was written at (TOML only).
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub span: Option<Range<usize>>,
    pub v: V,
}

/// The kinds of values a design file can hold.
#[derive(Clone, Debug)]
pub(crate) enum V {
    /// A string.
    Str(String),
    /// A plain number, as the text it was written with (`0.35`, `1e-4`, `2`).
    Num(String),
    Bool(bool),
    Array(Vec<Node>),
    /// Entries in the order they were written.
    Table(Vec<Entry>),
    /// Any other TOML value (dates), by type name.
    Other(&'static str),
}

/// One key of a table.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    pub key: String,
    pub key_span: Option<Range<usize>>,
    pub node: Node,
}

impl V {
    /// What the value is, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            V::Str(_) => "a string",
            V::Num(_) => "a number",
            V::Bool(_) => "a boolean",
            V::Array(_) => "an array",
            V::Table(_) => "a table",
            V::Other(t) => t,
        }
    }
}

/// A TOML document as a tree; `Err((message, span))` on a syntax error.
pub(crate) fn from_toml(text: &str) -> Result<Node, (String, Option<Range<usize>>)> {
    let doc = DeTable::parse(text).map_err(|e| (e.message().to_string(), e.span()))?;
    let span = doc.span();
    Ok(Node {
        span: Some(span),
        v: table(doc.get_ref()),
    })
}

fn table(t: &DeTable<'_>) -> V {
    let mut entries: Vec<Entry> = t
        .iter()
        .map(|(k, v)| Entry {
            key: k.get_ref().to_string(),
            key_span: Some(k.span()),
            node: Node {
                span: Some(v.span()),
                v: value(v.get_ref()),
            },
        })
        .collect();
    entries.sort_by_key(|e| e.key_span.as_ref().map_or(0, |s| s.start));
    V::Table(entries)
}

fn value(v: &DeValue<'_>) -> V {
    match v {
        DeValue::String(s) => V::Str(s.to_string()),
        DeValue::Integer(i) if i.radix() == 10 => V::Num(i.as_str().replace('_', "")),
        DeValue::Integer(_) => V::Other("a non-decimal integer"),
        DeValue::Float(f) => V::Num(f.as_str().replace('_', "")),
        DeValue::Boolean(b) => V::Bool(*b),
        DeValue::Datetime(_) => V::Other("a date"),
        DeValue::Array(a) => V::Array(
            a.iter()
                .map(|x| Node {
                    span: Some(x.span()),
                    v: value(x.get_ref()),
                })
                .collect(),
        ),
        DeValue::Table(t) => table(t),
    }
}

/// A JSON document as a tree (no spans); `Err((message, line, column))` on a syntax error.
pub(crate) fn from_json(text: &str) -> Result<Node, (String, usize, usize)> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        let msg = e.to_string();
        // serde_json appends " at line L column C"; the location is reported separately.
        let msg = match msg.find(" at line ") {
            Some(i) => msg[..i].to_string(),
            None => msg,
        };
        (msg, e.line(), e.column())
    })?;
    Ok(json(&v))
}

fn json(v: &serde_json::Value) -> Node {
    use serde_json::Value as J;
    let v = match v {
        J::Null => V::Other("null"),
        J::Bool(b) => V::Bool(*b),
        J::Number(n) => V::Num(n.to_string()),
        J::String(s) => V::Str(s.clone()),
        J::Array(a) => V::Array(a.iter().map(json).collect()),
        J::Object(o) => V::Table(
            o.iter()
                .map(|(k, v)| Entry {
                    key: k.clone(),
                    key_span: None,
                    node: json(v),
                })
                .collect(),
        ),
    };
    Node { span: None, v }
}

/// 1-based line and column (in characters) of a byte offset.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut off = offset.min(text.len());
    while !text.is_char_boundary(off) {
        off -= 1;
    }
    let before = &text[..off];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before, |i| &before[i + 1..])
        .chars()
        .count()
        + 1;
    (line, col)
}
