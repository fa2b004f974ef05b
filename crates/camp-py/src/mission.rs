//! The layered stack for Python: the office patrol of `camp demo`, end to end.

use std::path::PathBuf;

use camp_coord::planner::DEFAULT_TIME_LIMIT_S;
use camp_coord::rrt::Settings;
use camp_mission::evaluate::Patrol;
use camp_mission::layers::RrtCoordinator;
use camp_mission::mission::{BaseController, MissionRunError};
use camp_mission::office::{OFFICE, Office};
use pyo3::prelude::*;

use crate::args;
use crate::errors::{failure, input, to_python};

fn controller(name: &str) -> PyResult<BaseController> {
    match name {
        "channel" => Ok(BaseController::Channel),
        "time" => Ok(BaseController::Time),
        "state" => Ok(BaseController::State),
        other => Err(input(format!(
            "controllers: expected \"channel\", \"time\" or \"state\", got {other:?}"
        ))),
    }
}

/// A mission that cannot run: the mission file's fault unless a bug was caught or the
/// coordinator ran out of budget, as `camp demo`'s exit codes have it.
fn mission_error(name: &str, error: MissionRunError) -> PyErr {
    let message = format!("{name}: {error}");
    if error.is_bad_input() {
        input(message)
    } else {
        failure(message)
    }
}

/// Runs the office patrol of Fig 1.5 through all three layers, as `camp demo --json` does,
/// and returns its summary: for the constant-speed nominal and each of `controllers`
/// (`"channel"`, `"time"`, `"state"`; default all three) the base station's throughput, the
/// gain over the nominal, the counterfactuals (`refaded_throughput_packets_per_s`,
/// `bound_only_connected_fraction`), connectivity and tracking errors, under `runs`; the worst
/// of them at the top.
///
/// `scenario` is a mission file (TOML; default: the built-in office), `seed` the radio map's
/// (default: the file's `radio.seed`), `plan_seed` the coordinator's RRT's, `time_limit` its
/// budget in s. Runs without the GIL. Raises `InputError` for a bad mission file.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, controllers = None, seed = None, plan_seed = 1,
    time_limit = DEFAULT_TIME_LIMIT_S),
    text_signature = "(scenario=None, *, controllers=None, seed=None, plan_seed=1, \
    time_limit=300.0)")]
fn run(
    py: Python<'_>,
    scenario: Option<PathBuf>,
    controllers: Option<Vec<String>>,
    seed: Option<u64>,
    plan_seed: u64,
    time_limit: f64,
) -> PyResult<Py<PyAny>> {
    let (text, name) = match &scenario {
        Some(path) => (
            std::fs::read_to_string(path)
                .map_err(|e| input(format!("{}: cannot read: {e}", path.display())))?,
            path.display().to_string(),
        ),
        None => (OFFICE.to_string(), "scenarios/office.toml".to_string()),
    };
    let controllers = match controllers {
        None => BaseController::ALL[1..].to_vec(),
        Some(names) => names
            .iter()
            .map(|n| controller(n))
            .collect::<PyResult<_>>()?,
    };
    let office = Office::read(&text, &name, seed).map_err(|e| input(format!("{name}: {e}")))?;
    let patrol = Patrol {
        office,
        controllers,
        coordinator: RrtCoordinator {
            settings: Settings {
                seed: plan_seed,
                time_limit: args::time_limit(Some(time_limit))?,
                ..RrtCoordinator::default().settings
            },
        },
    };
    let patrolled = py
        .detach(|| patrol.run(|_, _| {}))
        .map_err(|e| mission_error(&name, e))?;
    to_python(py, &patrolled.report)
}

/// Fills the native submodule `mission`.
pub fn fill(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    Ok(())
}
