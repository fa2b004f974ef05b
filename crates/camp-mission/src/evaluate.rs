//! The office patrol measured: each base-robot controller run on the mission, beside two
//! counterfactuals that say where its gain comes from. Replayed on maps with the fading drawn
//! afresh, the same motion shows what it earns from where and when it stood rather than from
//! the fading it saw; run with the guard keeping the tracking bound only, the same controller
//! shows what the connectivity half of the guard prevents.

use std::time::Instant;

use serde::Serialize;

use crate::layers::{FileRoutes, RrtCoordinator};
use crate::mission::{BaseController, Mission, MissionRunError, Outcome};
use crate::office::Office;
use crate::sim::{Guarding, Veto};

/// Fading draws the motion of each run is replayed on.
pub const REFADED_DRAWS: u64 = 16;

/// A run with what is measured beside it.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The run.
    pub outcome: Outcome,
    /// Its wall time, s.
    pub run_s: f64,
    /// The same controller with the guard keeping the tracking bound only: its connected
    /// fraction (none for the constant-speed nominal, which never strays).
    pub bound_only_connected: Option<f64>,
    /// The same motion on [`REFADED_DRAWS`] other fading draws, packets/s.
    pub refaded: f64,
}

/// One run, summarized.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// The base robot's controller.
    pub controller: String,
    /// At the base station, averaged over the run.
    pub throughput_packets_per_s: f64,
    /// Over the constant-speed nominal, % (none if the nominal delivers nothing).
    pub throughput_gain_percent: Option<f64>,
    /// The same motion on maps with the fading drawn afresh (same path loss and shadowing),
    /// averaged over draws: what it earns from where and when it stood, not from fading.
    pub refaded_throughput_packets_per_s: f64,
    /// The time-average of the local mean SNR (path loss and shadowing) at the base robot:
    /// how much of a gain is where the robot was rather than fading, dB.
    pub local_mean_snr_db: f64,
    /// The fraction of steps connected.
    pub connected_fraction: f64,
    /// The same controller with the guard keeping the tracking bound only: what the
    /// connectivity half of the guard prevents (none for the nominal, which never strays).
    pub bound_only_connected_fraction: Option<f64>,
    /// Each robot's largest distance from its reference, m.
    pub max_tracking_error_m: Vec<f64>,
    /// Each robot's largest distance of its differential-drive body from its path point, m.
    pub max_body_error_m: Vec<f64>,
    /// The fraction of the time the base robot stood (moved less than a micrometre).
    pub stand_fraction: f64,
    /// Steps the guard refused because they would break the tracking bound.
    pub vetoes_bound: usize,
    /// Steps the guard refused because they, or the escape after them, would disconnect.
    pub vetoes_connectivity: usize,
    /// Steps simulated.
    pub steps: usize,
    /// The run's duration, s.
    pub duration_s: f64,
    /// Its wall time, s.
    pub run_s: f64,
}

/// The runs summarized, and the worst of them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// The smallest fraction of steps connected over all runs.
    pub connected_fraction: f64,
    /// The smallest gain of a fading controller over the constant-speed nominal, % (each
    /// run's own is in `runs`).
    pub throughput_gain_percent: Option<f64>,
    /// The largest tracking error of any robot in any run, m.
    pub max_tracking_error_m: f64,
    /// The largest distance of a differential-drive body from its path point, m.
    pub max_body_error_m: f64,
    /// Each run.
    pub runs: Vec<RunSummary>,
}

