//! How [`RobotSpec`](super::RobotSpec) reads its legs: the radian fields of
//! [`LegSpec`](crate::LegSpec), or for any angle its degree-named twin.
//!
//! Each angle of a leg (the mount yaw and, per joint, `min`, `max`, `max_rate` and the optional
//! `max_acceleration`) may be written in radians under its own name or in degrees under the
//! same name with a unit suffix (`mount_yaw_deg`, `min_deg`, `max_deg`, `max_rate_deg_s`,
//! `max_acceleration_deg_s2`), exactly one of the two. A degree value is read as `f64` and
//! converted with [`f64::to_radians`], then to `T`, so `min_deg = -80` gives exactly
//! `(-80f64).to_radians()`. Lengths have no such twin: they are always metres.
//!
//! Serialising is unchanged (the derived radian form), and the list form of a struct (its fields
//! in order) is the radian form only, so formats that write structs as plain sequences, such as
//! `postcard` or `bincode`, read back exactly what they wrote. Nothing here needs `std` or an
//! allocator.

use core::fmt;
use core::marker::PhantomData;

use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};

use crate::robot::{JointLimits, JointZero, LegLimits, LegSpec, LegZeros, LinkLengths, Side};
use crate::scalar::{c, Real};

/// The field names a joint's limits accept, radian then degree form of each quantity.
pub(crate) const JOINT_KEYS: &[&str] = &[
    "min",
    "min_deg",
    "max",
    "max_deg",
    "max_rate",
    "max_rate_deg_s",
    "max_acceleration",
    "max_acceleration_deg_s2",
];

/// The field names a leg accepts.
pub(crate) const LEG_KEYS: &[&str] = &[
    "mount",
    "mount_yaw",
    "mount_yaw_deg",
    "side",
    "links",
    "limits",
    "zeros",
];

/// The field names a joint's zero accepts.
pub(crate) const ZERO_KEYS: &[&str] = &["offset", "offset_deg", "direction"];

/// The fields serialisation writes, in order: what the list form holds.
const JOINT_FIELDS: &[&str] = &["min", "max", "max_rate", "max_acceleration"];
const LEG_FIELDS: &[&str] = &["mount", "mount_yaw", "side", "links", "limits", "zeros"];

/// Deserialises the `legs` list of a [`RobotSpec`](super::RobotSpec): exactly `N` legs.
pub(crate) fn legs<'de, D, T, const N: usize>(d: D) -> Result<[LegSpec<T>; N], D::Error>
where
    D: Deserializer<'de>,
    T: Real + Deserialize<'de>,
{
    let legs: [LegIn<T>; N] = crate::serde_array::deserialize(d)?;
    Ok(legs.map(|l| l.0))
}

/// One angle given as radians (`rad`) or as degrees (`deg`), or neither: exactly one is
/// expected. `None` when neither is given.
fn pick<T: Real, E: de::Error>(
    rad: Option<T>,
    deg: Option<f64>,
    rad_key: &str,
    deg_key: &str,
) -> Result<Option<T>, E> {
    match (rad, deg) {
        (Some(_), Some(_)) => Err(E::custom(format_args!(
            "both `{rad_key}` (radians) and `{deg_key}` (degrees) are given; keep one"
        ))),
        (Some(r), None) => Ok(Some(r)),
        (None, Some(d)) => Ok(Some(c(d.to_radians()))),
        (None, None) => Ok(None),
    }
}

/// A required angle: [`pick`], and an error naming both keys when neither is given.
fn required<T: Real, E: de::Error>(
    rad: Option<T>,
    deg: Option<f64>,
    rad_key: &str,
    deg_key: &str,
) -> Result<T, E> {
    pick(rad, deg, rad_key, deg_key)?.ok_or_else(|| {
        E::custom(format_args!(
            "missing field `{rad_key}` (radians) or `{deg_key}` (degrees)"
        ))
    })
}

/// A field name, read as its index into `names`; any other name is an unknown field.
#[derive(Clone, Copy)]
struct Key(&'static [&'static str]);

impl<'de> DeserializeSeed<'de> for Key {
    type Value = usize;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<usize, D::Error> {
        d.deserialize_identifier(self)
    }
}

impl<'de> Visitor<'de> for Key {
    type Value = usize;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a field name")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<usize, E> {
        self.0
            .iter()
            .position(|n| *n == v)
            .ok_or_else(|| E::unknown_field(v, self.0))
    }
    fn visit_bytes<E: de::Error>(self, v: &[u8]) -> Result<usize, E> {
        match core::str::from_utf8(v) {
            Ok(s) => self.visit_str(s),
            Err(_) => Err(E::invalid_value(de::Unexpected::Bytes(v), &self)),
        }
    }
}

/// Records that field `k` was seen, refusing a second time.
fn first_time<E: de::Error>(
    seen: &mut u16,
    k: usize,
    keys: &'static [&'static str],
) -> Result<(), E> {
    let bit = 1u16 << k;
    if *seen & bit != 0 {
        return Err(E::duplicate_field(keys[k]));
    }
    *seen |= bit;
    Ok(())
}

