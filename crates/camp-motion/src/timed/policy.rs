use camp_radio::quadrature::{Tolerance, integrate};
use camp_radio::utility::Utility;
use camp_radio::{Nakagami, SnrDistribution, expectation, expectation_split, units};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT, SolverStatus,
    ZeroConeT,
};
use serde::Serialize;

use crate::MotionError;
use crate::roots::illinois;

/// What a stop-length policy must respect (L993-1006): stand on average as long as the robot
/// drives, `E[tau_s] = tau_d` (so that the mean speed is the reference speed), with stop-length
/// variance at most `sigma^2`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StopBudget {
    /// The drive time `tau_d` between stops, s.
    pub drive_s: f64,
    /// The largest stop-length variance `sigma^2`, s^2.
    pub variance_s2: f64,
}

impl StopBudget {
    /// A budget of `drive_s > 0` seconds of driving per stop and stop-length variance
    /// `variance_s2 > 0`, whose stop factor `alpha = sigma^2 / tau_d^2 + 1` is finite and
    /// above 1.
    pub fn new(drive_s: f64, variance_s2: f64) -> Result<Self, MotionError> {
        MotionError::check(
            drive_s > 0.0 && drive_s.is_finite(),
            "tau_d",
            drive_s,
            "a finite drive time > 0 s",
        )?;
        MotionError::check(
            variance_s2 > 0.0 && variance_s2.is_finite(),
            "sigma2",
            variance_s2,
            "a finite stop-length variance > 0 s^2",
        )?;
        let alpha = variance_s2 / (drive_s * drive_s) + 1.0;
        MotionError::check(
            alpha.is_finite() && alpha > 1.0,
            "sigma2",
            variance_s2,
            format!(
                "a variance that makes alpha = sigma2 / tau_d^2 + 1 finite and above 1 (it is \
                 {alpha} with tau_d = {drive_s} s)"
            ),
        )?;
        Ok(StopBudget {
            drive_s,
            variance_s2,
        })
    }
}

/// The threshold policy (4.3)-(4.4): stand `alpha tau_d` when the SNR exceeds `gamma_th`, else
/// go on at once, with `alpha = sigma^2 / tau_d^2 + 1` and `P(gamma > gamma_th) = 1 / alpha`
/// (`gamma_th = Omega ln alpha` for Rayleigh fading), so that the stop length has exactly mean
/// `tau_d` and variance `sigma^2`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThresholdPolicy {
    /// The stop length when standing is `alpha tau_d`.
    pub alpha: f64,
    /// The SNR above which the robot stands (linear).
    pub threshold: f64,
    /// The drive time `tau_d`, s.
    pub drive_s: f64,
}

impl ThresholdPolicy {
    /// The threshold policy for `budget` under `fading`.
    pub fn new(budget: &StopBudget, fading: &Nakagami) -> Self {
        let alpha = budget.variance_s2 / (budget.drive_s * budget.drive_s) + 1.0;
        ThresholdPolicy {
            alpha,
            threshold: fading.upper_quantile(1.0 / alpha),
            drive_s: budget.drive_s,
        }
    }

    /// The stop length at SNR `snr`, s.
    pub fn stop_s(&self, snr: f64) -> f64 {
        if snr > self.threshold {
            self.alpha * self.drive_s
        } else {
            0.0
        }
    }
}

/// The expected average throughput (4.2) of a stop-length policy: `(E[U tau_s] + U_bar tau_d)
/// / (E[tau_s] + tau_d)`, with `U_bar = E[U]` the throughput while driving.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PolicyPerformance {
    /// `E[tau_s]`, s.
    pub mean_stop_s: f64,
    /// `Var[tau_s]`, s^2.
    pub stop_variance_s2: f64,
    /// `E[U(gamma) tau_s(gamma)]`.
    pub utility_stop: f64,
    /// The average utility (4.2).
    pub average: f64,
}

impl PolicyPerformance {
    fn from_moments(mean: f64, second: f64, utility_stop: f64, driving: f64, drive_s: f64) -> Self {
        PolicyPerformance {
            mean_stop_s: mean,
            stop_variance_s2: second - mean * mean,
            utility_stop,
            average: (utility_stop + driving * drive_s) / (mean + drive_s),
        }
    }
}

