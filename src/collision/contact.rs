//! The particle-particle contact (Eqs. 2.2-22 .. 2.2-33) and the force kernel it shares with
//! the wall contact.

use super::{Body, ContactForce, ContactLaw, ContactState, unit};
use crate::Vec3;
use crate::error::{ModelError, Result, finite, finite_vec, positive};
use crate::real::{Real, add3, arr, cross3, dot3, scale3, select3, sub3, vec3};

const PAIR: &str = "Eq. 2.2-25 pair contact";

/// The geometry and kinematics of one contact, as the kernel needs them.
pub(crate) struct Kinematics {
    /// Unit normal from i towards j (Eq. 2.2-28).
    pub n: Vec3,
    /// Overlap δ_n > 0 (Eq. 2.2-26).
    pub delta_n: f64,
    /// Relative velocity V = v_i − v_j (Eq. 2.2-27).
    pub v_rel: Vec3,
    /// Spin term of the slip velocity, r_i ω_i + r_j ω_j (Eq. 2.2-30).
    pub spin: Vec3,
}

/// Normal force, tangential force and sliding flag of one contact; advances the history.
/// The law itself is [`soft_sphere_force`], shared with the particle engine's hot loop.
pub(crate) fn resolve(
    law: &ContactLaw,
    kin: &Kinematics,
    state: &mut ContactState,
    dt: f64,
) -> (Vec3, Vec3, bool) {
    soft_sphere_force(
        law,
        kin.n,
        kin.delta_n,
        kin.v_rel,
        kin.spin,
        &mut state.delta_t,
        dt,
    )
}

/// The force of one contact from its geometry and kinematics (Eqs. 2.2-25, 2.2-29 ..
/// 2.2-33 with K-7), advancing the history `delta_t` by one step — the kernel of
/// [`crate::collision::try_pair_contact`] and [`crate::collision::try_wall_contact`]:
///
/// ```text
/// F_cn = (−k_n δ_n − η_n V·n̂) n̂                                   (2.2-25)
/// V_ct = V − (V·n̂) n̂ + s × n̂,   s = r_i ω_i + r_j ω_j              (2.2-30)
/// δ_t ← |δ_t| · unit(δ_t − (δ_t·n̂) n̂) + V_ct Δt                   (2.2-33, rotated, then incremented)
/// F_ct = −k_t δ_t − η_t V_ct                 if |F_ct| ≤ γ |F_cn|    (2.2-29)
///      = −γ |F_cn| t̂,  t̂ = V_ct/|V_ct|,  δ_t = γ|F_cn|/k_t t̂  else  (2.2-31, 2.2-32, K-7)
/// ```
///
/// Symbols and units: `law` (k_n, k_t N/m; η_n, η_t kg/s; γ 1 — build it with
/// [`ContactLaw::from_restitution`] and the effective mass, K-6); `n` the unit normal n̂ from i
/// towards j (Eq. 2.2-28); `delta_n` the overlap δ_n > 0 (m, Eq. 2.2-26); `v_rel` V = v_i − v_j
/// (m/s, Eq. 2.2-27); `spin` s = r_i ω_i + r_j ω_j (m/s; `r_p ω_p` for a wall); `delta_t` the
/// contact's history (m); `dt` the step (s). Returns `(F_cn, F_ct, sliding)` on i, N; the
/// total is `F_c = F_cn + F_ct` (Eq. 2.2-22) and the torques are `r n̂ × F_ct` (Eq. 2.2-23).
///
/// Valid range: as [`crate::collision::try_pair_contact`] (finite inputs, `|n̂| = 1`,
/// `δ_n > 0`, `dt > 0`, a validated law); this function does not check it — its callers do,
/// once per step — and never panics.
///
/// Up to the sliding test the law is [`stick_eval`], which the particle engine's contact
/// blocks evaluate lane by lane; the sliding branch (Eqs. 2.2-31, 2.2-32) is this function's.
///
/// ```
/// use magbed::Vec3;
/// use magbed::collision::ContactLaw;
/// use magbed::collision::soft_sphere_force;
/// let law = ContactLaw { k_n: 80.0, k_t: 8.0, eta_n: 0.0, eta_t: 0.0, gamma: 0.3 };
/// let mut delta_t = Vec3::zeros();
/// let (f_cn, f_ct, sliding) =
///     soft_sphere_force(&law, Vec3::x(), 1e-4, Vec3::zeros(), Vec3::zeros(), &mut delta_t, 1e-5);
/// assert!((f_cn.x + 80.0 * 1e-4).abs() < 1e-15 && f_ct == Vec3::zeros() && !sliding);
/// ```
#[inline(always)]
pub fn soft_sphere_force(
    law: &ContactLaw,
    n: Vec3,
    delta_n: f64,
    v_rel: Vec3,
    spin: Vec3,
    delta_t: &mut Vec3,
    dt: f64,
) -> (Vec3, Vec3, bool) {
    let k = stick_eval(
        law,
        arr(n),
        delta_n,
        arr(v_rel),
        arr(spin),
        arr(*delta_t),
        dt,
    );
    let Stick {
        v_ct,
        dt_new,
        trial,
        limit,
        trial2,
        slides,
        ..
    } = k;
    let (f_cn, v_ct, trial) = (vec3(k.f_cn(arr(n))), vec3(v_ct), vec3(trial));
    if slides {
        // Sliding: t̂ along V_ct, or along −trial when V_ct = 0 (trial2 > 0 here).
        let c2 = v_ct.norm_squared();
        let t_hat = if c2 > f64::MIN_POSITIVE {
            v_ct * (1.0 / c2.sqrt())
        } else {
            trial * (-1.0 / trial2.sqrt())
        };
        *delta_t = if law.k_t > 0.0 {
            (limit / law.k_t) * t_hat
        } else {
            Vec3::zeros()
        };
        (f_cn, -limit * t_hat, true)
    } else {
        *delta_t = vec3(dt_new);
        (f_cn, trial, false)
    }
}

