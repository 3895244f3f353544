//! What a run writes for ParaView and for the reader of its files: the `*.vtk.series` index
//! of every frame with its time, frame times as the step count gives them, each bead's `id`
//! in the particle frames, units in every CSV header, and `summary.json` with the inputs and
//! units, ending in a newline.
//!
//! The case: `common::small_case` (300 beads, 5 fluid steps of 0.01 s, 40 frames a second:
//! frames at the first fluid step at or after 0, 0.025 s and at the end, i.e. t = 0, 0.03
//! and 0.05 s).

use std::path::Path;

use magbed::output::series::frame_time;
use magbed::run::{Quiet, run};

mod common;
use common::{out_dir, small_case};

#[test]
fn frame_times_are_rounded_to_the_step_decimals() {
    // 70 steps of 0.01 s multiply to 0.7000000000000001 in binary; the frame shows 0.7. A
    // step of 2·10⁻⁴ s resolves four decimals; 1.5·10⁻³ five.
    assert_eq!(70.0 * 0.01, 0.7000000000000001);
    assert_eq!(frame_time(70.0 * 0.01, 0.01), 0.7);
    assert_eq!(frame_time(3.0 * 0.1, 0.1), 0.3);
    assert_eq!(frame_time(0.0123, 2e-4), 0.0123);
    assert_eq!(frame_time(3.0 * 1.5e-3, 1.5e-3), 0.0045);
    // A time that is not on the step's decimals keeps those decimals only.
    assert_eq!(frame_time(0.123456, 0.01), 0.12);
}

