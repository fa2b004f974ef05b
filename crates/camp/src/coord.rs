//! `camp plan`, `camp verify`, `camp trajectory` and `camp scenario`: keeping N robots on
//! given paths connected by line of sight (thesis chapter 6).

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Result;
use camp_coord::cells;
use camp_coord::connectivity::{Connectivity, MAX_ROBOTS, pairs};
use camp_coord::experiment::{DrawError, Generator};
use camp_coord::geometry::MAX_COORDINATE;
use camp_coord::outages::verdict;
use camp_coord::plan::{MAX_SPEED, MIN_SPEED, Method, Objective, Plan, PlanStatus, TimedPlan};
use camp_coord::planner::{
    self, Answer, DEFAULT_LEAST_OUTAGE_S, DEFAULT_TIME_LIMIT_S, LeastAnswer, MAX_BUDGET,
    MAX_TIME_LIMIT_S, Progress, Request, Stats, Status,
};
use camp_coord::proof::Infeasibility;
use camp_coord::rrt::{Settings, Variant};
use camp_coord::scenario::{
    CorridorError, Corridors, Field, FieldError, Format, MAX_DENSITY, MAX_TRIANGLES, MIN_LENGTH,
    MIN_SIZE, MIN_SPACING, OutOfRange, Scenario,
};
use camp_coord::verify::{PlanError, Verifier};
use camp_coord::world::{MIN_CLEARANCE, World};
use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;

use crate::flags;
use crate::plot::figure_file;
use crate::plot::scene::{self, Look, Snapshot};
use crate::{BadInput, Unsolved, check_outputs, csv_of, emit, print_json, write_output};

/// Reads a scenario file; every complaint names the file.
pub fn read_scenario(path: &Path) -> Result<Scenario> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    Scenario::parse(&text, Format::of(path))
        .map_err(|e| BadInput(format!("{}: {e}", path.display())).into())
}

/// The checked world of a scenario read from `path`.
pub fn world_of(scenario: &Scenario, path: &Path) -> Result<World> {
    scenario
        .world()
        .map_err(|e| BadInput(format!("{}: {e}", path.display())).into())
}

/// Reads and checks a scenario file.
pub fn load_scenario(path: &Path) -> Result<World> {
    world_of(&read_scenario(path)?, path)
}

/// Reads a plan with waypoints (solved, or a least-outage plan); every complaint names the
/// file.
pub fn load_plan(path: &Path) -> Result<Plan> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    let plan: Plan = serde_json::from_str(&text)
        .map_err(|e| BadInput(format!("{}: not a plan: {e}", path.display())))?;
    if !matches!(plan.status, PlanStatus::Solved | PlanStatus::LeastOutage) {
        return Err(BadInput(format!(
            "{}: the plan's status is {:?}: it has no waypoints to follow",
            path.display(),
            plan.status
        ))
        .into());
    }
    Ok(plan)
}

/// The robots' top speeds.
#[derive(Debug, Clone, Args)]
pub struct SpeedArgs {
    /// Every robot's top speed, m/s (1e-3 to 1e3) [default: a least-outage plan's own
    /// `speeds`, else 1].
    #[arg(long, conflicts_with = "speeds", value_parser = flags::real(MIN_SPEED, MAX_SPEED))]
    pub speed: Option<f64>,
    /// Each robot's top speed, m/s, comma-separated (each 1e-3 to 1e3).
    #[arg(long, value_delimiter = ',', value_parser = flags::real(MIN_SPEED, MAX_SPEED))]
    pub speeds: Option<Vec<f64>>,
}

impl SpeedArgs {
    /// One speed per robot of `n`.
    pub fn resolve(&self, n: usize) -> Result<Vec<f64>> {
        self.resolve_for(n, None)
    }

    /// One speed per robot of `n`, those of `plan` unless the flags say otherwise: a
    /// least-outage plan's outages are timed at its own.
    pub fn resolve_for(&self, n: usize, plan: Option<&Plan>) -> Result<Vec<f64>> {
        let speeds = match (&self.speeds, self.speed, plan) {
            (Some(speeds), _, _) => speeds.clone(),
            (None, Some(v), _) => vec![v; n],
            (None, None, Some(p)) if p.speeds.len() == n => p.speeds.clone(),
            (None, None, _) => vec![1.0; n],
        };
        if speeds.len() != n {
            return Err(BadInput(format!(
                "--speeds has {} values for {n} robots",
                speeds.len()
            ))
            .into());
        }
        Ok(speeds)
    }
}

/// The connectivity a plan must keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ConnectivityArg {
    /// Any connected graph (Definition 6.1.1).
    General,
    /// Local connectivity over parallel paths (Definition 6.4.1).
    Local,
}

impl From<ConnectivityArg> for Connectivity {
    fn from(c: ConnectivityArg) -> Self {
        match c {
            ConnectivityArg::General => Connectivity::General,
            ConnectivityArg::Local => Connectivity::Local,
        }
    }
}

/// The planners.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// The RRT of Algorithm 6.1 with the exact outage detector: any paths, no proof of
    /// infeasibility.
    Rrt,
    /// The cell decomposition of Section 6.4: parallel straight paths under local
    /// connectivity; a plan or a proof that none exists.
    Exact,
}

