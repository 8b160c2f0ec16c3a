//! The IMU model, with the parameters of the kinematic simulator's [`ImuConfig`]: the body's
//! attitude and body-frame angular velocity, sampled on the engine's steps at the output rate,
//! delivered one latency later, with a constant bias and seeded Gaussian white noise
//! ([`Rng`]). A reading's timestamp is its sampling instant, as the hal asks.

use std::collections::VecDeque;

use hexapose::hal::{ImuReading, Instant};
use hexapose::nalgebra::Vector3;
use hexapose::sim::{ImuConfig, Rng};
use hexapose::Attitude;

/// Rounding allowance when comparing step times with the sample grid (s).
const EPS: f64 = 1e-9;

#[derive(Clone, Debug)]
pub(crate) struct Imu {
    config: ImuConfig,
    rng: Rng,
    next_index: u64,
    queue: VecDeque<(f64, ImuReading<f64>)>,
    current: Option<ImuReading<f64>>,
}

fn instant(t: f64) -> Instant {
    Instant::from_nanos((t.max(0.0) * 1e9).round() as u64)
}

impl Imu {
    pub(crate) fn new(config: ImuConfig) -> Self {
        Imu {
            config,
            rng: Rng::new(config.seed),
            next_index: 0,
            queue: VecDeque::new(),
            current: None,
        }
    }

    fn noisy(&mut self, t: f64, att: Attitude<f64>, gyro: Vector3<f64>) -> ImuReading<f64> {
        let c = self.config;
        let e = att.to_vector();
        let mut a = [0.0; 3];
        let mut g = [0.0; 3];
        for k in 0..3 {
            a[k] = e[k] + c.attitude_bias[k] + c.attitude_noise * self.rng.normal();
            g[k] = gyro[k] + c.rate_bias[k] + c.rate_noise * self.rng.normal();
        }
        ImuReading {
            attitude: Attitude::new(a[0], a[1], a[2]),
            angular_velocity: Vector3::from(g),
            time: instant(t),
        }
    }

    /// Called after every engine step with the body's true state at time `t`.
    pub(crate) fn sample(&mut self, t: f64, att: Attitude<f64>, gyro: Vector3<f64>) {
        match self.config.output_rate_hz {
            None => {
                let r = self.noisy(t, att, gyro);
                self.current = Some(r);
            }
            Some(rate) => {
                // One sample per grid instant passed since the last step (at most one per step
                // when the rate is below the step rate), of the state at this step.
                if self.next_index as f64 / rate <= t + EPS {
                    let r = self.noisy(t, att, gyro);
                    self.queue.push_back((t + self.config.latency, r));
                    while self.next_index as f64 / rate <= t + EPS {
                        self.next_index += 1;
                    }
                }
            }
        }
    }

    /// The latest reading delivered by `t`. Before the first delivery: the first sample (the
    /// robot at rest at its start, read at once).
    pub(crate) fn read(&mut self, t: f64) -> ImuReading<f64> {
        while let Some(&(ready, r)) = self.queue.front() {
            if ready > t + EPS {
                break;
            }
            self.current = Some(r);
            self.queue.pop_front();
        }
        match (self.current, self.queue.front()) {
            (Some(r), _) => r,
            (None, Some(&(_, r))) => r,
            (None, None) => ImuReading {
                attitude: Attitude::zero(),
                angular_velocity: Vector3::zeros(),
                time: Instant::EPOCH,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latency_rate_and_bias() {
        let mut cfg = ImuConfig::ideal();
        cfg.output_rate_hz = Some(200.0);
        cfg.latency = 0.005;
        cfg.attitude_bias = [0.0, 0.01, 0.0];
        let mut imu = Imu::new(cfg);
        let att = Attitude::new(0.0, 0.1, 0.0);
        for k in 0..=40 {
            let t = k as f64 * 1e-3;
            imu.sample(t, att, Vector3::zeros());
            let r = imu.read(t);
            let stamp = r.time.as_secs_f64();
            // Samples every 5 ms, delivered 5 ms later.
            assert!(((stamp * 200.0).round() - stamp * 200.0).abs() < 1e-9);
            if t >= 0.005 - 1e-12 {
                assert!(
                    t - stamp >= 0.005 - 1e-9 && t - stamp < 0.010,
                    "{t} {stamp}"
                );
            }
            assert!((r.attitude.pitch - 0.11).abs() < 1e-12);
        }
    }
}
