//! The experiment of Ch. 3 and Ch. 5.1 as data: the 56 conditions of Table 5.1, the flow
//! rates of Table 3.1, the coil fields of Table 3.2 and the physical properties of Ch. 3 /
//! App. B.4.
//!
//! The fixtures under `fixtures/` are embedded in the binary with `include_str!`, so the
//! loaders [`table_5_1`], [`flow_rates`], [`fields`] and [`properties`] work anywhere. The
//! parsers [`parse_table_5_1`], [`parse_flow_rates`], [`parse_fields`] and
//! [`parse_properties`] read any text of the same format and report a malformed input as an
//! [`ExperimentError`] naming the file, the line, the column and the offending value.
//!
//! Symbols (EQUATIONS.md, Ch. 3 and 5.1): u0 superficial velocity (m/s), B0 applied field (T),
//! ε voidage, Re_p particle Reynolds number (Eq. 5.1-3), Б chain strength (Eq. 5.1-4),
//! Д drag correction factor (Ch. 5.1, modelled by Eq. 5.2-3).
//!
//! Known issue K-10 (Table 3.1, 6 LPM) is carried by the flow-rate fixture: [`FlowRate::q`]
//! holds the reading 1.04×10⁻⁴ m³/s and [`FlowRate::q_as_printed`] the printed 1.04×10⁻⁵.
//!
//! ```
//! let rows = magbed::bed::experiment::table_5_1();
//! assert_eq!(rows.len(), 56);
//! assert_eq!(rows[0].case, "4LPM 0A");
//! ```

use std::collections::BTreeMap;
use std::fmt::Display;
use std::ops::Range;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use thiserror::Error;
use toml::Spanned;

use crate::properties::{Fluid, Particle};

/// The text of `fixtures/table_5_1.tsv` (a verbatim copy of the shared Table 5.1 data).
pub const TABLE_5_1_TSV: &str = include_str!("../../fixtures/table_5_1.tsv");
/// The text of `fixtures/table_3_1.toml` (flow rates, Table 3.1, K-10).
pub const TABLE_3_1_TOML: &str = include_str!("../../fixtures/table_3_1.toml");
/// The text of `fixtures/table_3_2.toml` (coil currents and fields, Table 3.2).
pub const TABLE_3_2_TOML: &str = include_str!("../../fixtures/table_3_2.toml");
/// The text of `fixtures/properties.toml` (beads, water, column, gravity; Ch. 3, App. B.4).
pub const PROPERTIES_TOML: &str = include_str!("../../fixtures/properties.toml");

/// The header of the Table 5.1 TSV, in order.
pub const TABLE_5_1_COLUMNS: [&str; 9] = [
    "case",
    "flow_lpm",
    "current_a",
    "u0_m_per_s",
    "b0_t",
    "voidage",
    "re_p",
    "chain_strength",
    "drag_factor",
];

/// One experimental condition of Table 5.1 (Ch. 5.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Condition {
    /// Case label as printed, `"{flow}LPM {current}A"`, e.g. `"6LPM 20A"`.
    pub case: String,
    /// Nominal flow rate, litres per minute (the label of Table 3.1; 14 is a label, see there).
    pub flow_lpm: u32,
    /// Coil current, A (Table 3.2; 0 = coil off).
    pub current_a: u32,
    /// Superficial velocity u0, m/s (Table 3.1).
    pub u0: f64,
    /// Applied field B0, T (Table 3.2).
    pub b0: f64,
    /// Measured voidage ε, dimensionless (Eq. 5.1-2).
    pub voidage: f64,
    /// Particle Reynolds number Re_p = ρf (u0/ε) d_p / μf, dimensionless (Eq. 5.1-3).
    pub re_p: f64,
    /// Chain strength Б = |F_IM,max| / ((ρ_P − ρf) g V_p), dimensionless (Eq. 5.1-4).
    pub chain_strength: f64,
    /// Drag correction factor Д, dimensionless (Ch. 5.1; at most 1).
    pub drag_factor: f64,
}

