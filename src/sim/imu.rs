//! The IMU: the body's attitude and body-frame angular velocity, sampled at an output rate,
//! delivered after a latency, with a constant bias and seeded Gaussian noise.

use std::collections::VecDeque;

use nalgebra::Vector3;

use super::rng::Rng;
use super::robot::{SimRobot, EVENT_RESOLUTION};
use crate::attitude::Attitude;
use crate::hal::{ImuReading, Instant};

/// The IMU's state: its noise source, the samples on their way and the latest delivered one.
#[derive(Clone, Debug)]
pub(super) struct Imu {
    pub(super) rng: Rng,
    pub(super) queue: VecDeque<(f64, ImuReading<f64>)>,
    pub(super) current: ImuReading<f64>,
    pub(super) next_index: u64,
}

impl<const N: usize> SimRobot<N> {
    /// Takes the samples due by now on the output grid of `rate` (Hz), each to be delivered
    /// one latency later.
    pub(super) fn queue_imu_samples(&mut self, rate: f64) {
        while self.imu.next_index as f64 / rate <= self.time + EVENT_RESOLUTION {
            let mut r = self.imu_sample();
            let sampled = self.imu.next_index as f64 / rate;
            r.time = Instant::saturating_from_secs_f64(sampled);
            let ready = sampled + self.config.imu.latency;
            self.imu.queue.push_back((ready, r));
            self.imu.next_index += 1;
        }
    }

    /// A noisy reading of the body's current state, stamped now.
    pub(super) fn imu_sample(&mut self) -> ImuReading<f64> {
        let cfg = self.config.imu;
        let e = self.body_attitude().to_vector();
        let gyro = self.body.inverse() * self.body_omega;
        let rng = &mut self.imu.rng;
        let mut att = [0.0; 3];
        let mut g = [0.0; 3];
        for k in 0..3 {
            att[k] = e[k] + cfg.attitude_bias[k] + cfg.attitude_noise * rng.normal();
            g[k] = gyro[k] + cfg.rate_bias[k] + cfg.rate_noise * rng.normal();
        }
        ImuReading {
            attitude: Attitude::new(att[0], att[1], att[2]),
            angular_velocity: Vector3::from(g),
            time: self.now(),
        }
    }

    /// The latest reading delivered by now (a fresh sample when there is no output rate).
    pub(super) fn imu_read(&mut self) -> ImuReading<f64> {
        if self.config.imu.output_rate_hz.is_none() {
            let r = self.imu_sample();
            self.imu.current = r;
            return r;
        }
        while let Some(&(ready, r)) = self.imu.queue.front() {
            if ready > self.time + EVENT_RESOLUTION {
                break;
            }
            self.imu.current = r;
            self.imu.queue.pop_front();
        }
        self.imu.current
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use crate::hal::AttitudeSensor;
    use crate::sim::testing::{quiet, section5};
    use crate::sim::SimConfig;

    #[test]
    fn imu_output_rate_latency_bias_and_noise() {
        let mut cfg = quiet();
        cfg.imu.attitude_bias = [0.001, -0.002, 0.003];
        let mut sim = section5(cfg);
        let truth = sim.body_attitude().to_vector();
        let mut last = f64::NEG_INFINITY;
        for k in 1..=100 {
            let t = k as f64 * 0.002;
            sim.advance_to(t).unwrap();
            let r = sim.read_attitude().unwrap();
            // Stamped on the 200 Hz grid, at least 5 ms old and at most 10 ms; until the first
            // sample arrives, the reading of the robot standing at the start, stamped 0.
            let stamp = r.time.as_secs_f64();
            let grid = stamp * 200.0;
            assert!((grid - grid.round()).abs() < 1e-9);
            if t < 0.005 {
                assert_eq!(stamp, 0.0);
            } else {
                assert!(t - stamp >= 0.005 - 1e-9 && t - stamp <= 0.010 + 1e-9);
            }
            assert!(stamp >= last);
            last = stamp;
            let bias = r.attitude.to_vector() - truth;
            assert!((bias - Vector3::new(0.001, -0.002, 0.003)).abs().max() < 1e-12);
        }

        let mut cfg = quiet();
        cfg.imu.attitude_noise = 0.1f64.to_radians();
        cfg.imu.rate_noise = 0.2f64.to_radians();
        let mut sim = section5(cfg);
        let (mut a, mut g) = (Vec::new(), Vec::new());
        for k in 1..=4000 {
            sim.advance_to(k as f64 * 0.005).unwrap();
            let r = sim.read_attitude().unwrap();
            a.push(r.attitude.pitch - truth.y);
            g.push(r.angular_velocity.z);
        }
        let sd = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        assert!((sd(&a) / 0.1f64.to_radians() - 1.0).abs() < 0.1);
        assert!((sd(&g) / 0.2f64.to_radians() - 1.0).abs() < 0.1);
    }

    #[test]
    fn the_seed_reproduces_the_noise() {
        let read = |seed| {
            let mut cfg = SimConfig::default();
            cfg.imu.seed = seed;
            let mut sim = section5(cfg);
            sim.advance_to(0.05).unwrap();
            sim.read_attitude().unwrap()
        };
        assert_eq!(read(7), read(7));
        assert_ne!(read(7), read(8));
    }
}
