//! Drag correlations against hand arithmetic: the eight rows of Table 2.1, the definitions
//! Eq. 2.2-7, Eq. 2.2-8 and Eq. 2.2-9, Di Felice's Eq. 2.2-11 and Eq. 2.2-12 with Dallavalle's
//! Eq. 2.2-10, and the drag factor Eq. 5.2-3 / Eq. 5.2-4.
//!
//! Exact expectations (each computed in the test, never by the code under test):
//! - Table 2.1 at chosen Reynolds numbers where the arithmetic is short (written out in
//!   comments), e.g. `Table 2.1 Dallavalle` at Re = 100: `(0.632 + 4.8/10)² = 1.236544`.
//! - Creeping-flow limits: `C_D0 Re/24 → 1` as `Re → 0` for Stokes, Oseen, Schiller–Naumann,
//!   Putnam, Rowe–Henwood, Clift–Gauvin and White; Dallavalle's tends to `4.8²/24 = 0.96`
//!   instead (its `(4.8 Re^-0.5)²` term is 23.04/Re, not 24/Re).
//! - Range errors exactly at each stated bound.
//! - `β` of Eq. 2.2-12 lies in `[3.05, 3.7)`, with its minimum 3.05 at `log10 Re = 1.5`.
//! - The Di Felice force is parallel to `u − v`, with magnitude `Д C_D0 ε^-β ½ ρf |u−v|² A`.
//! - `Д(0) = 1`, `Д(0.58) = 1 − 0.56 · exp(0.62 ln 0.58)` (Eq. 5.2-4).
//! - VALIDATION.md item 3: rows of Table 5.1 reproduce their printed Д as `W / F_D` with the
//!   interstitial velocity `u0/ε`.
//!
//! Tolerances: closed forms evaluated with ≲ 10 floating-point operations agree with the hand
//! arithmetic to a few ulps, so `1e-14` relative is used for them (a real formula error shows
//! at 1e-4 or more). Table comparisons use the printed precision of the table.

use approx::assert_relative_eq;
use magbed::fluid_forces::drag::{
    DragCorrection, SingleSphere, beta, drag_coefficient, drag_coefficient_from_force, drag_force,
    particle_reynolds, stokes_drag,
};
use magbed::properties::Fluid;
use magbed::{ModelError, Vec3};
use proptest::prelude::*;
use serde_json::json;
use std::f64::consts::PI;

/// Relative tolerance for closed forms of a few operations: a handful of ulps (2.2e-16 each).
const ROUND_OFF: f64 = 1e-14;

fn cd0(model: SingleSphere, re: f64) -> f64 {
    match model.cd0(re) {
        Ok(x) => x,
        Err(e) => panic!("{} at Re = {re}: unexpected error {e}", model.name()),
    }
}

fn is_out_of_range<T: std::fmt::Debug>(r: magbed::Result<T>, quantity: &str) -> bool {
    matches!(r, Err(ModelError::OutOfRange { quantity: q, .. }) if q == quantity)
}

// ---------------------------------------------------------------- Table 2.1, row by row

#[test]
fn table_2_1_stokes_row() {
    // Table 2.1 Stokes: 24/Re. At Re = 0.5: 24/0.5 = 48; every number is exact in binary.
    assert_eq!(cd0(SingleSphere::Stokes, 0.5), 48.0);
    // At Re = 0.3: 24/0.3 = 80 up to the rounding of 0.3 (one division: round-off).
    assert_relative_eq!(
        cd0(SingleSphere::Stokes, 0.3),
        80.0,
        max_relative = ROUND_OFF
    );
}

#[test]
fn table_2_1_oseen_row() {
    // Table 2.1 Oseen: 24/Re (1 + 3Re/16). At Re = 4: 6 · (1 + 12/16) = 6 · 1.75 = 10.5.
    assert_relative_eq!(
        cd0(SingleSphere::Oseen, 4.0),
        10.5,
        max_relative = ROUND_OFF
    );
    // At Re = 0.16: 150 · (1 + 0.03) = 154.5.
    assert_relative_eq!(
        cd0(SingleSphere::Oseen, 0.16),
        154.5,
        max_relative = ROUND_OFF
    );
}

#[test]
fn table_2_1_schiller_naumann_row() {
    // Table 2.1 Schiller-Naumann: 24/Re (1 + 0.15 Re^0.687).
    // Re = 1: 24 · 1.15 = 27.6.
    assert_relative_eq!(
        cd0(SingleSphere::SchillerNaumann, 1.0),
        27.6,
        max_relative = ROUND_OFF
    );
    // Re = 100: 100^0.687 = 10^1.374 (computed as a power of ten, a different route),
    // C_D0 = 0.24 (1 + 0.15 · 10^1.374) ≈ 0.24 · 4.5489 ≈ 1.0917.
    let expected = 0.24 * (1.0 + 0.15 * 10f64.powf(1.374));
    assert_relative_eq!(expected, 1.0917, max_relative = 1e-4); // hand value, 5 digits
    assert_relative_eq!(
        cd0(SingleSphere::SchillerNaumann, 100.0),
        expected,
        max_relative = ROUND_OFF
    );
}