/// One row of Table 3.1: a nominal flow rate, its actual flow rate and superficial velocity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlowRate {
    /// The nominal label, litres per minute.
    pub nominal_lpm: u32,
    /// Actual volumetric flow rate Q used by the project, m³/s (K-10 reading for 6 LPM).
    pub q: f64,
    /// The flow rate as the thesis prints it, m³/s, where it differs from [`FlowRate::q`].
    pub q_as_printed: Option<f64>,
    /// Superficial velocity u0 as printed, m/s.
    pub u0: f64,
}

/// Table 3.1 with the cross-section its u0 column was computed with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlowRateTable {
    /// Cross-section A of the fluidization zone, m² (0.10 m × 0.05 m, Ch. 3.1.1).
    pub area: f64,
    /// The rows, in the order printed.
    pub flows: Vec<FlowRate>,
}

/// One row of Table 3.2: a coil current and the applied field it produces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Field {
    /// Coil current I, A.
    pub current_a: u32,
    /// Applied field B0, T.
    pub b0: f64,
}

/// Table 3.2 with the field-per-current slope its values were rounded from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldTable {
    /// Field per unit coil current, mT/A (≈ 0.2556, EQUATIONS.md "Physical data").
    pub mt_per_a: f64,
    /// The rows, in the order printed (no 0 A row: coil off means B0 = 0).
    pub fields: Vec<Field>,
}

/// The beads of Ch. 3.4 (and App. B.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Beads {
    /// Mean diameter d_p, m.
    pub d_p: f64,
    /// Sample standard deviation of the diameter, m.
    pub d_p_sd: f64,
    /// Density ρ_P, kg/m³.
    pub rho_p: f64,
    /// Ferrite weight fraction w, dimensionless.
    pub w_ferrite: f64,
    /// Ferrite density ρ_ferrite, kg/m³.
    pub rho_ferrite: f64,
    /// Ferrite volume fraction φ (Eq. 3.4-5), dimensionless.
    pub phi_ferrite: f64,
    /// Ferrite susceptibility χ_ferrite, dimensionless.
    pub chi_ferrite: f64,
    /// Bead susceptibility χ_P of the text (Eq. 3.4-4), dimensionless.
    pub chi_p_text: f64,
    /// Bead susceptibility χ_P of the App. B.4 sample input, dimensionless.
    pub chi_p_sample: f64,
}

impl Beads {
    /// The bead as a [`Particle`] with the sample-input susceptibility (the one that
    /// reproduces Table 5.1's Б column).
    pub fn particle(&self) -> Particle {
        Particle {
            d_p: self.d_p,
            rho_p: self.rho_p,
            chi_p: self.chi_p_sample,
        }
    }
}

/// The fluidization zone of the column (Ch. 3.1.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Width (x), m.
    pub width_x: f64,
    /// Thickness (z), m.
    pub thickness_z: f64,
    /// Height (y), m.
    pub height_y: f64,
}

impl Column {
    /// Cross-section A = width × thickness, m².
    pub fn area(&self) -> f64 {
        self.width_x * self.thickness_z
    }
}

/// Everything `fixtures/properties.toml` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Properties {
    /// The beads.
    pub particle: Beads,
    /// The liquid (water).
    pub fluid: Fluid,
    /// The fluidization zone.
    pub column: Column,
    /// Gravitational acceleration magnitude g, m/s².
    pub g: f64,
}

