//! `camp.stopping`: channel-triggered stopping under a hard tracking bound (chapter 3), as
//! `camp stopping thresholds`, `curve`, `simulate` and `pdf` compute it: the same library
//! calls (`Scenario::threshold_curve`, `Curve::run`, `Scenario::trajectory`), the same
//! numbers.

use std::str::FromStr;

use camp_motion::limits::{MAX_LENGTH_M, MAX_SIMULATION_COST, MAX_SPEED, MAX_TRAJECTORY_SAMPLES};
use camp_motion::stopping::{
    Case, Curve, CurveRow, DENSE_SAMPLE_COST, DenseAnalysis, DenseField, MonteCarlo, Scenario,
    THESIS_BOUNDS, ThresholdCurve,
};
use camp_radio::units::Length;
use camp_radio::{Nakagami, SnrDistribution, units};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;

use crate::args::{self, Channel, LengthArg, above, count, metres};
use crate::errors;

/// The library's parameter names and the arguments that set them; `bound` is the argument the
/// tracking bound came from.
fn names(bound: &'static str) -> [(&'static str, &'static str); 4] {
    [
        ("delta_max", bound),
        ("dense_spacing", "delta"),
        ("samples_per_trial", "samples"),
        ("omega", "omega_db"),
    ]
}

/// A case by its name: 0, 1A, 1B, 2A or 2B.
fn case(text: &str) -> PyResult<Case> {
    Case::from_str(text).map_err(|e| errors::input(format!("case: {e}")))
}

/// Cases given as a list of names or as comma-separated text.
fn cases(given: &Bound<'_, PyAny>) -> PyResult<Vec<Case>> {
    let names: Vec<String> = match given.extract::<String>() {
        Ok(text) => text.split(',').map(|s| s.trim().to_string()).collect(),
        Err(_) => given
            .extract()
            .map_err(|_| errors::input("cases: expected names such as ['0', '1A'] or '0,1A'"))?,
    };
    names.iter().map(|n| case(n)).collect()
}

/// The tracking window's arguments (the CLI's `WindowArgs`).
struct Window {
    delta_max: Option<Length>,
    delta: Option<Length>,
    v_ref: f64,
    v_max: f64,
    lambda: f64,
}

impl Window {
    fn new(
        delta_max: Option<LengthArg>,
        delta: Option<LengthArg>,
        (v_ref, v_max): (f64, f64),
        (frequency_hz, wavelength): (Option<f64>, Option<f64>),
    ) -> PyResult<Self> {
        Ok(Window {
            delta_max: delta_max.map(|l| l.0),
            delta: delta.map(|l| l.0),
            v_ref: above("v_ref", v_ref, 0.0, MAX_SPEED)?,
            v_max: above("v_max", v_max, 0.0, MAX_SPEED)?,
            lambda: args::wavelength(frequency_hz, wavelength)?,
        })
    }

    /// The tracking bound, m [one wavelength].
    fn delta_max(&self) -> PyResult<f64> {
        let bound = self.delta_max.unwrap_or(Length::Wavelengths(1.0));
        metres("delta_max", bound, self.lambda, 0.0, MAX_LENGTH_M)
    }

    /// The scenario over `fading` with bound `delta_max` (m), unchecked.
    fn template(&self, fading: Nakagami, delta_max: f64) -> PyResult<Scenario> {
        let mut scenario = Scenario::thesis(fading, self.lambda, delta_max);
        if let Some(delta) = self.delta {
            let spacing = metres("delta", delta, self.lambda, 0.0, MAX_LENGTH_M)?;
            scenario.dense_spacing = spacing;
            scenario.sparse_spacing = spacing;
        }
        scenario.v_ref = self.v_ref;
        scenario.v_max = self.v_max;
        Ok(scenario)
    }

    /// The scenario of `case` over `fading`, checked.
    fn scenario(&self, case: Case, fading: Nakagami) -> PyResult<Scenario> {
        let scenario = self.template(fading, self.delta_max()?)?;
        scenario
            .validate(case)
            .map_err(|e| args::motion_error(&e, &names("delta_max")))?;
        Ok(scenario)
    }
}

/// `camp stopping thresholds --json`.
#[derive(Serialize)]
struct ThresholdsOut {
    case: Case,
    utility: &'static str,
    #[serde(flatten)]
    curve: ThresholdCurve,
}

