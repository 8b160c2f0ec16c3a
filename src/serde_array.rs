//! Serde support for `[X; N]` with a const-generic `N` (serde derives only fixed sizes), used
//! with `#[serde(with = "crate::serde_array")]`. No allocation.

use core::fmt;
use core::marker::PhantomData;

use serde::de::{self, SeqAccess, Visitor};
use serde::ser::SerializeTuple;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Serialises an array as a sequence of exactly `N` elements.
pub(crate) fn serialize<S: Serializer, X: Serialize, const N: usize>(
    value: &[X; N],
    s: S,
) -> Result<S::Ok, S::Error> {
    let mut t = s.serialize_tuple(N)?;
    for x in value {
        t.serialize_element(x)?;
    }
    t.end()
}

struct ArrayVisitor<X, const N: usize>(PhantomData<X>);

impl<'de, X: Deserialize<'de> + Copy, const N: usize> Visitor<'de> for ArrayVisitor<X, N> {
    type Value = [X; N];

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a list of exactly {N} elements")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[X; N], A::Error> {
        if N == 0 {
            return <[X; N]>::try_from(&[][..]).map_err(|_| de::Error::invalid_length(0, &self));
        }
        let first: X = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(0, &self))?;
        let mut out = [first; N];
        for (i, slot) in out.iter_mut().enumerate().skip(1) {
            *slot = seq
                .next_element()?
                .ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::invalid_length(N + 1, &self));
        }
        Ok(out)
    }
}

/// Deserialises a sequence of exactly `N` elements into an array.
pub(crate) fn deserialize<'de, D: Deserializer<'de>, X: Deserialize<'de> + Copy, const N: usize>(
    d: D,
) -> Result<[X; N], D::Error> {
    d.deserialize_tuple(N, ArrayVisitor::<X, N>(PhantomData))
}

/// `[[T; 3]; N]` peaks that may be `+∞` (the acceleration peaks of a profile whose velocity
/// steps), which JSON cannot write: each entry as an optional number, `None` (JSON's `null`)
/// for a value that is not finite, read back as `+∞`. Use with
/// `#[serde(with = "crate::serde_array::unbounded")]`.
pub(crate) mod unbounded {
    use super::*;
    use crate::scalar::Real;

    pub(crate) fn serialize<S: Serializer, T: Real + Serialize, const N: usize>(
        value: &[[T; 3]; N],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let entries = value.map(|row| row.map(|x| x.is_finite().then_some(x)));
        super::serialize(&entries, s)
    }

    pub(crate) fn deserialize<
        'de,
        D: Deserializer<'de>,
        T: Real + Deserialize<'de>,
        const N: usize,
    >(
        d: D,
    ) -> Result<[[T; 3]; N], D::Error> {
        let entries: [[Option<T>; 3]; N] = super::deserialize(d)?;
        let infinity = T::one() / T::zero();
        Ok(entries.map(|row| row.map(|x| x.unwrap_or(infinity))))
    }
}