#[test]
fn table_2_1_dallavalle_row_is_eq_2_2_10() {
    // Table 2.1 Dallavalle = Eq. 2.2-10: (0.632 + 4.8 Re^-0.5)².
    // Re = 100: (0.632 + 0.48)² = 1.112² = 1.236544.
    assert_relative_eq!(
        cd0(SingleSphere::Dallavalle, 100.0),
        1.236544,
        max_relative = ROUND_OFF
    );
    // Re = 400: (0.632 + 0.24)² = 0.872² = 0.760384.
    assert_relative_eq!(
        cd0(SingleSphere::Dallavalle, 400.0),
        0.760384,
        max_relative = ROUND_OFF
    );
    // Re = 1: 5.432² = 29.506624.
    assert_relative_eq!(
        cd0(SingleSphere::Dallavalle, 1.0),
        29.506624,
        max_relative = ROUND_OFF
    );
}

#[test]
fn table_2_1_putnam_row_and_its_branch_gap() {
    // Table 2.1 Putnam: 24/Re (1 + Re^(2/3)/6) for Re < 10³, 0.439 for 10³ ≤ Re < 3·10⁵.
    // Re = 8: 8^(2/3) = 4, 3 · (1 + 4/6) = 5.
    assert_relative_eq!(
        cd0(SingleSphere::Putnam, 8.0),
        5.0,
        max_relative = ROUND_OFF
    );
    // Re = 125: 125^(2/3) = 25, 0.192 · (1 + 25/6) = 0.192 · 31/6 = 0.992.
    assert_relative_eq!(
        cd0(SingleSphere::Putnam, 125.0),
        0.992,
        max_relative = ROUND_OFF
    );
    // The constant branch starts at exactly 10³.
    assert_eq!(cd0(SingleSphere::Putnam, 1000.0), 0.439);
    assert_eq!(cd0(SingleSphere::Putnam, 2.9e5), 0.439);
    // Just below 10³ the first branch tends to 0.024 · (1 + 100/6) = 0.424: the two branches
    // do not meet (a jump of 0.015). Tolerance 1e-6: Re is 1e-9 below 10³.
    let below = cd0(SingleSphere::Putnam, 1000.0 - 1e-9);
    assert_relative_eq!(below, 0.024 * (1.0 + 100.0 / 6.0), max_relative = 1e-6);
    assert!(0.439 - below > 0.0149);
}

#[test]
fn table_2_1_rowe_henwood_row() {
    // Table 2.1 Rowe-Henwood: Schiller–Naumann's form for Re < 1000, 0.44 for Re ≥ 1000.
    assert_relative_eq!(
        cd0(SingleSphere::RoweHenwood, 1.0),
        27.6,
        max_relative = ROUND_OFF
    );
    assert_eq!(cd0(SingleSphere::RoweHenwood, 1000.0), 0.44);
    // The row states no upper bound ("Re ≥ 1000"), so a large Re is accepted.
    assert_eq!(cd0(SingleSphere::RoweHenwood, 1.0e7), 0.44);
    // Re = 999.999 ≈ 10³: 0.024 · (1 + 0.15 · 10^(3·0.687)) ≈ 0.4383 (Re 1e-6 below: 1e-6 rel).
    let expected = 0.024 * (1.0 + 0.15 * 10f64.powf(3.0 * 0.687));
    assert_relative_eq!(
        cd0(SingleSphere::RoweHenwood, 999.999),
        expected,
        max_relative = 1e-6
    );
}

#[test]
fn table_2_1_clift_gauvin_row() {
    // Table 2.1 Clift-Gauvin: 24/Re (1 + 0.15 Re^0.687 + 0.0175 Re / (1 + 4.25e4 Re^-1.16)).
    // Re = 1: 24 · (1.15 + 0.0175/42501).
    assert_relative_eq!(
        cd0(SingleSphere::CliftGauvin, 1.0),
        24.0 * (1.15 + 0.0175 / 42501.0),
        max_relative = ROUND_OFF
    );
    // Re = 10⁴: Re^0.687 = 10^2.748 = 559.76, Re^-1.16 = 10^-4.64 = 2.2909e-5 (powers of ten:
    // another route); 1 + 83.964 + 175/1.97363 = 1 + 83.964 + 88.669 = 173.633, · 24e-4
    // = 0.41672.
    let expected =
        24e-4 * (1.0 + 0.15 * 10f64.powf(2.748) + 175.0 / (1.0 + 4.25e4 * 10f64.powf(-4.64)));
    assert_relative_eq!(expected, 0.41672, max_relative = 2e-5); // hand value, 5 digits
    assert_relative_eq!(
        cd0(SingleSphere::CliftGauvin, 1.0e4),
        expected,
        max_relative = ROUND_OFF
    );
}