/// The sticking law of one contact as [`stick_eval`] computes it (units as
/// [`soft_sphere_force`]'s).
#[derive(Debug, Clone, Copy)]
pub struct Stick<R: Real> {
    /// `F_n = −k_n δ_n − η_n V·n̂`, N (Eq. 2.2-25); `F_cn = F_n n̂` is [`Stick::f_cn`].
    pub f_n: R,
    /// The tangential slip `V_ct`, m/s (Eq. 2.2-30).
    pub v_ct: [R; 3],
    /// The history rotated into the tangent plane and advanced, `δ_t`, m (Eq. 2.2-33).
    pub dt_new: [R; 3],
    /// The trial tangential force `−k_t δ_t − η_t V_ct`, N (Eq. 2.2-29).
    pub trial: [R; 3],
    /// The Coulomb limit `γ |F_n|`, N.
    pub limit: R,
    /// `|trial|²`, N².
    pub trial2: R,
    /// Whether the contact slides, `|trial|² > (γ |F_n|)²` (Eq. 2.2-29's bound).
    pub slides: R::Mask,
}

impl<R: Real> Stick<R> {
    /// The normal force `F_cn = F_n n̂` (N, Eq. 2.2-25) for the contact's unit normal `n`.
    /// (Formed where it is used, not in [`stick_eval`]: in the contact blocks three numbers
    /// fewer are kept through the tangential law.)
    #[inline(always)]
    pub fn f_cn(&self, n: [R; 3]) -> [R; 3] {
        scale3(n, self.f_n)
    }
}

