//! The case reference (`docs/CASE.md`, `magbed case reference`): every key of a TOML case
//! with its unit, its default, what is allowed, the Particle-X key it comes from and its
//! meaning, all read from the schema itself rather than written a second time.
//!
//! - the keys and their meanings: the fields of the case's structs and their doc comments
//!   (this module reads `src/case/mod.rs` and `src/case/timeline.rs` as text);
//! - the default: the key left out of the thesis's sample case, read back (or *required*
//!   when the case does not read without it);
//! - what is allowed: the message of the check that refuses a value outside every range (a
//!   NaN for a real, 0 for a count, an unknown name for a choice);
//! - the unit: the unit in that message;
//! - the Particle-X key: the table of [`super::particlex::KEYS`], or the key the doc comment
//!   names.

use toml::{Table, Value};

use super::particlex::{KEYS, Target};
use super::{Case, CaseError, THESIS_SAMPLE_TOML};

const CASE_SOURCE: &str = include_str!("mod.rs");
const TIMELINE_SOURCE: &str = include_str!("timeline.rs");

/// One field of a struct of the case schema.
struct Field {
    owner: String,
    name: String,
    ty: String,
    doc: String,
}

/// The public fields of the public structs of `source`, with their doc comments.
fn fields(source: &str) -> Vec<Field> {
    let mut out = Vec::new();
    let mut owner: Option<String> = None;
    let mut doc: Vec<String> = Vec::new();
    for line in source.lines() {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix("pub struct ") {
            owner = rest.split([' ', '{', '<', '(']).next().map(str::to_string);
            doc.clear();
        } else if let Some(d) = t.strip_prefix("///") {
            doc.push(d.trim().to_string());
        } else if t.starts_with("#[") {
        } else if let (Some(o), Some(rest)) = (&owner, t.strip_prefix("pub ")) {
            if let Some((name, ty)) = rest.split_once(':')
                && !rest.starts_with("fn ")
            {
                out.push(Field {
                    owner: o.clone(),
                    name: name.trim().to_string(),
                    ty: ty.trim().trim_end_matches(',').to_string(),
                    doc: doc.join(" "),
                });
            }
            doc.clear();
        } else {
            if t == "}" {
                owner = None;
            }
            doc.clear();
        }
    }
    out
}

/// The struct a field's type names, if it is one of the schema's (`Option<Column>`,
/// `Vec<Event>`, `Residuals`).
fn struct_of<'a>(ty: &str, all: &'a [Field]) -> Option<&'a str> {
    let inner = ty
        .trim_start_matches("Option<")
        .trim_start_matches("Vec<")
        .trim_end_matches('>');
    all.iter()
        .find(|f| f.owner == inner)
        .map(|f| f.owner.as_str())
}

/// One key of the reference.
struct Row {
    key: String,
    unit: String,
    default: String,
    allowed: String,
    particlex: String,
    meaning: String,
}

/// The leaf keys under struct `owner` (path prefix `prefix`), in the order of the source.
fn walk(owner: &str, prefix: &str, all: &[Field], out: &mut Vec<(String, String, String)>) {
    for f in all.iter().filter(|f| f.owner == owner) {
        let key = if prefix.is_empty() {
            f.name.clone()
        } else {
            format!("{prefix}.{}", f.name)
        };
        match struct_of(&f.ty, all) {
            Some(s) if f.ty.starts_with("Vec<") => walk(s, &format!("{key}[]"), all, out),
            Some(s) => walk(s, &key, all, out),
            None => out.push((key, f.ty.clone(), f.doc.clone())),
        }
    }
}

/// The value at a dotted key (`a.b`, `timeline[].start` meaning the first entry) of a table.
fn get_mut<'a>(table: &'a mut Table, key: &str) -> Option<(&'a mut Table, String)> {
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts.pop()?.to_string();
    let mut here = table;
    for p in parts {
        here = match p.strip_suffix("[]") {
            Some(name) => here
                .get_mut(name)?
                .as_array_mut()?
                .first_mut()?
                .as_table_mut()?,
            None => here.get_mut(p)?.as_table_mut()?,
        };
    }
    Some((here, last))
}