/// A leg in the file's form.
#[derive(Clone, Copy)]
struct LegIn<T>(LegSpec<T>);

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for LegIn<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct("LegSpec", LEG_FIELDS, LegVisitor(PhantomData))
    }
}

struct LegVisitor<T>(PhantomData<T>);

impl<'de, T: Real + Deserialize<'de>> Visitor<'de> for LegVisitor<T> {
    type Value = LegIn<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a leg description")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<LegIn<T>, A::Error> {
        let len = |i| de::Error::invalid_length(i, &"a list of 5 leg fields");
        let mount = seq.next_element()?.ok_or_else(|| len(0))?;
        let mount_yaw = seq.next_element()?.ok_or_else(|| len(1))?;
        let side = seq.next_element()?.ok_or_else(|| len(2))?;
        let links = seq.next_element()?.ok_or_else(|| len(3))?;
        let limits: LimitsIn<T> = seq.next_element()?.ok_or_else(|| len(4))?;
        // The zeros may be left out at the end (the identity), as self-describing formats
        // leave them out when they are.
        let zeros: Option<ZerosIn<T>> = seq.next_element()?;
        Ok(LegIn(LegSpec {
            mount,
            mount_yaw,
            side,
            links,
            limits: limits.into(),
            zeros: zeros.map_or_else(LegZeros::identity, |z| z.into_zeros()),
        }))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<LegIn<T>, A::Error> {
        let mut seen = 0;
        let mut mount: Option<[T; 3]> = None;
        let mut yaw: Option<T> = None;
        let mut yaw_deg: Option<f64> = None;
        let mut side: Option<Side> = None;
        let mut links: Option<LinkLengths<T>> = None;
        let mut limits: Option<LimitsIn<T>> = None;
        let mut zeros: Option<ZerosIn<T>> = None;
        while let Some(k) = map.next_key_seed(Key(LEG_KEYS))? {
            first_time(&mut seen, k, LEG_KEYS)?;
            match k {
                0 => mount = Some(map.next_value()?),
                1 => yaw = Some(map.next_value()?),
                2 => yaw_deg = Some(map.next_value()?),
                3 => side = Some(map.next_value()?),
                4 => links = Some(map.next_value()?),
                5 => limits = Some(map.next_value()?),
                _ => zeros = Some(map.next_value()?),
            }
        }
        let missing = <A::Error as de::Error>::missing_field;
        Ok(LegIn(LegSpec {
            mount: mount.ok_or_else(|| missing("mount"))?,
            mount_yaw: required::<T, A::Error>(yaw, yaw_deg, "mount_yaw", "mount_yaw_deg")?,
            side: side.ok_or_else(|| missing("side"))?,
            links: links.ok_or_else(|| missing("links"))?,
            limits: limits.ok_or_else(|| missing("limits"))?.into(),
            zeros: zeros.map_or_else(LegZeros::identity, |z| z.into_zeros()),
        }))
    }
}

/// A leg's zeros in the file's form: each joint may be left out (the identity).
#[derive(Deserialize)]
#[serde(deny_unknown_fields, bound(deserialize = "T: Real + Deserialize<'de>"))]
struct ZerosIn<T> {
    #[serde(default)]
    coxa: Option<ZeroIn<T>>,
    #[serde(default)]
    femur: Option<ZeroIn<T>>,
    #[serde(default)]
    tibia: Option<ZeroIn<T>>,
}

impl<T: Real> ZerosIn<T> {
    fn into_zeros(self) -> LegZeros<T> {
        let one = |z: Option<ZeroIn<T>>| z.map_or_else(JointZero::identity, |z| z.0);
        LegZeros {
            coxa: one(self.coxa),
            femur: one(self.femur),
            tibia: one(self.tibia),
        }
    }
}

/// One joint's zero in the file's form: `offset` (radians) or `offset_deg`, and `direction`,
/// each optional (0 and 1).
struct ZeroIn<T>(JointZero<T>);

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for ZeroIn<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct(
            "JointZero",
            &["offset", "direction"],
            ZeroVisitor(PhantomData),
        )
    }
}

struct ZeroVisitor<T>(PhantomData<T>);

impl<'de, T: Real + Deserialize<'de>> Visitor<'de> for ZeroVisitor<T> {
    type Value = ZeroIn<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a joint's zero offset and direction")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ZeroIn<T>, A::Error> {
        let len = |i| de::Error::invalid_length(i, &"a list of 2 values (offset, direction)");
        let offset = seq.next_element()?.ok_or_else(|| len(0))?;
        let direction = seq.next_element()?.ok_or_else(|| len(1))?;
        Ok(ZeroIn(JointZero { offset, direction }))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ZeroIn<T>, A::Error> {
        let mut seen = 0;
        let (mut offset, mut offset_deg, mut direction) = (None, None, None);
        while let Some(k) = map.next_key_seed(Key(ZERO_KEYS))? {
            first_time(&mut seen, k, ZERO_KEYS)?;
            match k {
                0 => offset = Some(map.next_value()?),
                1 => offset_deg = Some(map.next_value()?),
                _ => direction = Some(map.next_value()?),
            }
        }
        let offset = pick::<T, A::Error>(offset, offset_deg, "offset", "offset_deg")?;
        Ok(ZeroIn(JointZero {
            offset: offset.unwrap_or_else(T::zero),
            direction: direction.unwrap_or_else(T::one),
        }))
    }
}

