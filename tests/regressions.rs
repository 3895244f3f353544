//! The regressions of Ch. 5.2 (Tables 5.2–5.4) recomputed from Table 5.1, and the two
//! regression engines checked on problems with known answers.
//!
//! Cases (VALIDATION.md item 4):
//! - Table 5.2, Eq. 5.2-1 `ln(1−Д) = k1 + k2 ln Б + k3 ln Re_p`, OLS on the 43 rows with
//!   Б > 0 and Д < 1 (40 residual dof);
//! - Table 5.3, Eq. 5.2-2 `ln(1−Д) = k1 + k2 ln Б`, same 43 rows (41 dof);
//! - Table 5.4, Eq. 5.2-3 `Д = 1 − k1 Б^k2`, non-linear least squares on all 56 rows (54 dof),
//!   whose rounded coefficients are Eq. 5.2-4 `Д = 1 − 0.56 Б^0.62`.
//!
//! Measured: every printed value, 95 % CI half width, SE, t and p. Expected: the printed
//! number, to half a unit of its last printed digit (the rounding interval of the printing),
//! with these exceptions, each asserted by its own stated rule and recorded as a deviation:
//! - Table 5.3 SE(k2) is printed 0.026, but its own t = 9.2 and k2 = 0.57 imply
//!   SE = k2/t ∈ [0.565/9.25, 0.575/9.15] = [0.0611, 0.0628] (and its CI ±0.126 implies
//!   0.0624 ± 0.0003): the computed SE is asserted inside both intervals (known typo).
//! - Four printed numbers lie below the recomputed value by less than one unit of their last
//!   digit, i.e. they were truncated, not rounded: Table 5.2 SE(k2) 0.062 (0.0629), Table 5.2
//!   CI(k1) ±3.53 (3.540), Table 5.4 SE(k1) 0.028 (0.0286), Table 5.4 CI(k2) ±0.084 (0.0846).
//!   Each is asserted in its truncation interval [printed, printed + 1 unit) (as wide as a
//!   rounding interval) and shown to fail the rounding interval; the neighbouring printed
//!   numbers of the same row (t, CI, or SE) corroborate the recomputed value.
//!
//! Engines: OLS on a four-point line fit computed by hand (closed forms, Student's t with two
//! dof in closed form); Levenberg–Marquardt on exact power-law data, on data with a residual
//! constructed orthogonal to the Jacobian (so the optimum and its SE are known exactly), and
//! on the same line fit (where σ²(JᵀJ)⁻¹ must reproduce the OLS standard errors).

