//! Whether two values of one type agree to rounding, judged on their serialised forms: each
//! value is walked by a serializer that sees its leaves (numbers, booleans, variant names,
//! `None`/`Some`, ...) in order, with the path to each, and the first leaf where the two differ
//! is reported. This is how a loaded plan is compared with the plan its inputs give, field by
//! field, with no comparison written per type.
//!
//! Nothing allocates: the second value's leaves are buffered a chunk at a time on the stack, and
//! the first value is walked once per chunk.

use core::fmt;

use serde::ser::{self, Serialize};

/// One step of a [`FieldPath`]: a named field, or a position in a list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum FieldStep {
    /// A struct field or enum variant, by name (`report`, `period`, `fixed`).
    Field(&'static str),
    /// An entry of a list or an array, 0-based (`roles[3]` is the fourth leg's role).
    Index(usize),
}

/// Where a value sits in a serialised form, for example `report.peak_rates[2][1]`: at most
/// [`FieldPath::CAPACITY`] steps, deeper ones elided (printed as `.…`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct FieldPath {
    steps: [FieldStep; FieldPath::CAPACITY],
    /// How deep the path goes; the steps past the capacity are not kept.
    depth: usize,
}

impl FieldPath {
    /// The most steps a path keeps.
    pub(crate) const CAPACITY: usize = 8;

    /// The empty path: the value itself.
    pub(crate) const fn root() -> Self {
        FieldPath {
            steps: [FieldStep::Index(0); FieldPath::CAPACITY],
            depth: 0,
        }
    }

    /// The path one step deeper.
    pub(crate) fn push(&mut self, step: FieldStep) {
        if let Some(slot) = self.steps.get_mut(self.depth) {
            *slot = step;
        }
        self.depth += 1;
    }

    /// The path one step up (the root stays the root).
    pub(crate) fn pop(&mut self) {
        self.depth = self.depth.saturating_sub(1);
    }

    /// The steps kept, outermost first.
    pub(crate) fn steps(&self) -> &[FieldStep] {
        &self.steps[..self.depth.min(Self::CAPACITY)]
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.depth == 0 {
            return f.write_str("(the whole value)");
        }
        for (k, step) in self.steps().iter().enumerate() {
            match step {
                FieldStep::Field(name) if k == 0 => f.write_str(name)?,
                FieldStep::Field(name) => write!(f, ".{name}")?,
                FieldStep::Index(i) => write!(f, "[{i}]")?,
            }
        }
        if self.depth > Self::CAPACITY {
            f.write_str(".…")?;
        }
        Ok(())
    }
}

/// One value of a serialised form, as a [`Difference`] reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum FieldValue {
    /// A number (any integer or float, as `f64`).
    Number(f64),
    /// `true` or `false`.
    Bool(bool),
    /// An enum variant, by name (`follower`, `quintic`).
    Name(&'static str),
    /// A string (not kept).
    Text,
    /// An absent optional value (JSON's `null`).
    Absent,
    /// A present optional value.
    Present,
    /// A unit value.
    Unit,
    /// A list of this many entries.
    Count(usize),
    /// Nothing: the form ended before this value.
    Nothing,
}

impl fmt::Display for FieldValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            FieldValue::Number(x) => write!(f, "{x}"),
            FieldValue::Bool(b) => write!(f, "{b}"),
            FieldValue::Name(n) => write!(f, "`{n}`"),
            FieldValue::Text => f.write_str("a string"),
            FieldValue::Absent => f.write_str("none"),
            FieldValue::Present => f.write_str("a value"),
            FieldValue::Unit => f.write_str("a unit value"),
            FieldValue::Count(n) => write!(f, "a list of {n}"),
            FieldValue::Nothing => f.write_str("nothing"),
        }
    }
}

/// How many leaves are compared per walk.
const CHUNK: usize = 512;

/// The relative tolerance on an `f64` leaf, of the larger magnitude or of 1 when both are
/// smaller: rounding, not a different plan.
pub(crate) const F64_TOLERANCE: f64 = 1e-9;

/// The same for an `f32` leaf (about 80 ε).
pub(crate) const F32_TOLERANCE: f64 = 1e-5;

/// The first place where two values differ: its path and both values there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Difference {
    pub(crate) path: FieldPath,
    pub(crate) first: FieldValue,
    pub(crate) second: FieldValue,
}

