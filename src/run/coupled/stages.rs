//! The stages of a coupled sub-step, bead by bead or in blocks
//! ([`crate::coupling::CouplingPath`]), in App. B.2's order: the voidage (stage 1,
//! [`Coupled::update_voidage`]), the fluid interpolated to the beads (2), the fluid forces on
//! them handed to the engine (3), the engine's step (4), the reactions given to the fluid's
//! nodes (5); the sub-steps' mean reaction onto the fluid's equations and the fluid step (6)
//! follow in [`Coupled::fluid_step`].
//!
//! The blocked path runs stages 2, 3 and 5 for a block of [`LANES`] beads before the next
//! block (stencils, forces, then each bead's reaction, before the engine's step); the direct
//! path runs each stage over the whole bed, bead by bead, and gives the reactions after the
//! engine's step from the stencils and velocities the forces were computed with. The
//! reactions go into their own accumulators, which the engine's step does not touch, in bead
//! order on both paths, so the two orders add the same numbers in the same order.

use crate::Vec3;
use crate::coupling::particle_forces::{FluidForceInputs, LANES, fluid_forces};
use crate::coupling::{
    BeadInFluid, FluidForce, FluidStencils, ParticleBoundary, Reactions, Stencil, StencilBlock,
    fluid_force_composed,
};
use crate::fluid::Field;
use crate::particles::Engine;

use super::{Coupled, DragStiffness, RunError};

/// What every bead's bookkeeping in one sub-step reads.
#[derive(Debug, Clone, Copy)]
pub(super) struct SubStep {
    /// `method.implicit_drag`: the drag's coefficient into the fluid's a_P.
    pub implicit_drag: bool,
    /// The particles' drag implicit too (with forward Euler, R-15).
    pub implicit_particles: bool,
    /// Particle step over bead mass, s/kg.
    pub dt_over_m: f64,
}

/// What the sub-steps of one fluid step add up for its report.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Tally {
    pub lift_skipped: usize,
    pub torque_extrapolated: usize,
    pub list_rebuilds: usize,
    /// Solid volume on the grid at the last sub-step, m³.
    pub solid: f64,
    /// Σ of the reactions `−(drag + lift)`, N.
    pub total: Vec3,
    /// Σ |reaction| over beads and components, N.
    pub scale: f64,
    pub explicit_drag: Option<DragStiffness>,
}

/// The fluid at one bead (stage 2 of the direct path): its stencils, ε (clamped to (0, 1]),
/// u (m/s), ∇×u (1/s), and the bead's own v (m/s) and ω (rad/s) before the engine's step.
#[derive(Debug, Clone, Copy)]
pub(super) struct BeadFluid {
    at: FluidStencils,
    bead: BeadInFluid,
}

/// The fluid's action on one bead (stage 3 of the direct path): the forces, the slip
/// `|u − v|` (m/s) and the drag's coefficient `K` (kg/s).
#[derive(Debug, Clone, Copy)]
pub(super) struct BeadForce {
    f: FluidForce,
    slip: f64,
    k: f64,
}

/// A bead's stencils as the reaction stage gives through them: a lane of a
/// [`StencilBlock`] or one bead's [`FluidStencils`] (the same nodes and weights).
trait GiveReaction {
    /// `f` (N) to slot 0 of the velocity lattices' nodes.
    fn force(&self, f: Vec3, into: &mut Reactions);
    /// `f` (N) to slot 0 and `k` (kg/s) to slot 1 of the velocity lattices' nodes.
    fn force_and_coefficient(&self, f: Vec3, k: f64, into: &mut Reactions);
    /// The stencil on the cell-centre lattice.
    fn centre(&self) -> Stencil;
}

impl GiveReaction for (&StencilBlock, usize) {
    #[inline(always)]
    fn force(&self, f: Vec3, into: &mut Reactions) {
        self.0.give_force_packed(self.1, f, into)
    }
    #[inline(always)]
    fn force_and_coefficient(&self, f: Vec3, k: f64, into: &mut Reactions) {
        self.0.give_force_and_coefficient_packed(self.1, f, k, into)
    }
    #[inline(always)]
    fn centre(&self) -> Stencil {
        self.0.stencil(3, self.1)
    }
}

