//! `magbed oracle stage` (src/oracle/stage.rs, docs/ORACLE.md) against the run's own stages,
//! and its refusals of bad inputs.
//!
//! The run: the embedded default case (8 LPM / 60 A, the chaining correction, lift, App.
//! B.2's explicit coupling) with 300 beads and one particle step per fluid step
//! (`dt_ratio = 1`), on the direct path, advanced 5 fluid steps from its start. From that
//! state S (positions, velocities, spins, u) one more fluid step runs stage 1 (voidage) on
//! S's positions, stage 2 (interpolation) on S's velocities and the new voidage, stage 3
//! hands `drag + lift` and the torque to the engine as its external force and torque, and
//! stage 5 gives the reactions to the fluid's nodes (its particle force after the step),
//! stage 6 is the fluid's step (its p and u after it). The
//! oracle is given S as .npy files (stage by stage, each stage's inputs the previous one's
//! outputs) through the `magbed` binary. Tolerance: none — the same code on the same
//! numbers, the .npy files carrying every f64's bits; a difference of one bit fails.

use std::path::Path;
use std::process::Command;

use magbed::case::Case;
use magbed::coupling::CouplingPath;
use magbed::oracle::npy::{self, Array};

mod common;
use common::stage::{bits, dir, run_stage as stage, vectors, write_case};

fn case() -> Case {
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.control.dt_ratio = 1;
    case.method.coupling_path = CouplingPath::Direct;
    case.method.implicit_drag = false;
    case
}

fn magbed(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(args)
        .output()
        .expect("magbed runs")
}

