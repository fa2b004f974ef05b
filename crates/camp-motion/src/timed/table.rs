//! Table 4.1 as an experiment: the tracking loop's trade-off between staying near the
//! reference and gaining throughput. For each closed-loop pole, one run over independent
//! fading at each mean SNR gives the RMS position error and the utility gained over driving at
//! constant speed; beside them, the open-loop threshold policy's gain (4.2).

use std::collections::BTreeMap;

use camp_radio::Nakagami;
use camp_radio::utility::Utility;
use serde::Serialize;

use super::{ClosedLoop, StopBudget, ThresholdPolicy, driving_utility};
use crate::MotionError;

/// Table 4.1's mean SNRs, dB.
pub const THESIS_OMEGAS_DB: [f64; 4] = [0.0, 3.0, 6.0, 10.0];

/// The experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Table<U> {
    /// The stop budget of the open-loop policy (4.2).
    pub budget: StopBudget,
    /// One closed loop per pole (a row each), each with that budget.
    pub loops: Vec<ClosedLoop>,
    /// The channels (a column each): the mean SNR in dB, the fading, and what a sample is
    /// worth there.
    pub channels: Vec<(f64, Nakagami, U)>,
    /// The length of each run, m.
    pub distance_m: f64,
    /// The seed of each run's field: every pole runs on the same draws.
    pub seed: u64,
}

/// The table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableResult {
    /// The open-loop threshold policy's gain over driving, %, by mean SNR (dB, as written).
    pub open_loop_improvement_percent: BTreeMap<String, f64>,
    /// The largest estimation error for which the loops are guaranteed stable, dB (the last
    /// loop's: it does not depend on the pole).
    pub omega_bar_db: f64,
    /// One row per pole.
    pub rows: Vec<TableRow>,
}

/// One pole's row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableRow {
    /// The closed-loop pole.
    pub a: f64,
    /// The RMS distance from the reference (the last channel's run), m.
    pub rms_position_error_m: f64,
    /// The gain over driving, %, by mean SNR (dB, as written).
    pub improvement_percent: BTreeMap<String, f64>,
    /// Whether the circle criterion (4.8) guarantees stability.
    pub circle_criterion_holds: bool,
}

/// How a mean SNR names its column.
fn key(omega_db: f64) -> String {
    format!("{omega_db}")
}

impl<U: Utility> Table<U> {
    /// The field samples all runs draw, one per estimator spacing driven.
    pub fn samples(&self) -> f64 {
        let per_channel: f64 = self.loops.iter().map(|l| l.samples(self.distance_m)).sum();
        per_channel * self.channels.len() as f64
    }

    /// Runs every pole on every channel.
    pub fn run(&self) -> Result<TableResult, MotionError> {
        let mut open_loop = BTreeMap::new();
        for (omega_db, fading, utility) in &self.channels {
            let p = ThresholdPolicy::new(&self.budget, fading).performance(utility, fading);
            let gain = p.average / driving_utility(utility, fading) - 1.0;
            open_loop.insert(key(*omega_db), gain * 100.0);
        }
        let mut rows = Vec::new();
        for closed in &self.loops {
            let mut improvement = BTreeMap::new();
            let mut rms = 0.0;
            for (omega_db, fading, utility) in &self.channels {
                let run =
                    closed.run_seeded(*fading, utility, self.distance_m, 0.0, false, self.seed)?;
                let gain = run.average_utility / run.driving_utility - 1.0;
                improvement.insert(key(*omega_db), gain * 100.0);
                rms = run.rms_position_error_m;
            }
            rows.push(TableRow {
                a: closed.tracking.pole,
                rms_position_error_m: rms,
                improvement_percent: improvement,
                circle_criterion_holds: closed.tracking.circle_criterion(20_000).holds,
            });
        }
        Ok(TableResult {
            open_loop_improvement_percent: open_loop,
            omega_bar_db: self
                .loops
                .last()
                .map_or(f64::NAN, |l| l.tracking.omega_bar_db()),
            rows,
        })
    }
}
