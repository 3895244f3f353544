//! The state of N equal spheres, laid out as a structure of arrays for sequential access, and
//! the thesis's initial conditions (Ch. 4.3.2: `v = ω = 0`; positions from a close pack, a
//! random fill without overlaps, or a file).

use std::path::Path;

use super::{ParticleError, Result};
use crate::Vec3;
use crate::collision::Wall;
use crate::error::{ModelError, finite, finite_vec, positive};
use crate::properties::Particle;

const STATE: &str = "particle state";

/// The column the particles live in: an axis-aligned box `lo ≤ x ≤ hi` (m). Its six faces are
/// the walls of the contact model (x: the width, y: the height, z: the thickness).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Domain {
    /// Lower corner, m.
    pub lo: Vec3,
    /// Upper corner, m.
    pub hi: Vec3,
}

impl Domain {
    /// A box with corners `lo`, `hi` (m); every component finite and `hi > lo` componentwise.
    pub fn new(lo: Vec3, hi: Vec3) -> Result<Self> {
        finite_vec("domain", "lo", lo)?;
        finite_vec("domain", "hi", hi)?;
        for a in 0..3 {
            if hi[a] <= lo[a] {
                return Err(ModelError::OutOfRange {
                    model: "domain",
                    quantity: "hi - lo",
                    value: hi[a] - lo[a],
                    allowed: "> 0 in every direction",
                }
                .into());
            }
        }
        Ok(Domain { lo, hi })
    }

    /// The thesis's column: 0.10 m wide (x), 0.45 m high (y), 0.05 m thick (z), corner at the
    /// origin (Ch. 3, App. B.4).
    pub fn column() -> Self {
        Domain {
            lo: Vec3::zeros(),
            hi: Vec3::new(0.10, 0.45, 0.05),
        }
    }

    /// Whether the point lies in the closed box.
    pub fn contains(&self, x: &Vec3) -> bool {
        (0..3).all(|a| x[a] >= self.lo[a] && x[a] <= self.hi[a])
    }

    /// The six faces as [`Wall`]s with normals into the box, in the order the engine keeps
    /// their histories: x-low, x-high, y-low (floor), y-high, z-low, z-high.
    pub fn walls(&self) -> [Wall; 6] {
        let mut out = [Wall {
            point: Vec3::zeros(),
            normal: Vec3::x(),
        }; 6];
        for a in 0..3 {
            let mut n = Vec3::zeros();
            n[a] = 1.0;
            out[2 * a] = Wall {
                point: self.lo,
                normal: n,
            };
            out[2 * a + 1] = Wall {
                point: self.hi,
                normal: -n,
            };
        }
        out
    }
}

/// A small deterministic pseudo-random generator (SplitMix64: a Weyl sequence with step
/// `0x9E3779B97F4A7C15` passed through a 64-bit finaliser). Used only to place particles;
/// the same seed always gives the same sequence on every platform.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)` with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The state of N equal spheres of one species (the thesis's beads are all equal).
///
/// Arrays (one entry per particle, same order): permanent `id`, position `x` (m), velocity `v`
/// (m/s), spin `omega` (rad/s), the force `force` (N) and torque `torque` (N·m) of the last
/// step, caller-supplied external force and torque `f_ext`, `t_ext` (N, N·m; e.g. the fluid's,
/// zero by default, added every step), the dipole moment `moment` (A·m²), the integrator
/// history `a_prev`, `alpha_prev`, `v_prev` (m/s², rad/s², m/s) and the tangential history of
/// each particle's contact with each of the six walls `wall_delta_t` (m, order of
/// [`Domain::walls`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ParticleState {
    pub(crate) species: Particle,
    pub(crate) id: Vec<u32>,
    pub(crate) x: Vec<Vec3>,
    pub(crate) v: Vec<Vec3>,
    pub(crate) omega: Vec<Vec3>,
    pub(crate) force: Vec<Vec3>,
    pub(crate) torque: Vec<Vec3>,
    pub(crate) f_ext: Vec<Vec3>,
    pub(crate) t_ext: Vec<Vec3>,
    /// Caller-supplied implicit drag coefficient `K` per particle (kg/s): the forward-Euler
    /// step solves `m v' = m v + Δt (F − K v')` (empty or zero: none). Set before every step
    /// by its user, so not part of a checkpoint.
    #[serde(skip)]
    pub(crate) k_ext: Vec<f64>,
    pub(crate) moment: Vec<Vec3>,
    pub(crate) a_prev: Vec<Vec3>,
    pub(crate) alpha_prev: Vec<Vec3>,
    pub(crate) v_prev: Vec<Vec3>,
    /// Whether `a_prev`, `alpha_prev`, `v_prev` hold a previous step (false before the first).
    pub(crate) has_history: bool,
    pub(crate) wall_delta_t: Vec<[Vec3; 6]>,
    /// Bit w set when `wall_delta_t[i][w]` may be non-zero (so the far-from-wall majority
    /// costs one byte per step, not 144).
    pub(crate) wall_touch: Vec<u8>,
}

