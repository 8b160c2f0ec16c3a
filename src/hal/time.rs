//! Instants on the controller's clock, kept in integers.
//!
//! A float clock since boot loses its resolution as the robot stays on: an `f32` holding the
//! seconds since boot has steps of 7.8 ms after one day, coarser than a 500 Hz loop's period.
//! So the controller never does float math on an absolute time. It takes [`Instant`]s, exact to
//! the nanosecond however long the epoch lies behind, subtracts them in integer arithmetic, and
//! converts only the differences it needs (the time since the plan started, since the last
//! command, a reading's age) to seconds in `T`. Those are short, so they are exact in `f32` too.

use core::time::Duration;

use crate::error::Error;

/// An instant on the controller's clock: the time since an epoch of the caller's choosing (boot,
/// usually), to the nanosecond, in integers. It is the time the
/// [`PostureController`](crate::control::PostureController) steps at and the time an
/// [`ImuReading`](crate::hal::ImuReading) is stamped with.
///
/// Like `embassy_time::Instant` or an RTIC monotonic's instant it is a count since an epoch, not
/// a float; unlike them it is not tied to one tick rate, so any clock converts to it exactly
/// (to within a nanosecond for rates that do not divide 1 GHz):
///
/// - a tick count and its rate (an `embassy_time::Instant`'s `as_ticks()` with `TICK_HZ`, a
///   64-bit hardware timer): [`Instant::from_ticks`];
/// - a 32-bit counter that wraps (a millisecond SysTick, 49.7 days): [`WrappingTicks`];
/// - micro- or milliseconds since boot: [`Instant::from_micros`], [`Instant::from_millis`];
/// - a [`Duration`] since an epoch (with `std`, `start.elapsed()`): [`Instant::from_duration`]
///   or `Instant::from(duration)`;
/// - seconds in an `f64` (a simulation's clock): [`Instant::from_secs_f64`].
///
/// It spans [`Duration`]'s whole range (about 584 billion years), so it never wraps.
///
/// # Example
/// ```
/// use core::time::Duration;
/// use hexapose::hal::Instant;
/// // A 32768 Hz RTC counter one day after boot, and 2 ms later.
/// let a = Instant::from_ticks(86_400 * 32_768, 32_768)?;
/// let b = Instant::from_ticks(86_400 * 32_768 + 66, 32_768)?; // 66 ticks = 2.014 ms
/// assert_eq!(a, Instant::from_secs(86_400));
/// assert_eq!(b.checked_duration_since(a), Some(Duration::from_nanos(2_014_160)));
/// // Differences are exact however far the epoch lies behind.
/// assert_eq!(b.secs_since(a), 0.002_014_16);
/// assert_eq!(a.secs_since(b), -0.002_014_16);
/// # Ok::<(), hexapose::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Instant {
    since_epoch: Duration,
}

impl Instant {
    /// The epoch itself.
    pub const EPOCH: Instant = Instant {
        since_epoch: Duration::ZERO,
    };

    /// The latest instant there is, [`Duration::MAX`] after the epoch.
    pub const MAX: Instant = Instant {
        since_epoch: Duration::MAX,
    };

    /// The instant `since_epoch` after the epoch.
    pub const fn from_duration(since_epoch: Duration) -> Instant {
        Instant { since_epoch }
    }

    /// The instant `nanos` nanoseconds after the epoch.
    pub const fn from_nanos(nanos: u64) -> Instant {
        Instant::from_duration(Duration::from_nanos(nanos))
    }

    /// The instant `micros` microseconds after the epoch.
    pub const fn from_micros(micros: u64) -> Instant {
        Instant::from_duration(Duration::from_micros(micros))
    }

    /// The instant `millis` milliseconds after the epoch.
    pub const fn from_millis(millis: u64) -> Instant {
        Instant::from_duration(Duration::from_millis(millis))
    }

    /// The instant `secs` seconds after the epoch.
    pub const fn from_secs(secs: u64) -> Instant {
        Instant::from_duration(Duration::from_secs(secs))
    }

