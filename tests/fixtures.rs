//! The experiment fixtures: Table 5.1 (the 56 conditions), Table 3.1 (flow rates, K-10),
//! Table 3.2 (coil fields) and the physical properties of Ch. 3 / App. B.4.
//!
//! Expected (from the thesis's own tables, compared here by hand):
//! - Table 5.1 has 56 rows, every pair of the 8 flows {4, 5, 6, 7, 8, 9, 10, 14} LPM × the
//!   7 currents {0, 5, 10, 20, 30, 40, 60} A exactly once;
//! - each row's u0 is the u0 that Table 3.1 prints for its flow and each row's B0 is the B0
//!   that Table 3.2 prints for its current (0 for 0 A): the same printed decimals, so equal;
//! - Table 3.1: u0 = Q/A with A = 0.10 m × 0.05 m = 0.005 m², within the rounding of both
//!   printed numbers, for every flow except 14 LPM (a finding: its printed Q = 2.90×10⁻⁴
//!   gives 0.058 m/s against the printed 0.0482); K-10: at 6 LPM the reading 1.04×10⁻⁴ m³/s
//!   matches u0 = 0.0208 and the printed 1.04×10⁻⁵ is ten times too small;
//! - Table 3.2's fields are 0.2556 mT/A × current rounded to three significant figures;
//! - the properties reproduce Eq. 3.4-4/3.4-5 (χ_P = 0.261), the Re_p column (Eq. 5.1-3) to
//!   its printed 0.1, and, with χ_P = 0.264 (not 0.261), the Б column (Eq. 5.1-4);
//! - malformed inputs (`fixtures/bad/`) give the typed error expected for each.

use std::collections::BTreeSet;
use std::f64::consts::PI;

use magbed::bed::experiment::{
    ExperimentError, TABLE_5_1_TSV, fields, flow_rates, parse_fields, parse_flow_rates,
    parse_properties, parse_table_5_1, properties, table_5_1,
};
use magbed::constants::G;
use magbed::properties::{Fluid, Particle};

const FLOWS: [u32; 8] = [4, 5, 6, 7, 8, 9, 10, 14];
const CURRENTS: [u32; 7] = [0, 5, 10, 20, 30, 40, 60];

