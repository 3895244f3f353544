//! Lift forces and viscous torque against hand arithmetic: Saffman (Eq. 2.2-13), Mei's
//! correction (Eq. 2.2-14, K-4) with its shear parameter (Eq. 2.2-15), relative spin and
//! rotation Reynolds number (Eq. 2.2-16, Eq. 2.2-17), Magnus lift (Eq. 2.2-18) with its
//! coefficient (Eq. 2.2-19), and the viscous torques (Eq. 2.2-20, Eq. 2.2-21, K-5).
//!
//! Exact expectations:
//! - Saffman in simple shear `u = (γ y, 0, 0)`, `∇×u = (0, 0, −γ)`: a bead lagging the flow
//!   (slip along +x) is lifted along +y, towards the faster fluid, with magnitude
//!   `1.61 d² (μρ/γ)^½ |u−v| γ`; only the slip component normal to ∇×u counts.
//! - Mei: factor 1 at `Re_ω = 0` for any Λ; the branches of Eq. 2.2-14 do **not** meet at
//!   `Re_ω = 40`: the lower one exceeds the upper by
//!   `e^-4 (1 − 0.3314 Λ^½) + (0.3314 − 0.0524 √40) Λ^½`, 0.0145–0.0179 over the Λ range.
//! - Magnus: along `(u−v) × ω_r`, normal to both, `C_L` capped at 0.5.
//! - Torque antiparallel to ω_r; at `Re_ω = 20` Dennis/low-Re = `2.01 (1 + 0.201 √20)/π
//!   ≈ 1.2149` (the two laws differ by 21 % where Dennis's range starts).
//!
//! Tolerances: closed forms of ≲ 20 floating-point operations agree with the hand arithmetic
//! to a few ulps: 1e-14 relative. Hand values quoted with fewer digits are compared to their
//! printed precision.

use approx::assert_relative_eq;
use magbed::fluid_forces::lift::{
    lift_coefficient, magnus, mei_factor, relative_spin, rotation_reynolds, saffman, saffman_mei,
    shear_parameter,
};
use magbed::fluid_forces::torque::ViscousTorque;
use magbed::properties::Fluid;
use magbed::{ModelError, Vec3};
use proptest::prelude::*;
use serde_json::json;
use std::f64::consts::PI;

/// Relative tolerance for closed forms of a few operations: a handful of ulps.
const ROUND_OFF: f64 = 1e-14;
const D: f64 = 2.63e-3;
const MU: f64 = 0.000894;
const RHO: f64 = 997.0;

fn water() -> Fluid {
    Fluid::water()
}

fn is_out_of_range<T: std::fmt::Debug>(r: magbed::Result<T>, quantity: &str) -> bool {
    matches!(r, Err(ModelError::OutOfRange { quantity: q, .. }) if q == quantity)
}

// ---------------------------------------------------------------- Saffman 2.2-13

#[test]
fn saffman_eq_2_2_13_direction_and_magnitude() {
    // γ = 2 1/s, slip 0.01 m/s along +x: (0.01, 0, 0) × (0, 0, −2) = (0, 0.02, 0);
    // F = 1.61 d² √(μρ/2) · 0.02 ≈ 1.4869e-7 N along +y.
    let curl = Vec3::new(0.0, 0.0, -2.0);
    let f = saffman(&water(), D, Vec3::new(0.01, 0.0, 0.0), Vec3::zeros(), curl).unwrap();
    let mag = 1.61 * D * D * (MU * RHO / 2.0).sqrt() * 0.02;
    assert_relative_eq!(mag, 1.4869e-7, max_relative = 1e-4); // hand value, 5 digits
    assert_eq!((f.x, f.z), (0.0, 0.0));
    assert_relative_eq!(f.y, mag, max_relative = ROUND_OFF);
    // A particle leading the flow (slip along −x) is pushed the other way.
    let g = saffman(&water(), D, Vec3::zeros(), Vec3::new(0.01, 0.0, 0.0), curl).unwrap();
    assert_relative_eq!(g.y, -mag, max_relative = ROUND_OFF);
    // A slip component along ∇×u adds nothing: (0.01, 0, 0.01) × (0, 0, −2) = (0, 0.02, 0).
    let h = saffman(&water(), D, Vec3::new(0.01, 0.0, 0.01), Vec3::zeros(), curl).unwrap();
    assert_relative_eq!(h.y, mag, max_relative = ROUND_OFF);
    assert_eq!((h.x, h.z), (0.0, 0.0));
    // |F| ∝ |∇×u|^½: doubling γ multiplies the force by √2.
    let k = saffman(
        &water(),
        D,
        Vec3::new(0.01, 0.0, 0.0),
        Vec3::zeros(),
        2.0 * curl,
    )
    .unwrap();
    assert_relative_eq!(k.y, 2f64.sqrt() * mag, max_relative = ROUND_OFF);
}