/// One leaf of a serialised value.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Leaf {
    Bool(bool),
    Int(i64),
    UInt(u64),
    F32(f32),
    F64(f64),
    /// A string or bytes, by its FNV-1a hash.
    Text(u64),
    None,
    Some,
    Unit,
    Variant(&'static str),
    Len(usize),
}

impl Leaf {
    fn value(self) -> FieldValue {
        match self {
            Leaf::Bool(b) => FieldValue::Bool(b),
            Leaf::Int(i) => FieldValue::Number(i as f64),
            Leaf::UInt(u) => FieldValue::Number(u as f64),
            Leaf::F32(x) => FieldValue::Number(x as f64),
            Leaf::F64(x) => FieldValue::Number(x),
            Leaf::Text(_) => FieldValue::Text,
            Leaf::None => FieldValue::Absent,
            Leaf::Some => FieldValue::Present,
            Leaf::Unit => FieldValue::Unit,
            Leaf::Variant(n) => FieldValue::Name(n),
            Leaf::Len(n) => FieldValue::Count(n),
        }
    }

    /// Equal, or for floats of one width equal to rounding. NaN agrees with nothing.
    fn agrees(self, other: Leaf) -> bool {
        let close = |a: f64, b: f64, tol: f64| {
            a == b || (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
        };
        match (self, other) {
            (Leaf::F64(a), Leaf::F64(b)) => close(a, b, F64_TOLERANCE),
            (Leaf::F32(a), Leaf::F32(b)) => close(a as f64, b as f64, F32_TOLERANCE),
            (a, b) => a == b,
        }
    }
}

/// The first leaf where `first` and `second` disagree, or `None` when they agree everywhere.
pub(crate) fn first_difference<A: Serialize + ?Sized>(first: &A, second: &A) -> Option<Difference> {
    let mut start = 0;
    loop {
        let end = start + CHUNK;
        // The second value's leaves start..end, and whether it has any past them.
        let mut buf = [Leaf::Unit; CHUNK];
        let mut second_len = 0;
        walk(second, |k, _, leaf| {
            if k >= end {
                return false;
            }
            if k >= start {
                buf[k - start] = leaf;
            }
            second_len = k + 1;
            true
        });
        let second_more = second_len == end && leaf_at(second, end).is_some();
        // The first value's leaves over the same range.
        let mut found = None;
        let mut first_len = 0;
        walk(first, |k, path, leaf| {
            if k >= end {
                return false;
            }
            first_len = k + 1;
            if k < start {
                return true;
            }
            let other = if k < second_len {
                buf[k - start].value()
            } else {
                FieldValue::Nothing
            };
            if k >= second_len || !leaf.agrees(buf[k - start]) {
                found = Some(Difference {
                    path: *path,
                    first: leaf.value(),
                    second: other,
                });
                return false;
            }
            true
        });
        if found.is_some() {
            return found;
        }
        if first_len < second_len {
            // The first value ended early: name the second's next leaf.
            return leaf_at(second, first_len).map(|(path, leaf)| Difference {
                path,
                first: FieldValue::Nothing,
                second: leaf.value(),
            });
        }
        let first_more = first_len == end && leaf_at(first, end).is_some();
        match (first_more, second_more) {
            (false, false) => return None,
            (true, true) => start = end,
            (true, false) => {
                return leaf_at(first, end).map(|(path, leaf)| Difference {
                    path,
                    first: leaf.value(),
                    second: FieldValue::Nothing,
                })
            }
            (false, true) => {
                return leaf_at(second, end).map(|(path, leaf)| Difference {
                    path,
                    first: FieldValue::Nothing,
                    second: leaf.value(),
                })
            }
        }
    }
}

/// Leaf `k` of `value` and its path, if it has that many.
fn leaf_at<A: Serialize + ?Sized>(value: &A, k: usize) -> Option<(FieldPath, Leaf)> {
    let mut out = None;
    walk(value, |i, path, leaf| {
        if i == k {
            out = Some((*path, leaf));
            return false;
        }
        true
    });
    out
}

/// Walks `value`'s leaves in order, calling `visit(index, path, leaf)` until it returns false.
fn walk<A: Serialize + ?Sized>(value: &A, mut visit: impl FnMut(usize, &FieldPath, Leaf) -> bool) {
    let mut w = Walker {
        path: FieldPath::root(),
        next: 0,
        visit: &mut visit,
    };
    // `Stop` only ends the walk early; there is nothing else to report.
    let _ = value.serialize(&mut w);
}

struct Walker<'a> {
    path: FieldPath,
    next: usize,
    visit: &'a mut dyn FnMut(usize, &FieldPath, Leaf) -> bool,
}