use magbed::bed::experiment::{Condition, table_5_1};
use magbed::regress::tables::{log_fit_rows, power_law_fit, three_term_log_fit, two_term_log_fit};
use magbed::regress::{
    Estimate, LmOptions, RegressError, drag_factor_power_law, levenberg_marquardt, ols,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// Half a unit of the last digit of a printed decimal, and its value.
fn printed(text: &str) -> (f64, f64) {
    let value: f64 = text.parse().expect("a printed decimal");
    let decimals = text.split('.').nth(1).map_or(0, str::len) as i32;
    (value, 0.5 * 10f64.powi(-decimals))
}

/// Asserts `computed` rounds to the printed `text`: |computed − printed| ≤ half a unit of
/// the last printed digit (plus 1e-12 for the binary representation of the decimal).
fn assert_printed(what: &str, computed: f64, text: &str) {
    let (value, half) = printed(text);
    assert!(
        (computed - value).abs() <= half + 1e-12,
        "{what}: computed {computed} does not round to the printed {text} (±{half})"
    );
}

/// Asserts the printed `text` is `computed` truncated to the printed digits:
/// printed ≤ |computed| < printed + one unit, and that it is NOT its rounding.
fn assert_truncated(what: &str, computed: f64, text: &str) {
    let (value, half) = printed(text);
    let unit = 2.0 * half;
    let c = computed.abs();
    assert!(
        c >= value - 1e-12 && c < value + unit,
        "{what}: computed {computed} is not in the truncation interval [{text}, {text} + {unit})"
    );
    assert!(
        (c - value).abs() > half,
        "{what}: computed {computed} rounds to the printed {text}: drop it from the truncated list"
    );
}

/// Asserts a printed "<0.0001" p-value.
fn assert_p_below(what: &str, p: f64, bound: f64) {
    assert!(p < bound && p >= 0.0, "{what}: p = {p}, printed < {bound}");
}

/// Asserts a whole printed row: value, CI half width, SE, t (and p where printed as a number).
fn assert_row(what: &str, e: &Estimate, value: &str, ci: &str, se: &str, t: &str) {
    assert_printed(&format!("{what} value"), e.value, value);
    assert_printed(&format!("{what} 95% CI"), e.ci95, ci);
    assert_printed(&format!("{what} SE"), e.se, se);
    assert_printed(&format!("{what} t"), e.t, t);
}

fn data() -> Vec<Condition> {
    table_5_1()
}

#[test]
fn log_fits_use_43_rows_nonlinear_fit_uses_56() {
    // VALIDATION.md item 4: the log fits of Eq. 5.2-1 and Eq. 5.2-2 use the rows with Б > 0
    // and Д < 1; counted by hand from Table 5.1: 56 rows − 8 rows with Б = 0 − 5 rows with
    // Б > 0 and Д = 1 (5LPM 5A, 6LPM 5A, 6LPM 10A, 8LPM 10A, 10LPM 5A) = 43. Exact counts.
    let rows = data();
    let by_hand = rows.len()
        - rows.iter().filter(|c| c.chain_strength == 0.0).count()
        - rows
            .iter()
            .filter(|c| c.chain_strength > 0.0 && c.drag_factor == 1.0)
            .count();
    assert_eq!(by_hand, 43);
    assert_eq!(log_fit_rows(&rows).len(), 43);
    let f1 = three_term_log_fit(&rows).unwrap();
    let f2 = two_term_log_fit(&rows).unwrap();
    let f3 = power_law_fit(&rows).unwrap();
    assert_eq!((f1.n, f1.dof), (43, 40));
    assert_eq!((f2.n, f2.dof), (43, 41));
    assert_eq!((f3.n, f3.dof), (56, 54));
}

#[test]
fn table_5_2_three_term_log_fit_eq_5_2_1() {
    // Eq. 5.2-1, Table 5.2 as printed:
    // k1 −2.37 ±3.53 SE 1.75 t −1.36 p 0.18 ; k2 0.57 ±0.13 SE 0.062 t 9.1 p <0.0001 ;
    // k3 0.34 ±0.73 SE 0.36 t 0.9 p 0.35. Tolerance: half a unit of the last printed digit.
    let fit = three_term_log_fit(&data()).unwrap();
    let [k1, k2, k3] = [fit.estimates[0], fit.estimates[1], fit.estimates[2]];

    assert_printed("Table 5.2 k1 value", k1.value, "-2.37");
    assert_printed("Table 5.2 k1 SE", k1.se, "1.75");
    assert_printed("Table 5.2 k1 t", k1.t, "-1.36");
    assert_printed("Table 5.2 k1 p", k1.p, "0.18");
    // ±3.53 is truncated (computed 3.540; 1.75 × t_{0.975,40} = 3.537 would print 3.54 too).
    assert_truncated("Table 5.2 k1 95% CI", k1.ci95, "3.53");

    assert_printed("Table 5.2 k2 value", k2.value, "0.57");
    assert_printed("Table 5.2 k2 95% CI", k2.ci95, "0.13");
    assert_printed("Table 5.2 k2 t", k2.t, "9.1");
    assert_p_below("Table 5.2 k2 p", k2.p, 1e-4);
    // SE 0.062 is truncated (computed 0.0629); the row's own t = 9.1 and k2 = 0.57 imply
    // SE ∈ [0.565/9.15, 0.575/9.05] = [0.06175, 0.06354], which holds the computed value.
    assert_truncated("Table 5.2 k2 SE", k2.se, "0.062");
    assert!((0.565 / 9.15..=0.575 / 9.05).contains(&k2.se));

    assert_row("Table 5.2 k3", &k3, "0.34", "0.73", "0.36", "0.9");
    assert_printed("Table 5.2 k3 p", k3.p, "0.35");
}

#[test]
fn table_5_3_two_term_log_fit_eq_5_2_2() {
    // Eq. 5.2-2, Table 5.3 as printed:
    // k1 −0.73 ±0.37 SE 0.18 t −4.0 p 0.0002 ; k2 0.57 ±0.126 SE 0.026 (typo) t 9.2 p <0.0001.
    // Tolerance: half a unit of the last printed digit.
    let fit = two_term_log_fit(&data()).unwrap();
    let [k1, k2] = [fit.estimates[0], fit.estimates[1]];
    assert_row("Table 5.3 k1", &k1, "-0.73", "0.37", "0.18", "-4.0");
    assert_printed("Table 5.3 k1 p", k1.p, "0.0002");
    assert_printed("Table 5.3 k2 value", k2.value, "0.57");
    assert_printed("Table 5.3 k2 95% CI", k2.ci95, "0.126");
    assert_printed("Table 5.3 k2 t", k2.t, "9.2");
    assert_p_below("Table 5.3 k2 p", k2.p, 1e-4);
}

#[test]
fn table_5_3_se_k2_typo_printed_0_026_t_implies_0_062() {
    // Known typo (VALIDATION.md item 4): Table 5.3 prints SE(k2) = 0.026. Its own row gives
    // k2 = 0.57 (±0.005) and t = 9.2 (±0.05), so SE = k2/t ∈ [0.565/9.25, 0.575/9.15]
    // = [0.06108, 0.06284]; its CI ±0.126 (±0.0005) gives SE = CI/t_{0.975,41} with
    // t_{0.975,41} = 2.019541 (Student's t table) ∈ [0.1255, 0.1265]/2.019541 = [0.06214, 0.06264].
    // The computed SE must lie in both intervals (their widths come from the printed rounding
    // only) and must not round to the printed 0.026.
    let se = two_term_log_fit(&data()).unwrap().estimates[1].se;
    assert!((0.565 / 9.25..=0.575 / 9.15).contains(&se), "SE(k2) = {se}");
    assert!(
        (0.1255 / 2.019541..=0.1265 / 2.019541).contains(&se),
        "SE(k2) = {se}"
    );
    assert!(
        (se - 0.026).abs() > 0.03,
        "SE(k2) = {se} would match the typo"
    );
}

#[test]
fn table_5_4_power_law_fit_eq_5_2_3() {
    // Eq. 5.2-3, Table 5.4 as printed:
    // k1 0.56 ±0.057 SE 0.028 t 19.6 p <0.0001 ; k2 0.62 ±0.084 SE 0.042 t 14.8 p <0.0001.
    // Tolerance: half a unit of the last printed digit.
    let fit = power_law_fit(&data()).unwrap();
    let [k1, k2] = [fit.estimates[0], fit.estimates[1]];

    assert_printed("Table 5.4 k1 value", k1.value, "0.56");
    assert_printed("Table 5.4 k1 95% CI", k1.ci95, "0.057");
    assert_printed("Table 5.4 k1 t", k1.t, "19.6");
    assert_p_below("Table 5.4 k1 p", k1.p, 1e-4);
    // SE 0.028 is truncated (computed 0.0286); t = 19.6 and k1 = 0.56 imply
    // SE ∈ [0.555/19.65, 0.565/19.55] = [0.02824, 0.02890], which excludes 0.028 itself.
    assert_truncated("Table 5.4 k1 SE", k1.se, "0.028");
    assert!((0.555 / 19.65..=0.565 / 19.55).contains(&k1.se));

    assert_printed("Table 5.4 k2 value", k2.value, "0.62");
    assert_printed("Table 5.4 k2 SE", k2.se, "0.042");
    assert_printed("Table 5.4 k2 t", k2.t, "14.8");
    assert_p_below("Table 5.4 k2 p", k2.p, 1e-4);
    // ±0.084 is truncated (computed 0.0846 = 0.0422 × t_{0.975,54}).
    assert_truncated("Table 5.4 k2 95% CI", k2.ci95, "0.084");
}

#[test]
fn table_5_4_rounds_to_the_correlation_eq_5_2_4() {
    // Eq. 5.2-4 Д = 1 − 0.56 Б^0.62: Table 5.4's coefficients to the two printed decimals.
    // Exact comparison of the rounded values (to the cent).
    let fit = power_law_fit(&data()).unwrap();
    let cents = |v: f64| (v * 100.0).round() as i64;
    assert_eq!(cents(fit.estimates[0].value), 56);
    assert_eq!(cents(fit.estimates[1].value), 62);
}

#[test]
fn table_5_4_is_a_least_squares_optimum() {
    // Independent of the solver: at the optimum of Eq. 5.2-3 the normal equations
    // Σ rᵢ ∂fᵢ/∂k_j = 0 hold, computed here by hand from the data. Tolerance: the cosine
    // between r and each Jacobian column at most the solver's 1e-10 plus 1e-13 (recomputing
    // the 56-term sums in another order changes the cosine by ~√n ε ≈ 1e-15). And SSR grows for a step of ±1e-4
    // in either coefficient (a minimum, not a saddle); strict inequality.
    let rows = data();
    let fit = power_law_fit(&rows).unwrap();
    let (k1, k2) = (fit.estimates[0].value, fit.estimates[1].value);
    let ssr = |a: f64, b: f64| -> f64 {
        rows.iter()
            .map(|c| {
                let f = if c.chain_strength > 0.0 {
                    1.0 - a * c.chain_strength.powf(b)
                } else {
                    1.0
                };
                (c.drag_factor - f).powi(2)
            })
            .sum()
    };
    let (mut g1, mut g2, mut n1, mut n2, mut nr) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for c in &rows {
        let b = c.chain_strength;
        let (j1, j2, f) = if b > 0.0 {
            (
                -b.powf(k2),
                -k1 * b.powf(k2) * b.ln(),
                1.0 - k1 * b.powf(k2),
            )
        } else {
            (0.0, 0.0, 1.0)
        };
        let r = c.drag_factor - f;
        g1 += j1 * r;
        g2 += j2 * r;
        n1 += j1 * j1;
        n2 += j2 * j2;
        nr += r * r;
    }
    assert!(g1.abs() / (n1 * nr).sqrt() <= 1e-10 + 1e-13);
    assert!(g2.abs() / (n2 * nr).sqrt() <= 1e-10 + 1e-13);
    let s0 = ssr(k1, k2);
    assert!((s0 - fit.ssr).abs() <= 1e-12 * s0);
    for (da, db) in [(1e-4, 0.0), (-1e-4, 0.0), (0.0, 1e-4), (0.0, -1e-4)] {
        assert!(ssr(k1 + da, k2 + db) > s0);
    }
}

#[test]
fn ci95_is_the_student_t_quantile_times_se() {
    // The "95% CI" columns are ± t_{0.975,dof} SE. Student's t table: t_{0.975,40} = 2.021075,
    // t_{0.975,41} = 2.019541, t_{0.975,54} = 2.004879 (7 significant digits, so a relative
    // tolerance of 1e-6 covers the table's rounding).
    let rows = data();
    let check = |e: &Estimate, t975: f64| {
        assert!(((e.ci95 / e.se) / t975 - 1.0).abs() < 1e-6, "{e:?}");
    };
    for e in three_term_log_fit(&rows).unwrap().estimates {
        check(&e, 2.021075);
    }
    for e in two_term_log_fit(&rows).unwrap().estimates {
        check(&e, 2.019541);
    }
    for e in power_law_fit(&rows).unwrap().estimates {
        check(&e, 2.004879);
    }
}

/// The four-point line fit y = a + b x on x = 0, 1, 2, 3 and y = 1, 3, 2, 5, by hand:
/// x̄ = 1.5, ȳ = 2.75, Sxx = 5, Sxy = 5.5, b = 1.1, a = 1.1, residuals −0.1, 0.8, −1.3, 0.6,
/// SSR = 2.7, SST = 8.75, dof 2, s² = 1.35, SE(b) = √(s²/Sxx) = √0.27,
/// SE(a) = √(s² (1/n + x̄²/Sxx)) = √0.945, R² = 1 − 2.7/8.75.
/// Student's t with 2 dof in closed form: P(|T| > t) = 1 − t/√(2 + t²), and t_{0.975,2} solves
/// t/√(2 + t²) = 0.95, i.e. t² = 2·0.9025/0.0975.
mod line_by_hand {
    pub const X: [f64; 4] = [0.0, 1.0, 2.0, 3.0];
    pub const Y: [f64; 4] = [1.0, 3.0, 2.0, 5.0];
    pub const A: f64 = 1.1;
    pub const B: f64 = 1.1;
    pub const RESIDUALS: [f64; 4] = [-0.1, 0.8, -1.3, 0.6];
    pub const SSR: f64 = 2.7;
    pub fn se_a() -> f64 {
        0.945f64.sqrt()
    }
    pub fn se_b() -> f64 {
        0.27f64.sqrt()
    }
    pub fn r_squared() -> f64 {
        1.0 - 2.7 / 8.75
    }
    pub fn p_two_sided_dof2(t: f64) -> f64 {
        1.0 - t.abs() / (2.0 + t * t).sqrt()
    }
    pub fn t975_dof2() -> f64 {
        (2.0 * 0.9025 / 0.0975f64).sqrt()
    }
}

#[test]
fn ols_line_fit_by_hand() {
    // Expected: `line_by_hand`. Tolerance 1e-12 relative: a 4×2 problem solved by SVD loses a
    // few ulps (condition number ≈ 5), nothing else; statrs' t CDF/quantile agree with the
    // closed forms to ~1e-12 as well.
    use line_by_hand as h;
    let x = DMatrix::from_fn(4, 2, |i, j| if j == 0 { 1.0 } else { h::X[i] });
    let y = DVector::from_row_slice(&h::Y);
    let fit = ols(&x, &y).unwrap();
    let close = |got: f64, want: f64| (got - want).abs() <= 1e-12 * want.abs().max(1.0);
    let [a, b] = [fit.estimates[0], fit.estimates[1]];
    assert!(close(a.value, h::A) && close(b.value, h::B), "{a:?} {b:?}");
    assert!(close(a.se, h::se_a()) && close(b.se, h::se_b()));
    assert!(close(a.t, h::A / h::se_a()) && close(b.t, h::B / h::se_b()));
    assert!(close(a.p, h::p_two_sided_dof2(h::A / h::se_a())));
    assert!(close(b.p, h::p_two_sided_dof2(h::B / h::se_b())));
    assert!(close(b.ci95, h::t975_dof2() * h::se_b()));
    assert_eq!((fit.n, fit.dof), (4, 2));
    assert!(close(fit.ssr, h::SSR));
    assert!(close(fit.residual_se, (h::SSR / 2.0).sqrt()));
    assert!(close(fit.r_squared.unwrap(), h::r_squared()));
    for (got, want) in fit.residuals.iter().zip(h::RESIDUALS) {
        assert!((got - want).abs() < 1e-12);
    }
}

#[test]
fn ols_recovers_an_exact_plane() {
    // y = 2 + 3 x1 − x2 exactly on 6 points: coefficients to 1e-12 (round-off), residual SE
    // at round-off level (< 1e-12), hence |t| ≥ 1e9 and p = 0 to double precision (< 1e-12).
    let pts = [
        (0.0, 0.0),
        (1.0, 0.0),
        (0.0, 1.0),
        (1.0, 1.0),
        (2.0, 1.0),
        (1.0, 3.0),
    ];
    let x = DMatrix::from_fn(6, 3, |i, j| match j {
        0 => 1.0,
        1 => pts[i].0,
        _ => pts[i].1,
    });
    let y = DVector::from_iterator(6, pts.iter().map(|(a, b)| 2.0 + 3.0 * a - b));
    let fit = ols(&x, &y).unwrap();
    for (e, want) in fit.estimates.iter().zip([2.0, 3.0, -1.0]) {
        assert!((e.value - want).abs() < 1e-12, "{e:?}");
        assert!(e.t.abs() > 1e9 && e.p < 1e-12, "{e:?}");
    }
    assert!(fit.residual_se < 1e-12);
    assert!((fit.r_squared.unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn ols_typed_errors() {
    // Exact error variants for: a repeated column (rank 1 of 2), n = p rows, y too short,
    // a NaN at row 1 column 1.
    let dup = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 2.0, 2.0, 3.0, 3.0]);
    let y3 = DVector::from_row_slice(&[1.0, 2.0, 4.0]);
    assert!(matches!(ols(&dup, &y3), Err(RegressError::Singular { .. })));
    let square = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 1.0, 1.0]);
    let y2 = DVector::from_row_slice(&[1.0, 2.0]);
    assert_eq!(
        ols(&square, &y2),
        Err(RegressError::TooFewRows {
            rows: 2,
            parameters: 2
        })
    );
    let line = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 1.0, 1.0, 1.0, 2.0]);
    assert_eq!(
        ols(&line, &y2),
        Err(RegressError::DimensionMismatch {
            what: "y",
            expected: 3,
            found: 2
        })
    );
    let mut bad = line.clone();
    bad[(1, 1)] = f64::NAN;
    assert!(matches!(
        ols(&bad, &y3),
        Err(RegressError::NonFinite {
            what: "x",
            row: 1,
            column: 1,
            ..
        })
    ));
    let zero = DMatrix::<f64>::zeros(3, 1);
    assert!(matches!(
        ols(&zero, &y3),
        Err(RegressError::Singular { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(64), ..ProptestConfig::default() })]

    /// OLS residuals are orthogonal to every design column (the normal equations Xᵀe = 0),
    /// checked by hand here for random 8×3 designs with an intercept; tolerance 1e-9 relative
    /// to ‖X_j‖‖y‖ (round-off of a 3-column SVD with condition numbers up to ~1e4 here).
    #[test]
    fn ols_residuals_are_orthogonal_to_the_design(
        xs in proptest::collection::vec(-10.0f64..10.0, 16),
        ys in proptest::collection::vec(-10.0f64..10.0, 8),
    ) {
        let x = DMatrix::from_fn(8, 3, |i, j| if j == 0 { 1.0 } else { xs[2 * i + j - 1] });
        let y = DVector::from_row_slice(&ys);
        match ols(&x, &y) {
            Ok(fit) => {
                let yn = y.norm();
                for j in 0..3 {
                    let c = x.column(j);
                    let dot: f64 = c.iter().zip(&fit.residuals).map(|(a, b)| a * b).sum();
                    prop_assert!(dot.abs() <= 1e-9 * c.norm() * yn.max(1.0));
                }
            }
            Err(RegressError::Singular { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected {e:?}"),
        }
    }
}

#[test]
fn nls_recovers_an_exact_power_law_eq_5_2_3() {
    // Synthetic data from Eq. 5.2-3 with k1 = 0.5, k2 = 0.7 exactly, on Б = 0 and 0.01..0.6:
    // the fit returns k1, k2 to 1e-9 (the gradient tolerance is 1e-10; the problem is
    // well conditioned) from the start (1, 1), and SSR at round-off (< 1e-20).
    let b: Vec<f64> = (0..=12)
        .map(|i| 0.05 * f64::from(i))
        .chain([0.01])
        .collect();
    let d: Vec<f64> = b.iter().map(|&x| 1.0 - 0.5 * x.powf(0.7)).collect();
    let fit = drag_factor_power_law(&b, &d, [1.0, 1.0], &LmOptions::default()).unwrap();
    assert!((fit.estimates[0].value - 0.5).abs() < 1e-9);
    assert!((fit.estimates[1].value - 0.7).abs() < 1e-9);
    assert!(fit.ssr < 1e-20);
}

#[test]
fn nls_known_optimum_with_residuals() {
    // Known answer with a non-zero residual: take Eq. 5.2-3 at k* = (0.6, 0.5) on 10 Б values
    // and add a perturbation e made orthogonal (Gram–Schmidt, here) to both Jacobian columns
    // at k*. Then Jᵀr = 0 at k*, so k* is the least-squares optimum (a minimum: ‖e‖ is small
    // against the curvature), SSR = ‖e‖², and SE_j = √(‖e‖²/(n−2) [(JᵀJ)⁻¹]_jj) with the 2×2
    // inverse in closed form. Tolerances: k to 1e-9 (solver tolerance 1e-10), SE and SSR to
    // 1e-6 relative (SE is evaluated at the k found, 1e-9 from k*, and depends smoothly on it).
    let (k1, k2) = (0.6, 0.5);
    let b: Vec<f64> = (1..=10).map(|i| 0.06 * f64::from(i)).collect();
    let j1: Vec<f64> = b.iter().map(|x| -x.powf(k2)).collect();
    let j2: Vec<f64> = b.iter().map(|x| -k1 * x.powf(k2) * x.ln()).collect();
    let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, c)| a * c).sum::<f64>();
    let mut e: Vec<f64> = (0..10)
        .map(|i| if i % 2 == 0 { 0.01 } else { -0.01 } * (1.0 + 0.1 * f64::from(i)))
        .collect();
    // Orthonormal basis q1, q2 of span{J1, J2}; then e ← e − (e·q1) q1 − (e·q2) q2.
    let n1 = dot(&j1, &j1).sqrt();
    let q1: Vec<f64> = j1.iter().map(|v| v / n1).collect();
    let p = dot(&j2, &q1);
    let w: Vec<f64> = j2.iter().zip(&q1).map(|(v, q)| v - p * q).collect();
    let nw = dot(&w, &w).sqrt();
    let q2: Vec<f64> = w.iter().map(|v| v / nw).collect();
    let (a1, a2) = (dot(&e, &q1), dot(&e, &q2));
    for i in 0..10 {
        e[i] -= a1 * q1[i] + a2 * q2[i];
    }
    let d: Vec<f64> = b
        .iter()
        .zip(&e)
        .map(|(x, ei)| 1.0 - k1 * x.powf(k2) + ei)
        .collect();
    let fit = drag_factor_power_law(&b, &d, [0.3, 1.0], &LmOptions::default()).unwrap();
    assert!(
        (fit.estimates[0].value - k1).abs() < 1e-9,
        "{:?}",
        fit.estimates
    );
    assert!(
        (fit.estimates[1].value - k2).abs() < 1e-9,
        "{:?}",
        fit.estimates
    );
    let ssr = dot(&e, &e);
    let (a11, a12, a22) = (dot(&j1, &j1), dot(&j1, &j2), dot(&j2, &j2));
    let det = a11 * a22 - a12 * a12;
    let s2 = ssr / 8.0;
    let se1 = (s2 * a22 / det).sqrt();
    let se2 = (s2 * a11 / det).sqrt();
    assert!((fit.ssr / ssr - 1.0).abs() < 1e-6);
    assert!((fit.estimates[0].se / se1 - 1.0).abs() < 1e-6);
    assert!((fit.estimates[1].se / se2 - 1.0).abs() < 1e-6);
    assert_eq!(fit.dof, 8);
}

