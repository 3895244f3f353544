//! Dimensionless groups, the pressure-probe chain and the bead susceptibility
//! (Ch. 2.3, 3.3, 3.4, 5.1), each against a value worked by hand.
//!
//! Exact expectations (arithmetic in the comments beside each number):
//! - Eq. 2.3-7 `Fr = u0²/(d_p g)`; Eq. 2.3-10 `Re_p = ρf (u0/ε) d_p/μf`.
//! - Eq. 2.3-14 `|F_IM,max| = 3μ0 m²/(2π d_p⁴)`; Eq. 2.3-13 `Б = |F_IM,max| / ((ρ_p−ρf) g V_p)`
//!   with `m = χ_e V_p B0/μ0` — at B0 = 15.3 mT and χ_P = 0.264 this is 0.5776, the value
//!   VALIDATION.md item 2 quotes against the table's printed 0.5800.
//! - Eq. 3.3-1 `P = 3514.9 (V − 2.379)`; Eq. 5.1-1 manometer formula and Eq. 5.1-2 its inverse.
//! - Eq. 3.4-5 `φ = w ρ_P/ρ_ferrite` = 2.35 %, Eq. 3.4-4 `χ_P = χ_ferrite φ` = 0.261 (Ch. 3.4.2).
//! - Eq. 4.2-21 `Δt_max = 2π/10 √(m_p/k_n)`.
//!
//! Tolerances: these are closed forms evaluated in double precision, so the comparisons are
//! relative 1e-12 (a few hundred ulps, room for the order of operations) unless a printed
//! number of the thesis is the reference, in which case half a unit of its last digit.

use approx::assert_relative_eq;
use magbed::ModelError;
use magbed::bed::{self, dimensionless::unsteady_force_frequency_limit, pressure};
use magbed::properties::{Fluid, Particle};
use magbed::timestep::{max_particle_timestep, timestep_warning};

const REL: f64 = 1e-12;

#[test]
fn froude_number_eq_2_3_7() {
    // 0.037² / (2.63e-3 · 9.81) = 0.001369 / 0.0258003 = 0.0530613985...
    let fr = bed::froude(0.037, 2.63e-3, 9.81).unwrap();
    assert_relative_eq!(fr, 0.053_061_398_510_870, max_relative = REL);
    assert!(bed::froude(0.037, 0.0, 9.81).is_err());
}

#[test]
fn particle_reynolds_eq_2_3_10_uses_interstitial_velocity() {
    // u0 = 0.0370 m/s at ε = 0.5: u0/ε = 0.074 m/s, and
    // 997 · 0.074 · 2.63e-3 / 0.000894 = 0.19403614 / 0.000894 = 217.04266...
    // (the table's printed Re_p column is checked row by row in tests/table_5_1_columns.rs).
    let re = bed::particle_reynolds(&Fluid::water(), 0.0370, 0.5, 2.63e-3).unwrap();
    assert_relative_eq!(re, 997.0 * 0.074 * 2.63e-3 / 0.000894, max_relative = REL);
    assert_relative_eq!(re, 217.042_662_192_394, max_relative = 1e-11);
    // ε outside (0, 1] is an error, not a number.
    for eps in [0.0, -0.1, 1.0001, f64::NAN] {
        assert!(bed::particle_reynolds(&Fluid::water(), 0.037, eps, 2.63e-3).is_err());
    }
}

