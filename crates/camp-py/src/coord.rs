//! Chapter 6 for Python: scenarios, the planning facade (`plan`), the independent verifier
//! (`verify`) and timed plans sampled into numpy arrays.

use camp_coord::connectivity::Connectivity;
use camp_coord::geometry::Point;
use camp_coord::movie::{Movie, plan_movie};
use camp_coord::outages::verdict;
use camp_coord::plan::{MAX_SPEED, MIN_SPEED, Plan as PlanFile, PlanStatus, TimedPlan as Timed};
use camp_coord::planner::{
    self, DEFAULT_LEAST_OUTAGE_S, DEFAULT_TIME_LIMIT_S, MAX_BUDGET, Request, Status,
};
use camp_coord::scenario::{Format, Scenario as ScenarioFile};
use camp_coord::world::World;
use camp_coord::{cells, rrt};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;

use crate::args::{self, count, real};
use crate::errors::{failure, input, input_in, to_python};

/// What `Scenario.parse` takes back when a pickled scenario is loaded: text, format, source.
type ParseArgs = (String, &'static str, Option<String>);

/// Robots on paths among obstacles, checked: valid paths and polygons, paths clear of the
/// obstacles, start and goal connected.
///
/// Make one from a file (`Scenario.load(path)`, TOML or JSON by the extension), from text
/// (`Scenario.parse(text, format="toml")`) or from coordinates in metres:
/// `Scenario(paths=[[[0, 0], [9, 0]], ...], obstacles=[[[3, 0.8], [4, 0.8], [3.5, 1.5]]])`,
/// where each path and polygon is a list or an (n, 2) numpy array.
#[pyclass(frozen, module = "camp")]
pub struct Scenario {
    file: ScenarioFile,
    world: World,
    /// The file it came from, named in every complaint about it.
    source: Option<String>,
}

impl Scenario {
    fn checked(file: ScenarioFile, source: Option<String>) -> PyResult<Self> {
        let world = file.world().map_err(|e| input_in(source.as_deref(), e))?;
        Ok(Scenario {
            file,
            world,
            source,
        })
    }

    fn robots(&self) -> usize {
        self.world.paths().len()
    }

    /// A configuration (one distance per robot along its path, m), checked.
    fn configuration(&self, x: Vec<f64>) -> PyResult<Vec<f64>> {
        if x.len() != self.robots() {
            return Err(input(format!(
                "a configuration of {} entries for {} robots",
                x.len(),
                self.robots()
            )));
        }
        Ok(x)
    }
}

fn array2<'py>(py: Python<'py>, rows: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    flat.into_pyarray(py)
        .reshape([rows.len(), 2])
        .expect("n x 2 values make an (n, 2) array")
}

#[pymethods]
impl Scenario {
    #[new]
    #[pyo3(signature = (paths, obstacles = Vec::new(), name = String::new()))]
    fn new(paths: Vec<Vec<Point>>, obstacles: Vec<Vec<Point>>, name: String) -> PyResult<Self> {
        let file = ScenarioFile {
            name,
            robots: paths
                .into_iter()
                .map(|p| camp_coord::scenario::Robot { path: p })
                .collect(),
            obstacles: obstacles
                .into_iter()
                .map(camp_coord::scenario::Obstacle::opaque)
                .collect(),
            radio: None,
        };
        Scenario::checked(file, None)
    }