#[test]
fn each_stage_from_the_oracle_is_the_runs_own_bit_for_bit() {
    let case = case();
    let mut run = magbed::run::build(&case, Path::new(".")).unwrap();
    for _ in 0..5 {
        run.fluid_step().unwrap();
    }
    let st = run.engine().state();
    let (x, v, omega) = (
        st.positions().to_vec(),
        st.velocities().to_vec(),
        st.spins().to_vec(),
    );
    let u = run.fluid().state.u.clone();
    let eps_old = run.fluid().state.eps.clone();
    let p_old = run.fluid().state.p.clone();
    let clock = [
        run.fluid().state.time,
        run.fluid().state.step_origin,
        run.fluid().state.steps as f64,
    ];
    run.fluid_step().unwrap();
    let eps_run = run.fluid().state.eps.clone();
    let (force_run, coefficient_run) = (
        run.fluid().state.force.clone(),
        run.fluid().state.drag.clone(),
    );
    let (u_run, p_run, time_run) = (
        run.fluid().state.u.clone(),
        run.fluid().state.p.clone(),
        run.fluid().state.time,
    );
    let (f_ext, t_ext) = {
        let (f, t) = run.engine_mut().external_mut();
        (f.to_vec(), t.to_vec())
    };

    let root = dir("run");
    // Stage 1: the voidage of S's beads.
    let (vin, vout) = (root.join("voidage/in"), root.join("voidage/out"));
    write_case(&vin, &case);
    npy::write(&vin, "positions", &vectors(&x)).unwrap();
    stage("voidage", &vin, &vout);
    let eps = npy::read_any(&vout, "eps").unwrap();
    assert_eq!(eps.shape, eps_run.dims.map(|n| n as u64).to_vec());
    assert_eq!(
        bits(&eps.data),
        bits(&eps_run.data),
        "stage 1: ε differs from the run's"
    );

    // Stage 2: S's velocities and that voidage, read at S's beads.
    let (iin, iout) = (root.join("interp/in"), root.join("interp/out"));
    write_case(&iin, &case);
    npy::write(&iin, "positions", &vectors(&x)).unwrap();
    for (d, name) in ["u_x", "u_y", "u_z"].into_iter().enumerate() {
        npy::write(&iin, name, &Array::new(&u[d].dims, u[d].data.clone())).unwrap();
    }
    npy::write(
        &iin,
        "eps_old",
        &Array::new(&eps_old.dims, eps_old.data.clone()),
    )
    .unwrap();
    npy::write(&iin, "eps", &eps).unwrap();
    stage("interpolation", &iin, &iout);

    // Stage 3: the forces from stage 2's outputs and S's bead velocities and spins.
    let (fin, fout) = (root.join("forces/in"), root.join("forces/out"));
    write_case(&fin, &case);
    for name in ["voidage", "fluid_velocity", "fluid_vorticity"] {
        npy::write(&fin, name, &npy::read_any(&iout, name).unwrap()).unwrap();
    }
    npy::write(&fin, "velocities", &vectors(&v)).unwrap();
    npy::write(&fin, "spins", &vectors(&omega)).unwrap();
    stage("fluid_forces", &fin, &fout);
    let drag = npy::read_any(&fout, "drag").unwrap().data;
    let lift = npy::read_any(&fout, "lift").unwrap().data;
    let torque = npy::read_any(&fout, "torque").unwrap().data;
    let mut lifted = 0;
    for i in 0..x.len() {
        for k in 0..3 {
            let f = drag[3 * i + k] + lift[3 * i + k];
            assert_eq!(
                f.to_bits(),
                f_ext[i][k].to_bits(),
                "stage 3: bead {i} component {k}: drag + lift {f:e} against the run's {:e}",
                f_ext[i][k]
            );
            assert_eq!(
                torque[3 * i + k].to_bits(),
                t_ext[i][k].to_bits(),
                "torque {i} {k}"
            );
            lifted += usize::from(lift[3 * i + k] != 0.0);
        }
    }
    // The comparison means something: the beads have drag, lift and torque.
    assert!(drag.iter().any(|&d| d.abs() > 1e-7), "no drag");
    assert!(lifted > 0, "no lift");
    assert!(torque.iter().any(|&t| t != 0.0), "no torque");
    // Stage 5: the reactions of those forces on the fluid's nodes, as the fluid received them.
    let (rin, rout) = (root.join("reaction/in"), root.join("reaction/out"));
    write_case(&rin, &case);
    npy::write(&rin, "positions", &vectors(&x)).unwrap();
    for name in ["drag", "lift"] {
        npy::write(&rin, name, &npy::read_any(&fout, name).unwrap()).unwrap();
    }
    for name in ["voidage", "fluid_velocity"] {
        npy::write(&rin, name, &npy::read_any(&iout, name).unwrap()).unwrap();
    }
    npy::write(&rin, "velocities", &vectors(&v)).unwrap();
    stage("reaction", &rin, &rout);
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        let f = npy::read_any(&rout, &format!("force_{axis}")).unwrap();
        assert_eq!(f.shape, force_run[d].dims.map(|n| n as u64).to_vec());
        assert_eq!(
            bits(&f.data),
            bits(&force_run[d].data),
            "stage 5: force_{axis} differs"
        );
        assert!(f.data.iter().any(|&q| q != 0.0), "no reaction along {axis}");
        let k = npy::read_any(&rout, &format!("coefficient_{axis}")).unwrap();
        assert_eq!(
            bits(&k.data),
            bits(&coefficient_run[d].data),
            "coefficient_{axis}"
        );
    }

    // Stage 6: the fluid step from S's fields with the new voidage and those reactions.
    let (sin, sout) = (root.join("step/in"), root.join("step/out"));
    write_case(&sin, &case);
    let put = |name: &str, f: &magbed::fluid::Field| {
        npy::write(&sin, name, &Array::new(&f.dims, f.data.clone())).unwrap()
    };
    put("p", &p_old);
    put("eps", &eps_run);
    put("eps_old", &eps_old);
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        put(&format!("u_{axis}"), &u[d]);
        put(&format!("force_{axis}"), &force_run[d]);
        put(&format!("coefficient_{axis}"), &coefficient_run[d]);
    }
    npy::write(&sin, "clock", &Array::new(&[3], clock.to_vec())).unwrap();
    stage("fluid_step", &sin, &sout);
    let p = npy::read_any(&sout, "p").unwrap();
    assert_eq!(bits(&p.data), bits(&p_run.data), "stage 6: p differs");
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        let ud = npy::read_any(&sout, &format!("u_{axis}")).unwrap();
        assert_eq!(
            bits(&ud.data),
            bits(&u_run[d].data),
            "stage 6: u_{axis} differs"
        );
    }
    let c = npy::read_any(&sout, "clock").unwrap();
    assert_eq!(c.data[0].to_bits(), time_run.to_bits(), "stage 6: the time");
    assert!(
        bits(&p.data) != bits(&p_old.data),
        "the step changed nothing"
    );

    // parameters.json resolves the case: Д of 60 A (Eq. 5.2-4 with Б = 0.58, Table 5.1).
    let p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fout.join("parameters.json")).unwrap())
            .unwrap();
    let d = p["drag_factor"].as_f64().unwrap();
    assert!(
        (d - (1.0 - 0.56 * 0.58f64.powf(0.62))).abs() < 0.01,
        "Д = {d}"
    );
    let _ = std::fs::remove_dir_all(root);
}

