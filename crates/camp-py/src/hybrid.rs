//! `camp.hybrid`: state-triggered stopping by hybrid optimal control and relaxed dynamic
//! programming (chapter 5), as `camp hybrid solve`, `simulate` and `spread` compute it:
//! `Solve::run`, `Run::run` and `Spread::run`, the same numbers and the same controller files.

use std::sync::OnceLock;

use camp_motion::MotionError;
use camp_motion::hybrid::{
    BufferRobot, Controller as Table, Impulse, Mode, Problem, PruneMethod, Pruning, Relaxation,
    RelaxedDp, Rule, Run, Simulation, Solve, Spread, State,
};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{self, above, count, open, real};
use crate::errors;

/// The library's parameter names and the arguments that set them.
const NAMES: [(&str, &str); 3] = [("Q", "q"), ("R", "r"), ("alpha_hi", "alpha")];

fn named(e: &MotionError) -> PyErr {
    args::motion_error(e, &NAMES)
}

/// A rule by its name.
fn rule(text: &str) -> PyResult<Rule> {
    match text {
        "lookahead" => Ok(Rule::Lookahead),
        "sequence" => Ok(Rule::Sequence),
        "thesis" => Ok(Rule::Thesis),
        other => Err(errors::input(format!(
            "rule: expected 'lookahead', 'sequence' or 'thesis', got {other:?}"
        ))),
    }
}

/// How a rule is written in camp's JSON.
fn rule_name(rule: Rule) -> &'static str {
    match rule {
        Rule::Lookahead => "lookahead",
        Rule::Sequence => "sequence",
        Rule::Thesis => "thesis",
    }
}

/// The state-triggered controller of Section 5.2: the lookup table relaxed DP leaves
/// (matrices, first modes, gains) and the rule that reads it. Made by `camp.hybrid.solve`, or
/// read from a file `camp hybrid solve -o` wrote (`Controller.load`); `to_json()` writes that
/// file's text.
#[pyclass(module = "camp.hybrid", frozen)]
#[derive(Clone)]
pub struct Controller {
    inner: Table,
}

#[pymethods]
impl Controller {
    /// The controller in the file `path` (JSON from `camp hybrid solve -o`), checked.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Self> {
        let shown = path.display();
        let text = std::fs::read_to_string(&path)
            .map_err(|e| errors::input(format!("{shown}: cannot read: {e}")))?;
        serde_json::from_str(&text)
            .map(|inner| Controller { inner })
            .map_err(|e| errors::input(format!("{shown}: not a camp controller: {e}")))
    }

    /// The controller in JSON text, checked.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        serde_json::from_str(text)
            .map(|inner| Controller { inner })
            .map_err(|e| errors::input(format!("not a camp controller: {e}")))
    }

    /// The controller as the JSON `camp hybrid solve -o` writes.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string_pretty(&self.inner).map_err(errors::failure)
    }

    /// Writes `to_json()` to the file `path`.
    fn save(&self, path: std::path::PathBuf) -> PyResult<()> {
        std::fs::write(&path, self.to_json()?)
            .map_err(|e| errors::input(format!("{}: cannot write: {e}", path.display())))
    }

    /// The iterations of relaxed DP behind the table.
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.iterations()
    }

    /// The matrices in the table.
    #[getter]
    fn candidates(&self) -> usize {
        self.inner.candidates().len()
    }

    /// How the table is read: 'lookahead', 'sequence' or 'thesis'.
    #[getter]
    fn rule(&self) -> &'static str {
        rule_name(self.inner.rule())
    }

    /// The same table read by `rule`.
    fn with_rule(&self, rule: &str) -> PyResult<Self> {
        Ok(Controller {
            inner: self.inner.clone().with_rule(self::rule(rule)?),
        })
    }

    /// The mode ('stand' or 'drive') and acceleration u (m/s^2) at the state (Delta m, v m/s,
    /// Delta_I m s, buffer z).
    #[pyo3(signature = (delta, v = 0.0, delta_integral = 0.0, buffer = 0.0))]
    fn decide(&self, delta: f64, v: f64, delta_integral: f64, buffer: f64) -> (&'static str, f64) {
        let d = self
            .inner
            .decide(&State::from([delta, v, delta_integral, buffer, 1.0]));
        (mode_name(d.mode), d.u)
    }

    /// The approximate cost-to-go V(x) = min_P x' P x at the state.
    #[pyo3(signature = (delta, v = 0.0, delta_integral = 0.0, buffer = 0.0))]
    fn value(&self, delta: f64, v: f64, delta_integral: f64, buffer: f64) -> f64 {
        self.inner
            .value(&State::from([delta, v, delta_integral, buffer, 1.0]))
    }

    fn __repr__(&self) -> String {
        format!(
            "Controller(iterations={}, candidates={}, rule='{}')",
            self.inner.iterations(),
            self.inner.candidates().len(),
            self.rule()
        )
    }
}

fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Stand => "stand",
        Mode::Drive => "drive",
    }
}

/// The model and cost (the CLI's `ModelArgs`), checked.
#[allow(clippy::too_many_arguments)]
fn problem(
    k_v: f64,
    v_ref: f64,
    inflow: f64,
    stand_throughput: f64,
    drive_throughput: f64,
    tau: f64,
    q: &[f64],
    r: f64,
    eta: f64,
) -> PyResult<Problem> {
    above("k_v", k_v, 0.0, BufferRobot::MAX_BRAKING)?;
    above("v_ref", v_ref, 0.0, BufferRobot::MAX_RATE)?;
    real("inflow", inflow, 0.0, BufferRobot::MAX_RATE)?;
    real(
        "stand_throughput",
        stand_throughput,
        0.0,
        BufferRobot::MAX_RATE,
    )?;
    real(
        "drive_throughput",
        drive_throughput,
        0.0,
        BufferRobot::MAX_RATE,
    )?;
    above("tau", tau, 0.0, Problem::MAX_TAU_S)?;
    for &w in q {
        real("q", w, 0.0, 1e12)?;
    }
    above("r", r, 0.0, 1e12)?;
    open("eta", eta, 0.0, 1.0)?;
    // Outside U_bar < R_in < U_hat there is no trade-off (L1323-1325).
    if !(drive_throughput < inflow && inflow < stand_throughput) {
        return Err(errors::input(format!(
            "inflow must lie strictly between drive_throughput and stand_throughput \
             (U_bar < R_in < U_hat), got {drive_throughput} < {inflow} < {stand_throughput}"
        )));
    }
    let robot = BufferRobot::new(k_v, v_ref, inflow, stand_throughput, drive_throughput)
        .map_err(|e| named(&e))?;
    let q: [f64; 5] = q.try_into().map_err(|_| {
        errors::input(format!(
            "q needs 5 weights (Delta, v, Delta_I, z, 1), got {}",
            q.len()
        ))
    })?;
    Problem::new(robot, tau, q, r, eta).map_err(|e| named(&e))
}

/// The relaxed DP of `problem` (the CLI's `SolverArgs`), checked.
fn relaxed_dp(
    problem: Problem,
    alpha: f64,
    alpha_lo: Option<f64>,
    tolerance: f64,
    method: &str,
) -> PyResult<RelaxedDp> {
    above("alpha", alpha, 1.0, 1e3)?;
    if let Some(lo) = alpha_lo {
        open("alpha_lo", lo, 0.0, 1.0)?;
    }
    real("tolerance", tolerance, 0.0, 0.1)?;
    let method = match method {
        "cutting_planes" => PruneMethod::CuttingPlanes,
        "sdp" => {
            return Err(errors::input(
                "method='sdp' needs camp built with camp-motion's `sdp` feature (and \
                 libopenblas-dev); this one decides by cutting planes",
            ));
        }
        other => {
            return Err(errors::input(format!(
                "method: expected 'cutting_planes' or 'sdp', got {other:?}"
            )));
        }
    };
    let relaxation =
        Relaxation::new(alpha_lo.unwrap_or(1.0 / alpha), alpha).map_err(|e| named(&e))?;
    let pruning = Pruning {
        method,
        tolerance,
        ..Pruning::default()
    };
    RelaxedDp::new(problem, relaxation, pruning).map_err(|e| named(&e))
}

/// Why no table shipped.
fn unshipped() -> PyErr {
    errors::failure(
        "no iteration gave a controller that settles into a regular stop-and-go cycle; try \
         another tolerance, rule or more iterations",
    )
}