impl Mission {
    /// Runs the constant-speed nominal and each of `kinds` as the base robot's controller,
    /// with the counterfactuals beside each; `observe` hears of every run as it ends (the
    /// controller, and whether it was the bound-only counterfactual). Every controller is
    /// built first, so that one that does not suit the mission is refused before any run.
    pub fn evaluate(
        &self,
        kinds: &[BaseController],
        mut observe: impl FnMut(BaseController, bool),
    ) -> Result<Vec<Measured>, MissionRunError> {
        let mut kinds = [&[BaseController::Constant], kinds].concat();
        kinds.sort();
        kinds.dedup();
        for &kind in &kinds {
            self.controller(kind)?;
        }
        let mut measured = Vec::with_capacity(kinds.len());
        for &kind in &kinds {
            let started = Instant::now();
            let outcome = self.run(kind)?;
            let run_s = started.elapsed().as_secs_f64();
            observe(kind, false);
            let bound_only_connected = if kind == BaseController::Constant {
                None
            } else {
                // Cloned after the run, so that the clone has chapter 5's controller solved.
                let mut bound_only = self.clone();
                bound_only.stepping.guard = Guarding::Bound;
                let connected = bound_only.run(kind)?.run.connected_fraction();
                observe(kind, true);
                Some(connected)
            };
            measured.push(Measured {
                refaded: self.refaded_throughput(&outcome.run, REFADED_DRAWS)?,
                outcome,
                run_s,
                bound_only_connected,
            });
        }
        Ok(measured)
    }

    /// The summary of `measured` (the nominal first, as [`Mission::evaluate`] returns them).
    pub fn summarize(&self, measured: &[Measured]) -> Evaluation {
        let base = self.office.base_robot;
        let nominal = measured[0].outcome.throughput;
        let gain = |throughput: f64| (nominal > 0.0).then(|| 100.0 * (throughput / nominal - 1.0));
        let runs: Vec<RunSummary> = measured
            .iter()
            .map(|m| {
                let o = &m.outcome;
                let frames = &o.run.frames;
                let standing: f64 = frames
                    .windows(2)
                    .filter(|w| (w[0].positions_m[base] - w[1].positions_m[base]).abs() < 1e-6)
                    .fold(0.0, |sum, w| sum + w[1].time_s - w[0].time_s);
                RunSummary {
                    controller: o.controller.name().into(),
                    throughput_packets_per_s: o.throughput,
                    throughput_gain_percent: gain(o.throughput),
                    refaded_throughput_packets_per_s: m.refaded,
                    local_mean_snr_db: self.base_average(&o.run, |p| self.map.mean_snr_db(p)),
                    connected_fraction: o.run.connected_fraction(),
                    bound_only_connected_fraction: m.bound_only_connected,
                    max_tracking_error_m: o.run.max_tracking_error_m.clone(),
                    max_body_error_m: o.run.max_body_error_m.clone(),
                    stand_fraction: standing / o.run.duration_s(),
                    vetoes_bound: o.run.vetoes(Veto::Bound),
                    vetoes_connectivity: o.run.vetoes(Veto::Connectivity),
                    steps: frames.len() - 1,
                    duration_s: o.run.duration_s(),
                    run_s: m.run_s,
                }
            })
            .collect();
        let worst = |f: &dyn Fn(&RunSummary) -> f64, init: f64, pick: fn(f64, f64) -> f64| {
            runs.iter().map(f).fold(init, pick)
        };
        let largest = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        Evaluation {
            connected_fraction: worst(&|r| r.connected_fraction, 1.0, f64::min),
            throughput_gain_percent: runs[1..]
                .iter()
                .map(|r| r.throughput_gain_percent)
                .reduce(|a, b| Some(a?.min(b?)))
                .flatten(),
            max_tracking_error_m: worst(&|r| largest(&r.max_tracking_error_m), 0.0, f64::max),
            max_body_error_m: worst(&|r| largest(&r.max_body_error_m), 0.0, f64::max),
            runs,
        }
    }
}

/// The office patrol end to end, as `camp demo` runs it: the file's routes planned by the RRT
/// coordinator, then the constant-speed nominal and each fading controller with their
/// counterfactuals.
#[derive(Debug, Clone)]
pub struct Patrol {
    /// The mission.
    pub office: Office,
    /// The base robot's fading controllers to run beside the nominal.
    pub controllers: Vec<BaseController>,
    /// The coordinator (its seed is the report's `plan_seed`).
    pub coordinator: RrtCoordinator,
}