/// A stage folder of the voidage stage with `positions` written by `write`.
fn bad_input(tag: &str, write: impl FnOnce(&Path)) -> String {
    let root = dir(tag);
    let input = root.join("in");
    let mut case = case();
    case.particles.count = 4;
    write_case(&input, &case);
    write(&input);
    let out = magbed(&[
        "oracle",
        "stage",
        "voidage",
        "--in",
        input.to_str().unwrap(),
        "--out",
        root.join("out").to_str().unwrap(),
    ]);
    assert!(!out.status.success(), "{tag}: a bad input was accepted");
    let _ = std::fs::remove_dir_all(root);
    String::from_utf8_lossy(&out.stderr).to_string()
}

fn four_beads() -> Vec<f64> {
    (0..4)
        .flat_map(|i| [0.01 + 0.003 * i as f64, 0.02, 0.01])
        .collect()
}

#[test]
fn bad_arrays_are_refused_naming_the_file_and_the_array() {
    // A missing array.
    let e = bad_input("missing", |_| {});
    assert!(
        e.contains("positions.npy") && e.contains("missing") && e.contains("`positions`"),
        "{e}"
    );

    // A wrong shape.
    let e = bad_input("shape", |d| {
        npy::write(d, "positions", &Array::new(&[6, 2], vec![0.01; 12])).unwrap()
    });
    assert!(
        e.contains("positions.npy") && e.contains("shape [6, 2]") && e.contains("(N, 3)"),
        "{e}"
    );

    // A wrong dtype: float32.
    let e = bad_input("dtype", |d| {
        use npyz::WriterBuilder;
        let mut bytes = Vec::new();
        let mut w = npyz::WriteOptions::new()
            .default_dtype()
            .shape(&[4, 3])
            .writer(&mut bytes)
            .begin_nd()
            .unwrap();
        w.extend(four_beads().into_iter().map(|v| v as f32))
            .unwrap();
        w.finish().unwrap();
        std::fs::write(d.join("positions.npy"), bytes).unwrap();
    });
    assert!(
        e.contains("positions.npy") && e.contains("<f4") && e.contains("float64"),
        "{e}"
    );

    // A NaN.
    let e = bad_input("nan", |d| {
        let mut x = four_beads();
        x[7] = f64::NAN;
        npy::write(d, "positions", &Array::new(&[4, 3], x)).unwrap()
    });
    assert!(
        e.contains("positions.npy") && e.contains("NaN") && e.contains("[2, 1]"),
        "{e}"
    );

    // Not the case's bead count.
    let e = bad_input("count", |d| {
        npy::write(
            d,
            "positions",
            &Array::new(&[3, 3], four_beads()[..9].to_vec()),
        )
        .unwrap()
    });
    assert!(
        e.contains("positions.npy") && e.contains("3 rows") && e.contains("particles.count is 4"),
        "{e}"
    );

    // Not a .npy file.
    let e = bad_input("format", |d| {
        std::fs::write(d.join("positions.npy"), "1 2 3\n").unwrap()
    });
    assert!(
        e.contains("positions.npy") && e.contains("does not read as a .npy file"),
        "{e}"
    );
}

/// The fluid step's first SIMPLE pass rebuilt from the solver's public pieces
/// (`src/fluid/simple.rs`'s order): the momentum systems, u*, and the pressure-correction
/// system; then the P' solve and the corrections, so that the caller can check the rebuilt
/// pass is the step (its p and u after it).
struct Rebuilt {
    momentum: Vec<magbed::fluid::Coefficients>,
    u_star: [magbed::fluid::Field; 3],
    pressure_correction: magbed::fluid::Coefficients,
    p: magbed::fluid::Field,
    u: [magbed::fluid::Field; 3],
}