/// The expected utility while driving at constant speed, `U_bar = E[U(gamma)]`.
pub fn driving_utility(utility: &impl Utility, fading: &Nakagami) -> f64 {
    expectation(fading, |g| utility.value(g)).value
}

impl ThresholdPolicy {
    /// Its performance (4.2) under `fading`, exactly (the moments are closed forms; `E[U tau_s]`
    /// is `alpha tau_d` times the integral of `U f` above the threshold).
    pub fn performance(&self, utility: &impl Utility, fading: &Nakagami) -> PolicyPerformance {
        let p = fading.sf(self.threshold);
        let stand = self.alpha * self.drive_s;
        let above = expectation_split(
            fading,
            |g| {
                if g > self.threshold {
                    utility.value(g)
                } else {
                    0.0
                }
            },
            &[self.threshold],
        );
        PolicyPerformance::from_moments(
            stand * p,
            stand * stand * p,
            stand * above.value,
            driving_utility(utility, fading),
            self.drive_s,
        )
    }
}

/// The SNR grid of the quantized problem: 1 dB bins from `Omega - 40 dB` to `Omega + 20 dB`
/// (L1010), plus the two tails below and above, which hold `1 - e^(-1e-4)` and `e^(-100)` of the
/// probability under Rayleigh fading.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SnrBins {
    /// Bin edges (linear SNR), from 0 to infinity.
    pub edges: Vec<f64>,
    /// The probability of each bin.
    pub probability: Vec<f64>,
    /// The mean utility within each bin, `E[U | bin]`.
    pub utility: Vec<f64>,
}

/// The bin width at which [`AffinePolicy::continuous`] resolves the continuous problem, dB.
pub const FINE_BIN_DB: f64 = 0.02;

/// The bin width of the quantized problem, dB.
pub const BIN_DB: f64 = 1.0;
/// The quantized range around the mean SNR, dB.
pub const BIN_RANGE_DB: (f64, f64) = (-40.0, 20.0);

impl SnrBins {
    /// The thesis' 1 dB bins for `fading` and `utility`.
    pub fn new(utility: &impl Utility, fading: &Nakagami) -> Self {
        SnrBins::with_width(utility, fading, BIN_DB)
    }

    /// Bins `width_db` wide over the same range.
    pub fn with_width(utility: &impl Utility, fading: &Nakagami, width_db: f64) -> Self {
        let omega_db = units::to_db(fading.omega());
        let count = ((BIN_RANGE_DB.1 - BIN_RANGE_DB.0) / width_db).round() as usize;
        let mut edges = vec![0.0];
        edges.extend(
            (0..=count).map(|i| units::from_db(omega_db + BIN_RANGE_DB.0 + i as f64 * width_db)),
        );
        edges.push(f64::INFINITY);
        let (mut probability, mut mean_utility) = (Vec::new(), Vec::new());
        let (lo, hi) = fading.support();
        for pair in edges.windows(2) {
            let p = fading.cdf(pair[1]) - fading.cdf(pair[0]);
            let (a, b) = (pair[0].max(lo), pair[1].min(hi));
            let mass = if b > a {
                integrate(
                    |t| {
                        let g = t.exp();
                        utility.value(g) * fading.pdf(g) * g
                    },
                    &[a.ln(), b.ln()],
                    Tolerance::default(),
                )
                .value
            } else {
                0.0
            };
            probability.push(p);
            mean_utility.push(if p > 0.0 {
                mass / p
            } else {
                utility.value(pair[0])
            });
        }
        SnrBins {
            edges,
            probability,
            utility: mean_utility,
        }
    }

    /// The number of bins.
    pub fn len(&self) -> usize {
        self.probability.len()
    }

    /// Whether there are no bins (never).
    pub fn is_empty(&self) -> bool {
        self.probability.is_empty()
    }