impl GiveReaction for FluidStencils {
    #[inline(always)]
    fn force(&self, f: Vec3, into: &mut Reactions) {
        self.give_force_packed(f, into)
    }
    #[inline(always)]
    fn force_and_coefficient(&self, f: Vec3, k: f64, into: &mut Reactions) {
        self.give_force_and_coefficient_packed(f, k, into)
    }
    #[inline(always)]
    fn centre(&self) -> Stencil {
        self.centre
    }
}

/// A bead's slip `s = |u − v|` (m/s) and its drag's coefficient `K = |F_D|/s` (kg/s; 0
/// without slip).
#[inline(always)]
fn slip_and_coefficient(u: Vec3, v: Vec3, drag: Vec3) -> (f64, f64) {
    let s = (u - v).norm();
    let k = drag.norm() / s;
    (s, if s > 0.0 { k } else { 0.0 })
}

/// One bead's part in a sub-step's exchange: the fluid it met, its velocity before the
/// step and its fluid forces.
struct BeadExchange<'a> {
    /// The fluid velocity at the bead, m/s.
    u: Vec3,
    /// The bead's velocity before the step, m/s.
    v: Vec3,
    /// The voidage at the bead.
    eps: f64,
    /// Its fluid forces (stage 3).
    force: &'a FluidForce,
    /// Its slip `|u − v|`, m/s.
    slip: f64,
    /// Its drag's coefficient `K = |F_D|/|u − v|`, kg/s (0 without slip).
    k: f64,
}

/// Stage 3's hand-over of bead `i` (at `x`, m) to the engine: its external force and torque,
/// and its implicit drag coefficient (with the implicit particle drag: only `K u` then goes
/// into the external force, the engine takes `−K v` at the new velocity) or, with an
/// explicit particle drag, the stiffest `Δt K/m` so far.
#[inline(always)]
fn hand_to_engine(
    engine: &mut Engine,
    sub: &SubStep,
    stiffest: &mut Option<DragStiffness>,
    i: usize,
    x: Vec3,
    bead: &BeadExchange,
) {
    let (f, slip, k) = (bead.force, bead.slip, bead.k);
    let k_particle = if sub.implicit_particles && slip > 0.0 {
        k
    } else {
        0.0
    };
    if sub.implicit_particles {
        engine.implicit_drag_mut()[i] = k_particle;
    } else if slip > 0.0 {
        let value = sub.dt_over_m * k;
        if stiffest.is_none_or(|s: DragStiffness| value > s.value) {
            *stiffest = Some(DragStiffness {
                value,
                particle: engine.state().ids()[i],
                position: x,
            });
        }
    }
    let (f_ext, t_ext) = engine.external_mut();
    f_ext[i] = if k_particle > 0.0 {
        k_particle * bead.u + f.lift
    } else {
        f.drag + f.lift
    };
    t_ext[i] = f.torque;
}

/// Stage 5 for one bead: the reaction `−(drag + lift)` tallied and given to the momentum
/// CVs through `at` — with the implicit drag `K v − F_L` and `K` (`−F_D = −K (u − v)`: K into
/// a_P, K v into b), else the reaction itself and, with slip, the linearised coefficient
/// `n K` to the cell centres (n of [`crate::fluid_forces::drag::di_felice::drag_exponent`]
/// at the bead's Re_p and voidage).
#[inline(always)]
fn give_reaction(
    tally: &mut Tally,
    sub: &SubStep,
    accumulated: &mut Reactions,
    exchange: &mut Field,
    at: &impl GiveReaction,
    bead: &BeadExchange,
) -> Result<(), RunError> {
    let (f, slip, k) = (bead.force, bead.slip, bead.k);
    tally.lift_skipped += usize::from(f.lift_skipped);
    tally.torque_extrapolated += usize::from(f.torque_extrapolated);
    let reaction = f.on_fluid();
    tally.total += reaction;
    tally.scale += reaction.abs().sum();
    if sub.implicit_drag && slip > 0.0 {
        at.force_and_coefficient(k * bead.v - f.lift, k, accumulated);
    } else {
        at.force(reaction, accumulated);
        if slip > 0.0 {
            let n = crate::fluid_forces::drag::di_felice::drag_exponent(f.re_p, bead.eps)?;
            at.centre().distribute(n * k, &mut exchange.data);
        }
    }
    Ok(())
}

