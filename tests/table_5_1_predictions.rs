//! The 56 conditions of Table 5.1 predicted by the steady-bed model (VALIDATION.md item 5).
//!
//! For each condition the forward problem `Д(Б) · F_D(ε, u0) = W` (Eq. 5.2-4 for Д,
//! Eqs. 2.2-10..12 for F_D) is solved for ε and compared with the measured voidage.
//!
//! Expectation and tolerance: with the correction every prediction is within **0.03** of the
//! measurement (VALIDATION.md item 5). Why 0.03 and not less: the correlation was fitted to
//! Д, not to ε, over conditions whose ε is itself a slope estimate from a probe traverse
//! (Eq. 5.1-2) and whose worst rows (the strongest fields at the two lowest flow rates) are
//! where the thesis reports its largest misfit. The worst case measured here is 0.026
//! (`4LPM 60A`, the headline snapshot), so 0.03 is the documented claim with little slack;
//! the snapshot pins every value far more tightly. Without the correction the errors reach ≈ 0.09; that contrast is asserted too.
//!
//! The whole table (measured, predicted with and without correction, Re_p, Б, Д) is pinned
//! as an insta snapshot rounded to 6 decimals, so a model change that moves any prediction
//! by more than 5e-7 shows in review as a diff.

use magbed::bed::conditions::{Prediction, headline, predict, predict_all};
use magbed::bed::experiment::{Condition, table_5_1};
use magbed::bed::steady::BedProperties;
use rstest::rstest;

const TOLERANCE_CORRECTED: f64 = 0.03;

fn condition(case: &str) -> Condition {
    table_5_1()
        .into_iter()
        .find(|c| c.case == case)
        .unwrap_or_else(|| panic!("no condition {case} in Table 5.1"))
}

#[rstest]
#[case::case_4lpm_0a("4LPM 0A")]
#[case::case_4lpm_5a("4LPM 5A")]
#[case::case_4lpm_10a("4LPM 10A")]
#[case::case_4lpm_20a("4LPM 20A")]
#[case::case_4lpm_30a("4LPM 30A")]
#[case::case_4lpm_40a("4LPM 40A")]
#[case::case_4lpm_60a("4LPM 60A")]
#[case::case_5lpm_0a("5LPM 0A")]
#[case::case_5lpm_5a("5LPM 5A")]
#[case::case_5lpm_10a("5LPM 10A")]
#[case::case_5lpm_20a("5LPM 20A")]
#[case::case_5lpm_30a("5LPM 30A")]
#[case::case_5lpm_40a("5LPM 40A")]
#[case::case_5lpm_60a("5LPM 60A")]
#[case::case_6lpm_0a("6LPM 0A")]
#[case::case_6lpm_5a("6LPM 5A")]
#[case::case_6lpm_10a("6LPM 10A")]
#[case::case_6lpm_20a("6LPM 20A")]
#[case::case_6lpm_30a("6LPM 30A")]
#[case::case_6lpm_40a("6LPM 40A")]
#[case::case_6lpm_60a("6LPM 60A")]
#[case::case_7lpm_0a("7LPM 0A")]
#[case::case_7lpm_5a("7LPM 5A")]
#[case::case_7lpm_10a("7LPM 10A")]
#[case::case_7lpm_20a("7LPM 20A")]
#[case::case_7lpm_30a("7LPM 30A")]
#[case::case_7lpm_40a("7LPM 40A")]
#[case::case_7lpm_60a("7LPM 60A")]
#[case::case_8lpm_0a("8LPM 0A")]
#[case::case_8lpm_5a("8LPM 5A")]
#[case::case_8lpm_10a("8LPM 10A")]
#[case::case_8lpm_20a("8LPM 20A")]
#[case::case_8lpm_30a("8LPM 30A")]
#[case::case_8lpm_40a("8LPM 40A")]
#[case::case_8lpm_60a("8LPM 60A")]
#[case::case_9lpm_0a("9LPM 0A")]
#[case::case_9lpm_5a("9LPM 5A")]
#[case::case_9lpm_10a("9LPM 10A")]
#[case::case_9lpm_20a("9LPM 20A")]
#[case::case_9lpm_30a("9LPM 30A")]
#[case::case_9lpm_40a("9LPM 40A")]
#[case::case_9lpm_60a("9LPM 60A")]
#[case::case_10lpm_0a("10LPM 0A")]
#[case::case_10lpm_5a("10LPM 5A")]
#[case::case_10lpm_10a("10LPM 10A")]
#[case::case_10lpm_20a("10LPM 20A")]
#[case::case_10lpm_30a("10LPM 30A")]
#[case::case_10lpm_40a("10LPM 40A")]
#[case::case_10lpm_60a("10LPM 60A")]
#[case::case_14lpm_0a("14LPM 0A")]
#[case::case_14lpm_5a("14LPM 5A")]
#[case::case_14lpm_10a("14LPM 10A")]
#[case::case_14lpm_20a("14LPM 20A")]
#[case::case_14lpm_30a("14LPM 30A")]
#[case::case_14lpm_40a("14LPM 40A")]
#[case::case_14lpm_60a("14LPM 60A")]
fn corrected_prediction_is_within_tolerance(#[case] case: &str) {
    let c = condition(case);
    let p = predict(&c, &BedProperties::thesis()).expect("every condition has a steady bed");
    let err = (p.voidage_predicted - p.voidage_measured).abs();
    assert!(
        err <= TOLERANCE_CORRECTED,
        "{case}: ε predicted {:.4} vs measured {:.3} (error {err:.4} > {TOLERANCE_CORRECTED})",
        p.voidage_predicted,
        p.voidage_measured
    );
    // The correction only ever lowers the drag (Д ≤ 1), so it can only lower ε.
    assert!(
        p.voidage_predicted <= p.voidage_uncorrected,
        "{case}: {p:?}"
    );
}