#[test]
fn every_frame_is_in_the_series_index_with_its_time() {
    let out = out_dir("series");
    run(&small_case(), Path::new("."), &out, &mut Quiet).unwrap();
    for (index, prefix) in [
        ("particles.vtk.series", "particles"),
        ("fluid.vtk.series", "fluid"),
    ] {
        let text = std::fs::read_to_string(out.join(index)).unwrap();
        assert!(text.ends_with('\n'));
        let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(doc["file-series-version"], "1.0");
        let files = doc["files"].as_array().unwrap();
        let listed: Vec<(String, f64)> = files
            .iter()
            .map(|f| {
                (
                    f["name"].as_str().unwrap().to_string(),
                    f["time"].as_f64().unwrap(),
                )
            })
            .collect();
        let want: Vec<(String, f64)> = [0.0, 0.03, 0.05]
            .iter()
            .enumerate()
            .map(|(k, &t)| (format!("{prefix}_{k:05}.vtk"), t))
            .collect();
        assert_eq!(listed, want, "{index}");
        // Every listed file is there, and its header shows the same time.
        for (name, t) in &listed {
            let vtk = vtkio::Vtk::import(out.join(name)).unwrap();
            assert_eq!(vtk.title, format!("magbed t = {t} s"), "{name}");
        }
    }
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn particle_frames_carry_every_bead_id_once() {
    // The engine re-sorts its beads for memory locality, so a frame's order is not the
    // beads' order: `id` follows a bead from frame to frame. Each id 0..N appears once.
    use vtkio::model::{Attribute, DataSet, Piece};
    let out = out_dir("ids");
    run(&small_case(), Path::new("."), &out, &mut Quiet).unwrap();
    let vtk = vtkio::Vtk::import(out.join("particles_00002.vtk")).unwrap();
    let DataSet::UnstructuredGrid { pieces, .. } = &vtk.data else {
        panic!("an unstructured grid")
    };
    let Piece::Inline(piece) = &pieces[0] else {
        panic!("inline")
    };
    let ids = piece
        .data
        .point
        .iter()
        .find_map(|a| match a {
            Attribute::DataArray(a) if a.name == "id" => {
                Some(a.data.clone().cast_into::<u32>().unwrap())
            }
            _ => None,
        })
        .expect("an id array");
    let mut sorted = ids.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, (0..300).collect::<Vec<u32>>());
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn csv_headers_name_their_units_and_the_summary_repeats_inputs_and_units() {
    let out = out_dir("units");
    let case = small_case();
    run(&case, Path::new("."), &out, &mut Quiet).unwrap();
    let header = |name: &str| {
        std::fs::read_to_string(out.join(name))
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_string()
    };
    assert_eq!(
        header("timeseries.csv"),
        "time_s,inlet_factor,bed_height_m,voidage_from_height,pressure_drop_pa,weight_carried,\
         dp_over_weight,probe_voidage,\
         probe_gradient_pa_per_m,contacts_pp,contacts_pw,mass_residual_m3_per_s,\
         mass_residual_after_m3_per_s,residual_ux_n,residual_uy_n,residual_uz_n,pc_sweeps,\
         lift_skipped,torque_extrapolated,list_rebuilds,exchange_stiffness,exchange_voidage,\
         drag_stiffness,voidage_interior"
    );
    assert_eq!(
        header("probe_00000.csv"),
        "time_s,y_m,pressure_pa,p_dynamic_pa,in_window"
    );
    // radial_map.csv's header (r_lo_rp, …, theta_hi_deg, …) is pinned by run_case.rs: this
    // small bed has no bead far enough from its walls to map.
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(text.ends_with("}\n"), "summary.json ends with a newline");
    let s: serde_json::Value = serde_json::from_str(&text).unwrap();
    let i = &s["inputs"];
    assert_eq!(i["u0"], case.column.u_inlet);
    assert_eq!(i["b0"], serde_json::json!(case.magnetic_field.b0));
    assert_eq!(i["particles"], 300);
    assert_eq!(i["cells"], serde_json::json!([6, 24, 6]));
    assert_eq!(i["end_time"], 0.05);
    assert_eq!(i["integrator"], "euler");
    assert_eq!(i["implicit_drag"], false);
    assert_eq!(s["output_folder"], out.display().to_string());
    for (key, unit) in [
        ("time", "s"),
        ("bed_height", "m"),
        ("inputs.u0", "m/s"),
        ("inputs.b0", "T"),
        ("inputs.column", "m"),
    ] {
        assert_eq!(s["units"][key], unit, "units.{key}");
    }
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn xml_frames_hold_the_same_values_as_the_legacy_frames() {
    // output.vtk_format = "xml": .vtu and .vtr frames (binary, zlib-compressed), listed in
    // their own index; read back (vtkio's XML reader), every array equals the legacy
    // frame's, bit for bit (both store doubles).
    use vtkio::model::{Attribute, DataSet, Piece};
    let arrays = |path: &Path| -> Vec<(String, Vec<f64>)> {
        let vtk = vtkio::Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let data = match vtk.data {
            DataSet::UnstructuredGrid { pieces, .. } => match pieces.into_iter().next() {
                Some(Piece::Inline(p)) => p.data,
                _ => panic!("inline piece"),
            },
            DataSet::RectilinearGrid { pieces, .. } => match pieces.into_iter().next() {
                Some(Piece::Inline(p)) => p.data,
                _ => panic!("inline piece"),
            },
            other => panic!("{other:?}"),
        };
        data.point
            .into_iter()
            .chain(data.cell)
            .map(|a| match a {
                Attribute::DataArray(a) => (a.name, a.data.cast_into::<f64>().unwrap()),
                Attribute::Field { .. } => panic!("a field attribute"),
            })
            .collect()
    };
    let (legacy, xml) = (out_dir("legacy"), out_dir("xml"));
    run(&small_case(), Path::new("."), &legacy, &mut Quiet).unwrap();
    let mut case = small_case();
    case.output.vtk_format = magbed::output::vtk::VtkFormat::Xml;
    run(&case, Path::new("."), &xml, &mut Quiet).unwrap();
    for (l, x) in [
        ("particles_00002.vtk", "particles_00002.vtu"),
        ("fluid_00002.vtk", "fluid_00002.vtr"),
    ] {
        let (a, b) = (arrays(&legacy.join(l)), arrays(&xml.join(x)));
        assert!(!a.is_empty());
        assert_eq!(a, b, "{l} against {x}");
    }
    let index: serde_json::Value =
        serde_json::from_slice(&std::fs::read(xml.join("particles.vtu.series")).unwrap()).unwrap();
    assert_eq!(index["files"][2]["name"], "particles_00002.vtu");
    assert!(xml.join("fluid.vtr.series").is_file());
    assert!(!xml.join("particles_00000.vtk").exists());
    let _ = std::fs::remove_dir_all(legacy);
    let _ = std::fs::remove_dir_all(xml);
}
