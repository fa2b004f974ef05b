use std::collections::VecDeque;

use camp_radio::Nakagami;
use camp_radio::field::{Field, IidField};
use camp_radio::units;
use camp_radio::utility::Utility;
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::{StopBudget, TrackingLoop};
use crate::MotionError;

/// The most field samples one run may take (its cycles times the samples of each drive): a
/// few seconds of work, where Table 4.1's 5 km runs take 80 000.
pub const MAX_RUN_SAMPLES: f64 = 5e6;

/// The farthest a run may start from its reference, m: positions stay resolved to far below a
/// millimetre.
pub const MAX_START_M: f64 = 1e7;

/// The largest estimator window `M_E`: each decision averages the whole window (the thesis
/// uses 100).
pub const MAX_ESTIMATOR_WINDOW: usize = 10_000;

/// The whole controller of Fig 4.1 over a static SNR field: the threshold stop-length policy,
/// the channel estimator (4.9) and the PI tracking loop, cycle by cycle (L937-963).
///
/// Each cycle the robot measures the SNR where it stands, stands `alpha tau_d` if it beats
/// `gamma_th = 10^(u/10) Omega_hat ln alpha`, then drives `tau_d` at `v_d`, taking estimator
/// samples every `estimator_spacing` (only while driving, so good stops do not bias them).
/// Packets below the detection threshold are lost: the estimator skips them (and is biased up,
/// as in the experiments), and the stop decision replaces them by `gamma_det / 10^(mu/10)`,
/// `mu` exponential with mean 5 dB (L1244-1250), so the loop keeps working near the limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ClosedLoop {
    /// The drive time and stop-length variance.
    pub budget: StopBudget,
    /// The tracking loop (its `alpha` must be `sigma^2 / tau_d^2 + 1`).
    pub tracking: TrackingLoop,
    /// The estimator's window `M_E`, samples.
    pub estimator_window: usize,
    /// The distance between estimator samples, m (half a wavelength in the thesis).
    pub estimator_spacing: f64,
    /// The receiver's detection threshold (linear SNR), if packets can be lost.
    pub detection_snr: Option<f64>,
    /// The controller's initial offset `u[0]`, dB.
    pub initial_offset_db: f64,
}

/// One cycle of a closed-loop run (for traces like Figs 4.11, 4.13).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cycle {
    /// Time of the stop decision, s.
    pub time_s: f64,
    /// Tracking error `Delta[k]`, m.
    pub delta_m: f64,
    /// The controller's offset `u[k]`, dB.
    pub offset_db: f64,
    /// The SNR the decision used (a replacement if the packet was lost), dB.
    pub snr_db: f64,
    /// The threshold `gamma_th`, dB.
    pub threshold_db: f64,
    /// How long the robot stood, s.
    pub stand_s: f64,
}

/// What a closed-loop run gives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopRun {
    /// The time-averaged utility (4.1).
    pub average_utility: f64,
    /// The utility of driving the same path at constant speed, sampled as the estimator does.
    pub driving_utility: f64,
    /// `sqrt(mean Delta[k]^2)` over the cycles, m.
    pub rms_position_error_m: f64,
    /// The number of cycles.
    pub cycles: usize,
    /// Every cycle, if asked for.
    pub trace: Vec<Cycle>,
}

/// What a [`ClosedLoop`] needs beside its stop budget and pole (the thesis' Table 4.1 uses
/// `v_ref = 0.1`, `v_d = 0.2` m/s, `M_E = 100` samples half a wavelength apart).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopSettings {
    /// The reference speed, m/s.
    pub v_ref: f64,
    /// The driving speed `v_d`, m/s.
    pub v_drive: f64,
    /// The estimator's window `M_E`, samples.
    pub estimator_window: usize,
    /// The distance between estimator samples, m.
    pub estimator_spacing: f64,
    /// The receiver's detection threshold (linear SNR), if packets can be lost.
    pub detection_snr: Option<f64>,
    /// The controller's initial offset `u[0]`, dB.
    pub initial_offset_db: f64,
}

impl ClosedLoop {
    /// The loop of the threshold policy of `budget` with closed-loop pole `pole`: its tracking
    /// loop's `alpha` is the policy's `sigma^2 / tau_d^2 + 1`. Checked.
    pub fn new(
        budget: StopBudget,
        pole: f64,
        settings: &LoopSettings,
    ) -> Result<Self, MotionError> {
        let (tau_d, sigma2) = (budget.drive_s, budget.variance_s2);
        let closed = ClosedLoop {
            budget,
            tracking: TrackingLoop::new(
                tau_d,
                settings.v_ref,
                settings.v_drive,
                sigma2 / (tau_d * tau_d) + 1.0,
                pole,
            )?,
            estimator_window: settings.estimator_window,
            estimator_spacing: settings.estimator_spacing,
            detection_snr: settings.detection_snr,
            initial_offset_db: settings.initial_offset_db,
        };
        closed.validate()?;
        Ok(closed)
    }

