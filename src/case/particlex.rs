//! Particle-X's own input file (App. B.4): INI-style `[Section]` headers and `KEY = VALUE`
//! lines, `!` comments, blank lines and indentation allowed, Fortran reals (`2.0E-4`) and
//! logicals (`.TRUE.`, `.F`).
//!
//! Each key maps to a key of the TOML [`Case`] (the table below in
//! [`KEYS`]); the case is then checked as a TOML case is. Keys of parts of Particle-X that
//! magbed does not model are accepted and listed as notes: the energy equation
//! (`MAXITERENERGY`, `TOLRESENERGY`, `TOLNORMRESENERGY`), the choice of wall and pair
//! detection and of drag model (magbed has one of each: the six faces, a cell list, Di
//! Felice), Bolitas' `FINGERPRINT`, and `WISDOMLEVEL`. Keys whose meaning the thesis does not
//! give are accepted only at their neutral value (`BXCONSTF`, `BYCONSTF`, `BZCONSTF` = 0;
//! `EXTMAGFLD` 0 or 1), and `RANDOMIZE = .TRUE.` (a clock-based seed) is refused: runs are
//! reproducible.

use toml::{Table, Value};

use super::Case;
use super::error::{CaseError, Place};
use super::timeline::{content_lines, parse_logical, parse_real, split_key_value};