/// Relaxed dynamic programming (Algorithm 5.1): the dict of `camp hybrid solve --json`
/// (iterations, shipped_iteration, candidates, sizes N_k per iteration (Fig 5.2),
/// stopped_growing_at, undecided_tests, relaxation_check (5.5) at sampled states, the shipped
/// table's closed-loop health, elapsed_s) with one more entry, "controller": the shipped
/// :class:`Controller`. Releases the GIL; the thesis' 100 iterations take seconds.
///
/// The model and cost default to the thesis' (L1483): k_v [100 1/s], v_ref [1 m/s], inflow
/// R_in [2], stand_throughput U_hat [3], drive_throughput U_bar [1] (U_bar < R_in < U_hat),
/// tau [0.1 s], q: the diagonal of Q over (Delta, v, Delta_I, z, 1) [1, 0, 1, 5, 0], r [1],
/// eta in (0, 1) [0.9]. The solver: alpha = alpha_hi > 1 [2], alpha_lo in (0, 1) [1/alpha],
/// iterations 1 to 10 000 [100], tolerance of the pruning test, 0 to 0.1 [1e-9], method
/// ['cutting_planes'], rule: how the controller reads its table ('lookahead', 'sequence',
/// 'thesis') ['lookahead']. check_states: states sampled for (5.5), 1 to 100 000 [2000];
/// seed of those states [1].
#[pyfunction]
#[pyo3(signature = (
    *, k_v = 100.0, v_ref = 1.0, inflow = 2.0, stand_throughput = 3.0, drive_throughput = 1.0,
    tau = 0.1, q = vec![1.0, 0.0, 1.0, 5.0, 0.0], r = 1.0, eta = 0.9, alpha = 2.0,
    alpha_lo = None, iterations = 100, tolerance = 1e-9, method = "cutting_planes",
    rule = "lookahead", check_states = 2000, seed = 1
))]
#[allow(clippy::too_many_arguments)]
#[pyo3(
    text_signature = "(*, k_v=100.0, v_ref=1.0, inflow=2.0, stand_throughput=3.0, drive_throughput=1.0, \
    tau=0.1, q=(1.0, 0.0, 1.0, 5.0, 0.0), r=1.0, eta=0.9, alpha=2.0, alpha_lo=None, \
    iterations=100, tolerance=1e-9, method='cutting_planes', rule='lookahead', \
    check_states=2000, seed=1)"
)]
fn solve<'py>(
    py: Python<'py>,
    k_v: f64,
    v_ref: f64,
    inflow: f64,
    stand_throughput: f64,
    drive_throughput: f64,
    tau: f64,
    q: Vec<f64>,
    r: f64,
    eta: f64,
    alpha: f64,
    alpha_lo: Option<f64>,
    iterations: i64,
    tolerance: f64,
    method: &str,
    rule: &str,
    check_states: i64,
    seed: u64,
) -> PyResult<Bound<'py, PyAny>> {
    let problem = problem(
        k_v,
        v_ref,
        inflow,
        stand_throughput,
        drive_throughput,
        tau,
        &q,
        r,
        eta,
    )?;
    let solve = Solve {
        dp: relaxed_dp(problem, alpha, alpha_lo, tolerance, method)?,
        iterations: count("iterations", iterations, 1..=10_000)?,
        rule: self::rule(rule)?,
        check_states: count("check_states", check_states, 1..=100_000)?,
        seed,
    };
    let solved = py
        .detach(|| solve.run(|_, _| {}))
        .map_err(|e| named(&e))?
        .ok_or_else(unshipped)?;
    let out = errors::to_python(py, &solved.report)?.into_bound(py);
    let controller = Bound::new(
        py,
        Controller {
            inner: solved.controller,
        },
    )?;
    out.set_item("controller", controller)?;
    Ok(out)
}

/// The controller `camp hybrid simulate` runs without `--controller`: `solve()`'s with its
/// defaults, solved once per process.
fn default_controller(py: Python<'_>) -> PyResult<Table> {
    static DEFAULT: OnceLock<Table> = OnceLock::new();
    if let Some(c) = DEFAULT.get() {
        return Ok(c.clone());
    }
    let problem = problem(
        BufferRobot::THESIS_BRAKING,
        1.0,
        BufferRobot::THESIS_INFLOW,
        BufferRobot::THESIS_STAND_THROUGHPUT,
        BufferRobot::THESIS_DRIVE_THROUGHPUT,
        Problem::THESIS_TAU_S,
        &Problem::THESIS_Q,
        Problem::THESIS_R,
        Problem::THESIS_ETA,
    )?;
    let dp = relaxed_dp(problem, 2.0, None, 1e-9, "cutting_planes")?;
    let shipped = py.detach(|| {
        let (tables, _) = dp.tables(100, |_, _| {});
        dp.ship(Rule::Lookahead, &tables)
    });
    let (controller, _) = shipped.map_err(|e| named(&e))?.ok_or_else(unshipped)?;
    Ok(DEFAULT.get_or_init(|| controller).clone())
}

