//! A whole mission: the office's routes through the three layers, then the team run once per
//! controller of the base-station robot, the same plan and radio map each time, so that the
//! throughputs compare like for like.

use std::sync::OnceLock;

use camp_motion::MotionError;
use camp_motion::hybrid::{
    self, BufferRobot, Health, Problem, Pruning, Relaxation, RelaxedDp, Rule,
};
use camp_motion::stopping::{Online, StopAndGo, TrackingWindow};
use camp_motion::timed::{ClosedLoop, StopBudget, Stopper, TrackingLoop};
use camp_radio::field::Field;
use camp_radio::utility::Utility;

use crate::fading::{ChannelTriggered, StateTriggered, TimeTriggered};
use crate::layers::{Coordinator, Follow, LayerError, MissionPlanner, MotionController, Reference};
use crate::office::{MissionError, Office, RadioMap};
use crate::sim::{self, Run, Stepping};

/// Why a mission cannot run.
#[derive(Debug, thiserror::Error)]
pub enum MissionRunError {
    /// The mission file.
    #[error(transparent)]
    Mission(#[from] MissionError),
    /// A layer could not do its part.
    #[error(transparent)]
    Layer(#[from] LayerError),
    /// The base robot's controller cannot be built with the mission's speeds and bound.
    #[error("the {controller} controller: {source}")]
    Controller {
        /// Which.
        controller: BaseController,
        /// Why.
        source: MotionError,
    },
    /// Relaxed dynamic programming gave no controller that settles into a stop-and-go cycle.
    #[error(
        "no iteration of relaxed dynamic programming gave a healthy state-triggered controller"
    )]
    Unhealthy,
}

/// How the base-station robot moves along its reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BaseController {
    /// It follows its reference exactly: the nominal the others are compared with.
    Constant,
    /// Channel-triggered stopping under the hard bound (chapter 3).
    Channel,
    /// Time-triggered stopping with the tracking loop (chapter 4).
    Time,
    /// State-triggered stopping by relaxed dynamic programming (chapter 5).
    State,
}

impl BaseController {
    /// All of them, the nominal first.
    pub const ALL: [BaseController; 4] = [
        BaseController::Constant,
        BaseController::Channel,
        BaseController::Time,
        BaseController::State,
    ];

    /// Its name in tables and files.
    pub fn name(self) -> &'static str {
        match self {
            BaseController::Constant => "constant",
            BaseController::Channel => "channel-triggered",
            BaseController::Time => "time-triggered",
            BaseController::State => "state-triggered",
        }
    }
}

impl std::fmt::Display for BaseController {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The fading controllers' settings. The defaults suit the office: SNR samples one step
/// apart (at `v_max` and 0.1 s, 6 cm, about half a wavelength: nearly independent), short
/// time-triggered cycles (half a second of driving, stands of two), and chapter 5's model and
/// weights (L1483) at the robot's reference speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// Channel-triggered: the estimator's window and the samples it needs before it trusts
    /// itself (L856-862).
    pub estimator_samples: (usize, usize),
    /// Time-triggered: the drive time per cycle `tau_d`, s.
    pub drive_s: f64,
    /// Time-triggered: the stop length's variance over `tau_d^2`, `alpha - 1`.
    pub stop_variance_ratio: f64,
    /// Time-triggered: the tracking loop's pole `a`.
    pub pole: f64,
    /// Time-triggered and state-triggered: the channel estimator's window, driving samples.
    pub estimator_window: usize,
    /// State-triggered: relaxed DP's iterations.
    pub iterations: usize,
    /// State-triggered: how far above the estimated mean SNR a good spot to stand is, dB
    /// (3 dB: 13.5 % of the places under Rayleigh fading).
    pub good_spot_db: f64,
}

impl Default for Tuning {
    fn default() -> Self {
        Tuning {
            estimator_samples: (100, 20),
            drive_s: 0.5,
            stop_variance_ratio: 3.0,
            pole: 0.9,
            estimator_window: 50,
            iterations: 100,
            good_spot_db: 3.0,
        }
    }
}

/// A mission ready to run: the office, its coordinated reference and its radio map.
#[derive(Debug, Clone)]
pub struct Mission {
    /// The office.
    pub office: Office,
    /// The coordination layer's plan.
    pub reference: Reference,
    /// The radio map of the base-station link.
    pub map: RadioMap,
    /// How runs are stepped.
    pub stepping: Stepping,
    /// How the fading controllers are set.
    pub tuning: Tuning,
    /// Chapter 5's controller, solved at the first state-triggered run (about a second).
    state_triggered: OnceLock<hybrid::Controller>,
}

/// One run of the mission.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The base robot's controller.
    pub controller: BaseController,
    /// What happened.
    pub run: Run,
    /// The throughput at the base station averaged over the run, packets/s.
    pub throughput: f64,
}

impl Mission {
    /// Plans `office`: the mission layer's waypoints, the coordinator's reference.
    pub fn plan(
        office: Office,
        planner: &impl MissionPlanner,
        coordinator: &impl Coordinator,
    ) -> Result<Mission, MissionRunError> {
        let reference = coordinator.coordinate(&office, &planner.waypoints(&office))?;
        let map = office.radio_map()?;
        Ok(Mission {
            office,
            reference,
            map,
            stepping: Stepping::default(),
            tuning: Tuning::default(),
            state_triggered: OnceLock::new(),
        })
    }

