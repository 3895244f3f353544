//! D-10: Adams–Bashforth 2 (Eq. 4.2-23 with K-9, `CHOICEPMINTEGRATION = 2`) is unstable
//! for the thesis's contacts at the thesis's particle step.
//!
//! Textbook expectation. A bead resting on the floor is a damped oscillator about its
//! equilibrium overlap: `δ'' = −ω² δ − 2ζω δ'`, `ω = √(k_n/m)`, ζ from the restitution
//! (Eq. 2.2-24: `ζ = −ln e / √(π² + ln² e)`). Written as `y' = λ y` with
//! `λ = ω(−ζ ± i√(1 − ζ²))`, a linear multistep method multiplies a mode by a root ρ of its
//! characteristic polynomial each step:
//! - AB2, `y₊ = y + (Δt/2)(3f − f₋)`: `ρ² − (1 + 3z/2) ρ + z/2 = 0`, `z = λΔt`. AB2's
//!   stability region touches the imaginary axis only at 0, so a lightly damped oscillator
//!   grows once ωΔt is large enough: for k_n 80 N/m, e 0.9 and the thesis's bead
//!   (m = 1.125·10⁻⁵ kg, ω = 2667 s⁻¹, ζ = 0.0335) at Δt = 2·10⁻⁴ s (ωΔt = 0.53),
//!   |ρ| = 1.0114 per step: the oscillation e-folds every 88 steps. At Δt = 10⁻⁴ s,
//!   |ρ| = 0.9917 and it decays. (A pair contact, with m/2, has ωΔt = 0.75: worse.)
//! - The semi-implicit Euler of the engine (`v₊ = v + aΔt`, `x₊ = x + v₊Δt`) has the step
//!   matrix `[[1 − ω²Δt², Δt(1 − 2ζωΔt)], [−ω²Δt, 1 − 2ζωΔt]]` on (δ, δ'); its eigenvalues have
//!   modulus √(1 − 2ζωΔt) < 1: it decays at Δt = 2·10⁻⁴ s.
//!
//! Measured: the engine's bead, released 1 % of the equilibrium overlap off equilibrium;
//! the growth per step of the oscillation envelope (the largest |δ − δ_eq| in each
//! 24-step window, fitted on log scale over 336 steps, all in the linear regime) has the
//! predicted per-step rate `ln|ρ|` within 2·10⁻⁴ (the peak-sampling bound derived in the
//! test; measured differences are 3–5·10⁻⁵).
//!
//! Seen in the coupled run: the default case with AB2 at the sample's Δt expands its
//! packed bed from 0.005 m to 0.022 m in 0.08 s with the inlet still ramping up, while with
//! Euler it stays packed (docs/DEVIATIONS.md D-10).

use magbed::Vec3;
use magbed::integrators::Integrator;
use magbed::particles::{Domain, Engine, EngineConfig, ParticleState};
use magbed::properties::Particle;

/// |ρ| of the dominant root of AB2 for z = λΔt (complex, as (re, im)).
fn ab2_growth(z: (f64, f64)) -> f64 {
    // ρ² + bρ + c = 0 with b = −(1 + 3z/2), c = z/2; ρ = (−b ± √(b² − 4c))/2.
    let (zr, zi) = z;
    let (br, bi) = (-(1.0 + 1.5 * zr), -1.5 * zi);
    let (cr, ci) = (0.5 * zr, 0.5 * zi);
    let (dr, di) = (br * br - bi * bi - 4.0 * cr, 2.0 * br * bi - 4.0 * ci);
    // Principal square root of d.
    let m = (dr * dr + di * di).sqrt();
    let sr = ((m + dr) / 2.0).sqrt();
    let si = ((m - dr) / 2.0).sqrt().copysign(di);
    let r1 = ((-br + sr) / 2.0, (-bi + si) / 2.0);
    let r2 = ((-br - sr) / 2.0, (-bi - si) / 2.0);
    let abs = |(a, b): (f64, f64)| (a * a + b * b).sqrt();
    abs(r1).max(abs(r2))
}

