//! The chapter 3 experiments as library calls: the stop thresholds of Figs 3.3 and 3.5 as a
//! table, one simulated trajectory (Fig 3.9), and the expected utility of each case against the
//! tracking bound or the mean SNR, analysed and simulated (Figs 3.10, 3.11, 3.20).

use camp_radio::Nakagami;
use camp_radio::units;
use camp_radio::utility::Utility;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::{Case, MonteCarlo, Scenario, Step, run_path};
use crate::MotionError;

/// The tracking bounds of Figs 3.10 and 3.11, in wavelengths.
pub const THESIS_BOUNDS: [f64; 7] = [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0];

/// What a dense case's simulated sample costs in sparse ones: it is drawn from the sum of
/// sinusoids (measured: 2 us against 0.1 us on two cores).
pub const DENSE_SAMPLE_COST: f64 = 20.0;

/// The stop thresholds of a partially informed case, with the window that sets them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThresholdCurve {
    /// The most samples ahead the robot can reach without stopping (at the window's rear
    /// edge): floor(2 Delta_max / q).
    pub n_max: usize,
    /// The tracking bound, m.
    pub delta_max_m: f64,
    /// The sample spacing, m.
    pub spacing_m: f64,
    /// The carrier wavelength, m.
    pub wavelength_m: f64,
    /// The reference speed, m/s.
    pub v_ref: f64,
    /// The top speed, m/s.
    pub v_max: f64,
    /// The change of the tracking error per slot, q = delta (1 - v_ref / v_max), m.
    pub quantum_m: f64,
    /// gamma_bar(1), ..., gamma_bar(N_max) in dB (the last is infinite: null in JSON).
    pub thresholds_db: Vec<f64>,
}

impl Scenario {
    /// Checks the bound against the spacing and the speeds of `case` and, for a dense case,
    /// the correlated chain its analysis assumes.
    pub fn validate(&self, case: Case) -> Result<(), MotionError> {
        self.window(case)?;
        if case.dense() {
            self.chain()?;
        }
        Ok(())
    }

    /// The stop thresholds of `case` for `utility` beside its window (`None` for a case without
    /// thresholds: 0, 2A, 2B).
    pub fn threshold_curve(
        &self,
        case: Case,
        utility: &impl Utility,
    ) -> Result<Option<ThresholdCurve>, MotionError> {
        let Some(t) = self.thresholds(case, utility)? else {
            return Ok(None);
        };
        let window = self.window(case)?;
        Ok(Some(ThresholdCurve {
            n_max: t.n_max(),
            delta_max_m: self.delta_max,
            spacing_m: self.spacing(case),
            wavelength_m: self.wavelength,
            v_ref: self.v_ref,
            v_max: self.v_max,
            quantum_m: window.quantum(),
            thresholds_db: t.as_slice()[1..].iter().map(|&g| units::to_db(g)).collect(),
        }))
    }

    /// The samples a trajectory of `duration_s` draws: the path the reference covers and the
    /// window's twice more.
    pub fn trajectory_samples(&self, case: Case, duration_s: f64) -> Result<f64, MotionError> {
        let window = self.window(case)?;
        Ok((duration_s * window.v_ref() / window.spacing()).ceil()
            + 2.0 * window.n_max() as f64
            + 4.0)
    }

    /// One robot of `case` maximising `utility` over `duration_s`, on the samples drawn from
    /// ChaCha8 seeded with `seed`: every decision up to `duration_s` (Fig 3.9).
    pub fn trajectory(
        &self,
        case: Case,
        utility: &impl Utility,
        duration_s: f64,
        seed: u64,
    ) -> Result<Vec<Step>, MotionError> {
        let mut controller = self.controller(case, utility)?;
        let count = self.trajectory_samples(case, duration_s)?;
        MotionError::check(
            count.is_finite() && count <= 1e9,
            "duration",
            duration_s,
            "a trajectory of fewer than 1e9 samples",
        )?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let samples = self.sampler(case)?(&mut rng, count as usize);
        let mut steps: Vec<Step> = Vec::new();
        let utilities: [&dyn Utility; 1] = [utility];
        run_path(
            &mut controller,
            &samples,
            &utilities,
            0,
            case.full(),
            Some(&mut steps),
        );
        steps.retain(|s| s.time_s <= duration_s);
        Ok(steps)
    }
}

/// The expected utility of `cases` at every tracking bound and mean SNR, from the analysis
/// (3.3)-(3.9) and, with a [`MonteCarlo`], simulated beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve<U> {
    /// The cases, in the order of the rows.
    pub cases: Vec<Case>,
    /// The tracking bounds, m.
    pub bounds_m: Vec<f64>,
    /// The channels: the mean SNR in dB, the fading, and the utility maximised there.
    pub channels: Vec<(f64, Nakagami, U)>,
    /// Everything else of each point's scenario (wavelength, spacings, speeds, dense field and
    /// analysis); its fading and bound are each point's.
    pub scenario: Scenario,
    /// The simulation, or `None` for the analysis only.
    pub monte_carlo: Option<MonteCarlo>,
}

/// One point of the curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveRow {
    /// The case.
    pub case: Case,
    /// The mean SNR, dB.
    pub omega_db: f64,
    /// The tracking bound, wavelengths.
    pub delta_max_over_lambda: f64,
    /// The horizon the bound makes.
    pub n_max: usize,
    /// The expected utility from the analysis.
    pub analytic: f64,
    /// The simulated time average, if simulated.
    pub simulated: Option<f64>,
    /// Its standard error.
    pub simulated_stderr: Option<f64>,
    /// The largest `|Delta|` of the simulated paths over the bound (at most 1).
    pub max_abs_delta_over_delta_max: Option<f64>,
}

