//! What a run writes with its frames: the VTK frames, the virtual probe's profile and App.
//! E's radial map.

use std::path::Path;

use super::assemble::*;
use super::checkpoint::RunCounters;
use super::coupled::{Coupled, RunError};
use super::records::SeriesRow;
use crate::Vec3;
use crate::analysis::RadialMap;
use crate::case::Case;
use crate::fluid::Field;
use crate::output::vtk;
use crate::particles::Domain;

/// The bed height of the run's present state, m ([`bed_height_95`]).
pub(super) fn bed_height_of(run: &Coupled, case: &Case) -> Result<f64, RunError> {
    bed_height_95(run.engine().state().positions(), case)
}

/// The run's radial map reaches 8 r_p (four diameters, the "multiples of the particle
/// radius" of Fig. E.2).
pub const RADIAL_EXTENT_RP: f64 = 8.0;

/// Sectors of the run's radial map: out to [`RADIAL_EXTENT_RP`], 32 radial sectors of r_p/4
/// and 18 polar sectors of 10°.
pub(super) fn radial_map(case: &Case) -> Result<RadialMap, RunError> {
    radial_map_of(case, RADIAL_EXTENT_RP)
}

/// A radial map of the case's beads out to `extent_rp` particle radii, in radial sectors of
/// r_p/4 (so `4 extent_rp` of them; `extent_rp` a positive multiple of 1/4) and 18 polar
/// sectors of 10°: the run's sectors ([`RADIAL_EXTENT_RP`]) or any other reach.
pub fn radial_map_of(case: &Case, extent_rp: f64) -> Result<RadialMap, RunError> {
    let n_r = 4.0 * extent_rp;
    if !(n_r.is_finite() && n_r >= 1.0 && n_r.fract() == 0.0 && n_r <= 1e6) {
        return Err(RunError::BadOption {
            option: "the radial map's extent",
            value: format!("{extent_rp} r_p"),
            allowed: "a positive multiple of 1/4 particle radius (sectors of r_p/4)",
        });
    }
    Ok(RadialMap::new(
        extent_rp * case.particles.radius,
        n_r as usize,
        18,
    )?)
}

/// The polar axis of the case's radial map: the applied field b0, or y without a field.
pub fn radial_axis(case: &Case) -> Vec3 {
    let b0 = Vec3::from(case.magnetic_field.b0);
    if case.magnetic_field.enabled && b0.norm() > 0.0 {
        b0
    } else {
        Vec3::y()
    }
}

/// Adds the beads at `positions` (m) as one frame of the case's radial map: the polar axis
/// [`radial_axis`], the box the bed (the column `domain` up to the beads' 95 % bed height,
/// [`bed_height_95`]), so the number density is the bed's and no centre sits within r_max of
/// a wall, the floor or the bed's surface. A run adds its frames so; `magbed radial` adds a
/// checkpoint's beads so.
pub fn add_radial_frame_of(
    map: &mut RadialMap,
    positions: &[Vec3],
    case: &Case,
    domain: &Domain,
) -> Result<(), RunError> {
    let mut hi = domain.hi;
    let height = bed_height_95(positions, case)?;
    if height > domain.lo.y {
        hi.y = height.min(domain.hi.y);
    }
    map.add_frame(positions, radial_axis(case), domain.lo, hi)?;
    Ok(())
}

/// Adds the present frame to the run's radial map if `output.radial_start` is reached
/// ([`add_radial_frame_of`]).
pub(super) fn add_radial_frame(
    run: &Coupled,
    case: &Case,
    c: &mut RunCounters,
) -> Result<(), RunError> {
    if run.fluid().state.time < case.output.radial_start - 1e-12 {
        return Ok(());
    }
    let domain = run.engine().config().domain;
    add_radial_frame_of(
        &mut c.radial,
        run.engine().state().positions(),
        case,
        &domain,
    )
}

/// Writes `radial_map.csv` of the run's map (atomically; [`write_radial_map_of`]); nothing
/// for a map without centres.
pub(super) fn write_radial_map(map: &RadialMap, out: &Path) -> Result<(), RunError> {
    if map.centres == 0 {
        return Ok(());
    }
    write_radial_map_of(map, RADIAL_EXTENT_RP, out)
}

