//! The SIMPLE algorithm (Ch. 4.2.2, Patankar): per fluid time step, solve the three
//! momentum equations with the guessed pressure (Tables 4.1–4.3), solve the pressure
//! correction (Table 4.4), correct the velocities (Eq. 4.2-14..16) and the pressure
//! (`P = P* + RELAXP·P'`). The thesis does one such pass per step (the default); more outer
//! passes until the mass residual (Eq. 4.2-19, K-2) falls below a tolerance are an option.

use super::boundary::{Formulation, Inlet, apply_velocity_bc, apply_voidage_bc, fold_ghosts};
use super::grid::{Field, Grid, for_each_in_box};
use super::momentum::{Coefficients, MomentumInputs, assemble_momentum};
use super::pressure::{
    assemble_pressure_correction, continuity, correct_velocity, lambda, mass_residual,
};
use super::sor::{SorReport, SorSettings, sor};
use super::{Equation, FluidError, FluidResult};
use crate::constants::GRAVITY;
use crate::error::{ModelError, finite, positive};
use crate::properties::Fluid;
use serde::Serialize;

/// Solver controls (App. B.4 for the defaults of [`FluidConfig::thesis`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FluidConfig {
    /// Fluid properties.
    pub fluid: Fluid,
    /// Gravity (m/s²).
    pub gravity: [f64; 3],
    /// Fluid time step Δt (s).
    pub dt: f64,
    /// K-3 formulation.
    pub formulation: Formulation,
    /// SOR of the x-, y-, z-momentum equations (`RELAXX/Y/Z`, `MAXITERX/Y/Z`, tolerances).
    pub sor_momentum: [SorSettings; 3],
    /// SOR of the pressure correction (`RELAXPC`, `MAXITERPC`, `TOLRESMASS`, `TOLNORMRESMASS`).
    pub sor_pressure: SorSettings,
    /// Pressure under-relaxation `RELAXP` (0 < α ≤ 1).
    pub relax_p: f64,
    /// Outlet pressure P0 in the outlet row (Pa).
    pub p0: f64,
    /// Maximum SIMPLE passes per time step (1 = the thesis).
    pub max_passes: usize,
    /// Stop the outer passes once the mass residual before correction `Σ|b|` ≤ this (m³/s).
    pub tol_mass: f64,
}

impl FluidConfig {
    /// App. B.4: water, g = (0, −9.81, 0), Δt = DT·DTRATIO = 2·10⁻⁴·50 = 0.01 s, thesis
    /// formulation, RELAXX/Y/Z 0.9 with 20 sweeps, RELAXPC 1.8 with 1000 sweeps, RELAXP 0.7,
    /// one SIMPLE pass per step.
    pub fn thesis() -> FluidConfig {
        FluidConfig {
            fluid: Fluid::water(),
            gravity: GRAVITY,
            dt: 0.01,
            formulation: Formulation::Thesis,
            sor_momentum: [SorSettings::thesis_momentum(); 3],
            sor_pressure: SorSettings::thesis_pressure(),
            relax_p: 0.7,
            p0: 0.0,
            max_passes: 1,
            tol_mass: 0.0,
        }
    }

    /// Checks Δt > 0, ρf > 0, μf ≥ 0, 0 < RELAXP ≤ 1, finite g and P0, max_passes ≥ 1 and
    /// the SOR settings.
    pub fn validate(&self) -> crate::Result<()> {
        positive("fluid solver", "Δt", self.dt)?;
        positive("fluid solver", "ρf", self.fluid.rho_f)?;
        finite("fluid solver", "μf", self.fluid.mu_f)?;
        if self.fluid.mu_f < 0.0 {
            return Err(ModelError::OutOfRange {
                model: "fluid solver",
                quantity: "μf",
                value: self.fluid.mu_f,
                allowed: "≥ 0",
            });
        }
        positive("fluid solver", "RELAXP", self.relax_p)?;
        if self.relax_p > 1.0 {
            return Err(ModelError::OutOfRange {
                model: "fluid solver",
                quantity: "RELAXP",
                value: self.relax_p,
                allowed: "0 < RELAXP ≤ 1",
            });
        }
        for g in self.gravity {
            finite("fluid solver", "g", g)?;
        }
        finite("fluid solver", "P0", self.p0)?;
        if self.max_passes == 0 {
            return Err(ModelError::OutOfRange {
                model: "fluid solver",
                quantity: "max_passes",
                value: 0.0,
                allowed: "≥ 1",
            });
        }
        for s in &self.sor_momentum {
            s.validate()?;
        }
        self.sor_pressure.validate()
    }
}

