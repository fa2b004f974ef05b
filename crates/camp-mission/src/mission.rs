//! A whole mission: the office's routes through the three layers, then the team run once per
//! controller of the base-station robot, the same plan and radio map each time, so that the
//! throughputs compare like for like.

use std::sync::OnceLock;

use camp_coord::geometry::Point;
use camp_coord::movie::{Movie, Readout, Station};
use camp_coord::plan::TimedPlan;
use camp_motion::MotionError;
use camp_motion::hybrid::{self, BufferRobot, Problem, Pruning, Relaxation, RelaxedDp, Rule};
use camp_motion::stopping::{Online, StopAndGo, TrackingWindow};
use camp_motion::timed::{ClosedLoop, StopBudget, Stopper, TrackingLoop};
use camp_radio::field::Field;
use camp_radio::units;
use camp_radio::utility::Utility;

use camp_motion::control::fading::{ChannelTriggered, StateTriggered, TimeTriggered};
use camp_motion::control::{Follow, MotionController};

use crate::layers::{Coordinator, LayerError, MissionPlanner};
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
    #[error(
        "the {controller} controller cannot work with this mission's speed_m_per_s, \
         max_speed_m_per_s and tracking_bound_m: {source}"
    )]
    Controller {
        /// Which.
        controller: BaseController,
        /// Why.
        source: MotionError,
    },
    /// Relaxed dynamic programming gave no controller that settles into a stop-and-go cycle.
    #[error(
        "no iteration of relaxed dynamic programming gave a healthy state-triggered controller \
         for the base robot's speed_m_per_s"
    )]
    Unhealthy,
    /// The plan is too long to simulate.
    #[error(
        "the coordinated plan takes {duration_s:.0} s, more than {MAX_STEPS} steps of {dt_s} s: \
         raise the robots' speed_m_per_s"
    )]
    TooLong {
        /// How long the plan takes, s.
        duration_s: f64,
        /// The step, s.
        dt_s: f64,
    },
}

impl MissionRunError {
    /// Whether the coordinator ran out of budget: the mission may be fine, the search was not.
    pub fn gave_up(&self) -> bool {
        matches!(self, MissionRunError::Layer(LayerError::Unsolved { .. }))
    }

    /// Whether the mission file is at fault (and not a budget, or a bug caught by a check).
    pub fn is_bad_input(&self) -> bool {
        match self {
            MissionRunError::Layer(LayerError::Unsolved { .. }) => false,
            MissionRunError::Layer(LayerError::Planner(e)) => e.is_bad_input(),
            _ => true,
        }
    }
}

/// How finely moves are sampled to average the SNR over them: an eighth of the wavelength, m.
fn sample_spacing() -> f64 {
    camp_radio::units::default_wavelength() / 8.0
}

/// The most steps a mission's plan may take (each one kept as a frame).
pub const MAX_STEPS: usize = 1_000_000;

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

