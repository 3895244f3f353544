//! The SIMPLE algorithm (Ch. 4.2.2, Patankar): per fluid time step, solve the three
//! momentum equations with the guessed pressure (Tables 4.1–4.3), solve the pressure
//! correction (Table 4.4), correct the velocities (Eq. 4.2-14..16) and the pressure
//! (`P = P* + RELAXP·P'`). The thesis does one such pass per step (the default); more outer
//! passes until the mass residual (Eq. 4.2-19, K-2) falls below a tolerance are an option.

use super::boundary::{Inlet, apply_velocity_bc, apply_voidage_bc, fold_ghosts};
use super::grid::{Field, Grid, for_each_in_box};
use super::momentum::Formulation;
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

/// The systems one SIMPLE pass assembles ([`FluidSolver::step_systems`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassSystems {
    /// x-, y-, z-momentum (Tables 4.1–4.3), ghosts folded, each as its SOR solved it (a in
    /// kg/s, b in N).
    pub momentum: [Coefficients; 3],
    /// The velocities u* after the three momentum solves, boundary nodes set (m/s): what
    /// Table 4.4's b reads.
    pub u_star: [Field; 3],
    /// λ_d = A/a_P on the `u_d` nodes (Eq. 4.2-13, K-3's area), 0 on boundary faces,
    /// m³·s/kg.
    pub lambda: [Field; 3],
    /// The pressure correction (Table 4.4; a in m⁴·s/kg, b in m³/s).
    pub pressure_correction: Coefficients,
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
        let (origin, count, t_new, u_old) = self.begin_step()?;
        let cfg = self.config;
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

    /// The systems the next [`FluidSolver::step`] assembles in its first SIMPLE pass, by the
    /// step's own code on a copy of the solver (`self` is not changed): the x-, y- and
    /// z-momentum systems (Tables 4.1–4.3, Eqs. 4.2-4..6, with the stress of Eq. 2.1-7 read
    /// with K-1, the pressure and gravity terms of the K-3 formulation, ghosts folded), λ
    /// (Eq. 4.2-13) and the pressure-correction system (Table 4.4, Eq. 4.2-20, its b the
    /// discretised continuity Eq. 4.2-19 with K-2's ΔV).
    ///
    /// The point of the step they are taken at, as [`FluidSolver::step`] runs it: the inputs
    /// checked, the ghost cells of ε and ε_old set, `u_old` the velocities as they are now,
    /// then the boundary nodes of the velocities set at the step's new time
    /// ([`FluidSolver::next_time`]). x-momentum is assembled from those velocities (advecting
    /// and cross terms), then solved by SOR and the boundary nodes set again; y-momentum is
    /// assembled with the same advecting velocities but its cross terms from the velocities
    /// as they are after the x solve, and so on for z. λ and Table 4.4 are assembled from the
    /// three momentum systems and the velocities u* after the z solve (boundary nodes set).
    /// The momentum systems are the coefficients the SOR solved, before any under-relaxation
    /// (SOR's ω enters the sweeps only, not the coefficients). The P' solve and the
    /// corrections are not run.
    ///
    /// Units: momentum a in kg/s and b in N; λ in m³·s/kg; P' a in m⁴·s/kg and b in m³/s;
    /// u* in m/s. Errors: those of [`FluidSolver::step`] up to the assembly of Table 4.4
    /// (inputs out of range, a momentum solve at its cap without `accept_cap`, a NaN, an
    /// a_P ≤ 0).
    pub fn step_systems(&self) -> FluidResult<PassSystems> {
        let mut s = self.clone();
        let (_, _, t_new, u_old) = s.begin_step()?;
        let (systems, _) = s.assemble_pass([&u_old[0], &u_old[1], &u_old[2]], t_new)?;
        Ok(systems)
    }

    /// The start of a step: the inputs checked, the ghost cells of ε and ε_old set, the
    /// velocities saved as `u_old`, their boundary nodes set at the new time. Returns the
    /// step count's origin, the count and the time after the step, and `u_old`.
    fn begin_step(&mut self) -> FluidResult<(f64, u64, f64, [Field; 3])> {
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
        let (origin, count, t_new) = self.next_count();
        apply_voidage_bc(&g, &mut self.state.eps);
        apply_voidage_bc(&g, &mut self.state.eps_old);
        let u_old = self.state.u.clone();
        apply_velocity_bc(&g, &mut self.state.u, &self.inlet, t_new);
        Ok((origin, count, t_new, u_old))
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
        let (systems, reports) = self.assemble_pass(u_old, t)?;
        self.finish_pass(&systems, reports, t)
    }

    /// The first part of a SIMPLE pass at time `t`: the three momentum systems assembled and
    /// solved in turn, then λ and the pressure-correction system; `self.state.u` holds u*.
    fn assemble_pass(
        &mut self,
        u_old: [&Field; 3],
        t: f64,
    ) -> FluidResult<(PassSystems, [SorReport; 3])> {
        let g = self.grid;
        let cfg = self.config;
        // x, y, z in turn as the thesis's main loop (XMOM, YMOM, ZMOM; App. B.2): each
        // assembly sees the components already solved in its cross terms, while the lagged
        // advecting velocities stay those at the start of the pass.
        let u_adv = self.state.u.clone();
        let u_adv = [&u_adv[0], &u_adv[1], &u_adv[2]];
        let (mx, rx) = self.solve_momentum(0, u_adv, u_old, t)?;
        let (my, ry) = self.solve_momentum(1, u_adv, u_old, t)?;
        let (mz, rz) = self.solve_momentum(2, u_adv, u_old, t)?;
        let mom = [mx, my, mz];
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
        let systems = PassSystems {
            momentum: mom,
            u_star: s.u.clone(),
            lambda: lam,
            pressure_correction: pc,
        };
        Ok((systems, [rx, ry, rz]))
    }

    /// The momentum system of component `d` assembled and checked, solved by SOR into
    /// `self.state.u[d]`, the boundary nodes then set at time `t`.
    fn solve_momentum(
        &mut self,
        d: usize,
        u_adv: [&Field; 3],
        u_old: [&Field; 3],
        t: f64,
    ) -> FluidResult<(Coefficients, SorReport)> {
        let c = self.assemble_component(d, u_adv, u_old);
        c.check()?;
        let report = sor(&c, &mut self.state.u[d], &self.config.sor_momentum[d])?;
        apply_velocity_bc(&self.grid, &mut self.state.u, &self.inlet, t);
        Ok((c, report))
    }

    /// The rest of a SIMPLE pass: the P' solve, the corrections of the velocities
    /// (Eq. 4.2-14..16) and the pressure, the checks and the report.
    fn finish_pass(
        &mut self,
        systems: &PassSystems,
        momentum_reports: [SorReport; 3],
        t: f64,
    ) -> FluidResult<PassReport> {
        let g = self.grid;
        let cfg = self.config;
        let (pc, lam) = (&systems.pressure_correction, &systems.lambda);
        let residual_before = mass_residual(pc);
        let mut p_corr = Field::new(g.cell_dims(), 0.0);
        let rep_p = if residual_before > 0.0 {
            pc.check()?;
            sor(pc, &mut p_corr, &cfg.sor_pressure)?
        } else {
            SorReport {
                equation: Equation::PressureCorrection,
                iter: 0,
                initial_residual: 0.0,
                residual: 0.0,
                converged: true,
            }
        };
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
        let [rx, ry, rz] = momentum_reports;
        Ok(PassReport {
            sor: [rx, ry, rz, rep_p],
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