impl Walker<'_> {
    fn leaf(&mut self, leaf: Leaf) -> Result<(), Stop> {
        let k = self.next;
        self.next += 1;
        if (self.visit)(k, &self.path, leaf) {
            Ok(())
        } else {
            Err(Stop)
        }
    }

    fn nested<T: Serialize + ?Sized>(&mut self, step: FieldStep, value: &T) -> Result<(), Stop> {
        self.path.push(step);
        let r = value.serialize(&mut *self);
        self.path.pop();
        r
    }
}

/// Ends a walk early (the visitor has seen enough), or a value that refused to serialise.
#[derive(Debug)]
struct Stop;

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("walk stopped")
    }
}

impl core::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<M: fmt::Display>(_: M) -> Self {
        Stop
    }
}

/// FNV-1a's starting state.
const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a of `bytes` continued from `h`, to compare strings without keeping them.
fn fnv(h: u64, bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(h, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

fn hash(bytes: &[u8]) -> u64 {
    fnv(FNV_OFFSET, bytes)
}

/// A writer that hashes what is written to it.
struct Fnv(u64);

impl fmt::Write for Fnv {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.0 = fnv(self.0, s.as_bytes());
        Ok(())
    }
}

/// The compound serializers: each entry is walked one step deeper, at its index or name.
struct Compound<'w, 'a> {
    walker: &'w mut Walker<'a>,
    index: usize,
}

impl Compound<'_, '_> {
    fn entry<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        let i = self.index;
        self.index += 1;
        self.walker.nested(FieldStep::Index(i), value)
    }
}

impl<'w, 'a> ser::Serializer for &'w mut Walker<'a> {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Compound<'w, 'a>;
    type SerializeTuple = Compound<'w, 'a>;
    type SerializeTupleStruct = Compound<'w, 'a>;
    type SerializeTupleVariant = Compound<'w, 'a>;
    type SerializeMap = Compound<'w, 'a>;
    type SerializeStruct = Compound<'w, 'a>;
    type SerializeStructVariant = Compound<'w, 'a>;