    /// The instant `ticks` ticks of a `tick_hz` clock after the epoch, rounded down to the
    /// nanosecond (exact when `tick_hz` divides 1 GHz). Integer arithmetic only.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a tick rate of 0 Hz.
    ///
    /// # Example
    /// ```
    /// use hexapose::hal::Instant;
    /// // embassy-time's default 1 MHz tick.
    /// assert_eq!(Instant::from_ticks(1_500_000, 1_000_000)?, Instant::from_millis(1_500));
    /// assert!(Instant::from_ticks(1, 0).is_err());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn from_ticks(ticks: u64, tick_hz: u64) -> Result<Instant, Error> {
        if tick_hz == 0 {
            return Err(zero_tick_rate());
        }
        Ok(from_ticks(ticks, tick_hz))
    }

    /// The instant `secs` seconds after the epoch, rounded to the nanosecond: for code that
    /// keeps its clock in an `f64` (a simulation, a desktop test). An `f64` resolves 1 ns only
    /// for the first 104 days after its epoch; a clock that runs longer belongs in integers.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite `secs`, [`Error::InvalidParameter`] for one
    /// before the epoch (negative) or beyond [`Instant::MAX`].
    ///
    /// # Example
    /// ```
    /// use hexapose::hal::Instant;
    /// assert_eq!(Instant::from_secs_f64(0.002)?, Instant::from_micros(2_000));
    /// assert!(Instant::from_secs_f64(-0.001).is_err());
    /// assert!(Instant::from_secs_f64(f64::NAN).is_err());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn from_secs_f64(secs: f64) -> Result<Instant, Error> {
        if !secs.is_finite() {
            return Err(Error::NonFinite {
                what: "time in seconds",
                leg: None,
            });
        }
        Duration::try_from_secs_f64(secs)
            .map(Instant::from_duration)
            .map_err(|_| Error::InvalidParameter {
                name: "time in seconds",
                reason: "must not be negative (before the epoch) nor beyond Instant::MAX \
                         (1.8e19 s)",
                value: secs,
            })
    }

    /// The time since the epoch.
    pub const fn duration_since_epoch(self) -> Duration {
        self.since_epoch
    }

    /// The time since the epoch in seconds, as an `f64`: for printing and for `f64` code. Code
    /// generic over the scalar works with differences ([`Instant::secs_since`]) instead.
    pub fn as_secs_f64(self) -> f64 {
        self.since_epoch.as_secs_f64()
    }

    /// `self − earlier`, or `None` when `earlier` is later.
    pub fn checked_duration_since(self, earlier: Instant) -> Option<Duration> {
        self.since_epoch.checked_sub(earlier.since_epoch)
    }

    /// `self + d`, or `None` past [`Instant::MAX`].
    pub fn checked_add(self, d: Duration) -> Option<Instant> {
        self.since_epoch.checked_add(d).map(Instant::from_duration)
    }

    /// `self − d`, or `None` before the epoch.
    pub fn checked_sub(self, d: Duration) -> Option<Instant> {
        self.since_epoch.checked_sub(d).map(Instant::from_duration)
    }

    /// `self − earlier` in seconds, negative when `earlier` is the later one: the difference is
    /// taken in integers and only then converted, so it is as exact as an `f64` of its size can
    /// be, however far both lie from the epoch.
    pub fn secs_since(self, earlier: Instant) -> f64 {
        match self.checked_duration_since(earlier) {
            Some(d) => d.as_secs_f64(),
            None => -earlier
                .checked_duration_since(self)
                .unwrap_or(Duration::ZERO)
                .as_secs_f64(),
        }
    }

    /// [`Instant::from_secs_f64`] for a time known to be finite and not negative, saturating at
    /// [`Instant::MAX`].
    #[cfg(feature = "sim")]
    pub(crate) fn saturating_from_secs_f64(secs: f64) -> Instant {
        Instant::from_secs_f64(secs).unwrap_or(if secs > 0.0 {
            Instant::MAX
        } else {
            Instant::EPOCH
        })
    }
}

impl From<Duration> for Instant {
    fn from(since_epoch: Duration) -> Instant {
        Instant::from_duration(since_epoch)
    }
}

/// `ticks` of a `tick_hz` (> 0) clock as an instant, rounded down to the nanosecond.
fn from_ticks(ticks: u64, tick_hz: u64) -> Instant {
    let secs = ticks / tick_hz;
    let rest = u128::from(ticks % tick_hz);
    // rest < tick_hz, so this is below 1e9 and fits a u32.
    let nanos = (rest * 1_000_000_000 / u128::from(tick_hz)) as u32;
    Instant::from_duration(Duration::new(secs, nanos))
}

fn zero_tick_rate() -> Error {
    Error::InvalidParameter {
        name: "tick rate",
        reason: "must be at least 1 Hz",
        value: 0.0,
    }
}

