//! Shared pieces of the fuzz targets: reading scalars from the fuzzer's bytes, and the oracle.
//!
//! The oracle every target applies:
//! - no panic (libFuzzer reports any panic as a crash);
//! - every `Ok` result finite: a violation panics with a message starting `NON-FINITE`;
//! - every sampled joint within its limits: a violation panics with `LIMIT`;
//! - every error printable: `to_string()` must not be empty (`UNPRINTABLE`);
//! - values in their range: profile positions in `[0, 1]`, positive durations (`RANGE`).
//!
//! `fuzz/run.sh` sorts crashes by these prefixes; anything else is a panic of the crate itself.

use core::fmt::{Debug, Display};

use hexapose::{Error, Leg, Real};
use nalgebra::{Matrix3, Vector3};

/// A scalar the targets run in: `f32` or `f64`, built from raw bit patterns or from `f64`.
pub trait Float: Real + Debug + Display + 'static {
    /// The value with these bits (the low 32 for `f32`).
    fn from_bits64(bits: u64) -> Self;
    /// The nearest value to `x`.
    fn of(x: f64) -> Self;
    /// As `f64`.
    fn to64(self) -> f64;
}

impl Float for f64 {
    fn from_bits64(bits: u64) -> Self {
        f64::from_bits(bits)
    }
    fn of(x: f64) -> Self {
        x
    }
    fn to64(self) -> f64 {
        self
    }
}

impl Float for f32 {
    fn from_bits64(bits: u64) -> Self {
        f32::from_bits(bits as u32)
    }
    fn of(x: f64) -> Self {
        x as f32
    }
    fn to64(self) -> f64 {
        self as f64
    }
}

/// The special values every scalar input is drawn from now and then.
const SPECIAL: [f64; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MIN_POSITIVE,
    f64::MAX,
    f64::MIN,
    f64::EPSILON,
    5e-324,
    1e-300,
    1e300,
    0.5,
    3.4e38,
];

/// The fuzzer's bytes, read front to back; past the end everything reads as zero.
#[derive(Debug)]
pub struct Input<'a> {
    data: &'a [u8],
}

impl<'a> Input<'a> {
    /// Reads from `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Input { data }
    }

    /// One byte.
    pub fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((&b, rest)) => {
                self.data = rest;
                b
            }
            None => 0,
        }
    }

    /// Everything not read yet.
    pub fn rest(&mut self) -> &'a [u8] {
        core::mem::take(&mut self.data)
    }

    /// Eight bytes, little-endian.
    pub fn u64(&mut self) -> u64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.byte();
        }
        u64::from_le_bytes(b)
    }

    /// Two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.byte(), self.byte()])
    }

    /// A number in `[0, 1]` from two bytes.
    pub fn unit(&mut self) -> f64 {
        self.u16() as f64 / u16::MAX as f64
    }

    /// A value in `[lo, hi]`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Any bit pattern of `T`.
    pub fn bits<T: Float>(&mut self) -> T {
        T::from_bits64(self.u64())
    }

    /// A scalar: a tag byte picks an arbitrary bit pattern, a special value (NaN, ±∞, 0, the
    /// extremes, subnormals), or a value in `[lo, hi]` (the plausible range, so that the deep
    /// paths are reached too).
    pub fn value<T: Float>(&mut self, lo: f64, hi: f64) -> T {
        match self.byte() % 8 {
            0 => self.bits(),
            1 => T::of(SPECIAL[(self.byte() % 16) as usize]),
            _ => T::of(self.range(lo, hi)),
        }
    }

    /// A vector of three [`Input::value`]s.
    pub fn vec3<T: Float>(&mut self, lo: f64, hi: f64) -> Vector3<T> {
        Vector3::new(self.value(lo, hi), self.value(lo, hi), self.value(lo, hi))
    }

    /// Joint angles: mostly inside the leg's limit box, sometimes anything.
    pub fn joints<T: Float>(&mut self, leg: &Leg<T>) -> Vector3<T> {
        if self.byte() % 4 == 0 {
            return self.vec3(-4.0, 4.0);
        }
        let l = leg.limits();
        let pick = |u: &mut Self, lo: T, hi: T| lo + (hi - lo) * T::of(u.unit());
        Vector3::new(
            pick(self, l.coxa.min, l.coxa.max),
            pick(self, l.femur.min, l.femur.max),
            pick(self, l.tibia.min, l.tibia.max),
        )
    }
}

/// Panics unless `x` is finite.
#[track_caller]
pub fn finite<T: Float>(what: &str, x: T) {
    assert!(x.is_finite(), "NON-FINITE: {what} = {x:?}");
}

/// Panics unless every component is finite.
#[track_caller]
pub fn finite3<T: Float>(what: &str, v: &Vector3<T>) {
    assert!(
        v.iter().all(|x| x.is_finite()),
        "NON-FINITE: {what} = {v:?}"
    );
}

/// Panics unless every entry is finite.
#[track_caller]
pub fn finite33<T: Float>(what: &str, m: &Matrix3<T>) {
    assert!(
        m.iter().all(|x| x.is_finite()),
        "NON-FINITE: {what} = {m:?}"
    );
}

/// Panics unless the error prints something.
#[track_caller]
pub fn printable(e: &impl Display) {
    let s = e.to_string();
    assert!(!s.trim().is_empty(), "UNPRINTABLE error");
}

/// Panics unless the result is an error that prints, or an `Ok` that `check` accepts.
#[track_caller]
pub fn oracle<X>(r: Result<X, Error>, check: impl FnOnce(X)) {
    match r {
        Ok(x) => check(x),
        Err(e) => printable(&e),
    }
}

/// Panics unless `q` is inside the leg's limits, as the crate defines them
/// ([`Leg::check_limits`]: a rounding tolerance of 64 ε relative, nothing more).
#[track_caller]
pub fn within_limits<T: Float>(what: &str, leg: &Leg<T>, q: &Vector3<T>) {
    if let Err(e) = leg.check_limits(q) {
        panic!("LIMIT: {what} {q:?} outside the limits: {e}");
    }
}

/// `true` when `FUZZ_VERBOSE` is set: the targets then print what they call, to replay a crash.
pub fn verbose() -> bool {
    static V: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *V.get_or_init(|| std::env::var_os("FUZZ_VERBOSE").is_some())
}

/// Prints its arguments to stderr when [`verbose`].
#[macro_export]
macro_rules! note {
    ($($t:tt)*) => {
        if $crate::verbose() {
            eprintln!($($t)*);
        }
    };
}