/// A malformed experiment fixture. Lines and columns are 1-based; for a TSV the column is
/// the field index, for TOML the character position in the line.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ExperimentError {
    /// The input has no header line.
    #[error("{source_name}: empty input (expected a header line)")]
    Empty {
        /// The file (or other source) that was read.
        source_name: String,
    },
    /// A header column is missing, misspelt or out of order.
    #[error("{source_name}:{line}:{column}: header is {found:?}, expected {expected:?}")]
    Header {
        /// The file that was read.
        source_name: String,
        /// Line number.
        line: usize,
        /// Column (field index).
        column: usize,
        /// The header name required at that position.
        expected: &'static str,
        /// What the file has there (empty if the column is missing).
        found: String,
    },
    /// A data line has the wrong number of tab-separated fields.
    #[error("{source_name}:{line}: {found} columns, expected {expected}")]
    ColumnCount {
        /// The file that was read.
        source_name: String,
        /// Line number.
        line: usize,
        /// Number of columns required.
        expected: usize,
        /// Number of columns found.
        found: usize,
    },
    /// A field does not parse as the number it must be.
    #[error("{source_name}:{line}:{column} ({name}): {value:?} is not {expected}")]
    BadNumber {
        /// The file that was read.
        source_name: String,
        /// Line number.
        line: usize,
        /// Column.
        column: usize,
        /// The column or key name.
        name: String,
        /// The text found.
        value: String,
        /// What was required, e.g. `"a number"`.
        expected: &'static str,
    },
    /// A field parses as NaN or an infinity.
    #[error("{source_name}:{line}:{column} ({name}): {value:?} is not finite")]
    NonFinite {
        /// The file that was read.
        source_name: String,
        /// Line number.
        line: usize,
        /// Column.
        column: usize,
        /// The column or key name.
        name: String,
        /// The text (or value) found.
        value: String,
    },
    /// A number lies outside what the quantity allows.
    #[error("{source_name}:{line}:{column} ({name}): {value} is outside {allowed}")]
    OutOfRange {
        /// The file that was read.
        source_name: String,
        /// Line number.
        line: usize,
        /// Column.
        column: usize,
        /// The column or key name.
        name: String,
        /// The value found.
        value: f64,
        /// The allowed range, e.g. `"0 < ε < 1"`.
        allowed: &'static str,
    },
    /// A field contradicts another field of the same row (or an earlier row).
    #[error("{source_name}:{line}:{column} ({name}): {value:?} {reason}")]
    Inconsistent {
        /// The file that was read.
        source_name: String,
        /// Line number.
        line: usize,
        /// Column.
        column: usize,
        /// The column or key name.
        name: String,
        /// The text found.
        value: String,
        /// What it contradicts.
        reason: String,
    },
    /// The TOML does not parse into the fixture's schema (syntax, missing or unknown key,
    /// wrong type).
    #[error("{source_name}:{line}:{column}: {message}")]
    Toml {
        /// The file that was read.
        source_name: String,
        /// Line number (0 if the TOML parser gave no position).
        line: usize,
        /// Column (0 if the TOML parser gave no position).
        column: usize,
        /// The TOML parser's message.
        message: String,
    },
}

/// Table 5.1, the 56 experimental conditions, from the embedded fixture
/// `fixtures/table_5_1.tsv`.
///
/// # Panics
/// Never in a built crate: the embedded fixture is checked by `tests/fixtures.rs`
/// (`table_5_1_parses_to_56_rows`); a broken fixture would be a build defect, not user input.
pub fn table_5_1() -> Vec<Condition> {
    parse_table_5_1(TABLE_5_1_TSV, "fixtures/table_5_1.tsv")
        .expect("the embedded fixtures/table_5_1.tsv is valid (tests/fixtures.rs)")
}

/// Table 3.1 from the embedded `fixtures/table_3_1.toml`.
///
/// # Panics
/// Never in a built crate: the embedded fixture is checked by `tests/fixtures.rs`.
pub fn flow_rates() -> FlowRateTable {
    parse_flow_rates(TABLE_3_1_TOML, "fixtures/table_3_1.toml")
        .expect("the embedded fixtures/table_3_1.toml is valid (tests/fixtures.rs)")
}

/// Table 3.2 from the embedded `fixtures/table_3_2.toml`.
///
/// # Panics
/// Never in a built crate: the embedded fixture is checked by `tests/fixtures.rs`.
pub fn fields() -> FieldTable {
    parse_fields(TABLE_3_2_TOML, "fixtures/table_3_2.toml")
        .expect("the embedded fixtures/table_3_2.toml is valid (tests/fixtures.rs)")
}