    /// The moments and performance of a policy given as a stop length per bin.
    pub fn performance(&self, stops: &[f64], driving: f64, drive_s: f64) -> PolicyPerformance {
        let mean: f64 = self.probability.iter().zip(stops).map(|(p, t)| p * t).sum();
        let second: f64 = self
            .probability
            .iter()
            .zip(stops)
            .map(|(p, t)| p * t * t)
            .sum();
        let utility: f64 = (0..self.len())
            .map(|i| self.probability[i] * self.utility[i] * stops[i])
            .sum();
        PolicyPerformance::from_moments(mean, second, utility, driving, drive_s)
    }
}

/// The optimal stop-length policy (L1000-1012): maximise `E[U tau_s]` subject to
/// `E[tau_s] = tau_d`, `E[(tau_s - tau_d)^2] <= sigma^2`, `tau_s >= 0`, with `gamma` quantized in
/// 1 dB bins ([`SnrBins`]), solved as a second-order cone program by Clarabel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimalPolicy {
    /// The bins.
    pub bins: SnrBins,
    /// The stop length in each bin, s.
    pub stops: Vec<f64>,
    /// The drive time, s.
    pub drive_s: f64,
}

impl OptimalPolicy {
    /// Solves the quantized problem for `budget` under `fading`.
    pub fn solve(
        utility: &impl Utility,
        fading: &Nakagami,
        budget: &StopBudget,
    ) -> Result<Self, MotionError> {
        let bins = SnrBins::new(utility, fading);
        let n = bins.len();
        let (tau, sigma) = (budget.drive_s, budget.variance_s2.sqrt());
        // Scale the objective to order one by its largest coefficient: at low SNR the products
        // p_i u_i are tiny, and unscaled they drown in the solver's tolerances.
        let weight: Vec<f64> = (0..n)
            .map(|i| bins.probability[i] * bins.utility[i])
            .collect();
        let scale = weight
            .iter()
            .fold(0.0_f64, |a, &b| a.max(b))
            .max(f64::MIN_POSITIVE);
        let q: Vec<f64> = weight.iter().map(|w| -w / scale).collect();
        let p = CscMatrix::zeros((n, n));
        // Rows: [mean = tau_d] (zero cone), [tau >= 0] (n, nonnegative),
        // [sigma; sqrt(p_i)(tau_i - tau_d)] (second-order cone of n + 1).
        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        let mut b = vec![tau];
        for i in 0..n {
            rows.push(0);
            cols.push(i);
            vals.push(bins.probability[i]);
        }
        for i in 0..n {
            rows.push(1 + i);
            cols.push(i);
            vals.push(-1.0);
            b.push(0.0);
        }
        b.push(sigma);
        for i in 0..n {
            let root = bins.probability[i].sqrt();
            rows.push(n + 2 + i);
            cols.push(i);
            vals.push(-root);
            b.push(-root * tau);
        }
        let a = CscMatrix::new_from_triplets(2 * n + 2, n, rows, cols, vals);
        let cones = [ZeroConeT(1), NonnegativeConeT(n), SecondOrderConeT(n + 1)];
        let settings = DefaultSettings {
            verbose: false,
            tol_gap_abs: 1e-12,
            tol_gap_rel: 1e-12,
            tol_feas: 1e-12,
            max_iter: 400,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| {
            MotionError::InvalidParameter {
                name: "stop-length problem",
                value: f64::NAN,
                expected: format!("a problem Clarabel accepts ({e:?})"),
            }
        })?;
        solver.solve();
        let status = solver.solution.status;
        if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            return Err(MotionError::InvalidParameter {
                name: "stop-length problem",
                value: f64::NAN,
                expected: format!("a solvable problem; Clarabel says {status:?}"),
            });
        }
        let stops = solver.solution.x.iter().map(|&t| t.max(0.0)).collect();
        Ok(OptimalPolicy {
            bins,
            stops,
            drive_s: tau,
        })
    }

    /// Its performance (4.2), in the quantized model it was solved in.
    pub fn performance(&self, driving: f64) -> PolicyPerformance {
        self.bins.performance(&self.stops, driving, self.drive_s)
    }
}