/// The fluid fields at one time.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct FluidState {
    /// Time (s): `step_origin + steps · Δt_f`, a product of a count as the thesis's
    /// `CURRTIME = ITER·ENDTIME/ENDITER` (App. B.2), not a running sum, so that it carries no
    /// accumulated round-off (after 200 steps of 0.01 s it is 2, not 2.0000000000000013) and
    /// a timeline event starting at a whole number of steps applies at exactly that step.
    pub time: f64,
    /// The time from which [`FluidState::steps`] counts (s); 0 for a run from rest.
    pub step_origin: f64,
    /// Fluid steps taken since `step_origin`. Where `time` no longer equals
    /// `step_origin + steps · Δt_f` bit for bit (the time or Δt_f was set from outside), the
    /// next step counts afresh from the present time ([`FluidSolver::next_time`]).
    pub steps: u64,
    /// Pressure P at cell centres (Pa).
    pub p: Field,
    /// Voidage ε at cell centres at the current time.
    pub eps: Field,
    /// Voidage at the previous fluid step.
    pub eps_old: Field,
    /// Velocities `[u_x, u_y, u_z]` on their faces (m/s, interstitial).
    pub u: [Field; 3],
    /// Particle force on the fluid in each `u_d` CV (N), `F_x, F_y, F_z` of Tables 4.1–4.3.
    pub force: [Field; 3],
    /// Implicit drag coefficient K of the particles in each `u_d` CV (kg/s, ≥ 0): the
    /// momentum equation then carries `−K u_P` on its left (`a_P += K`), and `force` holds the
    /// particles' `K v` plus any explicit part. Zero (the thesis's explicit `F` alone) unless
    /// a coupled run asks for implicit drag (docs/DEVIATIONS.md R-11).
    pub drag: [Field; 3],
}

impl FluidState {
    /// Fluid at rest, uniform pressure `p`, voidage `eps(x, y, z)` at the cell centres
    /// (also the previous-step voidage).
    pub fn at_rest(grid: &Grid, p: f64, mut eps: impl FnMut([f64; 3]) -> f64) -> FluidState {
        let mut e = Field::from_fn(grid.cell_dims(), |c| eps(grid.cell_position(c)));
        apply_voidage_bc(grid, &mut e);
        FluidState {
            time: 0.0,
            step_origin: 0.0,
            steps: 0,
            p: Field::new(grid.cell_dims(), p),
            eps_old: e.clone(),
            eps: e,
            u: [0, 1, 2].map(|d| Field::new(grid.face_dims(d), 0.0)),
            force: [0, 1, 2].map(|d| Field::new(grid.face_dims(d), 0.0)),
            drag: [0, 1, 2].map(|d| Field::new(grid.face_dims(d), 0.0)),
        }
    }

    /// Sets the voidage of the next step: the present voidage becomes `eps_old`.
    pub fn set_voidage(&mut self, grid: &Grid, mut eps: impl FnMut([f64; 3]) -> f64) {
        std::mem::swap(&mut self.eps, &mut self.eps_old);
        self.eps = Field::from_fn(grid.cell_dims(), |c| eps(grid.cell_position(c)));
        apply_voidage_bc(grid, &mut self.eps);
    }
}

/// What one SIMPLE pass did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassReport {
    /// SOR reports of x-, y-, z-momentum and the pressure correction.
    pub sor: [SorReport; 4],
    /// Mass residual Σ|b| of Table 4.4 before the correction (m³/s).
    pub mass_residual: f64,
    /// Σ|continuity| after the velocity correction (m³/s).
    pub mass_residual_after: f64,
}

/// What one fluid time step did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepReport {
    /// One entry per SIMPLE pass.
    pub passes: Vec<PassReport>,
    /// Whether the outer tolerance was met (always true for a single-pass step).
    pub converged: bool,
}

