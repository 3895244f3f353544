//! `fluid_force` (src/coupling/particle_forces.rs) against the sub-models it stands for, bit
//! for bit.
//!
//! `fluid_force` evaluates drag (Eqs. 2.2-8, 2.2-10..12, Д of Eq. 5.2-4), Saffman–Mei lift
//! (Eqs. 2.2-13..17), Magnus lift (Eqs. 2.2-18, 2.2-19) and the viscous torque (Eqs. 2.2-20,
//! 2.2-21) along one straight path (the sub-models' formulas, their `eval`s, with their range
//! tests, their `check`s, asked together without a branch), and hands the inputs the
//! sub-models might refuse to the sub-models themselves. [`reference`] below is the former
//! body of `fluid_force`, composed of the public sub-models ([`drag_force`], [`saffman_mei`],
//! [`magnus`], [`relative_spin`], [`rotation_reynolds`], [`ViscousTorque`]), each validating
//! its own inputs.
//!
//! Checked: for every input, both give `Ok` with the same bits in every component of drag,
//! lift and torque, in `re_p`, and the same two flags; or both give the same `Err` (variant,
//! model, quantity, the value's bits, the allowed range or reason). Bit equality, not a
//! tolerance, because the straight path is meant to perform exactly the sub-models'
//! floating-point operations in their order: any difference is an error of that claim, and a
//! run's state (and its SHA-256 in `bench_coupled`) must not change with it.
//!
//! The block form `fluid_forces` (the coupled step's: the straight path for a block of
//! particles at once, in vector instructions) is checked against `fluid_force` lane by lane,
//! for every instruction set the processor supports, in the same way: every lane's bits, or
//! the error of the first lane a sub-model refuses.
//!
//! Inputs: a proptest over realistic and extreme values (ε in (0, 1] and beyond, slips from 0
//! to `Re_p` beyond 2·10⁵, spins and vorticities putting Λ inside and outside Mei's range and
//! `Re_ω` below 20, between 20 and 1000 and above, zero vorticity, zero relative spin, lift
//! and torque on and off, Д < 1, NaN, ±∞, ±0, subnormals and `f64::MAX`), and a fixed-seed
//! sweep that also counts that every branch was reached.

use magbed::coupling::particle_forces::{
    BeadInFluid, FluidForce, FluidForceInputs, FluidForceModel, LANES, fluid_force,
    fluid_forces_isa,
};
use magbed::fluid_forces::drag::drag_force;
use magbed::fluid_forces::lift::{magnus, relative_spin, rotation_reynolds, saffman_mei};
use magbed::fluid_forces::torque::ViscousTorque;
use magbed::kernels::Isa;
use magbed::properties::Fluid;
use magbed::{ModelError, Result, Vec3};
use proptest::prelude::*;

/// The former body of `fluid_force`, verbatim (the bead's inputs unpacked): the sub-models
/// composed.
fn reference(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    bead: &BeadInFluid,
) -> Result<FluidForce> {
    let BeadInFluid {
        eps,
        u,
        curl_u,
        v,
        omega,
    } = *bead;
    let d = drag_force(fluid, d_p, eps, u, v, model.drag_factor)?;
    let mut out = FluidForce {
        drag: d.force,
        re_p: d.re_p,
        ..FluidForce::default()
    };
    let omega_r = relative_spin(omega, curl_u);
    if model.lift {
        match saffman_mei(fluid, d_p, u, v, omega, curl_u) {
            Ok(f) => out.lift += f,
            Err(ModelError::OutOfRange {
                quantity: "Lambda", ..
            }) => out.lift_skipped = true,
            Err(e) => return Err(e),
        }
        out.lift += magnus(fluid, d_p, u, v, omega_r)?;
    }
    if model.torque && omega_r.norm() > 0.0 {
        let re_omega = rotation_reynolds(fluid, d_p, omega_r)?;
        out.torque = if re_omega < 20.0 {
            ViscousTorque::LowReynolds.torque(fluid, d_p, omega_r)?
        } else if re_omega <= 1000.0 {
            ViscousTorque::Dennis.torque(fluid, d_p, omega_r)?
        } else {
            out.torque_extrapolated = true;
            ViscousTorque::Dennis.torque_extrapolated(fluid, d_p, omega_r)?
        };
    }
    Ok(out)
}

