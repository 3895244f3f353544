//! Timeline events (App. B.5): a variable (e.g. the inlet factor) follows a function of time
//! between a start and an end time.
//!
//! The thesis lists eight event types and gives two in use: the start-up ramp
//! `INLETFACTOR = 0 + 0 t + 300 t² − 2000 t³` on 0 ≤ t ≤ 0.1 s (reaching 1 at 0.1 s) and the
//! constant 1 afterwards. With `p` the PARAMETERS and t the simulation time (s):
//!
//! | TYPE | value | parameters |
//! |---|---|---|
//! | CONSTANT | `p0` | 1 |
//! | LINEAR | `p0 + p1 t` | 2 |
//! | LINEARTWOPOINT | `p0 + (p1 − p0)(t − START)/(END − START)` (the thesis: "the two parameters are the initial and final value") | 2 |
//! | QUADRATIC | `p0 + p1 t + p2 t²` | 3 |
//! | CUBIC | `p0 + p1 t + p2 t² + p3 t³` | 4 |
//! | EXPONENTIAL | `p0 + p1 exp(p2 t)` | 3 |
//! | POWER | `p0 + p1 t^p2` | 3 |
//! | SINE | `p0 + p1 sin(p2 + p3 t)` (the thesis's example `0.8, 0.2, 0.0, 62.8318` oscillates about 0.8 by 0.2 at 10 Hz) | 4 |
//!
//! The thesis prints the forms of CONSTANT, CUBIC (its example) and LINEARTWOPOINT only; the
//! other forms are magbed's reading (docs/DEVIATIONS.md, R-6), with t the simulation time, as
//! the cubic ramp from t = 0 requires. Where several active events cover the same time, the
//! last one in the file wins; outside every event a variable keeps its base value.

use serde::{Deserialize, Serialize};

use super::error::{CaseError, Place};
use crate::fluid::schedule::{InletSchedule, Law, Piece};

/// The function of time an event follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// `p0`.
    Constant,
    /// `p0 + p1 t`.
    Linear,
    /// From `p0` at START to `p1` at END.
    LinearTwoPoint,
    /// `p0 + p1 t + p2 t²`.
    Quadratic,
    /// `p0 + p1 t + p2 t² + p3 t³`.
    Cubic,
    /// `p0 + p1 exp(p2 t)`.
    Exponential,
    /// `p0 + p1 t^p2`.
    Power,
    /// `p0 + p1 sin(p2 + p3 t)`.
    Sine,
}

impl EventKind {
    /// All eight types of App. B.5.
    pub const ALL: [EventKind; 8] = [
        EventKind::Constant,
        EventKind::Linear,
        EventKind::LinearTwoPoint,
        EventKind::Quadratic,
        EventKind::Cubic,
        EventKind::Exponential,
        EventKind::Power,
        EventKind::Sine,
    ];

    /// The Particle-X spelling (`CONSTANT`, `LINEARTWOPOINT`, ...).
    pub fn particlex_name(self) -> &'static str {
        match self {
            EventKind::Constant => "CONSTANT",
            EventKind::Linear => "LINEAR",
            EventKind::LinearTwoPoint => "LINEARTWOPOINT",
            EventKind::Quadratic => "QUADRATIC",
            EventKind::Cubic => "CUBIC",
            EventKind::Exponential => "EXPONENTIAL",
            EventKind::Power => "POWER",
            EventKind::Sine => "SINE",
        }
    }

    /// The type of a Particle-X name, in any capitalisation.
    pub fn from_particlex(name: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.particlex_name().eq_ignore_ascii_case(name))
    }

    /// How many parameters the type takes.
    pub fn parameter_count(self) -> usize {
        match self {
            EventKind::Constant => 1,
            EventKind::Linear | EventKind::LinearTwoPoint => 2,
            EventKind::Quadratic | EventKind::Exponential | EventKind::Power => 3,
            EventKind::Cubic | EventKind::Sine => 4,
        }
    }
}