    /// Reads a scenario file (TOML, or JSON by its extension); complaints name the file.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Self> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(&path)
            .map_err(|e| input(format!("{source}: cannot read: {e}")))?;
        let file = ScenarioFile::parse(&text, Format::of(&path))
            .map_err(|e| input_in(Some(&source), e))?;
        Scenario::checked(file, Some(source))
    }

    /// Reads a scenario from text in `format`, `"toml"` or `"json"`; complaints name
    /// `source` (e.g. the file it came from) when given.
    #[staticmethod]
    #[pyo3(signature = (text, format = "toml", source = None))]
    fn parse(text: &str, format: &str, source: Option<String>) -> PyResult<Self> {
        let format = match format {
            "toml" => Format::Toml,
            "json" => Format::Json,
            other => {
                return Err(input(format!(
                    "format: expected \"toml\" or \"json\", got {other:?}"
                )));
            }
        };
        let file = ScenarioFile::parse(text, format).map_err(|e| input_in(source.as_deref(), e))?;
        Scenario::checked(file, source)
    }

    /// Pickles as its TOML text, so that scenarios travel to other processes and Dask
    /// workers.
    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(Py<PyAny>, ParseArgs)> {
        let s = slf.get();
        let parse = slf.get_type().getattr("parse")?.unbind();
        Ok((parse, (s.file.to_toml(), "toml", s.source.clone())))
    }

    /// The scenario as a TOML file's text.
    fn to_toml(&self) -> String {
        self.file.to_toml()
    }

    /// What it shows.
    #[getter]
    fn name(&self) -> &str {
        &self.file.name
    }

    /// Each robot's path: an (n, 2) array of vertices, m.
    #[getter]
    fn paths<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        self.world
            .paths()
            .iter()
            .map(|p| array2(py, p.vertices()))
            .collect()
    }

    /// Each obstacle: an (n, 2) array of vertices, m.
    #[getter]
    fn obstacles<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        self.world
            .obstacles()
            .iter()
            .map(|o| array2(py, o.vertices()))
            .collect()
    }

    /// Each path's length, m: the goal configuration.
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.world.goal().into_pyarray(py)
    }

    /// Where the robots are at configuration `x` (each robot's distance along its path, m): an
    /// (N, 2) array, m.
    fn positions<'py>(&self, py: Python<'py>, x: Vec<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = self.configuration(x)?;
        Ok(array2(py, &self.world.positions(&x)))
    }

    /// The open links at configuration `x`: the pairs `(i, j)`, `i < j`, that no obstacle's
    /// interior blocks, or by radio whose link budget is met.
    fn links(&self, x: Vec<f64>) -> PyResult<Vec<(usize, usize)>> {
        let links = self.world.links(&self.configuration(x)?);
        Ok(camp_coord::connectivity::pairs(self.robots())
            .filter(|&[i, j]| links.has(i, j))
            .map(|[i, j]| (i, j))
            .collect())
    }

    /// Whether the group is connected at configuration `x` under `connectivity`, `"general"`
    /// (any connected graph) or `"local"` (parallel paths, Definition 6.4.1).
    #[pyo3(signature = (x, connectivity = "general"))]
    fn connected(&self, x: Vec<f64>, connectivity: &str) -> PyResult<bool> {
        let x = self.configuration(x)?;
        Ok(self.world.free(&x, notion(connectivity)?))
    }

    fn __len__(&self) -> usize {
        self.robots()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}: {} robots, {} obstacles)",
            self.file.name,
            self.robots(),
            self.world.obstacles().len()
        )
    }
}

fn notion(name: &str) -> PyResult<Connectivity> {
    match name {
        "general" => Ok(Connectivity::General),
        "local" => Ok(Connectivity::Local),
        other => Err(input(format!(
            "connectivity: expected \"general\" or \"local\", got {other:?}"
        ))),
    }
}

/// A planner's answer: `status` is `"solved"`, `"infeasible"` (proven, exact method) or
/// `"gave_up"` (a budget ran out, named in `budget`).
#[pyclass(frozen, module = "camp")]
pub struct Plan {
    file: PlanFile,
    proof: Option<camp_coord::proof::Infeasibility>,
    budget: Option<&'static str>,
    scenario: Py<Scenario>,
}

impl Plan {
    /// The plan file, without the wall time unless `timing`.
    fn file_timed(&self, timing: bool) -> PlanFile {
        let mut file = self.file.clone();
        if !timing {
            file.stats.seconds = None;
        }
        file
    }
}

