//! The one error type of design files: where (file, line, column, key path), and what.

use std::fmt;

use thiserror::Error;

/// What is wrong with a design file.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum DesignErrorKind {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Io(String),
    /// The file name has neither `.toml` nor `.json` at its end.
    #[error("expected a design file ending in .toml or .json")]
    Extension,
    /// Not valid TOML or JSON.
    #[error("invalid {format}: {message}")]
    Syntax {
        /// `TOML` or `JSON`.
        format: &'static str,
        /// The parser's message.
        message: String,
    },
    /// `family` names no known family.
    #[error("unknown family \"{found}\"; expected one of {expected}{}", suggest(.suggestion))]
    UnknownFamily {
        /// What was written.
        found: String,
        /// The known families.
        expected: String,
        /// The nearest known family, if any is near.
        suggestion: Option<String>,
    },
    /// A key this place does not accept.
    #[error("unknown key \"{found}\"; expected one of {expected}{}", suggest(.suggestion))]
    UnknownKey {
        /// The key written.
        found: String,
        /// The keys accepted here.
        expected: String,
        /// The nearest accepted key, if any is near.
        suggestion: Option<String>,
    },
    /// A required key is absent.
    #[error("missing key \"{key}\" ({expected})")]
    MissingKey {
        /// The key.
        key: String,
        /// What it should hold.
        expected: String,
    },
    /// A value of the wrong type or form.
    #[error("expected {expected}, found {found}")]
    Expected {
        /// What is expected here.
        expected: String,
        /// What was written (quoted value or type).
        found: String,
    },
    /// Not the family's number of `[[leg]]` tables (3, or 6 for `gough-stewart`).
    #[error("expected {expected} [[leg]] tables (one per leg, in joint order), found {found}")]
    LegCount {
        /// How many the family has.
        expected: usize,
        /// How many were written.
        found: usize,
    },
    /// A length, angle or ε that must be positive is not.
    #[error("expected {expected} greater than zero, found {found}")]
    NotPositive {
        /// What is expected (e.g. `a length (m, mm, um)`).
        expected: String,
        /// What was written.
        found: String,
    },
    /// A name that is not one of the known ones (a measure, a built-in robot).
    #[error("unknown {what} \"{found}\"; expected one of {expected}{}", suggest(.suggestion))]
    UnknownName {
        /// What kind of name (`measure`, `robot`).
        what: &'static str,
        /// What was written.
        found: String,
        /// The known names.
        expected: String,
        /// The nearest known name, if any is near.
        suggestion: Option<String>,
    },
    /// An invalid accuracy requirement (no target, two targets, a malformed region, …).
    #[error("{0}")]
    Requirement(String),
    /// A geometry that defines no robot (coincident points, a zero direction, …).
    #[error("degenerate geometry: {0}")]
    Degenerate(String),
}

fn suggest(s: &Option<String>) -> String {
    s.as_ref()
        .map(|s| format!(" (did you mean \"{s}\"?)"))
        .unwrap_or_default()
}

/// A design-file error: one message naming the file, the line and column, the key path
/// (`leg[2].platform`, legs and vector components counted from 1), what was expected and
/// what was found.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub struct DesignError {
    /// The file, when the design was read from one.
    pub file: Option<String>,
    /// 1-based line and column of the offending value or key (TOML syntax and TOML values;
    /// JSON syntax errors only: serde_json keeps no positions of values).
    pub position: Option<(usize, usize)>,
    /// Key path of the offending value (empty for file-level errors).
    pub path: String,
    /// What is wrong (boxed: the error stays small).
    pub kind: Box<DesignErrorKind>,
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.file, self.position) {
            (Some(file), Some((l, c))) => write!(f, "{file}:{l}:{c}: ")?,
            (Some(file), None) => write!(f, "{file}: ")?,
            (None, Some((l, c))) => write!(f, "line {l}, column {c}: ")?,
            (None, None) => {}
        }
        if !self.path.is_empty() {
            write!(f, "{}: ", self.path)?;
        }
        write!(f, "{}", self.kind)
    }
}
