//! Pressure correction (Ch. 4.2.6): Table 4.4, the discretised continuity Eq. 4.2-19 (K-2)
//! and the velocity correction Eq. 4.2-14 (with 4.2-15, 4.2-16).
//!
//! ```text
//! λ_e = A_e / a_e,   A_e = φ_e ΔyΔz   (φ = ε at the face, thesis form; 1, consistent, K-3)
//! a_W = ε_w λ_w ΔyΔz   a_E = ε_e λ_e ΔyΔz   a_S = ε_s λ_s ΔxΔz
//! a_N = ε_n λ_n ΔxΔz   a_B = ε_b λ_b ΔxΔy   a_F = ε_f λ_f ΔxΔy     a_P = Σ a_nb
//! b   = −(ε_P − ε_P|_{t−Δt}) ΔV/Δt − (ε_e u_x,e − ε_w u_x,w)ΔyΔz
//!       − (ε_n u_y,n − ε_s u_y,s)ΔxΔz − (ε_f u_z,f − ε_b u_z,b)ΔxΔy
//! ```
//! Here lower-case subscripts are the faces of the *pressure* cell (the `u_d` nodes
//! themselves), ε at a face as [`eps_at_face`]. K-2: the thesis's Eq. 4.2-19 and Table 4.4
//! print the transient term without ΔV; it is kept (a volume rate, m³/s, like the fluxes).
//! Boundary rules: λ = 0 on wall and inlet faces (so the inlet row's a_S and every wall
//! ghost coefficient are 0), and the outlet row `j = LJ` has no equation (`P' = 0`).

use super::Equation;
use super::grid::{Field, Grid, for_each_in_box, with};
use super::interpolate::{Side, eps_at_face};
use super::momentum::Coefficients;
use super::momentum::Formulation;

/// λ_d on every `u_d` node: `A/a_P` of the assembled (folded) momentum system on unknown
/// nodes (Eq. 4.2-13), 0 on boundary faces (walls, inlet, outlet), m³·s/kg.
/// `A = φ A_d` with `φ = ε at the face` (thesis) or 1 (consistent), K-3.
pub fn lambda(
    grid: &Grid,
    d: usize,
    momentum: &Coefficients,
    eps: &Field,
    formulation: Formulation,
) -> Field {
    let mut lam = Field::new(grid.face_dims(d), 0.0);
    for_each_in_box(momentum.lo, momentum.hi, |n| {
        let phi = match formulation {
            Formulation::Thesis => eps_at_face(grid, eps, d, n),
            Formulation::Consistent => 1.0,
        };
        lam.set(n, phi * grid.face_area(d) / momentum.a_p.at(n));
    });
    lam
}

/// The discretised continuity of cell `c`, Eq. 4.2-19 with K-2:
/// `(ε_P − ε_P|_{t−Δt}) ΔV/Δt + Σ_d (ε u_d A_d)|_plus − (ε u_d A_d)|_minus`, m³/s.
/// Zero for a mass-conserving field; Table 4.4's b is its negative.
pub fn continuity(
    grid: &Grid,
    eps: &Field,
    eps_old: &Field,
    u: [&Field; 3],
    dt: f64,
    c: [usize; 3],
) -> f64 {
    let mut s = (eps.at(c) - eps_old.at(c)) * grid.volume() / dt;
    for d in 0..3 {
        let minus = with(c, d, c[d] - 1);
        let plus = c;
        s += (eps_at_face(grid, eps, d, plus) * u[d].at(plus)
            - eps_at_face(grid, eps, d, minus) * u[d].at(minus))
            * grid.face_area(d);
    }
    s
}

/// Assembles the pressure-correction equation (Eq. 4.2-20, Table 4.4) on the cells
/// `1..=LI × 1..=LJ−1 × 1..=LK`, from the λ fields of [`lambda`] and the starred velocities.
/// Units: a in m⁴·s/kg, b in m³/s (the mass residual, K-2 applied).
pub fn assemble_pressure_correction(
    grid: &Grid,
    eps: &Field,
    eps_old: &Field,
    u: [&Field; 3],
    lam: [&Field; 3],
    dt: f64,
) -> Coefficients {
    let (lo, hi) = grid.pressure_box();
    let mut pc = Coefficients::zeros(Equation::PressureCorrection, grid.cell_dims(), lo, hi);
    for_each_in_box(lo, hi, |c| {
        let l = pc.a_p.idx(c);
        let mut sum = 0.0;
        for d in 0..3 {
            let minus = with(c, d, c[d] - 1);
            let plus = c;
            let area = grid.face_area(d);
            let a_m = eps_at_face(grid, eps, d, minus) * lam[d].at(minus) * area;
            let a_pl = eps_at_face(grid, eps, d, plus) * lam[d].at(plus) * area;
            pc.nb_mut(d, Side::Minus).data[l] = a_m;
            pc.nb_mut(d, Side::Plus).data[l] = a_pl;
            sum += a_m + a_pl;
        }
        pc.a_p.data[l] = sum;
        pc.b.data[l] = -continuity(grid, eps, eps_old, u, dt, c);
    });
    pc
}

/// The absolute mass residual `Σ |b|` of a pressure-correction system, m³/s.
pub fn mass_residual(pc: &Coefficients) -> f64 {
    let mut r = 0.0;
    for_each_in_box(pc.lo, pc.hi, |c| r += pc.b.at(c).abs());
    r
}

/// Velocity correction Eq. 4.2-14 (x), 4.2-15 (y), 4.2-16 (z) on every unknown `u_d` node:
/// `u_d ← u_d* + λ_d (P'_minus − P'_plus)`, the P' of the cells either side of the face.
pub fn correct_velocity(grid: &Grid, d: usize, u_d: &mut Field, lam: &Field, p_corr: &Field) {
    let (lo, hi) = grid.velocity_box(d);
    for_each_in_box(lo, hi, |n| {
        let f = n[d];
        let dp = p_corr.at(with(n, d, f)) - p_corr.at(with(n, d, f + 1));
        let v = u_d.at(n) + lam.at(n) * dp;
        u_d.set(n, v);
    });
}