/// The problems `camp plan` solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// Keep the group connected throughout (Definitions 6.1.1 and 6.4.1).
    Connected,
    /// The least longest outage, then the least total time disconnected (Section 7.1.1):
    /// exact and optimal with --method exact, an anytime roadmap search with --method rrt.
    LeastOutage,
}

/// What `camp plan` does when it finds no connected plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OnInfeasible {
    /// Write the infeasible or gave-up plan file, with the reason.
    Report,
    /// Plan for the least outage next, and write that plan (status least_outage) with the
    /// reason.
    LeastOutage,
}

/// The RRT's variants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VariantArg {
    /// Algorithm 6.1 as in the thesis: one tree, the goal tried every 100th iteration.
    Thesis,
    /// Trees from the start and the goal, each new vertex tried from the other tree.
    Bidirectional,
}

impl From<VariantArg> for Variant {
    fn from(v: VariantArg) -> Self {
        match v {
            VariantArg::Thesis => Variant::Thesis,
            VariantArg::Bidirectional => Variant::Bidirectional,
        }
    }
}

/// How the RRT searches, and for how long.
#[derive(Debug, Clone, Args)]
pub struct RrtArgs {
    /// The tree search.
    #[arg(long, value_enum, default_value_t = VariantArg::Bidirectional)]
    pub variant: VariantArg,
    /// Shorten the plan by straight moves the outage detector finds connected [default: on,
    /// off for the thesis variant].
    #[arg(long, overrides_with = "no_shortcut")]
    pub shortcut: bool,
    /// Keep the plan as the trees gave it.
    #[arg(long, overrides_with = "shortcut")]
    pub no_shortcut: bool,
    /// The share of random samples that move only 1-3 robots of the tree's nearest point, the
    /// others staying put: what lets the trees grow in large teams [default: 0.5, 0 for the
    /// thesis variant].
    #[arg(long, value_parser = flags::real(0.0, 1.0))]
    pub partial: Option<f64>,
    /// The seed of the random samples.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Give up once the tree holds this many vertices (the thesis' bound).
    #[arg(long, default_value_t = 50_000, value_parser = flags::count(2..=MAX_BUDGET))]
    pub max_nodes: usize,
    /// Give up after this many seconds of planning and verifying the plan (both methods);
    /// a least-outage search stops after this long, the anytime one with its best plan (the
    /// measure of its outages comes after) [default: 300; 10 for a least-outage search].
    #[arg(long, value_parser = flags::above(0.0, MAX_TIME_LIMIT_S))]
    pub time_limit: Option<f64>,
    /// The connectivity the group must keep [default: general; the exact method keeps local].
    #[arg(long, value_enum)]
    pub connectivity: Option<ConnectivityArg>,
}

impl RrtArgs {
    /// The connectivity notion (general unless asked).
    pub fn notion(&self) -> Connectivity {
        self.connectivity
            .map_or(Connectivity::General, Connectivity::from)
    }

    /// The search settings.
    pub fn settings(&self) -> Settings {
        let preset = Settings::of(self.variant.into());
        Settings {
            max_nodes: self.max_nodes,
            time_limit: Some(Duration::from_secs_f64(
                self.time_limit.unwrap_or(DEFAULT_TIME_LIMIT_S),
            )),
            seed: self.seed,
            shortcut: (self.shortcut || preset.shortcut) && !self.no_shortcut,
            partial: self.partial.unwrap_or(preset.partial),
            ..preset
        }
    }

    /// The RRT with these settings, as the library's planner takes it.
    pub fn request(&self) -> Request {
        Request::Rrt {
            settings: self.settings(),
            connectivity: self.notion(),
        }
    }
}