#[pymethods]
impl Plan {
    /// `"solved"`, `"least_outage"` (a least-outage plan with outages), `"infeasible"` or
    /// `"gave_up"`.
    #[getter]
    fn status(&self) -> &'static str {
        match self.file.status {
            PlanStatus::Solved => "solved",
            PlanStatus::LeastOutage => "least_outage",
            PlanStatus::Infeasible => "infeasible",
            PlanStatus::GaveUp => "gave_up",
        }
    }

    /// `"connected"` or `"least-outage"`: the problem the plan solves.
    #[getter]
    fn objective(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.file.objective)
    }

    /// Every outage of the plan at its `speeds`, as in the plan file's `outages` (empty for a
    /// connected plan).
    #[getter]
    fn outages(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.file.outages)
    }

    /// Least-outage plans: a lower bound on every plan's longest outage, s, where known (the
    /// exact method's optimum, for convex obstacles).
    #[getter]
    fn lower_bound_s(&self) -> Option<f64> {
        self.file.lower_bound_s
    }

    /// `"rrt"` or `"exact"`.
    #[getter]
    fn method(&self) -> String {
        self.file.method.to_string()
    }

    /// Configurations from the start to the goal, a (K, N) array (empty unless solved): row k,
    /// column i is robot i's distance along its path, m. The plan is the straight moves
    /// between rows; the verifier has checked every point of it.
    #[getter]
    fn waypoints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        waypoint_array(py, &self.file.waypoints, self.scenario.get().robots())
    }

    /// What the search did, as in the plan file's `stats`.
    #[getter]
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.file.stats)
    }

    /// Why no plan exists (status `"infeasible"`), as data: `{"kind": "impassable", "blocks":
    /// [{"robots": [i, j], "obstacle": k, "relays": [...]}]}`, or kind `"start"`, `"goal"`,
    /// `"grazing"` or `"order"` (with `cells`). `None` otherwise.
    #[getter]
    fn proof(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.proof)
    }

    /// The proof in words, as the plan file's `reason`.
    #[getter]
    fn reason(&self) -> Option<&str> {
        self.file.reason.as_deref()
    }

    /// The budget that ran out (status `"gave_up"`, or what ended an anytime least-outage
    /// search): `"node"`, `"cell"` or `"time"`.
    #[getter]
    fn budget(&self) -> Option<&'static str> {
        self.budget
    }

    /// The exact method's changes of topology, as in the plan file's `switches`.
    #[getter]
    fn switches(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.file.switches)
    }

    /// The scenario planned for.
    #[getter]
    fn scenario(&self, py: Python<'_>) -> Py<Scenario> {
        self.scenario.clone_ref(py)
    }

    /// The plan file (JSON) as `camp plan` writes it; without the wall time when `timing` is
    /// false, so that runs with one seed give identical text.
    #[pyo3(signature = (timing = true))]
    fn to_json(&self, timing: bool) -> PyResult<String> {
        Ok(serde_json::to_string_pretty(&self.file_timed(timing)).map_err(failure)? + "\n")
    }

    /// The plan file as a dict, with the proof as data beside the reason: what a sweep
    /// tabulates of a plan.
    #[pyo3(signature = (timing = true))]
    fn to_dict(&self, py: Python<'_>, timing: bool) -> PyResult<Py<PyAny>> {
        let mut value = serde_json::to_value(self.file_timed(timing)).map_err(failure)?;
        value["proof"] = serde_json::to_value(&self.proof).map_err(failure)?;
        to_python(py, &value)
    }

    /// The plan timed at the robots' top `speeds` (one per robot, or one for all), m/s; by
    /// default a least-outage plan's own, else 1.
    #[pyo3(signature = (speeds = None))]
    fn timed(&self, py: Python<'_>, speeds: Option<Speeds>) -> PyResult<TimedPlan> {
        if !matches!(
            self.file.status,
            PlanStatus::Solved | PlanStatus::LeastOutage
        ) {
            return Err(input(format!(
                "the plan's status is {:?}: it has no waypoints to follow",
                self.status()
            )));
        }
        let speeds = speeds.unwrap_or_else(|| match &self.file.speeds {
            own if own.is_empty() => Speeds::One(1.0),
            own => Speeds::Each(own.clone()),
        });
        TimedPlan::of(self.scenario.get(), py, self.file.waypoints.clone(), speeds)
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan({}, {}, {} waypoints)",
            self.status(),
            self.method(),
            self.file.waypoints.len()
        )
    }
}