/// A leg's limits in the file's form.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, bound(deserialize = "T: Real + Deserialize<'de>"))]
struct LimitsIn<T> {
    coxa: JointIn<T>,
    femur: JointIn<T>,
    tibia: JointIn<T>,
}

impl<T> From<LimitsIn<T>> for LegLimits<T> {
    fn from(l: LimitsIn<T>) -> Self {
        LegLimits {
            coxa: l.coxa.0,
            femur: l.femur.0,
            tibia: l.tibia.0,
        }
    }
}

/// One joint's limits in the file's form.
struct JointIn<T>(JointLimits<T>);

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for JointIn<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct("JointLimits", JOINT_FIELDS, JointVisitor(PhantomData))
    }
}

struct JointVisitor<T>(PhantomData<T>);

impl<'de, T: Real + Deserialize<'de>> Visitor<'de> for JointVisitor<T> {
    type Value = JointIn<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a joint's limits")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<JointIn<T>, A::Error> {
        let len = |i| de::Error::invalid_length(i, &"a list of 3 or 4 joint limits");
        let min = seq.next_element()?.ok_or_else(|| len(0))?;
        let max = seq.next_element()?.ok_or_else(|| len(1))?;
        let max_rate = seq.next_element()?.ok_or_else(|| len(2))?;
        // The optional acceleration limit may be left out at the end, as with the derived form.
        let max_acceleration = seq.next_element::<Option<T>>()?.flatten();
        Ok(JointIn(JointLimits {
            min,
            max,
            max_rate,
            max_acceleration,
        }))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<JointIn<T>, A::Error> {
        let mut seen = 0;
        let mut rad: [Option<T>; 4] = [None; 4];
        let mut deg: [Option<f64>; 4] = [None; 4];
        while let Some(k) = map.next_key_seed(Key(JOINT_KEYS))? {
            first_time(&mut seen, k, JOINT_KEYS)?;
            let q = k / 2;
            match (q, k % 2) {
                // The acceleration limit is optional: null (JSON's `None`) means not given.
                (3, 0) => rad[q] = map.next_value::<Option<T>>()?,
                (3, _) => deg[q] = map.next_value::<Option<f64>>()?,
                (_, 0) => rad[q] = Some(map.next_value()?),
                _ => deg[q] = Some(map.next_value()?),
            }
        }
        let key = |q: usize, u: usize| JOINT_KEYS[2 * q + u];
        let req = |q: usize| required::<T, A::Error>(rad[q], deg[q], key(q, 0), key(q, 1));
        Ok(JointIn(JointLimits {
            min: req(0)?,
            max: req(1)?,
            max_rate: req(2)?,
            max_acceleration: pick::<T, A::Error>(rad[3], deg[3], key(3, 0), key(3, 1))?,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names here are the ones the shape check and the documentation use.
    #[test]
    fn keys_pair_each_radian_field_with_its_degree_twin() {
        for q in 0..4 {
            assert_eq!(JOINT_KEYS[2 * q], JOINT_FIELDS[q]);
            let deg = JOINT_KEYS[2 * q + 1];
            assert!(
                deg.starts_with(JOINT_FIELDS[q]) && deg.contains("_deg"),
                "{deg}"
            );
        }
        assert_eq!(LEG_KEYS.len(), LEG_FIELDS.len() + 1);
        assert_eq!(ZERO_KEYS, ["offset", "offset_deg", "direction"]);
        assert!(LEG_FIELDS.iter().all(|f| LEG_KEYS.contains(f)));
    }

    /// The list form of a leg and of a joint (what plain-sequence formats write) is the radian
    /// form, field for field; keys read from an owned buffer work as borrowed ones do.
    #[test]
    fn list_form_and_owned_keys_read_the_radian_form() {
        use crate::robot::{paper_prototype, RobotSpec};
        use serde_json::{json, Value};
        let spec = RobotSpec::from(paper_prototype::<f64>());
        let mut value = serde_json::to_value(spec).expect("json");
        for leg in value["legs"].as_array_mut().expect("legs") {
            let joint = |j: &Value| json!([j["min"], j["max"], j["max_rate"]]);
            let l = &leg["limits"];
            let limits = json!([joint(&l["coxa"]), joint(&l["femur"]), joint(&l["tibia"])]);
            *leg = json!([
                leg["mount"],
                leg["mount_yaw"],
                leg["side"],
                leg["links"],
                limits
            ]);
        }
        let back: RobotSpec<f64, 6> = serde_json::from_value(value).expect("list form");
        assert_eq!(back, spec);
        let text = serde_json::to_string(&spec).expect("json");
        let back: RobotSpec<f64, 6> =
            serde_json::from_reader(text.replace("\"min\"", "\"min_deg\"").as_bytes())
                .expect("owned keys");
        assert_eq!(
            back.legs[0].limits.coxa.min,
            spec.legs[0].limits.coxa.min.to_radians()
        );
    }
}