/// Plan velocities that keep the group connected (Sections 6.3 and 6.4).
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The scenario (TOML, or JSON by its extension).
    pub scenario: PathBuf,
    /// The planner.
    #[arg(long, value_enum, default_value_t = MethodArg::Rrt)]
    pub method: MethodArg,
    /// The problem: a plan connected throughout, or the plan with the least longest outage
    /// (then the least total time disconnected) at the robots' top speeds. The least-outage
    /// search of --method rrt (an anytime roadmap) takes --seed, --max-nodes, --time-limit and
    /// --connectivity, not the RRT's --variant, --shortcut or --partial.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::Connected)]
    pub objective: ObjectiveArg,
    /// When no connected plan is found (proven infeasible by the exact method, or the RRT's
    /// budget ran out): report that, or also plan for the least outage with the same method
    /// (the exit status still says the connected problem was not solved, unless that search
    /// finds a connected plan). A start or goal out of connection leaves nothing to plan.
    #[arg(long, value_enum, default_value_t = OnInfeasible::Report)]
    pub on_infeasible: OnInfeasible,
    /// The robots' top speeds, which time the outages of a least-outage plan.
    #[command(flatten)]
    pub speeds: SpeedArgs,
    #[command(flatten, next_help_heading = "Search")]
    pub rrt: RrtArgs,
    /// Exact method: give up after expanding this many cells (a least-outage search: after
    /// finding this many).
    #[arg(long, value_parser = flags::count(1..=MAX_BUDGET))]
    pub max_cells: Option<usize>,
    /// Exact method: write the explored cell graph here, as Graphviz DOT for a `.dot` or `.gv`
    /// file and JSON otherwise, with the reason when the instance is infeasible.
    #[arg(long)]
    pub explain: Option<PathBuf>,
    /// Write the plan (JSON) here; without it the plan goes to stdout and the summary to
    /// stderr.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Draw the plan as snapshots of the robots and their lines of sight (Figs 6.6, 6.14): at
    /// every switch of topology for the exact method, at --snapshots instants for the RRT
    /// (.svg or .png; repeat for more files).
    #[arg(long, value_name = "FILE", value_parser = figure_file)]
    pub plot: Vec<PathBuf>,
    /// RRT plans: how many evenly spaced instants --plot draws (1: the middle one), with every
    /// robot at 1 m/s at most.
    #[arg(long, default_value_t = 8, value_name = "N", value_parser = flags::count(1..=100))]
    pub snapshots: usize,
    /// Draw the configuration space of 2 or 3 robots: the plan through the sampled C-obstacles
    /// (Fig 6.5; .svg or .png; repeat for more files). Skipped, with a warning, for other
    /// numbers of robots.
    #[arg(long, value_name = "FILE", value_parser = figure_file)]
    pub plot_cspace: Vec<PathBuf>,
    /// Print the plan as JSON on stdout also with --output (the summary then goes to stderr).
    #[arg(long)]
    pub json: bool,
    /// Leave the wall times out of the plan (`stats.seconds`), so that runs with one seed
    /// write identical files.
    #[arg(long)]
    pub no_timing: bool,
}

/// Plans as `request` asks (the library plans, then verifies), with a progress bar.
fn solve(world: &World, request: &Request, scenario: &Path) -> Result<Answer> {
    let bar = match request {
        Request::Rrt { settings, .. } => crate::progress::bar(
            Some(settings.max_nodes as u64),
            "{bar:30} {pos}/{len} nodes, {msg} [{elapsed}]",
        ),
        Request::Exact(_) => crate::progress::bar(None, "{spinner} {msg} [{elapsed}]"),
    };
    let answer = planner::solve(world, request, |p| match p {
        Progress::Rrt(p) => {
            bar.set_position(p.nodes as u64);
            bar.set_message(format!("{} samples", p.iterations));
        }
        Progress::Exact(p) => {
            bar.set_message(format!(
                "{} cells explored, {} found, {} adjacency tests",
                p.cells_explored, p.cells_found, p.adjacency_tests
            ));
            bar.tick();
        }
    });
    bar.finish_and_clear();
    answer.map_err(|e| planner_error(e, &scenario.display()))
}

/// A planner's complaint for the user, about the scenario `source` names: a start or goal
/// that breaks the connectivity asked for, or a world the exact method cannot take, is bad
/// input (exit 2); a plan failing the verifier, or the solver failing, is a bug (exit 1).
pub fn planner_error(error: planner::Error, source: &dyn std::fmt::Display) -> anyhow::Error {
    if error.is_bad_input() {
        BadInput(format!("{source}: {error}")).into()
    } else {
        error.into()
    }
}

/// `camp plan`.
pub fn plan(args: &PlanArgs) -> Result<()> {
    let mut outputs: Vec<(&str, &Path)> = Vec::new();
    outputs.extend(args.output.iter().map(|p| ("--output", p.as_path())));
    outputs.extend(args.explain.iter().map(|p| ("--explain", p.as_path())));
    outputs.extend(args.plot.iter().map(|p| ("--plot", p.as_path())));
    outputs.extend(
        args.plot_cspace
            .iter()
            .map(|p| ("--plot-cspace", p.as_path())),
    );
    check_outputs(&[("the scenario", &args.scenario)], &outputs)?;
    let world = load_scenario(&args.scenario)?;
    let cspace = check_figures(&world, args)?;
    let request = args.request()?;
    let speeds = args.speeds.resolve(world.paths().len())?;
    let least_outage = || {
        least(
            &world,
            &args.least_request(&request),
            &speeds,
            &args.scenario,
        )
    };
    let (plan, summary) = match args.objective {
        ObjectiveArg::LeastOutage => {
            let least = least_outage()?;
            let plan = least.plan();
            let summary = least_summary(&least, &plan);
            (plan, summary)
        }
        ObjectiveArg::Connected => {
            let answer = solve(&world, &request, &args.scenario)?;
            if let (Some(path), Some(explanation)) = (&args.explain, answer.explanation()) {
                let dot = matches!(
                    path.extension().and_then(|e| e.to_str()),
                    Some("dot" | "gv")
                );
                let text = if dot {
                    explanation.dot()
                } else {
                    serde_json::to_string_pretty(&explanation)? + "\n"
                };
                write_output(Some(path), text.as_bytes())?;
            } else if let Some(path) = &args.explain {
                crate::note(&format!(
                    "warning: --explain {}: not written, no cell was explored (an end is not \
                     connected)\n",
                    path.display()
                ));
            }
            let summary = summary(&answer);
            match summary {
                // An end out of connection leaves the least-outage planners nothing to do.
                Err(unsolved)
                    if args.on_infeasible == OnInfeasible::LeastOutage
                        && !matches!(answer.status, Status::Infeasible(Infeasibility::End(_))) =>
                {
                    let least = least_outage()?;
                    let mut plan = least.plan();
                    plan.reason = answer.plan().reason;
                    let next = least_summary(&least, &plan);
                    match next {
                        // The RRT gave up, but the anytime search found a connected plan.
                        Ok(next) if plan.status == PlanStatus::Solved => (plan, Ok(next)),
                        next => {
                            let next = next.unwrap_or_else(|e| e.to_string());
                            (plan, Err(unsolved.and(&next)))
                        }
                    }
                }
                summary => (answer.plan(), summary),
            }
        }
    };
    let mut plan = plan;
    if args.no_timing {
        plan.stats.seconds = None;
    }
    let text = serde_json::to_string_pretty(&plan)? + "\n";
    if let Some(path) = &args.output {
        write_output(Some(path), text.as_bytes())?;
    }
    let json_out = args.output.is_none() || args.json;
    if json_out {
        emit(&text)?;
    }
    if matches!(plan.status, PlanStatus::Solved | PlanStatus::LeastOutage) {
        draw_plan(&world, &plan, args, cspace)?;
    }
    match summary {
        Ok(summary) if json_out => {
            crate::note(&summary);
            Ok(())
        }
        Ok(summary) => emit(&summary),
        Err(unsolved) => Err(unsolved.into()),
    }
}

