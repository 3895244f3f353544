//! Assembly of the momentum equations, Tables 4.1–4.3 (Eqs. 4.2-4..6), coefficient by
//! coefficient, for the discrete form
//! `a_P u_P = a_W u_W + a_E u_E + a_S u_S + a_N u_N + a_B u_B + a_F u_F + b`.
//!
//! One routine serves the three tables: for component `d`, along every axis `a` the CV has
//! a minus face (w, s, b) and a plus face (e, n, f) of area `A_a` (ΔyΔz, ΔxΔz, ΔxΔy) with
//! ε and the advecting velocity interpolated as [`super::interpolate`] documents. With
//! `F_a = ε_face u_a,face` (lagged: [`MomentumInputs::u_adv`], the previous time step's
//! field on the first SIMPLE pass as the thesis does), and `[[p, q]] = max(p, q)`:
//! ```text
//! a_minus(a) = ρf [[0,  F_a,minus]] A_a + c_a μf ε_minus A_a/Δ_a
//! a_plus(a)  = ρf [[0, −F_a,plus ]] A_a + c_a μf ε_plus  A_a/Δ_a      c_a = 2 if a = d else 1
//! a_P = Σ a_nb + ρf ε_P ΔV/Δt + ρf Σ_a (F_a,plus − F_a,minus) A_a
//! b   = ρf (ε_P u_P)|_{t−Δt} ΔV/Δt + φ_P (P_minus − P_plus) A_d
//!       + μf Σ_{a≠d} [ε_plus (u_a,plus↑ − u_a,plus↓) − ε_minus (u_a,minus↑ − u_a,minus↓)] A_a/Δ_d
//!       + φ_P ρf g_d ΔV + F_d
//! ```
//! `↑/↓` are the corner nodes in cell `f+1`/`f` along `d` (e.g. `u_y,ne`/`u_y,nw` in
//! Table 4.1, `u_x,ne`/`u_x,se` in Table 4.2, `u_x,fe`/`u_x,be` in Table 4.3), `φ_P = ε_P` in
//! the thesis form and 1 in the consistent form (K-3). With d = x this is Table 4.1 term by
//! term (factor 2 on W/E), d = y Table 4.2 (factor 2 on S/N, pressure `ε_P (P_s − P_n) ΔxΔz`),
//! d = z Table 4.3 (factor 2 on B/F). The viscous terms are the finite-volume form of
//! `∇·(ε μf (∇u + ∇uᵀ))` (Eq. 2.1-7): the `c_a = 2` normal term is the diagonal stress
//! `τ_dd = −2μf ∂u_d/∂x_d` (Eq. 2.1-8 τ_xx, Eq. 2.1-9 τ_yy, Eq. 2.1-10 τ_zz), the neighbour
//! terms (implicit, `∂u_d/∂x_a`) and the corner differences in `b` (explicit, `∂u_a/∂x_d`)
//! the two halves of the off-diagonal components (Eq. 2.1-11 τ_xy, Eq. 2.1-12 τ_xz, Eq. 2.1-13 τ_yz with K-1:
//! `τ_yz = −μf (∂u_y/∂z + ∂u_z/∂y)`, not the printed `∂u_z/∂u_y`).

use super::grid::{Field, Grid, for_each_in_box, shift, with};
use super::interpolate::{
    Side, corner, eps_at_cv_normal_face, eps_at_edge, eps_at_face, u_at_cv_normal_face, u_at_edge,
};
use super::{Equation, FluidError, FluidResult};
use crate::properties::Fluid;
use serde::{Deserialize, Serialize};