/// The physical properties from the embedded `fixtures/properties.toml`.
///
/// # Panics
/// Never in a built crate: the embedded fixture is checked by `tests/fixtures.rs`.
pub fn properties() -> Properties {
    parse_properties(PROPERTIES_TOML, "fixtures/properties.toml")
        .expect("the embedded fixtures/properties.toml is valid (tests/fixtures.rs)")
}

/// Where a field sits, for error messages.
struct At<'a> {
    source_name: &'a str,
    line: usize,
    column: usize,
    name: &'a str,
}

impl At<'_> {
    fn bad_number(&self, value: &str, expected: &'static str) -> ExperimentError {
        ExperimentError::BadNumber {
            source_name: self.source_name.to_string(),
            line: self.line,
            column: self.column,
            name: self.name.to_string(),
            value: value.to_string(),
            expected,
        }
    }

    fn non_finite(&self, value: impl Display) -> ExperimentError {
        ExperimentError::NonFinite {
            source_name: self.source_name.to_string(),
            line: self.line,
            column: self.column,
            name: self.name.to_string(),
            value: value.to_string(),
        }
    }

    fn out_of_range(&self, value: f64, allowed: &'static str) -> ExperimentError {
        ExperimentError::OutOfRange {
            source_name: self.source_name.to_string(),
            line: self.line,
            column: self.column,
            name: self.name.to_string(),
            value,
            allowed,
        }
    }

    fn inconsistent(&self, value: &str, reason: String) -> ExperimentError {
        ExperimentError::Inconsistent {
            source_name: self.source_name.to_string(),
            line: self.line,
            column: self.column,
            name: self.name.to_string(),
            value: value.to_string(),
            reason,
        }
    }

    /// A finite real number.
    fn real(&self, text: &str) -> Result<f64, ExperimentError> {
        let value = f64::from_str(text).map_err(|_| self.bad_number(text, "a number"))?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.non_finite(text))
        }
    }

    /// A finite number in an allowed range.
    fn checked(
        &self,
        value: f64,
        ok: impl Fn(f64) -> bool,
        allowed: &'static str,
    ) -> Result<f64, ExperimentError> {
        if !value.is_finite() {
            return Err(self.non_finite(value));
        }
        if ok(value) {
            Ok(value)
        } else {
            Err(self.out_of_range(value, allowed))
        }
    }

    /// A finite real number in an allowed range: [`At::real`], then [`At::checked`].
    fn real_in(
        &self,
        text: &str,
        ok: impl Fn(f64) -> bool,
        allowed: &'static str,
    ) -> Result<f64, ExperimentError> {
        self.checked(self.real(text)?, ok, allowed)
    }

    /// A non-negative integer.
    fn count(&self, text: &str) -> Result<u32, ExperimentError> {
        u32::from_str(text).map_err(|_| self.bad_number(text, "a non-negative integer"))
    }
}

