//! Method of manufactured solutions for the full discrete system (Tables 4.1–4.4,
//! Eq. 4.2-14, Eq. 4.2-19) against the continuous equations 2.1-1 … 2.1-13.
//!
//! ## Manufactured fields (box a × H × b = 20 × 20 × 10 mm)
//! ```text
//! X = sin²(πx/a), Y = sin²(πy/H) cos(πy/(2H)), Z = sin(πz/b),  ψ = A X Y Z
//! (Y ~ y² at the inlet and ~ (H − y)³ at the top)
//! X₁ = sin(πx/a), Z₂ = sin²(πz/b),  χ = A X₁ Y Z₂
//! εu = ∇×(0, 0, ψ) + ∇×(χ, 0, 0):
//! εu_x = ∂ψ/∂y = A X Y' Z,  εu_y = −∂ψ/∂x + ∂χ/∂z = −A X' Y Z + A X₁ Y Z₂',
//! εu_z = −∂χ/∂y = −A X₁ Y' Z₂
//! ε = 1 − 0.3 Y (1 + 0.3 cos(πx/a) cos(πz/b))
//! P = P_A cos(πx/a) cos(πy/(2H)) (1 + 0.5 cos(πz/b))
//! ```
//! εu is a curl, so `∇·(εu) = 0`: continuity Eq. 2.1-1 (expanded, Eq. 2.1-2) holds with
//! steady ε. All three components are non-zero, so every cross viscous term of
//! Tables 4.1–4.3 is exercised — including `∂u_z/∂y` of τ_yz (Eq. 2.1-13 read with K-1).
//! The fields meet the solver's boundary conditions: u = 0 on every wall, the inlet and
//! the outlet (X, Y, Z₂ vanish with their first derivatives, X₁ and Z vanish on their
//! walls), `∂u_y/∂y = 0` at the top, `∂ε/∂n = 0` on walls and top and ε = 1 at the inlet
//! (the ghost values the solver sets). The outlet row's pressure is set to the exact P at its centres.
//!
//! ## Source (derivation)
//! Eq. 2.1-3 (components Eq. 2.1-4, 2.1-5, 2.1-6) with `τ = −μ(∇u + ∇uᵀ)` (Eq. 2.1-7,
//! components Eq. 2.1-8 … 2.1-13) and gravity 0 leaves, for component d,
//! ```text
//! s_d = ρ ∂(εu_d)/∂t + ρ Σ_a ∂_a(ε u_a u_d) + φ ∂_d P − μ Σ_a ∂_a[ε(∂_a u_d + ∂_d u_a)]
//!     = ρ ∂(εu_d)/∂t + ρ Σ_a ∂_a(ε u_a u_d) + φ ∂_d P
//!       − μ Σ_a [∂_a ε (∂_a u_d + ∂_d u_a) + ε (∂_a² u_d + ∂_a ∂_d u_a)]
//! ```
//! (φ = ε, thesis form, K-3) which the solver receives as the particle force
//! `F_d = s_d(node) ΔV` of its CV (midpoint rule, second order). The derivatives of the
//! closed forms are evaluated exactly (to round-off) by second-order forward-mode
//! automatic differentiation (`D2` below: value, gradient, Hessian) — an analytic
//! derivative, not a difference quotient.
//!
//! ## Expected orders
//! Steady (marched to steady state): the viscous and pressure terms are second-order
//! central on the uniform grid, the face interpolations second order, mirrored no-slip
//! second order globally; the first-order upwind advection adds an O(h) error scaled by the
//! cell Péclet number `ρUh/μ ≤ 0.01` here, negligible against the O(h²) terms on these
//! grids. Expected observed order ≈ 2 for velocity and pressure.
//! Transient (`εu × T(t)`, `T = 1 + 0.5 sin(2πt/T_T)`, P steady, the source at the new time
//! level): implicit Euler is first order in Δt; on a fixed grid the differences of the
//! solutions with Δt, Δt/2, Δt/4 isolate the time error, expected order 1; refined in space
//! and time together with Δt ∝ h² (ignored test, release), expected order 2.

use magbed::fluid::sor::SorSettings;
use magbed::fluid::{Field, FluidConfig, FluidSolver, FluidState, Formulation, Grid, Inlet};
use magbed::properties::Fluid;
use std::f64::consts::PI;

