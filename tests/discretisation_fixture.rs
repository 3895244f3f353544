//! Discretisation fixture: the assembled coefficients of Tables 4.1, 4.2, 4.3 and 4.4 on a
//! 3 × 4 × 3 grid with unequal spacings (Δx = 10 mm, Δy = 20 mm, Δz = 15 mm), a given
//! non-uniform ε (and a different ε of the previous step), velocities of both signs, a
//! pressure field, gravity with three components and particle forces.
//!
//! Measured: (1) an insta snapshot of `a_P, a_W … a_F, b` of every unknown of every
//! equation (x-, y-, z-momentum after the boundary folding, pressure correction); (2) one
//! interior node of each equation recomputed here by hand, straight from the table
//! formulas of `EQUATIONS.md` §1 with the raw array values (face values by the arithmetic
//! means the README lists), which anchors the snapshot to the thesis and not only to
//! itself; (3) the K-3 consistent form differs from the thesis form exactly by
//! `(1 − ε_P)[(P_w − P_e)ΔyΔz + ρf g_x ΔV]` in b; (4) K-2: the transient voidage term of
//! Table 4.4's b (Eq. 4.2-19) carries ΔV.
//!
//! The hand checks cover every stress component of Eq. 2.1-7: Table 4.1 (Eq. 2.1-4) the
//! normal τ_xx (Eq. 2.1-8, factor 2) and the cross terms of τ_xy (Eq. 2.1-11) and τ_xz
//! (Eq. 2.1-12); Table 4.2 (Eq. 2.1-5) τ_yy (Eq. 2.1-9), τ_xy and τ_yz (Eq. 2.1-13); Table 4.3
//! (Eq. 2.1-6) τ_zz (Eq. 2.1-10), τ_xz and τ_yz. K-1: the u_z corner difference of Table 4.2
//! (`u_z,nf − u_z,sf`, i.e. ∂u_z/∂y) is the reading of Eq. 2.1-13 with `∂u_z/∂y` in place of
//! the printed `∂u_z/∂u_y`; the hand value uses ∂u_z/∂y, so the snapshot pins K-1.
//!
//! The fixture itself is `magbed::fluid::fixture` (closed forms of the node indices). To
//! print the coefficients of any fixture node: `cargo run --example fluid_coefficients -- y 2 2 2`
//! (equation x, y, z or p, then the array index i j k; `--consistent` for the K-3 option),
//! or `cargo test --test discretisation_fixture print_fixture -- --ignored --nocapture` for
//! all of them, or read `tests/snapshots/discretisation_fixture__*.snap`.
//!
//! Tolerance of the hand checks: both sides sum at most ~20 products of ≤ 5 factors, each
//! rounded once, in different orders; the difference is bounded by ~100 ε_mach times the
//! sum of the magnitudes of the terms, so we assert `|code − hand| ≤ 1e-13 · S` with S the
//! largest magnitude among that node's coefficients and the terms of b.

use magbed::fluid::FluidSolver;
use magbed::fluid::Formulation;
use magbed::fluid::fixture::{
    DT, GRAVITY as GV, MU, RHO, SPACING, fixture_coefficients, fixture_solver,
    fixture_u_old as u_old,
};
use magbed::fluid::momentum::{CoefficientRow, Coefficients};

const DX: f64 = SPACING[0];
const DY: f64 = SPACING[1];
const DZ: f64 = SPACING[2];

fn fixture(form: Formulation) -> FluidSolver {
    fixture_solver(form).unwrap()
}

fn assemble(s: &FluidSolver) -> ([Coefficients; 3], Coefficients) {
    fixture_coefficients(s.config.formulation).unwrap()
}

fn mx(a: f64) -> f64 {
    a.max(0.0)
}

fn close(name: &str, code: f64, hand: f64, scale: f64) {
    let tol = 1e-13 * scale;
    assert!(
        (code - hand).abs() <= tol,
        "{name}: code {code:e} vs hand {hand:e} (|Δ| = {:e} > {tol:e})",
        (code - hand).abs()
    );
}

fn check_row(eq: &str, r: &CoefficientRow, hand: [f64; 8], b_terms: &[f64]) {
    let mut scale = hand.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for t in b_terms {
        scale = scale.max(t.abs());
    }
    let code = [r.a_p, r.a_w, r.a_e, r.a_s, r.a_n, r.a_b, r.a_f, r.b];
    for (q, name) in ["a_P", "a_W", "a_E", "a_S", "a_N", "a_B", "a_F", "b"]
        .iter()
        .enumerate()
    {
        close(&format!("{eq} {name}"), code[q], hand[q], scale);
    }
}