/// Writes `radial_map.csv` into the folder `out` (atomically): one row per sector, `r_lo`,
/// `r_hi` (in particle radii, the map reaching `extent_rp`), `theta_lo`, `theta_hi`
/// (degrees from the field axis), the mean neighbour count per particle (App. E's map) and
/// the count normalised by the sector volume and the bed's number density (1 for a random
/// bed; docs/DEVIATIONS.md R-8).
pub fn write_radial_map_of(map: &RadialMap, extent_rp: f64, out: &Path) -> Result<(), RunError> {
    let (counts, density) = (map.mean_counts(), map.density());
    let mut text = String::from("r_lo_rp,r_hi_rp,theta_lo_deg,theta_hi_deg,mean_count,density\n");
    let dr = extent_rp / map.n_r as f64;
    let dt = 180.0 / map.n_theta as f64;
    for ir in 0..map.n_r {
        for it in 0..map.n_theta {
            let k = ir * map.n_theta + it;
            text.push_str(&format!(
                "{},{},{},{},{},{}\n",
                ir as f64 * dr,
                (ir + 1) as f64 * dr,
                it as f64 * dt,
                (it + 1) as f64 * dt,
                counts[k],
                density[k]
            ));
        }
    }
    crate::output::write_atomically(&out.join("radial_map.csv"), text.as_bytes())?;
    Ok(())
}

/// Writes `particles_{label}.vtk` and `fluid_{label}.vtk` (the label a zero-padded frame
/// number, or `last_good`).
pub(super) fn write_frames(
    run: &Coupled,
    case: &Case,
    out: &Path,
    label: &str,
) -> Result<(), RunError> {
    let label = match label.parse::<usize>() {
        Ok(frame) => format!("{frame:05}"),
        Err(_) => label.to_string(),
    };
    let st = run.engine().state();
    let time = crate::output::series::frame_time(run.fluid().state.time, run.fluid().config.dt);
    let title = format!("magbed t = {time} s");
    let radius = vec![st.species().radius(); st.len()];
    let at = run.particle_fluid()?;
    let particles = vtk::particles(
        &title,
        st.positions(),
        &[
            ("id", vtk::Field::Index(st.ids())),
            ("radius", vtk::Field::Scalar(&radius)),
            ("velocity", vtk::Field::Vector(st.velocities())),
            ("angular_velocity", vtk::Field::Vector(st.spins())),
            ("force", vtk::Field::Vector(st.forces())),
            ("torque", vtk::Field::Vector(st.torques())),
            ("dipole", vtk::Field::Vector(st.moments())),
            ("fluid_voidage", vtk::Field::Scalar(&at.voidage)),
            ("fluid_velocity", vtk::Field::Vector(&at.velocity)),
            ("reynolds", vtk::Field::Scalar(&at.reynolds)),
            (
                "reynolds_rotation",
                vtk::Field::Scalar(&at.reynolds_rotation),
            ),
        ],
    )?;
    let format = case.output.vtk_format;
    let (p_ext, g_ext) = format.extensions();
    let particles_file = format!("particles_{label}.{p_ext}");
    format.write(particles, &out.join(&particles_file))?;
    let g = run.fluid().grid;
    let s = &run.fluid().state;
    let interior = |f: &Field| -> Vec<f64> { interior_cells(&g, |c| f.at(c)) };
    let velocity = interior_cells(&g, |c| {
        let u = crate::fluid::interpolate::velocity_at_cell([&s.u[0], &s.u[1], &s.u[2]], c);
        Vec3::new(u[0], u[1], u[2])
    });
    // FLUID.RESIDUAL.MASS (App. C.2): each cell's continuity imbalance (Eq. 4.2-19, m³/s)
    // as the last correction left it; the outlet row, where P' = 0 (Table 4.4), is not part
    // of the pressure-correction system, and the time series' `mass_residual_after` sums
    // the magnitudes of the others.
    let residual = interior_cells(&g, |c| {
        crate::fluid::pressure::continuity(
            &g,
            &s.eps,
            &s.eps_old,
            [&s.u[0], &s.u[1], &s.u[2]],
            run.fluid().config.dt,
            c,
        )
    });
    let grid_frame = vtk::grid(
        &title,
        Vec3::zeros(),
        Vec3::new(g.spacing[0], g.spacing[1], g.spacing[2]),
        g.cells,
        &[
            ("voidage", vtk::Field::Scalar(&interior(&s.eps))),
            ("pressure", vtk::Field::Scalar(&interior(&s.p))),
            ("fluid_velocity", vtk::Field::Vector(&velocity)),
            ("residual_mass", vtk::Field::Scalar(&residual)),
        ],
    )?;
    let fluid_file = format!("fluid_{label}.{g_ext}");
    format.write(grid_frame, &out.join(&fluid_file))?;
    let probe = probe_csv(run, case)?;
    crate::output::write_atomically(&out.join(format!("probe_{label}.csv")), probe.as_bytes())?;
    // The numbered frames go into ParaView's time series; `last_good` is not one of them.
    if label.parse::<usize>().is_ok() {
        use crate::output::series::record;
        record(
            out,
            &format!("particles.{p_ext}.series"),
            &particles_file,
            time,
        )?;
        record(out, &format!("fluid.{g_ext}.series"), &fluid_file, time)?;
    }
    Ok(())
}