/// Checks a species: `d_p > 0`, `ρ_p > 0`, `χ_P ≥ 0`, all finite.
pub(crate) fn check_species(p: &Particle) -> Result<()> {
    positive(STATE, "d_p", p.d_p)?;
    positive(STATE, "rho_p", p.rho_p)?;
    finite(STATE, "chi_p", p.chi_p)?;
    if p.chi_p < 0.0 {
        return Err(ModelError::OutOfRange {
            model: STATE,
            quantity: "chi_p",
            value: p.chi_p,
            allowed: ">= 0",
        }
        .into());
    }
    Ok(())
}

impl ParticleState {
    /// N particles of `species` at `positions` (m), at rest: `v = ω = 0` (Ch. 4.3.2), no
    /// integrator history, zero moments and contact histories. Ids are `0..N` in the order
    /// given. Errors: an invalid species, a non-finite position, or more than `u32::MAX`
    /// particles.
    pub fn at_rest(species: Particle, positions: Vec<Vec3>) -> Result<Self> {
        check_species(&species)?;
        for p in &positions {
            finite_vec(STATE, "x", *p)?;
        }
        let n = positions.len();
        if u32::try_from(n).is_err() {
            return Err(ParticleError::Placement {
                reason: format!("{n} particles exceed the id range (u32)"),
            });
        }
        let z = vec![Vec3::zeros(); n];
        Ok(ParticleState {
            species,
            id: (0..n as u32).collect(),
            x: positions,
            v: z.clone(),
            omega: z.clone(),
            force: z.clone(),
            torque: z.clone(),
            f_ext: Vec::new(),
            k_ext: Vec::new(),
            t_ext: Vec::new(),
            moment: z.clone(),
            a_prev: z.clone(),
            alpha_prev: z.clone(),
            v_prev: z,
            has_history: false,
            wall_delta_t: vec![[Vec3::zeros(); 6]; n],
            wall_touch: vec![0; n],
        })
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// The species.
    pub fn species(&self) -> &Particle {
        &self.species
    }
    /// Permanent ids, in array order.
    pub fn ids(&self) -> &[u32] {
        &self.id
    }
    /// Positions, m.
    pub fn positions(&self) -> &[Vec3] {
        &self.x
    }
    /// Velocities, m/s.
    pub fn velocities(&self) -> &[Vec3] {
        &self.v
    }
    /// Velocities, m/s, to set initial conditions other than rest.
    pub fn velocities_mut(&mut self) -> &mut [Vec3] {
        &mut self.v
    }
    /// Spins ω, rad/s.
    pub fn spins(&self) -> &[Vec3] {
        &self.omega
    }
    /// Spins ω, rad/s, to set initial conditions other than rest.
    pub fn spins_mut(&mut self) -> &mut [Vec3] {
        &mut self.omega
    }
    /// Total force of the last step on each particle, N.
    pub fn forces(&self) -> &[Vec3] {
        &self.force
    }
    /// Total torque of the last step on each particle, N·m.
    pub fn torques(&self) -> &[Vec3] {
        &self.torque
    }
    /// Dipole moments of the last step, A·m² (zero with the field off).
    pub fn moments(&self) -> &[Vec3] {
        &self.moment
    }
    /// External forces (N) and torques (N·m) added every step, e.g. the fluid's; zero unless
    /// set (the arrays are allocated, zero, on the first call).
    #[inline]
    pub fn external_mut(&mut self) -> (&mut [Vec3], &mut [Vec3]) {
        let n = self.len();
        if self.f_ext.len() != n {
            self.f_ext = vec![Vec3::zeros(); n];
            self.t_ext = vec![Vec3::zeros(); n];
        }
        (&mut self.f_ext, &mut self.t_ext)
    }
    /// Implicit drag coefficients `K` (kg/s) of the next steps, one per particle (zero unless
    /// set; allocated on the first call). With forward Euler the velocity step becomes
    /// `v' = (v + Δt F/m) / (1 + Δt K/m)`: a drag `K (u − v')` taken at the new velocity, whose
    /// `K u` part the caller puts into the external force. Adams–Bashforth 2 ignores it.
    #[inline]
    pub fn implicit_drag_mut(&mut self) -> &mut [f64] {
        let n = self.len();
        if self.k_ext.len() != n {
            self.k_ext = vec![0.0; n];
        }
        &mut self.k_ext
    }
    /// Tangential histories of the contacts with the six walls (order of [`Domain::walls`]), m.
    pub fn wall_histories(&self) -> &[[Vec3; 6]] {
        &self.wall_delta_t
    }
    /// The previous step of Adams–Bashforth 2 (Eq. 4.2-23): the accelerations (m/s²), angular
    /// accelerations (rad/s²) and velocities (m/s) of the step before, as the last AB2 step
    /// left them; `None` before the first step. Forward Euler steps do not write them.
    pub fn previous_step(&self) -> Option<(&[Vec3], &[Vec3], &[Vec3])> {
        self.has_history
            .then_some((&self.a_prev[..], &self.alpha_prev[..], &self.v_prev[..]))
    }
    /// Array index of the particle with permanent id `id` (O(N) search), if present.
    pub fn index_of(&self, id: u32) -> Option<usize> {
        self.id.iter().position(|&k| k == id)
    }

    /// Total momentum `Σ m_p v_i`, kg·m/s.
    pub fn momentum(&self) -> Vec3 {
        let m = self.species.mass();
        self.v.iter().fold(Vec3::zeros(), |s, v| s + v) * m
    }

    /// Total kinetic energy `Σ (½ m_p |v_i|² + ½ I_p |ω_i|²)`, J.
    pub fn kinetic_energy(&self) -> f64 {
        let m = self.species.mass();
        let i = self.species.inertia();
        let t: f64 = self.v.iter().map(|v| v.norm_squared()).sum();
        let r: f64 = self.omega.iter().map(|w| w.norm_squared()).sum();
        0.5 * (m * t + i * r)
    }

    /// Checks that the arrays fit together (for a state read from a checkpoint): every
    /// per-particle array of length N (the external force and torque of length N or empty),
    /// unique ids, finite centres. Returns what is wrong.
    pub(crate) fn check_layout(&self) -> std::result::Result<(), String> {
        let n = self.x.len();
        let lens = [
            ("id", self.id.len()),
            ("v", self.v.len()),
            ("omega", self.omega.len()),
            ("force", self.force.len()),
            ("torque", self.torque.len()),
            ("moment", self.moment.len()),
            ("a_prev", self.a_prev.len()),
            ("alpha_prev", self.alpha_prev.len()),
            ("v_prev", self.v_prev.len()),
            ("wall_delta_t", self.wall_delta_t.len()),
            ("wall_touch", self.wall_touch.len()),
        ];
        for (name, len) in lens {
            if len != n {
                return Err(format!("{name} has {len} entries for {n} particles"));
            }
        }
        for (name, len) in [
            ("f_ext", self.f_ext.len()),
            ("t_ext", self.t_ext.len()),
            ("k_ext", self.k_ext.len()),
        ] {
            if len != n && len != 0 {
                return Err(format!("{name} has {len} entries for {n} particles"));
            }
        }
        let mut ids = self.id.clone();
        ids.sort_unstable();
        if let Some(w) = ids.windows(2).find(|w| w[0] == w[1]) {
            return Err(format!("particle id {} appears twice", w[0]));
        }
        if let Some(k) = self.x.iter().position(|x| !x.iter().all(|c| c.is_finite())) {
            return Err(format!("particle {} has a non-finite position", self.id[k]));
        }
        Ok(())
    }

    /// Reorders every array so that the new entry k is the old entry `order[k]`; `order` must
    /// be a permutation of `0..N` (checked: otherwise nothing changes and an error is
    /// returned). Ids travel with their particles.
    pub fn permute(&mut self, order: &[u32]) -> Result<()> {
        let n = self.len();
        let mut seen = vec![false; n];
        if order.len() != n
            || !order.iter().all(|&k| {
                let k = k as usize;
                k < n && !std::mem::replace(&mut seen[k], true)
            })
        {
            return Err(ModelError::Undefined {
                model: STATE,
                reason: "the reordering is not a permutation of the particles".to_string(),
            }
            .into());
        }
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            let new: Vec<T> = order.iter().map(|&k| v[k as usize]).collect();
            *v = new;
        }
        apply(&mut self.id, order);
        apply(&mut self.x, order);
        apply(&mut self.v, order);
        apply(&mut self.omega, order);
        apply(&mut self.force, order);
        apply(&mut self.torque, order);
        if !self.f_ext.is_empty() {
            apply(&mut self.f_ext, order);
            apply(&mut self.t_ext, order);
        }
        if !self.k_ext.is_empty() {
            apply(&mut self.k_ext, order);
        }
        apply(&mut self.moment, order);
        apply(&mut self.a_prev, order);
        apply(&mut self.alpha_prev, order);
        apply(&mut self.v_prev, order);
        apply(&mut self.wall_delta_t, order);
        apply(&mut self.wall_touch, order);
        Ok(())
    }
}