/// Every bit of a result: drag, lift, torque components, `re_p`, the two flags.
fn ok_bits(f: &FluidForce) -> ([u64; 10], bool, bool) {
    let b = |a: Vec3| [a.x.to_bits(), a.y.to_bits(), a.z.to_bits()];
    let (d, l, t) = (b(f.drag), b(f.lift), b(f.torque));
    (
        [
            d[0],
            d[1],
            d[2],
            l[0],
            l[1],
            l[2],
            t[0],
            t[1],
            t[2],
            f.re_p.to_bits(),
        ],
        f.lift_skipped,
        f.torque_extrapolated,
    )
}

/// An error with its value as bits (so that NaN values compare).
fn err_key(e: &ModelError) -> String {
    match e {
        ModelError::OutOfRange {
            model,
            quantity,
            value,
            allowed,
        } => format!(
            "OutOfRange {model} {quantity} {:#x} {allowed}",
            value.to_bits()
        ),
        ModelError::NonFinite {
            model,
            quantity,
            value,
        } => format!("NonFinite {model} {quantity} {:#x}", value.to_bits()),
        other => format!("{other:?}"),
    }
}

/// What the sweep reached, for the coverage counts.
#[derive(Default, Debug)]
struct Reached {
    err: usize,
    ok: usize,
    zero_slip: usize,
    mei_low: usize,
    mei_high: usize,
    lift_skipped: usize,
    low_re_torque: usize,
    dennis: usize,
    extrapolated: usize,
    re_p_beyond: usize,
}

/// One input of `fluid_force`.
#[derive(Debug, Clone, Copy)]
struct Input {
    model: FluidForceModel,
    fluid: Fluid,
    d_p: f64,
    eps: f64,
    u: Vec3,
    curl_u: Vec3,
    v: Vec3,
    omega: Vec3,
}

impl Input {
    fn bead(&self) -> BeadInFluid {
        BeadInFluid {
            eps: self.eps,
            u: self.u,
            curl_u: self.curl_u,
            v: self.v,
            omega: self.omega,
        }
    }
}

/// Compares `fluid_force` with [`reference`] on `x`; returns the reference's result.
fn check(x: &Input) -> std::result::Result<Result<FluidForce>, String> {
    let new = fluid_force(&x.model, &x.fluid, x.d_p, &x.bead());
    let old = reference(&x.model, &x.fluid, x.d_p, &x.bead());
    let same = match (&new, &old) {
        (Ok(a), Ok(b)) => ok_bits(a) == ok_bits(b),
        (Err(a), Err(b)) => err_key(a) == err_key(b),
        _ => false,
    };
    if same {
        Ok(old)
    } else {
        Err(format!("{x:?}\nnew {new:?}\nold {old:?}"))
    }
}

/// A magnitude `10^e` with a sign, or exactly zero.
fn scaled(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => (lo..hi, any::<bool>()).prop_map(|(e, neg)| {
            let m = 10f64.powf(e);
            if neg { -m } else { m }
        }),
        1 => Just(0.0),
    ]
}

/// Values no sub-model accepts everywhere.
fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(1e154),
        Just(1e300),
    ]
}

/// A component: mostly `scaled(lo, hi)`, sometimes a special value.
fn component(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![40 => scaled(lo, hi), 1 => special()]
}