/// Table 4.1 at the x-face node (i = 1, j = 2, k = 2): between cells 1 and 2, W neighbour on
/// the wall face (kept, value 0), all other neighbours interior (no folding).
#[test]
fn x_momentum_by_hand_table_4_1() {
    let s = fixture(Formulation::Thesis);
    let (mom, _) = assemble(&s);
    let st = &s.state;
    let e = |i, j, k| st.eps.at([i, j, k]);
    let eo = |i, j, k| st.eps_old.at([i, j, k]);
    let ux = |i, j, k| st.u[0].at([i, j, k]);
    let uy = |i, j, k| st.u[1].at([i, j, k]);
    let uz = |i, j, k| st.u[2].at([i, j, k]);
    let p = |i, j, k| st.p.at([i, j, k]);
    let (ayz, axz, axy, dv) = (DY * DZ, DX * DZ, DX * DY, DX * DY * DZ);
    // Face values of the x-CV around u_x(1,2,2).
    let (eps_w, eps_e) = (e(1, 2, 2), e(2, 2, 2));
    let eps_s = 0.25 * (e(1, 1, 2) + e(2, 1, 2) + e(1, 2, 2) + e(2, 2, 2));
    let eps_n = 0.25 * (e(1, 2, 2) + e(2, 2, 2) + e(1, 3, 2) + e(2, 3, 2));
    let eps_b = 0.25 * (e(1, 2, 1) + e(2, 2, 1) + e(1, 2, 2) + e(2, 2, 2));
    let eps_f = 0.25 * (e(1, 2, 2) + e(2, 2, 2) + e(1, 2, 3) + e(2, 2, 3));
    let uxw = 0.5 * (ux(0, 2, 2) + ux(1, 2, 2));
    let uxe = 0.5 * (ux(1, 2, 2) + ux(2, 2, 2));
    let uys = 0.5 * (uy(1, 1, 2) + uy(2, 1, 2));
    let uyn = 0.5 * (uy(1, 2, 2) + uy(2, 2, 2));
    let uzb = 0.5 * (uz(1, 2, 1) + uz(2, 2, 1));
    let uzf = 0.5 * (uz(1, 2, 2) + uz(2, 2, 2));
    let a_w = RHO * mx(eps_w * uxw) * ayz + 2.0 * MU * eps_w * ayz / DX;
    let a_e = RHO * mx(-eps_e * uxe) * ayz + 2.0 * MU * eps_e * ayz / DX;
    let a_s = RHO * mx(eps_s * uys) * axz + MU * eps_s * axz / DY;
    let a_n = RHO * mx(-eps_n * uyn) * axz + MU * eps_n * axz / DY;
    let a_b = RHO * mx(eps_b * uzb) * axy + MU * eps_b * axy / DZ;
    let a_f = RHO * mx(-eps_f * uzf) * axy + MU * eps_f * axy / DZ;
    let eps_p = 0.5 * (e(1, 2, 2) + e(2, 2, 2));
    let eps_p_old = 0.5 * (eo(1, 2, 2) + eo(2, 2, 2));
    let a_p = a_w
        + a_e
        + a_s
        + a_n
        + a_b
        + a_f
        + RHO * eps_p * dv / DT
        + RHO
            * ((eps_e * uxe - eps_w * uxw) * ayz
                + (eps_n * uyn - eps_s * uys) * axz
                + (eps_f * uzf - eps_b * uzb) * axy);
    let t = [
        RHO * eps_p_old * u_old(0, [1, 2, 2]) * dv / DT,
        eps_p * (p(1, 2, 2) - p(2, 2, 2)) * ayz,
        MU * (eps_n * (uy(2, 2, 2) - uy(1, 2, 2)) - eps_s * (uy(2, 1, 2) - uy(1, 1, 2))) * DZ,
        MU * (eps_f * (uz(2, 2, 2) - uz(1, 2, 2)) - eps_b * (uz(2, 2, 1) - uz(1, 2, 1))) * DY,
        eps_p * RHO * GV[0] * dv,
        st.force[0].at([1, 2, 2]),
    ];
    let b: f64 = t.iter().sum();
    check_row(
        "Table 4.1",
        &mom[0].row([1, 2, 2]),
        [a_p, a_w, a_e, a_s, a_n, a_b, a_f, b],
        &t,
    );
}

