//! Errors of the case readers: every one names the file, the place, the key, the value and
//! what is allowed.

use thiserror::Error;

/// Where in an input file something was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    /// The file (or a label such as `<embedded default>`).
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{l}", self.file),
            None => write!(f, "{}", self.file),
        }
    }
}

/// A case file, Particle-X input or timeline that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A line that is not `[Section]`, `KEY = VALUE`, a comment or blank.
    #[error("{place}: cannot parse '{text}': {expected}")]
    Syntax {
        /// Where.
        place: Place,
        /// The offending text.
        text: String,
        /// What the line should look like.
        expected: String,
    },
    /// A key (or section) this reader does not know.
    #[error("{place}: unknown key '{key}' (allowed: {allowed})")]
    UnknownKey {
        /// Where.
        place: Place,
        /// The key as written.
        key: String,
        /// The keys allowed there.
        allowed: String,
    },
    /// A value of the wrong type or outside its range.
    #[error("{place}: {key} = {value} is not allowed; allowed: {allowed}")]
    BadValue {
        /// Where.
        place: Place,
        /// The key (section.key).
        key: String,
        /// The value as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A TOML case file that does not parse or does not match the case schema (unknown key,
    /// wrong type); toml's message carries the line, column and key.
    #[error("{file}: {message}")]
    Toml {
        /// The file.
        file: String,
        /// toml's message.
        message: String,
    },
    /// A required key is absent.
    #[error("{place}: missing {key} ({what})")]
    Missing {
        /// The file (and the block that lacks it).
        place: Place,
        /// The key.
        key: String,
        /// What it is.
        what: String,
    },
}
