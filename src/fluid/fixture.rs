//! The discretisation fixture of `tests/discretisation_fixture.rs`: a 3 × 4 × 3 grid with
//! unequal spacings (Δx = 10 mm, Δy = 20 mm, Δz = 15 mm), a viscous liquid (ρf 997 kg/m³,
//! μf 0.5 Pa·s, so that advective and viscous coefficients are of one size), Δt = 0.01 s,
//! gravity (0.3, −9.81, 0.2) m/s², non-uniform ε (new and previous step), velocities of both
//! signs, a pressure field and particle forces, all given by closed forms of the node
//! indices. [`fixture_coefficients`] assembles Tables 4.1–4.4 on it; the example
//! `fluid_coefficients` prints any node's coefficients
//! (`cargo run --example fluid_coefficients -- y 2 2 2`).

use super::grid::{Field, Grid};
use super::momentum::Coefficients;
use super::momentum::Formulation;
use super::pressure::{assemble_pressure_correction, lambda};
use super::{FluidConfig, FluidResult, FluidSolver, FluidState, Inlet, InletFactor};
use crate::properties::Fluid;

/// ρf of the fixture, kg/m³.
pub const RHO: f64 = 997.0;
/// μf of the fixture, Pa·s.
pub const MU: f64 = 0.5;
/// Δt of the fixture, s.
pub const DT: f64 = 0.01;
/// Gravity of the fixture, m/s².
pub const GRAVITY: [f64; 3] = [0.3, -9.81, 0.2];
/// Cell sizes of the fixture, m.
pub const SPACING: [f64; 3] = [0.01, 0.02, 0.015];

fn fi(n: [usize; 3]) -> [f64; 3] {
    [n[0] as f64, n[1] as f64, n[2] as f64]
}

/// The fixture's solver (fields set, boundary nodes applied by [`FluidSolver::new`]).
pub fn fixture_solver(form: Formulation) -> FluidResult<FluidSolver> {
    let g = Grid::new([3, 4, 3], SPACING)?;
    let mut cfg = FluidConfig::thesis();
    cfg.fluid = Fluid {
        rho_f: RHO,
        mu_f: MU,
    };
    cfg.gravity = GRAVITY;
    cfg.dt = DT;
    cfg.formulation = form;
    let inlet = Inlet::from_profile(&g, InletFactor::Constant(1.0), |x, z| 0.02 + x + 0.5 * z)?;
    let mut st = FluidState::at_rest(&g, 0.0, |x| {
        0.55 + 8.0 * x[0] + 30.0 * x[1] * x[1] + 4.0 * x[2]
    });
    st.set_voidage(&g, |x| 0.5 + 9.0 * x[0] + 2.5 * x[1] + 100.0 * x[2] * x[0]);
    st.u[0] = Field::from_fn(g.face_dims(0), |n| {
        let [i, j, k] = fi(n);
        0.03 * (i - 1.3) + 0.01 * j - 0.02 * k * k + 0.004 * i * j
    });
    st.u[1] = Field::from_fn(g.face_dims(1), |n| {
        let [i, j, k] = fi(n);
        0.05 - 0.02 * i + 0.015 * (j - 2.2) * k + 0.003 * j * j
    });
    st.u[2] = Field::from_fn(g.face_dims(2), |n| {
        let [i, j, k] = fi(n);
        -0.025 + 0.01 * i * k - 0.012 * (j - 1.5) + 0.002 * k
    });
    st.p = Field::from_fn(g.cell_dims(), |n| {
        let [i, j, k] = fi(n);
        1000.0 - 190.0 * j + 7.0 * i - 5.0 * k + 1.5 * i * k
    });
    for d in 0..3 {
        st.force[d] = Field::from_fn(g.face_dims(d), |n| {
            let [i, j, k] = fi(n);
            1e-3 * (d as f64 + 1.0) * (i - 2.0 * j + 0.5 * k)
        });
    }
    FluidSolver::new(g, cfg, inlet, st)
}

/// The fixture's previous-step velocity of component `d` at node `n` (m/s).
pub fn fixture_u_old(d: usize, n: [usize; 3]) -> f64 {
    0.01 * (d as f64 + 1.0) + 0.002 * (n[0] + 2 * n[1] + 3 * n[2]) as f64
}

/// The fixture's assembled systems: x-, y-, z-momentum (Tables 4.1–4.3, ghosts folded) and
/// the pressure correction (Table 4.4) from the λ of those momentum systems.
pub fn fixture_coefficients(form: Formulation) -> FluidResult<([Coefficients; 3], Coefficients)> {
    let s = fixture_solver(form)?;
    let uo = [0, 1, 2].map(|d| Field::from_fn(s.grid.face_dims(d), |n| fixture_u_old(d, n)));
    let mom = s.assemble_momentum([&uo[0], &uo[1], &uo[2]]);
    let st = &s.state;
    let lam = [0, 1, 2].map(|d| lambda(&s.grid, d, &mom[d], &st.eps, s.config.formulation));
    let pc = assemble_pressure_correction(
        &s.grid,
        &st.eps,
        &st.eps_old,
        [&st.u[0], &st.u[1], &st.u[2]],
        [&lam[0], &lam[1], &lam[2]],
        s.config.dt,
    );
    Ok((mom, pc))
}