/// The variables a timeline may drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variable {
    /// `INLETFACTOR`: multiplies the distributor-plate inlet velocity profile (App. B.2).
    InletFactor,
}

impl Variable {
    /// The Particle-X VARID.
    pub fn particlex_name(self) -> &'static str {
        match self {
            Variable::InletFactor => "INLETFACTOR",
        }
    }

    /// The variable of a VARID, in any capitalisation.
    pub fn from_particlex(name: &str) -> Option<Self> {
        name.eq_ignore_ascii_case("INLETFACTOR")
            .then_some(Variable::InletFactor)
    }
}

/// One timeline event (App. B.5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Event {
    /// The variable driven (VARID).
    pub var: Variable,
    /// Start time, s (START).
    pub start: f64,
    /// End time, s (END), ≥ start.
    pub end: f64,
    /// The function (TYPE).
    pub kind: EventKind,
    /// Whether the event applies (ACTIVE); an inactive event is ignored.
    #[serde(default = "yes")]
    pub active: bool,
    /// The function's parameters (PARAMETERS).
    pub parameters: Vec<f64>,
}

fn yes() -> bool {
    true
}

impl Event {
    /// Checks the event: finite times with start ≤ end, the parameter count of its type,
    /// finite parameters. `place` names where it was read.
    pub fn validate(&self, place: &Place) -> Result<(), CaseError> {
        let bad = |key: &str, value: String, allowed: &str| CaseError::BadValue {
            place: place.clone(),
            key: format!("timeline {key}"),
            value,
            allowed: allowed.to_string(),
        };
        if !self.start.is_finite() || !self.end.is_finite() || self.end < self.start {
            return Err(bad(
                "START/END",
                format!("{} / {}", self.start, self.end),
                "finite times with START ≤ END",
            ));
        }
        let n = self.kind.parameter_count();
        if self.parameters.len() != n || self.parameters.iter().any(|p| !p.is_finite()) {
            return Err(bad(
                "PARAMETERS",
                format!("{:?}", self.parameters),
                &format!(
                    "{} finite numbers for TYPE = {}",
                    n,
                    self.kind.particlex_name()
                ),
            ));
        }
        Ok(())
    }

    /// The event's law with its parameters, for the fluid's schedule
    /// ([`crate::fluid::schedule::Law`], which holds the formulas of the module's table);
    /// the event checked first ([`Event::validate`], `place` naming where it was read).
    pub fn law(&self, place: &Place) -> Result<Law, CaseError> {
        self.validate(place)?;
        // Checked: exactly the type's 1–4 parameters, zero-padded to four here.
        let mut a = [0.0; 4];
        a[..self.parameters.len()].copy_from_slice(&self.parameters);
        Ok(match self.kind {
            EventKind::Constant => Law::Constant(a[0]),
            EventKind::Linear => Law::Linear([a[0], a[1]]),
            EventKind::LinearTwoPoint => Law::LinearTwoPoint([a[0], a[1]]),
            EventKind::Quadratic => Law::Quadratic([a[0], a[1], a[2]]),
            EventKind::Cubic => Law::Cubic(a),
            EventKind::Exponential => Law::Exponential([a[0], a[1], a[2]]),
            EventKind::Power => Law::Power([a[0], a[1], a[2]]),
            EventKind::Sine => Law::Sine(a),
        })
    }
}

/// A timeline: the events of a run, in file order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Timeline {
    /// The events.
    pub events: Vec<Event>,
}

impl Timeline {
    /// The thesis's sample timeline (App. B.5): the cubic start-up ramp of the inlet factor
    /// over 0.1 s, then 1 until 60 s.
    pub fn thesis() -> Self {
        Timeline {
            events: vec![
                Event {
                    var: Variable::InletFactor,
                    start: 0.0,
                    end: 0.1,
                    kind: EventKind::Cubic,
                    active: true,
                    parameters: vec![0.0, 0.0, 300.0, -2000.0],
                },
                Event {
                    var: Variable::InletFactor,
                    start: 0.1,
                    end: 60.0,
                    kind: EventKind::Constant,
                    active: true,
                    parameters: vec![1.0],
                },
            ],
        }
    }