fn rebuild_pass(pre: &magbed::fluid::FluidSolver) -> Rebuilt {
    use magbed::fluid::boundary::{apply_velocity_bc, apply_voidage_bc, fold_ghosts};
    use magbed::fluid::momentum::{MomentumInputs, assemble_momentum};
    use magbed::fluid::pressure::{
        assemble_pressure_correction, correct_velocity, lambda, mass_residual,
    };
    use magbed::fluid::sor::sor;
    let (g, cfg) = (pre.grid, pre.config);
    let mut st = pre.state.clone();
    apply_voidage_bc(&g, &mut st.eps);
    apply_voidage_bc(&g, &mut st.eps_old);
    let u_old = st.u.clone();
    let t_new = pre.next_time();
    apply_velocity_bc(&g, &mut st.u, &pre.inlet, t_new);
    let u_adv = st.u.clone();
    let mut momentum = Vec::new();
    for d in 0..3 {
        let mut c = {
            let inp = MomentumInputs {
                grid: &g,
                fluid: cfg.fluid,
                gravity: cfg.gravity,
                dt: cfg.dt,
                formulation: cfg.formulation,
                eps: &st.eps,
                eps_old: &st.eps_old,
                u: [&st.u[0], &st.u[1], &st.u[2]],
                u_adv: [&u_adv[0], &u_adv[1], &u_adv[2]],
                u_old: [&u_old[0], &u_old[1], &u_old[2]],
                p: &st.p,
                force: [&st.force[0], &st.force[1], &st.force[2]],
                drag: [&st.drag[0], &st.drag[1], &st.drag[2]],
            };
            assemble_momentum(d, &inp)
        };
        fold_ghosts(&g, d, &mut c);
        sor(&c, &mut st.u[d], &cfg.sor_momentum[d]).unwrap();
        apply_velocity_bc(&g, &mut st.u, &pre.inlet, t_new);
        momentum.push(c);
    }
    let lam = [0, 1, 2].map(|d| lambda(&g, d, &momentum[d], &st.eps, cfg.formulation));
    let pc = assemble_pressure_correction(
        &g,
        &st.eps,
        &st.eps_old,
        [&st.u[0], &st.u[1], &st.u[2]],
        [&lam[0], &lam[1], &lam[2]],
        cfg.dt,
    );
    let u_star = st.u.clone();
    let mut p_corr = magbed::fluid::Field::new(g.cell_dims(), 0.0);
    if mass_residual(&pc) > 0.0 {
        sor(&pc, &mut p_corr, &cfg.sor_pressure).unwrap();
    }
    for (d, (u_d, lam_d)) in st.u.iter_mut().zip(&lam).enumerate() {
        correct_velocity(&g, d, u_d, lam_d, &p_corr);
    }
    apply_velocity_bc(&g, &mut st.u, &pre.inlet, t_new);
    let (lo, hi) = g.pressure_box();
    for i in lo[0]..=hi[0] {
        for j in lo[1]..=hi[1] {
            for k in lo[2]..=hi[2] {
                let c = [i, j, k];
                let v = st.p.at(c) + cfg.relax_p * p_corr.at(c);
                st.p.set(c, v);
            }
        }
    }
    Rebuilt {
        momentum,
        u_star,
        pressure_correction: pc,
        p: st.p,
        u: st.u,
    }
}

/// Writes the fluid stages' inputs of the solver state `pre` into `input`.
fn write_fluid_inputs(input: &Path, case: &Case, pre: &magbed::fluid::FluidSolver) {
    write_case(input, case);
    let s = &pre.state;
    let put = |name: &str, f: &magbed::fluid::Field| {
        npy::write(input, name, &Array::new(&f.dims, f.data.clone())).unwrap()
    };
    put("p", &s.p);
    put("eps", &s.eps);
    put("eps_old", &s.eps_old);
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        put(&format!("u_{axis}"), &s.u[d]);
        put(&format!("force_{axis}"), &s.force[d]);
        put(&format!("coefficient_{axis}"), &s.drag[d]);
    }
    let clock = vec![s.time, s.step_origin, s.steps as f64];
    npy::write(input, "clock", &Array::new(&[3], clock)).unwrap();
}