#[test]
fn table_2_1_white_row() {
    // Table 2.1 White: 24/Re + 6/(1 + Re^0.5) + 0.4.
    // Re = 4: 6 + 6/3 + 0.4 = 8.4.
    assert_relative_eq!(cd0(SingleSphere::White, 4.0), 8.4, max_relative = ROUND_OFF);
    // Re = 100: 0.24 + 6/11 + 0.4 = 0.64 + 0.5454... = 1.185454...
    assert_relative_eq!(
        cd0(SingleSphere::White, 100.0),
        0.64 + 6.0 / 11.0,
        max_relative = ROUND_OFF
    );
    // Upper bound inclusive: Re = 2e5 is allowed.
    assert!(SingleSphere::White.cd0(2.0e5).is_ok());
}

// ---------------------------------------------------------------- limits and ranges

#[test]
fn creeping_flow_limits_eq_2_2_9() {
    // Eq. 2.2-9: C_D0 → 24/Re as Re → 0. At Re = 1e-12 the corrections to C_D0 Re/24 = 1 are:
    // Oseen 3Re/16 ≈ 2e-13; Schiller–Naumann, Rowe–Henwood, Clift–Gauvin 0.15 Re^0.687
    // ≈ 8.5e-10; Putnam Re^(2/3)/6 ≈ 1.7e-9; White 6Re/(24(1+√Re)) + 0.4Re/24 ≈ 2.5e-13.
    // So |C_D0 Re/24 − 1| < 2e-9 for all of them (largest, Putnam's, 1.67e-9).
    let re = 1e-12;
    for m in SingleSphere::ALL {
        let ratio = cd0(m, re) * re / 24.0;
        if m == SingleSphere::Dallavalle {
            // (0.632 √Re + 4.8)²/24 → 4.8²/24 = 0.96; the next term 2·0.632·4.8·√Re/24
            // ≈ 2.53e-7 at Re = 1e-12, so |ratio − 0.96| < 3e-7.
            assert!((ratio - 0.96).abs() < 3e-7, "dallavalle: {ratio}");
            assert!(
                (ratio - 1.0).abs() > 0.039,
                "dallavalle must miss 1: {ratio}"
            );
        } else {
            assert!((ratio - 1.0).abs() < 2e-9, "{}: {ratio}", m.name());
        }
    }
    // The ratio of White's correlation converges to 1 at the rate of its 6/(1+√Re) term:
    // at Re = 1e-4, 1 + 6e-4/(24 · 1.01) + 0.4e-4/24 (hand), to round-off.
    let re = 1e-4;
    let white = cd0(SingleSphere::White, re) * re / 24.0;
    assert_relative_eq!(
        white,
        1.0 + 6e-4 / (24.0 * 1.01) + 0.4e-4 / 24.0,
        max_relative = ROUND_OFF
    );
}

#[test]
fn stated_range_bounds_of_table_2_1() {
    // (model, first Re outside the range above). At the bound itself the table says "<".
    let upper = [
        (SingleSphere::Stokes, 1.0),
        (SingleSphere::Oseen, 5.0),
        (SingleSphere::SchillerNaumann, 800.0),
        (SingleSphere::Dallavalle, 2.0e5),
        (SingleSphere::Putnam, 3.0e5),
        (SingleSphere::CliftGauvin, 3.0e5),
    ];
    for (m, bound) in upper {
        assert!(
            is_out_of_range(m.cd0(bound), "Re"),
            "{} at {bound}",
            m.name()
        );
        let just_below = f64::from_bits(bound.to_bits() - 1);
        assert!(m.cd0(just_below).is_ok(), "{} below {bound}", m.name());
    }
    // White is inclusive at 2e5; the next float above fails.
    let above = f64::from_bits(2.0e5f64.to_bits() + 1);
    assert!(is_out_of_range(SingleSphere::White.cd0(above), "Re"));
    // Re ≤ 0 is outside every row; non-finite input is NonFinite.
    for m in SingleSphere::ALL {
        assert!(is_out_of_range(m.cd0(0.0), "Re"), "{}", m.name());
        assert!(is_out_of_range(m.cd0(-1.0), "Re"), "{}", m.name());
        assert!(matches!(m.cd0(f64::NAN), Err(ModelError::NonFinite { .. })));
        assert!(matches!(
            m.cd0(f64::INFINITY),
            Err(ModelError::NonFinite { .. })
        ));
    }
}