/// How a Particle-X value is read and where it goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// A real number at this dotted TOML path (`[i]` indexes an array).
    Real(&'static str),
    /// A non-negative integer at this path.
    Count(&'static str),
    /// A logical at this path.
    Logical(&'static str),
    /// Accepted and listed as a note: not modelled by magbed.
    Ignored(&'static str),
    /// A key with its own rule (see the module doc).
    Special,
}

/// Every key Particle-X's input may hold: (section, key, target). Sections and keys are
/// matched without regard to case.
pub const KEYS: &[(&str, &str, Target)] = &[
    (
        "Method Choices",
        "CHOICEWALLCOLL",
        Target::Ignored("wall detection: magbed uses the six faces of the column"),
    ),
    (
        "Method Choices",
        "CHOICEPAIRDETECTION",
        Target::Ignored("pair detection: magbed uses a cell list"),
    ),
    (
        "Method Choices",
        "CHOICEDRAGMODEL",
        Target::Ignored("drag model: magbed uses Di Felice (Eqs. 2.2-10..12)"),
    ),
    ("Method Choices", "CHOICEPARTICLEPOSITION", Target::Special),
    ("Method Choices", "CHOICEPMINTEGRATION", Target::Special),
    ("Method Choices", "RANDOMIZE", Target::Special),
    ("Method Choices", "INPUTDISTPLATE", Target::Special),
    ("Column", "COLUMNX", Target::Real("column.width")),
    ("Column", "COLUMNY", Target::Real("column.height")),
    ("Column", "COLUMNZ", Target::Real("column.depth")),
    ("Column", "LVI", Target::Count("column.cells[0]")),
    ("Column", "LVJ", Target::Count("column.cells[1]")),
    ("Column", "LVK", Target::Count("column.cells[2]")),
    ("Column", "CELLRATIO", Target::Count("column.cell_ratio")),
    ("Column", "UINLET", Target::Real("column.u_inlet")),
    ("Control Parameters", "DT", Target::Real("control.dt")),
    (
        "Control Parameters",
        "DTRATIO",
        Target::Count("control.dt_ratio"),
    ),
    (
        "Control Parameters",
        "ENDTIME",
        Target::Real("control.end_time"),
    ),
    (
        "Control Parameters",
        "MAXITERX",
        Target::Count("iterations.x"),
    ),
    (
        "Control Parameters",
        "MAXITERY",
        Target::Count("iterations.y"),
    ),
    (
        "Control Parameters",
        "MAXITERZ",
        Target::Count("iterations.z"),
    ),
    (
        "Control Parameters",
        "MAXITERENERGY",
        Target::Ignored("energy equation not modelled"),
    ),
    (
        "Control Parameters",
        "MAXITERPC",
        Target::Count("iterations.pressure_correction"),
    ),
    (
        "Absolute Residual Tolerances",
        "TOLRESUX",
        Target::Real("tolerances.absolute.ux"),
    ),
    (
        "Absolute Residual Tolerances",
        "TOLRESUY",
        Target::Real("tolerances.absolute.uy"),
    ),
    (
        "Absolute Residual Tolerances",
        "TOLRESUZ",
        Target::Real("tolerances.absolute.uz"),
    ),
    (
        "Absolute Residual Tolerances",
        "TOLRESENERGY",
        Target::Ignored("energy equation not modelled"),
    ),
    (
        "Absolute Residual Tolerances",
        "TOLRESMASS",
        Target::Real("tolerances.absolute.mass"),
    ),
    (
        "Normalized Residual Tolerances",
        "TOLNORMRESUX",
        Target::Real("tolerances.normalized.ux"),
    ),
    (
        "Normalized Residual Tolerances",
        "TOLNORMRESUY",
        Target::Real("tolerances.normalized.uy"),
    ),
    (
        "Normalized Residual Tolerances",
        "TOLNORMRESUZ",
        Target::Real("tolerances.normalized.uz"),
    ),
    (
        "Normalized Residual Tolerances",
        "TOLNORMRESENERGY",
        Target::Ignored("energy equation not modelled"),
    ),
    (
        "Normalized Residual Tolerances",
        "TOLNORMRESMASS",
        Target::Real("tolerances.normalized.mass"),
    ),
    (
        "Relaxation Parameters",
        "RELAXX",
        Target::Real("relaxation.x"),
    ),
    (
        "Relaxation Parameters",
        "RELAXY",
        Target::Real("relaxation.y"),
    ),
    (
        "Relaxation Parameters",
        "RELAXZ",
        Target::Real("relaxation.z"),
    ),
    (
        "Relaxation Parameters",
        "RELAXP",
        Target::Real("relaxation.p"),
    ),
    (
        "Relaxation Parameters",
        "RELAXPC",
        Target::Real("relaxation.pc"),
    ),
    ("Bolitas", "BOLFPS", Target::Real("output.frame_rate")),
    (
        "Bolitas",
        "FINGERPRINT",
        Target::Ignored("Bolitas file fingerprint"),
    ),
    ("Gravity", "GX", Target::Real("gravity.g[0]")),
    ("Gravity", "GY", Target::Real("gravity.g[1]")),
    ("Gravity", "GZ", Target::Real("gravity.g[2]")),
    ("Particles", "NP", Target::Count("particles.count")),
    ("Particles", "RP", Target::Real("particles.radius")),
    ("Particles", "ROP", Target::Real("particles.density")),
    (
        "Particles",
        "XHIP",
        Target::Real("particles.susceptibility"),
    ),
    ("Fluid", "MUF", Target::Real("fluid.viscosity")),
    ("Fluid", "ROF", Target::Real("fluid.density")),
    ("Magnetic Field", "EXTMAGFLD", Target::Special),
    (
        "Magnetic Field",
        "BX0",
        Target::Real("magnetic_field.b0[0]"),
    ),
    (
        "Magnetic Field",
        "BY0",
        Target::Real("magnetic_field.b0[1]"),
    ),
    (
        "Magnetic Field",
        "BZ0",
        Target::Real("magnetic_field.b0[2]"),
    ),
    (
        "Magnetic Field",
        "BXGRAD",
        Target::Real("magnetic_field.gradient[0]"),
    ),
    (
        "Magnetic Field",
        "BYGRAD",
        Target::Real("magnetic_field.gradient[1]"),
    ),
    (
        "Magnetic Field",
        "BZGRAD",
        Target::Real("magnetic_field.gradient[2]"),
    ),
    ("Magnetic Field", "BXCONSTF", Target::Special),
    ("Magnetic Field", "BYCONSTF", Target::Special),
    ("Magnetic Field", "BZCONSTF", Target::Special),
    (
        "Magnetic Field",
        "IMFSWITCH",
        Target::Logical("magnetic_field.interparticle"),
    ),
    (
        "P-W collision parameters",
        "RESTITUTIONPW",
        Target::Real("collision.wall.restitution"),
    ),
    (
        "P-W collision parameters",
        "FRICTIONPW",
        Target::Real("collision.wall.friction"),
    ),
    (
        "P-W collision parameters",
        "STIFFNESSPWN",
        Target::Real("collision.wall.k_n"),
    ),
    (
        "P-W collision parameters",
        "STIFFNESSPWT",
        Target::Real("collision.wall.k_t"),
    ),
    (
        "P-P collision parameters",
        "RESTITUTIONPP",
        Target::Real("collision.pair.restitution"),
    ),
    (
        "P-P collision parameters",
        "FRICTIONPP",
        Target::Real("collision.pair.friction"),
    ),
    (
        "P-P collision parameters",
        "STIFFNESSPPN",
        Target::Real("collision.pair.k_n"),
    ),
    (
        "P-P collision parameters",
        "STIFFNESSPPT",
        Target::Real("collision.pair.k_t"),
    ),
    (
        "Miscellaneous",
        "WISDOMLEVEL",
        Target::Ignored("John Doe's wisdom (App. B.2)"),
    ),
    (
        "Miscellaneous",
        "PROGRESSTIMER",
        Target::Real("output.progress_interval"),
    ),
];

/// The keys a Particle-X input must give (the physics of the run); the rest default to the
/// values of the thesis's sample input.
pub const REQUIRED: &[&str] = &[
    "COLUMNX",
    "COLUMNY",
    "COLUMNZ",
    "LVI",
    "LVJ",
    "LVK",
    "UINLET",
    "DT",
    "DTRATIO",
    "ENDTIME",
    "NP",
    "RP",
    "ROP",
    "MUF",
    "ROF",
    "RESTITUTIONPW",
    "FRICTIONPW",
    "STIFFNESSPWN",
    "STIFFNESSPWT",
    "RESTITUTIONPP",
    "FRICTIONPP",
    "STIFFNESSPPN",
    "STIFFNESSPPT",
];

/// A case read from Particle-X input, with what was accepted but not used.
#[derive(Debug, Clone, PartialEq)]
pub struct ParticlexCase {
    /// The case.
    pub case: Case,
    /// One line per accepted-but-unused key: `KEY = VALUE (why)`.
    pub notes: Vec<String>,
    /// Whether the input set `CHOICEPARTICLEPOSITION = 3` (positions from
    /// `INPUTPARTLOC.TXT`); [`read_input`] alone cannot look for that file and leaves the
    /// close pack Particle-X falls back to, [`read_input_file`] takes the file when it is
    /// there.
    pub positions_from_file: bool,
}

/// The file `CHOICEPARTICLEPOSITION = 3` reads (App. B.2: `INQUIRE (FILE='INPUTPARTLOC.TXT')`),
/// looked for beside the input file.
pub const INPUTPARTLOC: &str = "INPUTPARTLOC.TXT";

/// Reads Particle-X's input file at `path` ([`read_input`]) and, where it sets
/// `CHOICEPARTICLEPOSITION = 3`, starts from `INPUTPARTLOC.TXT` beside it if that file exists
/// (`method.initial_positions = { kind = "file", path = "INPUTPARTLOC.TXT" }`, relative to
/// the input's folder), as Particle-X's `READPARTLOC` does; else the close pack it falls back
/// to, with a note. A file that cannot be read is [`CaseError::Io`].
pub fn read_input_file(path: &std::path::Path) -> Result<ParticlexCase, CaseError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| CaseError::Io {
        file: name.clone(),
        reason: e.to_string(),
    })?;
    let mut read = read_input(&text, &name)?;
    if read.positions_from_file {
        let beside = path.parent().map_or_else(
            || std::path::PathBuf::from(INPUTPARTLOC),
            |d| d.join(INPUTPARTLOC),
        );
        read.notes
            .retain(|n| !n.starts_with("CHOICEPARTICLEPOSITION"));
        if beside.is_file() {
            read.case.method.initial_positions = super::InitialPositions::File {
                path: INPUTPARTLOC.into(),
            };
            read.notes.push(format!(
                "CHOICEPARTICLEPOSITION = 3: positions from {} (READPARTLOC, App. B.2)",
                beside.display()
            ));
        } else {
            read.notes.push(format!(
                "CHOICEPARTICLEPOSITION = 3: {} does not exist, so the beads start from the close pack (ACLOSEPACK), as Particle-X falls back to; `magbed settle --particlex {name} --out {}` writes a settled bed there",
                beside.display(),
                beside.display()
            ));
        }
    }
    Ok(read)
}

/// Reads Particle-X's input file text (App. B.4); `file` names it in errors. A timeline is
/// read separately ([`super::Timeline::from_particlex`]) and put into `case.timeline`.
pub fn read_input(text: &str, file: &str) -> Result<ParticlexCase, CaseError> {
    let mut keys = InputKeys::default();
    let mut section: Option<String> = None;
    for (place, line) in content_lines(text, file) {
        if let Some(name) = line.strip_prefix('[') {
            section = Some(section_header(name, line, place)?);
        } else {
            keys.read_line(section.as_deref(), line, place)?;
        }
    }
    check_required(&keys.seen, file)?;
    let case = assemble_case(keys.table, &keys.origin, file)?;
    Ok(ParticlexCase {
        case,
        notes: keys.notes,
        positions_from_file: keys.positions_from_file,
    })
}

/// What the `KEY = VALUE` lines of a Particle-X input have given so far.
#[derive(Default)]
struct InputKeys {
    /// The case's values at their TOML paths.
    table: Table,
    /// One line per accepted-but-unused key.
    notes: Vec<String>,
    /// The keys read, by their names in [`KEYS`].
    seen: Vec<&'static str>,
    /// Whether `CHOICEPARTICLEPOSITION = 3` was given.
    positions_from_file: bool,
    /// Where each case value came from (case key, Particle-X key, line): a range error of
    /// the case validation is reported at the Particle-X key and line that set it.
    origin: Vec<(&'static str, &'static str, Place)>,
}

/// Checks a `[Section]` header (`name`: the `line` after its `[`): closed by `]` and naming
/// a section of [`KEYS`], without regard to case. Returns the name, trimmed.
fn section_header(name: &str, line: &str, place: Place) -> Result<String, CaseError> {
    let Some(name) = name.strip_suffix(']') else {
        return Err(CaseError::Syntax {
            place,
            text: line.to_string(),
            expected: "[Section Name]".into(),
        });
    };
    let name = name.trim();
    if !KEYS.iter().any(|(s, _, _)| s.eq_ignore_ascii_case(name)) {
        let mut sections: Vec<&str> = KEYS.iter().map(|(s, _, _)| *s).collect();
        sections.dedup();
        return Err(CaseError::UnknownKey {
            place,
            key: format!("[{name}]"),
            allowed: sections.join(", "),
        });
    }
    Ok(name.to_string())
}

/// Checks that `key` is a key of `section` in [`KEYS`] (both without regard to case);
/// returns its name there and its target, else the error listing the section's keys.
fn find_key(
    section: &str,
    key: String,
    place: &Place,
) -> Result<(&'static str, Target), CaseError> {
    let found = KEYS
        .iter()
        .find(|(s, k, _)| s.eq_ignore_ascii_case(section) && k.eq_ignore_ascii_case(&key));
    match found {
        Some((_, canonical, target)) => Ok((canonical, *target)),
        None => {
            let allowed: Vec<&str> = KEYS
                .iter()
                .filter(|(s, _, _)| s.eq_ignore_ascii_case(section))
                .map(|(_, k, _)| *k)
                .collect();
            Err(CaseError::UnknownKey {
                place: place.clone(),
                key,
                allowed: format!("in [{section}]: {}", allowed.join(", ")),
            })
        }
    }
}

impl InputKeys {
    /// Reads one `KEY = VALUE` line under `section` into the case. Errors, in this order:
    /// a line that is not `KEY = VALUE`, a key before any section header, a key not in its
    /// section, a key given twice, a value its target does not accept.
    fn read_line(
        &mut self,
        section: Option<&str>,
        line: &str,
        place: Place,
    ) -> Result<(), CaseError> {
        let (key, value) = split_key_value(line, &place)?;
        let Some(current) = section else {
            return Err(CaseError::Syntax {
                place,
                text: line.to_string(),
                expected: "a [Section] header before the first key".into(),
            });
        };
        let (canonical, target) = find_key(current, key, &place)?;
        if self.seen.contains(&canonical) {
            return Err(CaseError::BadValue {
                place,
                key: canonical.to_string(),
                value: value.to_string(),
                allowed: "each key once".into(),
            });
        }
        self.seen.push(canonical);
        let given = Given {
            canonical,
            value,
            place: &place,
        };
        if let Target::Real(path) | Target::Count(path) | Target::Logical(path) = target {
            self.origin.push((path, canonical, place.clone()));
        }
        match target {
            Target::Real(path) => set(&mut self.table, path, Value::Float(given.real()?)),
            Target::Count(path) => set(&mut self.table, path, Value::Integer(given.count()?)),
            Target::Logical(path) => {
                set(&mut self.table, path, Value::Boolean(given.logical()?));
            }
            Target::Ignored(why) => self.notes.push(format!("{canonical} = {value} ({why})")),
            Target::Special => self.read_special(&given)?,
        }
        Ok(())
    }

    /// Reads a key with its own rule ([`Target::Special`], see the module doc): the start,
    /// the integrator, `RANDOMIZE` and `INPUTDISTPLATE` only `.FALSE.`, `EXTMAGFLD` 0 or 1,
    /// and `BXCONSTF`, `BYCONSTF`, `BZCONSTF` only 0.
    fn read_special(&mut self, given: &Given) -> Result<(), CaseError> {
        match given.canonical {
            "CHOICEPARTICLEPOSITION" => self.read_initial_positions(given)?,
            "CHOICEPMINTEGRATION" => {
                let name = match given.count()? {
                    1 => "euler",
                    2 => "adams-bashforth2",
                    _ => return Err(given.bad("1 (forward Euler) or 2 (Adams–Bashforth 2)")),
                };
                set(&mut self.table, "method.integrator", Value::String(name.into()));
            }
            "RANDOMIZE" => given.refuse_true(
                ".FALSE. (a clock-based seed makes runs irreproducible; set method.seed in a TOML case instead)",
            )?,
            "INPUTDISTPLATE" => given.refuse_true(
                ".FALSE. (a distributor-plate file is not read from Particle-X input; set method.distributor_plate in a TOML case)",
            )?,
            "EXTMAGFLD" => {
                let on = match given.count()? {
                    0 => false,
                    1 => true,
                    _ => {
                        return Err(given.bad(
                            "0 (no field) or 1 (uniform field with linear gradients); the thesis does not describe 2–4",
                        ));
                    }
                };
                set(&mut self.table, "magnetic_field.enabled", Value::Boolean(on));
            }
            _ => {
                // BXCONSTF, BYCONSTF, BZCONSTF: not described by the thesis.
                if given.real()? != 0.0 {
                    return Err(given.bad("0 (the thesis does not describe this term)"));
                }
            }
        }
        Ok(())
    }

    /// Reads `CHOICEPARTICLEPOSITION`: 1 the close pack, 2 a random start, 3 the close pack
    /// with a note and [`ParticlexCase::positions_from_file`] set; anything else is an error.
    fn read_initial_positions(&mut self, given: &Given) -> Result<(), CaseError> {
        let kind = match given.count()? {
            1 => "close-pack",
            2 => "random",
            3 => {
                self.positions_from_file = true;
                self.notes.push(format!(
                    "{} = 3: positions from INPUTPARTLOC.TXT if it exists, else close pack (App. B.2); give method.initial_positions in a TOML case to read a file",
                    given.canonical
                ));
                "close-pack"
            }
            _ => {
                return Err(given.bad(
                    "1 (close pack), 2 (random in the bed volume) or 3 (from INPUTPARTLOC.TXT)",
                ));
            }
        };
        let mut t = Table::new();
        t.insert("kind".into(), Value::String(kind.into()));
        set(&mut self.table, "method.initial_positions", Value::Table(t));
        Ok(())
    }
}

/// One `KEY = VALUE` of the input: the key's name in [`KEYS`], the value's text and the
/// line it is on.
struct Given<'a> {
    canonical: &'static str,
    value: &'a str,
    place: &'a Place,
}