/// Positions of `n` spheres of diameter `d_p` in a hexagonal close pack (HCP, layers ABAB in
/// y) filling `domain` from the floor up — the state near a settled bed.
///
/// Centres are spaced `a = d_p (1 + gap)`: rows along x `a` apart, rows in z `a √3/2` apart
/// (odd rows shifted `a/2` in x), layers `a √(2/3)` apart in y (odd layers shifted by
/// `(a/2, a √3/6)` in (x, z)). Every centre is at least `d_p/2 (1 + gap)` from each wall.
/// Order: layer by layer from the bottom, within a layer row by row.
///
/// Arguments: `n` ≥ 0, `d_p` > 0 (m), `gap` ≥ 0 (1; e.g. 0.01 for a 1 % clearance).
/// Errors: invalid arguments; [`ParticleError::Placement`] if the box cannot hold n spheres.
///
/// ```
/// use magbed::particles::{Domain, state::close_pack};
/// let x = close_pack(&Domain::column(), 100, 2.63e-3, 0.0).unwrap();
/// assert_eq!(x.len(), 100);
/// assert!((x[1] - x[0]).norm() - 2.63e-3 < 1e-15); // neighbours in a row touch
/// ```
pub fn close_pack(domain: &Domain, n: usize, d_p: f64, gap: f64) -> Result<Vec<Vec3>> {
    positive("close pack", "d_p", d_p)?;
    finite("close pack", "gap", gap)?;
    if gap < 0.0 {
        return Err(ModelError::OutOfRange {
            model: "close pack",
            quantity: "gap",
            value: gap,
            allowed: ">= 0",
        }
        .into());
    }
    let a = d_p * (1.0 + gap);
    let r = 0.5 * a;
    let lo = domain.lo + Vec3::repeat(r);
    let hi = domain.hi - Vec3::repeat(r);
    let dz = a * 3f64.sqrt() / 2.0;
    let dy = a * (2.0f64 / 3.0).sqrt();
    let mut out = Vec::with_capacity(n.min(1 << 20));
    if n == 0 {
        return Ok(out);
    }
    if (0..3).any(|k| hi[k] < lo[k]) {
        return Err(ParticleError::Placement {
            reason: "the box is narrower than one sphere".to_string(),
        });
    }
    let mut layer = 0usize;
    loop {
        let y = lo.y + layer as f64 * dy;
        if y > hi.y {
            return Err(ParticleError::Placement {
                reason: format!("the box holds only {} of {n} spheres", out.len()),
            });
        }
        let (sx, sz) = if layer % 2 == 1 {
            (0.5 * a, a * 3f64.sqrt() / 6.0)
        } else {
            (0.0, 0.0)
        };
        let mut row = 0usize;
        loop {
            let z = lo.z + sz + row as f64 * dz;
            if z > hi.z {
                break;
            }
            let mut x = lo.x + sx + if row % 2 == 1 { 0.5 * a } else { 0.0 };
            while x <= hi.x {
                out.push(Vec3::new(x, y, z));
                if out.len() == n {
                    return Ok(out);
                }
                x += a;
            }
            row += 1;
        }
        layer += 1;
    }
}