/// Plans for the least outage as `request` asks, with a spinner.
fn least(world: &World, request: &Request, speeds: &[f64], scenario: &Path) -> Result<LeastAnswer> {
    let bar = crate::progress::bar(None, "{spinner} planning for the least outage [{elapsed}]");
    bar.enable_steady_tick(Duration::from_millis(200));
    let answer = planner::least_outage(world, request, speeds);
    bar.finish_and_clear();
    answer.map_err(|e| planner_error(e, &scenario.display()))
}

/// The summary of a least-outage plan, or why there is none.
fn least_summary(least: &LeastAnswer, plan: &Plan) -> std::result::Result<String, Unsolved> {
    let seconds = plan.stats.seconds.unwrap_or_default();
    let cost = least.cost();
    let budget = least.budget.map(|b| b.name());
    if least.waypoints.is_empty() {
        return Err(Unsolved::GaveUp(format!(
            "gave up after {seconds:.1} s ({} budget) without a least-outage plan",
            budget.unwrap_or("time")
        )));
    }
    let found = match (&least.method, least.lower_bound_s, budget) {
        (Method::Exact, Some(_), _) => "the least-outage plan (optimal)".to_string(),
        (Method::Exact, None, _) => {
            "a least-outage plan (optimal for the obstacles' convex hulls; an obstacle is not \
             convex)"
                .to_string()
        }
        (_, _, Some(b)) => format!("the best plan the anytime search found ({b} budget spent)"),
        _ => "a connected plan, found by the anytime search".to_string(),
    };
    let mut text = format!(
        "{found} in {seconds:.3} s: longest outage {:.6} s, {:.6} s disconnected in all, {} \
         outages, {} waypoints\n",
        cost.longest_s,
        cost.total_s,
        least.outages.len(),
        least.waypoints.len()
    );
    for o in &least.outages {
        text += &format!("  {o}\n");
    }
    Ok(text)
}

