"""The fluid's forces and torque on beads, vectorised over beads (arrays of shape (N, 3)).

Equation numbers are those of the thesis catalogue (spec/EQUATIONS.md).
"""

import numpy as np


def _norm(w):
    return np.sqrt(np.sum(w * w, axis=-1))


def dallavalle_cd0(re):
    """Eq. 2.2-10: C_D0 = (0.632 + 4.8 Re^-1/2)^2."""
    return (0.632 + 4.8 / np.sqrt(re)) ** 2


def di_felice_beta(re):
    """Eq. 2.2-12: beta = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)."""
    return 3.7 - 0.65 * np.exp(-0.5 * (1.5 - np.log10(re)) ** 2)


def drag(eps, u, v, rho_f, mu_f, d_p, factor=1.0, voidage_factor=True):
    """Di Felice drag (Eqs. 2.2-8, 2.2-10..12, 5.2-4):
    F = factor C_D0 eps^-beta (1/2) rho_f |u - v| (u - v) A, A = pi d_p^2 / 4,
    u the interstitial fluid velocity.  Zero where u = v.  voidage_factor=False leaves
    out eps^-beta (the deliberately wrong variant)."""
    slip = u - v
    speed = _norm(slip)
    moving = speed != 0.0
    re = np.where(moving, rho_f * d_p * speed / mu_f, 1.0)
    cd = dallavalle_cd0(re)
    if voidage_factor:
        cd = cd * eps ** (-di_felice_beta(re))
    area = 0.25 * np.pi * d_p * d_p
    mag = factor * cd * 0.5 * rho_f * speed * area
    return np.where(moving[:, None], mag[:, None] * slip, 0.0)


def relative_spin(omega, curl_u):
    """Eq. 2.2-16: omega_r = omega - (1/2) curl u."""
    return omega - 0.5 * curl_u


def rotation_reynolds(spin, rho_f, mu_f, d_p):
    """Eq. 2.2-17: Re_omega = rho_f d_p^2 |omega_r| / (4 mu_f)."""
    return rho_f * d_p * d_p * spin / (4.0 * mu_f)


def saffman(u, v, curl_u, rho_f, mu_f, d_p):
    """Eq. 2.2-13: F_SL,0 = 1.61 d_p^2 (mu_f rho_f / |curl u|)^1/2 (u - v) x curl u;
    zero where curl u = 0."""
    vort = _norm(curl_u)
    safe = np.where(vort != 0.0, vort, 1.0)
    coef = 1.61 * d_p * d_p * np.sqrt(mu_f * rho_f / safe)
    f = coef[:, None] * np.cross(u - v, curl_u)
    return np.where((vort != 0.0)[:, None], f, 0.0)


def mei_factor(lam, re_omega):
    """Eq. 2.2-14 with Re_omega as the thesis writes it (K-4):
    (1 - 0.3314 L^1/2) exp(-0.1 Re_w) + 0.3314 L^1/2 for Re_w <= 40,
    0.0524 (L Re_w)^1/2 above."""
    s = np.sqrt(lam)
    low = (1.0 - 0.3314 * s) * np.exp(-0.1 * re_omega) + 0.3314 * s
    high = 0.0524 * np.sqrt(lam * re_omega)
    return np.where(re_omega <= 40.0, low, high)


def shear_parameter(curl_u, u, v, d_p):
    """Eq. 2.2-15: Lambda = d_p |curl u| / (2 |u - v|) (inf where u = v)."""
    speed = _norm(u - v)
    vort = _norm(curl_u)
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = d_p * vort / (2.0 * speed)
    return np.where(speed != 0.0, lam, np.inf)


def saffman_mei(u, v, curl_u, omega, rho_f, mu_f, d_p):
    """Saffman lift with Mei's correction (Eqs. 2.2-13..17), only where
    0.005 < Lambda < 0.4 (and the bead is sheared and moving); 0 elsewhere."""
    lam = shear_parameter(curl_u, u, v, d_p)
    spin = _norm(relative_spin(omega, curl_u))
    re_w = rotation_reynolds(spin, rho_f, mu_f, d_p)
    inside = (lam > 0.005) & (lam < 0.4)
    lam_safe = np.where(inside, lam, 0.1)
    f = saffman(u, v, curl_u, rho_f, mu_f, d_p) * mei_factor(lam_safe, re_w)[:, None]
    return np.where(inside[:, None], f, 0.0)


def magnus(u, v, omega_r, rho_f, d_p):
    """Eqs. 2.2-18, 2.2-19: F = (1/2) rho_f |u - v| C_L A ((u - v) x w_r) / |w_r|,
    C_L = min(0.5, d_p |w_r| / |u - v|); zero where u = v or w_r = 0."""
    slip = u - v
    speed = _norm(slip)
    spin = _norm(omega_r)
    on = (speed != 0.0) & (spin != 0.0)
    speed_s = np.where(on, speed, 1.0)
    spin_s = np.where(on, spin, 1.0)
    c_l = np.minimum(0.5, d_p * spin_s / speed_s)
    area = 0.25 * np.pi * d_p * d_p
    mag = 0.5 * rho_f * speed_s * c_l * area / spin_s
    f = mag[:, None] * np.cross(slip, omega_r)
    return np.where(on[:, None], f, 0.0)


def viscous_torque(omega_r, rho_f, mu_f, d_p):
    """Eq. 2.2-20 T = -pi mu_f d_p^3 w_r for Re_w < 20; Dennis (Eq. 2.2-21 with
    Re_w^1/2, K-5) T = -2.01 mu_f d_p^3 w_r (1 + 0.201 Re_w^1/2) for Re_w >= 20,
    also beyond Re_w = 1000."""
    spin = _norm(omega_r)
    re_w = rotation_reynolds(spin, rho_f, mu_f, d_p)
    base = mu_f * d_p ** 3
    coef = np.where(re_w < 20.0, -np.pi * base, -2.01 * base * (1.0 + 0.201 * np.sqrt(re_w)))
    return coef[:, None] * omega_r


def fluid_forces(p, eps, u, curl_u, v, omega, voidage_factor=True):
    """The stage's three outputs (drag, lift, torque) for parameters p (parameters.json)."""
    rho_f, mu_f = p["fluid_density"], p["fluid_viscosity"]
    d_p = 2.0 * p["radius"]
    f_d = drag(eps, u, v, rho_f, mu_f, d_p, p["drag_factor"], voidage_factor)
    omega_r = relative_spin(omega, curl_u)
    if p["lift"]:
        f_l = saffman_mei(u, v, curl_u, omega, rho_f, mu_f, d_p) + magnus(u, v, omega_r, rho_f, d_p)
    else:
        f_l = np.zeros_like(u)
    if p["torque"]:
        t = viscous_torque(omega_r, rho_f, mu_f, d_p)
    else:
        t = np.zeros_like(u)
    return f_d, f_l, t
