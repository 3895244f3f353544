//! The numbers the models compute with, and their range checks, written once for the
//! scalar API and for the kernels.
//!
//! A model's formula (`eval`) is written over [`Real`]: exactly the IEEE-754 operations the
//! models use — add, subtract, multiply, divide, square root, negation, comparisons and
//! selects, and magbed's own `exp`, `ln`, `log10` and `xʸ` ([`crate::elementary`], built of
//! the same operations) — and nothing else: no fused multiply-add, no approximate reciprocal,
//! no platform libm. Each operation is correctly rounded, so a formula gives the same bits
//! whatever vector width a kernel evaluates it at. The kernels evaluate it on `f64` in a loop
//! over the lanes of a block, which the compiler turns into vector instructions
//! ([`crate::kernels::Isa`]); the scalar API calls the very same function.
//!
//! A model's valid-range test (`check`) is written once over [`Check`]: the scalar API runs it
//! with [`FirstError`], which keeps the typed error of the first failed test with its
//! evidence (model, quantity, value, allowed range); a kernel runs it with [`AllHold`], which
//! only keeps whether every test held, as a mask, so that a lane it does not hold for is handed
//! to the scalar API for its error. Every test carries a gate, the branch of the model it
//! belongs to: a test whose gate is false is not a test (the model does not reach it).

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use crate::ModelError;
use crate::elementary;

