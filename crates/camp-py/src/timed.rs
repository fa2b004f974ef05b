//! `camp.timed`: time-triggered stopping with a tracking loop (chapter 4), as `camp timed
//! policy`, `table` and `step` compute it: `PolicyComparison`, `Table` and
//! `ClosedLoop::run_seeded`, the same numbers for the same seeds.

use camp_motion::limits::{
    MAX_DISTANCE_M, MAX_SIGMA2, MAX_SPEED, MAX_START_M, MAX_TABLE_SAMPLES, MAX_TAU_S,
};
use camp_motion::timed::{
    ClosedLoop, LoopSettings, MAX_ESTIMATOR_WINDOW, PolicyComparison, StopBudget, THESIS_OMEGAS_DB,
    Table,
};
use camp_radio::units;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{self, Channel, above, count, open, real};
use crate::errors;

/// The library's parameter names and the arguments that set them; `pole` is the argument the
/// closed-loop pole came from.
fn names(pole: &'static str) -> [(&'static str, &'static str); 4] {
    [
        ("a", pole),
        ("M_E", "estimator_window"),
        ("estimator_spacing", "wavelength"),
        ("omega", "omega_db"),
    ]
}

/// The stop budget, checked as the CLI's flags.
fn budget(tau_d: f64, sigma2: f64) -> PyResult<StopBudget> {
    above("tau_d", tau_d, 0.0, MAX_TAU_S)?;
    above("sigma2", sigma2, 0.0, MAX_SIGMA2)?;
    StopBudget::new(tau_d, sigma2).map_err(|e| args::motion_error(&e, &names("a")))
}

/// The mean SNRs: the sweep, or omega_db, or `default`.
fn omegas(
    omega_db: Option<f64>,
    omegas_db: Option<Vec<f64>>,
    default: &[f64],
) -> PyResult<Vec<f64>> {
    match (omega_db, omegas_db) {
        (Some(_), Some(_)) => Err(errors::input(
            "omegas_db sweeps the mean SNR instead of omega_db: give one",
        )),
        (_, Some(v)) if v.is_empty() => Err(errors::input("omegas_db: give at least one value")),
        (_, Some(v)) => Ok(v),
        (Some(o), None) => Ok(vec![o]),
        (None, None) => Ok(default.to_vec()),
    }
}