#[test]
fn names_round_trip() {
    let names = [
        "stokes",
        "oseen",
        "schiller-naumann",
        "dallavalle",
        "putnam",
        "rowe-henwood",
        "clift-gauvin",
        "white",
    ];
    for (m, n) in SingleSphere::ALL.iter().zip(names) {
        assert_eq!(m.name(), n);
        assert_eq!(SingleSphere::from_name(n), Some(*m));
    }
    assert_eq!(SingleSphere::from_name("Stokes"), None);
    assert_eq!(SingleSphere::from_name("ergun"), None);
}

// ---------------------------------------------------------------- definitions 2.2-7..9

#[test]
fn stokes_drag_gives_24_over_re_by_eq_2_2_7() {
    let water = Fluid::water();
    let (d, s) = (2.63e-3, 1e-4);
    // Eq. 2.2-8 by hand: 997 · 2.63e-3 · 1e-4 / 0.000894 = 2.9330...e-1.
    let re = 997.0 * 2.63e-3 * 1e-4 / 0.000894;
    assert_relative_eq!(
        particle_reynolds(&water, d, s).unwrap(),
        re,
        max_relative = ROUND_OFF
    );
    // Eq. 2.2-9: 3π μf d |u−v|.
    let f = stokes_drag(&water, d, s).unwrap();
    assert_relative_eq!(
        f,
        3.0 * PI * 0.000894 * 2.63e-3 * 1e-4,
        max_relative = ROUND_OFF
    );
    // Eq. 2.2-7 applied to it: 3π μ d s / (½ ρ s² π d²/4) = 24 μ/(ρ d s) = 24/Re.
    let cd = drag_coefficient_from_force(f, &water, s, d).unwrap();
    assert_relative_eq!(cd, 24.0 / re, max_relative = ROUND_OFF);
    // Zero slip leaves C_D undefined; negative force is rejected.
    assert!(drag_coefficient_from_force(f, &water, 0.0, d).is_err());
    assert!(drag_coefficient_from_force(-1.0, &water, s, d).is_err());
    assert!(particle_reynolds(&water, d, -1.0).is_err());
    assert!(stokes_drag(&water, 0.0, s).is_err());
}

// ---------------------------------------------------------------- Di Felice 2.2-11/12

#[test]
fn di_felice_beta_eq_2_2_12_bounds_and_minimum() {
    // Minimum at log10 Re = 1.5: exp(0) = 1, β = 3.7 − 0.65 = 3.05. Re = 10^1.5 carries one
    // rounding, and β is flat there (dβ/dlog10Re = 0), so 1e-14 absolute holds.
    let re_min = 10f64.powf(1.5);
    assert!((beta(re_min).unwrap() - 3.05).abs() < 1e-14);
    // β(31.6): log10 31.6 = 1.49969, (1.5 − 1.49969)²/2 = 4.8e-8, β − 3.05 ≈ 0.65 · 4.8e-8
    // ≈ 3.1e-8 < 1e-7.
    let b = beta(31.6).unwrap();
    assert!(b > 3.05 && b - 3.05 < 1e-7, "beta(31.6) = {b}");
    // Re = 1: log10 = 0, β = 3.7 − 0.65 e^-1.125; Re = 100: β = 3.7 − 0.65 e^-0.125.
    assert_relative_eq!(
        beta(1.0).unwrap(),
        3.7 - 0.65 * (-1.125f64).exp(),
        max_relative = ROUND_OFF
    );
    assert_relative_eq!(
        beta(100.0).unwrap(),
        3.7 - 0.65 * (-0.125f64).exp(),
        max_relative = ROUND_OFF
    );
    // 3.05 ≤ β < 3.7 on log10 Re ∈ [−3, 6] (step 0.01; the lower bound less 1e-14 for the
    // rounding at the minimum), falling strictly before log10 Re = 1.5 and rising after it.
    let mut previous: Option<(f64, f64)> = None;
    for k in 0..=900 {
        let x = -3.0 + 0.01 * f64::from(k);
        let b = beta(10f64.powf(x)).unwrap();
        assert!(
            (3.05 - 1e-14..3.7).contains(&b),
            "beta at log10 Re {x}: {b}"
        );
        if let Some((x0, b0)) = previous {
            if x <= 1.495 {
                assert!(b < b0, "beta must fall on [{x0}, {x}]");
            } else if x0 >= 1.505 {
                assert!(b > b0, "beta must rise on [{x0}, {x}]");
            }
        }
        previous = Some((x, b));
    }
    assert!(is_out_of_range(beta(0.0), "Re_p"));
    assert!(is_out_of_range(beta(-3.0), "Re_p"));
    assert!(matches!(beta(f64::NAN), Err(ModelError::NonFinite { .. })));
}