fn waypoint_array<'py>(py: Python<'py>, rows: &[Vec<f64>], n: usize) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    flat.into_pyarray(py)
        .reshape([rows.len(), n])
        .expect("K waypoints of N entries make a (K, N) array")
}

/// Top speeds: one for every robot, or one each.
#[derive(FromPyObject)]
pub enum Speeds {
    /// Every robot's.
    One(f64),
    /// Each robot's.
    Each(Vec<f64>),
}

impl Speeds {
    fn resolve(self, n: usize) -> PyResult<Vec<f64>> {
        let speeds = match self {
            Speeds::One(v) => vec![v; n],
            Speeds::Each(v) if v.len() == n => v,
            Speeds::Each(v) => {
                return Err(input(format!(
                    "speeds has {} values for {n} robots",
                    v.len()
                )));
            }
        };
        speeds
            .into_iter()
            .map(|v| real("speeds", v, MIN_SPEED, MAX_SPEED))
            .collect()
    }
}

/// The search `plan` runs.
struct Search {
    method: String,
    variant: String,
    seed: u64,
    max_nodes: i64,
    time_limit: Option<f64>,
    connectivity: Option<String>,
    shortcut: Option<bool>,
    partial: Option<f64>,
    max_cells: Option<i64>,
}

impl Search {
    fn request(&self) -> PyResult<Request> {
        let time_limit = args::time_limit(self.time_limit)?;
        match self.method.as_str() {
            "rrt" => {
                if self.max_cells.is_some() {
                    return Err(input("max_cells belongs to method=\"exact\""));
                }
                let variant = match self.variant.as_str() {
                    "thesis" => rrt::Variant::Thesis,
                    "bidirectional" => rrt::Variant::Bidirectional,
                    other => {
                        return Err(input(format!(
                            "variant: expected \"bidirectional\" or \"thesis\", got {other:?}"
                        )));
                    }
                };
                let preset = rrt::Settings::of(variant);
                let partial = match self.partial {
                    Some(p) => real("partial", p, 0.0, 1.0)?,
                    None => preset.partial,
                };
                let settings = rrt::Settings {
                    max_nodes: count("max_nodes", self.max_nodes, 2..=MAX_BUDGET)?,
                    time_limit,
                    seed: self.seed,
                    shortcut: self.shortcut.unwrap_or(preset.shortcut),
                    partial,
                    ..preset
                };
                let connectivity = notion(self.connectivity.as_deref().unwrap_or("general"))?;
                Ok(Request::Rrt {
                    settings,
                    connectivity,
                })
            }
            "exact" => {
                if self.connectivity.as_deref().is_some_and(|c| c != "local") {
                    return Err(input("the exact method keeps local connectivity only"));
                }
                let max_cells = self
                    .max_cells
                    .map(|c| count("max_cells", c, 1..=MAX_BUDGET))
                    .transpose()?;
                Ok(Request::Exact(cells::Settings {
                    time_limit,
                    max_cells,
                }))
            }
            other => Err(input(format!(
                "method: expected \"rrt\" or \"exact\", got {other:?}"
            ))),
        }
    }
}

