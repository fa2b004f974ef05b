//! The base-station robot's motion controllers that exploit multipath fading: the controllers
//! of chapters 3-5 (camp-motion), each behind [`MotionController`], so the layers above see no
//! difference. All three measure the tracking error as the lead on the reference,
//! `Delta = position - reference` ([`Sense::lead_m`]), and drive at their own speeds as in the
//! thesis; the guard of [`crate::sim`] overrules any step that would break the group's
//! connectivity or the tracking bound.

use std::collections::VecDeque;

use camp_motion::hybrid::{self, Mode, State};
use camp_motion::stopping::{Decision, StopAndGo, Strategy};
use camp_motion::timed::Stopper;
use camp_radio::utility::{Throughput, Utility};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::layers::{MotionController, Sense};

/// Channel-triggered stopping (chapter 3): the robot samples the SNR at every step, drives at
/// `v_max` or stands, and decides as its [`StopAndGo`] says, within the hard tracking bound of
/// its window. Driving a step at `v_max` covers the window's sample spacing, `v_max dt`, so
/// the samples it drives past are those of the thesis' lattice (a stand lasts whole steps
/// rather than slots of `q / v_ref`).
#[derive(Debug, Clone)]
pub struct ChannelTriggered<S> {
    stop_and_go: StopAndGo<S>,
    started: bool,
}

impl<S: Strategy> ChannelTriggered<S> {
    /// The controller.
    pub fn new(stop_and_go: StopAndGo<S>) -> Self {
        ChannelTriggered {
            stop_and_go,
            started: false,
        }
    }
}

impl<S: Strategy> MotionController for ChannelTriggered<S> {
    fn speed(&mut self, s: &Sense) -> f64 {
        // A sample it has just driven to, or the first one.
        let arrived = s.speed != 0.0 || !self.started;
        self.started = true;
        match self.stop_and_go.decide(s.lead_m(), s.snr, arrived, &[]) {
            Decision::Stand => 0.0,
            Decision::Go => s.max_speed,
        }
    }
}

/// Where a time-triggered robot is in its cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Standing until then, s.
    Stand(f64),
    /// Driving until then, s.
    Drive(f64),
}

/// Time-triggered stopping (chapter 4): every cycle the robot measures the SNR where it
/// stands, stands `alpha tau_d` if it beats the threshold that the tracking loop biases, then
/// drives `tau_d` at `v_d`, feeding the channel estimator one sample per step.
#[derive(Debug, Clone)]
pub struct TimeTriggered {
    stopper: Stopper,
    phase: Option<Phase>,
    rng: ChaCha8Rng,
}

