use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use super::{BufferRobot, Controller, Law, Mode, Problem, State};
use crate::MotionError;

/// The simulated robot: its true parameters, which may differ from the controller's model,
/// and the disturbances of Section 5.3.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// The true dynamics.
    pub robot: BufferRobot,
    /// Standard deviation of white Gaussian noise on the stand throughput `U_hat`, drawn
    /// afresh every controller sample (Fig 5.6: 2).
    pub stand_noise_std: f64,
    /// Data added to the buffer at given times (Fig 5.5: at 40 s).
    pub impulses: Vec<Impulse>,
}

/// Data dropped into the buffer at once.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Impulse {
    /// When, s.
    pub time_s: f64,
    /// How much, in the buffer's unit.
    pub data: f64,
}

/// How long and how finely to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulation {
    /// Duration, s.
    pub duration_s: f64,
    /// Integration steps per controller sample: the output resolution, and when impulses and
    /// the buffer's floor act.
    pub substeps: usize,
    /// Seed of the throughput noise.
    pub seed: u64,
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            duration_s: 60.0,
            substeps: 20,
            seed: 1,
        }
    }
}

/// The most integration steps (and samples kept) in one run: 8 bytes x 7 fields each.
pub const MAX_STEPS: f64 = 2e7;

/// One instant of a simulated run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub time_s: f64,
    /// Tracking error `Delta`, m.
    pub delta_m: f64,
    /// Speed `v`, m/s.
    pub speed_m_s: f64,
    /// Integral state `Delta_I`, m s.
    pub delta_integral: f64,
    /// Buffer `z`.
    pub buffer: f64,
    /// The mode in force.
    pub mode: Mode,
    /// The acceleration in force, m/s^2.
    pub u: f64,
}

/// A simulated run, sampled `substeps` times per controller sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    /// The samples, the first at `t = 0`.
    pub samples: Vec<Sample>,
    /// Samples per controller sample: `samples[n * substeps]` is the state at `t = n tau`.
    pub substeps: usize,
}

impl Sample {
    /// The augmented state `(Delta, v, Delta_I, z, 1)`.
    pub fn state(&self) -> State {
        State::from([
            self.delta_m,
            self.speed_m_s,
            self.delta_integral,
            self.buffer,
            1.0,
        ])
    }
}

impl Simulation {
    /// Runs the law `controller` on `plant` from `x0 = (Delta, v, Delta_I, z)`.
    ///
    /// The controller acts every `tau` with zero-order hold. Between its samples the dynamics
    /// are integrated exactly over each substep: the motion by the matrix exponential, the buffer
    /// as `z <- max(0, z + (R_in - U) h)`, which is exact for a constant rate.
    pub fn run(
        &self,
        controller: &(impl Law + ?Sized),
        plant: &Plant,
        x0: [f64; 4],
    ) -> Result<Trajectory, MotionError> {
        MotionError::check(
            self.duration_s > 0.0 && self.duration_s.is_finite(),
            "duration",
            self.duration_s,
            "a finite duration > 0 s",
        )?;
        MotionError::check(
            self.substeps > 0,
            "substeps",
            self.substeps as f64,
            "at least one step per sample",
        )?;
        MotionError::check(
            plant.stand_noise_std >= 0.0 && plant.stand_noise_std.is_finite(),
            "stand_noise_std",
            plant.stand_noise_std,
            "a finite standard deviation >= 0",
        )?;
        for v in x0 {
            MotionError::check(v.is_finite(), "x0", v, "a finite initial state")?;
        }
        for i in &plant.impulses {
            MotionError::check(i.time_s >= 0.0, "impulse time", i.time_s, "a time >= 0 s")?;
            MotionError::check(
                i.data.is_finite(),
                "impulse data",
                i.data,
                "a finite amount",
            )?;
        }
        let noise =
            Normal::new(0.0, plant.stand_noise_std).map_err(|_| MotionError::InvalidParameter {
                name: "stand_noise_std",
                value: plant.stand_noise_std,
                expected: "a finite standard deviation >= 0".into(),
            })?;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let tau = controller.problem().tau();
        let steps_total = self.duration_s / tau * self.substeps as f64;
        MotionError::check(
            steps_total <= MAX_STEPS,
            "duration",
            self.duration_s,
            format!("at most {MAX_STEPS:e} integration steps (duration / tau x substeps)"),
        )?;
        let h = tau / self.substeps as f64;
        let steps = Mode::BOTH.map(|m| plant.robot.discretize(m, h));
        let samples_n = (self.duration_s / tau).ceil() as usize;
        let mut x = State::from([x0[0], x0[1], x0[2], x0[3].max(0.0), 1.0]);
        let mut pending: Vec<Impulse> = plant.impulses.clone();
        pending.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let mut pending = pending.into_iter().peekable();
        let mut out = Vec::with_capacity(samples_n * self.substeps + 1);
        let record = |t: f64, x: &State, mode: Mode, u: f64| Sample {
            time_s: t,
            delta_m: x[0],
            speed_m_s: x[1],
            delta_integral: x[2],
            buffer: x[3],
            mode,
            u,
        };
        for n in 0..samples_n {
            let decision = controller.decide(&x);
            let throughput = match decision.mode {
                Mode::Stand => plant.robot.stand_throughput + noise.sample(&mut rng),
                Mode::Drive => plant.robot.drive_throughput,
            };
            let rate = plant.robot.inflow - throughput;
            let (phi, gamma) = &steps[decision.mode as usize];
            for s in 0..self.substeps {
                let t = (n * self.substeps + s) as f64 * h;
                while let Some(i) = pending.next_if(|i| i.time_s <= t + 0.5 * h) {
                    x[3] = (x[3] + i.data).max(0.0);
                }
                out.push(record(t, &x, decision.mode, decision.u));
                let z = (x[3] + rate * h).max(0.0);
                x = phi * x + gamma * decision.u;
                x[3] = z;
            }
        }
        let last = out.last().map_or((Mode::Drive, 0.0), |s| (s.mode, s.u));
        out.push(record(samples_n as f64 * tau, &x, last.0, last.1));
        Ok(Trajectory {
            samples: out,
            substeps: self.substeps,
        })
    }
}

