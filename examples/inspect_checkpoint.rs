//! Prints what a checkpoint holds: time, counters, the fastest particles and the largest
//! fluid velocities with their nodes — for looking into a failed run's last good state.
//!
//! `cargo run --release --example inspect_checkpoint -- RUN/checkpoints/checkpoint_NNNNNNNN.mbck`

use std::path::PathBuf;

use magbed::fluid::Field;
use magbed::run::Checkpoint;

fn largest(f: &Field) -> (f64, [usize; 3]) {
    let [_, nj, nk] = f.dims;
    let (n, v) = f
        .data
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |(bn, bv), (n, v)| {
            if v.abs() > bv.abs() {
                (n, *v)
            } else {
                (bn, bv)
            }
        });
    (v, [n / (nj * nk), (n / nk) % nj, n % nk])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = PathBuf::from(
        std::env::args()
            .nth(1)
            .ok_or("usage: inspect_checkpoint FILE")?,
    );
    let ck = Checkpoint::read(&path)?;
    let s = &ck.state;
    println!(
        "t = {} s, fluid steps {}, particle steps {}, frames {}",
        s.fluid.time,
        ck.counters.fluid_steps,
        s.engine.step_count(),
        ck.counters.frames
    );
    let st = s.engine.state();
    let mut speeds: Vec<(f64, usize)> = st
        .velocities()
        .iter()
        .enumerate()
        .map(|(k, v)| (v.norm(), k))
        .collect();
    speeds.sort_by(|a, b| b.0.total_cmp(&a.0));
    for &(v, k) in speeds.iter().take(5) {
        let x = st.positions()[k];
        println!(
            "particle {} at ({:.4}, {:.4}, {:.4}) m: |v| = {v:.4} m/s, v = {:?}",
            st.ids()[k],
            x.x,
            x.y,
            x.z,
            st.velocities()[k].as_slice()
        );
    }
    for (name, f) in [
        ("u_x", &s.fluid.u[0]),
        ("u_y", &s.fluid.u[1]),
        ("u_z", &s.fluid.u[2]),
        ("p", &s.fluid.p),
        ("force_y", &s.fluid.force[1]),
        ("drag_y", &s.fluid.drag[1]),
    ] {
        let (v, node) = largest(f);
        println!("largest |{name}| = {v:.5e} at node {node:?}");
    }
    let (emin, node) =
        s.fluid
            .eps
            .data
            .iter()
            .enumerate()
            .fold(
                (f64::INFINITY, 0),
                |(b, bn), (n, e)| if *e < b { (*e, n) } else { (b, bn) },
            );
    let [_, nj, nk] = s.fluid.eps.dims;
    println!(
        "smallest ε = {emin:.4} at node {:?}",
        [node / (nj * nk), (node / nk) % nj, node % nk]
    );
    Ok(())
}
