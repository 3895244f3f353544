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

use std::f64::consts::PI;

use crate::drag::{DragCorrection, drag_force};
use crate::elementary;
use crate::lift::{magnus, relative_spin, rotation_reynolds, saffman_mei};
use crate::particles::Isa;
use crate::properties::{Fluid, Particle};
use crate::torque::ViscousTorque;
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

/// The fluid's forces and torque on a particle.
///
/// * `fluid` — ρf (kg/m³), μf (Pa·s); `d_p` — particle diameter, m
/// * `eps` — voidage at the particle, 0 < ε ≤ 1
/// * `u` — interstitial fluid velocity at the particle, m/s; `curl_u` — its vorticity, 1/s
/// * `v`, `omega` — the particle's velocity (m/s) and spin (rad/s)
///
/// The result (every bit) and the error are those of composing the sub-models
/// ([`drag_force`], [`saffman_mei`], [`magnus()`], [`rotation_reynolds`],
/// [`ViscousTorque::torque`]) as in the table above. The inputs are checked once, and the
/// formulas then evaluated along one straight path with the sub-models' floating-point
/// operations in their order; wherever a sub-model could refuse an input or take another
/// branch than the straight path (a non-finite value, `Re_p` outside Dallavalle's range,
/// ε, Д or a property out of range), the sub-models themselves are called, which give the
/// error. `tests/fluid_force_fast_path.rs` checks the equality bit for bit.
///
/// `#[inline]`: inlined into the coupled step's loop over the beads, the call's argument and
/// result copies (four `Vec3` and a `Result<FluidForce>` through memory) go away (callgrind:
/// 117 fewer instructions per bead and sub-step). Inlining changes no floating-point
/// operation: Rust neither contracts nor reassociates them.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn fluid_force(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    eps: f64,
    u: Vec3,
    curl_u: Vec3,
    v: Vec3,
    omega: Vec3,
) -> Result<FluidForce> {
    match straight_path(model, fluid, d_p, eps, u, curl_u, v, omega) {
        Some(f) => Ok(f),
        None => composed(model, fluid, d_p, eps, u, curl_u, v, omega),
    }
}

/// Whether `x` is finite and strictly positive (false for NaN).
#[inline]
fn positive_finite(x: f64) -> bool {
    x > 0.0 && x <= f64::MAX
}

/// Whether `x` is finite, as [`finite3`] (false for ±∞ and NaN).
#[inline]
#[allow(clippy::eq_op)] // as in finite3
fn finite(x: f64) -> bool {
    x - x == 0.0
}

/// The quantities of [`lane`] that are the same for every particle of a run: the fluid, the
/// diameter and Д, and the products of them that the formulas begin with (each computed
/// with the operations, in the order, that the formulas write).
#[derive(Debug, Clone, Copy)]
struct Uniform {
    /// ρf, μf, d_p finite and > 0, 0 < Д ≤ 1.
    valid: bool,
    rho_f: f64,
    mu_f: f64,
    d_p: f64,
    drag_factor: f64,
    /// A = π d_p²/4, m².
    area: f64,
    /// ρf d_p (the first product of Re_p).
    rho_d: f64,
    /// ρf d_p d_p and 4 μf (Re_ω).
    rho_dd: f64,
    four_mu: f64,
    /// μf ρf and 1.61 d_p d_p (Saffman).
    mu_rho: f64,
    saffman: f64,
    /// ½ ρf (Magnus).
    half_rho: f64,
    /// −π μf d_p³ and −2.01 μf d_p³ (the torques).
    torque_low: f64,
    torque_dennis: f64,
}