/// Positions of `n` spheres of diameter `d_p` placed uniformly at random in the region
/// `region` (the box the whole spheres must lie in), with no two centres closer than `d_p`
/// (no overlaps), by random sequential addition with the deterministic [`SplitMix64`]
/// generator started from `seed`.
///
/// Each sphere gets up to 10 000 trial positions; a hash grid of cells at least `d_p` wide
/// keeps each trial O(1). Arguments: `n` ≥ 0, `d_p` > 0 (m). Errors: invalid arguments, a region narrower than
/// one sphere, or [`ParticleError::Placement`] when a sphere finds no free place (the region
/// is too full: random sequential addition jams near a volume fraction of 0.38).
pub fn random_without_overlap(region: &Domain, n: usize, d_p: f64, seed: u64) -> Result<Vec<Vec3>> {
    positive("random fill", "d_p", d_p)?;
    let r = 0.5 * d_p;
    let lo = region.lo + Vec3::repeat(r);
    let span = region.hi - region.lo - Vec3::repeat(d_p);
    if n > 0 && span.iter().any(|&s| s < 0.0) {
        return Err(ParticleError::Placement {
            reason: "the region is narrower than one sphere".to_string(),
        });
    }
    // Cells at least d_p wide (so overlaps are found in the 27 neighbours), and no more than
    // about 4n + 64 of them (so a huge region does not cost huge memory).
    let volume = span.iter().map(|s| s.max(d_p)).product::<f64>();
    let w = d_p.max((volume / (4 * n.min(1 << 24) + 64) as f64).cbrt());
    let dims: Vec<usize> = (0..3)
        .map(|a| ((span[a] / w).floor() as usize).clamp(1, 1 << 10))
        .collect();
    let cell = |p: &Vec3| -> [usize; 3] {
        let mut c = [0usize; 3];
        for a in 0..3 {
            let k = if span[a] > 0.0 {
                ((p[a] - lo[a]) / span[a] * dims[a] as f64) as usize
            } else {
                0
            };
            c[a] = k.min(dims[a] - 1);
        }
        c
    };
    let flat = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
    let mut rng = SplitMix64::new(seed);
    let mut out: Vec<Vec3> = Vec::with_capacity(n.min(1 << 20));
    let d2 = d_p * d_p;
    for k in 0..n {
        let mut placed = false;
        for _ in 0..10_000 {
            let p = Vec3::new(
                lo.x + span.x * rng.next_f64(),
                lo.y + span.y * rng.next_f64(),
                lo.z + span.z * rng.next_f64(),
            );
            let c = cell(&p);
            // Cells are at least d_p wide, so all possible overlaps are in the 27 neighbours.
            let mut free = true;
            'search: for dz in -1i64..=1 {
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let q = [c[0] as i64 + dx, c[1] as i64 + dy, c[2] as i64 + dz];
                        if (0..3).any(|a| q[a] < 0 || q[a] >= dims[a] as i64) {
                            continue;
                        }
                        let f = flat([q[0] as usize, q[1] as usize, q[2] as usize]);
                        if grid[f]
                            .iter()
                            .any(|&j| (out[j as usize] - p).norm_squared() < d2)
                        {
                            free = false;
                            break 'search;
                        }
                    }
                }
            }
            if free {
                grid[flat(c)].push(k as u32);
                out.push(p);
                placed = true;
                break;
            }
        }
        if !placed {
            return Err(ParticleError::Placement {
                reason: format!(
                    "no free place for sphere {k} of {n} after 10000 trials: region too full"
                ),
            });
        }
    }
    Ok(out)
}