fn vector(lo: f64, hi: f64) -> impl Strategy<Value = Vec3> {
    (component(lo, hi), component(lo, hi), component(lo, hi))
        .prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn scalar(realistic: impl Strategy<Value = f64>) -> impl Strategy<Value = f64> {
    prop_oneof![30 => realistic, 1 => special()]
}

fn input() -> impl Strategy<Value = Input> {
    let model = (
        scalar(prop_oneof![3 => Just(1.0), 2 => 0.05f64..1.0, 1 => 0.5f64..1.5]),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(drag_factor, lift, torque)| FluidForceModel {
            drag_factor,
            lift,
            torque,
        });
    let fluid = (
        scalar(prop_oneof![3 => Just(997.0), 1 => 1.0f64..3000.0, 1 => -10.0f64..10.0]),
        scalar(prop_oneof![3 => Just(0.000894), 1 => 1e-6f64..1.0]),
    )
        .prop_map(|(rho_f, mu_f)| Fluid { rho_f, mu_f });
    let d_p = scalar(prop_oneof![3 => Just(2.63e-3), 2 => 1e-5f64..2e-2, 1 => -1e-3f64..1e-3]);
    let eps = scalar(prop_oneof![
        4 => 0.3f64..1.0,
        1 => Just(1.0),
        1 => 1e-6f64..0.3,
        1 => (-300.0f64..0.0).prop_map(|e| 10f64.powf(e)),
        1 => -0.5f64..1.5,
    ]);
    (
        model,
        fluid,
        d_p,
        eps,
        vector(-10.0, 3.0),
        vector(-8.0, 6.0),
        vector(-10.0, 3.0),
        vector(-8.0, 6.0),
    )
        .prop_map(|(model, fluid, d_p, eps, u, curl_u, v, omega)| Input {
            model,
            fluid,
            d_p,
            eps,
            u,
            curl_u,
            v,
            omega,
        })
}

/// A direction component, exactly ±0 one time in three (zero components give ±0 in the
/// cross products, which the sums must treat as the sub-models do).
fn direction() -> impl Strategy<Value = f64> {
    prop_oneof![4 => -1.0f64..1.0, 1 => Just(0.0), 1 => Just(-0.0)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, rng_seed: proptest::test_runner::RngSeed::Fixed(63), ..ProptestConfig::default() })]

    /// Same bits or the same error, on inputs from the strategy above.
    #[test]
    fn fluid_force_equals_the_composed_sub_models(x in input()) {
        if let Err(msg) = check(&x) {
            prop_assert!(false, "{}", msg);
        }
    }

    /// The same with the vorticity and spin tied to the slip so that Λ and `Re_ω` sweep
    /// Mei's range and the torque regimes densely: `|∇×u| = 2 Λ |u−v| / d_p`,
    /// `ω = ½∇×u + ω_r` with `|ω_r| = 4 μf Re_ω / (ρf d_p²)`.
    #[test]
    fn fluid_force_equals_sub_models_across_lambda_and_re_omega(
        slip in (-4.0f64..2.5).prop_map(|e| 10f64.powf(e)),
        dir in (direction(), direction(), direction()),
        lambda in prop_oneof![0.004f64..0.41, (-4.0f64..1.0).prop_map(|e| 10f64.powf(e)), Just(0.005), Just(0.4)],
        re_omega in prop_oneof![0.0f64..40.0, 15.0f64..45.0, 900.0f64..1100.0, (-4.0f64..6.0).prop_map(|e| 10f64.powf(e)), Just(20.0), Just(40.0), Just(1000.0), Just(0.0)],
        eps in 0.2f64..=1.0,
        drag_factor in prop_oneof![Just(1.0), 0.2f64..1.0],
        lift in any::<bool>(),
        torque in any::<bool>(),
    ) {
        let fluid = Fluid::water();
        let d_p = 2.63e-3;
        let u = Vec3::new(dir.0, 1.0 + dir.1, dir.2) * slip;
        let v = Vec3::new(0.01 * dir.2, -0.02, 0.0);
        let s = (u - v).norm();
        let curl_u = Vec3::new(dir.2, dir.0, 1.0).normalize() * (2.0 * lambda * s / d_p);
        let w = 4.0 * fluid.mu_f * re_omega / (fluid.rho_f * d_p * d_p);
        let omega = 0.5 * curl_u + Vec3::new(1.0, dir.1, -dir.0).normalize() * w;
        let x = Input {
            model: FluidForceModel { drag_factor, lift, torque },
            fluid, d_p, eps, u, curl_u, v, omega,
        };
        if let Err(msg) = check(&x) {
            prop_assert!(false, "{}", msg);
        }
    }
}