/// Plans velocities that keep the group connected, and verifies the plan found.
///
/// `method="rrt"` (the default) is the RRT of Section 6.3 with the exact outage detector, for
/// any paths: `variant` `"bidirectional"` (default) or `"thesis"` (Algorithm 6.1 as the thesis
/// ran it), `seed`, `max_nodes` (default 50 000), `connectivity` `"general"` (default) or
/// `"local"`, `shortcut` and `partial` (default by variant: on and 0.5 for the bidirectional
/// search, off and 0 for the thesis'). `method="exact"` is the cell decomposition of Section
/// 6.4 (parallel straight paths, local connectivity), which also proves infeasibility;
/// `max_cells` bounds it. `time_limit` (s, default 300; `None` for none) counts the search and
/// the check of its plan. The same arguments give the plan `camp plan` writes.
///
/// Planning releases the GIL, so threads can plan at once. Raises `InputError` when the start
/// or goal breaks the connectivity asked for, or the exact method cannot take the scenario.
#[pyfunction]
#[pyo3(signature = (scenario, method = "rrt".to_string(), *, variant = "bidirectional".to_string(),
    seed = 0, max_nodes = 50_000, time_limit = Some(DEFAULT_TIME_LIMIT_S), connectivity = None, shortcut = None,
    partial = None, max_cells = None),
    text_signature = "(scenario, method='rrt', *, variant='bidirectional', seed=0, \
    max_nodes=50000, time_limit=300.0, connectivity=None, shortcut=None, partial=None, \
    max_cells=None)")]
#[allow(clippy::too_many_arguments)]
fn plan(
    py: Python<'_>,
    scenario: Py<Scenario>,
    method: String,
    variant: String,
    seed: u64,
    max_nodes: i64,
    time_limit: Option<f64>,
    connectivity: Option<String>,
    shortcut: Option<bool>,
    partial: Option<f64>,
    max_cells: Option<i64>,
) -> PyResult<Plan> {
    let request = Search {
        method,
        variant,
        seed,
        max_nodes,
        time_limit,
        connectivity,
        shortcut,
        partial,
        max_cells,
    }
    .request()?;
    let s = scenario.get();
    let answer = py
        .detach(|| planner::solve(&s.world, &request, |_| {}))
        .map_err(|e| planner_error(e, s))?;
    let (proof, budget) = match &answer.status {
        Status::Infeasible(proof) => (Some(proof.clone()), None),
        Status::GaveUp { budget, .. } => (None, Some(budget.name())),
        Status::Solved(_) => (None, None),
    };
    Ok(Plan {
        file: answer.plan(),
        proof,
        budget,
        scenario,
    })
}

/// Plans for the least outage when the group cannot stay connected (the thesis' Section
/// 7.1.1), and measures the plan's outages with the verifier: the least longest outage, then
/// the least total time disconnected, at the robots' top `speeds` (m/s, one for all or one per
/// robot), as `camp plan --objective least-outage` does.
///
/// `method="rrt"` (the default) is an anytime sampling-based search (a roadmap of connected
/// configurations) for any paths under `connectivity` `"general"` (default) or `"local"`, which
/// improves its plan for `time_limit` s (default 10; `None` for no limit) or until the roadmap
/// holds `max_nodes` vertices, from `seed`.
/// `method="exact"` searches the restricted problem's cells (parallel straight paths, local
/// connectivity) and is optimal for convex obstacles: `lower_bound_s` then equals its longest
/// outage; `max_cells` and `time_limit` bound it. The status is `"least_outage"` for a plan with
/// outages, `"solved"` for a connected one, `"gave_up"` without a plan.
#[pyfunction]
#[pyo3(signature = (scenario, method = "rrt".to_string(), *, speeds = Speeds::One(1.0), seed = 0,
    max_nodes = 50_000, time_limit = Some(DEFAULT_LEAST_OUTAGE_S), connectivity = None,
    max_cells = None),
    text_signature = "(scenario, method='rrt', *, speeds=1.0, seed=0, max_nodes=50000, \
    time_limit=10.0, connectivity=None, max_cells=None)")]