/// Second-order forward-mode dual number in three variables.
#[derive(Clone, Copy, Debug)]
struct D2 {
    v: f64,
    g: [f64; 3],
    h: [[f64; 3]; 3],
}

impl D2 {
    fn c(v: f64) -> D2 {
        D2 {
            v,
            g: [0.0; 3],
            h: [[0.0; 3]; 3],
        }
    }
    fn var(i: usize, x: f64) -> D2 {
        let mut d = D2::c(x);
        d.g[i] = 1.0;
        d
    }
    /// f(self) for a scalar f with derivatives f0, f1, f2 at self.v (chain rule).
    fn chain(self, f0: f64, f1: f64, f2: f64) -> D2 {
        let mut r = D2::c(f0);
        for i in 0..3 {
            r.g[i] = f1 * self.g[i];
            for j in 0..3 {
                r.h[i][j] = f1 * self.h[i][j] + f2 * self.g[i] * self.g[j];
            }
        }
        r
    }
    fn sin(self) -> D2 {
        self.chain(self.v.sin(), self.v.cos(), -self.v.sin())
    }
    fn cos(self) -> D2 {
        self.chain(self.v.cos(), -self.v.sin(), -self.v.cos())
    }
    fn recip(self) -> D2 {
        let x = self.v;
        self.chain(1.0 / x, -1.0 / (x * x), 2.0 / (x * x * x))
    }
    fn scale(self, k: f64) -> D2 {
        let mut r = self;
        r.v *= k;
        for i in 0..3 {
            r.g[i] *= k;
            for j in 0..3 {
                r.h[i][j] *= k;
            }
        }
        r
    }
}

impl std::ops::Add for D2 {
    type Output = D2;
    fn add(self, o: D2) -> D2 {
        let mut r = self;
        r.v += o.v;
        for i in 0..3 {
            r.g[i] += o.g[i];
            for j in 0..3 {
                r.h[i][j] += o.h[i][j];
            }
        }
        r
    }
}

impl std::ops::Mul for D2 {
    type Output = D2;
    fn mul(self, o: D2) -> D2 {
        let mut r = D2::c(self.v * o.v);
        for i in 0..3 {
            r.g[i] = self.v * o.g[i] + o.v * self.g[i];
            for j in 0..3 {
                r.h[i][j] = self.v * o.h[i][j]
                    + o.v * self.h[i][j]
                    + self.g[i] * o.g[j]
                    + o.g[i] * self.g[j];
            }
        }
        r
    }
}

const LA: f64 = 0.02;
const LH: f64 = 0.02;
const LB: f64 = 0.01;
const RHO: f64 = 997.0;
const MU: f64 = 0.05;
const U: f64 = 1e-4; // velocity scale: cell Péclet ρUh/μ ≤ 0.01
const AMP: f64 = U * LH / PI; // ψ amplitude A
const P_A: f64 = 5e-4; // pressure scale, ≈ μU/L

const T_T: f64 = 0.2; // period of the transient factor

struct Fields {
    eps: D2,
    u: [D2; 3],
    p: D2,
}