/// A small deterministic generator (xorshift64*), for the fixed-seed sweep.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// ±10^e, e uniform in [lo, hi), or 0 with probability 1/10.
    fn scaled(&mut self, lo: f64, hi: f64) -> f64 {
        if self.next().is_multiple_of(10) {
            return 0.0;
        }
        let m = 10f64.powf(lo + (hi - lo) * self.unit());
        if self.next().is_multiple_of(2) { m } else { -m }
    }
    fn vector(&mut self, lo: f64, hi: f64) -> Vec3 {
        Vec3::new(
            self.scaled(lo, hi),
            self.scaled(lo, hi),
            self.scaled(lo, hi),
        )
    }
}

/// The model, fluid and diameter of draw `i` of the fixed-seed sweeps: Д < 1 one time in
/// three, lift and torque each off one time in four, another diameter one time in five.
fn sweep_model(rng: &mut Rng, i: u32) -> (FluidForceModel, Fluid, f64) {
    let model = FluidForceModel {
        drag_factor: if i.is_multiple_of(3) {
            0.3 + 0.7 * rng.unit()
        } else {
            1.0
        },
        lift: i % 4 != 1,
        torque: i % 4 != 2,
    };
    let d_p = if i.is_multiple_of(5) {
        1e-4 + 1e-2 * rng.unit()
    } else {
        2.63e-3
    };
    (model, Fluid::water(), d_p)
}

/// A fixed-seed sweep over water and the thesis's beads with every branch of the models
/// reached (the counts are asserted), plus each input made non-finite in turn.
#[test]
fn fixed_seed_sweep_reaches_every_branch_with_equal_bits() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut seen = Reached::default();
    for i in 0..200_000u32 {
        let (model, fluid, d_p) = sweep_model(&mut rng, i);
        let eps = if i % 7 == 0 {
            1.0
        } else {
            0.05 + 0.95 * rng.unit()
        };
        let u = rng.vector(-6.0, 2.5);
        let v = if i % 11 == 0 {
            u
        } else {
            rng.vector(-6.0, 1.0)
        };
        let curl_u = if i % 13 == 0 {
            Vec3::zeros()
        } else {
            rng.vector(-3.0, 4.0)
        };
        let omega = if i % 17 == 0 {
            0.5 * curl_u
        } else {
            rng.vector(-3.0, 4.0)
        };
        let mut x = Input {
            model,
            fluid,
            d_p,
            eps,
            u,
            curl_u,
            v,
            omega,
        };
        if i % 19 == 0 {
            // One input made non-finite or out of range.
            let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, 0.0][i as usize % 5];
            match (i / 19) % 8 {
                0 => x.u.x = bad,
                1 => x.v.y = bad,
                2 => x.curl_u.z = bad,
                3 => x.omega.x = bad,
                4 => x.eps = bad,
                5 => x.d_p = bad,
                6 => x.fluid.mu_f = bad,
                _ => x.model.drag_factor = bad,
            }
        }
        let r = check(&x).unwrap_or_else(|msg| panic!("input {i}: {msg}"));
        match r {
            Err(_) => seen.err += 1,
            Ok(f) => {
                seen.ok += 1;
                if f.re_p == 0.0 {
                    seen.zero_slip += 1;
                }
                if f.lift_skipped {
                    seen.lift_skipped += 1;
                }
                if f.torque_extrapolated {
                    seen.extrapolated += 1;
                }
                let omega_r = relative_spin(x.omega, x.curl_u);
                if x.model.torque && omega_r.norm() > 0.0 {
                    let re_w = rotation_reynolds(&x.fluid, x.d_p, omega_r).unwrap();
                    if re_w < 20.0 {
                        seen.low_re_torque += 1;
                    } else if re_w <= 1000.0 {
                        seen.dennis += 1;
                    }
                    if x.model.lift && !f.lift_skipped && f.re_p > 0.0 && x.curl_u.norm() > 0.0 {
                        if re_w <= 40.0 {
                            seen.mei_low += 1;
                        } else {
                            seen.mei_high += 1;
                        }
                    }
                }
            }
        }
        if let Err(ModelError::OutOfRange { quantity: "Re", .. }) =
            reference(&x.model, &x.fluid, x.d_p, &x.bead())
        {
            seen.re_p_beyond += 1;
        }
    }
    let counts = [
        seen.err,
        seen.ok,
        seen.zero_slip,
        seen.mei_low,
        seen.mei_high,
        seen.lift_skipped,
        seen.low_re_torque,
        seen.dennis,
        seen.extrapolated,
        seen.re_p_beyond,
    ];
    assert!(
        counts.iter().all(|&c| c >= 100),
        "a branch reached too rarely: {seen:?}"
    );
}