#[test]
fn chain_strength_eq_2_3_13_at_the_strongest_field() {
    // χ_e = 0.264/(1 + 0.088) = 0.242647058..., V_p = π (2.63e-3)³/6 = 9.52502e-9 m³,
    // m = χ_e V_p B0/μ0 = 2.81398946e-5 A m², |F_IM,max| = 3μ0 m²/(2π d⁴) = 9.9305474e-6 N,
    // W = 184 · 9.81 · V_p = 1.71930410e-5 N, Б = 0.577591097.
    let c = bed::chain_strength(0.0153, &Particle::thesis(), 997.0, 9.81).unwrap();
    assert_relative_eq!(c.moment, 2.813_989_457_812_5e-5, max_relative = 1e-11);
    assert_relative_eq!(c.max_force, 9.930_547_397_460_94e-6, max_relative = 1e-11);
    assert_relative_eq!(
        c.buoyant_weight,
        1.719_304_097_366_33e-5,
        max_relative = 1e-11
    );
    assert_relative_eq!(c.chain_strength, 0.577_591_097_041_69, max_relative = 1e-11);
    // Б ∝ B0²: halving the field quarters it.
    let half = bed::chain_strength(0.0153 / 2.0, &Particle::thesis(), 997.0, 9.81).unwrap();
    assert_relative_eq!(
        half.chain_strength * 4.0,
        c.chain_strength,
        max_relative = REL
    );
    // No field, no chains.
    let zero = bed::chain_strength(0.0, &Particle::thesis(), 997.0, 9.81).unwrap();
    assert_eq!(zero.chain_strength, 0.0);
    // A bead lighter than the liquid has no buoyant weight to compare with: an error.
    let floater = Particle {
        rho_p: 990.0,
        ..Particle::thesis()
    };
    assert!(matches!(
        bed::chain_strength(0.0153, &floater, 997.0, 9.81),
        Err(ModelError::OutOfRange {
            quantity: "rho_p",
            ..
        })
    ));
}

#[test]
fn max_magnetic_force_eq_2_3_14_is_the_aligned_contact_limit() {
    // Eq. 2.3-14 is 6μ0 m²/(4π d⁴): m = 1 A m², d = 1 m gives 6 · 4π·1e-7 /(4π) = 6e-7 N.
    assert_relative_eq!(
        bed::max_magnetic_force(1.0, 1.0).unwrap(),
        6e-7,
        max_relative = REL
    );
    // r⁻⁴: doubling d divides by 16.
    assert_relative_eq!(
        bed::max_magnetic_force(1.0, 2.0).unwrap(),
        6e-7 / 16.0,
        max_relative = REL
    );
}

#[test]
fn probe_calibration_eq_3_3_1() {
    // 3514.9 · (3.0 − 2.379) = 3514.9 · 0.621 = 2182.7529 Pa; zero at the offset voltage.
    assert_relative_eq!(
        bed::probe_pressure(3.0).unwrap(),
        2182.7529,
        max_relative = REL
    );
    assert_eq!(bed::probe_pressure(2.379).unwrap(), 0.0);
    // The transducer's output range is ±5 V.
    assert!(bed::probe_pressure(5.5).is_err());
}

#[test]
fn manometer_formula_eq_5_1_1_and_its_inverse_eq_5_1_2() {
    // (1 − 0.6) · 184 · 9.81 = 722.016 Pa/m.
    let grad = bed::manometer_gradient(0.6, 1181.0, 997.0, 9.81).unwrap();
    assert_relative_eq!(grad, 722.016, max_relative = REL);
    // 5.1-2 inverts 5.1-1: dP_d/dy = −722.016 Pa/m gives back ε = 0.6.
    let eps = bed::voidage_from_gradient(-grad, 1181.0, 997.0, 9.81).unwrap();
    assert_relative_eq!(eps, 0.6, max_relative = REL);
    // 1 − 900/(184 · 9.81) = 1 − 900/1805.04 = 0.50139609...
    let eps = bed::voidage_from_gradient(-900.0, 1181.0, 997.0, 9.81).unwrap();
    assert_relative_eq!(eps, 0.501_396_090_945_353, max_relative = REL);
    // A rising dynamic pressure implies ε > 1: an error naming the implied voidage.
    assert!(matches!(
        bed::voidage_from_gradient(10.0, 1181.0, 997.0, 9.81),
        Err(ModelError::OutOfRange { value, .. }) if value > 1.0
    ));
}