/// The stop thresholds gamma_bar(N) of the partially informed strategy (Figs 3.3, 3.5): the
/// dict of `camp stopping thresholds --json` (case, utility, n_max, delta_max_m, spacing_m,
/// wavelength_m, v_ref, v_max, quantum_m, thresholds_db; the last threshold is infinite:
/// None).
///
/// - case: '1A' (independent samples) or '1B' (correlated) ['1A'].
/// - delta_max: tracking bound, m or wavelengths, up to 1 km ['lambda']; delta: sample spacing
///   [lambda/2 sparse, lambda/12 dense]. v_ref: reference speed, m/s, below v_max [0.2];
///   v_max: top speed, m/s, up to 100 [1]. frequency_hz or wavelength: the carrier [2.4 GHz].
/// - omega_db: mean SNR, dB [0]; m: Nakagami m, 0.5 to 100 [1]; utility: 'capacity' or
///   'throughput'; packet_bytes [65], packet_rate [1] and ber_scale [1]: throughput only.
#[pyfunction]
#[pyo3(signature = (
    case = "1A", *, delta_max = None, delta = None, v_ref = 0.2, v_max = 1.0,
    frequency_hz = None, wavelength = None, omega_db = None, m = 1.0, utility = "capacity",
    packet_bytes = None, packet_rate = None, ber_scale = None
))]
#[allow(clippy::too_many_arguments)]
fn thresholds(
    py: Python<'_>,
    case: &str,
    delta_max: Option<LengthArg>,
    delta: Option<LengthArg>,
    v_ref: f64,
    v_max: f64,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
    omega_db: Option<f64>,
    m: f64,
    utility: &str,
    packet_bytes: Option<i64>,
    packet_rate: Option<f64>,
    ber_scale: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let case = match self::case(case)? {
        c @ (Case::PartialSparse | Case::PartialDense) => c,
        other => {
            return Err(errors::input(format!(
                "case {other} has no thresholds; use 1A or 1B"
            )));
        }
    };
    let channel = Channel::new(m, utility, packet_bytes, packet_rate, ber_scale)?;
    let window = Window::new(delta_max, delta, (v_ref, v_max), (frequency_hz, wavelength))?;
    let scenario = window.scenario(case, channel.fading(omega_db.unwrap_or(0.0))?)?;
    let utility = channel.utility(&scenario.fading)?;
    let curve = py
        .detach(|| scenario.threshold_curve(case, &utility))
        .map_err(|e| args::motion_error(&e, &names("delta_max")))?
        .ok_or_else(|| errors::failure("a partially informed case has thresholds"))?;
    errors::to_python(
        py,
        &ThresholdsOut {
            case,
            utility: channel.utility_name(),
            curve,
        },
    )
}

/// `camp stopping curve --json`.
#[derive(Serialize)]
struct CurveOut {
    utility: &'static str,
    omega_db: f64,
    m: f64,
    rows: Vec<CurveRow>,
}

