//! What a packed bed is made of: its voidage inside a box (exact sphere–box volumes), the mean
//! number of contacts per bead (coordination number) and the overlaps of its soft contacts.
//! These are the figures a settled bed is checked against published random packings of
//! frictional spheres (Silbert 2010: at jamming, solid fraction from ≈ 0.64 at μ = 0 down
//! to ≈ 0.55 as μ → ∞, coordination from ≈ 6 down to ≈ 4).

use crate::Vec3;
use crate::error::{ModelError, Result, finite_vec, positive};
use crate::voidage::sphere_box::sphere_box_volume;

const MODEL: &str = "packing";

/// The figures of a packing of equal spheres ([`packing_figures`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PackingFigures {
    /// Voidage of the box `1 − V_solid/V_box`, the solid volume of every sphere cut exactly
    /// by the box.
    pub voidage: f64,
    /// Beads whose centres lie in the box.
    pub beads: usize,
    /// Mean number of bead–bead contacts (centre distance < d_p) of the beads in the box;
    /// their partners may lie outside it.
    pub coordination: f64,
    /// Beads in the box without any bead–bead contact (rattlers).
    pub rattlers: usize,
    /// The largest overlap `d_p − |x_i − x_j|` of any pair in the whole bed, over d_p.
    pub max_overlap: f64,
    /// The mean overlap of the contacts counted in `coordination`, over d_p (0 without
    /// contacts).
    pub mean_overlap: f64,
}

/// The voidage `1 − V_solid/V_box` of spheres of `radius` (m, > 0) centred at `centres` (m,
/// finite) in the box `[lo, hi]` (m, lo < hi on every axis), each sphere's volume cut exactly
/// by the box: [`PackingFigures::voidage`] without the contact figures (O(N), no cell list).
pub fn box_voidage(centres: &[Vec3], radius: f64, lo: Vec3, hi: Vec3) -> Result<f64> {
    positive(MODEL, "radius", radius)?;
    finite_vec(MODEL, "box lo", lo)?;
    finite_vec(MODEL, "box hi", hi)?;
    if (0..3).any(|a| hi[a] <= lo[a]) {
        return Err(ModelError::Undefined {
            model: MODEL,
            reason: format!("the box [{lo:?}, {hi:?}] is empty: lo must be below hi on every axis"),
        });
    }
    let mut solid = 0.0;
    for &c in centres {
        finite_vec(MODEL, "centre", c)?;
        if (0..3).all(|a| c[a] + radius > lo[a] && c[a] - radius < hi[a]) {
            solid += sphere_box_volume(c, radius, lo, hi)?;
        }
    }
    Ok(1.0 - solid / (hi - lo).product())
}

/// The figures of spheres of `radius` (m, > 0) centred at `centres` (m, finite) in the box
/// `[lo, hi]` (m, lo < hi on every axis).
///
/// Pairs are found through a cell list of cells one diameter wide (O(N)); the result does
/// not depend on the beads' order apart from the rounding of the sums.
///
/// ```
/// use magbed::Vec3;
/// use magbed::analysis::packing::packing_figures;
/// // Two beads of 1 mm radius touching with a 1 % overlap, in a box around both.
/// let x = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.00198, 0.0, 0.0)];
/// let f = packing_figures(&x, 1e-3, Vec3::repeat(-0.01), Vec3::repeat(0.01)).unwrap();
/// assert_eq!(f.beads, 2);
/// assert_eq!(f.coordination, 1.0);
/// assert!((f.max_overlap - 0.01).abs() < 1e-12);
/// ```
pub fn packing_figures(
    centres: &[Vec3],
    radius: f64,
    lo: Vec3,
    hi: Vec3,
) -> Result<PackingFigures> {
    // The argument checks are box_voidage's.
    let voidage = box_voidage(centres, radius, lo, hi)?;
    let d = 2.0 * radius;

    // The cell list over the beads' bounding box.
    let (mut min, mut max) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    for c in centres {
        min = min.inf(c);
        max = max.sup(c);
    }
    let dims: [usize; 3] = if centres.is_empty() {
        [1, 1, 1]
    } else {
        [0, 1, 2].map(|a| (((max[a] - min[a]) / d).floor() as usize + 1).min(1 << 10))
    };
    let cell_of = |c: &Vec3| -> [usize; 3] {
        [0, 1, 2].map(|a| (((c[a] - min[a]) / d) as usize).min(dims[a] - 1))
    };
    let flat = |q: [usize; 3]| (q[2] * dims[1] + q[1]) * dims[0] + q[0];
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
    for (i, c) in centres.iter().enumerate() {
        cells[flat(cell_of(c))].push(i);
    }
    let inside = |c: &Vec3| (0..3).all(|a| c[a] >= lo[a] && c[a] < hi[a]);
    let (mut beads, mut contacts, mut rattlers) = (0usize, 0usize, 0usize);
    let (mut max_overlap, mut overlap_sum) = (0.0f64, 0.0f64);
    for (i, c) in centres.iter().enumerate() {
        let q = cell_of(c);
        let counted = inside(c);
        let mut own = 0usize;
        for dz in -1i64..=1 {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let n = [q[0] as i64 + dx, q[1] as i64 + dy, q[2] as i64 + dz];
                    if (0..3).any(|a| n[a] < 0 || n[a] >= dims[a] as i64) {
                        continue;
                    }
                    for &j in &cells[flat([n[0] as usize, n[1] as usize, n[2] as usize])] {
                        if j == i {
                            continue;
                        }
                        let r = (centres[j] - c).norm();
                        if r < d {
                            let overlap = (d - r) / d;
                            max_overlap = max_overlap.max(overlap);
                            if counted {
                                own += 1;
                                overlap_sum += overlap;
                            }
                        }
                    }
                }
            }
        }
        if counted {
            beads += 1;
            contacts += own;
            rattlers += usize::from(own == 0);
        }
    }
    Ok(PackingFigures {
        voidage,
        beads,
        coordination: if beads > 0 {
            contacts as f64 / beads as f64
        } else {
            0.0
        },
        rattlers,
        max_overlap,
        mean_overlap: if contacts > 0 {
            overlap_sum / contacts as f64
        } else {
            0.0
        },
    })
}
