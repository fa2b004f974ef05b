use std::fmt;
use std::str::FromStr;

use camp_radio::field::{DEFAULT_SCATTERERS, Field, NakagamiField, ZhengXiao};
use camp_radio::markov::CorrelatedNakagami;
use camp_radio::utility::Utility;
use camp_radio::{Nakagami, correlation, expectation};
use rand_chacha::ChaCha8Rng;
use rand_distr::Distribution;
use serde::Serialize;

use super::{
    Decision, FullyInformed, MonteCarlo, MonteCarloOutcome, PartiallyInformed, ResultingSnr,
    Situation, StopAndGo, Strategy, Thresholds, TrackingWindow, Uninformed, monte_carlo,
};
use crate::MotionError;

/// The largest power correlation between neighbouring dense samples that the kernel
/// quadratures accept (`delta >= lambda / 50` or so).
pub const MAX_NEIGHBOUR_CORRELATION: f64 = 0.995;

/// The largest horizon `N_max` of the dense cases (1B, 2B). Their analyses grow with
/// `N_max^2` (at `lambda / 12`: 4 lambda, the thesis' largest bound, is `N_max = 120` and takes
/// under a second; 8 lambda is 240 and takes 2-6 s; 32 lambda took minutes).
pub const MAX_DENSE_HORIZON: usize = 240;

/// The five cases of channel information of Table 3.1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Case {
    /// Case 0: no channel information; the uninformed strategy.
    #[serde(rename = "0")]
    Uninformed,
    /// Case 1A: known distribution, sparse (independent) samples.
    #[serde(rename = "1A")]
    PartialSparse,
    /// Case 1B: known distribution, dense (correlated) samples.
    #[serde(rename = "1B")]
    PartialDense,
    /// Case 2A: full knowledge, sparse samples.
    #[serde(rename = "2A")]
    FullSparse,
    /// Case 2B: full knowledge, dense samples.
    #[serde(rename = "2B")]
    FullDense,
}

impl Case {
    /// All five, in the thesis' order.
    pub const ALL: [Case; 5] = [
        Case::Uninformed,
        Case::PartialSparse,
        Case::PartialDense,
        Case::FullSparse,
        Case::FullDense,
    ];

    /// Whether the robot knows the SNR ahead (cases 2A and 2B).
    pub fn full(self) -> bool {
        matches!(self, Case::FullSparse | Case::FullDense)
    }

    /// Whether the case samples densely (`delta < lambda / 2`, correlated samples).
    pub fn dense(self) -> bool {
        matches!(self, Case::PartialDense | Case::FullDense)
    }
}

impl fmt::Display for Case {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `pad` honours width and alignment, so the cases line up in tables.
        f.pad(match self {
            Case::Uninformed => "0",
            Case::PartialSparse => "1A",
            Case::PartialDense => "1B",
            Case::FullSparse => "2A",
            Case::FullDense => "2B",
        })
    }
}

impl FromStr for Case {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Case::ALL
            .into_iter()
            .find(|c| c.to_string().eq_ignore_ascii_case(s))
            .ok_or_else(|| format!("`{s}` is not a case; the cases are 0, 1A, 1B, 2A and 2B"))
    }
}

/// The setting of the chapter 3 experiments: fading, wavelength, tracking bound and speeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scenario {
    /// The nominal SNR distribution.
    pub fading: Nakagami,
    /// The carrier wavelength, m.
    pub wavelength: f64,
    /// The sample spacing of the sparse cases (0, 1A, 2A), m; the thesis uses `lambda / 2`.
    pub sparse_spacing: f64,
    /// The sample spacing of the dense cases (1B, 2B), m; the thesis uses `lambda / 12`, where
    /// neighbours have power correlation 0.87.
    pub dense_spacing: f64,
    /// The tracking bound `Delta_max`, m.
    pub delta_max: f64,
    /// The reference speed, m/s.
    pub v_ref: f64,
    /// The top speed, m/s.
    pub v_max: f64,
    /// What correlated samples the dense cases are simulated over.
    pub dense_field: DenseField,
    /// How case 1B's SNR distribution is computed.
    pub dense_analysis: DenseAnalysis,
}

/// How the analysis computes case 1B's arrival probabilities `P(N_j <= n | gamma_j)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DenseAnalysis {
    /// As the thesis does, (3.6): a chain of pairwise conditional probabilities.
    #[default]
    Thesis,
    /// Exactly for the exponentially correlated chain the thesis assumes (a backward
    /// recursion over the thresholds), so the only approximation left is the chain itself.
    ExactChain,
}