/// A free-running 32-bit tick counter that wraps, extended to [`Instant`]s that do not: a
/// millisecond SysTick count (`HAL_GetTick()`, `millis()`) wraps after 49.7 days, a 32-bit
/// microsecond timer after 71.6 minutes.
///
/// Feed it every reading of the counter with [`WrappingTicks::instant`]: it adds how far the
/// count moved since the last reading, modulo 2³², so it stays right across any number of
/// wraps as long as it reads the counter at least once per wrap period (each control step
/// does). Its epoch is the counter's last zero before the first reading.
///
/// An IMU driver that stamps its readings from the same counter keeps its own copy (it is
/// `Copy`) or is handed the step's instant; two copies fed from the same counter agree.
///
/// # Example
/// ```
/// use hexapose::hal::{Instant, WrappingTicks};
/// let mut clock = WrappingTicks::new(1_000)?; // a millisecond SysTick
/// let before = clock.instant(u32::MAX - 1); // 49.7 days after boot
/// let after = clock.instant(2); // the counter wrapped
/// assert_eq!(after.checked_duration_since(before), Some(core::time::Duration::from_millis(4)));
/// assert_eq!(after, Instant::from_millis(u64::from(u32::MAX) + 3));
/// # Ok::<(), hexapose::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct WrappingTicks {
    tick_hz: u64,
    last: Option<u32>,
    ticks: u64,
}

impl WrappingTicks {
    /// A counter that ticks at `tick_hz`, not read yet.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a tick rate of 0 Hz.
    pub fn new(tick_hz: u64) -> Result<WrappingTicks, Error> {
        if tick_hz == 0 {
            return Err(zero_tick_rate());
        }
        Ok(WrappingTicks {
            tick_hz,
            last: None,
            ticks: 0,
        })
    }

    /// The counter's rate (Hz).
    pub fn tick_hz(&self) -> u64 {
        self.tick_hz
    }

    /// The instant of the counter reading `count`, which must come at most 2³² − 1 ticks after
    /// the last reading (a reading that moved back is taken as a wrap).
    pub fn instant(&mut self, count: u32) -> Instant {
        self.ticks = match self.last {
            Some(last) => self
                .ticks
                .saturating_add(u64::from(count.wrapping_sub(last))),
            None => u64::from(count),
        };
        self.last = Some(count);
        from_ticks(self.ticks, self.tick_hz)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_convert_exactly() {
        assert_eq!(Instant::from_ticks(0, 1).unwrap(), Instant::EPOCH);
        assert_eq!(
            Instant::from_ticks(u64::MAX, 1).unwrap(),
            Instant::from_secs(u64::MAX)
        );
        // 1/3 Hz ticks, rounded down; the largest count at the fastest rate.
        assert_eq!(
            Instant::from_ticks(5, 3).unwrap(),
            Instant::from_nanos(1_666_666_666)
        );
        assert_eq!(
            Instant::from_ticks(u64::MAX, u64::MAX).unwrap(),
            Instant::from_secs(1)
        );
        assert!(matches!(
            Instant::from_ticks(1, 0),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(WrappingTicks::new(0).is_err());
    }

    #[test]
    fn seconds_are_checked() {
        assert!(matches!(
            Instant::from_secs_f64(f64::INFINITY),
            Err(Error::NonFinite { .. })
        ));
        for bad in [-f64::MAX, -1e-9, f64::MAX, 2e19] {
            assert!(
                matches!(
                    Instant::from_secs_f64(bad),
                    Err(Error::InvalidParameter { .. })
                ),
                "{bad}"
            );
        }
        assert_eq!(Instant::from_secs_f64(0.0).unwrap(), Instant::EPOCH);
        assert_eq!(
            Instant::from_secs_f64(86_400.002).unwrap(),
            Instant::from_millis(86_400_002)
        );
    }

    #[test]
    fn differences_are_signed_and_exact() {
        let day = Instant::from_secs(86_400);
        let later = Instant::from_micros(86_400_002_000);
        assert_eq!(later.secs_since(day), 0.002);
        assert_eq!(day.secs_since(later), -0.002);
        assert_eq!(day.secs_since(day), 0.0);
        assert_eq!(
            Instant::MAX.secs_since(Instant::EPOCH),
            Duration::MAX.as_secs_f64()
        );
        assert_eq!(day.checked_duration_since(later), None);
        assert_eq!(Instant::MAX.checked_add(Duration::from_nanos(1)), None);
        assert_eq!(Instant::EPOCH.checked_sub(Duration::from_nanos(1)), None);
        assert_eq!(
            day.checked_add(Duration::from_millis(2)),
            Some(Instant::from_millis(86_400_002))
        );
    }

    #[test]
    fn a_wrapping_counter_counts_its_wraps() {
        let mut c = WrappingTicks::new(1_000).unwrap();
        assert_eq!(c.instant(5), Instant::from_millis(5));
        let mut last = Instant::from_millis(5);
        // Through three wraps in steps of 2^30 + 7 ticks.
        let mut count = 5u32;
        for k in 1..=12u64 {
            count = count.wrapping_add((1 << 30) + 7);
            let now = c.instant(count);
            assert_eq!(now, Instant::from_millis(5 + k * ((1 << 30) + 7)));
            assert!(now > last);
            last = now;
        }
        // The same reading twice is the same instant.
        assert_eq!(c.instant(count), last);
    }
}