/// Table 4.2 at the y-face node (i = 2, j = 2, k = 2): between cells (2,2,2) and (2,3,2);
/// factor 2 on S/N, pressure `ε_P (P_s − P_n) ΔxΔz`, cross terms in u_x and u_z.
#[test]
fn y_momentum_by_hand_table_4_2() {
    let s = fixture(Formulation::Thesis);
    let (mom, _) = assemble(&s);
    let st = &s.state;
    let e = |i, j, k| st.eps.at([i, j, k]);
    let eo = |i, j, k| st.eps_old.at([i, j, k]);
    let ux = |i, j, k| st.u[0].at([i, j, k]);
    let uy = |i, j, k| st.u[1].at([i, j, k]);
    let uz = |i, j, k| st.u[2].at([i, j, k]);
    let p = |i, j, k| st.p.at([i, j, k]);
    let (ayz, axz, axy, dv) = (DY * DZ, DX * DZ, DX * DY, DX * DY * DZ);
    let (eps_s, eps_n) = (e(2, 2, 2), e(2, 3, 2));
    let eps_w = 0.25 * (e(1, 2, 2) + e(2, 2, 2) + e(1, 3, 2) + e(2, 3, 2));
    let eps_e = 0.25 * (e(2, 2, 2) + e(3, 2, 2) + e(2, 3, 2) + e(3, 3, 2));
    let eps_b = 0.25 * (e(2, 2, 1) + e(2, 3, 1) + e(2, 2, 2) + e(2, 3, 2));
    let eps_f = 0.25 * (e(2, 2, 2) + e(2, 3, 2) + e(2, 2, 3) + e(2, 3, 3));
    let uys = 0.5 * (uy(2, 1, 2) + uy(2, 2, 2));
    let uyn = 0.5 * (uy(2, 2, 2) + uy(2, 3, 2));
    let uxw = 0.5 * (ux(1, 2, 2) + ux(1, 3, 2));
    let uxe = 0.5 * (ux(2, 2, 2) + ux(2, 3, 2));
    let uzb = 0.5 * (uz(2, 2, 1) + uz(2, 3, 1));
    let uzf = 0.5 * (uz(2, 2, 2) + uz(2, 3, 2));
    let a_w = RHO * mx(eps_w * uxw) * ayz + MU * eps_w * ayz / DX;
    let a_e = RHO * mx(-eps_e * uxe) * ayz + MU * eps_e * ayz / DX;
    let a_s = RHO * mx(eps_s * uys) * axz + 2.0 * MU * eps_s * axz / DY;
    let a_n = RHO * mx(-eps_n * uyn) * axz + 2.0 * MU * eps_n * axz / DY;
    let a_b = RHO * mx(eps_b * uzb) * axy + MU * eps_b * axy / DZ;
    let a_f = RHO * mx(-eps_f * uzf) * axy + MU * eps_f * axy / DZ;
    let eps_p = 0.5 * (e(2, 2, 2) + e(2, 3, 2));
    let eps_p_old = 0.5 * (eo(2, 2, 2) + eo(2, 3, 2));
    let a_p = a_w
        + a_e
        + a_s
        + a_n
        + a_b
        + a_f
        + RHO * eps_p * dv / DT
        + RHO
            * ((eps_e * uxe - eps_w * uxw) * ayz
                + (eps_n * uyn - eps_s * uys) * axz
                + (eps_f * uzf - eps_b * uzb) * axy);
    // u_x,ne = u_x on the east face in the north cell, etc.
    let t = [
        RHO * eps_p_old * u_old(1, [2, 2, 2]) * dv / DT,
        eps_p * (p(2, 2, 2) - p(2, 3, 2)) * axz,
        MU * (eps_e * (ux(2, 3, 2) - ux(2, 2, 2)) - eps_w * (ux(1, 3, 2) - ux(1, 2, 2))) * DZ,
        MU * (eps_f * (uz(2, 3, 2) - uz(2, 2, 2)) - eps_b * (uz(2, 3, 1) - uz(2, 2, 1))) * DX,
        eps_p * RHO * GV[1] * dv,
        st.force[1].at([2, 2, 2]),
    ];
    let b: f64 = t.iter().sum();
    check_row(
        "Table 4.2",
        &mom[1].row([2, 2, 2]),
        [a_p, a_w, a_e, a_s, a_n, a_b, a_f, b],
        &t,
    );
}