fn fields(x: [f64; 3]) -> Fields {
    let (vx, vy, vz) = (D2::var(0, x[0]), D2::var(1, x[1]), D2::var(2, x[2]));
    let sx = vx.scale(PI / LA).sin();
    // Y = S² C with S = sin(πy/H), C = cos(πy/(2H)): Y ~ y² at the inlet, ~ (H − y)³ at
    // the top; Y' = 2 S S' C + S² C'.
    let sy = vy.scale(PI / LH).sin();
    let cy = vy.scale(PI / (2.0 * LH)).cos();
    let xx = sx * sx;
    let yy = sy * sy * cy;
    let xp = vx.scale(2.0 * PI / LA).sin().scale(PI / LA);
    let yp = (sy * vy.scale(PI / LH).cos() * cy).scale(2.0 * PI / LH)
        + (sy * sy * vy.scale(PI / (2.0 * LH)).sin()).scale(-PI / (2.0 * LH));
    let zz = vz.scale(PI / LB).sin();
    let cxz = vx.scale(PI / LA).cos() * vz.scale(PI / LB).cos();
    let eps = D2::c(1.0) + (yy * (D2::c(1.0) + cxz.scale(0.3))).scale(-0.3);
    let inv = eps.recip();
    // Second potential χ = A X₁ Y Z₂ with X₁ = sin(πx/a), Z₂ = sin²(πz/b):
    // ∇×(χ, 0, 0) = (0, ∂χ/∂z, −∂χ/∂y) adds u_y and a non-zero u_z.
    let x1 = vx.scale(PI / LA).sin();
    let z2 = zz * zz;
    let z2p = vz.scale(2.0 * PI / LB).sin().scale(PI / LB);
    let ex = (xx * yp * zz).scale(AMP);
    let ey = (xp * yy * zz).scale(-AMP) + (x1 * yy * z2p).scale(AMP);
    let ez = (x1 * yp * z2).scale(-AMP);
    let p = (vx.scale(PI / LA).cos()
        * vy.scale(PI / (2.0 * LH)).cos()
        * (D2::c(1.0) + vz.scale(PI / LB).cos().scale(0.5)))
    .scale(P_A);
    Fields {
        eps,
        u: [ex * inv, ey * inv, ez * inv],
        p,
    }
}

fn t_factor(t: f64) -> (f64, f64) {
    let w = 2.0 * PI / T_T;
    (1.0 + 0.5 * (w * t).sin(), 0.5 * w * (w * t).cos())
}

/// The source density s_d at x for the velocity factor T (and its rate T').
fn source(d: usize, x: [f64; 3], t: f64, transient: bool) -> f64 {
    let f = fields(x);
    let (tf, dtf) = if transient { t_factor(t) } else { (1.0, 0.0) };
    let mut s = RHO * dtf * (f.eps * f.u[d]).v + f.eps.v * f.p.g[d];
    for a in 0..3 {
        let q = f.eps * f.u[a] * f.u[d];
        s += RHO * tf * tf * q.g[a];
        let visc =
            f.eps.g[a] * (f.u[d].g[a] + f.u[a].g[d]) + f.eps.v * (f.u[d].h[a][a] + f.u[a].h[d][a]);
        s -= MU * tf * visc;
    }
    s
}

fn set_sources(s: &mut FluidSolver, t: f64, transient: bool) {
    let g = s.grid;
    for d in 0..3 {
        s.state.force[d] = Field::from_fn(g.face_dims(d), |n| {
            source(d, g.velocity_node_position(d, n), t, transient) * g.volume()
        });
    }
}

fn exact_u(g: &Grid, d: usize, n: [usize; 3], tf: f64) -> f64 {
    tf * fields(g.velocity_node_position(d, n)).u[d].v
}

fn setup(cells: [usize; 3]) -> FluidSolver {
    let g = Grid::with_extent(cells, [LA, LH, LB]).unwrap();
    let mut cfg = FluidConfig::thesis();
    cfg.fluid = Fluid {
        rho_f: RHO,
        mu_f: MU,
    };
    cfg.gravity = [0.0; 3];
    cfg.formulation = Formulation::Thesis;
    // Per-solve reductions 10⁻⁶ (momentum) and 10⁻⁴ (P'): the time march (steady) or the
    // outer passes (transient) converge the coupled system; the absolute floors sit at
    // round-off of forces ~10⁻¹⁰ N and fluxes ~10⁻⁹ m³/s. RELAXP 0.3 as in
    // `poiseuille_channel` (0.7 grows a slow SIMPLE oscillation at these large steps).
    let mut sm = SorSettings::tight(1.0, 1e-6, 2000);
    sm.tol_abs = 1e-19;
    let mut sp = SorSettings::tight(1.85, 1e-4, 5000);
    sp.tol_abs = 1e-21;
    cfg.sor_momentum = [sm; 3];
    cfg.sor_pressure = sp;
    cfg.relax_p = 0.3;
    let mut st = FluidState::at_rest(&g, 0.0, |x| fields(x).eps.v);
    st.p = Field::from_fn(g.cell_dims(), |c| fields(g.cell_position(c)).p.v);
    for d in 0..3 {
        st.u[d] = Field::from_fn(g.face_dims(d), |n| exact_u(&g, d, n, 1.0));
    }
    let p = st.p.clone();
    let mut s = FluidSolver::new(g, cfg, Inlet::uniform(&g, 0.0), st).unwrap();
    // The outlet row carries the exact pressure (new() wrote P0 there).
    s.state.p = p;
    s
}