#[test]
fn saffman_zero_cases_and_errors() {
    let u = Vec3::new(0.01, 0.0, 0.0);
    let curl = Vec3::new(0.0, 0.0, -2.0);
    assert_eq!(
        saffman(&water(), D, u, Vec3::zeros(), Vec3::zeros()).unwrap(),
        Vec3::zeros()
    );
    assert_eq!(saffman(&water(), D, u, u, curl).unwrap(), Vec3::zeros());
    assert!(is_out_of_range(
        saffman(&water(), 0.0, u, Vec3::zeros(), curl),
        "d_p"
    ));
    let nan = Vec3::new(0.0, f64::NAN, 0.0);
    assert!(matches!(
        saffman(&water(), D, u, Vec3::zeros(), nan),
        Err(ModelError::NonFinite { .. })
    ));
}

// ---------------------------------------------------------------- Mei 2.2-14, Λ 2.2-15

#[test]
fn mei_eq_2_2_14_branches_by_hand() {
    // Λ = 0.04: Λ^½ = 0.2, a = 0.3314 · 0.2 = 0.06628.
    let a = 0.06628;
    // Re_ω = 0: (1 − a) · 1 + a = 1 (two roundings).
    assert_relative_eq!(
        mei_factor(0.04, 0.0).unwrap(),
        1.0,
        max_relative = ROUND_OFF
    );
    // Re_ω = 10: (1 − a) e^-1 + a ≈ 0.40978.
    let expected = (1.0 - a) * (-1f64).exp() + a;
    assert_relative_eq!(expected, 0.40978, max_relative = 2e-5); // hand value, 5 digits
    assert_relative_eq!(
        mei_factor(0.04, 10.0).unwrap(),
        expected,
        max_relative = ROUND_OFF
    );
    // Re_ω = 100 (upper branch): 0.0524 √(0.04 · 100) = 0.0524 · 2 = 0.1048.
    assert_relative_eq!(
        mei_factor(0.04, 100.0).unwrap(),
        0.1048,
        max_relative = ROUND_OFF
    );
}

#[test]
fn mei_branches_do_not_meet_at_re_omega_40() {
    // At Re_ω = 40 the lower branch applies ("Re_ω ≤ 40"); just above, the upper one.
    // Jump = e^-4 (1 − a) + a − 0.0524 √(40 Λ), a = 0.3314 Λ^½. By hand:
    // Λ = 0.005 → 0.01789, Λ = 0.1 → 0.01639, Λ = 0.4 → 0.01447 (5 digits).
    for (lambda, hand) in [(0.0051, 0.01788), (0.1, 0.01639), (0.399, 0.01447)] {
        let at = mei_factor(lambda, 40.0).unwrap();
        let above = mei_factor(lambda, f64::from_bits(40f64.to_bits() + 1)).unwrap();
        let a = 0.3314 * f64::sqrt(lambda);
        let jump = (1.0 - a) * (-4f64).exp() + a - 0.0524 * (40.0 * lambda).sqrt();
        // 1e-12 absolute: the upper branch moves by ~1e-17 over one ulp of Re_ω; the rest is
        // round-off of O(1) terms.
        assert!((at - above - jump).abs() < 1e-12, "Λ {lambda}");
        // 2e-5: the hand values are rounded to 5 decimals (±5e-6) and Λ = 0.0051/0.399 sit
        // just inside the open range (Λ = 0.005/0.4 in the comment), a ≲ 1e-5 change.
        assert!((jump - hand).abs() < 2e-5, "Λ {lambda}: jump {jump}");
        // Not continuous: a jump of ≈ 0.015–0.018, i.e. 9–15 % of the factor there.
        assert!(jump > 0.014);
    }
    // The upper branch alone is 0.0524 √40 Λ^½ = 0.331406 Λ^½, within 7e-6 Λ^½ of the lower
    // branch's 0.3314 Λ^½ term: what is missing at 40 is (1 − a) e^-4 only.
    assert!((0.0524 * 40f64.sqrt() - 0.3314).abs() < 7e-6);
}