/// Parses a Table 5.1 TSV (header [`TABLE_5_1_COLUMNS`], tab-separated, one condition per
/// line; blank lines and a trailing `\r` are ignored; fields may carry surrounding spaces).
///
/// Checks, each reported as an [`ExperimentError`] with `source_name`, line, column and value:
/// the header; the column count; every number parses and is finite; the ranges
/// `flow_lpm > 0`, `u0 > 0`, `B0 ≥ 0`, `0 < ε < 1`, `Re_p > 0`, `Б ≥ 0`, `0 < Д ≤ 1`
/// (Д = min(1, W/F_D), VALIDATION.md item 3); the case label equals
/// `"{flow_lpm}LPM {current_a}A"`; no case appears twice; B0 = 0 exactly when the current is 0,
/// and Б = 0 exactly when B0 = 0 (Б ∝ B0², Eq. 5.1-4/5.1-5).
///
/// `source_name` is only used in error messages (e.g. the file path).
pub fn parse_table_5_1(text: &str, source_name: &str) -> Result<Vec<Condition>, ExperimentError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| !l.trim().is_empty());

    let Some((header_line, header)) = lines.next() else {
        return Err(ExperimentError::Empty {
            source_name: source_name.to_string(),
        });
    };
    let names: Vec<&str> = header.split('\t').map(str::trim).collect();
    for (i, expected) in TABLE_5_1_COLUMNS.iter().enumerate() {
        let found = names.get(i).copied().unwrap_or("");
        if found != *expected {
            return Err(ExperimentError::Header {
                source_name: source_name.to_string(),
                line: header_line,
                column: i + 1,
                expected,
                found: found.to_string(),
            });
        }
    }
    if names.len() != TABLE_5_1_COLUMNS.len() {
        return Err(ExperimentError::ColumnCount {
            source_name: source_name.to_string(),
            line: header_line,
            expected: TABLE_5_1_COLUMNS.len(),
            found: names.len(),
        });
    }

    let mut rows = Vec::new();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for (line, content) in lines {
        let fields: Vec<&str> = content.split('\t').map(str::trim).collect();
        if fields.len() != TABLE_5_1_COLUMNS.len() {
            return Err(ExperimentError::ColumnCount {
                source_name: source_name.to_string(),
                line,
                expected: TABLE_5_1_COLUMNS.len(),
                found: fields.len(),
            });
        }
        let at = |column: usize| At {
            source_name,
            line,
            column,
            name: TABLE_5_1_COLUMNS[column - 1],
        };
        let case = fields[0];
        let flow_lpm = at(2).count(fields[1])?;
        if flow_lpm == 0 {
            return Err(at(2).out_of_range(0.0, "flow_lpm > 0"));
        }
        let current_a = at(3).count(fields[2])?;
        let u0 = at(4).real_in(fields[3], |v| v > 0.0, "u0 > 0")?;
        let b0 = at(5).real_in(fields[4], |v| v >= 0.0, "B0 >= 0")?;
        let voidage = at(6).real_in(fields[5], |v| v > 0.0 && v < 1.0, "0 < ε < 1")?;
        let re_p = at(7).real_in(fields[6], |v| v > 0.0, "Re_p > 0")?;
        let chain_strength = at(8).real_in(fields[7], |v| v >= 0.0, "Б >= 0")?;
        let drag_factor = at(9).real_in(fields[8], |v| v > 0.0 && v <= 1.0, "0 < Д <= 1")?;

        let label = format!("{flow_lpm}LPM {current_a}A");
        if case != label {
            return Err(at(1).inconsistent(
                case,
                format!("does not match flow_lpm and current_a (expected {label:?})"),
            ));
        }
        if let Some(first) = seen.get(case) {
            return Err(at(1).inconsistent(case, format!("repeats the case of line {first}")));
        }
        seen.insert(case.to_string(), line);
        if (b0 == 0.0) != (current_a == 0) {
            let reason = if current_a == 0 {
                "is non-zero while current_a is 0 (coil off)"
            } else {
                "is 0 while current_a is not"
            };
            return Err(at(5).inconsistent(fields[4], reason.to_string()));
        }
        if (chain_strength == 0.0) != (b0 == 0.0) {
            let reason = if b0 == 0.0 {
                "is non-zero while b0_t is 0 (Б ∝ B0²)"
            } else {
                "is 0 while b0_t is not (Б ∝ B0²)"
            };
            return Err(at(8).inconsistent(fields[7], reason.to_string()));
        }

        rows.push(Condition {
            case: case.to_string(),
            flow_lpm,
            current_a,
            u0,
            b0,
            voidage,
            re_p,
            chain_strength,
            drag_factor,
        });
    }
    Ok(rows)
}

/// 1-based (line, column) of byte `offset` in `text` (column counts characters).
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before.get(line_start..).map_or(0, |s| s.chars().count()) + 1;
    (line, column)
}

fn toml_error(text: &str, source_name: &str, e: &toml::de::Error) -> ExperimentError {
    let (line, column) = e
        .span()
        .map_or((0, 0), |span: Range<usize>| line_column(text, span.start));
    ExperimentError::Toml {
        source_name: source_name.to_string(),
        line,
        column,
        message: e.message().trim().to_string(),
    }
}

