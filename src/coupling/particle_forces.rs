//! The fluid's forces and torque on one particle, from the fluid state interpolated to it
//! (Fig. 4.1: drag with the optional Д correction, lift, torque; the body forces gravity and
//! buoyancy are the particle engine's).
//!
//! | part | model | when |
//! |---|---|---|
//! | drag | Di Felice, `Д C_D0 ε^−β ½ρf|u−v|(u−v)A` (Eqs. 2.2-10..12, 5.2-4) | always |
//! | Saffman lift with Mei's correction | Eqs. 2.2-13..17 | inside Mei's range `0.005 < Λ < 0.4`; outside it the lift is left out and the particle is counted ([`FluidForce::lift_skipped`]) — the source gives no value there, and a run must not stop on it |
//! | Magnus lift | Eqs. 2.2-18, 2.2-19 | always (zero without relative spin) |
//! | viscous torque | Eq. 2.2-20 for `Re_ω < 20`, Dennis (Eq. 2.2-21, K-5) for `20 ≤ Re_ω ≤ 1000` | beyond 1000 Dennis carried on, and the particle counted ([`FluidForce::torque_extrapolated`]) |
//!
//! The fluid receives the reaction `−(drag + lift)` ([`FluidForce::on_fluid`]).
//!
//! No formula is written here: each is its model's `eval` (generic over [`crate::real::Real`])
//! and each range test its model's `check`; this file composes them, the table's branches,
//! and evaluates the composition for a block of beads at once ([`fluid_forces`]).

use crate::fluid_forces::Slip;
use crate::fluid_forces::drag::di_felice::{BedSlip, drag_check, drag_eval};
use crate::fluid_forces::drag::{DragCorrection, drag_force};
use crate::fluid_forces::lift::magnus::{magnus_check, magnus_eval};
use crate::fluid_forces::lift::mei::{
    mei_covers, mei_factor_check, mei_factor_eval, shear_parameter_check, shear_parameter_eval,
};
use crate::fluid_forces::lift::saffman::{saffman_check, saffman_eval};
use crate::fluid_forces::lift::{
    RelativeSpin, Shear, magnus, relative_spin, relative_spin_eval, rotation_reynolds,
    rotation_reynolds_check, rotation_reynolds_eval, saffman_mei,
};
use crate::fluid_forces::torque::{TorqueTerms, ViscousTorque};
use crate::kernels::Isa;
use crate::properties::{Fluid, Particle};
use crate::real::{AllHold, Check, Real, scale3, select3};
use crate::{ModelError, Result, Vec3};

/// Which fluid forces act besides drag, and the drag factor Д.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidForceModel {
    /// The drag factor Д (1 without the chaining correction), from [`drag_factor_for_field`].
    pub drag_factor: f64,
    /// Include the Saffman–Mei and Magnus lift.
    pub lift: bool,
    /// Include the viscous torque.
    pub torque: bool,
}

/// The drag factor of a run (Eq. 5.2-4): `Д = 1 − 0.56 Б^0.62` with the chain strength Б of
/// the applied field `b0` (T, Eq. 2.3-13), or 1 without the correction. The thesis applies one
/// Д to the whole bed, from the uniform applied field.
pub fn drag_factor_for_field(
    b0: f64,
    particle: &Particle,
    rho_f: f64,
    g: f64,
    correction: Option<DragCorrection>,
) -> Result<f64> {
    match correction {
        None => Ok(1.0),
        Some(c) => {
            let b = crate::bed::chain_strength(b0, particle, rho_f, g)?.chain_strength;
            c.factor(b)
        }
    }
}

/// The fluid's action on one particle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FluidForce {
    /// Drag, N.
    pub drag: Vec3,
    /// Saffman–Mei plus Magnus lift, N.
    pub lift: Vec3,
    /// Viscous torque, N·m.
    pub torque: Vec3,
    /// Particle Reynolds number (Eq. 2.2-8).
    pub re_p: f64,
    /// Whether the Saffman–Mei lift was left out because Λ was outside Mei's range.
    pub lift_skipped: bool,
    /// Whether Dennis's torque was used beyond its range (Re_ω > 1000).
    pub torque_extrapolated: bool,
}

impl FluidForce {
    /// The force the particle exerts on the fluid, `−(drag + lift)`, N.
    pub fn on_fluid(&self) -> Vec3 {
        -(self.drag + self.lift)
    }
}