#[test]
fn mei_lambda_range_eq_2_2_15() {
    // 0.005 < Λ < 0.4, open at both ends.
    assert!(is_out_of_range(mei_factor(0.005, 10.0), "Lambda"));
    assert!(is_out_of_range(mei_factor(0.4, 10.0), "Lambda"));
    assert!(is_out_of_range(mei_factor(0.0, 10.0), "Lambda"));
    assert!(mei_factor(0.0051, 10.0).is_ok());
    assert!(mei_factor(0.3999, 10.0).is_ok());
    assert!(is_out_of_range(mei_factor(0.1, -1.0), "Re_omega"));
    assert!(matches!(
        mei_factor(f64::NAN, 10.0),
        Err(ModelError::NonFinite { .. })
    ));
    // Λ by hand: d |∇×u| / (2 |u−v|) = 2.63e-3 · 2 / (2 · 0.01) = 0.263.
    let l = shear_parameter(
        D,
        Vec3::new(0.01, 0.0, 0.0),
        Vec3::zeros(),
        Vec3::new(0.0, 0.0, -2.0),
    )
    .unwrap();
    assert_relative_eq!(l, 0.263, max_relative = ROUND_OFF);
    let w = Vec3::new(0.0, 0.01, 0.0);
    assert!(matches!(
        shear_parameter(D, w, w, Vec3::new(0.0, 0.0, 1.0)),
        Err(ModelError::Undefined { .. })
    ));
}

/// K-4: the thesis writes Mei's correction with Re_ω; Mei's usual form uses Re_p. The code
/// implements Re_ω. A bead that does not spin relative to the fluid (ω = ½ ∇×u, Re_ω = 0)
/// in a flow with Re_p = 100 and Λ = 0.04 gets factor 1 as written (the full Saffman lift),
/// whereas the usual Re_p reading gives 0.0524 √(0.04 · 100) = 0.1048, ≈ 9.5 times less.
#[test]
fn k4_mei_written_with_re_omega() {
    let fluid = water();
    // Slip s with Re_p = ρ d s / μ = 100 → s = 100 μ / (ρ d); Λ = d γ / (2 s) = 0.04
    // → γ = 0.08 s / d.
    let s = 100.0 * MU / (RHO * D);
    let gamma = 0.08 * s / D;
    let u = Vec3::new(s, 0.0, 0.0);
    let curl = Vec3::new(0.0, 0.0, -gamma);
    let omega = 0.5 * curl; // co-rotating with the fluid: ω_r = 0
    assert_eq!(relative_spin(omega, curl), Vec3::zeros());
    let lambda = shear_parameter(D, u, Vec3::zeros(), curl).unwrap();
    assert_relative_eq!(lambda, 0.04, max_relative = ROUND_OFF);
    let f0 = saffman(&fluid, D, u, Vec3::zeros(), curl).unwrap();
    let f = saffman_mei(&fluid, D, u, Vec3::zeros(), omega, curl).unwrap();
    // As written (Re_ω = 0): F_SL = F_SL,0 to round-off.
    assert_relative_eq!(f.y, f0.y, max_relative = ROUND_OFF);
    // The Re_p reading, had by passing Re_p to mei_factor: 0.1048.
    let usual = mei_factor(lambda, 100.0).unwrap();
    assert_relative_eq!(usual, 0.1048, max_relative = 1e-12);
    assert!(f.y / (usual * f0.y) > 9.5);
}