impl TimeTriggered {
    /// The controller; `seed` draws the replacements of lost packets, if packets are lost.
    pub fn new(stopper: Stopper, seed: u64) -> Self {
        TimeTriggered {
            stopper,
            phase: None,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }
}

/// Phases ending this close to a sample end there, s.
const AT_TIME_S: f64 = 1e-9;

impl MotionController for TimeTriggered {
    fn speed(&mut self, s: &Sense) -> f64 {
        let closed_loop = *self.stopper.closed_loop();
        let (drive_s, v_d) = (closed_loop.budget.drive_s, closed_loop.tracking.v_drive);
        loop {
            match self.phase {
                Some(Phase::Stand(until)) if s.time_s < until - AT_TIME_S => return 0.0,
                Some(Phase::Stand(_)) => self.phase = Some(Phase::Drive(s.time_s + drive_s)),
                Some(Phase::Drive(until)) if s.time_s < until - AT_TIME_S => {
                    self.stopper.observe(s.snr);
                    return v_d.min(s.max_speed);
                }
                Some(Phase::Drive(_)) | None => {
                    let seen = self.stopper.seen(s.snr, &mut self.rng);
                    let decision = self.stopper.decide(s.lead_m(), seen);
                    self.phase = Some(if decision.stand_s > 0.0 {
                        Phase::Stand(s.time_s + decision.stand_s)
                    } else {
                        Phase::Drive(s.time_s + drive_s)
                    });
                }
            }
        }
    }
}

/// State-triggered stopping (chapter 5): the hybrid controller of relaxed dynamic programming
/// on `(Delta, v, Delta_I, z)`. Its buffer `z` holds real data: it fills at `R_in` and drains
/// at the link's throughput where the robot is, both in units of the mean driving throughput
/// `U_bar = 1` of the model, which the robot estimates from its last `window` driving samples.
///
/// The model stands at a local maximum of the SNR (L1888). So when the controller asks to
/// stand, the robot drives on at its speed until the SNR where it is beats the estimated mean
/// SNR by `good_spot_db`, and stands there; once standing it stays until the controller drives
/// again. Speeds follow the model's dynamics (acceleration `u` driving, braking `k_v`
/// standing), each step at its mean speed so that positions at the samples are the model's.
#[derive(Debug, Clone)]
pub struct StateTriggered {
    controller: hybrid::Controller,
    utility: Throughput,
    good_spot: f64,
    window: usize,
    /// The last driving samples: SNR (linear) and throughput.
    driving: VecDeque<(f64, f64)>,
    v: f64,
    integral: f64,
    buffer: f64,
    standing: bool,
    asked: f64,
}

impl StateTriggered {
    /// The controller, at rest with an empty buffer.
    pub fn new(
        controller: hybrid::Controller,
        utility: Throughput,
        window: usize,
        good_spot_db: f64,
    ) -> Self {
        StateTriggered {
            controller,
            utility,
            good_spot: camp_radio::units::from_db(good_spot_db),
            window: window.max(1),
            driving: VecDeque::with_capacity(window.max(1) + 1),
            v: 0.0,
            integral: 0.0,
            buffer: 0.0,
            standing: false,
            asked: 0.0,
        }
    }
}

impl MotionController for StateTriggered {
    fn speed(&mut self, s: &Sense) -> f64 {
        let robot = *self.controller.problem().robot();
        // The guard may have moved the robot otherwise than asked: its speed is what it held.
        if (s.speed - self.asked).abs() > 1e-12 {
            self.v = s.speed;
            self.standing = s.speed == 0.0 && self.standing;
        }
        let here = self.utility.value(s.snr);
        let (mean_snr, mean_utility) = if self.driving.is_empty() {
            (s.snr, here)
        } else {
            let n = self.driving.len() as f64;
            let (g, u) = self
                .driving
                .iter()
                .fold((0.0, 0.0), |(g, u), (a, b)| (g + a, u + b));
            (g / n, u / n)
        };
        let delta = s.lead_m();
        let x = State::from([delta, self.v, self.integral, self.buffer, 1.0]);
        let decision = self.controller.decide(&x);
        let good = s.snr >= self.good_spot * mean_snr;
        let (mode, u) = match decision.mode {
            Mode::Stand if self.standing || good => (Mode::Stand, 0.0),
            // Looking for a good spot: drive on at the speed it has.
            Mode::Stand => (Mode::Drive, 0.0),
            Mode::Drive => (Mode::Drive, decision.u),
        };
        self.standing = mode == Mode::Stand;
        let dt = s.dt_s;
        let (mean_speed, v) = match mode {
            Mode::Drive => (self.v + 0.5 * u * dt, self.v + u * dt),
            Mode::Stand => {
                let decay = (-robot.braking * dt).exp();
                (
                    self.v * (1.0 - decay) / (robot.braking * dt),
                    self.v * decay,
                )
            }
        };
        let mean_speed = mean_speed.clamp(-s.max_speed, s.max_speed);
        if mode == Mode::Drive {
            if self.driving.len() == self.window {
                self.driving.pop_front();
            }
            self.driving.push_back((s.snr, here));
        }
        let outflow = if mean_utility > 0.0 {
            here / mean_utility * robot.drive_throughput
        } else {
            0.0
        };
        let next_delta = delta + (mean_speed - s.reference_speed) * dt;
        self.integral += 0.5 * (delta + next_delta) * dt;
        self.buffer = (self.buffer + (robot.inflow - outflow) * dt).max(0.0);
        self.v = v.clamp(-s.max_speed, s.max_speed);
        self.asked = mean_speed;
        mean_speed
    }
}