/// One bead in the fluid: what its fluid forces depend on besides the model, the liquid and
/// the bead's diameter (stage 2's interpolation and the bead's own motion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeadInFluid {
    /// Voidage ε at the bead's centre, 0 < ε ≤ 1.
    pub eps: f64,
    /// Interstitial fluid velocity u at the centre, m/s.
    pub u: Vec3,
    /// Its vorticity ∇×u at the centre, 1/s.
    pub curl_u: Vec3,
    /// The bead's velocity v, m/s.
    pub v: Vec3,
    /// The bead's spin ω, rad/s.
    pub omega: Vec3,
}

/// The fluid's forces and torque on a particle.
///
/// * `fluid` — ρf (kg/m³), μf (Pa·s); `d_p` — particle diameter, m
/// * `bead` — ε at the particle (0 < ε ≤ 1), the interstitial fluid velocity u there (m/s)
///   and its vorticity (1/s), the particle's velocity (m/s) and spin (rad/s)
///
/// The result (every bit) and the error are those of composing the sub-models
/// ([`drag_force`], [`saffman_mei`], [`magnus()`], [`rotation_reynolds`],
/// [`ViscousTorque::torque`]) as in the table above. The sub-models' own formulas (their
/// `eval`s) are evaluated along one straight path, each shared quantity once, and their own
/// range tests (their `check`s) asked together; wherever one could refuse an input or take
/// another branch than the straight path (a non-finite value, `Re_p` outside Dallavalle's
/// range, ε, Д or a property out of range), the sub-models themselves are called, which give
/// the error. `tests/fluid_force_fast_path.rs` checks the equality bit for bit.
///
/// `#[inline]`: inlined into a caller's loop over the beads, the call's argument and result
/// copies go away; inlining changes no floating-point operation (Rust neither contracts nor
/// reassociates them).
#[inline]
pub fn fluid_force(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    bead: &BeadInFluid,
) -> Result<FluidForce> {
    match straight_path(model, fluid, d_p, bead) {
        Some(f) => Ok(f),
        None => composed(model, fluid, d_p, bead),
    }
}

/// [`fluid_force`] composed of the sub-models themselves, each checking its range before its
/// formula: [`drag_force`] (Eqs. 2.2-10..12, 5.2-4), [`saffman_mei`] (Eqs. 2.2-13..17),
/// [`magnus()`] (Eqs. 2.2-18, 2.2-19), [`rotation_reynolds`] (Eq. 2.2-17) and
/// [`ViscousTorque`] (Eqs. 2.2-20, 2.2-21), branched as the module's table says. Arguments,
/// units and ranges as [`fluid_force`], which gives the same bits and errors by its straight
/// path (`tests/fluid_force_fast_path.rs`); this is the direct coupling path's call
/// ([`crate::coupling::CouplingPath::Direct`]).
pub fn fluid_force_composed(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    bead: &BeadInFluid,
) -> Result<FluidForce> {
    composed(model, fluid, d_p, bead)
}

/// [`BeadInFluid`] as [`lane`] reads it: the vectors as plain arrays.
#[derive(Debug, Clone, Copy)]
struct LaneBead {
    eps: f64,
    u: [f64; 3],
    curl_u: [f64; 3],
    v: [f64; 3],
    omega: [f64; 3],
}

/// One particle's result from [`lane`]: the fields of [`FluidForce`] as plain numbers, and
/// whether the straight path holds for this input (`ok`); if not, the numbers mean nothing.
#[derive(Debug, Clone, Copy, Default)]
struct LaneForce {
    drag: [f64; 3],
    lift: [f64; 3],
    torque: [f64; 3],
    re_p: f64,
    ok: bool,
    lift_skipped: bool,
    torque_extrapolated: bool,
}