/// The formula of [`soft_sphere_force`] up to the sliding test (Eqs. 2.2-25, 2.2-29, 2.2-30,
/// 2.2-33), over any [`Real`], without a branch: the arguments as [`soft_sphere_force`]'s, as
/// components, `old` the stored history δ_t (m). Where `slides` holds, [`soft_sphere_force`]
/// replaces the trial force by the sliding one (Eqs. 2.2-31, 2.2-32, K-7); elsewhere
/// `(F_cn, trial)` is the force and `dt_new` the new history. The particle engine's contact
/// blocks evaluate it lane by lane; the valid range is [`soft_sphere_force`]'s, checked by
/// its callers.
#[inline(always)]
pub fn stick_eval<R: Real>(
    law: &ContactLaw,
    n: [R; 3],
    delta_n: R,
    v_rel: [R; 3],
    spin: [R; 3],
    old: [R; 3],
    dt: f64,
) -> Stick<R> {
    let v_n = dot3(v_rel, n);
    // |F_cn| = |−k_n δ_n − η_n V·n̂| since |n̂| = 1.
    let f_n = R::of(-law.k_n) * delta_n - R::of(law.eta_n) * v_n;
    let slip = add3(sub3(v_rel, scale3(n, v_n)), cross3(spin, n));
    // Tangent in exact arithmetic; projecting once more removes the round-off normal part.
    let v_ct = sub3(slip, scale3(n, dot3(slip, n)));
    // Rotate the stored history into the current tangent plane, keeping its length (none
    // for an empty history or one along n̂).
    let old2 = dot3(old, old);
    let projected = sub3(old, scale3(n, dot3(old, n)));
    let p2 = dot3(projected, projected);
    let turn = old2.gt(R::of(0.0)) & p2.gt(R::of(f64::MIN_POSITIVE));
    let scale = (old2 / R::select(turn, p2, R::of(1.0))).sqrt();
    let zero = [R::of(0.0); 3];
    let rotated = select3(turn, scale3(projected, scale), zero);
    let dt_new = add3(rotated, scale3(v_ct, R::of(dt)));
    let trial = sub3(
        scale3(dt_new, R::of(-law.k_t)),
        scale3(v_ct, R::of(law.eta_t)),
    );
    let limit = R::of(law.gamma) * f_n.abs();
    let trial2 = dot3(trial, trial);
    Stick {
        f_n,
        v_ct,
        dt_new,
        trial,
        limit,
        trial2,
        slides: trial2.gt(limit * limit),
    }
}

pub(crate) fn check_inputs(
    model: &'static str,
    law: &ContactLaw,
    bodies: &[&Body],
    state: &ContactState,
    dt: f64,
) -> Result<()> {
    law.validate()?;
    for b in bodies {
        finite_vec(model, "x", b.x)?;
        finite_vec(model, "v", b.v)?;
        finite_vec(model, "omega", b.omega)?;
        positive(model, "r", b.r)?;
    }
    finite_vec(model, "delta_t", state.delta_t)?;
    positive(model, "dt", dt)?;
    Ok(())
}