impl<U: Utility + Sync> Curve<U> {
    /// The points, and how many of them are of a dense case.
    pub fn points(&self) -> (usize, usize) {
        let per_case = self.bounds_m.len() * self.channels.len();
        let dense = self.cases.iter().filter(|c| c.dense()).count();
        (self.cases.len() * per_case, dense * per_case)
    }

    /// What the simulation costs, in sparse samples: trials x samples x points, a dense point
    /// counting [`DENSE_SAMPLE_COST`] times.
    pub fn simulation_cost(&self) -> f64 {
        let Some(mc) = &self.monte_carlo else {
            return 0.0;
        };
        let (points, dense) = self.points();
        let weight = (points - dense) as f64 + DENSE_SAMPLE_COST * dense as f64;
        mc.trials as f64 * mc.samples_per_trial as f64 * weight
    }

    /// The scenario of one point.
    pub fn scenario_at(&self, fading: Nakagami, bound_m: f64) -> Scenario {
        Scenario {
            fading,
            delta_max: bound_m,
            ..self.scenario
        }
    }

    /// Every point, calling `observe(case, omega_db, bound_m)` before each.
    pub fn run(
        &self,
        mut observe: impl FnMut(Case, f64, f64),
    ) -> Result<Vec<CurveRow>, MotionError> {
        let mut rows = Vec::new();
        for &case in &self.cases {
            for (omega_db, fading, utility) in &self.channels {
                for &bound in &self.bounds_m {
                    observe(case, *omega_db, bound);
                    rows.push(self.point(
                        case,
                        *omega_db,
                        self.scenario_at(*fading, bound),
                        utility,
                    )?);
                }
            }
        }
        Ok(rows)
    }

    fn point(
        &self,
        case: Case,
        omega_db: f64,
        scenario: Scenario,
        utility: &U,
    ) -> Result<CurveRow, MotionError> {
        scenario.validate(case)?;
        // The simulation first: it refuses bad counts before the analysis is paid for.
        let sim = self
            .monte_carlo
            .as_ref()
            .map(|mc| scenario.simulated(case, utility, mc))
            .transpose()?;
        let analytic = scenario.analytic(case, utility)?;
        Ok(CurveRow {
            case,
            omega_db,
            delta_max_over_lambda: scenario.delta_max / scenario.wavelength,
            n_max: scenario.window(case)?.n_max(),
            analytic,
            simulated: sim.as_ref().map(|s| s.utilities[0].mean),
            simulated_stderr: sim.as_ref().map(|s| s.utilities[0].stderr),
            max_abs_delta_over_delta_max: sim
                .as_ref()
                .map(|s| s.max_abs_delta_m / scenario.delta_max),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use camp_radio::utility::Capacity;

    #[test]
    fn a_small_curve_has_a_row_per_point_and_its_simulation_near_the_analysis() {
        let fading = Nakagami::rayleigh(1.0).expect("valid");
        let lambda = 0.125;
        let curve = Curve {
            cases: vec![Case::Uninformed, Case::PartialSparse],
            bounds_m: vec![lambda, 2.0 * lambda],
            channels: vec![(0.0, fading, Capacity::normalized(&fading))],
            scenario: Scenario::thesis(fading, lambda, lambda),
            monte_carlo: Some(MonteCarlo {
                trials: 4,
                samples_per_trial: 2000,
                warmup: 100,
                seed: 1,
            }),
        };
        assert_eq!(curve.points(), (4, 0));
        assert_eq!(curve.simulation_cost(), 4.0 * 2000.0 * 4.0);
        let mut seen = 0;
        let rows = curve.run(|_, _, _| seen += 1).expect("valid");
        assert_eq!((rows.len(), seen), (4, 4));
        for r in &rows {
            let sim = r.simulated.expect("simulated");
            assert!((sim / r.analytic - 1.0).abs() < 0.1, "{r:?}");
            assert!(r.max_abs_delta_over_delta_max.expect("simulated") <= 1.0 + 1e-9);
        }
        // Case 0 ignores the bound; case 1A gains more the wider its window.
        assert_eq!(rows[0].analytic, rows[1].analytic);
        assert!(rows[3].analytic > rows[2].analytic && rows[2].analytic > rows[0].analytic);
    }

    #[test]
    fn thresholds_and_a_trajectory_stay_within_the_window() {
        let fading = Nakagami::rayleigh(1.0).expect("valid");
        let scenario = Scenario::thesis(fading, 0.125, 0.125);
        let capacity = Capacity::normalized(&fading);
        let t = scenario
            .threshold_curve(Case::PartialSparse, &capacity)
            .expect("valid")
            .expect("case 1A has thresholds");
        assert_eq!(t.thresholds_db.len(), t.n_max);
        assert!(
            scenario
                .threshold_curve(Case::FullSparse, &capacity)
                .expect("valid")
                .is_none()
        );
        let steps = scenario
            .trajectory(Case::PartialSparse, &capacity, 4.0, 1)
            .expect("valid");
        assert!(!steps.is_empty() && steps.iter().all(|s| s.time_s <= 4.0));
        assert!(steps.iter().all(|s| s.delta_m.abs() <= 0.125 + 1e-9));
    }
}