#[test]
fn di_felice_coefficient_eq_2_2_11() {
    // Re = 100, ε = 0.5: C_D0 = 1.236544 (Eq. 2.2-10), β = 3.7 − 0.65 e^-0.125, and
    // C_D = C_D0 · 0.5^-β = 1.236544 · 2^β.
    let b = 3.7 - 0.65 * (-0.125f64).exp();
    assert_relative_eq!(
        drag_coefficient(100.0, 0.5).unwrap(),
        1.236544 * 2f64.powf(b),
        max_relative = ROUND_OFF
    );
    // ε = 1 is a single particle: C_D = C_D0 exactly.
    assert_relative_eq!(
        drag_coefficient(100.0, 1.0).unwrap(),
        1.236544,
        max_relative = ROUND_OFF
    );
    assert!(is_out_of_range(drag_coefficient(100.0, 0.0), "eps"));
    assert!(is_out_of_range(drag_coefficient(100.0, 1.0001), "eps"));
    assert!(is_out_of_range(drag_coefficient(2.0e5, 0.5), "Re"));
}

#[test]
fn di_felice_force_direction_and_magnitude() {
    let water = Fluid::water();
    let d = 2.63e-3;
    let (eps, factor) = (0.6, 0.8);
    // u − v = (0, 0.03, −0.04), |u − v| = 0.05.
    let u = Vec3::new(0.01, 0.05, -0.02);
    let v = Vec3::new(0.01, 0.02, 0.02);
    let f = drag_force(&water, d, eps, u, v, factor).unwrap();
    // By hand: Re = 997 · 2.63e-3 · 0.05 / 0.000894 ≈ 146.65; C_D0 = (0.632 + 4.8/√Re)²;
    // β from Eq. 2.2-12; |F| = Д C_D0 ε^-β ½ ρ s² π d²/4.
    let re: f64 = 997.0 * 2.63e-3 * 0.05 / 0.000894;
    let cd0 = (0.632 + 4.8 / re.sqrt()).powi(2);
    let b = 3.7 - 0.65 * (-(1.5 - re.log10()).powi(2) / 2.0).exp();
    let cd = factor * cd0 * eps.powf(-b);
    let mag = cd * 0.5 * 997.0 * 0.05 * 0.05 * PI * d * d / 4.0;
    assert_relative_eq!(f.re_p, re, max_relative = ROUND_OFF);
    assert_relative_eq!(f.cd.unwrap(), cd, max_relative = ROUND_OFF);
    // Components along the unit slip (0, 0.6, −0.8): 0 exactly in x (0 · scale).
    assert_eq!(f.force.x, 0.0);
    assert_relative_eq!(f.force.y, 0.6 * mag, max_relative = ROUND_OFF);
    assert_relative_eq!(f.force.z, -0.8 * mag, max_relative = ROUND_OFF);
    // Eq. 2.2-7 recovers the effective coefficient from the force.
    assert_relative_eq!(
        drag_coefficient_from_force(f.force.norm(), &water, 0.05, d).unwrap(),
        cd,
        max_relative = ROUND_OFF
    );
    // Д scales the force linearly: Д = 1 gives |F|/0.8.
    let g = drag_force(&water, d, eps, u, v, 1.0).unwrap();
    assert_relative_eq!(g.force.norm(), mag / 0.8, max_relative = ROUND_OFF);
}

#[test]
fn di_felice_force_zero_slip_and_errors() {
    let water = Fluid::water();
    let w = Vec3::new(0.1, -0.2, 0.3);
    let f = drag_force(&water, 2.63e-3, 0.7, w, w, 1.0).unwrap();
    assert_eq!(f.force, Vec3::zeros());
    assert_eq!(f.re_p, 0.0);
    assert_eq!(f.cd, None);
    let z = Vec3::zeros();
    let u = Vec3::new(0.0, 0.05, 0.0);
    assert!(is_out_of_range(
        drag_force(&water, 2.63e-3, 0.7, u, z, 0.0),
        "drag_factor"
    ));
    assert!(is_out_of_range(
        drag_force(&water, 2.63e-3, 0.7, u, z, 1.01),
        "drag_factor"
    ));
    assert!(is_out_of_range(
        drag_force(&water, 2.63e-3, 0.0, u, z, 1.0),
        "eps"
    ));
    assert!(is_out_of_range(
        drag_force(&water, -1.0, 0.7, u, z, 1.0),
        "d_p"
    ));
    let nan = Vec3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        drag_force(&water, 2.63e-3, 0.7, nan, z, 1.0),
        Err(ModelError::NonFinite { .. })
    ));
    let bad = Fluid {
        rho_f: 997.0,
        mu_f: 0.0,
    };
    assert!(drag_force(&bad, 2.63e-3, 0.7, u, z, 1.0).is_err());
    // Re_p = 2e5 exceeds Dallavalle's range: 2e5 · μ/(ρ d) ≈ 68.2 m/s slip.
    let fast = Vec3::new(0.0, 70.0, 0.0);
    assert!(is_out_of_range(
        drag_force(&water, 2.63e-3, 0.7, fast, z, 1.0),
        "Re"
    ));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(65), ..ProptestConfig::default() })]

    /// The drag is parallel to u − v (Eq. 2.2-11 force) with |F| = cd ½ ρ s² A (Eq. 2.2-7).
    /// Tolerance: 1e-12 relative, round-off of a few dozen operations.
    #[test]
    fn drag_is_along_slip(
        ux in -0.2..0.2f64, uy in -0.2..0.2f64, uz in -0.2..0.2f64,
        eps in 0.4..1.0f64, factor in 0.5..=1.0f64,
    ) {
        let u = Vec3::new(ux, uy, uz);
        prop_assume!(u.norm() > 1e-6);
        let water = Fluid::water();
        let f = drag_force(&water, 2.63e-3, eps, u, Vec3::zeros(), factor).unwrap();
        let fm = f.force.norm();
        prop_assert!(f.force.dot(&u) > 0.0);
        prop_assert!(f.force.cross(&u).norm() <= 1e-12 * fm * u.norm());
        let cd = drag_coefficient_from_force(fm, &water, u.norm(), 2.63e-3).unwrap();
        prop_assert!((cd - f.cd.unwrap()).abs() <= 1e-12 * cd);
    }
}