/// `value` at every interior cell `[i, j, k]` of `g`, in VTK's order (i fastest, then j, k).
pub(super) fn interior_cells<T>(
    g: &crate::fluid::Grid,
    mut value: impl FnMut([usize; 3]) -> T,
) -> Vec<T> {
    let mut v = Vec::with_capacity(g.cells[0] * g.cells[1] * g.cells[2]);
    for k in 1..=g.cells[2] {
        for j in 1..=g.cells[1] {
            for i in 1..=g.cells[0] {
                v.push(value([i, j, k]));
            }
        }
    }
    v
}

/// The fluid cell `(i, k)` the virtual pressure probe reads along y: the centre column
/// (for an even count, the cell just below the centre plane).
pub(super) fn probe_column(g: &crate::fluid::Grid) -> (usize, usize) {
    (g.cells[0].div_ceil(2), g.cells[2].div_ceil(2))
}

/// What the virtual pressure probe reads: `(y, P)` at each cell row of the centre column
/// ([`probe_column`]), bottom to top (m, Pa).
pub(super) fn probe_pressures(run: &Coupled) -> Vec<(f64, f64)> {
    let g = run.fluid().grid;
    let (ic, kc) = probe_column(&g);
    let p = &run.fluid().state.p;
    (1..=g.cells[1])
        .map(|j| (g.cell_centre(1, j), p.at([ic, j, kc])))
        .collect()
}

/// The virtual pressure probe's profile of a frame, as CSV (`probe_NNNNN.csv`): per cell row
/// of the centre column, bottom to top, `time` (s), `y` (the cell centre, m), `pressure`
/// (P, Pa), `p_dynamic` (Eq. 5.1-1 as D-11 reads it: `P_d = P − P_h − ρf g (h − y)`, Pa, with
/// h the bed height of the time series and P_h the centre-line pressure interpolated
/// linearly to y = h, so P_d(h) = 0) and `in_window` (1 where `output.probe_window` holds y,
/// the rows whose least-squares slope gives the time series' `probe_gradient` and, by
/// Eq. 5.1-2, `probe_voidage`; 0 elsewhere). The profiles of Figs. 5.1–5.4 and D.1–D.56.
pub(super) fn probe_csv(run: &Coupled, case: &Case) -> Result<String, RunError> {
    let rows = probe_pressures(run);
    let h = bed_height_of(run, case)?;
    let p_h = match rows.iter().position(|&(y, _)| y >= h) {
        Some(0) => rows[0].1,
        None => rows[rows.len() - 1].1,
        Some(n) => {
            let ((y0, p0), (y1, p1)) = (rows[n - 1], rows[n]);
            p0 + (p1 - p0) * (h - y0) / (y1 - y0)
        }
    };
    let rho_f = case.fluid.density;
    let gmag = Vec3::from(case.gravity.g).norm();
    let [lo, hi] = case.output.probe_window;
    let t = crate::output::series::frame_time(run.fluid().state.time, run.fluid().config.dt);
    let mut text = String::from("time_s,y_m,pressure_pa,p_dynamic_pa,in_window\n");
    for (y, pressure) in rows {
        let p_d = crate::bed::dynamic_pressure(pressure, p_h, rho_f, gmag, y, h)?;
        let inside = u8::from(lo < y && y < hi);
        text.push_str(&format!("{t},{y},{pressure},{p_d},{inside}\n"));
    }
    Ok(text)
}

