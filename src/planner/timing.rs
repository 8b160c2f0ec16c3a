//! The period: the exact time-scaling rule of [model: profiles](crate::model#profiles).
//!
//! Under shape-preserving time scaling `s_T(t) = s(t/T)`, every joint rate of the plan is
//! `q̇(t) = (dq/dτ)(τ)/T` and every joint acceleration `q̈(t) = (d²q/dτ²)(τ)/T²`, τ = t/T. So with
//! the peaks `P_ij = max_τ |dq_ij/dτ|` and `Q_ij = max_τ |d²q_ij/dτ²|` of the plan in normalised
//! time, the shortest period that keeps joint j of leg i within its rate limit V_ij and
//! acceleration limit A_ij is exactly
//!
//! ```text
//! T_min = max_ij max(P_ij / V_ij, √(Q_ij / A_ij))
//! ```
//!
//! No search over guessed periods is involved. This is the paper's own procedure ("for each
//! joint, the corresponding adjustment period T_ij was obtained, and the largest of all T_ij was
//! taken"), made exact.

use crate::error::Joint;
use crate::scalar::Real;

/// The joint that sets a period, and by how much.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bottleneck<T> {
    /// The shortest period this joint allows (s).
    pub period: T,
    /// The leg (1-based).
    pub leg: usize,
    /// The joint.
    pub joint: Joint,
    /// `true` when the acceleration limit sets it, `false` for the rate limit.
    pub acceleration: bool,
}

/// The joint that sets the shortest period, for per-joint peaks in normalised time and their
/// limits (the period itself is [`Bottleneck::period`]).
///
/// `rate_peaks[i][j]` is `max_τ |dq_ij/dτ|` (rad), `acc_peaks[i][j]` is `max_τ |d²q_ij/dτ²|`
/// (rad); `rate_limits[i][j]` (rad/s) and `acc_limits[i][j]` (rad/s², `None` for no limit). Legs
/// with `used[i] == false` are skipped. Returns the bottleneck joint, or `None` when nothing
/// moves.
///
/// # Example
/// ```
/// use hexapose::planner::timing::bottleneck;
/// // One leg whose hip moves 2 rad per unit of normalised time at its peak, limit 1 rad/s.
/// let b = bottleneck(&[[0.5, 2.0, 1.0]], &[[0.0; 3]], &[[1.0; 3]], &[[None; 3]], &[true]).unwrap();
/// assert_eq!(b.period, 2.0);
/// assert_eq!(b.joint, hexapose::Joint::Femur);
/// ```
pub fn bottleneck<T: Real, const N: usize>(
    rate_peaks: &[[T; 3]; N],
    acc_peaks: &[[T; 3]; N],
    rate_limits: &[[T; 3]; N],
    acc_limits: &[[Option<T>; 3]; N],
    used: &[bool; N],
) -> Option<Bottleneck<T>> {
    let mut best: Option<Bottleneck<T>> = None;
    let mut consider = |period: T, leg: usize, j: usize, acceleration: bool| {
        if period.partial_cmp(&T::zero()) != Some(core::cmp::Ordering::Greater) {
            return;
        }
        if best.is_none_or(|b| period > b.period) {
            best = Some(Bottleneck {
                period,
                leg: leg + 1,
                joint: Joint::from_index(j).unwrap_or(Joint::Coxa),
                acceleration,
            });
        }
    };
    for i in 0..N {
        if !used[i] {
            continue;
        }
        for j in 0..3 {
            consider(rate_peaks[i][j] / rate_limits[i][j], i, j, false);
            if let Some(a) = acc_limits[i][j] {
                consider((acc_peaks[i][j] / a).sqrt(), i, j, true);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The acceleration rule: a joint whose peak |d²q/dτ²| is 8 rad under a 2 rad/s² limit needs
    /// T ≥ √(8/2) = 2 s, which beats its rate rule (1 rad at 1 rad/s: 1 s); a joint without an
    /// acceleration limit is held to its rate rule only, and an unused leg is skipped.
    #[test]
    fn the_acceleration_limit_sets_the_period_by_its_square_root() {
        let rate_peaks = [[1.0, 0.5, 0.2], [9.0, 9.0, 9.0]];
        let acc_peaks = [[8.0, 50.0, 0.0], [99.0, 99.0, 99.0]];
        let rate_limits = [[1.0; 3]; 2];
        let acc_limits = [[Some(2.0), None, None], [Some(1.0); 3]];
        let b = bottleneck(
            &rate_peaks,
            &acc_peaks,
            &rate_limits,
            &acc_limits,
            &[true, false],
        )
        .expect("something moves");
        assert_eq!(b.period, 2.0);
        assert_eq!((b.leg, b.joint, b.acceleration), (1, Joint::Coxa, true));
        // Without the acceleration limit the rate rule sets it.
        let b = bottleneck(
            &rate_peaks,
            &acc_peaks,
            &rate_limits,
            &[[None; 3]; 2],
            &[true, false],
        )
        .expect("something moves");
        assert_eq!((b.period, b.acceleration), (1.0, false));
    }
}