#[test]
fn without_correction_the_strong_field_beds_are_over_expanded() {
    let rows = predict_all(&table_5_1(), &BedProperties::thesis()).unwrap();
    let h = headline(&rows);
    // VALIDATION.md item 5: errors reach ≈ 0.09 without the correction and bed heights up to
    // ≈ 50 % too high; with it, ≤ 0.03. Bounds: the uncorrected worst error must be at least
    // three times the corrected tolerance (0.09 vs 0.03) and the height excess above 40 %.
    assert!(h.worst_uncorrected > 0.08, "{h:?}");
    assert!(h.worst_corrected <= TOLERANCE_CORRECTED, "{h:?}");
    assert!(h.worst_height_excess_uncorrected > 0.40, "{h:?}");
    assert!(h.rms_corrected < h.rms_uncorrected, "{h:?}");
    // Without a field both models are the same model.
    for r in rows.iter().filter(|r| r.b0 == 0.0) {
        assert_eq!(r.voidage_predicted, r.voidage_uncorrected, "{}", r.case);
    }
}

fn rounded(rows: &[Prediction]) -> serde_json::Value {
    let r6 = |x: f64| (x * 1e6).round() / 1e6;
    serde_json::Value::Array(
        rows.iter()
            .map(|p| {
                serde_json::json!({
                    "case": p.case,
                    "voidage_measured": p.voidage_measured,
                    "voidage_predicted": r6(p.voidage_predicted),
                    "voidage_uncorrected": r6(p.voidage_uncorrected),
                    "re_p": r6(p.re_p),
                    "chain_strength": r6(p.chain_strength),
                    "drag_factor": r6(p.drag_factor),
                    "drag_factor_computed": r6(p.drag_factor_computed),
                })
            })
            .collect(),
    )
}

#[test]
fn prediction_table_is_pinned() {
    let rows = predict_all(&table_5_1(), &BedProperties::thesis()).unwrap();
    insta::assert_json_snapshot!("table_5_1_predictions", rounded(&rows));
    let h = headline(&rows);
    let r4 = |x: f64| (x * 1e4).round() / 1e4;
    insta::assert_json_snapshot!(
        "table_5_1_headline",
        serde_json::json!({
            "worst_corrected": r4(h.worst_corrected),
            "rms_corrected": r4(h.rms_corrected),
            "worst_uncorrected": r4(h.worst_uncorrected),
            "rms_uncorrected": r4(h.rms_uncorrected),
            "worst_height_excess_uncorrected": r4(h.worst_height_excess_uncorrected),
            "worst_height_error_corrected": r4(h.worst_height_error_corrected),
        })
    );
}