impl Given<'_> {
    /// The error of this value, which lies outside `allowed`.
    fn bad(&self, allowed: &str) -> CaseError {
        CaseError::BadValue {
            place: self.place.clone(),
            key: self.canonical.to_string(),
            value: self.value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    /// Checks that the value is a finite real (Fortran's `2.0E-4`, `1D0` too) and returns it.
    fn real(&self) -> Result<f64, CaseError> {
        parse_real(self.value).ok_or_else(|| self.bad("a real number"))
    }

    /// Checks that the value is a non-negative integer within `i64` and returns it.
    fn count(&self) -> Result<i64, CaseError> {
        self.value
            .trim()
            .parse::<u64>()
            .ok()
            .and_then(|c| i64::try_from(c).ok())
            .ok_or_else(|| self.bad("a non-negative integer"))
    }

    /// Checks that the value is a Fortran logical and returns it.
    fn logical(&self) -> Result<bool, CaseError> {
        parse_logical(self.value).ok_or_else(|| self.bad(".TRUE. or .FALSE. (.T, .F)"))
    }

    /// Checks that the value is a logical and false; true is the error `allowed`.
    fn refuse_true(&self, allowed: &str) -> Result<(), CaseError> {
        if self.logical()? {
            return Err(self.bad(allowed));
        }
        Ok(())
    }
}

/// Checks that every key of [`REQUIRED`] was given; the first missing one (in that list's
/// order) is the error, naming its section.
fn check_required(seen: &[&'static str], file: &str) -> Result<(), CaseError> {
    for key in REQUIRED {
        if !seen.contains(key) {
            let section = KEYS
                .iter()
                .find(|(_, k, _)| k == key)
                .map_or("", |(s, _, _)| *s);
            return Err(CaseError::Missing {
                place: Place {
                    file: file.to_string(),
                    line: None,
                },
                key: (*key).to_string(),
                what: format!("in [{section}]; required keys: {}", REQUIRED.join(", ")),
            });
        }
    }
    Ok(())
}

/// The case of the values read: Particle-X's array defaults filled in, the table converted
/// ([`missing_key`] names a field no key gave) and the case checked as a TOML case is
/// ([`Case::validate`]), a range error placed at the key and line that set the value
/// ([`at_particlex_key`]).
fn assemble_case(
    mut table: Table,
    origin: &[(&'static str, &'static str, Place)],
    file: &str,
) -> Result<Case, CaseError> {
    fill_array_defaults(&mut table);
    let case: Case = Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| missing_key(file, &e.to_string()))?;
    case.validate(file)
        .map_err(|e| at_particlex_key(e, origin))?;
    Ok(case)
}

/// A range error of the case validation at the Particle-X key and line that set the value
/// (`KEY (case.key)`), where `origin` holds one; any other error as it is.
fn at_particlex_key(e: CaseError, origin: &[(&'static str, &'static str, Place)]) -> CaseError {
    match e {
        CaseError::BadValue {
            place,
            key,
            value,
            allowed,
        } => match origin.iter().find(|(path, _, _)| *path == key) {
            Some((_, canonical, at)) => CaseError::BadValue {
                place: at.clone(),
                key: format!("{canonical} ({key})"),
                value,
                allowed,
            },
            None => CaseError::BadValue {
                place,
                key,
                value,
                allowed,
            },
        },
        other => other,
    }
}

/// The error of a case table that does not convert: a field the schema needs and no
/// Particle-X key gave is named by its Particle-X key and section (toml's message says
/// "missing field `ux`" … "in `tolerances.absolute`"); anything else is toml's message.
fn missing_key(file: &str, message: &str) -> CaseError {
    let quoted = |after: &str| -> Option<String> {
        let rest = &message[message.find(after)? + after.len()..];
        let rest = rest.strip_prefix('`')?;
        Some(rest[..rest.find('`')?].to_string())
    };
    if let (Some(field), Some(parent)) = (quoted("missing field "), quoted("in ")) {
        let path = format!("{parent}.{field}");
        let found = KEYS.iter().find(|(_, _, t)| {
            matches!(t, Target::Real(p) | Target::Count(p) | Target::Logical(p) if *p == path)
        });
        if let Some((section, key, _)) = found {
            return CaseError::Missing {
                place: Place {
                    file: file.to_string(),
                    line: None,
                },
                key: (*key).to_string(),
                what: format!("in [{section}] (case key {path})"),
            };
        }
    }
    CaseError::Toml {
        file: file.to_string(),
        message: message.trim_end().to_string(),
    }
}

/// Particle-X's defaults for arrays given only in part: gravity (0, −9.81, 0), a zero field
/// and gradient.
fn fill_array_defaults(table: &mut Table) {
    let defaults: [(&str, [f64; 3]); 3] = [
        ("gravity.g", crate::constants::GRAVITY),
        ("magnetic_field.b0", [0.0; 3]),
        ("magnetic_field.gradient", [0.0; 3]),
    ];
    for (path, values) in defaults {
        for (k, v) in values.iter().enumerate() {
            let item = format!("{path}[{k}]");
            if get(table, &item).is_none() {
                set(table, leak(item), Value::Float(*v));
            }
        }
    }
}

fn leak(s: String) -> &'static str {
    // Only the six array-item paths above are ever built; leaking them is bounded.
    Box::leak(s.into_boxed_str())
}

