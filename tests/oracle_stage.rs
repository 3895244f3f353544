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

use std::path::{Path, PathBuf};
use std::process::Command;

use magbed::Vec3;
use magbed::case::Case;
use magbed::coupling::CouplingPath;
use magbed::oracle::npy::{self, Array};

fn case() -> Case {
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.control.dt_ratio = 1;
    case.method.coupling_path = CouplingPath::Direct;
    case.method.implicit_drag = false;
    case
}

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-oracle-stage-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn vectors(v: &[Vec3]) -> Array {
    Array::new(
        &[v.len(), 3],
        v.iter().flat_map(|x| [x[0], x[1], x[2]]).collect(),
    )
}

fn magbed(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(args)
        .output()
        .expect("magbed runs")
}

fn stage(name: &str, input: &Path, output: &Path) {
    let out = magbed(&[
        "oracle",
        "stage",
        name,
        "--in",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "oracle stage {name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn write_case(input: &Path, case: &Case) {
    std::fs::create_dir_all(input).unwrap();
    std::fs::write(input.join("case.toml"), toml::to_string(case).unwrap()).unwrap();
}

fn bits(a: &[f64]) -> Vec<u64> {
    a.iter().map(|v| v.to_bits()).collect()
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
