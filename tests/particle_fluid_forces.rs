//! The fluid's forces and torque on one particle in the coupled loop.
//!
//! Checks, each against the closed form it assembles (so round-off tolerances, 1e-15
//! relative): the drag is the Di Felice drag with the run's Д (Eq. 2.2-11, Eq. 5.2-4);
//! in uniform flow with no spin there is no lift and no torque; the reaction on the fluid is
//! exactly −(drag + lift); a spinning bead in still water gets the low-Re torque (Eq. 2.2-20)
//! below Re_ω = 20 and Dennis's (Eq. 2.2-21, K-5) above; the Saffman–Mei lift is left out and
//! counted where Λ is outside Mei's range (Eq. 2.2-15) instead of stopping the run; the drag
//! factor of the thesis's strongest field is `1 − 0.56 Б^0.62` with its Б (Eq. 2.3-13).

use magbed::Vec3;
use magbed::coupling::{BeadInFluid, FluidForceModel, drag_factor_for_field, fluid_force};
use magbed::fluid_forces::drag::{DragCorrection, drag_force};
use magbed::fluid_forces::torque::ViscousTorque;
use magbed::properties::{Fluid, Particle};

const D: f64 = 2.63e-3;

fn model(drag_factor: f64) -> FluidForceModel {
    FluidForceModel {
        drag_factor,
        lift: true,
        torque: true,
    }
}

#[test]
fn uniform_flow_gives_drag_only() {
    let w = Fluid::water();
    let u = Vec3::new(0.0, 0.05, 0.0);
    let f = fluid_force(
        &model(0.8),
        &w,
        D,
        &BeadInFluid {
            eps: 0.7,
            u,
            curl_u: Vec3::zeros(),
            v: Vec3::zeros(),
            omega: Vec3::zeros(),
        },
    )
    .unwrap();
    let exact = drag_force(&w, D, 0.7, u, Vec3::zeros(), 0.8).unwrap();
    assert_eq!(f.drag, exact.force);
    assert_eq!(f.lift, Vec3::zeros());
    assert_eq!(f.torque, Vec3::zeros());
    assert_eq!(f.on_fluid(), -exact.force);
    assert!(!f.lift_skipped);
}

#[test]
fn spinning_bead_in_still_water_gets_the_viscous_torque() {
    let w = Fluid::water();
    // Re_ω = ρ d² |ω| / (4μ): 997 · 6.9169e-6 · ω / 0.003576 = 1.9284 ω.
    for (omega, law) in [
        (5.0, ViscousTorque::LowReynolds),
        (50.0, ViscousTorque::Dennis),
    ] {
        let spin = Vec3::new(0.0, 0.0, omega);
        let f = fluid_force(
            &model(1.0),
            &w,
            D,
            &BeadInFluid {
                eps: 1.0,
                u: Vec3::zeros(),
                curl_u: Vec3::zeros(),
                v: Vec3::zeros(),
                omega: spin,
            },
        )
        .unwrap();
        let exact = law.torque(&w, D, spin).unwrap();
        assert!(
            (f.torque - exact).norm() <= 1e-15 * exact.norm(),
            "ω = {omega}"
        );
        assert!(f.torque.z < 0.0);
    }
}

#[test]
fn lift_outside_mei_range_is_skipped_and_counted() {
    let w = Fluid::water();
    // Slip 0.05 m/s, shear 1 /s: Λ = d |∇×u| / (2|u − v|) = 2.63e-3 / 0.1 = 0.0263, inside.
    let u = Vec3::new(0.0, 0.05, 0.0);
    let curl = Vec3::new(0.0, 0.0, 1.0);
    let inside = fluid_force(
        &model(1.0),
        &w,
        D,
        &BeadInFluid {
            eps: 0.8,
            u,
            curl_u: curl,
            v: Vec3::zeros(),
            omega: Vec3::zeros(),
        },
    )
    .unwrap();
    assert!(!inside.lift_skipped && inside.lift.norm() > 0.0);
    // Shear 100 /s: Λ = 2.63, outside 0.005 < Λ < 0.4.
    let outside = fluid_force(
        &model(1.0),
        &w,
        D,
        &BeadInFluid {
            eps: 0.8,
            u,
            curl_u: curl * 100.0,
            v: Vec3::zeros(),
            omega: Vec3::zeros(),
        },
    )
    .unwrap();
    assert!(outside.lift_skipped);
    // Only the Magnus part remains (ω_r = −½ ∇×u ≠ 0 here).
    let magnus =
        magbed::fluid_forces::lift::magnus(&w, D, u, Vec3::zeros(), -0.5 * curl * 100.0).unwrap();
    assert!((outside.lift - magnus).norm() <= 1e-15 * magnus.norm());
}

#[test]
fn drag_factor_of_the_strongest_field() {
    let p = Particle::thesis();
    let with =
        drag_factor_for_field(0.0153, &p, 997.0, 9.81, Some(DragCorrection::THESIS)).unwrap();
    let b = magbed::bed::chain_strength(0.0153, &p, 997.0, 9.81)
        .unwrap()
        .chain_strength;
    assert!((with - (1.0 - 0.56 * b.powf(0.62))).abs() < 1e-15);
    assert_eq!(
        drag_factor_for_field(0.0153, &p, 997.0, 9.81, None).unwrap(),
        1.0
    );
}
