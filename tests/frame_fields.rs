//! What a run's frames and time series carry (issue 6, item 6: "field names after App. C.2:
//! positions, velocities, forces, dipoles, Reynolds numbers, voidage, pressure, fluid
//! velocity, residuals").
//!
//! Checks, each against a value computed here from its definition, not by the code under test:
//! - `Coupled::particle_fluid` in a uniform flow U (every face, ghosts included): the fluid
//!   velocity at every bead is U within 4 ε relative (eight trilinear weights, each a
//!   rounded product, sum to 1 only to round-off: ≈ 10 ε at worst, 1.95 ε measured over the
//!   300 beads), `Re_p = ρf d_p |U − v| / μf` (Eq. 2.2-8) within 8 ε (the slip here exceeds
//!   |U|, so U's error weighs at most its own, plus the product's roundings; 2.2 ε measured)
//!   and, the vorticity of a uniform field being exactly 0,
//!   `Re_ω = ρf d_p² |ω| / (4 μf)` (Eqs. 2.2-16, 2.2-17) within 4 ε (the same product in
//!   another order);
//! - a short run's particle frame holds the App. C.2 fields with their component counts, its
//!   `reynolds` equals `ρf d_p |fluid_velocity − velocity| / μf` from the frame's own arrays
//!   (within 8 ε relative: the norm of a difference of written doubles);
//! - its last fluid frame's `residual_mass` summed in magnitude over the pressure-correction
//!   cells (all but the outlet row) equals the time series' `mass_residual_after` of the same
//!   time, within 2 n ε relative (the same terms summed in another order, n cells: the bound
//!   for reordering a sum of n magnitudes; 5.3 ε measured);
//! - the time series has the three momentum residuals, finite and ≥ 0;
//! - the probe file of the last frame: its pressures are the fluid frame's centre-column
//!   pressures bit for bit; its dynamic pressure is `P − P_h − ρf g (h − y)` (Eq. 5.1-1 as D-11
//!   reads it) with h the series' bed height and P_h interpolated to h, recomputed here within
//!   10⁻¹² of the largest |P| (a few roundings of numbers of that size); the least-squares
//!   slope of its `in_window` rows equals the series' `probe_gradient` within 10⁻¹² relative
//!   (the same fit of a profile shifted by a constant: the shift's round-off, ε |P| over the
//!   slope's rise across the window, ≈ 10⁻¹⁴; 1.1·10⁻¹⁴ measured).

use std::path::Path;

use magbed::Vec3;
use magbed::run::{Quiet, run};
use vtkio::model::{Attribute, DataSet, Piece, Vtk};

mod common;
use common::{out_dir, small_case};

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

#[test]
fn the_fluid_at_the_beads_in_a_uniform_flow() {
    let mut case = small_case();
    // The stored fields as they are (the mirror reading): the zero-gradient reading of the
    // default gives the bottom row's beads the interstitial u_y/ε of the inlet face instead
    // (R-14; its ghosts are checked in `fluidized_bed.rs` and the fluid_fields unit tests).
    case.method.particle_boundary = magbed::coupling::ParticleBoundary::Mirror;
    let mut run = magbed::run::build(&case, Path::new(".")).unwrap();
    let big_u = Vec3::new(0.003, 0.02, -0.001);
    for d in 0..3 {
        run.fluid_mut().state.u[d].data.fill(big_u[d]);
    }
    // Spins and velocities of every bead, distinct from bead to bead.
    let n = run.engine().state().len();
    for i in 0..n {
        let s = i as f64 / n as f64;
        run.engine_mut().state_mut().spins_mut()[i] = Vec3::new(3.0 * s, -1.0, 0.5 + s);
        run.engine_mut().state_mut().velocities_mut()[i] = Vec3::new(0.01 * s, -0.02, 0.0);
    }
    let at = run.particle_fluid().unwrap();
    let (rho, mu) = (case.fluid.density, case.fluid.viscosity);
    let d_p = 2.0 * run.engine().state().species().radius();
    assert_eq!(at.velocity.len(), n);
    let mut worst = [0.0_f64; 3];
    for i in 0..n {
        let st = run.engine().state();
        for d in 0..3 {
            assert!(
                rel(at.velocity[i][d], big_u[d]) <= 4.0 * f64::EPSILON,
                "bead {i}: {} vs {big_u}",
                at.velocity[i]
            );
        }
        assert!(at.voidage[i] > 0.0 && at.voidage[i] <= 1.0, "bead {i}");
        let re_p = rho * d_p * (big_u - st.velocities()[i]).norm() / mu;
        let re_w = rho * d_p * d_p * st.spins()[i].norm() / (4.0 * mu);
        for (w, e) in worst.iter_mut().zip([
            (0..3)
                .map(|d| rel(at.velocity[i][d], big_u[d]))
                .fold(0.0, f64::max),
            rel(at.reynolds[i], re_p),
            rel(at.reynolds_rotation[i], re_w),
        ]) {
            *w = w.max(e / f64::EPSILON);
        }
        assert!(
            rel(at.reynolds[i], re_p) <= 8.0 * f64::EPSILON,
            "bead {i}: {} vs {re_p}",
            at.reynolds[i]
        );
        assert!(
            rel(at.reynolds_rotation[i], re_w) <= 4.0 * f64::EPSILON,
            "bead {i}: {} vs {re_w}",
            at.reynolds_rotation[i]
        );
    }
    eprintln!(
        "worst relative errors in ε: u {}, Re_p {}, Re_ω {}",
        worst[0], worst[1], worst[2]
    );
}

