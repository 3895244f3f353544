//! Di Felice's drag on a particle in a bed (Eq. 2.2-11, Eq. 2.2-12), with Dallavalle's
//! single-sphere coefficient (Eq. 2.2-10) and the magnetic drag factor Д (Eq. 5.2-4).
//!
//! `C_D = C_D0(Re_p) ε^(−β(Re_p))`, `F_D = Д C_D ½ ρf |u−v| (u−v) A`.
//!
//! **Which fluid velocity.** `u` is the *interstitial* fluid velocity (superficial velocity
//! divided by ε), both in `Re_p` (Eq. 2.2-8) and in the force: Di Felice's `C_D0` is "the drag
//! over a single particle subject to the same fluid interstitial velocity" (Ch. 2.2.3). With
//! this reading, `Д = W / F_D` at the measured voidage and `u = u0/ε` reproduces the Д column
//! of Table 5.1 within 0.002 (VALIDATION.md item 3); `tests/drag_correlations.rs` checks one
//! row. In the 3-D model, the cell's fluid velocity is already interstitial.
//!
//! ```
//! use magbed::{Vec3, fluid_forces::drag::drag_force, properties::Fluid};
//! // A resting bead in an upward interstitial flow: the drag points up, along u − v.
//! let f = drag_force(&Fluid::water(), 2.63e-3, 0.669, Vec3::new(0.0, 0.0553, 0.0), Vec3::zeros(), 1.0)
//!     .unwrap();
//! assert!(f.force.y > 0.0 && f.force.x == 0.0 && f.force.z == 0.0);
//! ```

use std::f64::consts::PI;

use super::single_sphere::{SingleSphere, dallavalle, dallavalle_covers};
use crate::elementary;
use crate::error::{finite, positive, voidage};
use crate::fluid_forces::Slip;
use crate::properties::Fluid;
use crate::real::{Check, FirstError, Real, arr, scale3, vec3};
use crate::{Result, Vec3};

/// Di Felice's voidage exponent, Eq. 2.2-12:
///
/// `β = 3.7 − 0.65 exp(−(1.5 − log10 Re_p)² / 2)`.
///
/// `re_p`: particle Reynolds number (Eq. 2.2-8, interstitial velocity), dimensionless, > 0.
/// The result lies in `[3.05, 3.7)`: its minimum 3.05 is at `log10 Re_p = 1.5`
/// (`Re_p ≈ 31.6`), and it tends to 3.7 as `Re_p → 0` or `∞`.
///
/// Range: Di Felice states "the full practical range of Re_p", with no numeric bound; only
/// `Re_p > 0` is required (log10). Errors: `NonFinite`, or `OutOfRange` for `re_p ≤ 0`.
pub fn beta(re_p: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 2.2-12 Di Felice beta";
    positive(MODEL, "Re_p", re_p)?;
    Ok(beta_eval(re_p))
}

/// The formula of [`beta`] (Eq. 2.2-12) without its check, over any [`Real`]:
/// `3.7 − 0.65 exp(−(1.5 − log10 Re_p)²/2)`, `re_p` > 0 (dimensionless).
#[inline(always)]
pub fn beta_eval<R: Real>(re_p: R) -> R {
    let x = R::of(1.5) - re_p.log10();
    R::of(3.7) - R::of(0.65) * (R::of(-0.5) * x * x).exp()
}

/// Di Felice's drag coefficient in a bed, Eq. 2.2-11 with Dallavalle's `C_D0` (Eq. 2.2-10):
///
/// `C_D = C_D0,Dallavalle(Re_p) ε^(−β(Re_p))`, `C_D0 = (0.632 + 4.8 Re_p^-0.5)²`.
///
/// `re_p`: particle Reynolds number with the interstitial velocity (dimensionless,
/// `0 < Re_p < 2·10⁵`, the range of `Table 2.1 Dallavalle`); `eps`: voidage ε (dimensionless,
/// `0 < ε ≤ 1`). Errors: `NonFinite` or `OutOfRange`.
pub fn drag_coefficient(re_p: f64, eps: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 2.2-11 Di Felice drag coefficient";
    voidage(MODEL, eps)?;
    let cd0 = SingleSphere::Dallavalle.cd0(re_p)?;
    beta(re_p)?;
    finite(MODEL, "C_D", coefficient_eval(re_p, cd0, eps))
}

/// Eq. 2.2-11's `C_D = C_D0 ε^(−β(Re_p))` from `C_D0` (Eq. 2.2-10 at `re_p`), without a
/// check, over any [`Real`] (ranges as [`drag_coefficient`]).
#[inline(always)]
fn coefficient_eval<R: Real>(re_p: R, cd0: R, eps: R) -> R {
    cd0 * eps.pow_positive(-beta_eval(re_p))
}