/// [`fluid_force`] of one particle without `Result`s and without a branch: the sub-models'
/// formulas (their `eval`s: [`drag_eval`], [`saffman_eval`], [`shear_parameter_eval`],
/// [`mei_factor_eval`], [`magnus_eval`], [`ViscousTorque::factor`], with the shared
/// quantities `|u−v|`, `|∇×u|`, `ω_r`, `|ω_r|`, `Re_ω` computed once by the same functions)
/// all evaluated, and where a sub-model would take another branch the value chosen by a
/// select, so that a loop of it over a block of particles is compiled into vector
/// instructions ([`fluid_forces`]). `ok` is whether every sub-model's own range test (its
/// `check`, run with [`AllHold`]) holds on the branches [`composed`] takes: where it is
/// false, [`composed`] could err or branch otherwise, and the caller asks it.
///
/// The branches are [`composed`]'s: no drag and `Re_p = 0` when `u = v`; no Mei factor when
/// `|∇×u| = 0` or `u = v`; Λ outside Mei's range skips the Saffman–Mei lift (flagged); no
/// Magnus lift when `u = v` or `ω_r = 0`; no torque when `ω_r = 0`; the low-Re torque for
/// `Re_ω < 20`, Dennis's up to 1000 and beyond it (flagged). A quantity left out is +0, as
/// in [`composed`]'s sums (`0 + F_SL` holds no −0, so adding a left-out +0 Magnus term
/// changes no bit).
#[inline(always)]
fn lane(
    (model, fluid, d_p): (&FluidForceModel, &Fluid, f64),
    (lift_on, torque_on): (bool, bool),
    LaneBead {
        eps,
        u,
        curl_u,
        v,
        omega,
    }: LaneBead,
) -> LaneForce {
    let mut ok = AllHold::new();
    let zero = [0.0; 3];

    let bead = BedSlip {
        eps,
        slip: Slip::new(u, v),
    };
    let (slip, speed) = (bead.slip.slip, bead.slip.speed);
    let moving = speed != 0.0;
    let d = drag_eval(fluid, d_p, eps, model.drag_factor, slip, speed);
    drag_check(&mut ok, true, fluid, d_p, model.drag_factor, &bead, &d);
    let mut out = LaneForce {
        drag: select3(moving, d.force, zero),
        re_p: f64::select(moving, d.re_p, 0.0),
        ..LaneForce::default()
    };
    if !(lift_on || torque_on) {
        out.ok = ok.0;
        return out;
    }

    let relative = RelativeSpin::new(relative_spin_eval(omega, curl_u));
    let (omega_r, spin) = (relative.omega_r, relative.spin);
    let re_omega = rotation_reynolds_eval(fluid, d_p, spin);

    if lift_on {
        // saffman_mei: ω finite, Saffman's F_SL,0; where sheared, Λ, Re_ω and Mei's factor.
        let shear = Shear::new(curl_u);
        let vorticity = shear.vorticity;
        let sheared = vorticity != 0.0 && moving;
        ok.finite_vec(true, "Eq. 2.2-14 Saffman-Mei lift", "omega", omega);
        let f0 = saffman_eval(fluid, d_p, slip, curl_u, vorticity);
        saffman_check(&mut ok, true, fluid, d_p, &bead.slip, &shear, f0);
        let lambda = shear_parameter_eval(d_p, vorticity, speed);
        shear_parameter_check(&mut ok, sheared, d_p, &bead.slip, &shear, lambda);
        rotation_reynolds_check(&mut ok, sheared, fluid, d_p, omega_r, re_omega);
        let inside = mei_covers(lambda);
        let factor = mei_factor_eval(lambda, re_omega);
        // Outside Mei's range the lift is skipped, not an error: the factor's tests apply
        // inside it (those of Λ and Re_ω outside it are the shear parameter's and Re_ω's).
        mei_factor_check(&mut ok, sheared && inside, lambda, re_omega, factor);
        let saffman = sheared && inside;
        out.lift_skipped = sheared && !inside;
        let mut lift = [0, 1, 2].map(|k| 0.0 + f64::select(saffman, f0[k] * factor, 0.0));

        let f_ml = magnus_eval(fluid.rho_f, d_p, slip, speed, omega_r, spin);
        magnus_check(&mut ok, true, fluid.rho_f, d_p, &bead.slip, &relative, f_ml);
        let spinning = moving && spin != 0.0;
        let f_ml = select3(spinning, f_ml, zero);
        for k in 0..3 {
            lift[k] += f_ml[k];
        }
        out.lift = lift;
    }

    if torque_on {
        let turning = spin > 0.0;
        rotation_reynolds_check(&mut ok, turning, fluid, d_p, omega_r, re_omega);
        let (low, beyond) = ViscousTorque::regime(re_omega);
        let s = f64::select(
            low,
            ViscousTorque::LowReynolds.factor(fluid, d_p, re_omega),
            ViscousTorque::Dennis.factor(fluid, d_p, re_omega),
        );
        let torque = scale3(omega_r, s);
        // Dennis's range test holds by its branch (20 ≤ Re_ω ≤ 1000) or is not asked
        // (beyond); the low law's tests are Dennis's without it.
        let law = ViscousTorque::LowReynolds;
        let terms = TorqueTerms {
            omega_r,
            re_omega,
            t: torque,
        };
        law.check(&mut ok, turning, fluid, d_p, &terms, false);
        out.torque = select3(turning, torque, zero);
        out.torque_extrapolated = turning && beyond;
    }
    out.ok = ok.0;
    out
}

