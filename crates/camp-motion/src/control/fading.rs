//! The motion controllers that exploit multipath fading: those of chapters 3-5, each behind
//! [`MotionController`], so the layers above see no difference. All three measure the tracking
//! error as the lead on the reference, `Delta = position - reference` ([`Sense::lead_m`]), and
//! drive at their own speeds as in the thesis; the mission's guard overrules any step that
//! would break the group's connectivity or the tracking bound.

use std::collections::VecDeque;

use camp_radio::utility::{Throughput, Utility};

use super::{MotionController, Sense};
use crate::hybrid::{self, Mode, State};
use crate::stopping::{Decision, StopAndGo, Strategy};
use crate::timed::Stopper;

/// Channel-triggered stopping (chapter 3): the robot samples the SNR at every step, drives at
/// `v_max` or stands, and decides as its [`StopAndGo`] says. Driving a step at `v_max` covers
/// the window's sample spacing, `v_max dt`, so the samples it drives past are those of the
/// thesis' lattice; a stand lasts a whole step rather than a slot of `q / v_ref` (the same when
/// `v_max = 2 v_ref`).
///
/// The window keeps the hard tracking bound for a reference that moves forward at `v_ref`, as
/// the thesis' does. A coordinated reference also slows, waits and reverses; then the
/// mission's guard keeps the bound.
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
/// drives `tau_d` at `v_d`, feeding the channel estimator one sample per step. Until the
/// estimator has a sample, cycles only drive. Every packet is heard: the mission's SNR is the
/// link's.
#[derive(Debug, Clone)]
pub struct TimeTriggered {
    stopper: Stopper,
    phase: Option<Phase>,
}

impl TimeTriggered {
    /// The controller.
    pub fn new(stopper: Stopper) -> Self {
        TimeTriggered {
            stopper,
            phase: None,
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
                    return v_d;
                }
                Some(Phase::Drive(_)) | None if self.stopper.samples() == 0 => {
                    self.phase = Some(Phase::Drive(s.time_s + drive_s));
                }
                Some(Phase::Drive(_)) | None => {
                    let decision = self.stopper.decide(s.lead_m(), s.snr);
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
/// `U_bar = 1` of the model, which the robot estimates from the last `window` places it drove
/// to.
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
    /// The last samples of places driven to: SNR (linear) and throughput.
    samples: VecDeque<(f64, f64)>,
    v: f64,
    integral: f64,
    buffer: f64,
    standing: bool,
    last: Option<Step>,
}

/// What a state-triggered robot did over its last step.
#[derive(Debug, Clone, Copy)]
struct Step {
    /// Its tracking error at the start, m.
    delta: f64,
    /// How long, s.
    dt: f64,
    /// The speed it asked for, m/s.
    asked: f64,
    /// The buffer's outflow, in units of the mean driving throughput.
    outflow: f64,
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
            samples: VecDeque::with_capacity(window.max(1) + 1),
            v: 0.0,
            integral: 0.0,
            buffer: 0.0,
            standing: false,
            last: None,
        }
    }
}

impl MotionController for StateTriggered {
    fn speed(&mut self, s: &Sense) -> f64 {
        let robot = *self.controller.problem().robot();
        let delta = s.lead_m();
        // The last step as it happened: the guard may have moved the robot otherwise than
        // asked, and then its speed is what it held.
        if let Some(last) = self.last {
            self.integral += 0.5 * (last.delta + delta) * last.dt;
            self.buffer = (self.buffer + (robot.inflow - last.outflow) * last.dt).max(0.0);
            if (s.speed - last.asked).abs() > 1e-12 {
                self.v = s.speed;
                self.standing &= s.speed == 0.0;
            }
        }
        // Every place it drives to is a sample of the field; the places it stands at are not
        // sampled again.
        let here = self.utility.value(s.snr);
        if self.last.is_none() || s.speed != 0.0 {
            if self.samples.len() == self.window {
                self.samples.pop_front();
            }
            self.samples.push_back((s.snr, here));
        }
        let n = self.samples.len() as f64;
        let (mean_snr, mean_utility) = self
            .samples
            .iter()
            .fold((0.0, 0.0), |(g, u), (a, b)| (g + a / n, u + b / n));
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
        self.v = v.clamp(-s.max_speed, s.max_speed);
        self.last = Some(Step {
            delta,
            dt,
            asked: mean_speed,
            outflow: if mean_utility > 0.0 {
                here / mean_utility * robot.drive_throughput
            } else {
                0.0
            },
        });
        mean_speed
    }
}
