//! Which implementation of the coupled step's stages a run takes ([`CouplingPath`]).

/// How the per-bead stages of a coupled sub-step (App. B.2: the fluid interpolated to the
/// beads, the fluid forces on them, their reaction onto the fluid's nodes; and the voidage
/// from the beads) are computed. Both paths perform the same IEEE-754 operations in the same
/// order, so a run gives the same state, bit for bit, on either
/// (`tests/reference_path.rs`); chosen once per run (`method.coupling_path`,
/// `magbed run --reference`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CouplingPath {
    /// Blocks of beads at once in vector instructions (the kernels of
    /// [`crate::kernels`]): the voidage by [`crate::voidage::SolidVolume::add_spheres`], a
    /// block's stencils by [`super::SharedStencils::fill_block`], its forces by
    /// [`super::particle_forces::fluid_forces`], its reactions given as soon as they are
    /// known. The default.
    #[default]
    Blocked,
    /// Bead by bead, with the model functions themselves: each sphere's volume by
    /// [`crate::voidage::SolidVolume::add_sphere`], each bead's stencils by
    /// [`super::SharedStencils::stencils`], its forces by
    /// [`super::particle_forces::fluid_force_composed`] (the sub-models, each checking its
    /// range), and after the engine's step each bead's reaction given to the nodes in bead
    /// order. The reference the blocked path is checked against.
    Direct,
}

impl CouplingPath {
    /// Whether this is the default, blocked path (not written out in a case).
    pub fn is_blocked(&self) -> bool {
        *self == CouplingPath::Blocked
    }
}