/// Splits `a.b[2]` into (["a", "b"], Some(2)).
fn parse_path(path: &str) -> (Vec<&str>, Option<usize>) {
    match path.split_once('[') {
        Some((head, idx)) => (
            head.split('.').collect(),
            idx.trim_end_matches(']').parse().ok(),
        ),
        None => (path.split('.').collect(), None),
    }
}

fn get<'a>(table: &'a Table, path: &str) -> Option<&'a Value> {
    let (parts, index) = parse_path(path);
    let mut t = table;
    for p in &parts[..parts.len() - 1] {
        t = t.get(*p)?.as_table()?;
    }
    let v = t.get(parts[parts.len() - 1])?;
    match index {
        Some(i) => v
            .as_array()?
            .get(i)
            .filter(|x| !matches!(x, Value::String(s) if s.is_empty())),
        None => Some(v),
    }
}

/// Sets a value at a dotted path; `[i]` grows an array (filling holes with empty strings,
/// which [`fill_array_defaults`] replaces).
fn set(table: &mut Table, path: &str, value: Value) {
    let (parts, index) = parse_path(path);
    let mut t = table;
    for p in &parts[..parts.len() - 1] {
        t = t
            .entry(p.to_string())
            .or_insert_with(|| Value::Table(Table::new()))
            .as_table_mut()
            .expect("paths in KEYS never put a value where a table goes");
    }
    let last = parts[parts.len() - 1].to_string();
    match index {
        Some(i) => {
            let arr = t
                .entry(last)
                .or_insert_with(|| Value::Array(Vec::new()))
                .as_array_mut()
                .expect("array paths in KEYS hold arrays");
            while arr.len() <= i {
                arr.push(Value::String(String::new()));
            }
            arr[i] = value;
        }
        None => {
            t.insert(last, value);
        }
    }
}
