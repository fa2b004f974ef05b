//! Figs 4.2 and 4.3 as an experiment: at one mean SNR, the stop-length policies side by side,
//! each policy's average utility (4.2), and the quantized optimum's stop length per SNR bin
//! beside its KKT solution and the threshold policy's.

use std::time::Instant;

use camp_radio::utility::Utility;
use camp_radio::{Nakagami, units};
use serde::Serialize;

use super::{AffinePolicy, OptimalPolicy, StopBudget, ThresholdPolicy, driving_utility};
use crate::MotionError;

/// The policies at one mean SNR.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolicyComparison {
    /// The mean SNR, dB.
    pub omega_db: f64,
    /// Average utility (4.2) when driving at constant speed.
    pub driving: f64,
    /// ... with the threshold policy (4.3).
    pub threshold: f64,
    /// ... with the optimal policy of the 1 dB quantized problem (Clarabel).
    pub optimal: f64,
    /// ... with the optimum of the continuous problem (KKT solution on 0.02 dB bins).
    pub exact_optimum: f64,
    /// The threshold policy's threshold, dB.
    pub threshold_snr_db: f64,
    /// How long Clarabel took, s.
    pub qcqp_solve_s: f64,
    /// The quantized optimum: stop length per 1 dB bin, from the bin's lower edge.
    pub policy: Vec<PolicyPoint>,
}

/// The stop lengths at one SNR bin's lower edge.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolicyPoint {
    /// The edge, dB.
    pub snr_db: f64,
    /// Clarabel's solution, s.
    pub optimal_s: f64,
    /// The exact solution of the same quantized problem (its KKT conditions): Clarabel's
    /// differs from it only in bins of probability below ~1e-8, where the problem is flat.
    pub optimal_kkt_s: f64,
    /// The threshold policy's, s.
    pub threshold_s: f64,
}

impl PolicyComparison {
    /// The policies for `utility` under `fading` (of mean SNR `omega_db`) within `budget`.
    pub fn new(
        omega_db: f64,
        fading: &Nakagami,
        utility: &impl Utility,
        budget: &StopBudget,
    ) -> Result<Self, MotionError> {
        let driving = driving_utility(utility, fading);
        let threshold = ThresholdPolicy::new(budget, fading);
        let start = Instant::now();
        let optimal = OptimalPolicy::solve(utility, fading, budget)?;
        let qcqp_solve_s = start.elapsed().as_secs_f64();
        let (_, exact) = AffinePolicy::continuous(utility, fading, budget);
        let kkt = AffinePolicy::on_bins(&optimal.bins, budget);
        let policy = (1..optimal.bins.len())
            .filter(|&i| optimal.bins.edges[i].is_finite())
            .map(|i| {
                let edge = optimal.bins.edges[i];
                PolicyPoint {
                    snr_db: units::to_db(edge),
                    optimal_s: optimal.stops[i],
                    optimal_kkt_s: kkt.stop_for_utility(optimal.bins.utility[i]),
                    threshold_s: threshold.stop_s(edge * 1.000_001),
                }
            })
            .collect();
        Ok(PolicyComparison {
            omega_db,
            driving,
            threshold: threshold.performance(utility, fading).average,
            optimal: optimal.performance(driving).average,
            exact_optimum: exact.average,
            threshold_snr_db: units::to_db(threshold.threshold),
            qcqp_solve_s,
            policy,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use camp_radio::utility::Throughput;

    #[test]
    fn the_optimum_beats_the_threshold_and_the_continuous_optimum_both() {
        let budget = StopBudget::new(5.0, 75.0).expect("the thesis' budget");
        let throughput = Throughput::new(64.0, 21, 1.0).expect("valid packets");
        let fading = Nakagami::rayleigh(units::from_db(10.0)).expect("valid fading");
        let c = PolicyComparison::new(10.0, &fading, &throughput, &budget).expect("solved");
        assert!(c.optimal >= c.threshold * (1.0 - 1e-4), "{c:?}");
        assert!(c.exact_optimum >= c.optimal * (1.0 - 1e-4), "{c:?}");
        assert!(c.threshold > c.driving);
        // Bins from the lowest SNR up. Where the bins are likely enough to shape the problem,
        // Clarabel's stops are the KKT solution's; far in the tail the problem is flat.
        assert!(c.policy.windows(2).all(|w| w[0].snr_db < w[1].snr_db));
        for p in c.policy.iter().filter(|p| p.snr_db <= 15.0) {
            let gap = (p.optimal_s - p.optimal_kkt_s).abs();
            assert!(gap <= 1e-3 * p.optimal_kkt_s.max(1.0), "{p:?}");
        }
    }
}