#[test]
fn saffman_mei_zero_cases() {
    // F_SL,0 = 0 when ∇×u = 0 or u = v: zero without evaluating Λ (which would be out of
    // range, 0, or undefined).
    let u = Vec3::new(0.01, 0.0, 0.0);
    let z = Vec3::zeros();
    assert_eq!(saffman_mei(&water(), D, u, z, z, z).unwrap(), z);
    assert_eq!(
        saffman_mei(&water(), D, u, u, z, Vec3::new(0.0, 0.0, 1.0)).unwrap(),
        z
    );
    // Otherwise Λ must be in range: here Λ = 2.63e-3 · 20 / 0.02 = 2.63 > 0.4.
    assert!(is_out_of_range(
        saffman_mei(&water(), D, u, z, z, Vec3::new(0.0, 0.0, 20.0)),
        "Lambda"
    ));
}

// ---------------------------------------------------------------- 2.2-16, 2.2-17

#[test]
fn relative_spin_and_rotation_reynolds() {
    // Eq. 2.2-16: (1, 2, 3) − ½ (2, 0, −4) = (0, 2, 5).
    let w = relative_spin(Vec3::new(1.0, 2.0, 3.0), Vec3::new(2.0, 0.0, -4.0));
    assert_eq!(w, Vec3::new(0.0, 2.0, 5.0));
    // Eq. 2.2-17: ρ d² |ω_r| / (4 μ) = 997 · (2.63e-3)² · √29 / (4 · 0.000894) ≈ 10.385.
    let re = rotation_reynolds(&water(), D, w).unwrap();
    let expected = RHO * D * D * 29f64.sqrt() / (4.0 * MU);
    assert_relative_eq!(expected, 10.385, max_relative = 5e-5); // hand value, 5 digits
    assert_relative_eq!(re, expected, max_relative = ROUND_OFF);
    assert!(is_out_of_range(rotation_reynolds(&water(), 0.0, w), "d_p"));
}

// ---------------------------------------------------------------- Magnus 2.2-18/19

#[test]
fn magnus_eq_2_2_18_direction_and_magnitude() {
    // Slip (0, 0.05, 0), ω_r (0, 0, 3): C_L = min(0.5, 2.63e-3 · 3 / 0.05) = 0.1578;
    // (u−v) × ω_r = (0.05 · 3, 0, 0) = (0.15, 0, 0), / |ω_r| = (0.05, 0, 0);
    // F = ½ ρ · 0.05 · 0.1578 · A · 0.05 along +x, A = π d²/4 ≈ 1.0683e-6 N.
    let u = Vec3::new(0.0, 0.05, 0.0);
    let w = Vec3::new(0.0, 0.0, 3.0);
    let c_l = lift_coefficient(D, u, w).unwrap();
    assert_relative_eq!(c_l, 0.1578, max_relative = ROUND_OFF);
    let f = magnus(&water(), D, u, Vec3::zeros(), w).unwrap();
    let mag = 0.5 * RHO * 0.05 * 0.1578 * (PI * D * D / 4.0) * 0.05;
    assert_relative_eq!(mag, 1.0683e-6, max_relative = 5e-5); // hand value, 5 digits
    assert_relative_eq!(f.x, mag, max_relative = ROUND_OFF);
    assert_eq!((f.y, f.z), (0.0, 0.0));
    // Reversing the spin reverses the lift.
    let g = magnus(&water(), D, u, Vec3::zeros(), -w).unwrap();
    assert_relative_eq!(g.x, -mag, max_relative = ROUND_OFF);
}