/// Expected utility against the tracking bound for the five cases, analytic and simulated
/// (Figs 3.10, 3.11; against Omega with `omegas_db`, Fig 3.20): the dict of
/// `camp stopping curve --json` ({utility, omega_db, m, rows}); the same seed gives the same
/// simulated numbers. Releases the GIL while it computes.
///
/// - cases: names, a list or comma-separated ['0,1A,1B,2A,2B'].
/// - bounds: tracking bounds, m or wavelengths, instead of delta_max [the thesis' lambda/4 to
///   4 lambda]. The window and channel arguments are `thresholds`'; omegas_db sweeps the mean
///   SNR instead of omega_db.
/// - trials: simulated paths per point, 0 (analysis only) or 2 to 100 000 [200]; samples:
///   points per path, more than warmup + N_max + 1, up to 1e7 [3000]; warmup [400]; seed [1].
///   trials x samples x points may not exceed 6e8, a dense point counting 20 times.
/// - dense_field: 'sos' (sum of sinusoids) or 'markov' (the chain the analysis assumes);
///   dense_analysis: 'thesis' (3.6) or 'exact' (exact for that chain).
#[pyfunction]
#[pyo3(signature = (
    cases = None, *, bounds = None, delta_max = None, delta = None, v_ref = 0.2, v_max = 1.0,
    frequency_hz = None, wavelength = None, omega_db = None, omegas_db = None, m = 1.0,
    utility = "capacity", packet_bytes = None, packet_rate = None, ber_scale = None,
    trials = 200, samples = 3000, warmup = 400, seed = 1, dense_field = "sos",
    dense_analysis = "thesis"
))]
#[allow(clippy::too_many_arguments)]
fn curve(
    py: Python<'_>,
    cases: Option<Bound<'_, PyAny>>,
    bounds: Option<Vec<LengthArg>>,
    delta_max: Option<LengthArg>,
    delta: Option<LengthArg>,
    v_ref: f64,
    v_max: f64,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
    omega_db: Option<f64>,
    omegas_db: Option<Vec<f64>>,
    m: f64,
    utility: &str,
    packet_bytes: Option<i64>,
    packet_rate: Option<f64>,
    ber_scale: Option<f64>,
    trials: i64,
    samples: i64,
    warmup: i64,
    seed: u64,
    dense_field: &str,
    dense_analysis: &str,
) -> PyResult<Py<PyAny>> {
    let cases = match &cases {
        Some(given) => self::cases(given)?,
        None => Case::ALL.to_vec(),
    };
    let channel = Channel::new(m, utility, packet_bytes, packet_rate, ber_scale)?;
    let window = Window::new(delta_max, delta, (v_ref, v_max), (frequency_hz, wavelength))?;
    let (bounds, bound_name) = bounds_m(&window, bounds)?;
    let omegas = sweep(omega_db, omegas_db)?;
    let channels = omegas
        .iter()
        .map(|&o| {
            let fading = channel.fading(o)?;
            Ok((o, fading, channel.utility(&fading)?))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let trials = count("trials", trials, 0..=100_000)?;
    let mut scenario = window.template(channels[0].1, bounds[0])?;
    scenario.dense_field = match dense_field {
        "sos" => DenseField::SumOfSinusoids,
        "markov" => DenseField::MarkovChain,
        other => {
            return Err(errors::input(format!(
                "dense_field: expected 'sos' or 'markov', got {other:?}"
            )));
        }
    };
    scenario.dense_analysis = match dense_analysis {
        "thesis" => DenseAnalysis::Thesis,
        "exact" => DenseAnalysis::ExactChain,
        other => {
            return Err(errors::input(format!(
                "dense_analysis: expected 'thesis' or 'exact', got {other:?}"
            )));
        }
    };
    let mc = MonteCarlo {
        trials,
        samples_per_trial: count("samples", samples, 1..=10_000_000)?,
        warmup: count("warmup", warmup, 0..=10_000_000)?,
        seed,
    };
    let experiment = Curve {
        cases,
        bounds_m: bounds,
        channels,
        scenario,
        monte_carlo: (trials > 0).then_some(mc),
    };
    check_cost(&experiment, &mc)?;
    let rows = py
        .detach(|| experiment.run(|_, _, _| {}))
        .map_err(|e| args::motion_error(&e, &names(bound_name)))?;
    let out = CurveOut {
        utility: channel.utility_name(),
        omega_db: omega_db.unwrap_or(0.0),
        m,
        rows,
    };
    errors::to_python(py, &out)
}

/// The bounds of `curve`, m, and the argument they came from.
fn bounds_m(window: &Window, bounds: Option<Vec<LengthArg>>) -> PyResult<(Vec<f64>, &'static str)> {
    match (bounds, window.delta_max) {
        (Some(_), Some(_)) => Err(errors::input(
            "bounds and delta_max both set the tracking bound: give one",
        )),
        (None, Some(_)) => Ok((vec![window.delta_max()?], "delta_max")),
        (given, None) => {
            let given: Vec<Length> = match given {
                Some(b) if !b.is_empty() => b.iter().map(|l| l.0).collect(),
                Some(_) => return Err(errors::input("bounds: give at least one bound")),
                None => THESIS_BOUNDS.map(Length::Wavelengths).to_vec(),
            };
            let metres = given
                .iter()
                .map(|&b| metres("bounds", b, window.lambda, 0.0, MAX_LENGTH_M))
                .collect::<PyResult<Vec<_>>>()?;
            Ok((metres, "bounds"))
        }
    }
}

/// The mean SNRs: the sweep, or omega_db, or 0 dB.
fn sweep(omega_db: Option<f64>, omegas_db: Option<Vec<f64>>) -> PyResult<Vec<f64>> {
    match (omega_db, omegas_db) {
        (Some(_), Some(_)) => Err(errors::input(
            "omegas_db sweeps the mean SNR instead of omega_db: give one",
        )),
        (_, Some(v)) if v.is_empty() => Err(errors::input("omegas_db: give at least one value")),
        (_, Some(v)) => Ok(v),
        (Some(o), None) => Ok(vec![o]),
        (None, None) => Ok(vec![0.0]),
    }
}

/// Refuses a simulation of more than [`MAX_SIMULATION_COST`] samples' work.
fn check_cost<U: camp_radio::utility::Utility + Sync>(
    experiment: &Curve<U>,
    mc: &MonteCarlo,
) -> PyResult<()> {
    let cost = experiment.simulation_cost();
    if cost > MAX_SIMULATION_COST {
        let (points, dense) = experiment.points();
        return Err(errors::input(format!(
            "trials {} x samples {} over {} sparse and {dense} dense points (cases x bounds x \
             Omegas; a dense sample costs {DENSE_SAMPLE_COST} sparse ones) is {cost:.3e} \
             samples' work, more than {MAX_SIMULATION_COST:e}",
            mc.trials,
            mc.samples_per_trial,
            points - dense
        )));
    }
    Ok(())
}

/// One simulated trajectory (Fig 3.9), as `camp stopping simulate` writes it: a dict of arrays
/// `time_s`, `position_m`, `delta_m`, `snr_db` and `stand` (bool), one entry per decision.
///
/// case: '0', '1A', '1B', '2A' or '2B' ['1A']; duration: s, up to 1e4 (and at most 2e6
/// samples along it) [8]; seed: of the field [1]. The window and channel arguments are
/// `thresholds`'.
#[pyfunction]
#[pyo3(signature = (
    case = "1A", *, duration = 8.0, seed = 1, delta_max = None, delta = None, v_ref = 0.2,
    v_max = 1.0, frequency_hz = None, wavelength = None, omega_db = None, m = 1.0,
    utility = "capacity", packet_bytes = None, packet_rate = None, ber_scale = None
))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    case: &str,
    duration: f64,
    seed: u64,
    delta_max: Option<LengthArg>,
    delta: Option<LengthArg>,
    v_ref: f64,
    v_max: f64,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
    omega_db: Option<f64>,
    m: f64,
    utility: &str,
    packet_bytes: Option<i64>,
    packet_rate: Option<f64>,
    ber_scale: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let case = self::case(case)?;
    let duration = above("duration", duration, 0.0, 1e4)?;
    let channel = Channel::new(m, utility, packet_bytes, packet_rate, ber_scale)?;
    let window = Window::new(delta_max, delta, (v_ref, v_max), (frequency_hz, wavelength))?;
    let scenario = window.scenario(case, channel.fading(omega_db.unwrap_or(0.0))?)?;
    let utility = channel.utility(&scenario.fading)?;
    let named = |e: camp_motion::MotionError| args::motion_error(&e, &names("delta_max"));
    let count = scenario.trajectory_samples(case, duration).map_err(named)?;
    if count > MAX_TRAJECTORY_SAMPLES {
        return Err(errors::input(format!(
            "duration {duration} s at v_ref {} m/s past samples {:.3e} m apart (delta) needs \
             {count:.3e} samples, more than {MAX_TRAJECTORY_SAMPLES:e}",
            scenario.v_ref,
            scenario.spacing(case)
        )));
    }
    let steps = py
        .detach(|| scenario.trajectory(case, &utility, duration, seed))
        .map_err(named)?;
    let column = |f: &dyn Fn(&camp_motion::stopping::Step) -> f64| -> Vec<f64> {
        steps.iter().map(f).collect()
    };
    let out = PyDict::new(py);
    out.set_item("time_s", column(&|s| s.time_s).into_pyarray(py))?;
    out.set_item("position_m", column(&|s| s.position_m).into_pyarray(py))?;
    out.set_item("delta_m", column(&|s| s.delta_m).into_pyarray(py))?;
    out.set_item("snr_db", column(&|s| units::to_db(s.snr)).into_pyarray(py))?;
    let stand: Vec<bool> = steps.iter().map(|s| s.stand).collect();
    out.set_item("stand", stand.into_pyarray(py))?;
    Ok(out)
}