    /// Checks the parameters' consistency.
    pub fn validate(&self) -> Result<(), MotionError> {
        let alpha = self.budget.variance_s2 / (self.budget.drive_s * self.budget.drive_s) + 1.0;
        MotionError::check(
            (self.tracking.alpha - alpha).abs() <= 1e-12 * alpha
                && self.tracking.drive_s == self.budget.drive_s,
            "alpha",
            self.tracking.alpha,
            format!("the threshold policy's sigma^2 / tau_d^2 + 1 = {alpha}, with the same tau_d"),
        )?;
        MotionError::check(
            (1..=MAX_ESTIMATOR_WINDOW).contains(&self.estimator_window),
            "M_E",
            self.estimator_window as f64,
            format!("1 to {MAX_ESTIMATOR_WINDOW} samples"),
        )?;
        MotionError::check(
            self.estimator_spacing > 0.0 && self.estimator_spacing.is_finite(),
            "estimator_spacing",
            self.estimator_spacing,
            "a finite spacing > 0 m",
        )
    }

    /// Checks that a run of `distance_m` from `start_delta_m` ends, resolves its steps and
    /// takes at most [`MAX_RUN_SAMPLES`] field samples.
    fn check_run(&self, distance_m: f64, start_delta_m: f64) -> Result<(), MotionError> {
        MotionError::check(
            start_delta_m.abs() <= MAX_START_M,
            "start",
            start_delta_m,
            format!("a finite start within {MAX_START_M:e} m of the reference"),
        )?;
        // Steps below 1e-9 of the positions would vanish in their rounding.
        let scale = 1.0 + start_delta_m.abs() + distance_m.abs();
        MotionError::check(
            distance_m.is_finite() && distance_m >= 1e-9 * scale,
            "distance",
            distance_m,
            format!("a finite distance of at least {:e} m", 1e-9 * scale),
        )?;
        let step = self.drive_m();
        MotionError::check(
            step >= 1e-9 * scale,
            "v_d",
            self.tracking.v_drive,
            format!(
                "a speed at which a drive of tau_d = {} s covers at least {:e} m",
                self.budget.drive_s,
                1e-9 * scale
            ),
        )?;
        let cycles = (distance_m / step).ceil();
        MotionError::check(
            self.samples(distance_m) <= MAX_RUN_SAMPLES,
            "distance",
            distance_m,
            format!(
                "a run of at most {MAX_RUN_SAMPLES:e} field samples, but distance / (v_d tau_d) = \
                 {cycles:e} cycles of v_d tau_d / estimator_spacing = {:e} samples make {:e}",
                self.samples_per_drive(),
                self.samples(distance_m)
            ),
        )
    }

    /// How far a drive of `tau_d` at `v_d` goes, m.
    fn drive_m(&self) -> f64 {
        self.tracking.v_drive * self.budget.drive_s
    }

    /// The estimator samples each drive takes (at least 1).
    fn samples_per_drive(&self) -> f64 {
        (self.drive_m() / self.estimator_spacing).round().max(1.0)
    }

    /// The field samples a run of `distance_m` takes: its cycles times the samples per drive.
    pub fn samples(&self, distance_m: f64) -> f64 {
        (distance_m / self.drive_m()).ceil() * self.samples_per_drive()
    }

    /// A run of `distance_m` from `start_delta_m` over independent fading `fading`, one
    /// sample per estimator spacing, drawn with ChaCha8 seeded with `seed` (the field first,
    /// then the run's packet losses): what every row of Table 4.1 and `camp timed step` run.
    pub fn run_seeded(
        &self,
        fading: Nakagami,
        utility: &impl Utility,
        distance_m: f64,
        start_delta_m: f64,
        record: bool,
        seed: u64,
    ) -> Result<LoopRun, MotionError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let field = IidField::draw(fading, self.estimator_spacing, &mut rng)?;
        self.run(&field, utility, distance_m, start_delta_m, record, &mut rng)
    }

    /// Runs the robot over `field` for `distance_m` of path, starting `start_delta_m` from its
    /// reference (negative: behind).
    pub fn run<R: Rng + ?Sized>(
        &self,
        field: &impl Field<f64>,
        utility: &impl Utility,
        distance_m: f64,
        start_delta_m: f64,
        record: bool,
        rng: &mut R,
    ) -> Result<LoopRun, MotionError> {
        let mut stopper = Stopper::new(*self)?;
        self.check_run(distance_m, start_delta_m)?;
        let (tau, v_d, v_ref) = (
            self.budget.drive_s,
            self.tracking.v_drive,
            self.tracking.v_ref,
        );
        // The estimator starts full, from the stretch the robot drove before the run, in the
        // order it drove it: the oldest sample leaves the window first.
        for i in (1..=self.estimator_window).rev() {
            stopper.observe(field.snr(start_delta_m - i as f64 * self.estimator_spacing));
        }
        let (mut x, mut t) = (start_delta_m, 0.0);
        let (mut utility_time, mut squares, mut cycles) = (0.0, 0.0, 0usize);
        let (mut driving_sum, mut driving_count) = (0.0, 0usize);
        let mut trace = Vec::new();
        while x < start_delta_m + distance_m {
            let delta = x - v_ref * t;
            squares += delta * delta;
            cycles += 1;
            let truth = field.snr(x);
            let seen = stopper.seen(truth, rng);
            let decision = stopper.decide(delta, seen);
            if record {
                trace.push(Cycle {
                    time_s: t,
                    delta_m: delta,
                    offset_db: decision.offset_db,
                    snr_db: units::to_db(seen),
                    threshold_db: units::to_db(decision.threshold),
                    stand_s: decision.stand_s,
                });
            }
            utility_time += utility.value(truth) * decision.stand_s;
            t += decision.stand_s;
            // Drive tau_d at v_d, sampling every estimator_spacing.
            let samples = self.samples_per_drive() as usize;
            let mut drive_sum = 0.0;
            for i in 0..samples {
                let g = field.snr(x + (i as f64 + 0.5) * v_d * tau / samples as f64);
                drive_sum += utility.value(g);
                stopper.observe(g);
            }
            driving_sum += drive_sum;
            driving_count += samples;
            utility_time += drive_sum / samples as f64 * tau;
            t += tau;
            x += v_d * tau;
        }
        Ok(LoopRun {
            average_utility: utility_time / t,
            driving_utility: driving_sum / driving_count as f64,
            rms_position_error_m: (squares / cycles as f64).sqrt(),
            cycles,
            trace,
        })
    }
}