/// The stop-length policies against driving at constant speed (Figs 4.2, 4.3): the optimal
/// one (the 1 dB quantized QCQP, solved by Clarabel), its KKT solution, the continuous optimum
/// and the threshold policy. The dict of `camp timed policy --json`: one mean SNR's comparison,
/// or {"rows": [...]} for a sweep (`qcqp_solve_s` is a wall-clock time). Releases the GIL.
///
/// - omega_db: mean SNR, dB [0], or omegas_db: a sweep. m: Nakagami m, 0.5 to 100 [1].
/// - utility: 'capacity' or 'throughput' (packet_bytes [65], packet_rate [1], ber_scale [1]).
/// - tau_d: drive time between stops, s, up to 1e4 [5]; sigma2: the largest stop-length
///   variance, s^2, up to 1e8 [75].
#[pyfunction]
#[pyo3(signature = (
    *, omega_db = None, omegas_db = None, m = 1.0, utility = "capacity", packet_bytes = None,
    packet_rate = None, ber_scale = None, tau_d = 5.0, sigma2 = 75.0
))]
#[allow(clippy::too_many_arguments)]
fn policy(
    py: Python<'_>,
    omega_db: Option<f64>,
    omegas_db: Option<Vec<f64>>,
    m: f64,
    utility: &str,
    packet_bytes: Option<i64>,
    packet_rate: Option<f64>,
    ber_scale: Option<f64>,
    tau_d: f64,
    sigma2: f64,
) -> PyResult<Py<PyAny>> {
    let channel = Channel::new(m, utility, packet_bytes, packet_rate, ber_scale)?;
    let budget = budget(tau_d, sigma2)?;
    let channels = omegas(omega_db, omegas_db, &[0.0])?
        .into_iter()
        .map(|o| {
            let fading = channel.fading(o)?;
            Ok((o, fading, channel.utility(&fading)?))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let rows = py
        .detach(|| {
            channels
                .iter()
                .map(|(o, fading, utility)| PolicyComparison::new(*o, fading, utility, &budget))
                .collect::<Result<Vec<_>, _>>()
        })
        .map_err(|e| args::motion_error(&e, &names("a")))?;
    match rows.as_slice() {
        [one] => errors::to_python(py, one),
        _ => errors::to_python(py, &serde_json::json!({ "rows": rows })),
    }
}

/// The loop's arguments shared by `table` and `step` (the CLI's `LoopArgs`).
struct Loop {
    settings: LoopSettings,
    seed: u64,
}

impl Loop {
    #[allow(clippy::too_many_arguments)]
    fn new(
        v_ref: f64,
        v_d: f64,
        estimator_window: i64,
        detection_db: Option<f64>,
        initial_offset_db: f64,
        seed: u64,
        frequency_hz: Option<f64>,
        wavelength: Option<f64>,
    ) -> PyResult<Self> {
        Ok(Loop {
            settings: LoopSettings {
                v_ref: above("v_ref", v_ref, 0.0, MAX_SPEED)?,
                v_drive: above("v_d", v_d, 0.0, MAX_SPEED)?,
                estimator_window: count(
                    "estimator_window",
                    estimator_window,
                    1..=MAX_ESTIMATOR_WINDOW,
                )?,
                estimator_spacing: args::wavelength(frequency_hz, wavelength)? / 2.0,
                detection_snr: args::level("detection_db", detection_db)?.map(units::from_db),
                initial_offset_db: real(
                    "initial_offset_db",
                    initial_offset_db,
                    -args::MAX_DB,
                    args::MAX_DB,
                )?,
            },
            seed,
        })
    }

    /// The closed loop with pole `a`, given by the argument `pole`.
    fn closed_loop(&self, budget: StopBudget, a: f64, pole: &'static str) -> PyResult<ClosedLoop> {
        open(pole, a, 0.0, 1.0)?;
        ClosedLoop::new(budget, a, &self.settings).map_err(|e| args::motion_error(&e, &names(pole)))
    }
}

/// The closed-loop trade-off of Table 4.1: RMS position error and throughput improvement over
/// driving for closed-loop poles, over `distance` m runs, beside the open-loop row (4.2). The
/// dict of `camp timed table --json` (improvements keyed by the mean SNR as written, e.g.
/// "3"); the same seed gives the same numbers. Releases the GIL.
///
/// - poles: closed-loop poles, each in (0, 1) [0.99, 0.95, 0.9, 0.8, 0.5].
/// - omegas_db: mean SNRs, dB [0, 3, 6, 10], or omega_db for one. m, utility and the packet
///   arguments as `policy`'s.
/// - distance: each run, m, up to 1e5 (at most 5e6 field samples in all) [5000].
/// - v_ref: reference speed, m/s, below v_d [0.1]; v_d: driving speed [0.2];
///   estimator_window: M_E samples, taken every half wavelength, up to 10 000 [100];
///   detection_db: detection threshold, dB of SNR [none lost]; initial_offset_db: u[0] [0];
///   seed [1]; frequency_hz or wavelength: the carrier [2.4 GHz].
/// - tau_d: drive time, s [5]; sigma2: stop-length variance, s^2 [75].
#[pyfunction]
#[pyo3(signature = (
    *, poles = vec![0.99, 0.95, 0.9, 0.8, 0.5], omegas_db = None, distance = 5000.0,
    omega_db = None, m = 1.0, utility = "capacity", packet_bytes = None, packet_rate = None,
    ber_scale = None, v_ref = 0.1, v_d = 0.2, estimator_window = 100, detection_db = None,
    initial_offset_db = 0.0, seed = 1, frequency_hz = None, wavelength = None, tau_d = 5.0,
    sigma2 = 75.0
))]
#[allow(clippy::too_many_arguments)]
#[pyo3(
    text_signature = "(*, poles=(0.99, 0.95, 0.9, 0.8, 0.5), omegas_db=None, distance=5000.0, \
    omega_db=None, m=1.0, utility='capacity', packet_bytes=None, packet_rate=None, \
    ber_scale=None, v_ref=0.1, v_d=0.2, estimator_window=100, detection_db=None, \
    initial_offset_db=0.0, seed=1, frequency_hz=None, wavelength=None, tau_d=5.0, \
    sigma2=75.0)"
)]
fn table(
    py: Python<'_>,
    poles: Vec<f64>,
    omegas_db: Option<Vec<f64>>,
    distance: f64,
    omega_db: Option<f64>,
    m: f64,
    utility: &str,
    packet_bytes: Option<i64>,
    packet_rate: Option<f64>,
    ber_scale: Option<f64>,
    v_ref: f64,
    v_d: f64,
    estimator_window: i64,
    detection_db: Option<f64>,
    initial_offset_db: f64,
    seed: u64,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
    tau_d: f64,
    sigma2: f64,
) -> PyResult<Py<PyAny>> {
    let channel = Channel::new(m, utility, packet_bytes, packet_rate, ber_scale)?;
    let omegas = omegas(omega_db, omegas_db, &THESIS_OMEGAS_DB)?;
    let distance = above("distance", distance, 0.0, MAX_DISTANCE_M)?;
    let run = Loop::new(
        v_ref,
        v_d,
        estimator_window,
        detection_db,
        initial_offset_db,
        seed,
        frequency_hz,
        wavelength,
    )?;
    let budget = budget(tau_d, sigma2)?;
    if poles.is_empty() {
        return Err(errors::input("poles: give at least one pole"));
    }
    let loops = poles
        .iter()
        .map(|&a| run.closed_loop(budget, a, "poles"))
        .collect::<PyResult<Vec<_>>>()?;
    let channels = omegas
        .iter()
        .map(|&o| {
            let fading = channel.fading(o)?;
            Ok((o, fading, channel.utility(&fading)?))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let experiment = Table {
        budget,
        loops,
        channels,
        distance_m: distance,
        seed: run.seed,
    };
    let samples = experiment.samples();
    if samples > MAX_TABLE_SAMPLES {
        return Err(errors::input(format!(
            "distance {distance} m for {} poles x {} Omegas draws {samples:.3e} field samples \
             (one every lambda/2 = {:.4} m driven), more than {MAX_TABLE_SAMPLES:e}",
            experiment.loops.len(),
            omegas.len(),
            run.settings.estimator_spacing
        )));
    }
    let out = py
        .detach(|| experiment.run())
        .map_err(|e| args::motion_error(&e, &names("a")))?;
    errors::to_python(py, &out)
}

/// A step response of the tracking loop (Figs 4.11, 4.13), as `camp timed step` writes it:
/// the robot starts `start` m from its reference and drives `distance` m; a dict of arrays
/// with one entry per cycle: `time_s`, `delta_m`, `offset_db`, `snr_db`, `threshold_db`,
/// `stand_s`.
///
/// - a: closed-loop pole in (0, 1) [0.9]; start: m from the reference, within +-1e6 [-30];
///   distance: m, up to 1e5 [300]; tau_d [3 s]; sigma2 [27 s^2, alpha = 4].
/// - The channel and loop arguments are `table`'s.
#[pyfunction]
#[pyo3(signature = (
    *, a = 0.9, start = -30.0, distance = 300.0, tau_d = 3.0, sigma2 = 27.0, omega_db = None,
    m = 1.0, utility = "capacity", packet_bytes = None, packet_rate = None, ber_scale = None,
    v_ref = 0.1, v_d = 0.2, estimator_window = 100, detection_db = None,
    initial_offset_db = 0.0, seed = 1, frequency_hz = None, wavelength = None
))]
#[allow(clippy::too_many_arguments)]
#[pyo3(
    text_signature = "(*, a=0.9, start=-30.0, distance=300.0, tau_d=3.0, sigma2=27.0, omega_db=None, \
    m=1.0, utility='capacity', packet_bytes=None, packet_rate=None, ber_scale=None, \
    v_ref=0.1, v_d=0.2, estimator_window=100, detection_db=None, \
    initial_offset_db=0.0, seed=1, frequency_hz=None, wavelength=None)"
)]
fn step<'py>(
    py: Python<'py>,
    a: f64,
    start: f64,
    distance: f64,
    tau_d: f64,
    sigma2: f64,
    omega_db: Option<f64>,
    m: f64,
    utility: &str,
    packet_bytes: Option<i64>,
    packet_rate: Option<f64>,
    ber_scale: Option<f64>,
    v_ref: f64,
    v_d: f64,
    estimator_window: i64,
    detection_db: Option<f64>,
    initial_offset_db: f64,
    seed: u64,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let start = real("start", start, -MAX_START_M, MAX_START_M)?;
    let distance = above("distance", distance, 0.0, MAX_DISTANCE_M)?;
    let run = Loop::new(
        v_ref,
        v_d,
        estimator_window,
        detection_db,
        initial_offset_db,
        seed,
        frequency_hz,
        wavelength,
    )?;
    let closed = run.closed_loop(budget(tau_d, sigma2)?, a, "a")?;
    let channel = Channel::new(m, utility, packet_bytes, packet_rate, ber_scale)?;
    let fading = channel.fading(omega_db.unwrap_or(0.0))?;
    let utility = channel.utility(&fading)?;
    let done = py
        .detach(|| closed.run_seeded(fading, &utility, distance, start, true, run.seed))
        .map_err(|e| args::motion_error(&e, &names("a")))?;
    let column = |f: &dyn Fn(&camp_motion::timed::Cycle) -> f64| -> Vec<f64> {
        done.trace.iter().map(f).collect()
    };
    let out = PyDict::new(py);
    out.set_item("time_s", column(&|c| c.time_s).into_pyarray(py))?;
    out.set_item("delta_m", column(&|c| c.delta_m).into_pyarray(py))?;
    out.set_item("offset_db", column(&|c| c.offset_db).into_pyarray(py))?;
    out.set_item("snr_db", column(&|c| c.snr_db).into_pyarray(py))?;
    out.set_item("threshold_db", column(&|c| c.threshold_db).into_pyarray(py))?;
    out.set_item("stand_s", column(&|c| c.stand_s).into_pyarray(py))?;
    Ok(out)
}

/// Adds `camp.timed`'s functions to `m`.
pub fn fill(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(policy, m)?)?;
    m.add_function(wrap_pyfunction!(table, m)?)?;
    m.add_function(wrap_pyfunction!(step, m)?)?;
    Ok(())
}
