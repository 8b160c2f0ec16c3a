//! What a refusal carries to say why: the legs it is about, and why a leg could not support.

use core::fmt;

use super::{Compact, Degrees, Error, Joint, Metres};

/// A set of legs, by their 1-based numbers, without allocation: legs 1 to 128 (a leg beyond 128
/// is not recorded).
///
/// # Example
/// ```
/// use hexapose::LegSet;
/// let set: LegSet = [2, 3, 6].into_iter().collect();
/// assert!(set.contains(3) && !set.contains(4));
/// assert_eq!(set.len(), 3);
/// assert_eq!(set.to_string(), "2, 3, 6");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct LegSet {
    bits: u128,
}

impl LegSet {
    /// The largest leg number a set records.
    pub const MAX_LEG: usize = 128;

    /// The empty set.
    pub const EMPTY: LegSet = LegSet { bits: 0 };

    /// Adds leg `leg` (1-based); a leg of 0 or beyond [`LegSet::MAX_LEG`] is not recorded.
    pub fn insert(&mut self, leg: usize) {
        if (1..=Self::MAX_LEG).contains(&leg) {
            self.bits |= 1u128 << (leg - 1);
        }
    }

    /// `true` when leg `leg` (1-based) is in the set.
    pub fn contains(&self, leg: usize) -> bool {
        (1..=Self::MAX_LEG).contains(&leg) && self.bits & (1u128 << (leg - 1)) != 0
    }

    /// How many legs the set holds.
    pub fn len(&self) -> usize {
        self.bits.count_ones() as usize
    }

    /// `true` for the empty set.
    pub fn is_empty(&self) -> bool {
        self.bits == 0
    }

    /// The legs in increasing order (1-based).
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        (1..=Self::MAX_LEG).filter(move |&l| self.contains(l))
    }

    /// The legs whose flag is set, numbered from 1.
    pub fn from_flags(flags: &[bool]) -> LegSet {
        flags
            .iter()
            .enumerate()
            .filter(|(_, &f)| f)
            .map(|(i, _)| i + 1)
            .collect()
    }
}

impl FromIterator<usize> for LegSet {
    fn from_iter<I: IntoIterator<Item = usize>>(iter: I) -> Self {
        let mut set = LegSet::EMPTY;
        for leg in iter {
            set.insert(leg);
        }
        set
    }
}

impl fmt::Display for LegSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, leg) in self.iter().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{leg}")?;
        }
        Ok(())
    }
}

/// What stops a leg from supporting the body at a point of the path.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Cause {
    /// The fixed foot is out of the leg's span: the femur-to-foot distance (m) and the span.
    OutOfReach {
        /// The femur-to-foot distance (m).
        distance: f64,
        /// The shortest span (m).
        min: f64,
        /// The longest span (m).
        max: f64,
    },
    /// A joint angle leaves its limits (or comes within rounding of one).
    JointLimit {
        /// The joint.
        joint: Joint,
        /// Its angle there (rad).
        value: f64,
        /// The limit (rad).
        bound: f64,
    },
    /// The leg's Jacobian is singular there (a straight knee, or the foot on the coxa axis).
    Singular {
        /// `"straight knee"` or `"foot on the coxa axis"`.
        reason: &'static str,
    },
    /// A joint would turn half a turn from its measured angle.
    HalfTurn {
        /// The joint.
        joint: Joint,
    },
    /// Another failure (a non-finite value on the way).
    Other,
}

impl From<&Error> for Cause {
    fn from(e: &Error) -> Cause {
        match *e {
            Error::OutOfReach {
                distance, min, max, ..
            } => Cause::OutOfReach { distance, min, max },
            Error::JointLimit {
                joint,
                value,
                bound,
                ..
            } => Cause::JointLimit {
                joint,
                value,
                bound,
            },
            Error::Singular { reason, .. } => Cause::Singular { reason },
            Error::HalfTurn { joint, .. } => Cause::HalfTurn { joint },
            _ => Cause::Other,
        }
    }
}

