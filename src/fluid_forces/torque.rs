//! Viscous torque on a spinning particle (Ch. 2.2.5): the low-Reynolds law (Eq. 2.2-20) and
//! the correlation of Dennis et al. (Eq. 2.2-21).
//!
//! **K-5.** Eq. 2.2-21 as printed, `T = −2.01 μf d_p³ ω_r (1 + 0.201 |ω_r|^½)`, adds a
//! dimensional `|ω_r|^½` (s^-½) to 1, so its value would depend on the unit of time. The
//! correlation is a function of the rotation Reynolds number; this code uses
//! `(1 + 0.201 Re_ω^½)` with `Re_ω` of Eq. 2.2-17. `tests/lift_torque.rs` shows that the
//! dimensionless torque `|T| / (μf d_p³ |ω_r|)` then depends on `Re_ω` alone, which the printed
//! form does not.
//!
//! ```
//! use magbed::{Vec3, properties::Fluid, fluid_forces::torque::ViscousTorque};
//! let w = Vec3::new(0.0, 0.0, 10.0);
//! let t = ViscousTorque::LowReynolds.torque(&Fluid::water(), 2.63e-3, w).unwrap();
//! assert!(t.z < 0.0); // opposes the relative spin
//! ```

use std::f64::consts::PI;

use crate::fluid_forces::drag::fluid_check;
use crate::fluid_forces::lift::{rotation_reynolds_check, rotation_reynolds_eval};
use crate::properties::Fluid;
use crate::real::{Check, FirstError, Real, arr, norm3, scale3, vec3};
use crate::{Result, Vec3};

/// A viscous torque law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViscousTorque {
    /// Eq. 2.2-20, low rotation Reynolds number: `T = −π μf d_p³ ω_r`. The thesis states
    /// "low Reynolds number" without a bound, so no range is enforced.
    LowReynolds,
    /// Eq. 2.2-21, Dennis et al., `20 ≤ Re_ω ≤ 1000`:
    /// `T = −2.01 μf d_p³ ω_r (1 + 0.201 Re_ω^½)` (K-5: the thesis prints `|ω_r|^½`).
    Dennis,
}

impl ViscousTorque {
    /// Both laws.
    pub const ALL: [ViscousTorque; 2] = [ViscousTorque::LowReynolds, ViscousTorque::Dennis];