/// Table 4.3 at the z-face node (i = 2, j = 2, k = 1): between cells (2,2,1) and (2,2,2);
/// factor 2 on B/F (the B neighbour is the wall face, kept with value 0).
#[test]
fn z_momentum_by_hand_table_4_3() {
    let s = fixture(Formulation::Thesis);
    let (mom, _) = assemble(&s);
    let st = &s.state;
    let e = |i, j, k| st.eps.at([i, j, k]);
    let eo = |i, j, k| st.eps_old.at([i, j, k]);
    let ux = |i, j, k| st.u[0].at([i, j, k]);
    let uy = |i, j, k| st.u[1].at([i, j, k]);
    let uz = |i, j, k| st.u[2].at([i, j, k]);
    let p = |i, j, k| st.p.at([i, j, k]);
    let (ayz, axz, axy, dv) = (DY * DZ, DX * DZ, DX * DY, DX * DY * DZ);
    let (eps_b, eps_f) = (e(2, 2, 1), e(2, 2, 2));
    let eps_w = 0.25 * (e(1, 2, 1) + e(2, 2, 1) + e(1, 2, 2) + e(2, 2, 2));
    let eps_e = 0.25 * (e(2, 2, 1) + e(3, 2, 1) + e(2, 2, 2) + e(3, 2, 2));
    let eps_s = 0.25 * (e(2, 1, 1) + e(2, 2, 1) + e(2, 1, 2) + e(2, 2, 2));
    let eps_n = 0.25 * (e(2, 2, 1) + e(2, 3, 1) + e(2, 2, 2) + e(2, 3, 2));
    let uzb = 0.5 * (uz(2, 2, 0) + uz(2, 2, 1));
    let uzf = 0.5 * (uz(2, 2, 1) + uz(2, 2, 2));
    let uxw = 0.5 * (ux(1, 2, 1) + ux(1, 2, 2));
    let uxe = 0.5 * (ux(2, 2, 1) + ux(2, 2, 2));
    let uys = 0.5 * (uy(2, 1, 1) + uy(2, 1, 2));
    let uyn = 0.5 * (uy(2, 2, 1) + uy(2, 2, 2));
    let a_w = RHO * mx(eps_w * uxw) * ayz + MU * eps_w * ayz / DX;
    let a_e = RHO * mx(-eps_e * uxe) * ayz + MU * eps_e * ayz / DX;
    let a_s = RHO * mx(eps_s * uys) * axz + MU * eps_s * axz / DY;
    let a_n = RHO * mx(-eps_n * uyn) * axz + MU * eps_n * axz / DY;
    let a_b = RHO * mx(eps_b * uzb) * axy + 2.0 * MU * eps_b * axy / DZ;
    let a_f = RHO * mx(-eps_f * uzf) * axy + 2.0 * MU * eps_f * axy / DZ;
    let eps_p = 0.5 * (e(2, 2, 1) + e(2, 2, 2));
    let eps_p_old = 0.5 * (eo(2, 2, 1) + eo(2, 2, 2));
    let a_p = a_w
        + a_e
        + a_s
        + a_n
        + a_b
        + a_f
        + RHO * eps_p * dv / DT
        + RHO
            * ((eps_e * uxe - eps_w * uxw) * ayz
                + (eps_n * uyn - eps_s * uys) * axz
                + (eps_f * uzf - eps_b * uzb) * axy);
    let t = [
        RHO * eps_p_old * u_old(2, [2, 2, 1]) * dv / DT,
        eps_p * (p(2, 2, 1) - p(2, 2, 2)) * axy,
        MU * (eps_e * (ux(2, 2, 2) - ux(2, 2, 1)) - eps_w * (ux(1, 2, 2) - ux(1, 2, 1))) * DY,
        MU * (eps_n * (uy(2, 2, 2) - uy(2, 2, 1)) - eps_s * (uy(2, 1, 2) - uy(2, 1, 1))) * DX,
        eps_p * RHO * GV[2] * dv,
        st.force[2].at([2, 2, 1]),
    ];
    let b: f64 = t.iter().sum();
    check_row(
        "Table 4.3",
        &mom[2].row([2, 2, 1]),
        [a_p, a_w, a_e, a_s, a_n, a_b, a_f, b],
        &t,
    );
}

