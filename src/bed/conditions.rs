//! Table 5.1 reproduced: the derived columns of each experimental condition and the
//! steady-bed prediction of its voidage (VALIDATION.md items 1–3 and 5).

use serde::Serialize;

use super::steady::{self, BedProperties, Correction, SteadyBedError};
use crate::bed::experiment::Condition;
use crate::fluid_forces::drag::DragCorrection;

/// The columns of Table 5.1 that follow from u0, B0 and ε, recomputed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DerivedColumns {
    /// `Re_p = ρ_f (u0/ε) d_p/μ_f` at the measured ε (Eq. 5.1-3).
    pub re_p: f64,
    /// Б of the condition's field (Eq. 5.1-4, 5.1-5).
    pub chain_strength: f64,
    /// `W / F_D` at the measured ε, uncapped (VALIDATION.md item 3).
    pub drag_factor_implied: f64,
    /// The table's rule applied to it: `min(1, W/F_D)` when B0 > 0, 1 when B0 = 0.
    pub drag_factor: f64,
}

/// Recomputes Re_p, Б and Д of one condition from its u0, B0 and measured ε.
///
/// The Д rule (VALIDATION.md item 3): for B0 > 0, `Д = min(1, W/F_D)`; for B0 = 0 the
/// correction is 1 by definition. (The thesis breaks its own rule once, in row `6LPM 0A`,
/// which prints the computed 0.9644; `docs/DEVIATIONS.md` records it and
/// `tests/table_5_1_columns.rs` checks that row against `drag_factor_implied`.)
pub fn derived_columns(c: &Condition, props: &BedProperties) -> crate::Result<DerivedColumns> {
    let re_p = super::particle_reynolds(&props.fluid, c.u0, c.voidage, props.particle.d_p)?;
    let chain =
        super::chain_strength(c.b0, &props.particle, props.fluid.rho_f, props.g)?.chain_strength;
    let implied = steady::implied_drag_factor(props, c.u0, c.voidage)?;
    let drag_factor = if c.b0 > 0.0 { implied.min(1.0) } else { 1.0 };
    Ok(DerivedColumns {
        re_p,
        chain_strength: chain,
        drag_factor_implied: implied,
        drag_factor,
    })
}

/// One row of the prediction table: the measured condition, its derived columns and the
/// voidage the steady-bed model predicts with and without the chaining correction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Prediction {
    /// Case label, e.g. `"8LPM 60A"`.
    pub case: String,
    /// Superficial velocity, m/s.
    pub u0: f64,
    /// Applied field, T.
    pub b0: f64,
    /// Measured ε (Table 5.1).
    pub voidage_measured: f64,
    /// Predicted ε with `Д = 1 − 0.56 Б^0.62` (Eq. 5.2-4).
    pub voidage_predicted: f64,
    /// Predicted ε with Д = 1.
    pub voidage_uncorrected: f64,
    /// Re_p at the measured ε (Eq. 5.1-3).
    pub re_p: f64,
    /// Б (Eq. 5.1-4).
    pub chain_strength: f64,
    /// Д of the correlation at this Б (Eq. 5.2-4).
    pub drag_factor: f64,
    /// Д recomputed from the measured ε with the table's rule ([`derived_columns`]).
    pub drag_factor_computed: f64,
    /// Predicted over measured bed height with the correction, `(1−ε_meas)/(1−ε_pred)`.
    pub height_ratio: f64,
    /// The same without the correction.
    pub height_ratio_uncorrected: f64,
}

/// Predicts one experimental condition (VALIDATION.md item 5).
pub fn predict(c: &Condition, props: &BedProperties) -> Result<Prediction, SteadyBedError> {
    let model = |source| SteadyBedError::Model {
        u0: c.u0,
        b0: c.b0,
        source,
    };
    let derived = derived_columns(c, props).map_err(model)?;
    let corrected = steady::solve(
        props,
        c.u0,
        c.b0,
        Correction::Chaining(DragCorrection::THESIS),
    )?;
    let plain = steady::solve(props, c.u0, c.b0, Correction::None)?;
    Ok(Prediction {
        case: c.case.clone(),
        u0: c.u0,
        b0: c.b0,
        voidage_measured: c.voidage,
        voidage_predicted: corrected.voidage,
        voidage_uncorrected: plain.voidage,
        re_p: derived.re_p,
        chain_strength: derived.chain_strength,
        drag_factor: corrected.drag_factor,
        drag_factor_computed: derived.drag_factor,
        height_ratio: steady::height_ratio(c.voidage, corrected.voidage).map_err(model)?,
        height_ratio_uncorrected: steady::height_ratio(c.voidage, plain.voidage).map_err(model)?,
    })
}

/// Predicts every condition; the first failure is returned with its case label.
pub fn predict_all(
    conditions: &[Condition],
    props: &BedProperties,
) -> Result<Vec<Prediction>, (String, SteadyBedError)> {
    conditions
        .iter()
        .map(|c| predict(c, props).map_err(|e| (c.case.clone(), e)))
        .collect()
}

/// Worst and root-mean-square absolute voidage error over a prediction table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Headline {
    /// max |ε_pred − ε_meas| with the correction.
    pub worst_corrected: f64,
    /// RMS of ε_pred − ε_meas with the correction.
    pub rms_corrected: f64,
    /// max |ε_pred − ε_meas| without it.
    pub worst_uncorrected: f64,
    /// RMS without it.
    pub rms_uncorrected: f64,
    /// The largest over-prediction of bed height without correction, `max (H_pred/H_meas) − 1`.
    pub worst_height_excess_uncorrected: f64,
    /// The same with the correction (largest |H_pred/H_meas − 1|).
    pub worst_height_error_corrected: f64,
}

/// The headline numbers of a prediction table (README, `magbed bed`).
pub fn headline(rows: &[Prediction]) -> Headline {
    let n = rows.len().max(1) as f64;
    let err = |f: fn(&Prediction) -> f64| -> (f64, f64) {
        let worst = rows
            .iter()
            .map(|r| (f(r) - r.voidage_measured).abs())
            .fold(0.0, f64::max);
        let ss: f64 = rows
            .iter()
            .map(|r| (f(r) - r.voidage_measured).powi(2))
            .sum();
        (worst, (ss / n).sqrt())
    };
    let (wc, rc) = err(|r| r.voidage_predicted);
    let (wu, ru) = err(|r| r.voidage_uncorrected);
    Headline {
        worst_corrected: wc,
        rms_corrected: rc,
        worst_uncorrected: wu,
        rms_uncorrected: ru,
        worst_height_excess_uncorrected: rows
            .iter()
            .map(|r| r.height_ratio_uncorrected - 1.0)
            .fold(f64::NEG_INFINITY, f64::max),
        worst_height_error_corrected: rows
            .iter()
            .map(|r| (r.height_ratio - 1.0).abs())
            .fold(0.0, f64::max),
    }
}