/// Hand-picked cases: the documented examples' inputs, each branch boundary, and each input
/// NaN or infinite with the others realistic (the same error as the sub-models).
#[test]
fn boundaries_and_non_finite_inputs_give_the_same_result() {
    let fluid = Fluid::water();
    let d_p = 2.63e-3;
    let base = Input {
        model: FluidForceModel {
            drag_factor: 0.8,
            lift: true,
            torque: true,
        },
        fluid,
        d_p,
        eps: 0.669,
        u: Vec3::new(0.001, 0.0553, -0.002),
        curl_u: Vec3::new(0.3, -1.0, 2.0),
        v: Vec3::new(0.0, 0.01, 0.0),
        omega: Vec3::new(5.0, 0.0, -3.0),
    };
    check(&base).unwrap().unwrap();
    // Re_p at and around Dallavalle's bound 2·10⁵, Re_ω at 20, 40 and 1000.
    let re_slip = |re: f64| re * fluid.mu_f / (fluid.rho_f * d_p);
    let re_spin = |re: f64| 4.0 * fluid.mu_f * re / (fluid.rho_f * d_p * d_p);
    for re in [
        2.0e5,
        2.0e5 * (1.0 - f64::EPSILON),
        2.0e5 * (1.0 + f64::EPSILON),
        1e-300,
        1.0,
    ] {
        let mut x = base;
        x.u = Vec3::new(0.0, re_slip(re), 0.0);
        x.v = Vec3::zeros();
        // Ok below 2·10⁵, Dallavalle's OutOfRange from it on: the same either way.
        let _ = check(&x).unwrap();
    }
    for re in [20.0, 40.0, 1000.0, 19.999_999, 1_000.000_001, 0.0] {
        let mut x = base;
        x.omega = 0.5 * x.curl_u + Vec3::new(0.0, 0.0, re_spin(re));
        check(&x).unwrap().unwrap();
    }
    let bads = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for bad in bads {
        for k in 0..17 {
            let mut x = base;
            match k {
                0 => x.u.x = bad,
                1 => x.u.y = bad,
                2 => x.u.z = bad,
                3 => x.v.x = bad,
                4 => x.v.z = bad,
                5 => x.curl_u.x = bad,
                6 => x.curl_u.y = bad,
                7 => x.omega.y = bad,
                8 => x.omega.z = bad,
                9 => x.eps = bad,
                10 => x.d_p = bad,
                11 => x.fluid.rho_f = bad,
                12 => x.fluid.mu_f = bad,
                13 => x.model.drag_factor = bad,
                14 => {
                    x.model.lift = false;
                    x.omega.x = bad;
                }
                15 => {
                    x.model.torque = false;
                    x.curl_u.z = bad;
                }
                _ => {
                    x.model.lift = false;
                    x.model.torque = false;
                    x.omega.x = bad;
                }
            }
            let r = check(&x).unwrap();
            if k < 14 {
                assert!(r.is_err(), "input {k} = {bad} accepted");
            }
        }
    }
}