// ---------------------------------------------------------------- drag factor 5.2-3/4

#[test]
fn drag_correction_eq_5_2_4() {
    let c = DragCorrection::THESIS;
    assert_eq!((c.k1, c.k2), (0.56, 0.62));
    // Д(0) = 1 − 0.56 · 0^0.62 = 1 exactly.
    assert_eq!(c.factor(0.0).unwrap(), 1.0);
    // Д(0.58) = 1 − 0.56 · exp(0.62 · ln 0.58); ln 0.58 = −0.544727, · 0.62 = −0.337731,
    // exp = 0.713387, · 0.56 = 0.399497, Д ≈ 0.600503.
    let expected = 1.0 - 0.56 * (0.62 * 0.58f64.ln()).exp();
    assert_relative_eq!(expected, 0.600503, max_relative = 2e-6); // hand value, 6 digits
    assert_relative_eq!(c.factor(0.58).unwrap(), expected, max_relative = ROUND_OFF);
    // Outside the fitted 0 ≤ Б ≤ 0.58: an error, not an extrapolation.
    assert!(is_out_of_range(c.factor(0.5801), "chain_strength"));
    assert!(is_out_of_range(c.factor(-0.001), "chain_strength"));
    assert!(matches!(
        c.factor(f64::NAN),
        Err(ModelError::NonFinite { .. })
    ));
    // The general form Eq. 5.2-3 with other coefficients: 1 − 0.3 · 0.5¹ = 0.85.
    let lin = DragCorrection { k1: 0.3, k2: 1.0 };
    assert_relative_eq!(lin.factor(0.5).unwrap(), 0.85, max_relative = ROUND_OFF);
    assert!(is_out_of_range(
        DragCorrection { k1: 0.3, k2: 0.0 }.factor(0.5),
        "k2"
    ));
    assert!(is_out_of_range(
        DragCorrection { k1: -0.1, k2: 1.0 }.factor(0.5),
        "k1"
    ));
    // Coefficients that would drive Д to ≤ 0 are rejected: 1 − 2 · 0.5 = 0.
    assert!(is_out_of_range(
        DragCorrection { k1: 2.0, k2: 1.0 }.factor(0.5),
        "drag_factor"
    ));
}

#[test]
fn drag_correction_reynolds_validity() {
    // Stated validity of Eq. 5.2-4: 75 < Re_p < 190 (strict).
    assert!(DragCorrection::check_reynolds(75.0).is_err());
    assert!(DragCorrection::check_reynolds(75.01).is_ok());
    assert!(DragCorrection::check_reynolds(189.99).is_ok());
    assert!(DragCorrection::check_reynolds(190.0).is_err());
    // Table 5.1's own extremes (4LPM 0A at 74.2, 14LPM 60A at 192.1) lie outside it.
    assert!(DragCorrection::check_reynolds(74.2).is_err());
    assert!(DragCorrection::check_reynolds(192.1).is_err());
    assert!(DragCorrection::check_reynolds(f64::NAN).is_err());
}

// ---------------------------------------------------------------- VALIDATION.md item 3