#[test]
fn magnus_lift_coefficient_cap_eq_2_2_19() {
    let u = Vec3::new(0.0, 0.05, 0.0);
    // d |ω| / |u−v| = 2.63e-3 · 1000 / 0.05 = 52.6 > 0.5: capped.
    let w = Vec3::new(0.0, 0.0, 1000.0);
    assert_eq!(lift_coefficient(D, u, w).unwrap(), 0.5);
    // Exactly at the ramp's end: |ω| = 0.5 · 0.05 / d gives 0.5 (one rounding either way).
    let w_end = Vec3::new(0.0, 0.0, 0.5 * 0.05 / D);
    assert_relative_eq!(
        lift_coefficient(D, u, w_end).unwrap(),
        0.5,
        max_relative = ROUND_OFF
    );
    // F = ½ ρ s² · 0.5 · A for perpendicular slip and spin.
    let f = magnus(&water(), D, u, Vec3::zeros(), w).unwrap();
    assert_relative_eq!(
        f.x,
        0.5 * RHO * 0.05 * 0.05 * 0.5 * PI * D * D / 4.0,
        max_relative = ROUND_OFF
    );
    // Zero slip or zero spin: no lift. C_L alone: 0.5 (the limit) for zero slip, undefined
    // when both vanish.
    let z = Vec3::zeros();
    assert_eq!(magnus(&water(), D, u, u, w).unwrap(), z);
    assert_eq!(magnus(&water(), D, u, z, z).unwrap(), z);
    assert_eq!(lift_coefficient(D, z, w).unwrap(), 0.5);
    assert_eq!(lift_coefficient(D, u, z).unwrap(), 0.0);
    assert!(matches!(
        lift_coefficient(D, z, z),
        Err(ModelError::Undefined { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(66), ..ProptestConfig::default() })]

    /// The Magnus lift is normal to both u − v and ω_r (Eq. 2.2-18), and the low-Re torque is
    /// exactly −π μ d³ ω_r (Eq. 2.2-20). Tolerance 1e-12 relative: round-off of the cross
    /// product and a few scalings.
    #[test]
    fn magnus_normal_and_torque_opposes(
        sx in -0.1..0.1f64, sy in -0.1..0.1f64, sz in -0.1..0.1f64,
        wx in -50.0..50.0f64, wy in -50.0..50.0f64, wz in -50.0..50.0f64,
    ) {
        let s = Vec3::new(sx, sy, sz);
        let w = Vec3::new(wx, wy, wz);
        prop_assume!(s.norm() > 1e-6 && w.norm() > 1e-6);
        let f = magnus(&water(), D, s, Vec3::zeros(), w).unwrap();
        let scale = f.norm() * (s.norm() + w.norm());
        prop_assert!(f.dot(&s).abs() <= 1e-12 * scale);
        prop_assert!(f.dot(&w).abs() <= 1e-12 * scale);
        let t = ViscousTorque::LowReynolds.torque(&water(), D, w).unwrap();
        prop_assert!(t.dot(&w) < 0.0);
        prop_assert!((t + w * (PI * MU * D * D * D)).norm() <= 1e-12 * t.norm());
    }
}

// ---------------------------------------------------------------- torque 2.2-20/21

/// |ω_r| giving a chosen Re_ω (Eq. 2.2-17 inverted by hand): 4 μ Re_ω / (ρ d²).
fn spin_for(re_omega: f64, d: f64) -> f64 {
    4.0 * MU * re_omega / (RHO * d * d)
}

#[test]
fn viscous_torques_by_hand_and_opposing_spin() {
    let w = Vec3::new(0.0, 0.0, spin_for(100.0, D)); // Re_ω = 100, |ω| ≈ 51.86 rad/s
    let low = ViscousTorque::LowReynolds.torque(&water(), D, w).unwrap();
    // Eq. 2.2-20: −π μ d³ ω_r.
    assert_relative_eq!(low.z, -PI * MU * D.powi(3) * w.z, max_relative = ROUND_OFF);
    assert_eq!((low.x, low.y), (0.0, 0.0));
    // Eq. 2.2-21 with Re_ω^½ = 10: −2.01 μ d³ ω (1 + 2.01) = −6.0501 μ d³ ω.
    let dennis = ViscousTorque::Dennis.torque(&water(), D, w).unwrap();
    assert_relative_eq!(
        dennis.z,
        -6.0501 * MU * D.powi(3) * w.z,
        max_relative = ROUND_OFF
    );
    // Both oppose the relative spin, in any direction.
    let w2 = Vec3::new(3.0, -20.0, 40.0);
    for m in ViscousTorque::ALL {
        let t = m.torque(&water(), D, w2).unwrap();
        assert!(t.dot(&w2) < 0.0, "{}", m.name());
        assert!(t.cross(&w2).norm() <= 1e-12 * t.norm() * w2.norm());
    }
    // No relative spin: no low-Re torque.
    assert_eq!(
        ViscousTorque::LowReynolds
            .torque(&water(), D, Vec3::zeros())
            .unwrap(),
        Vec3::zeros()
    );
}

#[test]
fn torque_laws_compared_at_re_omega_20() {
    // At Re_ω = 20 (where Dennis's range starts): Dennis / low-Re = 2.01 (1 + 0.201 √20) / π
    // = 2.01 · 1.898899 / 3.141593 ≈ 1.21492. The laws do not join: they would cross at
    // √Re_ω = (π/2.01 − 1)/0.201 ≈ 2.80, Re_ω ≈ 7.8, outside Dennis's range.
    let w = Vec3::new(0.0, spin_for(20.0, D), 0.0);
    let low = ViscousTorque::LowReynolds.torque(&water(), D, w).unwrap();
    let dennis = ViscousTorque::Dennis.torque(&water(), D, w).unwrap();
    let ratio = dennis.y / low.y;
    assert_relative_eq!(
        ratio,
        2.01 * (1.0 + 0.201 * 20f64.sqrt()) / PI,
        max_relative = ROUND_OFF
    );
    assert_relative_eq!(ratio, 1.21492, max_relative = 5e-6); // hand value, 6 digits
}

#[test]
fn dennis_range_20_to_1000() {
    // The spins giving Re_ω = 20 and 1000 round-trip through Eq. 2.2-17 within an ulp or two,
    // so test just inside (1e-9 relative) and clearly outside the bounds.
    let at = |re: f64| Vec3::new(spin_for(re, D), 0.0, 0.0);
    assert!(
        ViscousTorque::Dennis
            .torque(&water(), D, at(20.0 * (1.0 + 1e-9)))
            .is_ok()
    );
    assert!(
        ViscousTorque::Dennis
            .torque(&water(), D, at(1000.0 * (1.0 - 1e-9)))
            .is_ok()
    );
    for re in [0.0, 19.99, 1000.01, 5000.0] {
        assert!(
            is_out_of_range(
                ViscousTorque::Dennis.torque(&water(), D, at(re)),
                "Re_omega"
            ),
            "Re_ω {re}"
        );
    }
    // The low-Re law states no bound.
    assert!(
        ViscousTorque::LowReynolds
            .torque(&water(), D, at(5000.0))
            .is_ok()
    );
    assert!(is_out_of_range(
        ViscousTorque::LowReynolds.torque(&water(), -D, at(1.0)),
        "d_p"
    ));
    let nan = Vec3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        ViscousTorque::Dennis.torque(&water(), D, nan),
        Err(ModelError::NonFinite { .. })
    ));
    assert_eq!(
        ViscousTorque::from_name("low-re"),
        Some(ViscousTorque::LowReynolds)
    );
    assert_eq!(
        ViscousTorque::from_name("dennis"),
        Some(ViscousTorque::Dennis)
    );
    assert_eq!(ViscousTorque::from_name("Dennis"), None);
    assert_eq!(ViscousTorque::Dennis.name(), "dennis");
    assert_eq!(ViscousTorque::LowReynolds.name(), "low-re");
}