/// The row of `timeseries.csv` after a fluid step: what the run measures of its bed and its
/// fluid then ([`SeriesRow`]'s fields).
pub(super) fn series_row(
    run: &Coupled,
    report: &super::CoupledReport,
    case: &Case,
) -> Result<SeriesRow, RunError> {
    let st = run.engine().state();
    let c = &case.column;
    let height = bed_height_of(run, case)?;
    let voidage = voidage_below(st.len(), st.species().volume(), case, height);
    let voidage_interior = interior_voidage_below(st.positions(), case, height)?;
    let centre = probe_pressures(run);
    let drop = centre[0].1 - centre[centre.len() - 1].1;
    let rho_f = case.fluid.density;
    let gmag = Vec3::from(case.gravity.g).norm();
    // P_d = P − P_h − ρf g (h − y) up to a constant (Eq. 5.1-1, D-11): the slope is all
    // Eq. 5.1-2 needs.
    let profile: Vec<(f64, f64)> = centre
        .iter()
        .map(|&(y, p)| (y, p + rho_f * gmag * y))
        .collect();
    let window = (case.output.probe_window[0], case.output.probe_window[1]);
    let probe_gradient = crate::bed::pressure::dynamic_pressure_slope(&profile, window).ok();
    let probe_voidage = probe_gradient.and_then(|slope| {
        crate::bed::voidage_from_gradient(slope, case.particles.density, rho_f, gmag).ok()
    });
    let passes = &report.fluid.passes;
    let counts = run.engine().last_report().counts;
    let buoyant_weight =
        st.len() as f64 * (case.particles.density - rho_f) * st.species().volume() * gmag;
    let up = -Vec3::from(case.gravity.g) / gmag;
    let (y_first, y_top) = (centre[0].0, centre[centre.len() - 1].0);
    let dynamic_drop = drop - rho_f * gmag * (y_top - y_first);
    let (weight_carried, dp_over_weight) = if buoyant_weight > 0.0 {
        (
            -report.force_on_fluid.dot(&up) / buoyant_weight,
            dynamic_drop * c.width * c.depth / buoyant_weight,
        )
    } else {
        (0.0, 0.0)
    };
    Ok(SeriesRow {
        // As the frames show it (the run's own time is unchanged).
        time: crate::output::series::frame_time(run.fluid().state.time, run.fluid().config.dt),
        inlet_factor: run.fluid().inlet.factor.at(run.fluid().state.time),
        bed_height: height,
        voidage_from_height: voidage,
        pressure_drop: drop,
        weight_carried,
        dp_over_weight,
        probe_voidage,
        probe_gradient,
        contacts_pp: counts.particle_particle,
        contacts_pw: counts.particle_wall,
        mass_residual: passes.first().map_or(0.0, |p| p.mass_residual),
        mass_residual_after: passes.last().map_or(0.0, |p| p.mass_residual_after),
        residual_ux: passes.last().map_or(0.0, |p| p.sor[0].residual),
        residual_uy: passes.last().map_or(0.0, |p| p.sor[1].residual),
        residual_uz: passes.last().map_or(0.0, |p| p.sor[2].residual),
        pc_sweeps: passes.last().map_or(0, |p| p.sor[3].iter),
        lift_skipped: report.lift_skipped,
        torque_extrapolated: report.torque_extrapolated,
        list_rebuilds: report.list_rebuilds,
        exchange_stiffness: report.explicit_exchange.map(|e| e.value),
        exchange_voidage: report.explicit_exchange.map(|e| e.voidage),
        drag_stiffness: report.explicit_drag.map(|d| d.value),
        voidage_interior,
    })
}