/// Table 4.4 at cell (2, 2, 2), with λ = A/a_P from the momentum a_P of the six faces
/// (Eq. 4.2-13, `A = ε_face × area` in the thesis form) and K-2's ΔV on the transient
/// voidage term of b (Eq. 4.2-19).
#[test]
fn pressure_correction_by_hand_table_4_4_k2() {
    let s = fixture(Formulation::Thesis);
    let (mom, pc) = assemble(&s);
    let st = &s.state;
    let e = |i, j, k| st.eps.at([i, j, k]);
    let eo = |i, j, k| st.eps_old.at([i, j, k]);
    let ux = |i, j, k| st.u[0].at([i, j, k]);
    let uy = |i, j, k| st.u[1].at([i, j, k]);
    let uz = |i, j, k| st.u[2].at([i, j, k]);
    let (ayz, axz, axy, dv) = (DY * DZ, DX * DZ, DX * DY, DX * DY * DZ);
    let eps_w = 0.5 * (e(1, 2, 2) + e(2, 2, 2));
    let eps_e = 0.5 * (e(2, 2, 2) + e(3, 2, 2));
    let eps_s = 0.5 * (e(2, 1, 2) + e(2, 2, 2));
    let eps_n = 0.5 * (e(2, 2, 2) + e(2, 3, 2));
    let eps_b = 0.5 * (e(2, 2, 1) + e(2, 2, 2));
    let eps_f = 0.5 * (e(2, 2, 2) + e(2, 2, 3));
    let lam =
        |d: usize, n: [usize; 3], eps_face: f64, area: f64| eps_face * area / mom[d].a_p.at(n);
    let a_w = eps_w * lam(0, [1, 2, 2], eps_w, ayz) * ayz;
    let a_e = eps_e * lam(0, [2, 2, 2], eps_e, ayz) * ayz;
    let a_s = eps_s * lam(1, [2, 1, 2], eps_s, axz) * axz;
    let a_n = eps_n * lam(1, [2, 2, 2], eps_n, axz) * axz;
    let a_b = eps_b * lam(2, [2, 2, 1], eps_b, axy) * axy;
    let a_f = eps_f * lam(2, [2, 2, 2], eps_f, axy) * axy;
    let a_p = a_w + a_e + a_s + a_n + a_b + a_f;
    let t = [
        -(e(2, 2, 2) - eo(2, 2, 2)) * dv / DT,
        -(eps_e * ux(2, 2, 2) - eps_w * ux(1, 2, 2)) * ayz,
        -(eps_n * uy(2, 2, 2) - eps_s * uy(2, 1, 2)) * axz,
        -(eps_f * uz(2, 2, 2) - eps_b * uz(2, 2, 1)) * axy,
    ];
    let b: f64 = t.iter().sum();
    check_row(
        "Table 4.4",
        &pc.row([2, 2, 2]),
        [a_p, a_w, a_e, a_s, a_n, a_b, a_f, b],
        &t,
    );
    // K-2: the transient term is a volume rate; dropping ΔV would change b by a factor
    // that is not small here (|Δε| ΔV/Δt vs |Δε|/Δt differ by 1/ΔV = 3.3·10⁵).
    assert!(
        t[0].abs() > 1e-6 && t[0].abs() < 1e-3,
        "transient term {:e}",
        t[0]
    );
}

/// K-3: the consistent form differs from the thesis form only in b's pressure and gravity
/// terms, by `(1 − ε_P)[(P_w − P_e)ΔyΔz + ρf g_x ΔV]` at the Table 4.1 node; the a's are equal.
#[test]
fn consistent_form_drops_the_voidage_factor_k3() {
    let (mt, _) = assemble(&fixture(Formulation::Thesis));
    let sc = fixture(Formulation::Consistent);
    let (mc, _) = assemble(&sc);
    let st = &sc.state;
    let n = [1, 2, 2];
    let eps_p = 0.5 * (st.eps.at([1, 2, 2]) + st.eps.at([2, 2, 2]));
    let dp = (st.p.at([1, 2, 2]) - st.p.at([2, 2, 2])) * DY * DZ;
    let grav = RHO * GV[0] * DX * DY * DZ;
    let hand = (1.0 - eps_p) * (dp + grav);
    let (rt, rc) = (mt[0].row(n), mc[0].row(n));
    close("K-3 Δb", rc.b - rt.b, hand, dp.abs() + rt.b.abs());
    assert_eq!(rt.a_p, rc.a_p);
}

/// The insta snapshot of every coefficient of every equation (thesis form).
#[test]
fn snapshot_of_all_coefficients() {
    let (mom, pc) = assemble(&fixture(Formulation::Thesis));
    insta::assert_json_snapshot!("x_momentum_table_4_1", mom[0].rows());
    insta::assert_json_snapshot!("y_momentum_table_4_2", mom[1].rows());
    insta::assert_json_snapshot!("z_momentum_table_4_3", mom[2].rows());
    insta::assert_json_snapshot!("pressure_correction_table_4_4", pc.rows());
}

/// Prints the coefficients of every fixture node (run with `--ignored --nocapture`).
#[test]
#[ignore]
fn print_fixture() {
    let (mom, pc) = assemble(&fixture(Formulation::Thesis));
    for c in mom.iter().chain(std::iter::once(&pc)) {
        println!("== {}", c.equation);
        for r in c.rows() {
            println!("{r:?}");
        }
    }
}