/// The correlated SNR samples that the simulations of the dense cases (1B, 2B) run over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DenseField {
    /// The Zheng-Xiao sum of sinusoids (100 scatterers) sampled at `lambda / 12`, whose
    /// correlation is `J0^2` at every lag: the physical field, as in the thesis (L742).
    #[default]
    SumOfSinusoids,
    /// The exponentially correlated Markov chain that the analysis of 1B and 2B assumes
    /// (`rho^|i-j|`), sampled exactly: isolates the analysis' own approximations from the
    /// exponential-correlation one.
    MarkovChain,
}

impl Scenario {
    /// The setting of the thesis' simulations (L738-746): samples `lambda / 2` apart (sparse)
    /// or `lambda / 12` (dense), `v_ref / v_max = 1/5`, simulated over the sum of sinusoids.
    pub fn thesis(fading: Nakagami, wavelength: f64, delta_max: f64) -> Self {
        Scenario {
            fading,
            wavelength,
            sparse_spacing: wavelength / 2.0,
            dense_spacing: wavelength / 12.0,
            delta_max,
            v_ref: 0.2,
            v_max: 1.0,
            dense_field: DenseField::SumOfSinusoids,
            dense_analysis: DenseAnalysis::Thesis,
        }
    }

    /// The sample spacing of `case`, m.
    pub fn spacing(&self, case: Case) -> f64 {
        if case.dense() {
            self.dense_spacing
        } else {
            self.sparse_spacing
        }
    }

    /// The tracking window of `case` (its sample spacing, this bound and these speeds); a
    /// dense case's horizon is at most [`MAX_DENSE_HORIZON`].
    pub fn window(&self, case: Case) -> Result<TrackingWindow, MotionError> {
        let window =
            TrackingWindow::new(self.spacing(case), self.delta_max, self.v_ref, self.v_max)?;
        MotionError::check(
            !case.dense() || window.n_max() <= MAX_DENSE_HORIZON,
            "delta_max",
            self.delta_max,
            format!(
                "a bound that keeps N_max = 2 Delta_max / q at most {MAX_DENSE_HORIZON} for the \
                 dense cases 1B and 2B (it is {}; their analyses grow with N_max^2)",
                window.n_max()
            ),
        )?;
        Ok(window)
    }

    /// The correlated-sample chain of the dense cases: neighbours `dense_spacing` apart have
    /// the power correlation (2.8), `J0(2 pi / 12)^2 = 0.87` at `lambda / 12`.
    pub fn chain(&self) -> Result<CorrelatedNakagami, MotionError> {
        let rho = correlation::power_correlation(self.dense_spacing, self.wavelength);
        MotionError::check(
            rho <= MAX_NEIGHBOUR_CORRELATION,
            "dense_spacing",
            self.dense_spacing,
            format!(
                "a spacing whose neighbours correlate at most {MAX_NEIGHBOUR_CORRELATION} (here {rho:.5}); \
                 closer samples are nearly identical and the kernel quadrature would need millions of nodes"
            ),
        )?;
        Ok(CorrelatedNakagami::new(self.fading, rho)?)
    }

    /// The stop thresholds of a partially informed case for `utility` (`None` for the others).
    pub fn thresholds(
        &self,
        case: Case,
        utility: &impl Utility,
    ) -> Result<Option<Thresholds>, MotionError> {
        match case {
            Case::PartialSparse | Case::PartialDense => {
                Ok(Some(self.partial_thresholds(case, utility)?))
            }
            _ => Ok(None),
        }
    }

    /// The thresholds of case 1A (sparse) or 1B (dense `case`).
    fn partial_thresholds(
        &self,
        case: Case,
        utility: &impl Utility,
    ) -> Result<Thresholds, MotionError> {
        let n_max = self.window(case)?.n_max();
        Ok(if case.dense() {
            Thresholds::correlated(utility, &self.chain()?, n_max)
        } else {
            Thresholds::independent(utility, &self.fading, n_max)
        })
    }

    /// The SNR distribution that `case` produces when it maximises `utility`.
    pub fn resulting_snr(
        &self,
        case: Case,
        utility: &impl Utility,
    ) -> Result<ResultingSnr, MotionError> {
        let window = self.window(case)?;
        let thresholds = self.thresholds(case, utility)?;
        Ok(match (case, thresholds) {
            (Case::PartialSparse, Some(t)) => ResultingSnr::partial_sparse(self.fading, &window, t),
            (Case::PartialDense, Some(t)) => match self.dense_analysis {
                DenseAnalysis::Thesis => ResultingSnr::partial_dense(self.chain()?, &window, t),
                DenseAnalysis::ExactChain => {
                    ResultingSnr::partial_dense_exact(self.chain()?, &window, t)
                }
            },
            (Case::FullSparse, _) => ResultingSnr::full_sparse(self.fading, &window),
            (Case::FullDense, _) => ResultingSnr::full_dense(self.chain()?, &window),
            _ => ResultingSnr::uninformed(self.fading),
        })
    }