fn sample() -> Table {
    let case = Case::from_toml(THESIS_SAMPLE_TOML, "sample").expect("the sample reads");
    Table::try_from(&case).expect("a case serialises")
}

/// What the case reads as, or the error's message.
fn read(table: Table) -> Result<Case, String> {
    Value::Table(table)
        .try_into::<Case>()
        .map_err(|e| e.to_string())
}

/// The default of `key`: the value read back with the key left out, or *required*.
fn default_of(key: &str, ty: &str) -> String {
    let mut t = sample();
    let Some((table, last)) = get_mut(&mut t, key) else {
        return "—".into();
    };
    table.remove(&last);
    match read(t) {
        Err(e) if e.contains("missing field") => "required".into(),
        Err(e) => format!("({e})"),
        Ok(case) => {
            let mut back = Table::try_from(&case).expect("a case serialises");
            match get_mut(&mut back, key).and_then(|(t, l)| t.get(&l).cloned()) {
                Some(v) => format!("`{}`", v.to_string().replace('|', "\\|")),
                // An optional key, or one a case does not write at its default (its meaning
                // names the default).
                None if ty.starts_with("Option<") => "none".into(),
                None => "as *meaning* says".into(),
            }
        }
    }
}

/// What is allowed for `key` of Rust type `ty`: the message that refuses a value outside
/// every range.
fn allowed_of(key: &str, ty: &str) -> String {
    let probe: Option<Value> = match ty {
        "f64" => Some(Value::Float(f64::NAN)),
        "usize" | "u64" => Some(Value::Integer(0)),
        "bool" => return "`true` or `false`".into(),
        "String" => return "text".into(),
        "Option<String>" => return "a file name; absent: none".into(),
        "Vec<f64>" => return "finite numbers, as many as the `kind` takes (App. B.5)".into(),
        _ if ty.starts_with("[f64;") => None,
        _ if ty.starts_with("[usize;") => None,
        _ => Some(Value::String("?".into())),
    };
    let mut t = sample();
    let Some((table, last)) = get_mut(&mut t, key) else {
        return "—".into();
    };
    // A key the sample does not write (left at its default) is probed all the same.
    if let Some(p) = &probe
        && !table.contains_key(&last)
    {
        table.insert(last.clone(), p.clone());
    }
    let slot = table.get_mut(&last);
    match (probe, slot) {
        (Some(p), Some(Value::Table(inner))) => {
            // An internally tagged choice: its `kind`.
            inner.insert("kind".into(), p);
        }
        (Some(p), Some(v)) => *v = p,
        (None, Some(Value::Array(items))) if !items.is_empty() => {
            items[0] = if ty.contains("usize") {
                Value::Integer(0)
            } else {
                Value::Float(f64::NAN)
            };
        }
        _ => return "—".into(),
    }
    match read(t) {
        Err(e) => match e.split_once("expected ") {
            Some((_, what)) => {
                let what = what.lines().next().unwrap_or("").trim();
                match what.strip_prefix("one of ") {
                    Some(list) => format!("one of {list}"),
                    None => format!("one of {what}"),
                }
            }
            None => format!("({})", e.trim()),
        },
        Ok(case) => {
            let path = key.replace("[]", "[0]");
            case.validate_all("reference")
                .into_iter()
                .find_map(|err| match err {
                    CaseError::BadValue {
                        key: k, allowed, ..
                    } if k == path || k.starts_with(&format!("{path}[")) => Some(allowed),
                    CaseError::BadValue {
                        key: k, allowed, ..
                    } if path.starts_with("timeline[0].") && k.starts_with("timeline[0]") => {
                        Some(allowed)
                    }
                    _ => None,
                })
                .unwrap_or_else(|| match ty {
                    "usize" | "u64" => "any whole number ≥ 0".into(),
                    _ => "any".into(),
                })
        }
    }
}