/// K-3: which pair of pressure and gravity terms the fluid momentum carries (in a case
/// file: `"thesis"` or `"consistent"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Formulation {
    /// The thesis's form (Anderson–Jackson model A): `ε∇P` and `ερf g` (Tables 4.1–4.3 as
    /// printed, `φ_P = ε_P`). Default. With particles that feel only hydrostatic buoyancy and
    /// a drag balancing the buoyant weight, steady uniform fluidization gives
    /// `−dP/dy = ρf g + (1−ε)(ρ_P−ρf)g/ε`.
    #[default]
    Thesis,
    /// The consistent partner of the thesis's particle forces (model B): `∇P` and `ρf g`
    /// (`φ_P = 1`), giving the manometer value `−dP/dy = (1−ε)ρ_P g + ερf g`.
    Consistent,
}

/// The assembled coefficients of one discrete equation on its array, with the box of
/// unknown nodes. Outside the box the arrays hold 0.
///
/// Field names follow the tables: `a_w`/`a_e` multiply the x-neighbours, `a_s`/`a_n` the
/// y-neighbours, `a_b`/`a_f` the z-neighbours.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Coefficients {
    /// The equation these coefficients belong to.
    pub equation: Equation,
    /// Lowest unknown node (inclusive).
    pub lo: [usize; 3],
    /// Highest unknown node (inclusive).
    pub hi: [usize; 3],
    /// Centre coefficient a_P (kg/s for momentum, m⁴·s/kg for P').
    pub a_p: Field,
    /// West neighbour coefficient a_W.
    pub a_w: Field,
    /// East neighbour coefficient a_E.
    pub a_e: Field,
    /// South neighbour coefficient a_S.
    pub a_s: Field,
    /// North neighbour coefficient a_N.
    pub a_n: Field,
    /// Back neighbour coefficient a_B.
    pub a_b: Field,
    /// Front neighbour coefficient a_F.
    pub a_f: Field,
    /// Independent term b (N for momentum, m³/s for the mass residual).
    pub b: Field,
}

/// One node's coefficients, for printing and snapshots.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoefficientRow {
    /// Array index of the node.
    pub node: [usize; 3],
    /// a_P.
    pub a_p: f64,
    /// a_W.
    pub a_w: f64,
    /// a_E.
    pub a_e: f64,
    /// a_S.
    pub a_s: f64,
    /// a_N.
    pub a_n: f64,
    /// a_B.
    pub a_b: f64,
    /// a_F.
    pub a_f: f64,
    /// b.
    pub b: f64,
}

impl Coefficients {
    /// Zeroed coefficients on arrays of `dims` with unknowns in `lo..=hi`.
    pub fn zeros(equation: Equation, dims: [usize; 3], lo: [usize; 3], hi: [usize; 3]) -> Self {
        let z = Field::new(dims, 0.0);
        Coefficients {
            equation,
            lo,
            hi,
            a_p: z.clone(),
            a_w: z.clone(),
            a_e: z.clone(),
            a_s: z.clone(),
            a_n: z.clone(),
            a_b: z.clone(),
            a_f: z.clone(),
            b: z,
        }
    }

    /// The neighbour coefficient array along axis `a` on `side`.
    pub fn nb(&self, a: usize, side: Side) -> &Field {
        match (a, side) {
            (0, Side::Minus) => &self.a_w,
            (0, Side::Plus) => &self.a_e,
            (1, Side::Minus) => &self.a_s,
            (1, Side::Plus) => &self.a_n,
            (_, Side::Minus) => &self.a_b,
            (_, Side::Plus) => &self.a_f,
        }
    }

    /// Mutable access to the neighbour coefficient array along `a` on `side`.
    pub fn nb_mut(&mut self, a: usize, side: Side) -> &mut Field {
        match (a, side) {
            (0, Side::Minus) => &mut self.a_w,
            (0, Side::Plus) => &mut self.a_e,
            (1, Side::Minus) => &mut self.a_s,
            (1, Side::Plus) => &mut self.a_n,
            (_, Side::Minus) => &mut self.a_b,
            (_, Side::Plus) => &mut self.a_f,
        }
    }