/// Impulses given as (time, data) pairs or as the CLI's 'TIME:DATA' text.
fn impulses(given: &[Bound<'_, PyAny>]) -> PyResult<Vec<Impulse>> {
    given
        .iter()
        .map(|item| {
            let (t, d) = match item.extract::<String>() {
                Ok(text) => {
                    let (t, d) = text.split_once(':').ok_or_else(|| {
                        errors::input(format!("impulse: expected TIME:DATA, got '{text}'"))
                    })?;
                    let number = |s: &str| {
                        s.trim().parse::<f64>().map_err(|_| {
                            errors::input(format!("impulse: in '{text}': '{s}' is not a number"))
                        })
                    };
                    (number(t)?, number(d)?)
                }
                Err(_) => item.extract::<(f64, f64)>().map_err(|_| {
                    errors::input("impulse: expected (time, data) pairs or 'TIME:DATA' text")
                })?,
            };
            Ok(Impulse {
                time_s: real("impulse time", t, 0.0, 1e5)?,
                data: real("impulse data", d, -1e6, 1e6)?,
            })
        })
        .collect()
}

/// Simulates a controller (Figs 5.4-5.6): the limit cycle and impulses of data, noisy stand
/// throughput. The dict of `camp hybrid simulate --json` (period_s, stop_fraction, cycles,
/// period_range_s, max_abs_delta_m, max_buffer, longest_stop_s, discounted_cost (5.1),
/// mean_stage_cost_per_s, controller_iterations, rule); with `samples=True` also "samples",
/// a dict of arrays (time_s, delta_m, speed_m_s, delta_integral, buffer, u, stand).
///
/// - controller: a :class:`Controller`, a path to a controller file, or None: solve with the
///   defaults first (seconds, once per process). rule: read the table by this rule instead.
/// - duration: s, up to 1e5 [60]; substeps: integration steps per controller sample, 1 to
///   1000 [20]; x0: the initial (Delta, v, Delta_I, z), each within +-1e6 [0, 0, 0, 0];
///   settle: the limit cycle is measured from this time, s [20], until the first impulse.
/// - impulse: data added to the buffer at once, as (time, data) pairs or 'TIME:DATA' text
///   (Fig 5.5: [(40, 5)]); stand_noise_std: white noise on U_hat, 0 to 1000 (Fig 5.6: 2)
///   [0]; seed of the noise [1].
#[pyfunction]
#[pyo3(signature = (
    controller = None, *, rule = None, duration = 60.0, substeps = 20,
    x0 = vec![0.0, 0.0, 0.0, 0.0], settle = 20.0, impulse = Vec::new(), stand_noise_std = 0.0,
    seed = 1, samples = false
))]
#[allow(clippy::too_many_arguments)]
#[pyo3(
    text_signature = "(controller=None, *, rule=None, duration=60.0, substeps=20, x0=(0.0, 0.0, 0.0, \
    0.0), settle=20.0, impulse=(), stand_noise_std=0.0, seed=1, samples=False)"
)]
fn simulate<'py>(
    py: Python<'py>,
    controller: Option<Bound<'py, PyAny>>,
    rule: Option<&str>,
    duration: f64,
    substeps: i64,
    x0: Vec<f64>,
    settle: f64,
    impulse: Vec<Bound<'py, PyAny>>,
    stand_noise_std: f64,
    seed: u64,
    samples: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let simulation = Simulation {
        duration_s: above("duration", duration, 0.0, 1e5)?,
        substeps: count("substeps", substeps, 1..=1000)?,
        seed,
    };
    for &x in &x0 {
        real("x0", x, -1e6, 1e6)?;
    }
    let x0: [f64; 4] = x0.as_slice().try_into().map_err(|_| {
        errors::input(format!(
            "x0 needs 4 values (Delta, v, Delta_I, z), got {}",
            x0.len()
        ))
    })?;
    let run = Run {
        simulation,
        stand_noise_std: real("stand_noise_std", stand_noise_std, 0.0, 1e3)?,
        impulses: impulses(&impulse)?,
        x0,
        settle_s: real("settle", settle, 0.0, 1e5)?,
    };
    let rule = rule.map(self::rule).transpose()?;
    let table = match controller {
        None => default_controller(py)?,
        Some(c) => match c.cast::<Controller>() {
            Ok(c) => c.get().inner.clone(),
            Err(_) => Controller::load(c.extract()?)?.inner,
        },
    };
    let table = match rule {
        Some(rule) => table.with_rule(rule),
        None => table,
    };
    let (trajectory, report) = py.detach(|| run.run(&table)).map_err(|e| named(&e))?;
    let out = errors::to_python(py, &report)?.into_bound(py);
    if samples {
        let s = &trajectory.samples;
        let column = |f: &dyn Fn(&camp_motion::hybrid::Sample) -> f64| -> Vec<f64> {
            s.iter().map(f).collect()
        };
        let arrays = PyDict::new(py);
        arrays.set_item("time_s", column(&|s| s.time_s).into_pyarray(py))?;
        arrays.set_item("delta_m", column(&|s| s.delta_m).into_pyarray(py))?;
        arrays.set_item("speed_m_s", column(&|s| s.speed_m_s).into_pyarray(py))?;
        arrays.set_item(
            "delta_integral",
            column(&|s| s.delta_integral).into_pyarray(py),
        )?;
        arrays.set_item("buffer", column(&|s| s.buffer).into_pyarray(py))?;
        arrays.set_item("u", column(&|s| s.u).into_pyarray(py))?;
        let stand: Vec<bool> = s.iter().map(|s| s.mode == Mode::Stand).collect();
        arrays.set_item("stand", stand.into_pyarray(py))?;
        out.set_item("samples", arrays)?;
    }
    Ok(out)
}