struct Errors {
    u: f64,
    p: f64,
}

fn errors(s: &FluidSolver, tf: f64) -> Errors {
    let g = s.grid;
    let mut eu = 0.0_f64;
    for d in 0..3 {
        let (lo, hi) = g.velocity_box(d);
        magbed::fluid::grid::for_each_in_box(lo, hi, |n| {
            let e = (s.state.u[d].at(n) - exact_u(&g, d, n, tf)) / U;
            eu = eu.max(e.abs());
        });
    }
    let mut ep = 0.0_f64;
    let (lo, hi) = g.pressure_box();
    magbed::fluid::grid::for_each_in_box(lo, hi, |c| {
        let e = (s.state.p.at(c) - fields(g.cell_position(c)).p.v) / P_A;
        ep = ep.max(e.abs());
    });
    Errors { u: eu, p: ep }
}

fn steady(cells: [usize; 3]) -> Errors {
    let mut s = setup(cells);
    set_sources(&mut s, 0.0, false);
    let dmin = s.grid.spacing.iter().cloned().fold(f64::INFINITY, f64::min);
    s.config.dt = 0.4 * RHO * dmin * dmin / MU;
    let mut steps = 0;
    loop {
        let before = s.state.u.clone();
        s.step().unwrap();
        steps += 1;
        let mut change = 0.0_f64;
        for (old, new) in before.iter().zip(&s.state.u) {
            for (a, b) in old.data.iter().zip(&new.data) {
                change = change.max((a - b).abs());
            }
        }
        // Steady when a step changes u by < 10⁻⁷ U: the remaining transient is then
        // ~10⁻⁶ U, far below the discretisation errors (≥ 10⁻² U) being measured.
        if change < 1e-7 * U || steps >= 600 {
            break;
        }
    }
    assert!(steps < 600, "no steady state");
    errors(&s, 1.0)
}

/// The transient run on the 8 × 8 × 4 grid to t_end = T_T/4 in `n` implicit-Euler steps, each
/// converged by outer SIMPLE passes; returns the fields at t_end.
fn transient(n: usize) -> FluidSolver {
    transient_on([4, 4, 2], n)
}

fn transient_on(cells: [usize; 3], n: usize) -> FluidSolver {
    let mut s = setup(cells);
    let t_end = 0.25 * T_T;
    s.config.dt = t_end / n as f64;
    s.config.max_passes = 200;
    s.config.tol_mass = 1e-19;
    for _ in 0..n {
        let t_new = s.next_time();
        set_sources(&mut s, t_new, true);
        let r = s.step().unwrap();
        assert!(r.converged, "outer passes did not converge");
    }
    s
}

fn max_diff(a: &FluidSolver, b: &FluidSolver) -> (f64, f64) {
    let g = a.grid;
    let mut du = 0.0_f64;
    for d in 0..3 {
        let (lo, hi) = g.velocity_box(d);
        magbed::fluid::grid::for_each_in_box(lo, hi, |n| {
            du = du.max((a.state.u[d].at(n) - b.state.u[d].at(n)).abs() / U);
        });
    }
    let mut dp = 0.0_f64;
    let (lo, hi) = g.pressure_box();
    magbed::fluid::grid::for_each_in_box(lo, hi, |c| {
        dp = dp.max((a.state.p.at(c) - b.state.p.at(c)).abs() / P_A);
    });
    (du, dp)
}

