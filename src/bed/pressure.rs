//! Pressure measurement and the voidage it gives (Ch. 3.3, 5.1).

use crate::error::{ModelError, Result, finite, in_range, positive};

/// Pressure from the probe's transducer voltage (Eq. 3.3-1): `P = 3514.9 (V − 2.379)`.
///
/// * `voltage` — transducer output V, volts (the transducer's range is ±5 V)
///
/// Returns the gauge pressure in Pa. Outside ±5 V the transducer saturates: an error.
pub fn probe_pressure(voltage: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 3.3-1 probe calibration";
    in_range(
        MODEL,
        "V",
        voltage,
        "-5 V ≤ V ≤ 5 V (transducer output range)",
        |v| (-5.0..=5.0).contains(&v),
    )?;
    Ok(3514.9 * (voltage - 2.379))
}

/// Dynamic (frictional) pressure (Eq. 5.1-1): `P_d = P − P_h − ρ g (y − h)`, the measured
/// pressure less the hydrostatic pressure of the liquid.
///
/// * `p` — measured pressure at height y, Pa; `p_h` — pressure at the top of the bed, Pa
/// * `rho_f` — liquid density, kg/m³; `g` — gravity magnitude, m/s²
/// * `y` — probe height, m; `h` — bed height, m
///
/// With y measured upward (as the manometer formula's sign needs) the liquid's hydrostatic
/// pressure is `P_h + ρ g (h − y)`, and magbed subtracts it: `P_d = P − P_h − ρ g (h − y)`,
/// zero in a liquid at rest. The form as printed, `− ρ g (y − h)`, would give `2 ρ g (h − y)`
/// there (D-11, docs/DEVIATIONS.md).
pub fn dynamic_pressure(p: f64, p_h: f64, rho_f: f64, g: f64, y: f64, h: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 5.1-1 dynamic pressure";
    for (q, v) in [("P", p), ("P_h", p_h), ("y", y), ("h", h)] {
        finite(MODEL, q, v)?;
    }
    positive(MODEL, "rho_f", rho_f)?;
    positive(MODEL, "g", g)?;
    Ok(p - p_h - rho_f * g * (h - y))
}

/// The manometer formula (Eq. 5.1-1): the dynamic pressure gradient of a uniformly
/// fluidized bed, `−dP_d/dy = (1 − ε)(ρ_P − ρ_f) g`, the buoyant weight of the suspension.
///
/// * `eps` — voidage, 0 ≤ ε ≤ 1; `rho_p`, `rho_f` — densities, kg/m³ (ρ_P > ρ_f); `g` — m/s²
///
/// Returns `−dP_d/dy` in Pa/m (positive for a fluidized bed).
pub fn manometer_gradient(eps: f64, rho_p: f64, rho_f: f64, g: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 5.1-1 manometer formula";
    let drho = buoyant_density(MODEL, rho_p, rho_f)?;
    positive(MODEL, "g", g)?;
    in_range(MODEL, "eps", eps, "0 ≤ ε ≤ 1", |e| {
        (0.0..=1.0).contains(&e)
    })?;
    Ok((1.0 - eps) * drho * g)
}

/// Voidage from the measured dynamic pressure gradient (Eq. 5.1-2):
/// `ε = 1 − (−dP_d/dy) / ((ρ_P − ρ_f) g)`.
///
/// * `dpd_dy` — dP_d/dy, Pa/m (negative in a fluidized bed: the dynamic pressure falls upward)
/// * `rho_p`, `rho_f` — densities, kg/m³, ρ_P > ρ_f; `g` — gravity magnitude, m/s²
///
/// A gradient that gives ε outside [0, 1] (a rising dynamic pressure, or one steeper than a
/// packed solid) is an error naming the implied ε.
pub fn voidage_from_gradient(dpd_dy: f64, rho_p: f64, rho_f: f64, g: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 5.1-2 voidage from pressure gradient";
    finite(MODEL, "dP_d/dy", dpd_dy)?;
    let drho = buoyant_density(MODEL, rho_p, rho_f)?;
    positive(MODEL, "g", g)?;
    let eps = 1.0 + dpd_dy / (drho * g);
    if !(0.0..=1.0).contains(&eps) {
        return Err(ModelError::OutOfRange {
            model: MODEL,
            quantity: "ε implied by dP_d/dy",
            value: eps,
            allowed: "0 ≤ ε ≤ 1, i.e. −(ρ_P−ρ_f)g ≤ dP_d/dy ≤ 0",
        });
    }
    Ok(eps)
}

fn buoyant_density(model: &'static str, rho_p: f64, rho_f: f64) -> Result<f64> {
    positive(model, "rho_p", rho_p)?;
    positive(model, "rho_f", rho_f)?;
    in_range(
        model,
        "rho_p",
        rho_p,
        "ρ_P > ρ_f (a bead that sinks)",
        |p| p > rho_f,
    )?;
    Ok(rho_p - rho_f)
}

/// The window of heights on which the thesis fits the dynamic pressure slope (Ch. 5.1): the
/// region of uniform field, 0.05 m < y < 0.25 m.
pub const SLOPE_WINDOW: (f64, f64) = (0.05, 0.25);

/// The least-squares slope `dP_d/dy` (Pa/m) of a dynamic-pressure profile over the points
/// with `window.0 < y < window.1` (Ch. 5.1: "obtained by linear regression of the
/// experimental data between y = 0.05 m and y = 0.25 m").
///
/// * `profile` — `(y, P_d)` pairs, m and Pa, in any order
/// * `window` — the fitting window, m ([`SLOPE_WINDOW`] for the thesis's reading)
///
/// Fewer than two distinct heights inside the window is an error.
pub fn dynamic_pressure_slope(profile: &[(f64, f64)], window: (f64, f64)) -> Result<f64> {
    const MODEL: &str = "Eq. 5.1-2 dynamic pressure slope";
    let inside = || {
        profile
            .iter()
            .filter(|(y, _)| *y > window.0 && *y < window.1)
    };
    let n = inside().count() as f64;
    let (mut sy, mut sp) = (0.0, 0.0);
    for &(y, p) in inside() {
        finite(MODEL, "y", y)?;
        finite(MODEL, "P_d", p)?;
        sy += y;
        sp += p;
    }
    let (ym, pm) = (sy / n, sp / n);
    let (mut syy, mut syp) = (0.0, 0.0);
    for &(y, p) in inside() {
        syy += (y - ym) * (y - ym);
        syp += (y - ym) * (p - pm);
    }
    if n < 2.0 || syy <= 0.0 {
        return Err(ModelError::Undefined {
            model: MODEL,
            reason: format!(
                "need at least two distinct heights inside {} m < y < {} m, got {n}",
                window.0, window.1
            ),
        });
    }
    Ok(syp / syy)
}

/// Voidage from a dynamic-pressure profile read the way the experiment was read (Eq. 5.1-2):
/// the slope of [`dynamic_pressure_slope`], then [`voidage_from_gradient`].
///
/// * `profile`, `window` — as in [`dynamic_pressure_slope`]
/// * `rho_p`, `rho_f`, `g` — as in [`voidage_from_gradient`]
pub fn voidage_from_profile(
    profile: &[(f64, f64)],
    window: (f64, f64),
    rho_p: f64,
    rho_f: f64,
    g: f64,
) -> Result<f64> {
    voidage_from_gradient(dynamic_pressure_slope(profile, window)?, rho_p, rho_f, g)
}