/// The unit an allowed-message ends with (`> 0 m`, `finite T/m`), or `1`.
fn unit_of(allowed: &str) -> String {
    const UNITS: &[&str] = &[
        "m/s²", "m/s", "kg/m³", "Pa·s", "N/m", "T/m", "frames/s", "m", "s", "T",
    ];
    let last = allowed
        .split([' ', ','])
        .rfind(|w| !w.is_empty())
        .unwrap_or("");
    UNITS
        .iter()
        .find(|u| **u == last)
        .map_or("1".into(), |u| (*u).to_string())
}

/// The Particle-X key(s) of `key`: from [`KEYS`], else the upper-case names the doc quotes.
fn particlex_of(key: &str, doc: &str) -> String {
    let mut names: Vec<String> = KEYS
        .iter()
        .filter(|(_, _, target)| match target {
            Target::Real(p) | Target::Count(p) | Target::Logical(p) => {
                *p == key || p.strip_prefix(key).is_some_and(|r| r.starts_with('['))
            }
            _ => false,
        })
        .map(|(_, name, _)| format!("`{name}`"))
        .collect();
    if names.is_empty() {
        for quoted in doc.split('`').skip(1).step_by(2) {
            if quoted.len() > 2
                && quoted
                    .chars()
                    .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit())
            {
                names.push(format!("`{quoted}`"));
            }
        }
    }
    names.join(", ")
}

/// Every key of a TOML case, in the order of the schema.
fn rows() -> Vec<Row> {
    let mut all = fields(CASE_SOURCE);
    all.extend(fields(TIMELINE_SOURCE));
    let mut leaves = Vec::new();
    walk("Case", "", &all, &mut leaves);
    leaves
        .into_iter()
        .map(|(key, ty, doc)| {
            let allowed = allowed_of(&key, &ty);
            Row {
                unit: unit_of(&allowed),
                default: default_of(&key, &ty),
                particlex: particlex_of(&key, &doc),
                meaning: doc.replace('|', "\\|"),
                allowed: allowed.replace('|', "\\|"),
                key,
            }
        })
        .collect()
}

/// `docs/CASE.md`: the reference as Markdown, one table per section.
pub fn markdown() -> String {
    let mut out = String::from(
        "# Case reference\n\n\
         Every key of a TOML case (`magbed run CASE.toml`, `magbed check CASE.toml`), by \
         section. Generated from the schema by `magbed case reference > docs/CASE.md` \
         (`src/case/reference.rs`; `tests/case_reference.rs` fails when this file is out of \
         date). `magbed case default` prints the embedded default case as commented TOML to \
         start from.\n\n\
         - *default*: the value when the key is left out (*required*: the case does not read \
         without it; a whole section may be left out when none of its keys is required);\n\
         - *allowed*: what the case's checks accept (`magbed check` names every value outside \
         it with its file and line);\n\
         - *unit*: SI, `1` for a pure number;\n\
         - *Particle-X*: the key of Particle-X's input (App. B.4) it comes from, read by \
         `magbed run --particlex INPUT`.\n",
    );
    let mut section = String::new();
    for r in rows() {
        let head = match r.key.split_once('.') {
            Some((s, _)) => s.to_string(),
            None => String::new(),
        };
        if head != section || out.ends_with(".\n") {
            section = head;
            let title = if section.is_empty() {
                "top level".to_string()
            } else if section.ends_with("[]") {
                format!("`[[{}]]`", section.trim_end_matches("[]"))
            } else {
                format!("`[{section}]`")
            };
            out.push_str(&format!(
                "\n## {title}\n\n| key | unit | default | allowed | Particle-X | meaning |\n|---|---|---|---|---|---|\n"
            ));
        }
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            r.key, r.unit, r.default, r.allowed, r.particlex, r.meaning
        ));
    }
    out
}