/// A bed as a positions file holds it: the beads' centres and, where the file gives them,
/// their velocities.
///
/// The file is Particle-X's `INPUTPARTLOC.TXT`, which `CHOICEPARTICLEPOSITION = 3` reads
/// (`CALL READPARTLOC`) and `WRITEPARTLOC` writes (App. B.2). The thesis gives no layout; magbed
/// reads and writes this one (docs/DEVIATIONS.md R-17):
/// - one bead a line: `x y z` (m), optionally followed by `vx vy vz` (m/s), separated by
///   commas and/or white space; every bead line of a file has the same number of fields;
/// - blank lines and lines starting with `#` are skipped (magbed's header is such lines);
/// - spins are not stored: a bed starts with ω = 0 (Ch. 4.3.2), and without velocities with
///   v = 0.
///
/// Numbers are written in Rust's shortest round-trip form, so a bed written and read back
/// has the same bits.
#[derive(Debug, Clone, PartialEq)]
pub struct BedFile {
    /// Centres, m.
    pub positions: Vec<Vec3>,
    /// Velocities, m/s, when the file gives them.
    pub velocities: Option<Vec<Vec3>>,
}

/// Parses a bed ([`BedFile`]) from text. `file` is the name used in errors. Errors
/// ([`ParticleError::PositionFile`], naming file and 1-based line): a line with other than 3
/// or 6 fields, or with another count than the file's first bead line, a field that is not
/// a number, a non-finite number.
pub fn parse_bed(text: &str, file: &str) -> Result<BedFile> {
    let mut positions = Vec::new();
    let mut velocities = Vec::new();
    let mut width: Option<usize> = None;
    for (k, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let err = |reason: String| ParticleError::PositionFile {
            file: file.to_string(),
            line: k + 1,
            reason,
        };
        let fields: Vec<&str> = t
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        if fields.len() != 3 && fields.len() != 6 {
            return Err(err(format!(
                "expected 3 numbers `x y z` (m) or 6 `x y z vx vy vz` (m, m/s), found {} fields",
                fields.len()
            )));
        }
        match width {
            None => width = Some(fields.len()),
            Some(w) if w != fields.len() => {
                return Err(err(format!(
                    "{} fields, but the file's first bead line has {w}: every line gives the same columns",
                    fields.len()
                )));
            }
            Some(_) => {}
        }
        let mut values = [0.0f64; 6];
        for (a, f) in fields.iter().enumerate() {
            let v: f64 = f
                .parse()
                .map_err(|_| err(format!("`{f}` is not a number")))?;
            if !v.is_finite() {
                return Err(err(format!("`{f}` is not finite")));
            }
            values[a] = v;
        }
        positions.push(Vec3::new(values[0], values[1], values[2]));
        if fields.len() == 6 {
            velocities.push(Vec3::new(values[3], values[4], values[5]));
        }
    }
    let velocities = (width == Some(6)).then_some(velocities);
    Ok(BedFile {
        positions,
        velocities,
    })
}