/// The `coefficients` stage against the fluid step's own assembly. The run of
/// [`each_stage_from_the_oracle_is_the_runs_own_bit_for_bit`] (300 beads, 5 fluid steps),
/// with the implicit drag on so that the coefficients K enter a_P; the fluid solver's state
/// just before its sixth step is rebuilt from the run (its fields before the step, the new
/// voidage, the reactions). That pass is rebuilt here from the solver's public pieces
/// (assembly, ghost folding, SOR, boundary conditions, λ, Table 4.4, the corrections) and
/// shown to be the step (its p and u after the pass equal the run's, bit for bit); the stage,
/// given that state as .npy files through the binary, and `FluidSolver::step_systems` must
/// give that pass's systems and u* bit for bit. Tolerance: none — a difference of one bit
/// fails.
#[test]
fn the_coefficients_stage_is_the_steps_own_assembly_bit_for_bit() {
    let mut case = case();
    case.method.implicit_drag = true;
    let mut run = magbed::run::build(&case, Path::new(".")).unwrap();
    for _ in 0..5 {
        run.fluid_step().unwrap();
    }
    let mut pre = run.fluid().clone();
    run.fluid_step().unwrap();
    let after = run.fluid();
    // The solver's state before the sixth step: its fields, the step's voidage and reactions.
    pre.state.eps_old = pre.state.eps.clone();
    pre.state.eps = after.state.eps.clone();
    pre.state.force = after.state.force.clone();
    pre.state.drag = after.state.drag.clone();
    let rebuilt = rebuild_pass(&pre);
    assert_eq!(
        bits(&rebuilt.p.data),
        bits(&after.state.p.data),
        "rebuilt p"
    );
    for d in 0..3 {
        assert_eq!(
            bits(&rebuilt.u[d].data),
            bits(&after.state.u[d].data),
            "rebuilt u_{d}"
        );
    }
    let k_used = (0..3).any(|d| pre.state.drag[d].data.iter().any(|&k| k > 0.0));
    assert!(k_used, "no implicit coefficient K reached the fluid");

    let before = pre.state.clone();
    let systems = pre.step_systems().unwrap();
    assert!(
        pre.state == before,
        "step_systems changed the solver's state"
    );
    let root = dir("coefficients");
    let (cin, cout) = (root.join("in"), root.join("out"));
    write_fluid_inputs(&cin, &case, &pre);
    stage("coefficients", &cin, &cout);
    let names = [
        "x_momentum",
        "y_momentum",
        "z_momentum",
        "pressure_correction",
    ];
    for (e, name) in names.into_iter().enumerate() {
        let want = if e < 3 {
            &rebuilt.momentum[e]
        } else {
            &rebuilt.pressure_correction
        };
        let method = if e < 3 {
            &systems.momentum[e]
        } else {
            &systems.pressure_correction
        };
        let fields = [
            ("a_p", &want.a_p, &method.a_p),
            ("a_w", &want.a_w, &method.a_w),
            ("a_e", &want.a_e, &method.a_e),
            ("a_s", &want.a_s, &method.a_s),
            ("a_n", &want.a_n, &method.a_n),
            ("a_b", &want.a_b, &method.a_b),
            ("a_f", &want.a_f, &method.a_f),
            ("b", &want.b, &method.b),
        ];
        for (part, w, m) in fields {
            let got = npy::read_any(&cout, &format!("{name}_{part}")).unwrap();
            assert_eq!(
                got.shape,
                w.dims.map(|n| n as u64).to_vec(),
                "{name}_{part}"
            );
            assert_eq!(bits(&got.data), bits(&w.data), "stage: {name}_{part}");
            assert_eq!(bits(&m.data), bits(&w.data), "step_systems: {name}_{part}");
            // The comparison means something: every array has nonzero entries.
            assert!(w.data.iter().any(|&v| v != 0.0), "{name}_{part} all zero");
        }
    }
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        let got = npy::read_any(&cout, &format!("u_{axis}_star")).unwrap();
        assert_eq!(
            bits(&got.data),
            bits(&rebuilt.u_star[d].data),
            "u_{axis}_star"
        );
        assert_eq!(bits(&systems.u_star[d].data), bits(&rebuilt.u_star[d].data));
    }
    let _ = std::fs::remove_dir_all(root);
}