/// [`lane`] for the scalar [`fluid_force`]: `None` where the straight path does not hold.
#[inline(always)]
fn straight_path(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    bead: &BeadInFluid,
) -> Option<FluidForce> {
    let a = |w: Vec3| [w.x, w.y, w.z];
    let f = lane(
        (model, fluid, d_p),
        (model.lift, model.torque),
        LaneBead {
            eps: bead.eps,
            u: a(bead.u),
            curl_u: a(bead.curl_u),
            v: a(bead.v),
            omega: a(bead.omega),
        },
    );
    f.ok.then(|| f.into_force())
}

impl LaneForce {
    #[inline(always)]
    fn into_force(self) -> FluidForce {
        let v = |a: [f64; 3]| Vec3::new(a[0], a[1], a[2]);
        FluidForce {
            drag: v(self.drag),
            lift: v(self.lift),
            torque: v(self.torque),
            re_p: self.re_p,
            lift_skipped: self.lift_skipped,
            torque_extrapolated: self.torque_extrapolated,
        }
    }
}

/// Particles per block of [`fluid_forces`]. The block loop runs over a number of lanes known
/// only at run time, so that the compiler vectorises it rather than unrolling it into
/// scalar code.
pub const LANES: usize = 32;

/// The inputs of [`fluid_force`] for a block of up to [`LANES`] particles, one array per
/// quantity and component (`u[1][l]` is `u_y` of the particle in lane l): ε, u and ∇×u at
/// the particle, and its v and ω (units as in [`fluid_force`]). [`Default`] fills every lane
/// with a particle at rest in fluid at rest (ε = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidForceInputs {
    /// Voidage at the particle, 0 < ε ≤ 1.
    pub eps: [f64; LANES],
    /// Interstitial fluid velocity at the particle, m/s, per component.
    pub u: [[f64; LANES]; 3],
    /// Fluid vorticity ∇×u at the particle, 1/s, per component.
    pub curl_u: [[f64; LANES]; 3],
    /// Particle velocity, m/s, per component.
    pub v: [[f64; LANES]; 3],
    /// Particle spin, rad/s, per component.
    pub omega: [[f64; LANES]; 3],
}

impl Default for FluidForceInputs {
    fn default() -> Self {
        FluidForceInputs {
            eps: [1.0; LANES],
            u: [[0.0; LANES]; 3],
            curl_u: [[0.0; LANES]; 3],
            v: [[0.0; LANES]; 3],
            omega: [[0.0; LANES]; 3],
        }
    }
}

impl FluidForceInputs {
    /// Puts one particle's inputs into lane `l` (< [`LANES`]).
    #[inline]
    pub fn set(&mut self, l: usize, eps: f64, u: Vec3, curl_u: Vec3, v: Vec3, omega: Vec3) {
        self.eps[l] = eps;
        for k in 0..3 {
            self.u[k][l] = u[k];
            self.curl_u[k][l] = curl_u[k];
            self.v[k][l] = v[k];
            self.omega[k][l] = omega[k];
        }
    }
}

/// [`fluid_force`] of the first `n` (≤ [`LANES`]) particles of a block, into `out[..n]`:
/// every lane gets exactly the bits (or, at the first lane whose input a sub-model refuses,
/// the error) that [`fluid_force`] gives for it. The straight path is evaluated for all
/// lanes at once, in vector instructions of the widest instruction set the processor has
/// ([`crate::kernels::isa`]; every version gives the same bits, as each lane performs the
/// same IEEE-754 operations); a lane it does not hold for is handed to the sub-models.
/// `tests/fluid_force_fast_path.rs` checks this for every supported instruction set.
pub fn fluid_forces(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    inputs: &FluidForceInputs,
    n: usize,
    out: &mut [FluidForce; LANES],
) -> Result<()> {
    fluid_forces_isa(Isa::best(), model, fluid, d_p, inputs, n, out)
}

/// [`fluid_forces`] compiled for the instruction set `isa` (an unsupported one falls back to
/// [`Isa::Baseline`]); every version gives the same bits.
pub fn fluid_forces_isa(
    isa: Isa,
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    inputs: &FluidForceInputs,
    n: usize,
    out: &mut [FluidForce; LANES],
) -> Result<()> {
    let n = n.min(LANES);
    let mut lanes = LaneOutputs::default();
    match isa.or_baseline() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `or_baseline` returned AVX2 only if the processor supports it.
        Isa::Avx2 => unsafe { block_avx2(model, fluid, d_p, inputs, n, &mut lanes) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above, for AVX-512F.
        Isa::Avx512 => unsafe { block_avx512(model, fluid, d_p, inputs, n, &mut lanes) },
        _ => block(model, fluid, d_p, inputs, n, &mut lanes),
    }
    for l in 0..n {
        out[l] = if lanes.ok[l] != 0 {
            lanes.force(l)
        } else {
            let a = |w: &[[f64; LANES]; 3]| Vec3::new(w[0][l], w[1][l], w[2][l]);
            composed(
                model,
                fluid,
                d_p,
                &BeadInFluid {
                    eps: inputs.eps[l],
                    u: a(&inputs.u),
                    curl_u: a(&inputs.curl_u),
                    v: a(&inputs.v),
                    omega: a(&inputs.omega),
                },
            )?
        };
    }
    Ok(())
}