    /// The expected `utility` under `case`, from the analysis (3.3)-(3.9).
    pub fn analytic(&self, case: Case, utility: &impl Utility) -> Result<f64, MotionError> {
        Ok(expectation(&self.resulting_snr(case, utility)?, |g| utility.value(g)).value)
    }

    /// The controller a robot in `case` runs when it maximises `utility`.
    pub fn controller(
        &self,
        case: Case,
        utility: &impl Utility,
    ) -> Result<StopAndGo<CaseStrategy>, MotionError> {
        let window = self.window(case)?;
        let strategy = match case {
            Case::Uninformed => CaseStrategy::Uninformed(Uninformed::new(window.spacing())),
            Case::PartialSparse | Case::PartialDense => CaseStrategy::Partial(
                PartiallyInformed::new(self.partial_thresholds(case, utility)?),
            ),
            Case::FullSparse | Case::FullDense => CaseStrategy::Full(FullyInformed),
        };
        Ok(StopAndGo::new(window, strategy))
    }

    /// A sampler of the SNR at `n` consecutive sample points of `case`: independent Nakagami
    /// samples for sparse cases, and for dense ones the scenario's [`DenseField`].
    pub fn sampler(
        &self,
        case: Case,
    ) -> Result<impl Fn(&mut ChaCha8Rng, usize) -> Vec<f64> + Sync + use<>, MotionError> {
        MotionError::check(
            self.wavelength > 0.0 && self.wavelength.is_finite(),
            "wavelength",
            self.wavelength,
            "a finite wavelength > 0 m",
        )?;
        let (fading, wavelength, spacing) = (self.fading, self.wavelength, self.spacing(case));
        // Only dense cases need the chain (and its limits on m and rho).
        let chain = if case.dense() {
            Some(self.chain()?)
        } else {
            None
        };
        let dense_field = self.dense_field;
        Ok(move |rng: &mut ChaCha8Rng, n: usize| -> Vec<f64> {
            match (case.dense(), dense_field) {
                (false, _) => (0..n).map(|_| fading.sample(rng)).collect(),
                (true, DenseField::MarkovChain) => chain
                    .as_ref()
                    .expect("the chain is built above for every dense case")
                    .sample_chain(n, rng),
                (true, DenseField::SumOfSinusoids) => {
                    let rayleigh = ZhengXiao::draw(1.0, wavelength, DEFAULT_SCATTERERS, rng)
                        .expect("the wavelength is checked above and the scatterers are 100");
                    let field =
                        NakagamiField::new(rayleigh, 1.0, fading).expect("unit mean is valid");
                    (0..n).map(|i| field.snr(i as f64 * spacing)).collect()
                }
            }
        })
    }

    /// The time-averaged `utility` under `case` by event-driven Monte Carlo over the
    /// scenario's [`Scenario::sampler`].
    pub fn simulated(
        &self,
        case: Case,
        utility: &(impl Utility + Sync),
        mc: &MonteCarlo,
    ) -> Result<MonteCarloOutcome, MotionError> {
        let controller = self.controller(case, utility)?;
        let n_max = controller.window().n_max();
        MotionError::check(
            mc.trials >= 2,
            "trials",
            mc.trials as f64,
            "at least 2 paths, for a standard error",
        )?;
        MotionError::check(
            mc.samples_per_trial > mc.warmup + n_max + 1,
            "samples_per_trial",
            mc.samples_per_trial as f64,
            format!(
                "more than warm-up + N_max + 1 = {} samples, or nothing is accounted",
                mc.warmup + n_max + 1
            ),
        )?;
        let utilities: [&(dyn Utility + Sync); 1] = [utility];
        Ok(monte_carlo(
            || controller.clone(),
            self.sampler(case)?,
            &utilities,
            case.full(),
            mc,
        ))
    }
}

/// The strategy of one of the five cases, as one type.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseStrategy {
    /// Case 0.
    Uninformed(Uninformed),
    /// Cases 1A and 1B.
    Partial(PartiallyInformed),
    /// Cases 2A and 2B.
    Full(FullyInformed),
}

impl Strategy for CaseStrategy {
    fn decide(&mut self, situation: &Situation) -> Decision {
        match self {
            CaseStrategy::Uninformed(s) => s.decide(situation),
            CaseStrategy::Partial(s) => s.decide(situation),
            CaseStrategy::Full(s) => s.decide(situation),
        }
    }
}