/// The periodic motion a run settles into.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitCycle {
    /// The first and last stop onsets measured, s: the cycles lie between them.
    pub span_s: (f64, f64),
    /// Mean time between the starts of consecutive stops, s.
    pub period_s: f64,
    /// Smallest and largest of those times, s.
    pub period_range_s: (f64, f64),
    /// Fraction of the time standing, over whole cycles.
    pub stop_fraction: f64,
    /// Whole cycles measured.
    pub cycles: usize,
}

impl Trajectory {
    /// The limit cycle over the stops that start in `[from_s, to_s]`, if two or more do.
    pub fn limit_cycle(&self, from_s: f64, to_s: f64) -> Option<LimitCycle> {
        let onsets: Vec<usize> = (1..self.samples.len())
            .filter(|&i| {
                self.samples[i].mode == Mode::Stand
                    && self.samples[i - 1].mode == Mode::Drive
                    && (from_s..=to_s).contains(&self.samples[i].time_s)
            })
            .collect();
        let (&first, &last) = (onsets.first()?, onsets.last()?);
        if first == last {
            return None;
        }
        let periods: Vec<f64> = onsets
            .windows(2)
            .map(|w| self.samples[w[1]].time_s - self.samples[w[0]].time_s)
            .collect();
        let span = self.samples[last].time_s - self.samples[first].time_s;
        let standing: f64 = self.samples[first..last]
            .windows(2)
            .filter(|w| w[0].mode == Mode::Stand)
            .map(|w| w[1].time_s - w[0].time_s)
            .sum();
        Some(LimitCycle {
            span_s: (self.samples[first].time_s, self.samples[last].time_s),
            period_s: span / periods.len() as f64,
            period_range_s: (
                periods.iter().copied().fold(f64::INFINITY, f64::min),
                periods.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ),
            stop_fraction: standing / span,
            cycles: periods.len(),
        })
    }

    /// The states and the inputs decided at the controller's samples, `t = n tau`, `n < N`
    /// (the run's final state, at `N tau`, has no decision of its own).
    pub fn decisions(&self) -> impl Iterator<Item = &Sample> {
        let decided = self.samples.len().saturating_sub(1);
        self.samples[..decided].iter().step_by(self.substeps.max(1))
    }

    /// The cost (5.1) of the run from its first state, `sum_n eta^n l(x[n], u[n])` over the
    /// controller's samples (a run of `n` samples leaves out at most `eta^n` of the tail).
    pub fn discounted_cost(&self, problem: &Problem) -> f64 {
        let mut weight = 1.0;
        let mut total = 0.0;
        for s in self.decisions() {
            total += weight * problem.stage_cost(&s.state(), s.u);
            weight *= problem.eta();
        }
        total
    }