/// The fluid solver: grid, controls, inlet and the fields.
///
/// ```
/// use magbed::fluid::{FluidConfig, FluidSolver, FluidState, Grid, Inlet};
/// // A 3 × 4 × 2 column of 5 mm cells, ε = 0.6, upflow of 1 cm/s (superficial).
/// let g = Grid::new([3, 4, 2], [0.005; 3]).unwrap();
/// let st = FluidState::at_rest(&g, 0.0, |_| 0.6);
/// let mut s = FluidSolver::new(g, FluidConfig::thesis(), Inlet::uniform(&g, 0.01), st).unwrap();
/// let report = s.step().unwrap();
/// assert_eq!(report.passes.len(), 1); // one SIMPLE pass per step, as the thesis does
/// // The pressure correction (Table 4.4) shrinks the mass residual (Eq. 4.2-19).
/// let pass = &report.passes[0];
/// assert!(pass.mass_residual_after < pass.mass_residual);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FluidSolver {
    /// Grid geometry.
    pub grid: Grid,
    /// Controls.
    pub config: FluidConfig,
    /// Inlet condition.
    pub inlet: Inlet,
    /// Fields.
    pub state: FluidState,
}

impl FluidSolver {
    /// A solver; validates the configuration and the inlet. The outlet row pressure is set
    /// to P0 and the boundary nodes to the conditions at `state.time`.
    pub fn new(
        grid: Grid,
        config: FluidConfig,
        inlet: Inlet,
        state: FluidState,
    ) -> FluidResult<FluidSolver> {
        config.validate()?;
        let mut s = FluidSolver {
            grid,
            config,
            inlet,
            state,
        };
        s.validate_layout()?;
        set_outlet_pressure(&s.grid, &mut s.state.p, s.config.p0);
        apply_velocity_bc(&s.grid, &mut s.state.u, &s.inlet, s.state.time);
        Ok(s)
    }

    /// Assembles the three momentum systems (Tables 4.1–4.3, ghosts folded) from the current
    /// fields (advecting and cross-term velocities alike), with `u_old` the previous step's
    /// velocities. This is what the discretisation fixture prints.
    pub fn assemble_momentum(&self, u_old: [&Field; 3]) -> [Coefficients; 3] {
        let s = &self.state;
        let u = [&s.u[0], &s.u[1], &s.u[2]];
        [0, 1, 2].map(|d| self.assemble_component(d, u, u_old))
    }

    /// Assembles the momentum system of component `d` (ghosts folded), advecting velocities
    /// `u_adv`, cross terms from the current fields.
    fn assemble_component(&self, d: usize, u_adv: [&Field; 3], u_old: [&Field; 3]) -> Coefficients {
        let s = &self.state;
        let inp = MomentumInputs {
            grid: &self.grid,
            fluid: self.config.fluid,
            gravity: self.config.gravity,
            dt: self.config.dt,
            formulation: self.config.formulation,
            eps: &s.eps,
            eps_old: &s.eps_old,
            u: [&s.u[0], &s.u[1], &s.u[2]],
            u_adv,
            u_old,
            p: &s.p,
            force: [&s.force[0], &s.force[1], &s.force[2]],
            drag: [&s.drag[0], &s.drag[1], &s.drag[2]],
        };
        let mut c = assemble_momentum(d, &inp);
        fold_ghosts(&self.grid, d, &mut c);
        c
    }