impl Uniform {
    #[inline(always)]
    fn new(model: &FluidForceModel, fluid: &Fluid, d_p: f64) -> Self {
        let (rho_f, mu_f, drag_factor) = (fluid.rho_f, fluid.mu_f, model.drag_factor);
        let base = mu_f * d_p.powi(3);
        Uniform {
            valid: positive_finite(rho_f)
                && positive_finite(mu_f)
                && positive_finite(d_p)
                && drag_factor > 0.0
                && drag_factor <= 1.0,
            rho_f,
            mu_f,
            d_p,
            drag_factor,
            area: PI * d_p * d_p / 4.0,
            rho_d: rho_f * d_p,
            rho_dd: rho_f * d_p * d_p,
            four_mu: 4.0 * mu_f,
            mu_rho: mu_f * rho_f,
            saffman: 1.61 * d_p * d_p,
            half_rho: 0.5 * rho_f,
            torque_low: -PI * base,
            torque_dennis: -2.01 * base,
        }
    }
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

/// `√(x² + y² + z²)`, added in nalgebra's order (`Vec3::norm`).
#[inline(always)]
fn norm3(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// `a × b` in nalgebra's operations (`Vec3::cross`).
#[inline(always)]
fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn scale3(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Whether all three components of `a` are finite: `x − x` is exactly +0 for a finite `x`
/// and NaN for ±∞ or NaN, so the sum is 0 exactly when every component is finite (one
/// comparison instead of three bit tests).
#[inline(always)]
#[allow(clippy::eq_op)] // x − x is the test: not 0 for x = ±∞ or NaN
fn finite3(a: [f64; 3]) -> bool {
    (a[0] - a[0]) + (a[1] - a[1]) + (a[2] - a[2]) == 0.0
}

/// `if c { a } else { +0 }`, component by component.
#[inline(always)]
fn select3(c: bool, a: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| if c { a[k] } else { 0.0 })
}

/// [`fluid_force`] of one particle without the sub-models' validation and `Result`s, and
/// without a branch: every formula is evaluated, and where a sub-model would take another
/// branch the value is chosen by a select (so that a loop of it over a block of particles
/// is compiled into vector instructions, [`fluid_forces`]). The same floating-point
/// operations in the same order as the sub-models (`sqrt`, nalgebra's `norm` and `cross`,
/// the [`crate::elementary`] `log10`, `exp` and `pow_positive` with the same arguments), each
/// shared quantity (`|u−v|`, `|∇×u|`, `ω_r`, `|ω_r|`, `Re_ω`, `A`) computed once. `ok` is
/// false wherever [`composed`] could err or branch otherwise; then the caller asks it.
///
/// The conditions, and the checks of the sub-models they stand for:
/// * ρf, μf, d_p finite and > 0; 0 < ε ≤ 1; 0 < Д ≤ 1; u, v finite (all sub-models);
/// * with lift or torque, ω and ∇×u finite (Saffman, Eq. 2.2-13; Saffman–Mei; Λ), and
///   `|ω_r|`, `Re_ω` finite (Eq. 2.2-17, Magnus, the torque);
/// * `|u−v|` finite; for `|u−v| > 0`: `0 < Re_p < 2·10⁵` (Dallavalle, Eq. 2.2-10; `log10`
///   of Eq. 2.2-12), `C_D0` and `C_D` finite (Eq. 2.2-10, 2.2-11), `F_D` finite;
/// * with lift: `|∇×u|` finite, `F_SL,0` and Λ finite (Eq. 2.2-13, 2.2-15), Mei's factor
///   finite (Eq. 2.2-14), `F_ML` finite (Eq. 2.2-18); with torque: `T` finite (2.2-20/21).
///
/// The branches are the sub-models' own: no drag and `Re_p = 0` when `u = v`, no Mei factor
/// when `|∇×u| = 0` or `u = v`, Λ outside `0.005 < Λ < 0.4` skips the Saffman–Mei lift
/// (flagged), no Magnus lift when `u = v` or `ω_r = 0`, no torque when `ω_r = 0`, the
/// low-Re torque for `Re_ω < 20`, Dennis's up to 1000 and beyond it (flagged). A quantity
/// left out is +0, as in the sub-models' sums (`0 + F_SL` holds no −0, so adding a left-out
/// +0 Magnus term changes no bit).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn lane(
    c: &Uniform,
    lift_on: bool,
    torque_on: bool,
    eps: f64,
    u: [f64; 3],
    curl_u: [f64; 3],
    v: [f64; 3],
    omega: [f64; 3],
) -> LaneForce {
    let mut ok = c.valid && eps > 0.0 && eps <= 1.0 && finite3(u) && finite3(v);

    // Drag, Eq. 2.2-11 with Dallavalle's C_D0 (Eq. 2.2-10), β of Eq. 2.2-12 and Д:
    // F_D = Д C_D0 ε^−β ½ ρf |u−v| (u−v) A, A = π d_p²/4 (m²), Re_p = ρf d_p |u−v| / μf.
    let slip = [u[0] - v[0], u[1] - v[1], u[2] - v[2]];
    let speed = norm3(slip);
    ok &= finite(speed);
    let moving = speed != 0.0;
    let re_p = c.rho_d * speed / c.mu_f;
    let t = 0.632 + 4.8 / re_p.sqrt();
    let cd0 = t * t;
    let x = 1.5 - elementary::log10(re_p);
    let beta = 3.7 - 0.65 * elementary::exp(-0.5 * x * x);
    let c_d = cd0 * elementary::pow_positive(eps, -beta);
    let cd = c.drag_factor * c_d;
    let drag = scale3(slip, cd * 0.5 * c.rho_f * speed * c.area);
    ok &= !moving || (re_p > 0.0 && re_p < 2.0e5 && finite(cd0) && finite(c_d) && finite3(drag));
    let mut out = LaneForce {
        drag: select3(moving, drag),
        re_p: if moving { re_p } else { 0.0 },
        ..LaneForce::default()
    };
    if !(lift_on || torque_on) {
        out.ok = ok;
        return out;
    }

    // Relative spin ω_r = ω − ½∇×u (rad/s, Eq. 2.2-16) and Re_ω = ρf d_p² |ω_r| / (4 μf)
    // (Eq. 2.2-17).
    ok &= finite3(omega) && finite3(curl_u);
    let omega_r = [0, 1, 2].map(|k| omega[k] - 0.5 * curl_u[k]);
    let spin = norm3(omega_r);
    let re_omega = c.rho_dd * spin / c.four_mu;
    ok &= finite(spin) && finite(re_omega);

    if lift_on {
        // Saffman, Eq. 2.2-13: F_SL,0 = 1.61 d_p² (μf ρf / |∇×u|)^½ (u−v) × ∇×u (N), times
        // Mei's factor (Eq. 2.2-14 as written, K-4) of Λ = d_p |∇×u| / (2 |u−v|) (Eq. 2.2-15).
        let vorticity = norm3(curl_u);
        ok &= finite(vorticity);
        let sheared = vorticity != 0.0 && moving;
        let scale = c.saffman * (c.mu_rho / vorticity).sqrt();
        let f0 = scale3(cross3(slip, curl_u), scale);
        let lambda = c.d_p * vorticity / (2.0 * speed);
        let inside = lambda > 0.005 && lambda < 0.4;
        let a = 0.3314 * lambda.sqrt();
        let factor = if re_omega <= 40.0 {
            (1.0 - a) * elementary::exp(-0.1 * re_omega) + a
        } else {
            0.0524 * (lambda * re_omega).sqrt()
        };
        ok &= !sheared || (finite3(f0) && finite(lambda) && (!inside || finite(factor)));
        let saffman = sheared && inside;
        out.lift_skipped = sheared && !inside;
        let mut lift = [0, 1, 2].map(|k| 0.0 + if saffman { f0[k] * factor } else { 0.0 });

        // Magnus, Eq. 2.2-18 with C_L = min(0.5, d_p |ω_r| / |u−v|) (Eq. 2.2-19):
        // F_ML = ½ ρf |u−v| C_L A ((u−v) × ω_r) / |ω_r| (N); zero for u = v or ω_r = 0.
        let spinning = moving && spin != 0.0;
        let c_l = (c.d_p * spin / speed).min(0.5);
        let f_ml = scale3(
            cross3(slip, omega_r),
            c.half_rho * speed * c_l * c.area / spin,
        );
        ok &= !spinning || finite3(f_ml);
        let f_ml = select3(spinning, f_ml);
        for k in 0..3 {
            lift[k] += f_ml[k];
        }
        out.lift = lift;
    }

    if torque_on {
        // Eq. 2.2-20, T = −π μf d_p³ ω_r, for Re_ω < 20; Eq. 2.2-21 (Dennis, K-5),
        // T = −2.01 μf d_p³ ω_r (1 + 0.201 Re_ω^½), for 20 ≤ Re_ω ≤ 1000 and beyond (N·m).
        let turning = spin > 0.0;
        let low = re_omega < 20.0;
        let s = if low {
            c.torque_low
        } else {
            c.torque_dennis * (1.0 + 0.201 * re_omega.sqrt())
        };
        let torque = scale3(omega_r, s);
        ok &= !turning || finite3(torque);
        out.torque = select3(turning, torque);
        out.torque_extrapolated = turning && !low && re_omega > 1000.0;
    }
    out.ok = ok;
    out
}

/// [`lane`] for the scalar [`fluid_force`]: `None` where the straight path does not hold.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn straight_path(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    eps: f64,
    u: Vec3,
    curl_u: Vec3,
    v: Vec3,
    omega: Vec3,
) -> Option<FluidForce> {
    let c = Uniform::new(model, fluid, d_p);
    let a = |w: Vec3| [w.x, w.y, w.z];
    let f = lane(
        &c,
        model.lift,
        model.torque,
        eps,
        a(u),
        a(curl_u),
        a(v),
        a(omega),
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
/// ([`crate::particles::isa`]; every version gives the same bits, as each lane performs the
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
#[allow(clippy::too_many_arguments)]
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
    let c = Uniform::new(model, fluid, d_p);
    let mut lanes = LaneOutputs::default();
    match isa.or_baseline() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `or_baseline` returned AVX2 only if the processor supports it.
        Isa::Avx2 => unsafe { block_avx2(&c, model, inputs, n, &mut lanes) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above, for AVX-512F.
        Isa::Avx512 => unsafe { block_avx512(&c, model, inputs, n, &mut lanes) },
        _ => block(&c, model, inputs, n, &mut lanes),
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
                inputs.eps[l],
                a(&inputs.u),
                a(&inputs.curl_u),
                a(&inputs.v),
                a(&inputs.omega),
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
    c: &Uniform,
    model: &FluidForceModel,
    inputs: &FluidForceInputs,
    n: usize,
    out: &mut LaneOutputs,
) {
    block(c, model, inputs, n, out)
}

/// [`block`] with AVX-512F enabled (eight lanes per vector instruction).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn block_avx512(
    c: &Uniform,
    model: &FluidForceModel,
    inputs: &FluidForceInputs,
    n: usize,
    out: &mut LaneOutputs,
) {
    block(c, model, inputs, n, out)
}

/// [`lane`] over the first `n` lanes of a block, with the model's switches as constants.
#[inline(always)]
fn block(
    c: &Uniform,
    model: &FluidForceModel,
    inputs: &FluidForceInputs,
    n: usize,
    out: &mut LaneOutputs,
) {
    match (model.lift, model.torque) {
        (true, true) => block_with::<true, true>(c, inputs, n, out),
        (true, false) => block_with::<true, false>(c, inputs, n, out),
        (false, true) => block_with::<false, true>(c, inputs, n, out),
        (false, false) => block_with::<false, false>(c, inputs, n, out),
    }
}

#[inline(always)]
fn block_with<const LIFT: bool, const TORQUE: bool>(
    c: &Uniform,
    x: &FluidForceInputs,
    n: usize,
    out: &mut LaneOutputs,
) {
    for l in 0..n.min(LANES) {
        let at = |w: &[[f64; LANES]; 3]| [w[0][l], w[1][l], w[2][l]];
        let f = lane(
            c,
            LIFT,
            TORQUE,
            x.eps[l],
            at(&x.u),
            at(&x.curl_u),
            at(&x.v),
            at(&x.omega),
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
#[allow(clippy::too_many_arguments)]
fn composed(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    eps: f64,
    u: Vec3,
    curl_u: Vec3,
    v: Vec3,
    omega: Vec3,
) -> Result<FluidForce> {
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