impl Coupled {
    /// Stages 2, 3 and 5 of the blocked path ([`crate::coupling::CouplingPath::Blocked`]),
    /// [`LANES`] beads at a time: the block's stencils, the fluid interpolated to its beads,
    /// its fluid forces at once (vector instructions, the same bits as bead by bead), then
    /// each bead's hand-over to the engine and reaction in bead order.
    #[inline]
    pub(super) fn beads_blocked(
        &mut self,
        sub: &SubStep,
        tally: &mut Tally,
    ) -> Result<(), RunError> {
        let zero_gradient = self.config.particle_boundary == ParticleBoundary::ZeroGradient;
        self.centred.set_voidage(&self.fluid.state.eps);
        if zero_gradient {
            self.centred
                .set_inlet_voidage_zero_gradient(&self.fluid.grid);
        }
        let fluid = self.fluid.config.fluid;
        let d_p = 2.0 * self.radius;
        let mut inputs = FluidForceInputs::default();
        let mut block = self.lattices.new_block();
        let mut centred = [[0.0; LANES]; 4];
        let mut forces = [FluidForce::default(); LANES];
        let mut slip_k = [(0.0, 0.0); LANES];
        let n = self.engine.state().len();
        for start in (0..n).step_by(LANES) {
            let m = (n - start).min(LANES);
            let st = self.engine.state();
            self.lattices
                .fill_block(&st.positions()[start..start + m], &mut block);
            let u_read = if zero_gradient {
                &self.u_view
            } else {
                &self.fluid.state.u
            };
            block.velocity(u_read, &mut inputs.u);
            // ε and ∇×u from one read of the packed centre nodes.
            block.centred4(self.centred.values(), &mut centred);
            for (l, i) in (start..start + m).enumerate() {
                let (v, omega) = (st.velocities()[i], st.spins()[i]);
                inputs.eps[l] = centred[0][l].clamp(f64::MIN_POSITIVE, 1.0);
                for k in 0..3 {
                    inputs.curl_u[k][l] = centred[1 + k][l];
                    inputs.v[k][l] = v[k];
                    inputs.omega[k][l] = omega[k];
                }
            }
            fluid_forces(&self.config.forces, &fluid, d_p, &inputs, m, &mut forces)?;
            // The slips and coefficients of the whole block in one loop apart from the
            // reactions: their square roots and divisions then overlap from bead to bead.
            let lane = |w: &[[f64; LANES]; 3], l: usize| Vec3::new(w[0][l], w[1][l], w[2][l]);
            for l in 0..m {
                slip_k[l] =
                    slip_and_coefficient(lane(&inputs.u, l), lane(&inputs.v, l), forces[l].drag);
            }
            for (l, f) in forces.iter().enumerate().take(m) {
                let i = start + l;
                let u = lane(&inputs.u, l);
                let st = self.engine.state();
                let (x, v) = (st.positions()[i], st.velocities()[i]);
                let bead = BeadExchange {
                    u,
                    v,
                    eps: inputs.eps[l],
                    force: f,
                    slip: slip_k[l].0,
                    k: slip_k[l].1,
                };
                give_reaction(
                    tally,
                    sub,
                    &mut self.accumulated,
                    &mut self.exchange,
                    &(&block, l),
                    &bead,
                )?;
                hand_to_engine(&mut self.engine, sub, &mut tally.explicit_drag, i, x, &bead);
            }
        }
        Ok(())
    }