#[allow(clippy::too_many_arguments)]
fn least_outage(
    py: Python<'_>,
    scenario: Py<Scenario>,
    method: String,
    speeds: Speeds,
    seed: u64,
    max_nodes: i64,
    time_limit: Option<f64>,
    connectivity: Option<String>,
    max_cells: Option<i64>,
) -> PyResult<Plan> {
    let request = Search {
        method,
        variant: "bidirectional".into(),
        seed,
        max_nodes,
        time_limit,
        connectivity,
        shortcut: None,
        partial: None,
        max_cells,
    }
    .request()?;
    let s = scenario.get();
    let speeds = speeds.resolve(s.robots())?;
    let answer = py
        .detach(|| planner::least_outage(&s.world, &request, &speeds))
        .map_err(|e| planner_error(e, s))?;
    Ok(Plan {
        file: answer.plan(),
        proof: None,
        budget: answer.budget.map(|b| b.name()),
        scenario,
    })
}

/// A planner's complaint about scenario `s`: bad input, or a failure.
fn planner_error(e: planner::Error, s: &Scenario) -> PyErr {
    let source = s.source.as_deref().unwrap_or("the scenario");
    if e.is_bad_input() {
        input(format!("{source}: {e}"))
    } else {
        failure(e)
    }
}

/// Waypoints given as a `Plan` or as a (K, N) array-like.
#[derive(FromPyObject)]
pub enum Waypoints<'py> {
    /// A planner's answer.
    Plan(Bound<'py, Plan>),
    /// Configurations.
    Rows(Vec<Vec<f64>>),
}

impl Waypoints<'_> {
    fn rows(self) -> Vec<Vec<f64>> {
        match self {
            Waypoints::Plan(p) => p.get().file.waypoints.clone(),
            Waypoints::Rows(rows) => rows,
        }
    }
}

/// Checks that every point of a plan keeps the group connected, by the independent verifier
/// (not the planner's outage detector), and measures every outage at the robots' top
/// `speeds` (m/s, one for all or one per robot), as `camp verify --json` does:
/// `{"connected": bool, "segments": .., "tests": .., "outage": "...", "outages": [...]}`, the
/// first outage in words when not connected, and every interval of disconnection as
/// `{"start_s", "duration_s", "cut_off", "down", "obstacles"}` (empty when connected).
/// `plan` is a `Plan` or a (K, N) array of waypoints; `connectivity` `"general"` (default) or
/// `"local"`. Raises `InputError` when the waypoints are not a plan for the scenario.
#[pyfunction]
#[pyo3(signature = (scenario, plan, connectivity = "general", speeds = Speeds::One(1.0)))]
fn verify(
    py: Python<'_>,
    scenario: &Scenario,
    plan: Waypoints<'_>,
    connectivity: &str,
    speeds: Speeds,
) -> PyResult<Py<PyAny>> {
    let notion = notion(connectivity)?;
    let speeds = speeds.resolve(scenario.robots())?;
    let waypoints = plan.rows();
    let world = &scenario.world;
    let verdict = py
        .detach(|| verdict(world, &waypoints, &speeds, notion))
        .map_err(input)?;
    to_python(py, &verdict)
}

/// A plan timed as fast as the robots' top speeds allow while keeping its curve in
/// configuration space: each straight move takes the longest any robot needs at its bound.
/// `TimedPlan(scenario, waypoints, speeds=1.0)`, or `Plan.timed(speeds)`.
#[pyclass(frozen, module = "camp")]
pub struct TimedPlan {
    timed: Timed,
}

impl TimedPlan {
    fn of(
        scenario: &Scenario,
        py: Python<'_>,
        waypoints: Vec<Vec<f64>>,
        speeds: Speeds,
    ) -> PyResult<Self> {
        let speeds = speeds.resolve(scenario.robots())?;
        let world = scenario.world.clone();
        let timed = py
            .detach(|| Timed::new(world, waypoints, &speeds))
            .map_err(input)?;
        Ok(TimedPlan { timed })
    }
}