    /// The base robot's controller of kind `kind`.
    pub fn controller(
        &self,
        kind: BaseController,
    ) -> Result<Box<dyn MotionController>, MissionRunError> {
        let base = self.office.base_robot;
        let (v_ref, v_max) = (self.office.speeds[base], self.office.top_speeds[base]);
        // A step at the top speed: the distance between the samples of a driving robot.
        let spacing = v_max * self.stepping.dt_s;
        let tuning = &self.tuning;
        let utility = self.office.throughput();
        let fail = |source| MissionRunError::Controller {
            controller: kind,
            source,
        };
        Ok(match kind {
            BaseController::Constant => Box::new(Follow),
            BaseController::Channel => {
                let window =
                    TrackingWindow::new(spacing, self.office.tracking_bound_m, v_ref, v_max)
                        .map_err(fail)?;
                let (samples, trusted) = tuning.estimator_samples;
                let online = Online::new(
                    utility,
                    window.spacing(),
                    window.n_max(),
                    samples,
                    trusted,
                    10,
                );
                Box::new(ChannelTriggered::new(StopAndGo::new(window, online)))
            }
            BaseController::Time => {
                let tau = tuning.drive_s;
                let alpha = tuning.stop_variance_ratio + 1.0;
                let closed_loop = ClosedLoop {
                    budget: StopBudget::new(tau, tuning.stop_variance_ratio * tau * tau)
                        .map_err(fail)?,
                    tracking: TrackingLoop::new(tau, v_ref, v_max, alpha, tuning.pole)
                        .map_err(fail)?,
                    estimator_window: tuning.estimator_window,
                    estimator_spacing: spacing,
                    detection_snr: None,
                    initial_offset_db: 0.0,
                };
                Box::new(TimeTriggered::new(
                    Stopper::new(closed_loop).map_err(fail)?,
                    self.office.radio.seed,
                ))
            }
            BaseController::State => Box::new(StateTriggered::new(
                match self.state_triggered.get() {
                    Some(solved) => solved.clone(),
                    None => {
                        let solved = self.state_triggered(v_ref)?;
                        self.state_triggered.get_or_init(|| solved).clone()
                    }
                },
                utility,
                tuning.estimator_window,
                tuning.good_spot_db,
            )),
        })
    }

    /// Chapter 5's controller for a robot at `v_ref`: the latest healthy iteration of relaxed
    /// DP with the thesis' model and weights (`k_v = 100`, `R_in = 2`, `U_hat = 3`,
    /// `U_bar = 1`, L1483).
    fn state_triggered(&self, v_ref: f64) -> Result<hybrid::Controller, MissionRunError> {
        let fail = |source| MissionRunError::Controller {
            controller: BaseController::State,
            source,
        };
        let robot = BufferRobot::new(100.0, v_ref, 2.0, 3.0, 1.0).map_err(fail)?;
        let relaxation = Relaxation::symmetric(2.0).map_err(fail)?;
        let dp =
            RelaxedDp::new(Problem::thesis(robot), relaxation, Pruning::default()).map_err(fail)?;
        let mut tables = Vec::with_capacity(self.tuning.iterations);
        dp.solve(self.tuning.iterations, |_, kept| tables.push(kept.to_vec()));
        let healthy = Health::latest_healthy(
            dp.problem(),
            dp.relaxation(),
            Rule::Lookahead,
            &tables,
            120.0,
        )
        .map_err(fail)?;
        healthy
            .map(|(controller, _)| controller)
            .ok_or(MissionRunError::Unhealthy)
    }

    /// Runs the team with the base robot under `kind` and the others following their
    /// references.
    pub fn run(&self, kind: BaseController) -> Result<Outcome, MissionRunError> {
        let mut controllers: Vec<Box<dyn MotionController>> = (0..self.office.speeds.len())
            .map(|_| Box::new(Follow) as Box<dyn MotionController>)
            .collect();
        controllers[self.office.base_robot] = self.controller(kind)?;
        let run = sim::run(
            &self.office,
            &self.reference,
            &mut controllers,
            &self.map,
            &self.stepping,
        );
        let utility = self.office.throughput();
        let throughput = run.time_average(|f| utility.value(f.snr));
        Ok(Outcome {
            controller: kind,
            run,
            throughput,
        })
    }

    /// The throughput the same motion gets on `draws` maps with the fading drawn afresh (the
    /// same path loss and shadowing), averaged: what a controller earns from where and when it
    /// stood rather than from the fading it saw, packets/s.
    pub fn refaded_throughput(&self, run: &Run, draws: u64) -> Result<f64, MissionRunError> {
        let path = &self.reference.world.paths()[self.office.base_robot];
        let utility = self.office.throughput();
        let base = self.office.base_robot;
        let mut total = 0.0;
        for k in 0..draws {
            let map = self.office.refaded_map(k)?;
            total += run.time_average(|f| utility.value(map.snr(path.at(f.positions_m[base]))));
        }
        Ok(total / draws as f64)
    }

    /// The mean SNR of the base link along the base robot's path, dB: where on the thesis'
    /// curves the mission sits.
    pub fn mean_snr_db(&self) -> f64 {
        let path = &self.reference.world.paths()[self.office.base_robot];
        let n = 1000;
        (0..=n)
            .map(|k| {
                self.map
                    .mean_snr_db(path.at(path.length() * k as f64 / n as f64))
            })
            .sum::<f64>()
            / (n + 1) as f64
    }
}