    /// Advances the fluid by one time step Δt with one SIMPLE pass (or up to `max_passes`
    /// until the mass residual ≤ `tol_mass`).
    ///
    /// Errors: [`FluidError::Input`] if ε leaves (0, 1] or a setting is out of range,
    /// [`FluidError::NotConverged`] from an SOR solve at its cap, [`FluidError::NonFinite`]
    /// with the node if a NaN appears, [`FluidError::NonPositiveCentre`] if an a_P ≤ 0.
    pub fn step(&mut self) -> FluidResult<StepReport> {
        self.validate_layout()?;
        self.config.validate()?;
        check_voidage(&self.grid, &self.state.eps)?;
        check_voidage(&self.grid, &self.state.eps_old)?;
        for d in 0..3 {
            if let Some(index) = self.state.drag[d].first_non_finite() {
                return Err(FluidError::NonFinite {
                    field: "particle drag coefficient K",
                    index,
                });
            }
            if let Some(k) = self.state.drag[d].data.iter().find(|k| **k < 0.0) {
                return Err(FluidError::Input(crate::ModelError::OutOfRange {
                    model: "fluid momentum",
                    quantity: "particle drag coefficient K",
                    value: *k,
                    allowed: "K ≥ 0 kg/s",
                }));
            }
            if let Some(index) = self.state.force[d].first_non_finite() {
                return Err(FluidError::NonFinite {
                    field: "particle force F",
                    index,
                });
            }
        }
        let g = self.grid;
        let cfg = self.config;
        let (origin, count, t_new) = self.next_count();
        apply_voidage_bc(&g, &mut self.state.eps);
        apply_voidage_bc(&g, &mut self.state.eps_old);
        let u_old = self.state.u.clone();
        apply_velocity_bc(&g, &mut self.state.u, &self.inlet, t_new);
        let mut passes = Vec::new();
        let mut converged = cfg.max_passes == 1;
        for _ in 0..cfg.max_passes {
            let pass = self.simple_pass([&u_old[0], &u_old[1], &u_old[2]], t_new)?;
            let done = pass.mass_residual <= cfg.tol_mass;
            passes.push(pass);
            if done && cfg.max_passes > 1 {
                converged = true;
                break;
            }
        }
        self.state.time = t_new;
        self.state.step_origin = origin;
        self.state.steps = count;
        Ok(StepReport { passes, converged })
    }

    /// The time the next [`FluidSolver::step`] reaches (s): `step_origin + (steps + 1) · Δt_f`
    /// (App. B.2's `CURRTIME = ITER·ENDTIME/ENDITER`, a count times the step). If the state's
    /// `time` is not `step_origin + steps · Δt_f` bit for bit, because the time or `config.dt`
    /// was changed from outside, the count starts afresh at the present time: `time + Δt_f`.
    pub fn next_time(&self) -> f64 {
        self.next_count().2
    }

    /// The origin, the count and the time after the next step (see
    /// [`FluidSolver::next_time`]).
    fn next_count(&self) -> (f64, u64, f64) {
        let s = &self.state;
        let (origin, steps) = if s.time == s.step_origin + s.steps as f64 * self.config.dt {
            (s.step_origin, s.steps)
        } else {
            (s.time, 0)
        };
        (
            origin,
            steps + 1,
            origin + (steps + 1) as f64 * self.config.dt,
        )
    }

    /// Checks the (public, mutable) grid, inlet and field arrays still fit together, so no
    /// index can fall outside an array.
    fn validate_layout(&self) -> FluidResult<()> {
        let g = Grid::new(self.grid.cells, self.grid.spacing)?;
        self.inlet.validate(&g)?;
        let s = &self.state;
        let mut ok = s.p.dims == g.cell_dims()
            && s.eps.dims == g.cell_dims()
            && s.eps_old.dims == g.cell_dims();
        for d in 0..3 {
            ok &= s.u[d].dims == g.face_dims(d) && s.force[d].dims == g.face_dims(d);
        }
        for f in [&s.p, &s.eps, &s.eps_old, &s.u[0], &s.u[1], &s.u[2]] {
            ok &= f.data.len() == f.dims.iter().product::<usize>();
        }
        for f in &s.force {
            ok &= f.data.len() == f.dims.iter().product::<usize>();
        }
        if ok {
            Ok(())
        } else {
            Err(FluidError::Input(ModelError::Undefined {
                model: "fluid solver",
                reason: "a field's dimensions do not match the grid".to_string(),
            }))
        }
    }