/// Where the TOML value `name` whose text starts at byte `start` of `text` sits.
fn spanned_at<'a>(text: &str, source_name: &'a str, name: &'a str, start: usize) -> At<'a> {
    let (line, column) = line_column(text, start);
    At {
        source_name,
        line,
        column,
        name,
    }
}

/// Checks a spanned TOML number against a range; errors carry the value's line and column.
fn spanned_checked(
    text: &str,
    source_name: &str,
    name: &str,
    value: &Spanned<f64>,
    ok: impl Fn(f64) -> bool,
    allowed: &'static str,
) -> Result<f64, ExperimentError> {
    spanned_at(text, source_name, name, value.span().start).checked(*value.get_ref(), ok, allowed)
}

/// Checks the key of a TOML table row (`nominal_lpm`, `current_a`): it must not repeat the
/// key of an earlier row (`seen` maps each key to its line, and gets this one), and it must
/// not be 0 (`nonzero` is the allowed range that error states).
fn row_key(
    text: &str,
    source_name: &str,
    name: &str,
    key: &Spanned<u32>,
    seen: &mut BTreeMap<u32, usize>,
    nonzero: &'static str,
) -> Result<u32, ExperimentError> {
    let at = spanned_at(text, source_name, name, key.span().start);
    let value = *key.get_ref();
    if let Some(first) = seen.get(&value) {
        return Err(at.inconsistent(
            &value.to_string(),
            format!("repeats the row of line {first}"),
        ));
    }
    seen.insert(value, at.line);
    if value == 0 {
        return Err(at.out_of_range(0.0, nonzero));
    }
    Ok(value)
}