#[test]
fn dynamic_pressure_eq_5_1_1_removes_the_hydrostatic_part() {
    // A column of still water: P(y) = P_h + ρ g (h − y) everywhere, so P_d = 0.
    let (rho, g, h, p_h) = (997.0, 9.81, 0.3, 101_325.0);
    for y in [0.0, 0.05, 0.17, 0.3] {
        let p = p_h + rho * g * (h - y);
        let pd = bed::dynamic_pressure(p, p_h, rho, g, y, h).unwrap();
        assert!(pd.abs() < 1e-9, "P_d = {pd} at y = {y}");
        // D-11: the form as printed, P − P_h − ρ g (y − h), leaves twice the hydrostatic
        // part (2 ρ g (h − y) = 5868 Pa at the floor), so it cannot be read with y upward.
        let printed = p - p_h - rho * g * (y - h);
        assert!(
            (printed - 2.0 * rho * g * (h - y)).abs() < 1e-9,
            "printed form {printed}"
        );
    }
}

#[test]
fn voidage_from_a_probe_profile_eq_5_1_2_fits_the_uniform_field_window() {
    // A bed of ε = 0.62 below h = 0.28 m: P_d = (1−ε)Δρ g (h − y) inside. Points outside
    // 0.05 < y < 0.25 m are given a wrong slope and must not count.
    let grad = (1.0 - 0.62) * 184.0 * 9.81;
    let mut profile: Vec<(f64, f64)> = (1..=24)
        .map(|k| {
            let y = 0.01 * k as f64;
            (y, grad * (0.28 - y))
        })
        .collect();
    profile.push((0.02, 1e4));
    profile.push((0.27, -1e4));
    let eps = pressure::voidage_from_profile(&profile, pressure::SLOPE_WINDOW, 1181.0, 997.0, 9.81)
        .unwrap();
    // A straight line is fitted exactly; round-off of 19 points: 1e-12 relative.
    assert_relative_eq!(eps, 0.62, max_relative = REL);
    assert!(
        pressure::voidage_from_profile(&[(0.1, 1.0)], pressure::SLOPE_WINDOW, 1181.0, 997.0, 9.81)
            .is_err()
    );
}

#[test]
fn bead_susceptibility_eqs_3_4_4_and_3_4_5() {
    // φ = 0.10 · 1181/5030 = 0.023479125 (the thesis's 2.35 %),
    // χ_P = 11.12 · φ = 0.261087873 (the thesis's 0.261).
    let phi = bed::ferrite_volume_fraction(0.10, 1181.0, 5030.0).unwrap();
    assert_relative_eq!(phi, 0.023_479_125_248_509, max_relative = REL);
    let chi = bed::bead_susceptibility(11.12, phi).unwrap();
    assert_relative_eq!(chi, 0.261_087_872_763_420, max_relative = REL);
    // Printed to three digits in Ch. 3.4.2: within half a unit of the last digit.
    assert!((chi - Particle::CHI_P_TEXT).abs() <= 0.0005);
    assert!((phi - 0.0235).abs() <= 0.00005);
    assert!(bed::ferrite_volume_fraction(1.2, 1181.0, 5030.0).is_err());
}

#[test]
fn unsteady_force_criterion_of_ch_2_2_6() {
    // 36 · 0.000894 / (997 · (2.63e-3)²) = 0.032184 / 0.0068961... = 4.66695 Hz.
    let f = unsteady_force_frequency_limit(&Fluid::water(), 2.63e-3).unwrap();
    assert_relative_eq!(f, 4.666_952_323_668_5, max_relative = 1e-11);
}

#[test]
fn max_particle_timestep_eq_4_2_21() {
    // m_p = 1181 · 9.52502e-9 = 1.12490479e-5 kg; 2π/10 · √(m_p/80) = 2.35609478e-4 s.
    let m_p = Particle::thesis().mass();
    assert_relative_eq!(m_p, 1.124_904_788_253_8e-5, max_relative = 1e-11);
    let dt = max_particle_timestep(m_p, 80.0).unwrap();
    assert_relative_eq!(dt, 2.356_094_782_575_2e-4, max_relative = 1e-11);
    // The sample input's DT = 2e-4 s is inside the limit, 3e-4 s is not: a warning.
    assert!(timestep_warning(2e-4, m_p, 80.0).unwrap().is_none());
    let w = timestep_warning(3e-4, m_p, 80.0).unwrap();
    assert!(w.is_some_and(|msg| msg.contains("Eq. 4.2-21")));
    assert!(max_particle_timestep(m_p, 0.0).is_err());
}