    /// The coefficients of node `n`.
    pub fn row(&self, n: [usize; 3]) -> CoefficientRow {
        CoefficientRow {
            node: n,
            a_p: self.a_p.at(n),
            a_w: self.a_w.at(n),
            a_e: self.a_e.at(n),
            a_s: self.a_s.at(n),
            a_n: self.a_n.at(n),
            a_b: self.a_b.at(n),
            a_f: self.a_f.at(n),
            b: self.b.at(n),
        }
    }

    /// Every unknown node's coefficients in storage order.
    pub fn rows(&self) -> Vec<CoefficientRow> {
        let mut v = Vec::new();
        for_each_in_box(self.lo, self.hi, |n| v.push(self.row(n)));
        v
    }

    /// Checks every unknown's coefficients are finite and a_P > 0.
    pub fn check(&self) -> FluidResult<()> {
        let mut err = None;
        for_each_in_box(self.lo, self.hi, |n| {
            if err.is_some() {
                return;
            }
            let r = self.row(n);
            let all = [r.a_p, r.a_w, r.a_e, r.a_s, r.a_n, r.a_b, r.a_f, r.b];
            if all.iter().any(|v| !v.is_finite()) {
                err = Some(FluidError::NonFinite {
                    field: "assembled coefficients",
                    index: n,
                });
            } else if r.a_p <= 0.0 {
                err = Some(FluidError::NonPositiveCentre {
                    equation: self.equation,
                    index: n,
                    a_p: r.a_p,
                });
            }
        });
        err.map_or(Ok(()), Err)
    }
}