    /// Stage 2 of the direct path: for each bead in order, its stencils
    /// ([`crate::coupling::SharedStencils::stencils`]) and the fluid read through them (u from
    /// the velocity lattices, ε and ∇×u from the cell centres, as the beads read the fields:
    /// `u_view` and the inlet row's ε as the first row's with the zero-gradient boundary).
    pub(super) fn interpolate_direct(&mut self) -> Vec<BeadFluid> {
        let zero_gradient = self.config.particle_boundary == ParticleBoundary::ZeroGradient;
        let s = &self.fluid.state;
        let eps = if zero_gradient {
            let e = &mut self.eps_view;
            e.clone_from(&s.eps);
            for i in 0..e.dims[0] {
                for k in 0..e.dims[2] {
                    let v = e.at([i, 1, k]);
                    e.set([i, 0, k], v);
                }
            }
            &self.eps_view
        } else {
            &s.eps
        };
        let u_read = if zero_gradient { &self.u_view } else { &s.u };
        let curl = &self.vorticity;
        let st = self.engine.state();
        (st.positions().iter().zip(st.velocities()).zip(st.spins()))
            .map(|((x, v), omega)| {
                let at = self.lattices.stencils(*x);
                BeadFluid {
                    at,
                    bead: BeadInFluid {
                        eps: at.centred(eps).clamp(f64::MIN_POSITIVE, 1.0),
                        u: at.velocity(u_read),
                        curl_u: Vec3::new(
                            at.centred(&curl[0]),
                            at.centred(&curl[1]),
                            at.centred(&curl[2]),
                        ),
                        v: *v,
                        omega: *omega,
                    },
                }
            })
            .collect()
    }

    /// Stage 3 of the direct path: each bead's fluid forces from the sub-models
    /// ([`fluid_force_composed`]), handed to the engine in bead order.
    pub(super) fn fluid_forces_direct(
        &mut self,
        beads: &[BeadFluid],
        sub: &SubStep,
        tally: &mut Tally,
    ) -> Result<Vec<BeadForce>, RunError> {
        let fluid = self.fluid.config.fluid;
        let d_p = 2.0 * self.radius;
        let mut out = Vec::with_capacity(beads.len());
        for (i, b) in beads.iter().enumerate() {
            let f = fluid_force_composed(&self.config.forces, &fluid, d_p, &b.bead)?;
            let slip_k = slip_and_coefficient(b.bead.u, b.bead.v, f.drag);
            let x = self.engine.state().positions()[i];
            let bead = BeadExchange {
                u: b.bead.u,
                v: b.bead.v,
                eps: b.bead.eps,
                force: &f,
                slip: slip_k.0,
                k: slip_k.1,
            };
            hand_to_engine(&mut self.engine, sub, &mut tally.explicit_drag, i, x, &bead);
            out.push(BeadForce {
                f,
                slip: slip_k.0,
                k: slip_k.1,
            });
        }
        Ok(out)
    }

    /// Stage 5 of the direct path, after the engine's step: each bead's reaction given to the
    /// fluid's nodes in bead order, through the stencils and with the velocities of stage 2.
    pub(super) fn reactions_direct(
        &mut self,
        beads: &[BeadFluid],
        forces: &[BeadForce],
        sub: &SubStep,
        tally: &mut Tally,
    ) -> Result<(), RunError> {
        for (b, f) in beads.iter().zip(forces) {
            let bead = BeadExchange {
                u: b.bead.u,
                v: b.bead.v,
                eps: b.bead.eps,
                force: &f.f,
                slip: f.slip,
                k: f.k,
            };
            give_reaction(
                tally,
                sub,
                &mut self.accumulated,
                &mut self.exchange,
                &b.at,
                &bead,
            )?;
        }
        Ok(())
    }
}

/// The fluid as one bead meets it at stage 2 (`magbed oracle stage interpolation`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidAtBead {
    /// ε at the centre, clamped to (0, 1].
    pub voidage: f64,
    /// The interstitial fluid velocity u, m/s.
    pub velocity: Vec3,
    /// The vorticity ∇×u, 1/s.
    pub vorticity: Vec3,
}

impl Coupled {
    /// Stage 1 on the present beads, as a sub-step runs it on the run's path: the voidage of
    /// the fluid cells (ghosts set by [`crate::fluid::boundary::apply_voidage_bc`]) and the
    /// solid volume assigned, m³. `magbed oracle stage voidage` runs it on the direct path.
    pub fn stage_voidage(&mut self) -> Result<(&Field, f64), RunError> {
        let solid = self.update_voidage()?;
        Ok((&self.fluid.state.eps, solid))
    }