/// Steady form on 4×4×2, 8×8×4, 16×16×8: expected order 2. Measured orders: velocity 2.80
/// then 1.70, pressure 2.37 then 1.82 — the coarse grids (2–4 cells across the depth, where
/// u_z ∝ sin²(πz/b)) are pre-asymptotic, as in `poiseuille_channel`; the ignored four-grid
/// test below reaches 1.97 / 1.85. Asserted: coarse pair > 1.3, finer pair in (1.6, 2.3)
/// for both; a first-order inconsistency (a missing ε, a wrong face area, a wrong cross
/// term) gives ≤ 1.1 or no convergence at all.
#[test]
fn steady_order_of_velocity_and_pressure() {
    let e: Vec<Errors> = [[4, 4, 2], [8, 8, 4], [16, 16, 8]]
        .iter()
        .map(|&c| steady(c))
        .collect();
    let ord = |a: f64, b: f64| (a / b).log2();
    let (pu1, pu2) = (ord(e[0].u, e[1].u), ord(e[1].u, e[2].u));
    let (pp1, pp2) = (ord(e[0].p, e[1].p), ord(e[1].p, e[2].p));
    assert!(
        pu1 > 1.3 && pu2 > 1.6 && pu2 < 2.3,
        "velocity orders {pu1}, {pu2}"
    );
    assert!(
        pp1 > 1.3 && pp2 > 1.6 && pp2 < 2.3,
        "pressure orders {pp1}, {pp2}"
    );
}

/// Transient form on the 4×4×2 grid to t = T_T/4 with 4, 8 and 16 implicit-Euler steps
/// (each converged by outer SIMPLE passes): the spatial error is the same in all three, so
/// the differences of successive solutions isolate the time error; expected order 1
/// (implicit Euler). Measured 0.999 (velocity) and 1.010 (pressure); asserted in (0.9, 1.1) —
/// the O(Δt²) remainder changes the ratio by a few per cent at these steps.
#[test]
fn transient_order_in_time_is_one() {
    let runs: Vec<FluidSolver> = [4, 8, 16].iter().map(|&n| transient(n)).collect();
    let d1 = max_diff(&runs[0], &runs[1]);
    let d2 = max_diff(&runs[1], &runs[2]);
    let (pu, pp) = ((d1.0 / d2.0).log2(), (d1.1 / d2.1).log2());
    assert!(pu > 0.9 && pu < 1.1, "velocity order in time {pu}");
    assert!(pp > 0.9 && pp < 1.1, "pressure order in time {pp}");
}

/// The asymptotic check with a fourth grid, 32×32×16 (`cargo test --release --test
/// manufactured_solution -- --ignored`, ~30 s in release): measured errors 1.60, 0.231,
/// 0.0711, 0.0181 (velocity, of U) and 2.81, 0.544, 0.154, 0.0427 (pressure, of P_A); orders
/// on the finest pair 1.97 and 1.85, asserted in (1.8, 2.2).
#[test]
#[ignore]
fn four_grids_reach_second_order() {
    let e: Vec<Errors> = [[4, 4, 2], [8, 8, 4], [16, 16, 8], [32, 32, 16]]
        .iter()
        .map(|&c| steady(c))
        .collect();
    let pu = (e[2].u / e[3].u).log2();
    let pp = (e[2].p / e[3].p).log2();
    assert!(pu > 1.8 && pu < 2.2, "velocity order {pu}");
    assert!(pp > 1.8 && pp < 2.2, "pressure order {pp}");
}

/// Transient form refined in space and time together, Δt ∝ h² (4×4×2 with 2 steps, 8×8×4
/// with 8, 16×16×8 with 32, to t = T_T/4), errors against the exact fields at t = T_T/4:
/// the O(Δt) Euler error then scales like h², expected order 2. Measured errors 0.581,
/// 0.165, 0.0435 (velocity, of U) and 4.67, 1.25, 0.358 (pressure, of P_A): orders 1.82,
/// 1.92 and 1.90, 1.81; the finer pair is asserted in (1.7, 2.3). Run with
/// `cargo test --release --test manufactured_solution -- --ignored` (~5 s in release; too
/// slow for the debug suite).
#[test]
#[ignore]
fn transient_space_time_order_is_two() {
    let runs: Vec<Errors> = [([4, 4, 2], 2), ([8, 8, 4], 8), ([16, 16, 8], 32)]
        .iter()
        .map(|&(c, n)| errors(&transient_on(c, n), t_factor(0.25 * T_T).0))
        .collect();
    let pu = (runs[1].u / runs[2].u).log2();
    let pp = (runs[1].p / runs[2].p).log2();
    assert!(pu > 1.7 && pu < 2.3, "velocity order {pu}");
    assert!(pp > 1.7 && pp < 2.3, "pressure order {pp}");
}