/// The operations a model's formula may use (module doc). `f64` is one; a block of lanes
/// would be another, with the same bits lane by lane.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The result of a comparison: `bool` for `f64`, one flag per lane for a block.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;

    /// A constant (every lane the same).
    fn of(x: f64) -> Self;
    /// The mask that holds (every lane).
    fn yes() -> Self::Mask;
    /// The correctly rounded square root.
    fn sqrt(self) -> Self;
    /// The smaller of the two (`f64::min`: a NaN operand gives the other).
    fn min(self, other: Self) -> Self;
    /// The magnitude (the sign bit cleared).
    fn abs(self) -> Self;
    /// `self < other` (false with a NaN).
    fn lt(self, other: Self) -> Self::Mask;
    /// `self ≤ other` (false with a NaN).
    fn le(self, other: Self) -> Self::Mask;
    /// `self == other` (false with a NaN; `+0 == −0`).
    fn eq(self, other: Self) -> Self::Mask;
    /// `if m { a } else { b }`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// [`crate::elementary::exp`].
    fn exp(self) -> Self;
    /// [`crate::elementary::ln`].
    fn ln(self) -> Self;
    /// [`crate::elementary::log10`].
    fn log10(self) -> Self;
    /// [`crate::elementary::pow_positive`]: `selfʸ` for `self > 0`.
    fn pow_positive(self, y: Self) -> Self;
    /// Whether the number is finite: `x − x` is exactly +0 for a finite `x` and NaN for ±∞
    /// and NaN (one subtraction and one comparison instead of a bit test).
    #[allow(clippy::eq_op)] // x − x is the test
    #[inline(always)]
    fn is_finite(self) -> Self::Mask {
        (self - self).eq(Self::of(0.0))
    }
    /// Whether all three components are finite: the sum of the `x − x` is 0 exactly when
    /// each is.
    #[allow(clippy::eq_op)] // as in is_finite
    #[inline(always)]
    fn all_finite(v: [Self; 3]) -> Self::Mask {
        ((v[0] - v[0]) + (v[1] - v[1]) + (v[2] - v[2])).eq(Self::of(0.0))
    }
    /// `self > other`.
    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        other.lt(self)
    }
    /// `self ≥ other`.
    #[inline(always)]
    fn ge(self, other: Self) -> Self::Mask {
        other.le(self)
    }
    /// `self ≠ other` (true with a NaN).
    #[inline(always)]
    fn ne(self, other: Self) -> Self::Mask {
        !self.eq(other)
    }
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn of(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn yes() -> bool {
        true
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn eq(self, other: Self) -> bool {
        self == other
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
    #[inline(always)]
    fn exp(self) -> Self {
        elementary::exp(self)
    }
    #[inline(always)]
    fn ln(self) -> Self {
        elementary::ln(self)
    }
    #[inline(always)]
    fn log10(self) -> Self {
        elementary::log10(self)
    }
    #[inline(always)]
    fn pow_positive(self, y: Self) -> Self {
        elementary::pow_positive(self, y)
    }
}

/// `a − b`, component by component.
#[inline(always)]
pub fn sub3<R: Real>(a: [R; 3], b: [R; 3]) -> [R; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a · s`, component by component.
#[inline(always)]
pub fn scale3<R: Real>(a: [R; 3], s: R) -> [R; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// `a · b = a_x b_x + a_y b_y + a_z b_z`, added in nalgebra's order (`Vec3::dot`).
#[inline(always)]
pub fn dot3<R: Real>(a: [R; 3], b: [R; 3]) -> R {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a + b`, component by component.
#[inline(always)]
pub fn add3<R: Real>(a: [R; 3], b: [R; 3]) -> [R; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `√(x² + y² + z²)`, added in nalgebra's order (`Vec3::norm`).
#[inline(always)]
pub fn norm3<R: Real>(a: [R; 3]) -> R {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// `a × b` in nalgebra's operations (`Vec3::cross`).
#[inline(always)]
pub fn cross3<R: Real>(a: [R; 3], b: [R; 3]) -> [R; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `if m { a } else { b }`, component by component.
#[inline(always)]
pub fn select3<R: Real>(m: R::Mask, a: [R; 3], b: [R; 3]) -> [R; 3] {
    [
        R::select(m, a[0], b[0]),
        R::select(m, a[1], b[1]),
        R::select(m, a[2], b[2]),
    ]
}

/// The components of a vector.
#[inline(always)]
pub fn arr(v: crate::Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// The vector of three components.
#[inline(always)]
pub fn vec3(a: [f64; 3]) -> crate::Vec3 {
    crate::Vec3::new(a[0], a[1], a[2])
}

/// The range tests of a model (module doc): each with the branch it belongs to (`gate`),
/// the model and quantity it names, the value and whether it holds.
pub trait Check<R: Real> {
    /// `value` must be finite ([`ModelError::NonFinite`]).
    fn finite(&mut self, gate: R::Mask, model: &'static str, quantity: &'static str, value: R);
    /// Every component of `value` must be finite ([`ModelError::NonFinite`] with the first
    /// component that is not).
    fn finite_vec(
        &mut self,
        gate: R::Mask,
        model: &'static str,
        quantity: &'static str,
        value: [R; 3],
    );
    /// `holds` must hold of `value`, `allowed` as the source states the range
    /// ([`ModelError::OutOfRange`]).
    fn range(
        &mut self,
        gate: R::Mask,
        model: &'static str,
        quantity: &'static str,
        value: R,
        allowed: &'static str,
        holds: R::Mask,
    );

    /// [`crate::error::in_range`]: finite, then `holds`.
    #[inline(always)]
    fn in_range(
        &mut self,
        gate: R::Mask,
        model: &'static str,
        quantity: &'static str,
        value: R,
        allowed: &'static str,
        holds: R::Mask,
    ) {
        self.finite(gate, model, quantity, value);
        self.range(gate, model, quantity, value, allowed, holds);
    }
    /// [`crate::error::positive`]: finite and `> 0`.
    #[inline(always)]
    fn positive(&mut self, gate: R::Mask, model: &'static str, quantity: &'static str, value: R) {
        self.in_range(gate, model, quantity, value, "> 0", value.gt(R::of(0.0)));
    }
    /// [`crate::error::voidage`]: finite and `0 < ε ≤ 1`.
    #[inline(always)]
    fn voidage(&mut self, gate: R::Mask, model: &'static str, eps: R) {
        let holds = eps.gt(R::of(0.0)) & eps.le(R::of(1.0));
        self.in_range(gate, model, "eps", eps, "0 < ε ≤ 1", holds);
    }
}

/// The scalar API's [`Check`]: the first failed test, as a typed error.
#[derive(Debug, Default)]
pub struct FirstError(Option<ModelError>);

impl FirstError {
    /// A checker with no failure yet.
    pub fn new() -> Self {
        FirstError(None)
    }

    /// `Ok` if every test held, else the first failure's error.
    pub fn result(self) -> crate::Result<()> {
        match self.0 {
            None => Ok(()),
            Some(e) => Err(e),
        }
    }
}

impl Check<f64> for FirstError {
    #[inline]
    fn finite(&mut self, gate: bool, model: &'static str, quantity: &'static str, value: f64) {
        if gate && self.0.is_none() && !value.is_finite() {
            self.0 = Some(ModelError::NonFinite {
                model,
                quantity,
                value,
            });
        }
    }
    #[inline]
    fn finite_vec(
        &mut self,
        gate: bool,
        model: &'static str,
        quantity: &'static str,
        value: [f64; 3],
    ) {
        for v in value {
            self.finite(gate, model, quantity, v);
        }
    }
    #[inline]
    fn range(
        &mut self,
        gate: bool,
        model: &'static str,
        quantity: &'static str,
        value: f64,
        allowed: &'static str,
        holds: bool,
    ) {
        if gate && self.0.is_none() && !holds {
            self.0 = Some(ModelError::OutOfRange {
                model,
                quantity,
                value,
                allowed,
            });
        }
    }
}

/// The kernels' [`Check`]: whether every test held (per lane), without the evidence.
#[derive(Debug, Clone, Copy)]
pub struct AllHold<R: Real>(pub R::Mask);

impl AllHold<f64> {
    /// A checker with every test held so far.
    #[inline(always)]
    pub fn new() -> Self {
        AllHold(true)
    }
}

impl Default for AllHold<f64> {
    fn default() -> Self {
        Self::new()
    }
}

impl<R: Real> Check<R> for AllHold<R> {
    #[inline(always)]
    fn finite(&mut self, gate: R::Mask, _: &'static str, _: &'static str, value: R) {
        self.0 = self.0 & (!gate | value.is_finite());
    }
    #[inline(always)]
    fn finite_vec(&mut self, gate: R::Mask, _: &'static str, _: &'static str, value: [R; 3]) {
        self.0 = self.0 & (!gate | R::all_finite(value));
    }
    #[inline(always)]
    fn range(
        &mut self,
        gate: R::Mask,
        _: &'static str,
        _: &'static str,
        _: R,
        _: &'static str,
        holds: R::Mask,
    ) {
        self.0 = self.0 & (!gate | holds);
    }
}