/// Д = W / F_D on a resting particle at the measured ε with interstitial velocity u0/ε.
///
/// Table 5.1 rows (`/work/shared/data/table_5_1.tsv`):
/// `10LPM 60A  u0 0.0370  ε 0.669  Re_p 162.2  Д 0.5646` and
/// `4LPM 60A   u0 0.0134  ε 0.503  Re_p 78.1   Д 0.7707`.
/// W = (ρ_P − ρf) g V_p with ρ_P 1181, ρf 997, g 9.81, V_p = π d³/6, d = 2.63 mm.
///
/// Tolerance 0.002 on Д (VALIDATION.md item 3): ε is printed to 3 decimals, ±0.0005, and
/// F_D ∝ ε^-(β+2) roughly (β ≈ 3.2, C_D0 adds ~−0.3), so Д moves by ≈ 5 · 0.0005/0.67 ≈ 0.4 %
/// ≈ 0.002 within that rounding. Re_p is checked to half its printed unit, 0.05.
#[test]
fn table_5_1_rows_reproduce_drag_factor() {
    let water = Fluid::water();
    let d = 2.63e-3;
    let weight = (1181.0 - 997.0) * 9.81 * PI * d * d * d / 6.0;
    for (case, u0, eps, re_printed, d_printed) in [
        ("10LPM 60A", 0.0370, 0.669, 162.2, 0.5646),
        ("4LPM 60A", 0.0134, 0.503, 78.1, 0.7707),
    ] {
        let u = Vec3::new(0.0, u0 / eps, 0.0);
        let f = drag_force(&water, d, eps, u, Vec3::zeros(), 1.0).unwrap();
        assert!(
            (f.re_p - re_printed).abs() <= 0.05,
            "{case}: Re_p {}",
            f.re_p
        );
        let factor = weight / f.force.y;
        assert!(
            (factor - d_printed).abs() <= 0.002,
            "{case}: W/F_D = {factor}, printed {d_printed}"
        );
        // And the thesis's fit at this row's Б = 0.58 (Eq. 5.2-4) is a different number (the
        // fit is an average over all rows): 0.6005 vs 0.5646 / 0.7707.
        assert!((DragCorrection::THESIS.factor(0.58).unwrap() - d_printed).abs() > 0.03);
    }
}

// ---------------------------------------------------------------- oracle

#[test]
fn oracle_drag_entries() {
    use magbed::oracle::eval_value;
    let ok = |req: serde_json::Value| -> serde_json::Value {
        let ans = eval_value(&req);
        ans.get("ok")
            .cloned()
            .unwrap_or_else(|| panic!("{req}: {ans}"))
    };
    let a = ok(json!({"fn": "drag.cd0", "args": {"model": "dallavalle", "re": 100.0}}));
    assert_relative_eq!(
        a["cd0"].as_f64().unwrap(),
        1.236544,
        max_relative = ROUND_OFF
    );
    let a = ok(json!({"fn": "drag.beta", "args": {"re": 1.0}}));
    assert_relative_eq!(
        a["beta"].as_f64().unwrap(),
        3.7 - 0.65 * (-1.125f64).exp(),
        max_relative = ROUND_OFF
    );
    let a = ok(json!({"fn": "drag.correction", "args": {"chain_strength": 0.0}}));
    assert_eq!(a["drag_factor"].as_f64(), Some(1.0));
    // Zero slip: force 0, re_p 0 and no cd.
    let a = ok(json!({"fn": "drag.force", "args": {
        "eps": 0.6, "rho_f": 997.0, "mu_f": 0.000894, "d_p": 2.63e-3,
        "u": [0.0, 0.01, 0.0], "v": [0.0, 0.01, 0.0], "correction": 1.0}}));
    assert_eq!(a["force"], json!([0.0, 0.0, 0.0]));
    assert_eq!(a["re_p"].as_f64(), Some(0.0));
    assert!(a.get("cd").is_none());
    // Non-zero slip: the same numbers as drag_force's hand check (Re ≈ 146.65).
    let a = ok(json!({"fn": "drag.force", "args": {
        "eps": 0.6, "rho_f": 997.0, "mu_f": 0.000894, "d_p": 2.63e-3,
        "u": [0.0, 0.05, 0.0], "v": [0.0, 0.0, 0.0], "correction": 0.8}}));
    let re = 997.0 * 2.63e-3 * 0.05 / 0.000894;
    assert_relative_eq!(a["re_p"].as_f64().unwrap(), re, max_relative = ROUND_OFF);
    assert!(a["cd"].as_f64().unwrap() > 0.0);
    assert!(a["force"][1].as_f64().unwrap() > 0.0);
    // Errors are reported, not panicked.
    let e = eval_value(&json!({"fn": "drag.cd0", "args": {"model": "ergun", "re": 1.0}}));
    assert!(e.get("error").is_some());
    let e = eval_value(&json!({"fn": "drag.cd0", "args": {"model": "stokes", "re": 2.0}}));
    assert!(e["error"].as_str().unwrap().contains("Table 2.1 Stokes"));
}

