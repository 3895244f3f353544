//! The three regressions of Ch. 5.2 on the data of Table 5.1 (VALIDATION.md item 4).
//!
//! | fit | model | rows | thesis table |
//! |---|---|---|---|
//! | [`three_term_log_fit`] | Eq. 5.2-1 `ln(1−Д) = k1 + k2 ln Б + k3 ln Re_p` | Б > 0 and Д < 1 (43) | Table 5.2 |
//! | [`two_term_log_fit`] | Eq. 5.2-2 `ln(1−Д) = k1 + k2 ln Б` | Б > 0 and Д < 1 (43) | Table 5.3 |
//! | [`power_law_fit`] | Eq. 5.2-3 `Д = 1 − k1 Б^k2` | all (56) | Table 5.4 |
//!
//! The log fits need Б > 0 and 1 − Д > 0, hence their selection [`log_fit_rows`]; the
//! non-linear fit has no logarithm and uses every row (at Б = 0 it predicts Д = 1 for any k).
//! Table 5.4's coefficients, rounded to two decimals, are the correlation Eq. 5.2-4
//! `Д = 1 − 0.56 Б^0.62`.
//!
//! ```
//! use magbed::{bed::experiment, regress::tables};
//! let fit = tables::power_law_fit(&experiment::table_5_1()).unwrap();
//! assert!((fit.estimates[0].value - 0.56).abs() < 0.005); // k1, printed 0.56
//! ```

use nalgebra::{DMatrix, DVector};

use super::RegressError;
use super::nonlinear::{LmOptions, NlsFit, drag_factor_power_law};
use super::ols::{OlsFit, ols};
use crate::bed::experiment::Condition;

/// The rows the log-space fits use: Б > 0 and Д < 1 (so that ln Б and ln(1 − Д) exist).
/// Of Table 5.1's 56 rows, 43 qualify.
pub fn log_fit_rows(conditions: &[Condition]) -> Vec<&Condition> {
    conditions
        .iter()
        .filter(|c| c.chain_strength > 0.0 && c.drag_factor < 1.0)
        .collect()
}

/// Builds the log-space design (`with_re`: include ln Re_p) and response ln(1 − Д).
fn log_design(rows: &[&Condition], with_re: bool) -> (DMatrix<f64>, DVector<f64>) {
    let p = if with_re { 3 } else { 2 };
    let mut x = DMatrix::<f64>::zeros(rows.len(), p);
    let mut y = DVector::<f64>::zeros(rows.len());
    for (i, c) in rows.iter().enumerate() {
        x[(i, 0)] = 1.0;
        x[(i, 1)] = c.chain_strength.ln();
        if with_re {
            x[(i, 2)] = c.re_p.ln();
        }
        y[i] = (1.0 - c.drag_factor).ln();
    }
    (x, y)
}

/// The three-term log regression, Eq. 5.2-1 (Table 5.2):
///
/// `ln(1 − Д) = k1 + k2 ln Б + k3 ln Re_p`
///
/// Symbols: Д drag correction factor, Б chain strength (Eq. 5.1-4), Re_p particle Reynolds
/// number (Eq. 5.1-3), all dimensionless; k1, k2, k3 dimensionless coefficients, returned in
/// that order in [`OlsFit::estimates`]. Fitted by [`ols()`] on the rows of [`log_fit_rows`]
/// (Б > 0 and Д < 1; other rows are skipped, not an error).
///
/// The thesis's data span 74 < Re_p < 193 and 0 ≤ Б ≤ 0.58 (Table 5.1); the fit is a fit, it
/// does not extrapolate anything. Errors: those of [`ols()`] (e.g. fewer than 4 usable rows,
/// a non-finite ln of a zero Re_p).
pub fn three_term_log_fit(conditions: &[Condition]) -> Result<OlsFit, RegressError> {
    let rows = log_fit_rows(conditions);
    let (x, y) = log_design(&rows, true);
    ols(&x, &y)
}

/// The two-term log regression, Eq. 5.2-2 (Table 5.3):
///
/// `ln(1 − Д) = k1 + k2 ln Б`
///
/// Symbols as in [`three_term_log_fit`]; k1 and k2 in that order in [`OlsFit::estimates`].
/// Fitted by [`ols()`] on the rows of [`log_fit_rows`] (Б > 0 and Д < 1). Errors: those of
/// [`ols()`] (fewer than 3 usable rows, all Б equal).
pub fn two_term_log_fit(conditions: &[Condition]) -> Result<OlsFit, RegressError> {
    let rows = log_fit_rows(conditions);
    let (x, y) = log_design(&rows, false);
    ols(&x, &y)
}

/// The non-linear drag-factor model, Eq. 5.2-3 (Table 5.4), on every row:
///
/// `Д = 1 − k1 Б^k2`
///
/// Symbols: Д drag correction factor, Б chain strength, k1 and k2 dimensionless
/// coefficients (in that order in [`NlsFit::estimates`]). Fitted by
/// [`drag_factor_power_law`] with default [`LmOptions`], started from the two-term log fit
/// (Eq. 5.2-2) transformed as the thesis says ("notice the change from k1 to ln k1"):
/// k1 = exp(k1 of Eq. 5.2-2), k2 = k2 of Eq. 5.2-2. Rounded to two decimals the result is
/// Eq. 5.2-4, `Д = 1 − 0.56 Б^0.62` (valid 0 ≤ Б ≤ 0.58, 75 < Re_p < 190).
///
/// Errors: those of [`two_term_log_fit`] (for the start) and [`drag_factor_power_law`].
pub fn power_law_fit(conditions: &[Condition]) -> Result<NlsFit, RegressError> {
    let start = two_term_log_fit(conditions)?;
    let k0 = [start.estimates[0].value.exp(), start.estimates[1].value];
    let b: Vec<f64> = conditions.iter().map(|c| c.chain_strength).collect();
    let d: Vec<f64> = conditions.iter().map(|c| c.drag_factor).collect();
    drag_factor_power_law(&b, &d, k0, &LmOptions::default())
}