    /// The inlet factor's schedule for the fluid: the active `INLETFACTOR` events in file
    /// order, each checked ([`Event::law`]; `file` names the source in errors). Where several
    /// cover a time the last wins; outside them all the factor is 1.
    pub fn inlet_schedule(&self, file: &str) -> Result<InletSchedule, CaseError> {
        let place = Place {
            file: file.to_string(),
            line: None,
        };
        let pieces = self
            .events
            .iter()
            .filter(|e| e.active && e.var == Variable::InletFactor)
            .map(|e| {
                Ok(Piece {
                    start: e.start,
                    end: e.end,
                    law: e.law(&place)?,
                })
            })
            .collect::<Result<_, CaseError>>()?;
        Ok(InletSchedule { pieces })
    }

    /// Reads Particle-X's timeline format (App. B.5): `BEGIN EVENT` … `END EVENT` blocks of
    /// `KEY = VALUE` lines (VARID, START, END, TYPE, ACTIVE, PARAMETERS; any order, any
    /// capitalisation); `!` starts a comment; parameters separated by commas or spaces;
    /// ACTIVE is a Fortran logical (`.TRUE.`, `.T`, `.FALSE.`, `.F`). `file` names the
    /// source in errors.
    pub fn from_particlex(text: &str, file: &str) -> Result<Self, CaseError> {
        let mut events = Vec::new();
        let mut open: Option<(usize, PartialEvent)> = None;
        for (place, line) in content_lines(text, file) {
            let line_no = place.line.unwrap_or(0);
            if line.eq_ignore_ascii_case("BEGIN EVENT") {
                if let Some((start_line, _)) = open {
                    return Err(CaseError::Syntax {
                        place,
                        text: line.to_string(),
                        expected: format!("END EVENT for the event begun at line {start_line}"),
                    });
                }
                open = Some((line_no, PartialEvent::default()));
                continue;
            }
            if line.eq_ignore_ascii_case("END EVENT") {
                let Some((start_line, partial)) = open.take() else {
                    return Err(CaseError::Syntax {
                        place,
                        text: line.to_string(),
                        expected: "BEGIN EVENT before END EVENT".into(),
                    });
                };
                let block = Place {
                    file: file.to_string(),
                    line: Some(start_line),
                };
                let event = partial.finish(&block)?;
                event.validate(&block)?;
                events.push(event);
                continue;
            }
            let Some((_, partial)) = open.as_mut() else {
                return Err(CaseError::Syntax {
                    place,
                    text: line.to_string(),
                    expected: "BEGIN EVENT, END EVENT or a comment".into(),
                });
            };
            let (key, value) = split_key_value(line, &place)?;
            partial.set(&key, value, &place)?;
        }
        if let Some((start_line, _)) = open {
            return Err(CaseError::Syntax {
                place: Place {
                    file: file.to_string(),
                    line: Some(start_line),
                },
                text: "BEGIN EVENT".into(),
                expected: "a matching END EVENT before the end of the file".into(),
            });
        }
        Ok(Timeline { events })
    }
}

#[derive(Default)]
struct PartialEvent {
    var: Option<Variable>,
    start: Option<f64>,
    end: Option<f64>,
    kind: Option<EventKind>,
    active: Option<bool>,
    parameters: Option<Vec<f64>>,
}

const EVENT_KEYS: &str = "VARID, START, END, TYPE, ACTIVE, PARAMETERS";