    /// The stage cost of (5.1) per second over the whole cycles of `cycle`: the sum of
    /// `l(x[n], u[n])` over the controller's samples in them, divided by their duration.
    pub fn mean_stage_cost_per_s(&self, problem: &Problem, cycle: &LimitCycle) -> f64 {
        let (from, to) = cycle.span_s;
        let total: f64 = self
            .decisions()
            .filter(|s| s.time_s >= from - 1e-9 && s.time_s < to - 1e-9)
            .map(|s| problem.stage_cost(&s.state(), s.u))
            .sum();
        total / (to - from)
    }

    /// `max |Delta|` over the run, m.
    pub fn max_abs_delta(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| s.delta_m.abs())
            .fold(0.0, f64::max)
    }

    /// `max z` over the run.
    pub fn max_buffer(&self) -> f64 {
        self.samples.iter().map(|s| s.buffer).fold(0.0, f64::max)
    }

    /// The longest uninterrupted stop, s: a controller that stalls stands until the end.
    pub fn longest_stop_s(&self) -> f64 {
        let mut longest: f64 = 0.0;
        let mut since = None;
        for s in &self.samples {
            match (s.mode, since) {
                (Mode::Stand, None) => since = Some(s.time_s),
                (Mode::Drive, Some(t0)) => {
                    longest = longest.max(s.time_s - t0);
                    since = None;
                }
                _ => {}
            }
        }
        if let (Some(t0), Some(end)) = (since, self.samples.last()) {
            longest = longest.max(end.time_s - t0);
        }
        longest
    }
}

/// Whether a controller regulates its own nominal plant: the check `camp hybrid solve` runs
/// before it ships a table.
///
/// Relaxed DP bounds the value function, not the closed loop: some iterations' tables make the
/// robot stand for ever, crawl in one-sample stop-and-go bursts at the buffer's floor, or never
/// stop. A healthy controller, started at rest with an empty buffer, settles within `duration`
/// into stops no shorter than `MIN_PERIOD_SAMPLES` samples per cycle that keep the buffer level
/// (the stop fraction balances the rates, `(R_in - U_bar) / (U_hat - U_bar)`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Health {
    /// The cycle over the second half of the run, if any.
    pub cycle: Option<LimitCycle>,
    /// The stop fraction that keeps the buffer level.
    pub balanced_stop_fraction: f64,
    /// The longest stop, s.
    pub longest_stop_s: f64,
    /// `max |Delta|` over the second half, m.
    pub max_abs_delta_m: f64,
    /// The cost (5.1) of the run from rest with an empty buffer.
    pub discounted_cost: f64,
    /// Whether the cycle and the stops are sound.
    pub healthy: bool,
}

/// How long a closed-loop check runs to decide whether a table ships, s: long enough for the
/// loop to settle into its cycle and show it over the second half.
pub const HEALTH_RUN_S: f64 = 120.0;

/// The shortest healthy cycle, in controller samples.
pub const MIN_PERIOD_SAMPLES: f64 = 10.0;
/// How far the stop fraction may stray from the balanced one in a healthy cycle.
pub const STOP_FRACTION_SLACK: f64 = 0.05;

impl Health {
    /// Simulates `controller` on its own model for `duration_s` from rest with an empty buffer.
    pub fn assess(controller: &Controller, duration_s: f64) -> Result<Self, MotionError> {
        let robot = *controller.problem().robot();
        let plant = Plant {
            robot,
            stand_noise_std: 0.0,
            impulses: Vec::new(),
        };
        let run = Simulation {
            duration_s,
            substeps: 1,
            ..Simulation::default()
        }
        .run(controller, &plant, [0.0; 4])?;
        let half = duration_s / 2.0;
        let cycle = run.limit_cycle(half, duration_s);
        let balanced = (robot.inflow - robot.drive_throughput)
            / (robot.stand_throughput - robot.drive_throughput);
        let tau = controller.problem().tau();
        let longest_stop_s = run.longest_stop_s();
        let healthy = cycle.is_some_and(|c| {
            c.period_range_s.0 >= MIN_PERIOD_SAMPLES * tau - 1e-9
                && (c.stop_fraction - balanced).abs() <= STOP_FRACTION_SLACK
        }) && longest_stop_s < half;
        let max_abs_delta_m = run
            .samples
            .iter()
            .filter(|s| s.time_s >= half)
            .map(|s| s.delta_m.abs())
            .fold(0.0, f64::max);
        Ok(Health {
            cycle,
            balanced_stop_fraction: balanced,
            longest_stop_s,
            max_abs_delta_m,
            discounted_cost: run.discounted_cost(controller.problem()),
            healthy,
        })
    }
}