    /// Stage 2 of the direct path as the first sub-step of a fluid step runs it: the step's
    /// start on the present fields (the vorticity at the cell centres; the beads' view of
    /// the velocities, whose inlet face reads `u_y/ε` with the present ε, the step's start
    /// voidage), then the voidage `eps` of the sub-step's stage 1 (ghosts set) in its place,
    /// and the fluid read at each bead in order.
    pub fn stage_interpolation(&mut self, eps: &Field) -> Result<Vec<FluidAtBead>, RunError> {
        if eps.dims != self.fluid.state.eps.dims {
            return Err(RunError::FieldShape {
                what: "the stage's voidage".into(),
                found: eps.dims,
                values: eps.data.len(),
                expected: self.fluid.state.eps.dims,
            });
        }
        self.begin_fluid_step();
        self.fluid.state.eps.clone_from(eps);
        Ok(self
            .interpolate_direct()
            .iter()
            .map(|b| FluidAtBead {
                voidage: b.bead.eps,
                velocity: b.bead.u,
                vorticity: b.bead.curl_u,
            })
            .collect())
    }
}

/// One bead's part in stage 5 (`magbed oracle stage reaction`): its fluid forces and the
/// slip they came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReactionInput {
    /// Where the bead is, m.
    pub position: Vec3,
    /// Its drag, N.
    pub drag: Vec3,
    /// Its lift, N.
    pub lift: Vec3,
    /// The fluid velocity u at it, m/s.
    pub fluid_velocity: Vec3,
    /// Its velocity v, m/s.
    pub velocity: Vec3,
    /// ε at it.
    pub voidage: f64,
}

impl Coupled {
    /// Stage 5 of the direct path for one sub-step, and the hand-over to the fluid's
    /// equations: each bead's reaction `−(drag + lift)` given to the nodes around it in bead
    /// order (with the implicit drag `K v − F_L` and `K = |F_D|/|u − v|`), then the sum
    /// divided by `DTRATIO` and, with the zero-gradient boundary, the ghosts' shares folded
    /// onto the nodes they read: the fluid's particle force (`fluid.state.force`, N) and
    /// implicit drag coefficients (`fluid.state.drag`, kg/s). The beads are placed at the
    /// inputs' positions first.
    pub fn stage_reaction(&mut self, beads: &[ReactionInput]) -> Result<(), RunError> {
        let x: Vec<Vec3> = beads.iter().map(|b| b.position).collect();
        self.engine.set_positions(&x)?;
        self.begin_fluid_step();
        let sub = SubStep {
            implicit_drag: self.config.implicit_drag,
            implicit_particles: false,
            dt_over_m: 0.0,
        };
        let fluid = self.fluid.config.fluid;
        let d_p = 2.0 * self.radius;
        let factor = self.config.forces.drag_factor;
        let mut tally = Tally::default();
        for b in beads {
            let at = self.lattices.stencils(b.position);
            // Re_p as stage 3 has it, for the linearised exchange this stage also records.
            let re_p = crate::fluid_forces::drag::drag_force(
                &fluid,
                d_p,
                b.voidage,
                b.fluid_velocity,
                b.velocity,
                factor,
            )?
            .re_p;
            let f = FluidForce {
                drag: b.drag,
                lift: b.lift,
                re_p,
                ..FluidForce::default()
            };
            let slip_k = slip_and_coefficient(b.fluid_velocity, b.velocity, b.drag);
            let bead = BeadExchange {
                u: b.fluid_velocity,
                v: b.velocity,
                eps: b.voidage,
                force: &f,
                slip: slip_k.0,
                k: slip_k.1,
            };
            give_reaction(
                &mut tally,
                &sub,
                &mut self.accumulated,
                &mut self.exchange,
                &at,
                &bead,
            )?;
        }
        self.reaction_to_fluid();
        Ok(())
    }
}