/// K-5: Eq. 2.2-21 is printed with `|ω_r|^½`, which is not dimensionless. The code uses
/// `Re_ω^½`, so the dimensionless torque `|T| / (μ d³ |ω_r|)` is a function of Re_ω alone.
/// Two beads at the same Re_ω = 100 (d = 2.63 mm with |ω| = 51.855 rad/s, and d = 5.26 mm
/// with |ω| / 4 = 12.964 rad/s) must get the same value, 2.01 (1 + 0.201 · 10) = 6.0501.
/// The printed form would give 2.01 (1 + 0.201 √51.855) = 4.9193 and
/// 2.01 (1 + 0.201 √12.964) = 3.4646: different values for the same flow regime.
#[test]
fn k5_dennis_uses_re_omega() {
    let w1 = spin_for(100.0, D);
    let w2 = spin_for(100.0, 2.0 * D);
    assert_relative_eq!(w1, 51.855, max_relative = 1e-5); // hand value, 5 digits
    assert_relative_eq!(w2, w1 / 4.0, max_relative = ROUND_OFF);
    let dimensionless = |d: f64, w: f64| {
        let t = ViscousTorque::Dennis
            .torque(&water(), d, Vec3::new(0.0, 0.0, w))
            .unwrap();
        -t.z / (MU * d.powi(3) * w)
    };
    assert_relative_eq!(dimensionless(D, w1), 6.0501, max_relative = ROUND_OFF);
    assert_relative_eq!(dimensionless(2.0 * D, w2), 6.0501, max_relative = ROUND_OFF);
    // The printed |ω_r|^½ form, for contrast (not implemented): it depends on |ω| itself.
    let printed = |w: f64| 2.01 * (1.0 + 0.201 * w.sqrt());
    assert_relative_eq!(printed(w1), 4.9193, max_relative = 2e-5);
    assert_relative_eq!(printed(w2), 3.4646, max_relative = 2e-5);
    assert!((dimensionless(D, w1) - printed(w1)).abs() > 1.0);
}