/// Runs `stage` on the fluid inputs of the default case's solver at rest (ε 0.6), with
/// `spoil` applied to the folder first; returns the error text.
fn bad_fluid_input(tag: &str, stage: &str, spoil: impl FnOnce(&Path)) -> String {
    let root = dir(&format!("fluid-{tag}-{stage}"));
    let input = root.join("in");
    let mut case = case();
    case.particles.count = 4;
    let mut run = magbed::run::build(&case, Path::new(".")).unwrap();
    let f = run.fluid_mut();
    for v in f
        .state
        .eps
        .data
        .iter_mut()
        .chain(f.state.eps_old.data.iter_mut())
    {
        *v = 0.6;
    }
    write_fluid_inputs(&input, &case, run.fluid());
    spoil(&input);
    let out = magbed(&[
        "oracle",
        "stage",
        stage,
        "--in",
        input.to_str().unwrap(),
        "--out",
        root.join("out").to_str().unwrap(),
    ]);
    let _ = std::fs::remove_dir_all(&root);
    assert!(!out.status.success(), "{tag}: a bad input was accepted");
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// The fluid stages refuse bad inputs naming the file, the array and (for a value) the
/// index: a missing array, a field of another shape, a NaN, a negative implicit
/// coefficient K, an interior ε of 0, a step count that is not whole. The folder without
/// the spoiling runs (so each refusal is the spoiled array's).
#[test]
fn the_fluid_stages_refuse_bad_inputs_naming_the_file_and_the_array() {
    let grid_of = |input: &Path, name: &str| npy::read_any(input, name).unwrap();
    // The unspoiled folder is accepted by both stages.
    for name in ["coefficients", "fluid_step"] {
        let root = dir(&format!("good-{name}"));
        let input = root.join("in");
        let mut case = case();
        case.particles.count = 4;
        let mut run = magbed::run::build(&case, Path::new(".")).unwrap();
        for v in run.fluid_mut().state.eps.data.iter_mut() {
            *v = 0.6;
        }
        write_fluid_inputs(&input, &case, run.fluid());
        stage(name, &input, &root.join("out"));
        let _ = std::fs::remove_dir_all(root);
    }
    for name in ["coefficients", "fluid_step"] {
        let e = bad_fluid_input("missing", name, |d| {
            std::fs::remove_file(d.join("coefficient_y.npy")).unwrap()
        });
        assert!(
            e.contains("coefficient_y.npy") && e.contains("`coefficient_y`"),
            "{e}"
        );
        let e = bad_fluid_input("shape", name, |d| {
            let u = grid_of(d, "u_x");
            npy::write(d, "u_y", &u).unwrap()
        });
        assert!(e.contains("u_y.npy") && e.contains("`u_y`"), "{e}");
        let e = bad_fluid_input("nan", name, |d| {
            let mut f = grid_of(d, "force_x");
            f.data[17] = f64::NAN;
            npy::write(d, "force_x", &f).unwrap()
        });
        assert!(e.contains("force_x.npy") && e.contains("NaN"), "{e}");
        let e = bad_fluid_input("negative", name, |d| {
            let mut k = grid_of(d, "coefficient_z");
            let s = &k.shape;
            let at = ((2 * s[1] + 3) * s[2] + 1) as usize;
            k.data[at] = -1e-6;
            npy::write(d, "coefficient_z", &k).unwrap()
        });
        assert!(
            e.contains("coefficient_z.npy")
                && e.contains("`coefficient_z`")
                && e.contains("[2, 3, 1]")
                && e.contains("≥ 0"),
            "{e}"
        );
        let e = bad_fluid_input("voidage", name, |d| {
            let mut eps = grid_of(d, "eps_old");
            let s = &eps.shape;
            let at = ((s[1] + 4) * s[2] + 2) as usize;
            eps.data[at] = 0.0;
            npy::write(d, "eps_old", &eps).unwrap()
        });
        assert!(
            e.contains("eps_old.npy")
                && e.contains("`eps_old`")
                && e.contains("[1, 4, 2]")
                && e.contains("(0, 1]"),
            "{e}"
        );
        let e = bad_fluid_input("clock", name, |d| {
            npy::write(d, "clock", &Array::new(&[3], vec![0.0, 0.0, 1.5])).unwrap()
        });
        assert!(e.contains("clock.npy") && e.contains("whole number"), "{e}");
    }
}