#[test]
fn lm_on_a_linear_model_reproduces_the_hand_ols() {
    // For a model linear in its parameters σ²(JᵀJ)⁻¹ is the OLS covariance: the line of
    // `line_by_hand` fitted by Levenberg–Marquardt from (−5, 5) must give a = b = 1.1 and the
    // hand SEs. Tolerance 1e-9 (solver tolerance 1e-10 on the scaled gradient).
    use line_by_hand as h;
    let model = |k: &[f64]| {
        let f: Vec<f64> = h::X.iter().map(|x| k[0] + k[1] * x).collect();
        let j = DMatrix::from_fn(4, 2, |i, c| if c == 0 { 1.0 } else { h::X[i] });
        Some((f, j))
    };
    let fit = levenberg_marquardt(model, &h::Y, &[-5.0, 5.0], &LmOptions::default()).unwrap();
    assert!((fit.estimates[0].value - h::A).abs() < 1e-9);
    assert!((fit.estimates[1].value - h::B).abs() < 1e-9);
    assert!((fit.estimates[0].se - h::se_a()).abs() < 1e-9);
    assert!((fit.estimates[1].se - h::se_b()).abs() < 1e-9);
}

#[test]
fn nls_not_converged_is_a_typed_error() {
    // One iteration from a far start cannot meet the 1e-10 gradient tolerance: the error must
    // be NotConverged with iter = 1 and a residual (scaled gradient) above the tolerance.
    let b: Vec<f64> = (1..=10).map(|i| 0.06 * f64::from(i)).collect();
    let d: Vec<f64> = b.iter().map(|&x| 1.0 - 0.5 * x.powf(0.7)).collect();
    let options = LmOptions {
        max_iter: 1,
        tol: 1e-10,
    };
    match drag_factor_power_law(&b, &d, [5.0, 3.0], &options) {
        Err(RegressError::NotConverged {
            iter,
            residual,
            tol,
        }) => {
            assert_eq!(iter, 1);
            assert_eq!(tol, 1e-10);
            assert!(residual > tol);
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn nls_typed_errors() {
    // Exact variants: a negative Б at row 1; a start with k2 ≤ 0; mismatched lengths; a NaN
    // Д; fewer rows than parameters + 1.
    let opts = LmOptions::default();
    assert_eq!(
        drag_factor_power_law(&[0.1, -0.2, 0.3], &[0.9, 0.8, 0.7], [0.5, 0.5], &opts),
        Err(RegressError::OutOfRange {
            what: "Б",
            row: 1,
            value: -0.2,
            allowed: "Б >= 0"
        })
    );
    assert!(matches!(
        drag_factor_power_law(&[0.1, 0.2, 0.3], &[0.9, 0.8, 0.7], [0.5, 0.0], &opts),
        Err(RegressError::Undefined { .. })
    ));
    assert!(matches!(
        drag_factor_power_law(&[0.1, 0.2, 0.3], &[0.9, 0.8], [0.5, 0.5], &opts),
        Err(RegressError::DimensionMismatch {
            what: "Д",
            expected: 3,
            found: 2
        })
    ));
    assert!(matches!(
        drag_factor_power_law(&[0.1, 0.2, 0.3], &[0.9, f64::NAN, 0.7], [0.5, 0.5], &opts),
        Err(RegressError::NonFinite {
            what: "Д",
            row: 1,
            ..
        })
    ));
    assert_eq!(
        drag_factor_power_law(&[0.1, 0.2], &[0.9, 0.8], [0.5, 0.5], &opts),
        Err(RegressError::TooFewRows {
            rows: 2,
            parameters: 2
        })
    );
    // All Б = 0: the model is Д = 1 whatever k, the Jacobian is zero, so k is not identified.
    assert!(matches!(
        drag_factor_power_law(&[0.0; 4], &[1.0, 0.9, 1.0, 0.95], [0.5, 0.5], &opts),
        Err(RegressError::Singular { .. })
    ));
}
