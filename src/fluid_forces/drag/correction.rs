//! The drag reduction factor of magnetically chained beads (Ch. 5.2).
//!
//! The general form is Eq. 5.2-3, `Д = 1 − k1 Б^k2`, fitted by non-linear regression to the 56
//! rows of Table 5.1; the thesis's coefficients (Table 5.4) give Eq. 5.2-4,
//! `Д = 1 − 0.56 Б^0.62`, applied as `C_D = Д C_D0 ε^(−β)` (see [`super::drag_force`]).
//! Eq. 5.2-4 itself was lost from the thesis text; Table 5.4 and Ch. 6 give it.
//!
//! ```
//! use magbed::fluid_forces::drag::DragCorrection;
//! let c = DragCorrection::THESIS;
//! assert_eq!(c.factor(0.0).unwrap(), 1.0);      // no chains, no correction
//! assert!(c.factor(0.7).is_err());              // beyond the fitted 0 ≤ Б ≤ 0.58
//! ```

use serde::{Deserialize, Serialize};

use crate::Result;
use crate::error::{finite, in_range};

/// The drag-factor model `Д = 1 − k1 Б^k2` (Eq. 5.2-3).
///
/// Symbols: Д the drag factor (1), Б the chain strength (1, Eq. 2.3-13), `k1` (1, ≥ 0) and
/// `k2` (1, > 0) the fitted coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DragCorrection {
    /// Coefficient `k1`, dimensionless, ≥ 0.
    pub k1: f64,
    /// Exponent `k2`, dimensionless, > 0 (so that `Д(0) = 1`).
    pub k2: f64,
}

impl DragCorrection {
    /// The thesis's fit, Eq. 5.2-4 (Table 5.4): `k1 = 0.56`, `k2 = 0.62`.
    pub const THESIS: DragCorrection = DragCorrection { k1: 0.56, k2: 0.62 };

    /// Smallest chain strength of the data the model was fitted to.
    pub const CHAIN_STRENGTH_MIN: f64 = 0.0;
    /// Largest chain strength of the data the model was fitted to (Table 5.1, 15.3 mT).
    pub const CHAIN_STRENGTH_MAX: f64 = 0.58;

    /// The drag factor `Д = 1 − k1 Б^k2` (Eq. 5.2-3; with [`DragCorrection::THESIS`],
    /// Eq. 5.2-4 `Д = 1 − 0.56 Б^0.62`).
    ///
    /// `chain_strength`: Б = `|F_IM,max| / ((ρ_P − ρf) g V_p)` (Eq. 2.3-13), dimensionless.
    /// Returns Д, dimensionless, in `(0, 1]`; `Д(0) = 1`.
    ///
    /// Range: `0 ≤ Б ≤ 0.58`, the chain strengths of Table 5.1 to which the form was fitted
    /// (for any `k1, k2`: the form is only defined by that fit). Errors: `OutOfRange` for Б
    /// outside it, for `k1 < 0`, `k2 ≤ 0`, or if the coefficients give `Д ≤ 0`; `NonFinite`.
    pub fn factor(&self, chain_strength: f64) -> Result<f64> {
        const MODEL: &str = "Eq. 5.2-3 drag factor";
        finite(MODEL, "k1", self.k1)?;
        finite(MODEL, "k2", self.k2)?;
        finite(MODEL, "chain_strength", chain_strength)?;
        in_range(MODEL, "k1", self.k1, "k1 >= 0", |k1| k1 >= 0.0)?;
        in_range(MODEL, "k2", self.k2, "k2 > 0", |k2| k2 > 0.0)?;
        in_range(
            MODEL,
            "chain_strength",
            chain_strength,
            "0 <= chain_strength <= 0.58",
            |b| (Self::CHAIN_STRENGTH_MIN..=Self::CHAIN_STRENGTH_MAX).contains(&b),
        )?;
        // d is finite (0 ≤ Б^k2 ≤ 1 for 0 ≤ Б < 1, k2 > 0; k1 finite) and ≤ 1 (k1 ≥ 0), so
        // only d > 0 is left to check.
        let d = 1.0 - self.k1 * chain_strength.powf(self.k2);
        in_range(MODEL, "drag_factor", d, "0 < drag_factor <= 1", |d| d > 0.0)
    }

    /// Checks the particle Reynolds number against the stated validity of Eq. 5.2-4,
    /// `75 < Re_p < 190` (dimensionless, Eq. 2.3-10 with the interstitial velocity).
    ///
    /// Note: Table 5.1 itself spans 74.2 ≤ Re_p ≤ 192.1, so its end rows fail this check.
    /// Errors: `OutOfRange` outside, `NonFinite`.
    pub fn check_reynolds(re_p: f64) -> Result<()> {
        const MODEL: &str = "Eq. 5.2-4 drag factor";
        in_range(MODEL, "Re_p", re_p, "75 < Re_p < 190", |re| {
            re > 75.0 && re < 190.0
        })?;
        Ok(())
    }
}