#[pymethods]
impl TimedPlan {
    #[new]
    #[pyo3(signature = (scenario, waypoints, speeds = Speeds::One(1.0)))]
    fn new(
        py: Python<'_>,
        scenario: &Scenario,
        waypoints: Waypoints<'_>,
        speeds: Speeds,
    ) -> PyResult<Self> {
        TimedPlan::of(scenario, py, waypoints.rows(), speeds)
    }

    /// How long the plan takes, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.timed.duration()
    }

    /// When each waypoint is reached, s (what `camp trajectory --json` calls
    /// `waypoint_times_s`).
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.timed.times().to_vec().into_pyarray(py)
    }

    /// The waypoints, a (K, N) array, m.
    #[getter]
    fn waypoints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        waypoint_array(py, self.timed.waypoints(), self.timed.world().paths().len())
    }

    /// The robots at each time of `t` (s; before the start they wait at it, after the end at
    /// the goal): each robot's distance along its path, a (T, N) array, m; its position, a (T,
    /// N, 2) array, m; and its speed, a (T, N) array, m/s.
    #[allow(clippy::type_complexity)]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: Vec<f64>,
    ) -> (
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray3<f64>>,
        Bound<'py, PyArray2<f64>>,
    ) {
        let n = self.timed.world().paths().len();
        let (mut arc, mut xy, mut speed) = (Vec::new(), Vec::new(), Vec::new());
        for &t in &t {
            let (x, v) = self.timed.at(t);
            xy.extend(self.timed.world().positions(&x).into_iter().flatten());
            arc.extend(x);
            speed.extend(v);
        }
        let shape = [t.len(), n];
        (
            arc.into_pyarray(py)
                .reshape(shape)
                .expect("T x N distances"),
            xy.into_pyarray(py)
                .reshape([t.len(), n, 2])
                .expect("T x N positions"),
            speed.into_pyarray(py).reshape(shape).expect("T x N speeds"),
        )
    }

    /// Each robot's trajectory as `camp trajectory` writes it: a dict of arrays `time_s`,
    /// `arc_length_m`, `x_m`, `y_m`, `speed_m_per_s`, one entry where the robot is at a
    /// waypoint or passes a vertex of its path; between entries it moves at that speed.
    fn trajectories(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        self.timed
            .trajectories()
            .into_iter()
            .map(|tr| {
                let d = pyo3::types::PyDict::new(py);
                let column = |f: fn(&camp_coord::plan::Sample) -> f64| -> Vec<f64> {
                    tr.samples.iter().map(f).collect()
                };
                d.set_item("time_s", column(|s| s.time_s).into_pyarray(py))?;
                d.set_item("arc_length_m", column(|s| s.arc_length_m).into_pyarray(py))?;
                d.set_item("x_m", column(|s| s.x_m).into_pyarray(py))?;
                d.set_item("y_m", column(|s| s.y_m).into_pyarray(py))?;
                d.set_item(
                    "speed_m_per_s",
                    column(|s| s.speed_m_per_s).into_pyarray(py),
                )?;
                Ok(d.into_any().unbind())
            })
            .collect()
    }

    /// The viewer: a self-contained HTML page that animates the plan, with each line of sight
    /// open or blocked at exactly the times it changes, as `camp view` writes it.
    #[pyo3(signature = (title = String::new()))]
    fn page(&self, title: String) -> String {
        let (frames, _) = plan_movie(&self.timed, None);
        Movie::of(self.timed.world(), title, String::new(), frames, None).page()
    }

    fn __repr__(&self) -> String {
        format!(
            "TimedPlan({} waypoints, {:.3} s)",
            self.timed.waypoints().len(),
            self.timed.duration()
        )
    }
}

/// Fills the native submodule `coord`.
pub fn fill(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scenario>()?;
    m.add_class::<Plan>()?;
    m.add_class::<TimedPlan>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(least_outage, m)?)?;
    m.add_function(wrap_pyfunction!(verify, m)?)?;
    Ok(())
}