/// `fluid_forces` for blocks of the fixed-seed sweep's kind of inputs, against `fluid_force`
/// lane by lane, for every supported instruction set: the same bits in every lane, or the
/// first refused lane's error. Per block one model, fluid and diameter (as in a run); the
/// block's length runs over 1..=LANES, lanes beyond it hold NaN from earlier blocks (they
/// must not matter), and one block in three has a non-finite or out-of-range input in one
/// lane (speeds up to 10^0.5 m/s keep `Re_p` inside Dallavalle's range elsewhere). Counted
/// and asserted: clean blocks, refused blocks, skipped Saffman–Mei lifts, and blocks whose
/// bad input the model does not use (the lane goes to the sub-models, which accept it).
#[test]
fn fluid_forces_of_a_block_equal_fluid_force_lane_by_lane_for_every_isa() {
    let isas = Isa::supported();
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let (mut clean, mut refused, mut skipped, mut fallback) = (0, 0, 0, 0);
    let mut inputs = FluidForceInputs::default();
    let mut lanes = [Input {
        model: FluidForceModel {
            drag_factor: 1.0,
            lift: true,
            torque: true,
        },
        fluid: Fluid::water(),
        d_p: 2.63e-3,
        eps: 1.0,
        u: Vec3::zeros(),
        curl_u: Vec3::zeros(),
        v: Vec3::zeros(),
        omega: Vec3::zeros(),
    }; LANES];
    for b in 0..6_000u32 {
        let (model, fluid, d_p) = sweep_model(&mut rng, b);
        let n = 1 + (b as usize * 7) % LANES;
        for (l, x) in lanes.iter_mut().enumerate().take(n) {
            let u = rng.vector(-6.0, 0.5);
            let curl_u = if l % 13 == 0 {
                Vec3::zeros()
            } else {
                rng.vector(-3.0, 4.0)
            };
            *x = Input {
                model,
                fluid,
                d_p,
                eps: if l % 7 == 0 {
                    1.0
                } else {
                    0.05 + 0.95 * rng.unit()
                },
                u,
                curl_u,
                v: if l % 11 == 0 {
                    u
                } else {
                    rng.vector(-6.0, 0.5)
                },
                omega: if l % 17 == 0 {
                    0.5 * curl_u
                } else {
                    rng.vector(-3.0, 4.0)
                },
            };
        }
        if b % 3 == 0 {
            let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, 0.0][b as usize % 5];
            let x = &mut lanes[(b as usize / 3) % n];
            match (b / 3) % 5 {
                0 => x.u.x = bad,
                1 => x.v.y = bad,
                2 => x.curl_u.z = bad,
                3 => x.omega.x = bad,
                _ => x.eps = bad,
            }
        }
        for (l, x) in lanes.iter().enumerate().take(n) {
            inputs.set(l, x.eps, x.u, x.curl_u, x.v, x.omega);
        }
        // What fluid_force gives lane by lane: all results, or the first error.
        let want: Result<Vec<FluidForce>> = lanes[..n]
            .iter()
            .map(|x| fluid_force(&x.model, &x.fluid, x.d_p, &x.bead()))
            .collect();
        for &isa in &isas {
            let mut out = [FluidForce::default(); LANES];
            let got = fluid_forces_isa(isa, &model, &fluid, d_p, &inputs, n, &mut out);
            match (&want, got) {
                (Ok(w), Ok(())) => {
                    for l in 0..n {
                        assert_eq!(
                            ok_bits(&out[l]),
                            ok_bits(&w[l]),
                            "{isa:?} block {b} lane {l}"
                        );
                    }
                }
                (Err(w), Err(g)) => assert_eq!(err_key(&g), err_key(w), "{isa:?} block {b}"),
                (w, g) => panic!("{isa:?} block {b}: fluid_force {w:?}, fluid_forces {g:?}"),
            }
        }
        match &want {
            Ok(w) => {
                clean += 1;
                skipped += w.iter().filter(|f| f.lift_skipped).count();
            }
            Err(_) => refused += 1,
        }
        // Lanes that went to the sub-models without an error (a non-finite input that the
        // model ignores, e.g. ω without lift and torque).
        if b % 3 == 0 && want.is_ok() {
            fallback += 1;
        }
        // Stale lanes for the next block: NaN everywhere beyond n.
        for l in n..LANES {
            inputs.set(
                l,
                f64::NAN,
                Vec3::repeat(f64::NAN),
                Vec3::repeat(f64::NAN),
                Vec3::repeat(f64::NAN),
                Vec3::repeat(f64::NAN),
            );
        }
    }
    println!(
        "{clean} clean blocks, {refused} refused, {skipped} lifts skipped, {fallback} fallbacks"
    );
    assert!(
        clean >= 3000 && refused >= 1000 && skipped >= 1000 && fallback >= 100,
        "coverage: {clean} clean blocks, {refused} refused, {skipped} lifts skipped, {fallback} fallbacks"
    );
}