/// A patrol's runs and their report.
#[derive(Debug, Clone)]
pub struct Patrolled {
    /// The planned mission.
    pub mission: Mission,
    /// Each run, the nominal first.
    pub measured: Vec<Measured>,
    /// What `camp demo --json` prints of them.
    pub report: Report,
}

/// The summary of a patrol.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The mission's name.
    pub mission: String,
    /// Robots in the team.
    pub robots: usize,
    /// The robot that talks to the base station.
    pub base_robot: usize,
    /// How far it may lead or lag its reference, m.
    pub tracking_bound_m: f64,
    /// The seed of the radio map.
    pub radio_seed: u64,
    /// The seed of the coordinator's RRT.
    pub plan_seed: u64,
    /// How long the coordinated plan's motion takes, s.
    pub plan_duration_s: f64,
    /// How long finding and verifying it took, s.
    pub planning_s: f64,
    /// The mean SNR along the base robot's path (path loss and shadowing), dB.
    pub mean_snr_db: f64,
    /// The runs.
    #[serde(flatten)]
    pub evaluation: Evaluation,
}

impl Patrol {
    /// Plans the mission and runs it, telling `observe` of each run as [`Mission::evaluate`]
    /// does.
    pub fn run(
        &self,
        observe: impl FnMut(BaseController, bool),
    ) -> Result<Patrolled, MissionRunError> {
        let started = Instant::now();
        let mission = Mission::plan(self.office.clone(), &FileRoutes, &self.coordinator)?;
        let planning_s = started.elapsed().as_secs_f64();
        let measured = mission.evaluate(&self.controllers, observe)?;
        let office = &mission.office;
        let report = Report {
            mission: office.name.clone(),
            robots: office.speeds.len(),
            base_robot: office.base_robot,
            tracking_bound_m: office.tracking_bound_m,
            radio_seed: office.radio.seed,
            plan_seed: self.coordinator.settings.seed,
            plan_duration_s: mission.reference.duration(),
            planning_s,
            mean_snr_db: mission.mean_snr_db(),
            evaluation: mission.summarize(&measured),
        };
        Ok(Patrolled {
            mission,
            measured,
            report,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layers::{FileRoutes, RrtCoordinator};
    use crate::office::MissionFile;

    #[test]
    fn each_controller_runs_beside_the_nominal_and_its_counterfactuals() {
        let file = MissionFile::parse(include_str!("../../../scenarios/office.toml")).unwrap();
        let mission = Mission::plan(
            file.office().unwrap(),
            &FileRoutes,
            &RrtCoordinator::default(),
        )
        .unwrap();
        let mut heard = Vec::new();
        let measured = mission
            .evaluate(
                &[BaseController::Channel, BaseController::Channel],
                |k, b| heard.push((k, b)),
            )
            .unwrap();
        // The nominal first, each controller once, the bound-only run after its own.
        assert_eq!(
            heard,
            [
                (BaseController::Constant, false),
                (BaseController::Channel, false),
                (BaseController::Channel, true)
            ]
        );
        assert_eq!(measured[0].bound_only_connected, None);
        assert!(measured[1].bound_only_connected.is_some());
        let e = mission.summarize(&measured);
        assert_eq!(e.runs[0].throughput_gain_percent, Some(0.0));
        assert_eq!(e.throughput_gain_percent, e.runs[1].throughput_gain_percent);
        let connected = e.runs.iter().map(|r| r.connected_fraction);
        assert_eq!(e.connected_fraction, connected.fold(1.0, f64::min));
        // The guard keeps the team connected whatever the controller asks.
        assert_eq!(e.connected_fraction, 1.0);
        // The nominal never strays from its reference.
        assert!(e.runs[0].max_tracking_error_m.iter().all(|&d| d < 1e-9));
    }
}