/// [`lane`]'s results for a block, one array per quantity and component (so that the block
/// loop stores them with vector instructions); the flags as 0 or 1.
#[derive(Debug, Clone, Copy)]
struct LaneOutputs {
    drag: [[f64; LANES]; 3],
    lift: [[f64; LANES]; 3],
    torque: [[f64; LANES]; 3],
    re_p: [f64; LANES],
    ok: [u8; LANES],
    lift_skipped: [u8; LANES],
    torque_extrapolated: [u8; LANES],
}

impl Default for LaneOutputs {
    fn default() -> Self {
        LaneOutputs {
            drag: [[0.0; LANES]; 3],
            lift: [[0.0; LANES]; 3],
            torque: [[0.0; LANES]; 3],
            re_p: [0.0; LANES],
            ok: [0; LANES],
            lift_skipped: [0; LANES],
            torque_extrapolated: [0; LANES],
        }
    }
}

impl LaneOutputs {
    /// Lane `l` as a [`FluidForce`].
    fn force(&self, l: usize) -> FluidForce {
        let v = |a: &[[f64; LANES]; 3]| Vec3::new(a[0][l], a[1][l], a[2][l]);
        FluidForce {
            drag: v(&self.drag),
            lift: v(&self.lift),
            torque: v(&self.torque),
            re_p: self.re_p[l],
            lift_skipped: self.lift_skipped[l] != 0,
            torque_extrapolated: self.torque_extrapolated[l] != 0,
        }
    }
}

/// [`block`] with AVX2 enabled (four lanes per vector instruction).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn block_avx2(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    inputs: &FluidForceInputs,
    n: usize,
    out: &mut LaneOutputs,
) {
    block(model, fluid, d_p, inputs, n, out)
}

/// [`block`] with AVX-512F enabled (eight lanes per vector instruction).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn block_avx512(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    inputs: &FluidForceInputs,
    n: usize,
    out: &mut LaneOutputs,
) {
    block(model, fluid, d_p, inputs, n, out)
}

/// [`lane`] over the first `n` lanes of a block, with the model's switches as constants.
#[inline(always)]
fn block(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    inputs: &FluidForceInputs,
    n: usize,
    out: &mut LaneOutputs,
) {
    let k = (model, fluid, d_p);
    match (model.lift, model.torque) {
        (true, true) => block_with::<true, true>(k, inputs, n, out),
        (true, false) => block_with::<true, false>(k, inputs, n, out),
        (false, true) => block_with::<false, true>(k, inputs, n, out),
        (false, false) => block_with::<false, false>(k, inputs, n, out),
    }
}

/// [`lane`] over the first `n` lanes, `(model, fluid, d_p)` the uniform inputs.
#[inline(always)]
fn block_with<const LIFT: bool, const TORQUE: bool>(
    (model, fluid, d_p): (&FluidForceModel, &Fluid, f64),
    x: &FluidForceInputs,
    n: usize,
    out: &mut LaneOutputs,
) {
    for l in 0..n.min(LANES) {
        let at = |w: &[[f64; LANES]; 3]| [w[0][l], w[1][l], w[2][l]];
        let f = lane(
            (model, fluid, d_p),
            (LIFT, TORQUE),
            LaneBead {
                eps: x.eps[l],
                u: at(&x.u),
                curl_u: at(&x.curl_u),
                v: at(&x.v),
                omega: at(&x.omega),
            },
        );
        for k in 0..3 {
            out.drag[k][l] = f.drag[k];
            out.lift[k][l] = f.lift[k];
            out.torque[k][l] = f.torque[k];
        }
        out.re_p[l] = f.re_p;
        out.ok[l] = u8::from(f.ok);
        out.lift_skipped[l] = u8::from(f.lift_skipped);
        out.torque_extrapolated[l] = u8::from(f.torque_extrapolated);
    }
}

/// [`fluid_force`] composed of the sub-models, each validating its inputs: the path for the
/// inputs [`straight_path`] leaves to it, which gives the sub-models' errors.
#[cold]
#[inline(never)]
fn composed(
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