/// The density of the SNR the robot experiences over time under `case` (Figs 3.7, 3.8), at
/// linear SNRs `snr` (a number or an array): a column of `camp stopping pdf`. The window and
/// channel arguments are `thresholds'`.
#[pyfunction]
#[pyo3(signature = (
    snr, *, case = "1A", delta_max = None, delta = None, v_ref = 0.2, v_max = 1.0,
    frequency_hz = None, wavelength = None, omega_db = None, m = 1.0, utility = "capacity",
    packet_bytes = None, packet_rate = None, ber_scale = None
))]
#[allow(clippy::too_many_arguments)]
fn pdf(
    py: Python<'_>,
    snr: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    case: &str,
    delta_max: Option<LengthArg>,
    delta: Option<LengthArg>,
    v_ref: f64,
    v_max: f64,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
    omega_db: Option<f64>,
    m: f64,
    utility: &str,
    packet_bytes: Option<i64>,
    packet_rate: Option<f64>,
    ber_scale: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let case = self::case(case)?;
    let channel = Channel::new(m, utility, packet_bytes, packet_rate, ber_scale)?;
    let window = Window::new(delta_max, delta, (v_ref, v_max), (frequency_hz, wavelength))?;
    let scenario = window.scenario(case, channel.fading(omega_db.unwrap_or(0.0))?)?;
    let utility = channel.utility(&scenario.fading)?;
    let density = py
        .detach(|| scenario.resulting_snr(case, &utility))
        .map_err(|e| args::motion_error(&e, &names("delta_max")))?;
    Ok(crate::radio::map_array(py, snr, move |g| density.pdf(g)))
}

/// Adds `camp.stopping`'s functions to `m`.
pub fn fill(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(thresholds, m)?)?;
    m.add_function(wrap_pyfunction!(curve, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(pdf, m)?)?;
    Ok(())
}