/// The measured envelope growth per step of a bead on the floor, and the prediction.
fn bead_on_the_floor(integrator: Integrator, dt: f64) -> (f64, f64) {
    let bead = Particle::thesis();
    let domain = Domain::new(Vec3::zeros(), Vec3::new(0.01, 0.05, 0.01)).unwrap();
    let mut cfg = EngineConfig::thesis(&bead, domain).unwrap();
    cfg.integrator = integrator;
    cfg.dt = dt;
    let m = bead.mass();
    let k = cfg.law_pw.k_n;
    let omega = (k / m).sqrt();
    let e: f64 = 0.9;
    let zeta = -e.ln() / (std::f64::consts::PI.powi(2) + e.ln().powi(2)).sqrt();
    // The engine's dashpot is this ζ (Eq. 2.2-24 with the wall's effective mass m).
    assert!((cfg.law_pw.eta_n / (2.0 * zeta * (k * m).sqrt()) - 1.0).abs() < 1e-12);
    let delta_eq = m * 9.81 / k;
    let r = bead.radius();
    let y_eq = r - delta_eq;
    let start = Vec3::new(0.005, y_eq + 0.01 * delta_eq, 0.005);
    let mut engine = Engine::new(ParticleState::at_rest(bead, vec![start]).unwrap(), cfg).unwrap();
    let (window, windows) = (24, 15);
    let mut peaks = Vec::new();
    for _ in 0..windows {
        let mut peak: f64 = 0.0;
        for _ in 0..window {
            engine.step().unwrap();
            peak = peak.max((engine.state().positions()[0].y - y_eq).abs());
        }
        peaks.push(peak);
    }
    // Still linear: the bead never left the floor (|δ − δ_eq| < δ_eq).
    assert!(peaks.iter().all(|&p| p < delta_eq), "{peaks:?}");
    // Least-squares slope of ln(peak) against the window's step, skipping the first
    // window (the start-up step and the spurious root).
    let pts: Vec<(f64, f64)> = peaks
        .iter()
        .enumerate()
        .skip(1)
        .map(|(w, p)| ((w * window) as f64, p.ln()))
        .collect();
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    let measured = (sxy / sxx).exp();
    // The library's closed form (used for the case warning) agrees with this file's.
    let library =
        magbed::integrators::oscillator_amplification(integrator, omega, zeta, dt).unwrap();
    let z = (-zeta * omega * dt, (1.0 - zeta * zeta).sqrt() * omega * dt);
    let predicted = match integrator {
        Integrator::AdamsBashforth2 => ab2_growth(z),
        // Semi-implicit Euler: det of the step matrix = 1 − 2ζωΔt, complex pair.
        Integrator::Euler => (1.0 - 2.0 * zeta * omega * dt).sqrt(),
    };
    assert!(
        (library - predicted).abs() < 1e-12,
        "{library} vs {predicted}"
    );
    (measured, predicted)
}

#[test]
fn d10_ab2_grows_a_resting_contact_at_the_thesis_step() {
    let (measured, predicted) = bead_on_the_floor(Integrator::AdamsBashforth2, 2e-4);
    eprintln!("AB2 2e-4: measured {measured}, predicted {predicted}");
    // The closed form first: 1.0114 per step (hand computation in the module doc).
    assert!((predicted - 1.0114).abs() < 1e-4, "{predicted}");
    // Envelope sampled once per 24 steps (≈ 2 periods, 11.8 steps each): the sampled peak
    // misses the true crest by at most half a step's phase (arg ρ / 2 ≈ 0.27 rad), i.e. by
    // up to 1 − cos 0.27 = 3.6 % in amplitude; over a 336-step fit that moves the per-step
    // rate ln|ρ| = 0.0113 by at most 2·0.036/336 ≈ 2·10⁻⁴, so the rate must agree to 2·10⁻⁴.
    assert!(
        (measured.ln() - predicted.ln()).abs() < 2e-4,
        "measured {measured}, predicted {predicted}"
    );
    assert!(measured > 1.0, "AB2 at Δt = 2e-4 s grows: {measured}");
}

#[test]
fn d10_ab2_is_stable_at_half_the_step_and_euler_at_the_thesis_step() {
    for (integrator, dt) in [
        (Integrator::AdamsBashforth2, 1e-4),
        (Integrator::Euler, 2e-4),
    ] {
        let (measured, predicted) = bead_on_the_floor(integrator, dt);
        eprintln!("{integrator:?} {dt}: measured {measured}, predicted {predicted}");
        assert!(predicted < 1.0, "{integrator:?} {dt}: {predicted}");
        // Same sampling argument as above (fewer steps per period at the larger ωΔt only
        // for Euler: still ≤ 2·10⁻⁴ on the rate).
        assert!(
            (measured.ln() - predicted.ln()).abs() < 2e-4,
            "{integrator:?} at {dt} s: measured {measured}, predicted {predicted}"
        );
    }
}

#[test]
fn d10_a_case_with_ab2_at_an_unstable_step_warns() {
    use magbed::case::Case;
    let mut case = Case::default_case();
    assert!(case.warnings().is_empty(), "{:?}", case.warnings());
    case.method.integrator = Integrator::AdamsBashforth2;
    let w = case.warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("D-10") && w[0].contains("pair contact"),
        "{}",
        w[0]
    );
    case.control.dt = 1e-4;
    assert!(case.warnings().is_empty(), "{:?}", case.warnings());
}