/// The optimum of the same problem without quantization, found by a second method: its KKT
/// conditions make the optimal policy affine in the utility, clipped at zero,
/// `tau_s(gamma) = max(0, tau_d + c (U(gamma) - nu))` with `c >= 0`; `nu` is fixed by the mean
/// (which falls as `nu` rises) and `c` by the variance (which grows with `c`), both by bisection.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AffinePolicy {
    /// The slope `c = 1 / (2 mu)`, s per unit of utility.
    pub slope: f64,
    /// The utility level `nu` at which the policy stops for exactly `tau_d`.
    pub level: f64,
    /// The drive time, s.
    pub drive_s: f64,
}

impl AffinePolicy {
    /// The optimum of the continuous problem under `fading`, to within bins of
    /// [`FINE_BIN_DB`]: the true optimal policy, which no feasible policy (the threshold policy
    /// among them) can beat, and its performance there.
    pub fn continuous(
        utility: &impl Utility,
        fading: &Nakagami,
        budget: &StopBudget,
    ) -> (Self, PolicyPerformance) {
        let bins = SnrBins::with_width(utility, fading, FINE_BIN_DB);
        let policy = AffinePolicy::on_bins(&bins, budget);
        let stops: Vec<f64> = bins
            .utility
            .iter()
            .map(|&u| policy.stop_for_utility(u))
            .collect();
        (
            policy,
            bins.performance(&stops, driving_utility(utility, fading), budget.drive_s),
        )
    }

    /// The optimum over the bins of `bins` (where it must agree with [`OptimalPolicy`]).
    pub fn on_bins(bins: &SnrBins, budget: &StopBudget) -> Self {
        let moments = |slope: f64, level: f64| {
            let policy = AffinePolicy {
                slope,
                level,
                drive_s: budget.drive_s,
            };
            let stops: Vec<f64> = bins
                .utility
                .iter()
                .map(|&u| policy.stop_for_utility(u))
                .collect();
            let mean: f64 = bins
                .probability
                .iter()
                .zip(&stops)
                .map(|(p, t)| p * t)
                .sum();
            let var: f64 = bins
                .probability
                .iter()
                .zip(&stops)
                .map(|(p, t)| p * (t - budget.drive_s).powi(2))
                .sum();
            (mean, var)
        };
        let top = bins.utility.iter().fold(0.0_f64, |a, &b| a.max(b));
        AffinePolicy::fit(budget, top, moments)
    }

    /// The stop length where the utility is `u`, s.
    pub fn stop_for_utility(&self, u: f64) -> f64 {
        (self.drive_s + self.slope * (u - self.level)).max(0.0)
    }

    /// The level that gives mean `tau_d` at each slope, inside a search for the slope that
    /// gives variance `sigma^2`; both by the Illinois method on brackets (the mean falls with
    /// the level, the variance grows with the slope). `moments(slope, level)` is `(mean, var)`.
    fn fit(budget: &StopBudget, top: f64, moments: impl Fn(f64, f64) -> (f64, f64)) -> Self {
        let tau = budget.drive_s;
        let level_for = |slope: f64| {
            // With utilities in [0, top]: at level = -tau/slope every stop is at least 2 tau_d
            // (mean above tau_d), at level = top + tau/slope every stop is 0 (mean 0).
            let reach = tau / slope;
            illinois(
                -reach,
                top + reach,
                |level| moments(slope, level).0 - tau,
                true,
            )
        };
        // Bracket the slope geometrically, then solve in log(slope).
        let variance = |log_slope: f64| {
            let slope = log_slope.exp();
            moments(slope, level_for(slope)).1 - budget.variance_s2
        };
        let mut hi = (1.0 / top.max(1e-300)).ln();
        while variance(hi) < 0.0 && hi < 690.0 {
            hi += 2.0;
        }
        let mut lo = hi - 2.0;
        while variance(lo) > 0.0 && lo > -690.0 {
            lo -= 2.0;
        }
        let slope = illinois(lo, hi, variance, false).exp();
        AffinePolicy {
            slope,
            level: level_for(slope),
            drive_s: tau,
        }
    }
}