#[test]
fn the_drag_exponent_is_the_log_slope_of_di_felice_s_drag() {
    // n = d ln|F_D| / d ln|u − v| against a centred difference of drag_force itself over a
    // relative step h = 1e-4: the difference's error is O(h²) ≈ 1e-8 relative (n's second
    // derivative is O(1)), its round-off ≈ 1e-16/h = 1e-12; 1e-6 allows both with room.
    // Limits: n → 1 as Re_p → 0 (Dallavalle's 4.8 Re^-0.5 term dominates C_D0: a linear
    // drag) and n → 2 as Re_p → ∞ (a constant C_D0; β's slope vanishes at both ends).
    use magbed::fluid_forces::drag::di_felice::drag_exponent;
    let water = Fluid::water();
    let d = 2.63e-3;
    let speed_at = |re: f64| re * water.mu_f / (water.rho_f * d);
    for &eps in &[0.3, 0.4, 0.6, 1.0] {
        for &re in &[0.1, 1.0, 10.0, 31.6, 100.0, 1000.0] {
            let w = speed_at(re);
            let h = 1e-4;
            let f = |s: f64| {
                drag_force(&water, d, eps, Vec3::new(0.0, s, 0.0), Vec3::zeros(), 1.0)
                    .unwrap()
                    .force
                    .y
            };
            let numeric =
                (f(w * (1.0 + h)).ln() - f(w * (1.0 - h)).ln()) / ((1.0 + h).ln() - (1.0 - h).ln());
            let n = drag_exponent(re, eps).unwrap();
            assert!(
                (n - numeric).abs() < 1e-6,
                "ε {eps}, Re {re}: {n} against {numeric}"
            );
        }
    }
    // At Re_p = 100: 1.57 in open liquid, 1.68 at ε 0.4 (the linearised coefficient is that
    // many times the secant |F|/|w|).
    assert!((drag_exponent(100.0, 1.0).unwrap() - 1.5685).abs() < 1e-3);
    assert!(drag_exponent(1e5, 1.0).unwrap() > 1.9);
    assert!(drag_exponent(0.0, 0.5).is_err());
    assert!(drag_exponent(10.0, 0.0).is_err());
}

#[test]
fn the_explicit_exchange_step_limit_of_a_packed_bed() {
    // Δt_max = 2 ρf ε V_p / ((1 − ε) n K) at ε 0.40, u0 0.0328 m/s (9 LPM), the thesis's
    // beads (d_p 2.63 mm) in water, written out (every factor by hand, to 4 digits):
    // u = u0/ε = 0.082 m/s; Re = 997 · 2.63e-3 · 0.082 / 8.94e-4 = 240.5;
    // C_D0 = (0.632 + 4.8/√240.5)² = (0.632 + 0.3095)² = 0.8865;
    // x = 1.5 − log10 240.5 = −0.8811, β = 3.7 − 0.65 e^(−x²/2) = 3.7 − 0.65 · 0.6782 = 3.2592;
    // ε^−β = 0.4^−3.2592 = 19.80; A = π (2.63e-3)²/4 = 5.4325e-6 m²;
    // F = 0.8865 · 19.80 · ½ · 997 · 0.082² · 5.4325e-6 = 3.192e-4 N, K = F/u = 3.893e-3 kg/s;
    // n = 2 − 0.3095/0.9415 + 0.9163 · 0.65 · 0.8811 · 0.6782 / 2.3026 = 2 − 0.3287 + 0.1546
    //   = 1.8259;
    // V_p = π d³/6 = 9.5251e-9 m³: Δt_max = 2 · 997 · 0.4 · 9.5251e-9 / (0.6 · 1.8259 · 3.893e-3)
    //   = 7.597e-6 / 4.2650e-3 = 1.781e-3 s.
    // Tolerance 0.3 %: the hand values carry 4 digits.
    use magbed::coupling::stability::explicit_exchange_step_limit;
    use magbed::properties::Particle;
    let water = Fluid::water();
    let bead = Particle::thesis();
    let dt = explicit_exchange_step_limit(&water, &bead, 0.40, 0.0328, 1.0).unwrap();
    assert!((dt / 1.781e-3 - 1.0).abs() < 3e-3, "{dt}");
    // Д scales K, so the limit by 1/Д; denser beds allow less.
    let with = explicit_exchange_step_limit(&water, &bead, 0.40, 0.0328, 0.6).unwrap();
    assert!((with * 0.6 / dt - 1.0).abs() < 1e-12);
    let dense = explicit_exchange_step_limit(&water, &bead, 0.33, 0.0328, 1.0).unwrap();
    assert!(dense < 0.5 * dt, "{dense}");
    assert!(explicit_exchange_step_limit(&water, &bead, 1.0, 0.0328, 1.0).is_err());
    assert!(explicit_exchange_step_limit(&water, &bead, 0.4, 0.0, 1.0).is_err());
}