    /// Stable name: `"low-re"` or `"dennis"`.
    pub fn name(self) -> &'static str {
        match self {
            ViscousTorque::LowReynolds => "low-re",
            ViscousTorque::Dennis => "dennis",
        }
    }

    /// The inverse of [`ViscousTorque::name`]; `None` for an unknown name.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == s)
    }

    /// Viscous torque on the particle (Eq. 2.2-20 or Eq. 2.2-21, see the variants):
    ///
    /// low-re: `T = −π μf d_p³ ω_r`; dennis: `T = −2.01 μf d_p³ ω_r (1 + 0.201 Re_ω^½)`,
    /// `Re_ω = ρf d_p² |ω_r| / (4 μf)` (Eq. 2.2-17).
    ///
    /// Symbols and SI units: `fluid` ρf (kg/m³; checked, used by Dennis's `Re_ω`) and μf
    /// (Pa·s); `d_p` diameter (m, > 0); `omega_r` relative spin `ω − ½∇×u` (rad/s,
    /// Eq. 2.2-16). Returns N·m, antiparallel to ω_r.
    ///
    /// Range: Dennis requires `20 ≤ Re_ω ≤ 1000` (`OutOfRange` outside, also for `ω_r = 0`);
    /// low-re has none stated. Errors: `NonFinite`, `OutOfRange`.
    pub fn torque(self, fluid: &Fluid, d_p: f64, omega_r: Vec3) -> Result<Vec3> {
        self.evaluate(fluid, d_p, omega_r, true)
    }

    /// [`ViscousTorque::torque`] without Dennis's range check: the correlation carried beyond
    /// `Re_ω = 1000`, where the source gives nothing. For a time loop that must not stop on
    /// a momentarily fast spin; callers count the particles it is used for.
    pub fn torque_extrapolated(self, fluid: &Fluid, d_p: f64, omega_r: Vec3) -> Result<Vec3> {
        self.evaluate(fluid, d_p, omega_r, false)
    }

    fn evaluate(self, fluid: &Fluid, d_p: f64, omega_r: Vec3, checked: bool) -> Result<Vec3> {
        let omega_r = arr(omega_r);
        let re_omega = rotation_reynolds_eval(fluid, d_p, norm3(omega_r));
        let t = scale3(omega_r, self.factor(fluid, d_p, re_omega));
        let terms = TorqueTerms {
            omega_r,
            re_omega,
            t,
        };
        let mut c = FirstError::new();
        self.check(&mut c, true, fluid, d_p, &terms, checked);
        c.result()?;
        Ok(vec3(t))
    }

    /// The law's `T / ω_r` (N·m·s) over any [`Real`], without its checks: low-re
    /// `−π μf d_p³` (Eq. 2.2-20); dennis `−2.01 μf d_p³ (1 + 0.201 Re_ω^½)` (Eq. 2.2-21, K-5)
    /// with `re_omega` = `Re_ω` of Eq. 2.2-17. The torque is `ω_r` times it.
    #[inline(always)]
    pub fn factor<R: Real>(self, fluid: &Fluid, d_p: f64, re_omega: R) -> R {
        let base = fluid.mu_f * d_p.powi(3);
        match self {
            ViscousTorque::LowReynolds => R::of(-PI * base),
            ViscousTorque::Dennis => {
                R::of(-2.01 * base) * (R::of(1.0) + R::of(0.201) * re_omega.sqrt())
            }
        }
    }

    /// Which law a relative spin of rotation Reynolds number `re_omega` takes:
    /// `(low, beyond)`, low-re for `Re_ω < 20`, otherwise Dennis, `beyond` its range
    /// where `Re_ω > 1000` (Eq. 2.2-21's `20 ≤ Re_ω ≤ 1000`).
    #[inline(always)]
    pub fn regime<R: Real>(re_omega: R) -> (R::Mask, R::Mask) {
        let low = re_omega.lt(R::of(20.0));
        (low, !low & re_omega.gt(R::of(1000.0)))
    }

    /// The tests of [`ViscousTorque::torque`] where `gate` holds, in its order: ρf, μf, d_p
    /// finite and > 0, ω_r finite; for Dennis, `Re_ω` as [`crate::fluid_forces::lift::rotation_reynolds`]
    /// checks it and, where `in_range` holds, within `20 ≤ Re_ω ≤ 1000`; then `T`
    /// (`ω_r` times [`ViscousTorque::factor`]) finite. `terms` holds ω_r, `Re_ω` and `T`.
    #[inline(always)]
    pub fn check<R: Real, C: Check<R>>(
        self,
        c: &mut C,
        gate: R::Mask,
        fluid: &Fluid,
        d_p: f64,
        terms: &TorqueTerms<R>,
        in_range: R::Mask,
    ) {
        let TorqueTerms {
            omega_r,
            re_omega,
            t,
        } = *terms;
        let model = match self {
            ViscousTorque::LowReynolds => "Eq. 2.2-20 viscous torque",
            ViscousTorque::Dennis => "Eq. 2.2-21 Dennis viscous torque",
        };
        fluid_check(c, gate, model, fluid);
        c.positive(gate, model, "d_p", R::of(d_p));
        c.finite_vec(gate, model, "omega_r", omega_r);
        if self == ViscousTorque::Dennis {
            rotation_reynolds_check(c, gate, fluid, d_p, omega_r, re_omega);
            let holds = re_omega.ge(R::of(20.0)) & re_omega.le(R::of(1000.0));
            let allowed = "20 <= Re_omega <= 1000";
            c.in_range(gate & in_range, model, "Re_omega", re_omega, allowed, holds);
        }
        c.finite_vec(gate, model, "T", t);
    }
}

/// The numbers of [`ViscousTorque::torque`] for one bead, in lanes of a [`Real`]: the
/// relative spin, its Reynolds number and the torque computed from them (Eqs. 2.2-16,
/// 2.2-17, 2.2-20, 2.2-21), what [`ViscousTorque::check`] tests.
#[derive(Debug, Clone, Copy)]
pub struct TorqueTerms<R> {
    /// Relative spin `ω_r = ω − ½∇×u` (Eq. 2.2-16), rad/s.
    pub omega_r: [R; 3],
    /// Rotation Reynolds number `Re_ω = ρf d_p² |ω_r| / (4 μf)` (Eq. 2.2-17), 1.
    pub re_omega: R,
    /// Viscous torque `T`, `ω_r` times [`ViscousTorque::factor`], N·m.
    pub t: [R; 3],
}