/// The figure flags, checked before a search that may be long: folders to write in, and
/// whether the configuration space can be drawn (2 or 3 robots; otherwise a warning).
fn check_figures(world: &World, args: &PlanArgs) -> Result<bool> {
    let n = world.paths().len();
    for path in args.plot.iter().chain(&args.plot_cspace) {
        if let Some(folder) = path.parent().filter(|p| !p.as_os_str().is_empty())
            && !folder.is_dir()
        {
            return Err(BadInput(format!(
                "{}: cannot write: there is no folder {}",
                path.display(),
                folder.display()
            ))
            .into());
        }
    }
    let cspace = (2..=3).contains(&n);
    if !cspace && !args.plot_cspace.is_empty() {
        crate::note(&format!(
            "warning: --plot-cspace draws 2 or 3 robots; this scenario has {n}, so {} is not \
             drawn\n",
            args.plot_cspace
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    Ok(cspace)
}

/// The figures `camp plan --plot` and `--plot-cspace` (if `cspace`) ask for.
fn draw_plan(world: &World, plan: &Plan, args: &PlanArgs, cspace: bool) -> Result<()> {
    let n = world.paths().len();
    let name = args.scenario.file_name().map_or_else(
        || args.scenario.display().to_string(),
        |f| f.to_string_lossy().into(),
    );
    let exact = plan.method == Method::Exact;
    let switches = exact && plan.objective == Objective::Connected;
    if !args.plot.is_empty() {
        let (shots, title) = if switches {
            (
                switch_snapshots(world, plan),
                format!("{name}: the exact plan at each switch of topology"),
            )
        } else {
            (
                timed_snapshots(world, &plan.waypoints, args.snapshots),
                format!(
                    "{name}: the {} plan (red dashes: links down)",
                    match (exact, plan.objective) {
                        (true, _) => "exact least-outage",
                        (false, Objective::LeastOutage) => "anytime least-outage",
                        (false, Objective::Connected) => "RRT's",
                    }
                ),
            )
        };
        for path in &args.plot {
            scene::snapshots(path, &title, world, &shots, 4)?;
        }
    }
    let notion = if exact {
        Connectivity::Local
    } else {
        args.rrt.notion()
    };
    if cspace && !args.plot_cspace.is_empty() {
        let grid = if n == 2 { 120 } else { 36 };
        let blocked = camp_coord::movie::sample_cspace(world, notion, grid);
        let figure = scene::CSpaceFigure {
            lengths: &world.goal(),
            grid,
            blocked: &blocked,
            waypoints: &plan.waypoints,
        };
        let axes = if n == 3 {
            " (across: robot 0, depth: robot 1, up: robot 2)"
        } else {
            ""
        };
        for path in &args.plot_cspace {
            scene::cspace(path, &format!("{name}: configuration space{axes}"), &figure)?;
        }
    }
    Ok(())
}

/// Every pair's line of sight at `x`, open or blocked.
pub fn looks(world: &World, x: &[f64]) -> Vec<([usize; 2], Look)> {
    let links = world.links(x);
    pairs(world.paths().len())
        .map(|[i, j]| {
            (
                [i, j],
                if links.has(i, j) {
                    Look::Open
                } else {
                    Look::Blocked
                },
            )
        })
        .collect()
}

/// `count` evenly spaced instants of a plan timed at 1 m/s (the middle one alone for 1).
fn timed_snapshots(world: &World, waypoints: &[Vec<f64>], count: usize) -> Vec<Snapshot> {
    let speeds = vec![1.0; world.paths().len()];
    let plan = TimedPlan::new(world.clone(), waypoints.to_vec(), &speeds)
        .expect("a solved plan is a plan for its world");
    let end = plan.duration();
    (0..count)
        .map(|k| {
            let t = if count == 1 {
                0.5 * end
            } else {
                end * k as f64 / (count - 1) as f64
            };
            let x = plan.at(t).0;
            Snapshot {
                caption: format!("t = {t:.1} s"),
                robots: world.positions(&x),
                links: looks(world, &x),
            }
        })
        .collect()
}

/// The start, every switch of topology of an exact plan (what is given up dashed, what is
/// established wide, as in Fig 6.14), and the goal; lines of sight that are blocked are left out.
fn switch_snapshots(world: &World, plan: &Plan) -> Vec<Snapshot> {
    let sorted = |p: &[usize; 2]| [p[0].min(p[1]), p[0].max(p[1])];
    let shot = |caption: String, x: &[f64], up: &[[usize; 2]], new: &[[usize; 2]]| {
        let links = looks(world, x)
            .into_iter()
            .filter(|(_, look)| *look == Look::Open)
            .map(|(pair, look)| {
                if up.iter().any(|p| sorted(p) == pair) {
                    (pair, Look::GivenUp)
                } else if new.iter().any(|p| sorted(p) == pair) {
                    (pair, Look::Established)
                } else {
                    (pair, look)
                }
            })
            .collect();
        Snapshot {
            caption,
            robots: world.positions(x),
            links,
        }
    };
    let w = &plan.waypoints;
    let mut shots = vec![shot("start".into(), &w[0], &[], &[])];
    shots.extend(plan.switches.iter().map(|s| {
        shot(
            format!("{} -> {}", s.from, s.to),
            &w[s.waypoint],
            &s.gives_up,
            &s.establishes,
        )
    }));
    shots.push(shot("goal".into(), &w[w.len() - 1], &[], &[]));
    shots
}

impl PlanArgs {
    /// The least-outage search of the method of `request`, which stops after
    /// [`DEFAULT_LEAST_OUTAGE_S`] unless `--time-limit` says otherwise.
    fn least_request(&self, request: &Request) -> Request {
        let time_limit = Some(Duration::from_secs_f64(
            self.rrt.time_limit.unwrap_or(DEFAULT_LEAST_OUTAGE_S),
        ));
        match request {
            Request::Rrt {
                settings,
                connectivity,
            } => Request::Rrt {
                settings: Settings {
                    time_limit,
                    ..settings.clone()
                },
                connectivity: *connectivity,
            },
            Request::Exact(settings) => Request::Exact(cells::Settings {
                time_limit,
                ..*settings
            }),
        }
    }

    /// The planner and its budgets, checked against the flags given.
    fn request(&self) -> Result<Request> {
        let time_limit = Some(Duration::from_secs_f64(
            self.rrt.time_limit.unwrap_or(DEFAULT_TIME_LIMIT_S),
        ));
        if self.explain.is_some() && self.objective == ObjectiveArg::LeastOutage {
            return Err(BadInput(
                "--explain writes the exact method's cell graph of the connected problem; drop \
                 it or --objective least-outage"
                    .into(),
            )
            .into());
        }
        match self.method {
            MethodArg::Rrt if self.explain.is_some() || self.max_cells.is_some() => {
                Err(BadInput("--explain and --max-cells belong to --method exact".into()).into())
            }
            MethodArg::Rrt => Ok(self.rrt.request()),
            MethodArg::Exact if self.rrt.connectivity == Some(ConnectivityArg::General) => {
                Err(BadInput(
                    "the exact method plans under local connectivity (Definition 6.4.1); drop \
                     --connectivity general or use --method rrt"
                        .into(),
                )
                .into())
            }
            MethodArg::Exact => Ok(Request::Exact(cells::Settings {
                time_limit,
                max_cells: self.max_cells,
            })),
        }
    }
}

/// What the search did, in words.
fn searched(stats: &Stats) -> String {
    match stats {
        Stats::Rrt(s) => format!(
            "{} nodes, {} samples, {} outage queries",
            s.nodes, s.iterations, s.outage_queries
        ),
        Stats::Exact(s) => format!(
            "{} cells explored ({} n-cells in the graph), {} adjacency tests",
            s.cells_explored, s.nearest_cells, s.adjacency_tests
        ),
    }
}

/// The summary `camp plan` prints of a plan, or why there is none.
fn summary(answer: &Answer) -> std::result::Result<String, Unsolved> {
    let (stats, searched) = (&answer.stats, searched(&answer.stats));
    let seconds = stats.seconds();
    match (&answer.status, stats) {
        (Status::Solved(plan), Stats::Rrt(_)) => Ok(format!(
            "solved in {seconds:.3} s: {searched}; {} waypoints (verified)\n",
            plan.waypoints.len()
        )),
        (Status::Solved(plan), Stats::Exact(s)) => {
            let mut text = format!(
                "solved in {seconds:.3} s: {searched}; {} cells, {} waypoints (verified)\n",
                s.cells_on_path,
                plan.waypoints.len()
            );
            let pairs = |links: &[[usize; 2]]| {
                links
                    .iter()
                    .map(|[a, b]| format!("{a}-{b}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            if let Some(first) = plan.switches.first() {
                let cells: Vec<&str> = std::iter::once(first.from.as_str())
                    .chain(plan.switches.iter().map(|w| w.to.as_str()))
                    .collect();
                text += &format!("  cells: {}\n", cells.join(" -> "));
            }
            for w in &plan.switches {
                text += &format!(
                    "  at waypoint {}: {} -> {}, gives up {}, establishes {}\n",
                    w.waypoint,
                    w.from,
                    w.to,
                    pairs(&w.gives_up),
                    pairs(&w.establishes)
                );
            }
            Ok(text)
        }
        (Status::Infeasible(proof), _) => Err(Unsolved::Infeasible(format!(
            "infeasible, proved in {seconds:.3} s ({searched}): {proof}"
        ))),
        (
            Status::GaveUp {
                unverified: Some(waypoints),
                ..
            },
            _,
        ) => Err(Unsolved::GaveUp(format!(
            "gave up: the time limit ran out while verifying {}'s plan of {waypoints} waypoints \
             (the limit counts planning and verifying; raise --time-limit)",
            match stats {
                Stats::Rrt(_) => "the RRT",
                Stats::Exact(_) => "the exact planner",
            }
        ))),
        (Status::GaveUp { budget, .. }, Stats::Rrt(s)) => Err(Unsolved::GaveUp(format!(
            "gave up after {} nodes and {seconds:.1} s ({} budget) without reaching the goal; \
             the RRT cannot tell a hard problem from an unsolvable one (for parallel paths and \
             links by sight, try --method exact)",
            s.nodes,
            budget.name()
        ))),
        (Status::GaveUp { budget, .. }, Stats::Exact(_)) => Err(Unsolved::GaveUp(format!(
            "gave up after {seconds:.1} s ({} budget): {searched}, no answer yet",
            budget.name()
        ))),
    }
}

/// Check, independently of the planner, that every point of a plan is connected, and measure
/// every outage of one that is not.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// The scenario.
    pub scenario: PathBuf,
    /// The plan (JSON, as `camp plan -o` writes).
    pub plan: PathBuf,
    /// Check local connectivity (Definition 6.4.1) instead of general.
    #[arg(long)]
    pub local: bool,
    /// The robots' top speeds, which time the outages (as `camp trajectory` times the plan).
    #[command(flatten)]
    pub speeds: SpeedArgs,
    /// Print the verdict as JSON, with every outage (start_s, duration_s, cut_off, down,
    /// obstacles).
    #[arg(long)]
    pub json: bool,
}

/// `camp verify`.
pub fn verify(args: &VerifyArgs) -> Result<()> {
    let world = load_scenario(&args.scenario)?;
    let plan = load_plan(&args.plan)?;
    let speeds = args.speeds.resolve_for(world.paths().len(), Some(&plan))?;
    let notion = if args.local {
        Connectivity::Local
    } else {
        Connectivity::General
    };
    let verdict = verdict(&world, &plan.waypoints, &speeds, notion)
        .map_err(|e| BadInput(format!("{}: {e}", args.plan.display())))?;
    if args.json {
        print_json(&verdict)?;
    } else if verdict.connected {
        emit(&format!(
            "connected throughout: {} segments, {} configurations tested\n",
            verdict.segments, verdict.tests
        ))?;
    } else {
        let lines: String = verdict.outages.iter().map(|o| format!("{o}\n")).collect();
        emit(&lines)?;
    }
    match verdict.outage {
        Some(e) => Err(Unsolved::Disconnected(format!("{}: {e}", args.plan.display())).into()),
        None => Ok(()),
    }
}

/// Time a plan under per-robot speed bounds: one CSV per robot.
#[derive(Debug, Args)]
pub struct TrajectoryArgs {
    /// The scenario.
    pub scenario: PathBuf,
    /// The plan.
    pub plan: PathBuf,
    #[command(flatten)]
    pub speeds: SpeedArgs,
    /// Write robot_<i>.csv here (the folder is created), one row where the robot is at a
    /// waypoint or passes a vertex of its path: time_s (since the start), arc_length_m (along
    /// its path), x_m and y_m (its position), speed_m_per_s (its speed from this row until the
    /// next; 0 on the last row). Between rows it moves at that speed along one straight piece.
    /// Without it, only a summary is printed.
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Print the waypoint times as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct Timing {
    duration_s: f64,
    waypoint_times_s: Vec<f64>,
}

/// `camp trajectory`.
pub fn trajectory(args: &TrajectoryArgs) -> Result<()> {
    let world = load_scenario(&args.scenario)?;
    let plan = load_plan(&args.plan)?;
    let speeds = args.speeds.resolve_for(world.paths().len(), Some(&plan))?;
    let files: Vec<PathBuf> = match &args.output {
        Some(dir) => (0..speeds.len())
            .map(|r| dir.join(format!("robot_{r}.csv")))
            .collect(),
        None => Vec::new(),
    };
    let outputs: Vec<(&str, &Path)> = files.iter().map(|f| ("--output", f.as_path())).collect();
    check_outputs(
        &[("the scenario", &args.scenario), ("the plan", &args.plan)],
        &outputs,
    )?;
    let verdict = Verifier::new(&world, Connectivity::General).plan(&plan.waypoints);
    if let Err(e) = &verdict
        && !matches!(e, PlanError::Outage { .. })
    {
        return Err(BadInput(format!("{}: {e}", args.plan.display())).into());
    }
    let timed = TimedPlan::new(world, plan.waypoints, &speeds)
        .expect("the verifier checked the plan's shape");
    let times = timed.times();
    if let Err(
        e @ PlanError::Outage {
            segment, fraction, ..
        },
    ) = verdict
        && plan.status != PlanStatus::LeastOutage
    {
        // (A plan of one waypoint has one time.)
        let t0 = times[segment];
        let t = t0 + fraction * (times.get(segment + 1).copied().unwrap_or(t0) - t0);
        return Err(Unsolved::Disconnected(format!(
            "{}: {e}; {t:.3} s into the plan at these speeds",
            args.plan.display()
        ))
        .into());
    }
    if let Some(dir) = &args.output {
        std::fs::create_dir_all(dir)
            .map_err(|e| BadInput(format!("{}: cannot create: {e}", dir.display())))?;
        for (file, t) in files.iter().zip(&timed.trajectories()) {
            write_output(Some(file), &csv_of(&t.samples)?)?;
        }
    }
    let duration_s = timed.duration();
    if args.json {
        print_json(&Timing {
            duration_s,
            waypoint_times_s: times.to_vec(),
        })
    } else {
        emit(&format!(
            "{} waypoints in {duration_s:.2} s{}\n",
            timed.waypoints().len(),
            args.output
                .as_ref()
                .map(|d| format!("; trajectories in {}", d.display()))
                .unwrap_or_default()
        ))
    }
}

/// Write scenario files.
#[derive(Debug, Subcommand)]
pub enum ScenarioCommand {
    /// The random scenarios of Figs 6.8-6.11: parallel paths with triangles between them.
    Corridors(CorridorArgs),
    /// Straight, non-parallel paths across a field of random obstacles whose count grows with
    /// the area.
    Field(FieldArgs),
}

/// The corridor generator's parameters (the thesis' experiment: 5 paths, 2 triangles per
/// corridor, side 20 % or 50 % of the spacing).
#[derive(Debug, Clone, Args)]
pub struct CorridorArgs {
    /// Parallel paths.
    #[arg(long, default_value_t = 5, value_parser = flags::count(2..=MAX_ROBOTS))]
    pub paths: usize,
    /// Distance between neighbouring paths, m.
    #[arg(long, default_value_t = 1.0, value_parser = flags::real(MIN_SPACING, MAX_COORDINATE))]
    pub spacing: f64,
    /// Path length, m.
    #[arg(long, default_value_t = 10.0, value_parser = flags::above(0.0, MAX_COORDINATE))]
    pub length: f64,
    /// Triangles per corridor.
    #[arg(long, default_value_t = 2, value_parser = flags::count(0..=MAX_TRIANGLES))]
    pub triangles: usize,
    /// Triangles in all instead, spread over the corridors as evenly as possible.
    #[arg(long, conflicts_with = "triangles", value_parser = flags::count(0..=MAX_TRIANGLES))]
    pub obstacles: Option<usize>,
    /// Triangle side as a fraction of the spacing (the thesis: 0.2 small, 0.5 large).
    #[arg(long, default_value_t = 0.2, value_parser = flags::open(0.0, 1.0))]
    pub base: f64,
    /// No triangle centre closer than this to either end of the paths, m.
    #[arg(long, default_value_t = 1.0, value_parser = flags::real(0.0, MAX_COORDINATE))]
    pub margin: f64,
    /// The seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write the scenario (TOML) here instead of stdout.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

impl CorridorArgs {
    /// The generator, checked.
    pub fn generator(&self) -> Result<Generator> {
        let spec = Corridors {
            paths: self.paths,
            spacing_m: self.spacing,
            length_m: self.length,
            triangles: self.obstacles.unwrap_or(self.triangles * (self.paths - 1)),
            base: self.base,
            margin_m: self.margin,
        };
        Generator::corridors(spec).map_err(corridor_error)
    }
}

/// A generator's complaint about a draw, with the flags that set what it names.
pub fn draw_error(error: DrawError) -> anyhow::Error {
    match error {
        DrawError::Corridors(e) => corridor_error(e),
        DrawError::Field(e) => field_error(e),
        e @ DrawError::World(_) => e.into(),
    }
}

/// A corridor generator's complaint, with the flags that set what it names.
fn corridor_error(error: CorridorError) -> anyhow::Error {
    let flag = match &error {
        CorridorError::Value(OutOfRange { field, .. }) if *field == "triangles" => {
            "--triangles or --obstacles".into()
        }
        CorridorError::Value(e) => flag_of(e),
        CorridorError::NoDraw { .. } => "--spacing, --length, --margin and --base".into(),
    };
    set_by(error, &flag)
}

/// The flag that sets a generator's field: its name without the unit (`spacing_m` is
/// `--spacing`, `density_per_m2` `--density`).
fn flag_of(e: &OutOfRange) -> String {
    let name = e.field.trim_end_matches("_per_m2").trim_end_matches("_m");
    format!("--{}", name.replace('_', "-"))
}

/// `error` for the user, naming the flags to change.
fn set_by(error: impl std::fmt::Display, flags: &str) -> anyhow::Error {
    BadInput(format!("{error} (set by {flags})")).into()
}

/// The field generator's parameters, defaulting to `Field::default()`.
#[derive(Debug, Clone, Args)]
pub struct FieldArgs {
    /// Paths, one per robot.
    #[arg(long, default_value_t = Field::default().paths,
          value_parser = flags::count(2..=MAX_ROBOTS))]
    pub paths: usize,
    /// Field length, from the starts (left edge) to the goals (right edge), m.
    #[arg(long, default_value_t = Field::default().length_m,
          value_parser = flags::real(MIN_LENGTH, MAX_COORDINATE))]
    pub length: f64,
    /// Field height per path, m.
    #[arg(long, default_value_t = Field::default().spacing_m,
          value_parser = flags::real(MIN_SPACING, MAX_COORDINATE))]
    pub spacing: f64,
    /// Obstacles per square metre of the field: their number is density x area, rounded.
    #[arg(long, default_value_t = Field::default().density_per_m2,
          value_parser = flags::real(0.0, MAX_DENSITY))]
    pub density: f64,
    /// Obstacle size: the diameter of the circle its corners lie on, m.
    #[arg(long, default_value_t = Field::default().size_m,
          value_parser = flags::real(MIN_SIZE, MAX_COORDINATE))]
    pub size: f64,
    /// No obstacle closer than this to the left or right edge, m.
    #[arg(long, default_value_t = Field::default().margin_m,
          value_parser = flags::real(MIN_CLEARANCE, MAX_COORDINATE))]
    pub margin: f64,
    /// The seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write the scenario (TOML) here instead of stdout.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

impl FieldArgs {
    /// The generator, checked.
    pub fn generator(&self) -> Result<Generator> {
        let spec = Field {
            paths: self.paths,
            spacing_m: self.spacing,
            length_m: self.length,
            density_per_m2: self.density,
            size_m: self.size,
            margin_m: self.margin,
        };
        Generator::field(spec).map_err(field_error)
    }
}

/// A field generator's complaint, with the flags that set what it names.
fn field_error(error: FieldError) -> anyhow::Error {
    let flag = match &error {
        FieldError::Value(e) => flag_of(e),
        FieldError::NoDraw { .. } => "--size, --density and --spacing".into(),
    };
    set_by(error, &flag)
}

/// `camp scenario`: the generated scenario, named with its seed.
pub fn scenario(command: &ScenarioCommand) -> Result<()> {
    let (generator, seed, output) = match command {
        ScenarioCommand::Corridors(args) => (args.generator()?, args.seed, &args.output),
        ScenarioCommand::Field(args) => (args.generator()?, args.seed, &args.output),
    };
    let mut s = generator.scenario(seed, 0).map_err(draw_error)?;
    s.name = format!("{} (seed {seed})", s.name);
    write_output(output.as_deref(), s.to_toml().as_bytes())
}