/// The fading controllers' settings. The defaults suit the office: the channel-triggered
/// robot samples the SNR every step it drives (`v_max dt` apart: 6 cm, 0.48 wavelengths, at
/// the office's 0.6 m/s and 0.1 s, nearly independent as case 1A assumes), short
/// time-triggered cycles (half a second of driving, stands of two), and chapter 5's model and
/// weights (L1483) at the robot's reference speed and the simulator's step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// Channel-triggered: the estimator's window, driving samples (L856-862).
    pub online_window: usize,
    /// Channel-triggered: the samples the estimator needs before it trusts itself (until
    /// then the robot is uninformed).
    pub online_trusted: usize,
    /// Channel-triggered: new samples between two refits of the thresholds.
    pub online_refit: usize,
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
            online_window: 100,
            online_trusted: 20,
            online_refit: 10,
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
    pub reference: TimedPlan,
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
        let stepping = Stepping::default();
        if reference.duration() / stepping.dt_s > MAX_STEPS as f64 {
            return Err(MissionRunError::TooLong {
                duration_s: reference.duration(),
                dt_s: stepping.dt_s,
            });
        }
        Ok(Mission {
            office,
            reference,
            map,
            stepping,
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
                let online = Online::new(
                    utility,
                    window.spacing(),
                    window.n_max(),
                    tuning.online_window,
                    tuning.online_trusted,
                    tuning.online_refit,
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
                Box::new(TimeTriggered::new(Stopper::new(closed_loop).map_err(fail)?))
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

    /// Chapter 5's controller for a robot at `v_ref`: the table relaxed DP ships
    /// ([`RelaxedDp::ship`]) with the thesis' model and weights (L1483), sampled at the
    /// simulator's step.
    fn state_triggered(&self, v_ref: f64) -> Result<hybrid::Controller, MissionRunError> {
        let fail = |source| MissionRunError::Controller {
            controller: BaseController::State,
            source,
        };
        let robot = BufferRobot::thesis(v_ref).map_err(fail)?;
        let relaxation = Relaxation::symmetric(2.0).map_err(fail)?;
        let problem = Problem::new(
            robot,
            self.stepping.dt_s,
            Problem::THESIS_Q,
            Problem::THESIS_R,
            Problem::THESIS_ETA,
        )
        .map_err(fail)?;
        let dp = RelaxedDp::new(problem, relaxation, Pruning::default()).map_err(fail)?;
        let (tables, _) = dp.tables(self.tuning.iterations, |_, _| {});
        let shipped = dp.ship(Rule::Lookahead, &tables).map_err(fail)?;
        shipped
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
        let throughput = self.base_average(&run, |p| utility.value(self.map.snr(p)));
        Ok(Outcome {
            controller: kind,
            run,
            throughput,
        })
    }

    /// What a viewer animates of `outcome`: the team at every step, every line of sight
    /// tracked exactly between steps, the base station, and the base robot's SNR and
    /// throughput.
    pub fn movie(&self, outcome: &Outcome) -> Movie {
        let (office, frames) = (&self.office, &outcome.run.frames);
        let world = self.reference.world();
        let times = frames.iter().map(|f| f.time_s).collect();
        let positions = frames
            .iter()
            .map(|f| world.positions(&f.positions_m))
            .collect();
        let subtitle = format!(
            "robot {} talks to the base station at ({}, {}) and runs the {} controller; \
             {:.1} packets/s",
            office.base_robot,
            office.base_station[0],
            office.base_station[1],
            outcome.controller,
            outcome.throughput
        );
        let title = format!("{}: {}", office.name, outcome.controller);
        let mut movie = Movie::of(world, title, subtitle, (times, positions), None);
        movie.station = Some(Station {
            at: office.base_station,
            robot: office.base_robot,
        });
        let utility = office.throughput();
        movie.readouts = vec![
            Readout {
                label: "SNR".into(),
                unit: "dB".into(),
                values: frames.iter().map(|f| units::to_db(f.snr)).collect(),
            },
            Readout {
                label: "throughput".into(),
                unit: "packets/s".into(),
                values: frames.iter().map(|f| utility.value(f.snr)).collect(),
            },
        ];
        movie
    }

    /// `value` (of a point of the plane) at the base robot averaged over the run's time,
    /// moves sampled every eighth of a wavelength ([`Run::time_average`]).
    pub fn base_average(&self, run: &Run, value: impl Fn(Point) -> f64) -> f64 {
        let path = &self.reference.world().paths()[self.office.base_robot];
        run.time_average(
            self.office.base_robot,
            |s| value(path.at(s)),
            sample_spacing(),
        )
    }

    /// `value` at the base robot over each step of the run, as [`Mission::base_average`]
    /// takes it.
    pub fn base_step_means(&self, run: &Run, value: impl Fn(Point) -> f64) -> Vec<f64> {
        let path = &self.reference.world().paths()[self.office.base_robot];
        run.step_means(
            self.office.base_robot,
            |s| value(path.at(s)),
            sample_spacing(),
        )
    }

    /// The throughput the same motion gets on `draws` (at least 1) maps with the fading drawn
    /// afresh (the same path loss and shadowing), averaged: what a controller earns from where
    /// and when it stood rather than from the fading it saw, packets/s.
    pub fn refaded_throughput(&self, run: &Run, draws: u64) -> Result<f64, MissionRunError> {
        let utility = self.office.throughput();
        let draws = draws.max(1);
        let mut total = 0.0;
        for k in 0..draws {
            let map = self.office.refaded_map(k)?;
            total += self.base_average(run, |p| utility.value(map.snr(p)));
        }
        Ok(total / draws as f64)
    }

    /// The mean SNR of the base link along the base robot's path, dB: where on the thesis'
    /// curves the mission sits.
    pub fn mean_snr_db(&self) -> f64 {
        let path = &self.reference.world().paths()[self.office.base_robot];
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