fn positive(v: f64) -> bool {
    v > 0.0
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFlowRates {
    area: Spanned<f64>,
    flow: Vec<RawFlowRate>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFlowRate {
    nominal_lpm: Spanned<u32>,
    q: Spanned<f64>,
    q_as_printed: Option<Spanned<f64>>,
    u0: Spanned<f64>,
}

/// Parses a Table 3.1 TOML (`area = A` and `[[flow]]` rows with `nominal_lpm`, `q`, optional
/// `q_as_printed`, `u0`; units m², m³/s, m/s). Every number must be finite and > 0, and no
/// `nominal_lpm` may repeat; errors name `source_name`, line, column and value.
pub fn parse_flow_rates(text: &str, source_name: &str) -> Result<FlowRateTable, ExperimentError> {
    let raw: RawFlowRates = toml::from_str(text).map_err(|e| toml_error(text, source_name, &e))?;
    let check =
        |name: &str, v: &Spanned<f64>| spanned_checked(text, source_name, name, v, positive, "> 0");
    let area = check("area", &raw.area)?;
    let mut seen: BTreeMap<u32, usize> = BTreeMap::new();
    let mut flows = Vec::with_capacity(raw.flow.len());
    for row in &raw.flow {
        let lpm = row_key(
            text,
            source_name,
            "nominal_lpm",
            &row.nominal_lpm,
            &mut seen,
            "> 0",
        )?;
        flows.push(FlowRate {
            nominal_lpm: lpm,
            q: check("q", &row.q)?,
            q_as_printed: row
                .q_as_printed
                .as_ref()
                .map(|v| check("q_as_printed", v))
                .transpose()?,
            u0: check("u0", &row.u0)?,
        });
    }
    Ok(FlowRateTable { area, flows })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFields {
    mt_per_a: Spanned<f64>,
    field: Vec<RawField>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawField {
    current_a: Spanned<u32>,
    b0: Spanned<f64>,
}

/// Parses a Table 3.2 TOML (`mt_per_a` in mT/A and `[[field]]` rows with `current_a` in A and
/// `b0` in T). Every number must be finite and > 0, and no current may repeat; errors name
/// `source_name`, line, column and value.
pub fn parse_fields(text: &str, source_name: &str) -> Result<FieldTable, ExperimentError> {
    let raw: RawFields = toml::from_str(text).map_err(|e| toml_error(text, source_name, &e))?;
    let check =
        |name: &str, v: &Spanned<f64>| spanned_checked(text, source_name, name, v, positive, "> 0");
    let mt_per_a = check("mt_per_a", &raw.mt_per_a)?;
    let mut seen: BTreeMap<u32, usize> = BTreeMap::new();
    let mut fields = Vec::with_capacity(raw.field.len());
    for row in &raw.field {
        let current = row_key(
            text,
            source_name,
            "current_a",
            &row.current_a,
            &mut seen,
            "> 0 (Table 3.2 has no 0 A row)",
        )?;
        fields.push(Field {
            current_a: current,
            b0: check("b0", &row.b0)?,
        });
    }
    Ok(FieldTable { mt_per_a, fields })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProperties {
    particle: RawBeads,
    fluid: RawFluid,
    column: RawColumn,
    gravity: RawGravity,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBeads {
    d_p: Spanned<f64>,
    d_p_sd: Spanned<f64>,
    rho_p: Spanned<f64>,
    w_ferrite: Spanned<f64>,
    rho_ferrite: Spanned<f64>,
    phi_ferrite: Spanned<f64>,
    chi_ferrite: Spanned<f64>,
    chi_p_text: Spanned<f64>,
    chi_p_sample: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFluid {
    rho_f: Spanned<f64>,
    mu_f: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawColumn {
    width_x: Spanned<f64>,
    thickness_z: Spanned<f64>,
    height_y: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGravity {
    g: Spanned<f64>,
}

/// Parses a properties TOML (`[particle]`, `[fluid]`, `[column]`, `[gravity]`, keys as in
/// `fixtures/properties.toml`, SI units). Every number must be finite and > 0; the fractions
/// `w_ferrite` and `phi_ferrite` must also be < 1, and ρ_P must exceed ρf (the beads sink,
/// Eq. 5.1-4's buoyant weight is positive). Errors name `source_name`, line, column and value.
pub fn parse_properties(text: &str, source_name: &str) -> Result<Properties, ExperimentError> {
    let raw: RawProperties = toml::from_str(text).map_err(|e| toml_error(text, source_name, &e))?;
    let check =
        |name: &str, v: &Spanned<f64>| spanned_checked(text, source_name, name, v, positive, "> 0");
    let fraction = |name: &str, v: &Spanned<f64>| {
        spanned_checked(
            text,
            source_name,
            name,
            v,
            |x| x > 0.0 && x < 1.0,
            "0 < x < 1",
        )
    };
    let p = &raw.particle;
    let particle = Beads {
        d_p: check("d_p", &p.d_p)?,
        d_p_sd: check("d_p_sd", &p.d_p_sd)?,
        rho_p: check("rho_p", &p.rho_p)?,
        w_ferrite: fraction("w_ferrite", &p.w_ferrite)?,
        rho_ferrite: check("rho_ferrite", &p.rho_ferrite)?,
        phi_ferrite: fraction("phi_ferrite", &p.phi_ferrite)?,
        chi_ferrite: check("chi_ferrite", &p.chi_ferrite)?,
        chi_p_text: check("chi_p_text", &p.chi_p_text)?,
        chi_p_sample: check("chi_p_sample", &p.chi_p_sample)?,
    };
    let fluid = Fluid {
        rho_f: check("rho_f", &raw.fluid.rho_f)?,
        mu_f: check("mu_f", &raw.fluid.mu_f)?,
    };
    let rho_f = fluid.rho_f;
    spanned_checked(
        text,
        source_name,
        "rho_p",
        &p.rho_p,
        |v| v > rho_f,
        "rho_p > rho_f",
    )?;
    let column = Column {
        width_x: check("width_x", &raw.column.width_x)?,
        thickness_z: check("thickness_z", &raw.column.thickness_z)?,
        height_y: check("height_y", &raw.column.height_y)?,
    };
    let g = check("g", &raw.gravity.g)?;
    Ok(Properties {
        particle,
        fluid,
        column,
        g,
    })
}