impl PartialEvent {
    fn set(&mut self, key: &str, value: &str, place: &Place) -> Result<(), CaseError> {
        let bad = |allowed: &str| CaseError::BadValue {
            place: place.clone(),
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        };
        match key.to_ascii_uppercase().as_str() {
            "VARID" => {
                self.var = Some(Variable::from_particlex(value).ok_or_else(|| bad("INLETFACTOR"))?)
            }
            "START" => self.start = Some(parse_real(value).ok_or_else(|| bad("a real number"))?),
            "END" => self.end = Some(parse_real(value).ok_or_else(|| bad("a real number"))?),
            "TYPE" => {
                self.kind = Some(EventKind::from_particlex(value).ok_or_else(|| {
                    bad("CONSTANT, LINEAR, LINEARTWOPOINT, QUADRATIC, CUBIC, EXPONENTIAL, POWER or SINE")
                })?)
            }
            "ACTIVE" => {
                self.active =
                    Some(parse_logical(value).ok_or_else(|| bad(".TRUE. or .FALSE. (.T, .F)"))?)
            }
            "PARAMETERS" => {
                let list: Option<Vec<f64>> = value
                    .split(|c: char| c == ',' || c.is_whitespace())
                    .filter(|s| !s.is_empty())
                    .map(parse_real)
                    .collect();
                self.parameters =
                    Some(list.ok_or_else(|| bad("real numbers separated by commas or spaces"))?)
            }
            _ => {
                return Err(CaseError::UnknownKey {
                    place: place.clone(),
                    key: key.to_string(),
                    allowed: EVENT_KEYS.to_string(),
                });
            }
        }
        Ok(())
    }

    fn finish(self, block: &Place) -> Result<Event, CaseError> {
        let missing = |key: &str| CaseError::Missing {
            place: block.clone(),
            key: key.to_string(),
            what: "every event needs VARID, START, END, TYPE and PARAMETERS".into(),
        };
        Ok(Event {
            var: self.var.ok_or_else(|| missing("VARID"))?,
            start: self.start.ok_or_else(|| missing("START"))?,
            end: self.end.ok_or_else(|| missing("END"))?,
            kind: self.kind.ok_or_else(|| missing("TYPE"))?,
            active: self.active.unwrap_or(true),
            parameters: self.parameters.ok_or_else(|| missing("PARAMETERS"))?,
        })
    }
}

/// The text of a line before its first `!`.
pub(crate) fn strip_comment(line: &str) -> &str {
    line.split('!').next().unwrap_or("")
}

/// The lines of a Particle-X file that hold something: comments stripped, trimmed, blank
/// lines skipped, each with its place (file and 1-based line).
pub(crate) fn content_lines<'a>(
    text: &'a str,
    file: &'a str,
) -> impl Iterator<Item = (Place, &'a str)> + 'a {
    text.lines().enumerate().filter_map(move |(n, raw)| {
        let line = strip_comment(raw).trim();
        (!line.is_empty()).then(|| {
            (
                Place {
                    file: file.to_string(),
                    line: Some(n + 1),
                },
                line,
            )
        })
    })
}

/// Splits `KEY = VALUE`; the key and value are trimmed.
pub(crate) fn split_key_value<'a>(
    line: &'a str,
    place: &Place,
) -> Result<(String, &'a str), CaseError> {
    match line.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.trim())),
        _ => Err(CaseError::Syntax {
            place: place.clone(),
            text: line.to_string(),
            expected: "KEY = VALUE".into(),
        }),
    }
}

/// A Fortran real: `2.0E-4`, `1E-7`, `0.100`, also with a `D` exponent; finite only.
pub(crate) fn parse_real(s: &str) -> Option<f64> {
    let t = s.trim().replace(['d', 'D'], "e");
    t.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// A Fortran logical: `.TRUE.`, `.T.`, `.T`, `T`, `.FALSE.`, `.F.`, `.F`, `F`, any case.
pub(crate) fn parse_logical(s: &str) -> Option<bool> {
    let t = s.trim().trim_matches('.').to_ascii_uppercase();
    match t.as_str() {
        "TRUE" | "T" => Some(true),
        "FALSE" | "F" => Some(false),
        _ => None,
    }
}