    /// One SIMPLE pass at time `t` (momentum, pressure correction, corrections).
    fn simple_pass(&mut self, u_old: [&Field; 3], t: f64) -> FluidResult<PassReport> {
        let g = self.grid;
        let cfg = self.config;
        // x, y, z in turn as the thesis's main loop (XMOM, YMOM, ZMOM; App. B.2): each
        // assembly sees the components already solved in its cross terms, while the lagged
        // advecting velocities stay those at the start of the pass.
        let u_adv = self.state.u.clone();
        let mut mom = Vec::with_capacity(3);
        let mut reports = Vec::with_capacity(4);
        for d in 0..3 {
            let c = self.assemble_component(d, [&u_adv[0], &u_adv[1], &u_adv[2]], u_old);
            c.check()?;
            reports.push(sor(&c, &mut self.state.u[d], &cfg.sor_momentum[d])?);
            apply_velocity_bc(&g, &mut self.state.u, &self.inlet, t);
            mom.push(c);
        }
        let s = &self.state;
        let lam = [0, 1, 2].map(|d| lambda(&g, d, &mom[d], &s.eps, cfg.formulation));
        let pc = assemble_pressure_correction(
            &g,
            &s.eps,
            &s.eps_old,
            [&s.u[0], &s.u[1], &s.u[2]],
            [&lam[0], &lam[1], &lam[2]],
            cfg.dt,
        );
        let residual_before = mass_residual(&pc);
        let mut p_corr = Field::new(g.cell_dims(), 0.0);
        let rep_p = if residual_before > 0.0 {
            pc.check()?;
            sor(&pc, &mut p_corr, &cfg.sor_pressure)?
        } else {
            SorReport {
                equation: Equation::PressureCorrection,
                iter: 0,
                initial_residual: 0.0,
                residual: 0.0,
                converged: true,
            }
        };
        reports.push(rep_p);
        for d in 0..3 {
            correct_velocity(&g, d, &mut self.state.u[d], &lam[d], &p_corr);
        }
        apply_velocity_bc(&g, &mut self.state.u, &self.inlet, t);
        let (lo, hi) = g.pressure_box();
        let p = &mut self.state.p;
        for_each_in_box(lo, hi, |c| {
            let v = p.at(c) + cfg.relax_p * p_corr.at(c);
            p.set(c, v);
        });
        for (d, name) in ["u_x", "u_y", "u_z"].iter().enumerate() {
            if let Some(index) = self.state.u[d].first_non_finite() {
                return Err(FluidError::NonFinite { field: name, index });
            }
        }
        if let Some(index) = self.state.p.first_non_finite() {
            return Err(FluidError::NonFinite { field: "P", index });
        }
        let s = &self.state;
        let mut after = 0.0;
        for_each_in_box(lo, hi, |c| {
            after += continuity(
                &g,
                &s.eps,
                &s.eps_old,
                [&s.u[0], &s.u[1], &s.u[2]],
                cfg.dt,
                c,
            )
            .abs();
        });
        let sor: [SorReport; 4] = [reports[0], reports[1], reports[2], reports[3]];
        Ok(PassReport {
            sor,
            mass_residual: residual_before,
            mass_residual_after: after,
        })
    }

    /// Volumetric flow rate `Σ ε u_y ΔxΔz` through the horizontal face row `fj` (m³/s).
    pub fn flow_rate(&self, fj: usize) -> f64 {
        let g = &self.grid;
        let mut q = 0.0;
        for i in 1..=g.cells[0] {
            for k in 1..=g.cells[2] {
                let n = [i, fj, k];
                q += super::interpolate::eps_at_face(g, &self.state.eps, 1, n)
                    * self.state.u[1].at(n)
                    * g.face_area(1);
            }
        }
        q
    }
}

/// Sets the outlet row `j = LJ` of P to P0.
pub fn set_outlet_pressure(grid: &Grid, p: &mut Field, p0: f64) {
    let l = grid.cells;
    for_each_in_box([1, l[1], 1], [l[0], l[1], l[2]], |c| p.set(c, p0));
}

/// Checks every interior ε is in (0, 1].
fn check_voidage(grid: &Grid, eps: &Field) -> FluidResult<()> {
    let mut bad = None;
    for_each_in_box([1, 1, 1], grid.cells, |c| {
        let e = eps.at(c);
        if bad.is_none() && !(e > 0.0 && e <= 1.0) {
            bad = Some(e);
        }
    });
    match bad {
        None => Ok(()),
        Some(e) if !e.is_finite() => Err(FluidError::Input(ModelError::NonFinite {
            model: "fluid solver",
            quantity: "ε",
            value: e,
        })),
        Some(e) => Err(FluidError::Input(ModelError::OutOfRange {
            model: "fluid solver",
            quantity: "ε",
            value: e,
            allowed: "0 < ε ≤ 1",
        })),
    }
}