/// The controller of Fig 4.1 between its cycles, for a robot that someone else moves (the
/// mission simulator; [`ClosedLoop::run`] is one such mover): the estimator's window and the PI
/// loop's integral.
#[derive(Debug, Clone, PartialEq)]
pub struct Stopper {
    closed_loop: ClosedLoop,
    window: VecDeque<f64>,
    integral: f64,
}

/// What the controller decides at the start of a cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopDecision {
    /// The loop's offset `u[k]`, dB.
    pub offset_db: f64,
    /// The threshold `gamma_th` (linear SNR).
    pub threshold: f64,
    /// How long to stand before driving `tau_d`, s: `alpha tau_d` or 0.
    pub stand_s: f64,
}

impl Stopper {
    /// A controller with an empty estimator window and no integral yet.
    pub fn new(closed_loop: ClosedLoop) -> Result<Self, MotionError> {
        closed_loop.validate()?;
        Ok(Stopper {
            closed_loop,
            window: VecDeque::with_capacity(closed_loop.estimator_window + 1),
            integral: 0.0,
        })
    }

    /// The parameters.
    pub fn closed_loop(&self) -> &ClosedLoop {
        &self.closed_loop
    }

    /// Whether a packet at `snr` is received.
    fn heard(&self, snr: f64) -> bool {
        self.closed_loop.detection_snr.is_none_or(|d| snr >= d)
    }

    /// A sample taken while driving: into the estimator's window, unless its packet was lost.
    pub fn observe(&mut self, snr: f64) {
        if self.heard(snr) {
            self.window.push_back(snr);
            if self.window.len() > self.closed_loop.estimator_window {
                self.window.pop_front();
            }
        }
    }

    /// What the stop decision sees of a true `snr`: itself, or for a lost packet the
    /// replacement `gamma_det / 10^(mu/10)` with `mu` exponential of mean 5 dB (L1244-1250).
    pub fn seen<R: Rng + ?Sized>(&self, snr: f64, rng: &mut R) -> f64 {
        match self.closed_loop.detection_snr {
            Some(d) if snr < d => d / units::from_db(5.0 * -(1.0 - rng.random::<f64>()).ln()),
            _ => snr,
        }
    }

    /// How many samples the estimator holds.
    pub fn samples(&self) -> usize {
        self.window.len()
    }

    /// The estimate `Omega_hat`: the mean of the window (tiny while it is empty).
    pub fn estimate(&self) -> f64 {
        if self.window.is_empty() {
            f64::MIN_POSITIVE
        } else {
            self.window.iter().sum::<f64>() / self.window.len() as f64
        }
    }

    /// The decision at the start of a cycle, at tracking error `delta` (m, negative: behind)
    /// with the SNR `seen` where the robot stands: the PI offset, the threshold, the stand.
    pub fn decide(&mut self, delta: f64, seen: f64) -> StopDecision {
        let (kp, ki) = self.closed_loop.tracking.gains();
        let offset_db = self.closed_loop.initial_offset_db - (kp * delta + ki * self.integral);
        self.integral += delta;
        let alpha = self.closed_loop.tracking.alpha;
        let threshold = units::from_db(offset_db) * self.estimate() * alpha.ln();
        let stand_s = if seen > threshold {
            alpha * self.closed_loop.budget.drive_s
        } else {
            0.0
        };
        StopDecision {
            offset_db,
            threshold,
            stand_s,
        }
    }
}