/// How steeply Di Felice's drag grows with the slip: the exponent
/// `n = d ln|F_D| / d ln|u−v|` of Eqs. 2.2-10..12, so that the linearised drag coefficient is
/// `∂|F_D|/∂|u−v| = n |F_D|/|u−v|` (the secant coefficient `K = |F_D|/|u−v|` times n).
///
/// With `F_D ∝ C_D0(Re_p) ε^(−β(Re_p)) |u−v|²` and `Re_p ∝ |u−v|`:
///
/// `n = 2 + d ln C_D0/d ln Re_p − ln ε · dβ/d ln Re_p`, where for Dallavalle's
/// `C_D0 = (0.632 + 4.8 Re_p^-0.5)²`: `d ln C_D0/d ln Re_p = −4.8 Re_p^-0.5 / (0.632 + 4.8 Re_p^-0.5)`,
/// and for Eq. 2.2-12 with `x = 1.5 − log10 Re_p`: `dβ/d ln Re_p = −0.65 x exp(−x²/2) / ln 10`.
///
/// n runs from 1 (Stokes, Re_p → 0, where the drag is linear) to 2 (Newton) at ε = 1; at
/// Re_p = 100 and ε = 0.4 it is 1.68. It is what an explicit update of the drag sees: the
/// exchange `−K_lin (u − v)` of a small change of slip, not `−K (u − v)`.
///
/// `re_p`: particle Reynolds number (Eq. 2.2-8, interstitial velocity), `0 < Re_p < 2·10⁵`;
/// `eps`: voidage ε, `0 < ε ≤ 1`. Errors: `NonFinite` or `OutOfRange`.
///
/// ```
/// use magbed::fluid_forces::drag::di_felice::drag_exponent;
/// // Re_p = 100, ε = 0.4: 2 − 0.48/1.112 + 0.916 · 0.65 · 0.5 e^(−1/8) / ln 10 = 1.682.
/// assert!((drag_exponent(100.0, 0.4).unwrap() - 1.682).abs() < 1e-3);
/// ```
pub fn drag_exponent(re_p: f64, eps: f64) -> Result<f64> {
    const MODEL: &str = "Eqs. 2.2-10..12 Di Felice drag exponent";
    voidage(MODEL, eps)?;
    SingleSphere::Dallavalle.cd0(re_p)?;
    let root = 4.8 / re_p.sqrt();
    let d_cd0 = -root / (0.632 + root);
    let x = 1.5 - elementary::log10(re_p);
    let d_beta = -0.65 * x * elementary::exp(-0.5 * x * x) / std::f64::consts::LN_10;
    finite(MODEL, "n", 2.0 + d_cd0 - elementary::ln(eps) * d_beta)
}

/// The drag on one particle and the numbers it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragForce {
    /// Drag force `F_D` on the particle, N (the fluid receives `−F_D`).
    pub force: Vec3,
    /// Particle Reynolds number `Re_p` (Eq. 2.2-8), dimensionless; 0 when `u = v`.
    pub re_p: f64,
    /// The effective drag coefficient `Д C_D0 ε^(−β)`, so that `|F_D| = cd ½ ρf |u−v|² A`
    /// (Eq. 2.2-7); `None` when `|u−v| = 0` (then the force is zero and `C_D` undefined).
    pub cd: Option<f64>,
}

/// Drag force on a particle in a bed: Di Felice (Eq. 2.2-11, Eq. 2.2-12) with Dallavalle's
/// `C_D0` (Eq. 2.2-10) and the magnetic drag factor Д (Eq. 5.2-4):
///
/// `F_D = Д · C_D0(Re_p) ε^(−β(Re_p)) · ½ ρf |u−v| (u−v) A`, `A = π d_p²/4`,
/// `Re_p = ρf d_p |u−v| / μf` (Eq. 2.2-8).
///
/// Symbols and SI units: `fluid` ρf (kg/m³), μf (Pa·s); `d_p` diameter (m, > 0); `eps` local
/// voidage ε (1, `0 < ε ≤ 1`); `u` the **interstitial** fluid velocity (m/s); `v` the particle
/// velocity (m/s); `drag_factor` Д (1, `0 < Д ≤ 1`; 1 = no correction, otherwise e.g.
/// [`super::DragCorrection::factor`]). Validity: `Re_p < 2·10⁵` (Dallavalle's range).
///
/// Returns the force with `Re_p` and the effective `C_D`; for `u = v` the force is zero,
/// `re_p` 0 and `cd` `None`. Errors: `NonFinite` for non-finite inputs, `OutOfRange` otherwise.
pub fn drag_force(
    fluid: &Fluid,
    d_p: f64,
    eps: f64,
    u: Vec3,
    v: Vec3,
    drag_factor: f64,
) -> Result<DragForce> {
    let bead = BedSlip {
        eps,
        slip: Slip::new(arr(u), arr(v)),
    };
    let s = &bead.slip;
    let d = drag_eval(fluid, d_p, eps, drag_factor, s.slip, s.speed);
    let mut c = FirstError::new();
    drag_check(&mut c, true, fluid, d_p, drag_factor, &bead, &d);
    c.result()?;
    Ok(if s.speed == 0.0 {
        DragForce {
            force: Vec3::zeros(),
            re_p: 0.0,
            cd: None,
        }
    } else {
        DragForce {
            force: vec3(d.force),
            re_p: d.re_p,
            cd: Some(d.cd),
        }
    })
}