// ---------------------------------------------------------------- oracle

#[test]
fn oracle_lift_and_torque_entries() {
    use magbed::oracle::eval_value;
    let ok = |req: serde_json::Value| -> serde_json::Value {
        let ans = eval_value(&req);
        ans.get("ok")
            .cloned()
            .unwrap_or_else(|| panic!("{req}: {ans}"))
    };
    let a = ok(json!({"fn": "lift.saffman", "args": {
        "d_p": D, "mu_f": MU, "rho_f": RHO,
        "u": [0.01, 0.0, 0.0], "v": [0.0, 0.0, 0.0], "curl_u": [0.0, 0.0, -2.0]}}));
    assert_relative_eq!(
        a["force"][1].as_f64().unwrap(),
        1.61 * D * D * (MU * RHO / 2.0).sqrt() * 0.02,
        max_relative = ROUND_OFF
    );
    let a = ok(json!({"fn": "lift.mei_factor", "args": {"lambda": 0.04, "re_omega": 100.0}}));
    assert_relative_eq!(
        a["factor"].as_f64().unwrap(),
        0.1048,
        max_relative = ROUND_OFF
    );
    let a = ok(json!({"fn": "lift.magnus", "args": {
        "rho_f": RHO, "d_p": D, "u": [0.0, 0.05, 0.0], "v": [0.0, 0.0, 0.0],
        "omega_r": [0.0, 0.0, 3.0]}}));
    assert_relative_eq!(
        a["force"][0].as_f64().unwrap(),
        0.5 * RHO * 0.05 * 0.1578 * (PI * D * D / 4.0) * 0.05,
        max_relative = ROUND_OFF
    );
    let w = spin_for(100.0, D);
    let a = ok(json!({"fn": "torque.viscous", "args": {
        "model": "dennis", "mu_f": MU, "rho_f": RHO, "d_p": D, "omega_r": [0.0, 0.0, w]}}));
    assert_relative_eq!(
        a["torque"][2].as_f64().unwrap(),
        -6.0501 * MU * D.powi(3) * w,
        max_relative = ROUND_OFF
    );
    let e = eval_value(&json!({"fn": "torque.viscous", "args": {
        "model": "dennis", "mu_f": MU, "rho_f": RHO, "d_p": D, "omega_r": [0.0, 0.0, 0.0]}}));
    assert!(e["error"].as_str().unwrap().contains("Re_omega"));
    let e = eval_value(&json!({"fn": "lift.mei_factor", "args": {"lambda": 0.5, "re_omega": 1.0}}));
    assert!(e.get("error").is_some());
}
