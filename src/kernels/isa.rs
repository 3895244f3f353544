//! Instruction sets the bed kernels are compiled for, chosen at run time.
//!
//! The crate is built for the baseline x86-64 target (SSE2: two `f64` per vector). The hot
//! kernels (the contacts', the dipoles' —
//! [`crate::particles::magnetic::aligned_dipole_forces`] —, the voidage's, the fluid
//! forces') are also compiled, from the very same source, with AVX2 (four per vector) and
//! AVX-512F (eight) enabled, and the widest one the processor supports is taken
//! (`is_x86_feature_detected!`). This changes only how many pairs one instruction handles,
//! never the result: every operation is an IEEE-754 add, subtract,
//! multiply, divide or square root — each correctly rounded whatever the vector width — or
//! a select, applied lane by lane in the order the source writes; Rust never contracts
//! `a * b + c` into a fused multiply-add, and no approximate reciprocal is used. The tests
//! run every supported [`Isa`] and compare bit for bit against the plain pair-by-pair loop.

/// One compiled version of a kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// The build target's instructions (SSE2 on x86-64), always available.
    Baseline,
    /// AVX2 (x86-64 only).
    Avx2,
    /// AVX-512F (x86-64 only).
    Avx512,
}

impl Isa {
    /// Whether this processor can run the version.
    pub fn is_supported(self) -> bool {
        match self {
            Isa::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The widest supported version (what the engine uses).
    pub fn best() -> Isa {
        [Isa::Avx512, Isa::Avx2]
            .into_iter()
            .find(|i| i.is_supported())
            .unwrap_or(Isa::Baseline)
    }

    /// Every supported version, baseline first (for tests and benchmarks).
    pub fn supported() -> Vec<Isa> {
        [Isa::Baseline, Isa::Avx2, Isa::Avx512]
            .into_iter()
            .filter(|i| i.is_supported())
            .collect()
    }

    /// `self` if supported, else [`Isa::Baseline`].
    pub(crate) fn or_baseline(self) -> Isa {
        if self.is_supported() {
            self
        } else {
            Isa::Baseline
        }
    }
}