/// How the closed loop varies with the iteration and the pruning tolerance (`camp hybrid
/// spread`): the controller of every iteration from `from_` to `to`, for each tolerance, read
/// by every rule and checked over 120 s. A dict: "summary", the list `camp hybrid spread
/// --json` prints (per tolerance and rule: controllers, healthy, healthy_period_range_s,
/// healthy_median_cost), and "rows", one dict per controller (the CSV of `-o`). Releases the
/// GIL; the defaults take minutes.
///
/// The model and cost are `solve`'s; alpha: alpha_hi > 1, alpha_lo = 1 / alpha [2]; from_:
/// the first iteration, 1 to 10 000 [60] (`--from`); to: the last, at least from_ [100];
/// tolerances: the pruning tolerances, each 0 to 0.1 [1e-6, 1e-9, 1e-12].
#[pyfunction]
#[pyo3(signature = (
    *, k_v = 100.0, v_ref = 1.0, inflow = 2.0, stand_throughput = 3.0, drive_throughput = 1.0,
    tau = 0.1, q = vec![1.0, 0.0, 1.0, 5.0, 0.0], r = 1.0, eta = 0.9, alpha = 2.0, from_ = 60,
    to = 100, tolerances = vec![1e-6, 1e-9, 1e-12]
))]
#[pyo3(
    text_signature = "(*, k_v=100.0, v_ref=1.0, inflow=2.0, stand_throughput=3.0, \
    drive_throughput=1.0, tau=0.1, q=(1.0, 0.0, 1.0, 5.0, 0.0), r=1.0, eta=0.9, alpha=2.0, \
    from_=60, to=100, tolerances=(1e-06, 1e-09, 1e-12))"
)]
#[allow(clippy::too_many_arguments)]
fn spread<'py>(
    py: Python<'py>,
    k_v: f64,
    v_ref: f64,
    inflow: f64,
    stand_throughput: f64,
    drive_throughput: f64,
    tau: f64,
    q: Vec<f64>,
    r: f64,
    eta: f64,
    alpha: f64,
    from_: i64,
    to: i64,
    tolerances: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let problem = problem(
        k_v,
        v_ref,
        inflow,
        stand_throughput,
        drive_throughput,
        tau,
        &q,
        r,
        eta,
    )?;
    above("alpha", alpha, 1.0, 1e3)?;
    let (from, to) = (
        count("from_", from_, 1..=10_000)?,
        count("to", to, 1..=10_000)?,
    );
    if from > to {
        return Err(errors::input(format!(
            "from_ must not exceed to, got {from} and {to}"
        )));
    }
    for &t in &tolerances {
        real("tolerances", t, 0.0, 0.1)?;
    }
    let experiment = Spread {
        problem,
        relaxation: Relaxation::new(1.0 / alpha, alpha).map_err(|e| named(&e))?,
        pruning: Pruning::default(),
        from,
        to,
        tolerances,
    };
    let rows = py
        .detach(|| experiment.run(|_, _, _| {}))
        .map_err(|e| named(&e))?;
    let out = PyDict::new(py);
    out.set_item(
        "summary",
        errors::to_python(py, &experiment.summary(&rows))?,
    )?;
    out.set_item("rows", errors::to_python(py, &rows)?)?;
    Ok(out)
}

/// Adds `camp.hybrid`'s functions and classes to `m`.
pub fn fill(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Controller>()?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(spread, m)?)?;
    Ok(())
}