fn bad(name: &str) -> (String, String) {
    let path = format!("{}/fixtures/bad/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    (text, name.to_string())
}

#[test]
fn table_5_1_parses_to_56_rows() {
    // The embedded fixture is the file on disk (byte for byte) and parses to 56 rows.
    let path = format!("{}/fixtures/table_5_1.tsv", env!("CARGO_MANIFEST_DIR"));
    assert_eq!(std::fs::read_to_string(path).unwrap(), TABLE_5_1_TSV);
    assert_eq!(table_5_1().len(), 56);
}

#[test]
fn table_5_1_is_8_flows_times_7_currents() {
    // Each (flow, current) pair exactly once, rows grouped by flow in the printed order.
    let rows = table_5_1();
    let pairs: BTreeSet<(u32, u32)> = rows.iter().map(|c| (c.flow_lpm, c.current_a)).collect();
    let expected: BTreeSet<(u32, u32)> = FLOWS
        .iter()
        .flat_map(|f| CURRENTS.iter().map(move |i| (*f, *i)))
        .collect();
    assert_eq!(pairs, expected);
    assert_eq!(pairs.len(), rows.len());
    for (k, c) in rows.iter().enumerate() {
        assert_eq!((c.flow_lpm, c.current_a), (FLOWS[k / 7], CURRENTS[k % 7]));
        assert_eq!(c.case, format!("{}LPM {}A", c.flow_lpm, c.current_a));
    }
}

#[test]
fn u0_of_every_row_is_table_3_1() {
    // Same printed decimal in both tables → identical f64 (exact comparison).
    let table = flow_rates();
    assert_eq!(
        table
            .flows
            .iter()
            .map(|f| f.nominal_lpm)
            .collect::<Vec<_>>(),
        FLOWS
    );
    for c in table_5_1() {
        let flow = table
            .flows
            .iter()
            .find(|f| f.nominal_lpm == c.flow_lpm)
            .unwrap();
        assert_eq!(c.u0, flow.u0, "{}", c.case);
    }
}

#[test]
fn b0_of_every_row_is_table_3_2() {
    // Same printed decimal in both tables → identical f64; 0 A means B0 = 0 (coil off).
    let table = fields();
    assert_eq!(
        table.fields.iter().map(|f| f.current_a).collect::<Vec<_>>(),
        CURRENTS[1..]
    );
    for c in table_5_1() {
        let b0 = table
            .fields
            .iter()
            .find(|f| f.current_a == c.current_a)
            .map_or(0.0, |f| f.b0);
        assert_eq!(c.b0, b0, "{}", c.case);
    }
}

/// Half a unit of the last significant digit of a value printed with 3 significant figures.
fn half_unit_3sf(v: f64) -> f64 {
    0.5 * 10f64.powi(v.abs().log10().floor() as i32 - 2)
}

#[test]
fn table_3_1_u0_is_q_over_the_cross_section() {
    // u0 = Q/A, A = 0.005 m². Q is printed to 3 significant figures, u0 to 1e-4 m/s: the
    // printed pair is consistent when |Q/A − u0| ≤ δQ/A + 0.5e-4 (both rounding intervals).
    // 14 LPM is the documented exception (see `fourteen_lpm_printed_q_contradicts_u0`).
    let table = flow_rates();
    assert!((table.area - 0.10 * 0.05).abs() < 1e-15);
    for f in table.flows.iter().filter(|f| f.nominal_lpm != 14) {
        let tol = half_unit_3sf(f.q) / table.area + 0.5e-4;
        assert!(
            (f.q / table.area - f.u0).abs() <= tol + 1e-15,
            "{} LPM: Q/A = {} vs u0 = {} (±{tol})",
            f.nominal_lpm,
            f.q / table.area,
            f.u0
        );
    }
}

#[test]
fn k_10_six_lpm_q_is_1_04e_minus_4_not_the_printed_1_04e_minus_5() {
    // K-10: the reading Q = 1.04e-4 m³/s gives Q/A = 0.0208 m/s = the printed u0, within
    // δQ/A + 0.5e-4 = 1e-4 + 0.5e-4 m/s (rounding of both printed numbers). The printed
    // 1.04e-5 gives 0.00208 m/s: off by 0.0187 m/s, over 100 times that tolerance, and
    // exactly a factor 10 (a dropped digit of the exponent).
    let table = flow_rates();
    let six = table.flows.iter().find(|f| f.nominal_lpm == 6).unwrap();
    let tol = half_unit_3sf(six.q) / table.area + 0.5e-4;
    assert_eq!(six.q, 1.04e-4);
    assert!((six.q / table.area - six.u0).abs() <= tol);
    let printed = six.q_as_printed.expect("K-10 keeps the printed value");
    assert_eq!(printed, 1.04e-5);
    assert!((printed / table.area - six.u0).abs() > 100.0 * tol);
    assert!((six.q / printed - 10.0).abs() < 1e-12);
    // No other row carries a differing printed value.
    assert!(
        table
            .flows
            .iter()
            .all(|f| f.nominal_lpm == 6 || f.q_as_printed.is_none())
    );
}

#[test]
fn fourteen_lpm_printed_q_contradicts_u0() {
    // A finding outside the catalogue (reported for the deviations document): Table 3.1
    // prints Q = 2.90e-4 m³/s and u0 = 0.0482 m/s for 14 LPM, but Q/A = 0.058 m/s. The
    // mismatch (0.0098 m/s) is over 30 times the rounding tolerance δQ/A + 0.5e-4 =
    // 2.5e-4 m/s. The u0 the whole of Table 5.1 uses implies Q = u0 A = 2.41e-4 m³/s
    // (± 0.5e-4 × A = 2.5e-7). If this test fails, the fixture was changed: update the note.
    let table = flow_rates();
    let f = table.flows.iter().find(|f| f.nominal_lpm == 14).unwrap();
    let tol = half_unit_3sf(f.q) / table.area + 0.5e-4;
    assert_eq!((f.q, f.u0), (2.90e-4, 0.0482));
    assert!((f.q / table.area - f.u0).abs() > 30.0 * tol);
    assert!((f.u0 * table.area - 2.41e-4).abs() <= 0.5e-4 * table.area + 1e-18);
}

#[test]
fn table_3_2_is_0_2556_mt_per_a_rounded_to_3_figures() {
    // Each printed B0 is slope × I rounded to 3 significant figures: |B0 − slope I| ≤ half a
    // unit of its third figure. The slopes consistent with all six rows form the interval
    // ∩ [(B0 − δ)/I, (B0 + δ)/I] = [0.2555, 0.25575] mT/A (by hand: 10 A and 30 A bound it
    // below, 20 A above); 0.2556 lies inside.
    let table = fields();
    assert_eq!(table.mt_per_a, 0.2556);
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for f in &table.fields {
        let i = f64::from(f.current_a);
        let d = half_unit_3sf(f.b0);
        assert!(
            (f.b0 - table.mt_per_a * 1e-3 * i).abs() <= d + 1e-15,
            "{} A",
            f.current_a
        );
        lo = lo.max((f.b0 - d) / i * 1e3);
        hi = hi.min((f.b0 + d) / i * 1e3);
    }
    assert!(
        (lo - 0.2555).abs() < 1e-12 && (hi - 0.25575).abs() < 1e-12,
        "[{lo}, {hi}]"
    );
}

#[test]
fn properties_match_the_crate_constants() {
    // The fixture and `properties.rs` / `constants.rs` state the same numbers (exact: the
    // same decimals); the column cross-section is Table 3.1's area (to round-off).
    let p = properties();
    assert_eq!(p.particle.particle(), Particle::thesis());
    assert_eq!(p.particle.chi_p_text, Particle::CHI_P_TEXT);
    assert_eq!(p.fluid, Fluid::water());
    assert_eq!(p.g, G);
    assert_eq!(p.particle.d_p_sd, 0.24e-3);
    assert!((p.column.area() - flow_rates().area).abs() < 1e-15);
}

#[test]
fn eq_3_4_5_and_eq_3_4_4_reproduce_the_text_chi_p() {
    // Eq. 3.4-5: φ = w ρ_P/ρ_ferrite = 0.10 × 1181/5030 = 0.023479 → printed 2.35 % (±5e-5).
    // Eq. 3.4-4: χ_P = χ_ferrite φ = 11.12 × 0.0235 = 0.26132 → printed 0.261 (±5e-4).
    // (0.264, the sample-input value, does not round to 0.261: it is a different number.)
    let b = properties().particle;
    let phi = b.w_ferrite * b.rho_p / b.rho_ferrite;
    assert!((phi - b.phi_ferrite).abs() <= 0.5e-4);
    let chi = b.chi_ferrite * b.phi_ferrite;
    assert!((chi - b.chi_p_text).abs() <= 0.5e-3);
    assert!((b.chi_p_sample - b.chi_p_text).abs() > 0.5e-3);
}

#[test]
fn re_p_column_is_eq_5_1_3() {
    // Eq. 5.1-3: Re_p = ρf (u0/ε) d_p / μf with the fixture's ρf, μf, d_p and each row's
    // printed u0 and ε reproduces the printed Re_p to half its last digit (0.05): the
    // largest difference is 0.049 (14LPM 30A), so 0.05 is the tight bound.
    let p = properties();
    for c in table_5_1() {
        let re = p.fluid.rho_f * (c.u0 / c.voidage) * p.particle.d_p / p.fluid.mu_f;
        assert!(
            (re - c.re_p).abs() <= 0.05,
            "{}: {re} vs {}",
            c.case,
            c.re_p
        );
    }
}

#[test]
fn chain_strength_column_needs_chi_p_0_264() {
    // Eq. 5.1-4/5.1-5 with the non-interacting dipole of Eq. 2.2-50 and Eq. 2.2-48:
    // χ_e = χ_P/(1 + χ_P/3), m = χ_e V_p B0/μ0, |F| = 3μ0 m²/(2π d_p⁴),
    // Б = |F| / ((ρ_P − ρf) g V_p). With the printed B0 (3 significant figures, relative half
    // unit δB/B) Б is known to ± 2 Б δB/B (Б ∝ B0²), and the printed Б to ± 0.5e-4: the tolerance
    // is their sum. χ_P = 0.264 (App. B.4) meets it on every row; χ_P = 0.261 (the text) misses
    // it on every row from 10 A up (Б about 2 % low there; at 5 A the printed 0.0040 is too
    // coarse to tell), so the fixture's claim is decided.
    let p = properties();
    let mu0 = 4.0e-7 * PI;
    let d = p.particle.d_p;
    let vp = PI * d.powi(3) / 6.0;
    let weight = (p.particle.rho_p - p.fluid.rho_f) * p.g * vp;
    let chain = |chi: f64, b0: f64| {
        let chi_e = chi / (1.0 + chi / 3.0);
        let m = chi_e * vp * b0 / mu0;
        3.0 * mu0 * m * m / (2.0 * PI * d.powi(4)) / weight
    };
    let mut text_misses = 0;
    for c in table_5_1().iter().filter(|c| c.b0 > 0.0) {
        let tol = 2.0 * chain(p.particle.chi_p_sample, c.b0) * half_unit_3sf(c.b0) / c.b0 + 0.5e-4;
        let sample = chain(p.particle.chi_p_sample, c.b0);
        assert!(
            (sample - c.chain_strength).abs() <= tol,
            "{}: {sample} vs {}",
            c.case,
            c.chain_strength
        );
        if (chain(p.particle.chi_p_text, c.b0) - c.chain_strength).abs() > tol {
            text_misses += 1;
        }
    }
    // 5 currents (10, 20, 30, 40, 60 A) × 8 flows.
    assert_eq!(text_misses, 40);
}

#[test]
fn malformed_table_5_1_files_give_typed_errors() {
    // Each file under fixtures/bad/ with the exact error it must produce.
    let s = |v: &str| v.to_string();
    let cases: Vec<(&str, ExperimentError)> = vec![
        (
            "empty.tsv",
            ExperimentError::Empty {
                source_name: s("empty.tsv"),
            },
        ),
        (
            "header_misspelt.tsv",
            ExperimentError::Header {
                source_name: s("header_misspelt.tsv"),
                line: 1,
                column: 6,
                expected: "voidage",
                found: s("void"),
            },
        ),
        (
            "short_row.tsv",
            ExperimentError::ColumnCount {
                source_name: s("short_row.tsv"),
                line: 3,
                expected: 9,
                found: 8,
            },
        ),
        (
            "bad_number.tsv",
            ExperimentError::BadNumber {
                source_name: s("bad_number.tsv"),
                line: 2,
                column: 6,
                name: s("voidage"),
                value: s("0.53o"),
                expected: "a number",
            },
        ),
        (
            "flow_not_integer.tsv",
            ExperimentError::BadNumber {
                source_name: s("flow_not_integer.tsv"),
                line: 2,
                column: 2,
                name: s("flow_lpm"),
                value: s("4.5"),
                expected: "a non-negative integer",
            },
        ),
        (
            "non_finite.tsv",
            ExperimentError::NonFinite {
                source_name: s("non_finite.tsv"),
                line: 2,
                column: 7,
                name: s("re_p"),
                value: s("NaN"),
            },
        ),
        (
            "voidage_out_of_range.tsv",
            ExperimentError::OutOfRange {
                source_name: s("voidage_out_of_range.tsv"),
                line: 2,
                column: 6,
                name: s("voidage"),
                value: 1.2,
                allowed: "0 < ε < 1",
            },
        ),
        (
            "drag_factor_above_one.tsv",
            ExperimentError::OutOfRange {
                source_name: s("drag_factor_above_one.tsv"),
                line: 2,
                column: 9,
                name: s("drag_factor"),
                value: 1.02,
                allowed: "0 < Д <= 1",
            },
        ),
        (
            "case_mismatch.tsv",
            ExperimentError::Inconsistent {
                source_name: s("case_mismatch.tsv"),
                line: 2,
                column: 1,
                name: s("case"),
                value: s("4LPM 10A"),
                reason: s("does not match flow_lpm and current_a (expected \"4LPM 5A\")"),
            },
        ),
        (
            "duplicate_case.tsv",
            ExperimentError::Inconsistent {
                source_name: s("duplicate_case.tsv"),
                line: 3,
                column: 1,
                name: s("case"),
                value: s("4LPM 5A"),
                reason: s("repeats the case of line 2"),
            },
        ),
        (
            "field_without_current.tsv",
            ExperimentError::Inconsistent {
                source_name: s("field_without_current.tsv"),
                line: 2,
                column: 5,
                name: s("b0_t"),
                value: s("0.00128"),
                reason: s("is non-zero while current_a is 0 (coil off)"),
            },
        ),
        (
            "chain_strength_without_field.tsv",
            ExperimentError::Inconsistent {
                source_name: s("chain_strength_without_field.tsv"),
                line: 2,
                column: 8,
                name: s("chain_strength"),
                value: s("0"),
                reason: s("is 0 while b0_t is not (Б ∝ B0²)"),
            },
        ),
    ];
    for (file, expected) in cases {
        let (text, name) = bad(file);
        assert_eq!(parse_table_5_1(&text, &name), Err(expected), "{file}");
    }
}

#[test]
fn table_5_1_parser_tolerates_crlf_and_blank_lines() {
    // Windows line ends and blank lines do not change the 56 parsed rows (exact equality).
    let crlf = TABLE_5_1_TSV.replace('\n', "\r\n\r\n");
    assert_eq!(parse_table_5_1(&crlf, "crlf").unwrap(), table_5_1());
}

#[test]
fn malformed_toml_fixtures_give_typed_errors() {
    // Semantic errors: exact variant, line, column and value. Schema/syntax errors: the Toml
    // variant with the line of the offending key (and the key named in the message).
    let (text, name) = bad("table_3_1_negative_q.toml");
    assert_eq!(
        parse_flow_rates(&text, &name),
        Err(ExperimentError::OutOfRange {
            source_name: name.clone(),
            line: 6,
            column: 5,
            name: "q".to_string(),
            value: -1.04e-4,
            allowed: "> 0",
        })
    );
    let (text, name) = bad("table_3_1_duplicate_row.toml");
    assert_eq!(
        parse_flow_rates(&text, &name),
        Err(ExperimentError::Inconsistent {
            source_name: name.clone(),
            line: 10,
            column: 15,
            name: "nominal_lpm".to_string(),
            value: "7".to_string(),
            reason: "repeats the row of line 5".to_string(),
        })
    );
    let (text, name) = bad("table_3_2_zero_current.toml");
    assert_eq!(
        parse_fields(&text, &name),
        Err(ExperimentError::OutOfRange {
            source_name: name.clone(),
            line: 5,
            column: 13,
            name: "current_a".to_string(),
            value: 0.0,
            allowed: "> 0 (Table 3.2 has no 0 A row)",
        })
    );
    let (text, name) = bad("properties_beads_float.toml");
    assert_eq!(
        parse_properties(&text, &name),
        Err(ExperimentError::OutOfRange {
            source_name: name.clone(),
            line: 12,
            column: 9,
            name: "rho_p".to_string(),
            value: 990.0,
            allowed: "rho_p > rho_f",
        })
    );

    let toml_at = |result: Result<(), ExperimentError>, want_line: usize, key: &str| match result {
        Err(ExperimentError::Toml { line, message, .. }) => {
            assert_eq!(line, want_line, "{message}");
            assert!(message.contains(key), "{message}");
        }
        other => panic!("expected a Toml error, got {other:?}"),
    };
    let (text, name) = bad("table_3_1_missing_u0.toml");
    toml_at(parse_flow_rates(&text, &name).map(|_| ()), 9, "u0");
    let (text, name) = bad("table_3_2_syntax_error.toml");
    toml_at(parse_fields(&text, &name).map(|_| ()), 6, "");
    let (text, name) = bad("properties_unknown_key.toml");
    toml_at(parse_properties(&text, &name).map(|_| ()), 34, "nu_f");
}
