//! Small scalar helpers shared by every module, generic over nalgebra's [`RealField`].

use nalgebra::RealField;

/// A scalar type the crate computes in: `f32` or `f64` (or any `RealField + Copy`).
///
/// This is only an alias bound; it is implemented for every type that meets it.
pub trait Real: RealField + Copy {}
impl<T: RealField + Copy> Real for T {}

/// Converts an `f64` constant into `T`.
#[inline(always)]
pub(crate) fn c<T: RealField>(x: f64) -> T {
    nalgebra::convert(x)
}

/// `true` when `x` is neither NaN nor infinite.
#[inline(always)]
pub(crate) fn is_finite<T: RealField + Copy>(x: T) -> bool {
    x.is_finite()
}

/// `true` when every component of a vector is finite.
#[inline]
pub(crate) fn all_finite<T: RealField + Copy, const D: usize>(v: &nalgebra::SVector<T, D>) -> bool {
    v.iter().all(|x| x.is_finite())
}