/// Parses the positions (m) of a bed file ([`parse_bed`]); velocities, if given, are not
/// returned.
pub fn parse_positions(text: &str, file: &str) -> Result<Vec<Vec3>> {
    Ok(parse_bed(text, file)?.positions)
}

/// Reads a bed file ([`parse_bed`]). A file that cannot be read gives
/// [`ParticleError::PositionFile`] with line 0.
pub fn read_bed(path: &Path) -> Result<BedFile> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ParticleError::PositionFile {
        file: name.clone(),
        line: 0,
        reason: e.to_string(),
    })?;
    parse_bed(&text, &name)
}

/// The text of a bed file ([`BedFile`]) of centres `x` (m) and velocities `v` (m/s, the same
/// count), after `header` (each of its lines written as a `#` comment).
pub fn format_bed(x: &[Vec3], v: &[Vec3], header: &str) -> String {
    use std::fmt::Write as _;
    let mut out = String::with_capacity(80 * x.len() + 256);
    for line in header.lines() {
        let _ = writeln!(out, "# {line}");
    }
    out.push_str("# x y z (m) vx vy vz (m/s), one bead a line\n");
    for (p, u) in x.iter().zip(v) {
        let _ = writeln!(out, "{} {} {} {} {} {}", p.x, p.y, p.z, u.x, u.y, u.z);
    }
    out
}

/// Reads the positions (m) of a bed file ([`read_bed`]).
pub fn read_positions(path: &Path) -> Result<Vec<Vec3>> {
    Ok(read_bed(path)?.positions)
}