/// A data array as read back: its name, components per point or cell, and values.
type Array = (String, usize, Vec<f64>);

/// The point and cell arrays of a frame.
fn arrays(vtk: &Vtk) -> (Vec<Array>, Vec<Array>) {
    let to_list = |attrs: &[Attribute]| {
        attrs
            .iter()
            .map(|a| match a {
                Attribute::DataArray(a) => (
                    a.name.clone(),
                    a.elem.num_comp() as usize,
                    a.data.clone().cast_into::<f64>().expect("doubles"),
                ),
                Attribute::Field { .. } => panic!("unexpected FIELD attribute"),
            })
            .collect::<Vec<_>>()
    };
    let data = match &vtk.data {
        DataSet::UnstructuredGrid { pieces, .. } => match &pieces[0] {
            Piece::Inline(p) => &p.data,
            _ => panic!("inline piece expected"),
        },
        DataSet::RectilinearGrid { pieces, .. } => match &pieces[0] {
            Piece::Inline(p) => &p.data,
            _ => panic!("inline piece expected"),
        },
        other => panic!("unexpected data set {other:?}"),
    };
    (to_list(&data.point), to_list(&data.cell))
}

#[test]
fn a_run_writes_the_app_c2_fields_and_residuals() {
    let case = small_case();
    let out = out_dir("c2");
    run(&case, Path::new("."), &out, &mut Quiet).unwrap();
    // Particles: the fields, their component counts, Re_p from the frame's own arrays.
    let vtk = Vtk::import(out.join("particles_00002.vtk")).unwrap();
    let (points, _) = arrays(&vtk);
    let names: Vec<(&str, usize)> = points.iter().map(|(n, c, _)| (n.as_str(), *c)).collect();
    assert_eq!(
        names,
        [
            ("id", 1),
            ("radius", 1),
            ("velocity", 3),
            ("angular_velocity", 3),
            ("force", 3),
            ("torque", 3),
            ("dipole", 3),
            ("fluid_voidage", 1),
            ("fluid_velocity", 3),
            ("reynolds", 1),
            ("reynolds_rotation", 1),
        ]
    );
    let get = |name: &str| &points.iter().find(|(n, _, _)| n == name).unwrap().2;
    let (v, u, re) = (get("velocity"), get("fluid_velocity"), get("reynolds"));
    let (rho, mu) = (case.fluid.density, case.fluid.viscosity);
    let d_p = 2.0 * get("radius")[0];
    let n = re.len();
    assert_eq!(n, 300);
    let mut moving = 0;
    for i in 0..n {
        let slip = Vec3::new(
            u[3 * i] - v[3 * i],
            u[3 * i + 1] - v[3 * i + 1],
            u[3 * i + 2] - v[3 * i + 2],
        );
        let want = rho * d_p * slip.norm() / mu;
        assert!(
            rel(re[i], want) <= 8.0 * f64::EPSILON,
            "bead {i}: {} vs {want}",
            re[i]
        );
        moving += usize::from(re[i] > 0.0);
        let eps = get("fluid_voidage")[i];
        assert!(eps > 0.0 && eps <= 1.0, "bead {i}: ε {eps}");
        assert!(get("reynolds_rotation")[i].is_finite() && get("reynolds_rotation")[i] >= 0.0);
    }
    assert!(moving > n / 2, "only {moving} of {n} beads see a slip");
    // Fluid: Σ|residual_mass| over the pressure-correction cells = the series' last
    // mass_residual_after (the last frame and the last row are both at t = 0.05 s).
    let vtk = Vtk::import(out.join("fluid_00002.vtk")).unwrap();
    let (_, cells) = arrays(&vtk);
    let residual = &cells
        .iter()
        .find(|(n, _, _)| n == "residual_mass")
        .unwrap()
        .2;
    let [li, lj, lk] = case.column.cells;
    assert_eq!(residual.len(), li * lj * lk);
    let mut sum = 0.0;
    for k in 0..lk {
        for j in 0..lj - 1 {
            for i in 0..li {
                sum += residual[(k * lj + j) * li + i].abs();
            }
        }
    }
    let series = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let lines: Vec<&str> = series.lines().collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let last: Vec<&str> = lines.last().unwrap().split(',').collect();
    let col = |name: &str| -> f64 {
        let at = header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        last[at].parse().unwrap()
    };
    assert_eq!(col("time_s"), 0.05);
    let after = col("mass_residual_after_m3_per_s");
    let cells_summed = (li * (lj - 1) * lk) as f64;
    eprintln!(
        "Σ|residual_mass| {sum:e} m³/s against mass_residual_after {after:e}: {:.2} ε relative",
        rel(sum, after) / f64::EPSILON
    );
    assert!(
        rel(sum, after) <= 2.0 * cells_summed * f64::EPSILON,
        "Σ|residual_mass| {sum} against mass_residual_after {after}"
    );
    assert!(after > 0.0);
    for name in ["residual_ux_n", "residual_uy_n", "residual_uz_n"] {
        let r = col(name);
        assert!(r.is_finite() && r >= 0.0, "{name} = {r}");
    }
    assert!(
        col("residual_uy_n") > 0.0,
        "the upflow's momentum residual is not zero"
    );
    // The probe: pressures from the fluid frame's centre column (cells are x fastest).
    let pressure = &cells.iter().find(|(n, _, _)| n == "pressure").unwrap().2;
    let (ic, kc) = (li.div_ceil(2), lk.div_ceil(2));
    let rows = common::numeric_csv(
        &out.join("probe_00002.csv"),
        "time_s,y_m,pressure_pa,p_dynamic_pa,in_window",
    );
    assert_eq!(rows.len(), lj);
    let h = col("bed_height_m");
    let dy = case.column.height / lj as f64;
    let (rho_f, gmag) = (case.fluid.density, Vec3::from(case.gravity.g).norm());
    let centre: Vec<(f64, f64)> = (0..lj)
        .map(|j| {
            (
                (j as f64 + 0.5) * dy,
                pressure[((kc - 1) * lj + j) * li + ic - 1],
            )
        })
        .collect();
    let above = centre.iter().position(|&(y, _)| y >= h).unwrap();
    assert!(above > 0, "the bed is above the first row's centre");
    let ((y0, p0), (y1, p1)) = (centre[above - 1], centre[above]);
    let p_h = p0 + (p1 - p0) * (h - y0) / (y1 - y0);
    let scale = centre.iter().map(|&(_, p)| p.abs()).fold(0.0, f64::max);
    let [lo, hi] = case.output.probe_window;
    let mut window = Vec::new();
    for (row, &(y, p)) in rows.iter().zip(&centre) {
        assert_eq!(row[0], 0.05);
        assert!((row[1] - y).abs() <= 1e-15, "y {} vs {y}", row[1]);
        assert_eq!(row[2], p, "pressure at y = {y}");
        let want = p - p_h - rho_f * gmag * (h - y);
        assert!(
            (row[3] - want).abs() <= 1e-12 * scale,
            "P_d {} vs {want} at y = {y}",
            row[3]
        );
        assert_eq!(row[4] == 1.0, lo < y && y < hi, "in_window at y = {y}");
        if row[4] == 1.0 {
            window.push((row[1], row[3]));
        }
    }
    let m = window.len() as f64;
    let (sy, sp) = window
        .iter()
        .fold((0.0, 0.0), |(a, b), &(y, p)| (a + y, b + p));
    let (my, mp) = (sy / m, sp / m);
    let (num, den) = window.iter().fold((0.0, 0.0), |(a, b), &(y, p)| {
        (a + (y - my) * (p - mp), b + (y - my) * (y - my))
    });
    let slope = num / den;
    let gradient = col("probe_gradient_pa_per_m");
    eprintln!(
        "probe slope {slope} Pa/m on {m} rows against probe_gradient {gradient}: {:.1e} relative",
        rel(slope, gradient)
    );
    assert!(
        rel(slope, gradient) <= 1e-12,
        "the probe's slope {slope} against the series' probe_gradient {gradient}"
    );
    let _ = std::fs::remove_dir_all(out);
}
