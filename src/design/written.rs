//! A validated design written back as a file: each value as it was written.

use super::node::{Node, V};
use super::*;

pub(super) fn mirror(n: &Node) -> Mv {
    match &n.v {
        V::Str(s) => Mv::Str(s.clone()),
        V::Num(s) => Mv::Num(s.clone()),
        V::Array(a) => Mv::Array(a.iter().map(mirror).collect()),
        V::Table(t) => Mv::Table(t.iter().map(|e| (e.key.clone(), mirror(&e.node))).collect()),
        // Validation accepts no other value where a mirror is taken.
        V::Bool(b) => Mv::Str(b.to_string()),
        V::Other(t) => Mv::Str(t.to_string()),
    }
}

pub(super) fn write_value(v: &Mv, out: &mut String) {
    match v {
        Mv::Str(s) => out.push_str(&toml::Value::String(s.clone()).to_string()),
        Mv::Num(s) => out.push_str(s),
        Mv::Array(items) => {
            out.push('[');
            for (k, x) in items.iter().enumerate() {
                if k > 0 {
                    out.push_str(", ");
                }
                write_value(x, out);
            }
            out.push(']');
        }
        Mv::Table(entries) => {
            out.push_str("{ ");
            for (k, (key, x)) in entries.iter().enumerate() {
                if k > 0 {
                    out.push_str(", ");
                }
                out.push_str(key);
                out.push_str(" = ");
                write_value(x, out);
            }
            out.push_str(" }");
        }
    }
}