    fn serialize_bool(self, v: bool) -> Result<(), Stop> {
        self.leaf(Leaf::Bool(v))
    }
    fn serialize_i8(self, v: i8) -> Result<(), Stop> {
        self.leaf(Leaf::Int(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<(), Stop> {
        self.leaf(Leaf::Int(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<(), Stop> {
        self.leaf(Leaf::Int(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<(), Stop> {
        self.leaf(Leaf::Int(v))
    }
    fn serialize_u8(self, v: u8) -> Result<(), Stop> {
        self.leaf(Leaf::UInt(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<(), Stop> {
        self.leaf(Leaf::UInt(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<(), Stop> {
        self.leaf(Leaf::UInt(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<(), Stop> {
        self.leaf(Leaf::UInt(v))
    }
    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.leaf(Leaf::F32(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.leaf(Leaf::F64(v))
    }
    fn serialize_char(self, v: char) -> Result<(), Stop> {
        self.leaf(Leaf::UInt(u64::from(u32::from(v))))
    }
    fn serialize_str(self, v: &str) -> Result<(), Stop> {
        self.leaf(Leaf::Text(hash(v.as_bytes())))
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<(), Stop> {
        self.leaf(Leaf::Text(hash(v)))
    }
    /// Hashed as it is written, so that no string is built (there may be no allocator).
    fn collect_str<T: fmt::Display + ?Sized>(self, value: &T) -> Result<(), Stop> {
        let mut h = Fnv(FNV_OFFSET);
        fmt::write(&mut h, format_args!("{value}")).map_err(|_| Stop)?;
        self.leaf(Leaf::Text(h.0))
    }
    fn serialize_none(self) -> Result<(), Stop> {
        self.leaf(Leaf::None)
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Stop> {
        self.leaf(Leaf::Some)?;
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        self.leaf(Leaf::Unit)
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Stop> {
        self.leaf(Leaf::Unit)
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<(), Stop> {
        self.leaf(Leaf::Variant(variant))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        self.leaf(Leaf::Variant(variant))?;
        self.nested(FieldStep::Field(variant), value)
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<Self::SerializeSeq, Stop> {
        if let Some(n) = len {
            self.leaf(Leaf::Len(n))?;
        }
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, Stop> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, Stop> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, Stop> {
        self.leaf(Leaf::Variant(variant))?;
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_map(self, len: Option<usize>) -> Result<Self::SerializeMap, Stop> {
        if let Some(n) = len {
            self.leaf(Leaf::Len(n))?;
        }
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, Stop> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, Stop> {
        self.leaf(Leaf::Variant(variant))?;
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
}

impl ser::SerializeSeq for Compound<'_, '_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.entry(value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeTuple for Compound<'_, '_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.entry(value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Compound<'_, '_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.entry(value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Compound<'_, '_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.entry(value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeMap for Compound<'_, '_> {
    type Ok = ();
    type Error = Stop;
    /// A map entry is its key and its value, both at the entry's index.
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Stop> {
        self.walker.nested(FieldStep::Index(self.index), key)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.entry(value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeStruct for Compound<'_, '_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        self.walker.nested(FieldStep::Field(key), value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Compound<'_, '_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        self.walker.nested(FieldStep::Field(key), value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Inner {
        x: f64,
        tag: Option<u8>,
    }

    #[derive(serde::Serialize)]
    struct Outer {
        name: &'static str,
        inner: [Inner; 2],
        list: std::vec::Vec<f32>,
    }

    fn outer(x1: f64, tag: Option<u8>, list: &[f32]) -> Outer {
        Outer {
            name: "a",
            inner: [Inner { x: 1.0, tag: None }, Inner { x: x1, tag }],
            list: list.to_vec(),
        }
    }

    #[test]
    fn names_the_first_leaf_that_differs_beyond_rounding() {
        let a = outer(2.0, Some(3), &[1.0, 2.0]);
        assert_eq!(first_difference(&a, &a), None);
        // Rounding is not a difference; more than rounding is, with its path.
        let b = outer(2.0 + 1e-12, Some(3), &[1.0, 2.0]);
        assert_eq!(first_difference(&a, &b), None);
        let c = outer(2.0 + 1e-6, Some(3), &[1.0, 2.0]);
        let d = first_difference(&a, &c).expect("differs");
        assert_eq!(std::format!("{}", d.path), "inner[1].x");
        assert_eq!(
            (d.first, d.second),
            (FieldValue::Number(2.0), FieldValue::Number(2.0 + 1e-6))
        );
        let e = outer(2.0, None, &[1.0, 2.0]);
        let d = first_difference(&a, &e).expect("differs");
        assert_eq!(std::format!("{}", d.path), "inner[1].tag");
        assert_eq!(
            (d.first, d.second),
            (FieldValue::Present, FieldValue::Absent)
        );
        // f32 leaves get f32's rounding; a longer list is a difference of its length.
        let f = outer(2.0, Some(3), &[1.0, 2.000_001]);
        assert_eq!(first_difference(&a, &f), None);
        let g = outer(2.0, Some(3), &[1.0, 2.0, 3.0]);
        let d = first_difference(&a, &g).expect("differs");
        assert_eq!(std::format!("{}", d.path), "list");
        assert_eq!(
            (d.first, d.second),
            (FieldValue::Count(2), FieldValue::Count(3))
        );
        // NaN agrees with nothing, not even itself.
        let n = outer(f64::NAN, Some(3), &[1.0, 2.0]);
        assert!(first_difference(&n, &n).is_some());
    }

    /// Values longer than one chunk are compared chunk by chunk, to the last leaf.
    #[test]
    fn compares_past_the_first_chunk() {
        let long: std::vec::Vec<f64> = (0..3 * CHUNK + 7).map(|k| k as f64).collect();
        assert_eq!(first_difference(&long, &long.clone()), None);
        for at in [0, CHUNK - 1, CHUNK, 2 * CHUNK + 1, 3 * CHUNK + 6] {
            let mut other = long.clone();
            other[at] += 0.5;
            let d = first_difference(&long, &other).expect("differs");
            assert_eq!(std::format!("{}", d.path), std::format!("[{at}]"));
        }
        // A value that is a prefix of the other, the lengths aside.
        let arr: [f64; CHUNK + 3] = core::array::from_fn(|k| k as f64);
        let short: [f64; CHUNK] = core::array::from_fn(|k| k as f64);
        let d = first_difference(&arr[..], &short[..]).expect("differs");
        assert_eq!(
            (d.first, d.second),
            (FieldValue::Count(CHUNK + 3), FieldValue::Count(CHUNK))
        );
    }
}