/// The soft-sphere contact force between spheres i and j and the torques it exerts
/// (Eqs. 2.2-22 .. 2.2-33), advancing the contact's tangential history by one step `dt`.
/// Returns `Ok(None)` — and resets `state` to zero — when the spheres do not overlap
/// (`δ_n ≤ 0`): the history is dropped on separation.
///
/// ```text
/// n̂    = (x_j − x_i)/|x_j − x_i|                               (2.2-28)
/// δ_n  = r_i + r_j − |x_j − x_i|                               (2.2-26, 2 r_p → r_i + r_j)
/// V    = v_i − v_j                                             (2.2-27)
/// F_cn = (−k_n δ_n − η_n V·n̂) n̂                               (2.2-25)
/// V_ct = V − (V·n̂) n̂ + (r_i ω_i + r_j ω_j) × n̂               (2.2-30, r_p(ω_i+ω_j) generalised)
/// F_ct = −k_t δ_t − η_t V_ct         if |F_ct| ≤ γ |F_cn|       (2.2-29)
///      = −γ |F_cn| t̂,  t̂ = V_ct/|V_ct|   otherwise (sliding)   (2.2-31, 2.2-32)
/// F_c  = F_cn + F_ct                                           (2.2-22)
/// T_i  = r_i n̂ × F_ct,   T_j = r_j n̂ × F_ct                   (2.2-23)
/// ```
///
/// Order of operations of the tangential history δ_t (Eq. 2.2-33), within one call:
/// 1. the stored δ_t is projected onto the current tangent plane (normal to n̂) and rescaled to
///    its old length — a rotation of the contact frame, as the pair turns;
/// 2. it is incremented **before** the force, `δ_t ← δ_t + V_ct Δt`, so the force at step n uses
///    `δ_t = Σ_{k≤n} V_ct,k Δt` (from first contact; `V_ct Δt` on a contact's first step). The
///    spring thus integrates the slip exactly as the particle update `x ← x + v Δt` integrates
///    the velocity (semi-implicit Euler, V_ct being computed from the velocities that produced
///    the current positions). Incrementing after the force would make the tangential spring an
///    explicit-Euler oscillator, whose amplitude grows by √(1 + (ω_t Δt)²) per step without
///    damping;
/// 3. the trial force `−k_t δ_t − η_t V_ct` (Eq. 2.2-29);
/// 4. sliding (`|trial| > γ|F_cn|`): `F_ct = −γ|F_cn| t̂` and the spring is reset to
///    `δ_t = (γ |F_cn| / k_t) t̂` (K-7: the thesis prints `γ|F_ct|/k_t`, which would not make
///    `−k_t δ_t` equal the sliding force); if `V_ct = 0`, t̂ is taken along the trial force,
///    `t̂ = −trial/|trial|`. Sticking: `F_ct` = trial and δ_t is kept.
///
/// Symbols and units: `law` k_n, k_t (N/m), η_n, η_t (kg/s), γ (1); bodies' `x` (m), `v`
/// (m/s), `omega` (rad/s), `r` (m); `state.delta_t` (m); `dt` the particle time step (s).
/// Valid input: everything finite, `r > 0`, `dt > 0`, law as [`ContactLaw::validate`];
/// coincident centres (n̂ undefined) give [`ModelError::Undefined`]. On any error `state` is left
/// unchanged.
pub fn try_pair_contact(
    law: &ContactLaw,
    i: &Body,
    j: &Body,
    state: &mut ContactState,
    dt: f64,
) -> Result<Option<ContactForce>> {
    check_inputs(PAIR, law, &[i, j], state, dt)?;
    let d = j.x - i.x;
    let dist = finite(PAIR, "|x_j - x_i|", d.norm())?;
    let delta_n = i.r + j.r - dist;
    if delta_n <= 0.0 {
        *state = ContactState::default();
        return Ok(None);
    }
    let n = unit(d).ok_or_else(|| ModelError::Undefined {
        model: PAIR,
        reason: "coincident centres: the contact normal (Eq. 2.2-28) is undefined".to_string(),
    })?;
    let kin = Kinematics {
        n,
        delta_n,
        v_rel: i.v - j.v,
        spin: i.r * i.omega + j.r * j.omega,
    };
    let (f_cn, f_ct, sliding) = resolve(law, &kin, state, dt);
    Ok(Some(ContactForce {
        force_on_i: f_cn + f_ct,
        torque_on_i: i.r * n.cross(&f_ct),
        torque_on_j: j.r * n.cross(&f_ct),
        overlap: delta_n,
        sliding,
        f_cn,
        f_ct,
    }))
}

/// [`try_pair_contact`] with the signature the particle loop uses: `None` when not touching
/// (and `state` reset to zero). Invalid input (see [`try_pair_contact`]) also gives `None`
/// with `state` reset — call [`try_pair_contact`] to learn why.
///
/// ```
/// use magbed::Vec3;
/// use magbed::collision::{Body, ContactLaw, ContactState, pair_contact};
/// let law = ContactLaw { k_n: 80.0, k_t: 8.0, eta_n: 0.0, eta_t: 0.0, gamma: 0.3 };
/// let at = |x: f64| Body { x: Vec3::new(x, 0.0, 0.0), v: Vec3::zeros(), omega: Vec3::zeros(), r: 1.0e-3 };
/// let mut state = ContactState::default();
/// let f = pair_contact(&law, &at(0.0), &at(1.9e-3), &mut state, 1e-5).unwrap();
/// // overlap 0.1 mm pushes i (on the left) to −x with k_n δ_n = 8 mN
/// assert!((f.force_on_i.x + 80.0 * 1.0e-4).abs() < 1e-15);
/// assert!(pair_contact(&law, &at(0.0), &at(2.1e-3), &mut state, 1e-5).is_none());
/// ```
pub fn pair_contact(
    law: &ContactLaw,
    i: &Body,
    j: &Body,
    state: &mut ContactState,
    dt: f64,
) -> Option<ContactForce> {
    match try_pair_contact(law, i, j, state, dt) {
        Ok(f) => f,
        Err(_) => {
            *state = ContactState::default();
            None
        }
    }
}