/// The numbers of [`drag_force`] for one slip, as [`drag_eval`] computes them: meaningful
/// where [`drag_check`] holds and `|u−v| > 0`.
#[derive(Debug, Clone, Copy)]
pub struct DragTerms<R> {
    /// `Re_p = ρf d_p |u−v| / μf` (Eq. 2.2-8).
    pub re_p: R,
    /// Dallavalle's `C_D0(Re_p)` (Eq. 2.2-10).
    pub cd0: R,
    /// `C_D = C_D0 ε^(−β)` (Eqs. 2.2-11, 2.2-12).
    pub c_d: R,
    /// `Д C_D`.
    pub cd: R,
    /// `F_D = Д C_D ½ ρf |u−v| (u−v) A`, N.
    pub force: [R; 3],
}

/// The formula of [`drag_force`] (Eqs. 2.2-8, 2.2-10..12, 5.2-4) without its checks, over
/// any [`Real`]: `slip` = u − v (m/s) and `speed` = |u − v| (m/s, its
/// [`norm3`](crate::real::norm3)), the other arguments as [`drag_force`]'s. Every operation
/// is the one the formula writes, in its order, so a lane gives the scalar's bits.
#[inline(always)]
pub fn drag_eval<R: Real>(
    fluid: &Fluid,
    d_p: f64,
    eps: R,
    drag_factor: f64,
    slip: [R; 3],
    speed: R,
) -> DragTerms<R> {
    let re_p = R::of(fluid.rho_f * d_p) * speed / R::of(fluid.mu_f);
    let cd0 = dallavalle(re_p);
    let c_d = coefficient_eval(re_p, cd0, eps);
    let cd = R::of(drag_factor) * c_d;
    let area = PI * d_p * d_p / 4.0;
    let force = scale3(
        slip,
        cd * R::of(0.5) * R::of(fluid.rho_f) * speed * R::of(area),
    );
    DragTerms {
        re_p,
        cd0,
        c_d,
        cd,
        force,
    }
}

/// What [`drag_force`] takes of one bead, in lanes of a [`Real`]: the voidage around it and
/// its velocity relative to the interstitial fluid (Eqs. 2.2-8, 2.2-11).
#[derive(Debug, Clone, Copy)]
pub struct BedSlip<R> {
    /// Local voidage ε at the bead's centre, 1 (`0 < ε ≤ 1`).
    pub eps: R,
    /// The interstitial fluid velocity `u` (m/s), the bead's `v` (m/s), `u − v` and
    /// `|u − v|` (m/s).
    pub slip: Slip<R>,
}

/// The valid-range tests of [`drag_force`], in its order, with its errors' evidence (where
/// `gate` holds): ρf, μf, d_p finite and > 0, `0 < ε ≤ 1`, `0 < Д ≤ 1`, u, v and `|u−v|`
/// finite; then, for `|u−v| > 0`, `Re_p` finite (Eq. 2.2-8), within Dallavalle's
/// `0 < Re_p < 2·10⁵` (Table 2.1), `C_D0`, `C_D` and `F_D` finite. `bead` holds ε, u, v
/// and `|u−v|`; `d` is [`drag_eval`]'s; the other arguments are [`drag_force`]'s.
#[inline(always)]
pub fn drag_check<R: Real, C: Check<R>>(
    c: &mut C,
    gate: R::Mask,
    fluid: &Fluid,
    d_p: f64,
    drag_factor: f64,
    bead: &BedSlip<R>,
    d: &DragTerms<R>,
) {
    const MODEL: &str = "Eq. 2.2-11 Di Felice drag force";
    let BedSlip {
        eps,
        slip: Slip { u, v, speed, .. },
    } = *bead;
    super::fluid_check(c, gate, MODEL, fluid);
    c.positive(gate, MODEL, "d_p", R::of(d_p));
    c.voidage(gate, MODEL, eps);
    let k = R::of(drag_factor);
    let in_01 = k.gt(R::of(0.0)) & k.le(R::of(1.0));
    c.in_range(gate, MODEL, "drag_factor", k, "0 < drag_factor <= 1", in_01);
    c.finite_vec(gate, MODEL, "u", u);
    c.finite_vec(gate, MODEL, "v", v);
    c.finite(gate, MODEL, "|u-v|", speed);
    let moving = gate & speed.ne(R::of(0.0));
    c.finite(moving, "Eq. 2.2-8 particle Reynolds number", "Re_p", d.re_p);
    let dallavalle = SingleSphere::Dallavalle;
    let (id, range) = (dallavalle.id(), dallavalle.range());
    c.range(moving, id, "Re", d.re_p, range, dallavalle_covers(d.re_p));
    c.finite(moving, id, "C_D0", d.cd0);
    c.finite(
        moving,
        "Eq. 2.2-11 Di Felice drag coefficient",
        "C_D",
        d.c_d,
    );
    c.finite_vec(moving, MODEL, "F_D", d.force);
}