/// The fields and parameters the momentum assembly reads.
#[derive(Debug, Clone, Copy)]
pub struct MomentumInputs<'a> {
    /// Grid geometry.
    pub grid: &'a Grid,
    /// Fluid properties ρf (kg/m³), μf (Pa·s).
    pub fluid: Fluid,
    /// Gravity `g` (m/s²), `(0, −9.81, 0)` for the thesis.
    pub gravity: [f64; 3],
    /// Fluid time step Δt (s).
    pub dt: f64,
    /// K-3 formulation (thesis or consistent).
    pub formulation: Formulation,
    /// Voidage at the new time (cell centres, ghosts set).
    pub eps: &'a Field,
    /// Voidage at the previous time step.
    pub eps_old: &'a Field,
    /// Velocities `[u_x, u_y, u_z]` of the cross viscous terms ("elsewhere, all velocities
    /// are those of the current time step", Ch. 4.2.3): the newest values available.
    pub u: [&'a Field; 3],
    /// Advecting velocities of the lagged upwind coefficients: the previous time step's
    /// field on the first SIMPLE pass (the start-of-pass iterate on later passes).
    pub u_adv: [&'a Field; 3],
    /// Velocities of the previous time step (transient term).
    pub u_old: [&'a Field; 3],
    /// Current pressure P* (Pa).
    pub p: &'a Field,
    /// Particle force on the fluid in each `u_d` CV, `[F_x, F_y, F_z]` on the `u_d` arrays (N).
    pub force: [&'a Field; 3],
    /// Implicit particle drag coefficient K in each `u_d` CV (kg/s), added to a_P; zero for
    /// the thesis's explicit coupling.
    pub drag: [&'a Field; 3],
}

/// Assembles the momentum equation of component `d` (0: x, Table 4.1, Eq. 4.2-4; 1: y,
/// Table 4.2, Eq. 4.2-5; 2: z, Table 4.3, Eq. 4.2-6) at every unknown `u_d` node, exactly as
/// the module documentation writes it. Boundary neighbours are left as the tables give them;
/// [`super::boundary::fold_ghosts`] then folds mirrored and zero-gradient ghosts into a_P.
///
/// Units: inputs SI as [`MomentumInputs`] lists; coefficients in kg/s, b in N.
/// Valid range: Δt > 0, ρf > 0, μf ≥ 0, ε in (0, 1] (checked by the caller,
/// [`super::simple::FluidSolver::step`]); non-finite results are reported by
/// [`Coefficients::check`].
pub fn assemble_momentum(d: usize, inp: &MomentumInputs<'_>) -> Coefficients {
    let g = inp.grid;
    let (lo, hi) = g.velocity_box(d);
    let mut c = Coefficients::zeros(Equation::momentum(d), g.face_dims(d), lo, hi);
    let rho = inp.fluid.rho_f;
    let mu = inp.fluid.mu_f;
    let dv = g.volume();
    let dt = inp.dt;
    for_each_in_box(lo, hi, |n| {
        let l = c.a_p.idx(n);
        let eps_p = eps_at_face(g, inp.eps, d, n);
        let eps_p_old = eps_at_face(g, inp.eps_old, d, n);
        let mut sum_nb = 0.0;
        let mut net_flux = 0.0;
        let mut cross = 0.0;
        for a in 0..3 {
            let area = g.face_area(a);
            let (eps_m, eps_pl, u_m, u_pl, c_a) = if a == d {
                (
                    eps_at_cv_normal_face(inp.eps, d, n, Side::Minus),
                    eps_at_cv_normal_face(inp.eps, d, n, Side::Plus),
                    u_at_cv_normal_face(inp.u_adv[d], d, n, Side::Minus),
                    u_at_cv_normal_face(inp.u_adv[d], d, n, Side::Plus),
                    2.0,
                )
            } else {
                (
                    eps_at_edge(inp.eps, d, a, n, Side::Minus),
                    eps_at_edge(inp.eps, d, a, n, Side::Plus),
                    u_at_edge(inp.u_adv[a], d, a, n, Side::Minus),
                    u_at_edge(inp.u_adv[a], d, a, n, Side::Plus),
                    1.0,
                )
            };
            let f_m = eps_m * u_m;
            let f_p = eps_pl * u_pl;
            let a_m = rho * f_m.max(0.0) * area + c_a * mu * eps_m * area / g.spacing[a];
            let a_pl = rho * (-f_p).max(0.0) * area + c_a * mu * eps_pl * area / g.spacing[a];
            c.nb_mut(a, Side::Minus).data[l] = a_m;
            c.nb_mut(a, Side::Plus).data[l] = a_pl;
            sum_nb += a_m + a_pl;
            net_flux += rho * (f_p - f_m) * area;
            if a != d {
                let du_plus = corner(inp.u[a], d, a, n, Side::Plus, true)
                    - corner(inp.u[a], d, a, n, Side::Plus, false);
                let du_minus = corner(inp.u[a], d, a, n, Side::Minus, true)
                    - corner(inp.u[a], d, a, n, Side::Minus, false);
                cross += mu * (eps_pl * du_plus - eps_m * du_minus) * area / g.spacing[d];
            }
        }
        let phi = match inp.formulation {
            Formulation::Thesis => eps_p,
            Formulation::Consistent => 1.0,
        };
        let f = n[d];
        let p_minus = inp.p.at(with(n, d, f));
        let p_plus = inp.p.at(with(n, d, f + 1));
        c.a_p.data[l] = sum_nb + rho * eps_p * dv / dt + net_flux + inp.drag[d].at(n);
        c.b.data[l] = rho * eps_p_old * inp.u_old[d].at(n) * dv / dt
            + phi * (p_minus - p_plus) * g.face_area(d)
            + cross
            + phi * rho * inp.gravity[d] * dv
            + inp.force[d].at(n);
    });
    c
}

/// The absolute residual `Σ |Σ a_nb u_nb + b − a_P u_P|` of `c` for the field `u`, over the
/// unknown nodes (units of b).
pub fn residual(c: &Coefficients, u: &Field) -> f64 {
    let mut r = 0.0;
    for_each_in_box(c.lo, c.hi, |n| {
        let mut s = c.b.at(n) - c.a_p.at(n) * u.at(n);
        for a in 0..3 {
            s += c.nb(a, Side::Minus).at(n) * u.at(shift(n, a, -1));
            s += c.nb(a, Side::Plus).at(n) * u.at(shift(n, a, 1));
        }
        r += s.abs();
    });
    r
}