impl fmt::Display for Cause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Cause::OutOfReach { distance, min, max } => write!(
                f,
                "out of reach (femur to foot {}, span [{}, {}])",
                Metres(distance),
                Metres(min),
                Metres(max)
            ),
            Cause::JointLimit {
                joint,
                value,
                bound,
            } => write!(
                f,
                "{joint} at {}, limit {}",
                Degrees(value, "°"),
                Degrees(bound, "°")
            ),
            Cause::Singular { reason } => write!(f, "singular ({reason})"),
            Cause::HalfTurn { joint } => write!(f, "{joint} half a turn from its measured angle"),
            Cause::Other => f.write_str("its inverse kinematics fails"),
        }
    }
}

/// Why one grounded leg could not support the body: the first point of the path where it fails.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blocked {
    /// The leg (1-based).
    pub leg: usize,
    /// Where on the path, s ∈ [0, 1].
    pub at_s: f64,
    /// The body's attitude there: yaw, pitch, roll (rad).
    pub attitude: [f64; 3],
    /// What stops it.
    pub cause: Cause,
}

impl fmt::Display for Blocked {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [y, p, r] = self.attitude;
        write!(
            f,
            "leg {} cannot support from s = {} (yaw {}, pitch {}, roll {}): {}",
            self.leg,
            Compact(self.at_s, 3),
            Degrees(y, "°"),
            Degrees(p, "°"),
            Degrees(r, "°"),
            self.cause
        )
    }
}

/// The legs a refusal for too few support legs names, with their reasons: up to
/// [`BlockedLegs::CAPACITY`] legs, in leg order, and how many more there were.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BlockedLegs {
    legs: [Option<Blocked>; BlockedLegs::CAPACITY],
    more: usize,
}

impl BlockedLegs {
    /// How many legs a refusal names with their reasons. Three is enough to show why a stance
    /// of three support legs cannot be formed; the count of the rest follows.
    pub const CAPACITY: usize = 3;

    /// No legs.
    pub const NONE: BlockedLegs = BlockedLegs {
        legs: [None; BlockedLegs::CAPACITY],
        more: 0,
    };

    /// Adds a leg's reason; past the capacity it is only counted.
    pub fn push(&mut self, blocked: Blocked) {
        match self.legs.iter_mut().find(|b| b.is_none()) {
            Some(slot) => *slot = Some(blocked),
            None => self.more += 1,
        }
    }

    /// The legs named, with their reasons.
    pub fn iter(&self) -> impl Iterator<Item = &Blocked> + '_ {
        self.legs.iter().flatten()
    }

    /// How many more legs could not support than are named.
    pub fn more(&self) -> usize {
        self.more
    }

    /// `true` when no leg is named.
    pub fn is_empty(&self) -> bool {
        self.legs[0].is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_leg_set_holds_legs_one_to_128_only() {
        let mut s = LegSet::EMPTY;
        for leg in [0, 1, 64, 128, 129] {
            s.insert(leg);
        }
        assert_eq!(s.iter().collect::<std::vec::Vec<_>>(), [1, 64, 128]);
        assert!(!s.contains(0) && !s.contains(129));
        assert_eq!(LegSet::from_flags(&[true, false, true]).to_string(), "1, 3");
    }

    #[test]
    fn blocked_legs_keep_the_first_three_and_count_the_rest() {
        let mut b = BlockedLegs::NONE;
        assert!(b.is_empty());
        for leg in 1..=5 {
            b.push(Blocked {
                leg,
                at_s: 0.5,
                attitude: [0.0; 3],
                cause: Cause::Other,
            });
        }
        assert_eq!(
            b.iter().map(|b| b.leg).collect::<std::vec::Vec<_>>(),
            [1, 2, 3]
        );
        assert_eq!(b.more(), 2);
    }
}
