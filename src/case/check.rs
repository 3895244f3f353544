//! Reading a TOML case to report on it (`magbed check`): every unknown key, wrong type and
//! out-of-range value, each with its file and line, instead of the first only.
//!
//! toml stops at the first key that does not fit the schema; its message carries the line.
//! That line is then set aside (turned into a comment, so the other lines keep their
//! numbers) and the text read again, until it reads or a syntax error leaves nothing to set
//! aside. The values of a case that reads are then checked against their ranges
//! ([`Case::validate_all`]) and each is given the line it is written on.

use std::ops::Range;

use toml::de::{DeTable, DeValue};

use super::{Case, CaseError};

/// At most this many schema errors are collected (each costs one reading of the file).
const MOST: usize = 100;

/// Reads a TOML case as [`Case::from_toml`] does, but returns every error found, in the order
/// of the file (schema errors first, then values outside their ranges).
pub fn check_toml(text: &str, file: &str) -> Result<Case, Vec<CaseError>> {
    let mut errors = Vec::new();
    let mut work = text.to_string();
    let mut set_aside: Vec<String> = Vec::new();
    let case = loop {
        match toml::from_str::<Case>(&work) {
            Ok(case) => break Some(case),
            Err(e) => {
                let message = e.to_string().trim_end().to_string();
                // A key left out by this reader because its value was refused is not missing.
                let missing = e.message().strip_prefix("missing field `").and_then(|m| {
                    m.split('`')
                        .next()
                        .map(|k| set_aside.iter().any(|s| s == k))
                });
                if missing == Some(true) {
                    // A required key whose value was refused: the rest of its table cannot
                    // be read without it.
                    break None;
                }
                errors.push(CaseError::Toml {
                    file: file.to_string(),
                    message,
                });
                let Some(span) = e.span() else { break None };
                match comment_out(&work, span) {
                    Some((next, keys)) if errors.len() < MOST => {
                        work = next;
                        set_aside.extend(keys);
                    }
                    _ => break None,
                }
            }
        }
    };
    if let Some(case) = &case {
        for mut err in case.validate_all(file) {
            if let CaseError::BadValue { place, key, .. } = &mut err
                && place.line.is_none()
            {
                place.line = line_of_key(text, key);
            }
            errors.push(err);
        }
    }
    match case {
        Some(case) if errors.is_empty() => Ok(case),
        _ => Err(errors),
    }
}

/// `text` with the lines that `span` touches turned into comments, and the keys written on
/// them; `None` when they are comments already (no progress) or one is a table header
/// (setting it aside would move its keys into the table above).
fn comment_out(text: &str, span: Range<usize>) -> Option<(String, Vec<String>)> {
    let first = line_index(text, span.start);
    let last = line_index(text, span.end.saturating_sub(1).max(span.start));
    let mut keys = Vec::new();
    let mut changed = false;
    let mut header = false;
    let lines: Vec<String> = text
        .split('\n')
        .enumerate()
        .map(|(n, line)| {
            if n < first || n > last || line.trim_start().starts_with('#') || line.is_empty() {
                return line.to_string();
            }
            if line.trim_start().starts_with('[') {
                header = true;
            }
            if let Some((key, _)) = line.split_once('=') {
                keys.push(key.trim().to_string());
            }
            changed = true;
            format!("# {line}")
        })
        .collect();
    (changed && !header).then(|| (lines.join("\n"), keys))
}

/// The 0-based line of byte `at` of `text`.
fn line_index(text: &str, at: usize) -> usize {
    text.as_bytes()[..at.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
}

/// The 1-based line on which a case key such as `column.cells[0]`, `particles.radius` or
/// `timeline[1].parameters` is written in `text`: the deepest part of the key found (the
/// table of a key that was left to its default, say); `None` if not even its section is.
pub fn line_of_key(text: &str, key: &str) -> Option<usize> {
    let doc = DeTable::parse(text).ok()?;
    // The key up to the first space (`timeline[0].start / end`, `timeline[0] (kind)`).
    let key = key.split([' ', '(']).next().unwrap_or(key);
    let mut span = None;
    let mut here: Option<&DeValue> = None;
    let mut table = Some(doc.get_ref());
    for part in key.split('.') {
        let (name, indices) = match part.split_once('[') {
            Some((name, rest)) => (name, rest),
            None => (part, ""),
        };
        let Some(t) = table.or(match here {
            Some(DeValue::Table(t)) => Some(t),
            _ => None,
        }) else {
            break;
        };
        let Some((_, value)) = t.iter().find(|(k, _)| k.get_ref().as_ref() == name) else {
            break;
        };
        span = Some(value.span());
        here = Some(value.get_ref());
        table = None;
        for index in indices.split('[').map(|i| i.trim_end_matches(']')) {
            let (Ok(i), Some(DeValue::Array(items))) = (index.parse::<usize>(), here) else {
                break;
            };
            let Some(item) = items.get(i) else { break };
            span = Some(item.span());
            here = Some(item.get_ref());
        }
    }
    span.map(|s| line_index(text, s.start) + 1)
}
