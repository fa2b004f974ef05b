//! `camp bench`: whole experiments with timing statistics. `camp bench plan` is the experiment
//! of Figs 6.8-6.11: the RRT on 100 random corridor scenarios (or one scenario 100 times), and
//! over team sizes the cost of its outage queries.
//! `camp bench exact` measures the exact planner of Section 6.4 against the number of robots and
//! obstacles.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use camp_coord::cells;
use camp_coord::connectivity::Connectivity;
use camp_coord::outage::{Counts, ExactDetector, OutageDetector, Reach};
use camp_coord::planner::{self, Budget, Request, Stats, Status};
use camp_coord::rrt;
use camp_coord::world::World;
use clap::{Args, Subcommand, ValueEnum};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::coord::{
    CorridorArgs, DEFAULT_TIME_LIMIT_S, FieldArgs, MAX_TIME_LIMIT_S, RrtArgs, VariantArg,
    corridor_error, field_error, planner_error,
};
use crate::plot::{PALETTE, Panel, Series, Style, figure_file, histogram, loglog};
use crate::{BadInput, check_outputs, csv_of, emit, flags, print_json, write_output};

/// Experiments.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// The RRT on random corridor scenarios (Figs 6.8-6.11): success rate and solution times.
    Plan(PlanBenchArgs),
    /// The exact planner on random parallel-path scenarios (Section 6.4): answers, times and
    /// cells explored against the number of robots and obstacles, optionally cross-checked
    /// against the RRT under local connectivity.
    Exact(ExactBenchArgs),
}

/// `camp bench exact`.
#[derive(Debug, Args)]
pub struct ExactBenchArgs {
    /// Parallel paths, comma-separated for a sweep.
    #[arg(long, value_delimiter = ',', default_values_t = [6],
          value_parser = flags::count(2..=camp_coord::connectivity::MAX_ROBOTS))]
    pub paths: Vec<usize>,
    /// Triangles in all, spread over the corridors, comma-separated for a sweep.
    #[arg(long, value_delimiter = ',', default_values_t = [10],
          value_parser = flags::count(0..=camp_coord::scenario::MAX_TRIANGLES))]
    pub obstacles: Vec<usize>,
    /// Triangle side as a fraction of the 1 m path spacing.
    #[arg(long, default_value_t = 0.5, value_parser = flags::open(0.0, 1.0))]
    pub base: f64,
    /// Path length, m.
    #[arg(long, default_value_t = 10.0, value_parser = flags::real(2.0, 1e6))]
    pub length: f64,
    /// Trials per combination.
    #[arg(long, default_value_t = 20, value_parser = flags::count(1..=MAX_TRIALS))]
    pub trials: usize,
    /// Trial t's scenario comes from stream t of this seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Give up on a trial after this many seconds of planning and verifying.
    #[arg(long, default_value_t = DEFAULT_TIME_LIMIT_S,
          value_parser = flags::above(0.0, MAX_TIME_LIMIT_S))]
    pub time_limit: f64,
    /// Also run the bidirectional RRT under local connectivity with this node budget, and
    /// count contradictions (an RRT plan where the exact method says infeasible).
    #[arg(long, value_parser = flags::count(2..=crate::coord::MAX_NODES))]
    pub crosscheck: Option<usize>,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// The most trials of an experiment.
const MAX_TRIALS: usize = 1_000_000;

/// One exact trial.
#[derive(Debug, Clone, Serialize)]
struct ExactTrial {
    paths: usize,
    obstacles: usize,
    trial: u64,
    /// "solved", "infeasible" or "gave_up".
    status: &'static str,
    seconds: f64,
    cells_explored: usize,
    nearest_cells: usize,
    cells_found: usize,
    adjacency_tests: usize,
    cells_on_path: usize,
    /// With --crosscheck: whether the RRT solved it ("" without).
    rrt: &'static str,
}

/// The statistics of one combination of paths and obstacles.
#[derive(Debug, Serialize)]
struct ExactSummary {
    paths: usize,
    obstacles: usize,
    trials: u64,
    solved: usize,
    infeasible: usize,
    gave_up: usize,
    median_seconds: f64,
    mean_seconds: f64,
    max_seconds: f64,
    mean_cells_explored: f64,
    mean_nearest_cells: f64,
    max_nearest_cells: usize,
    mean_cells_on_path: f64,
    rrt_solved: Option<usize>,
    contradictions: Option<usize>,
}

#[derive(Debug, Serialize)]
struct ExactReport {
    summaries: Vec<ExactSummary>,
    rows: Vec<ExactTrial>,
}

/// The two obstacle sizes of the thesis' experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Suite {
    /// Triangles of side 20 % of the path spacing (Fig 6.8: 100 % solved, mean 6.3 s).
    Small,
    /// Side 50 % (Fig 6.9: 89 % solved within 50 000 nodes, mean 78 s).
    Large,
}

/// The random scenarios of `camp bench plan`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Family {
    /// Parallel paths with triangles between them (`camp scenario corridors`, Figs 6.8-6.11).
    Corridors,
    /// Crossing paths over a field of random obstacles (`camp scenario field`, its defaults).
    Field,
}

/// One team size's scenario generator.
enum Generator {
    Corridors(camp_coord::scenario::Corridors),
    Field(camp_coord::scenario::Field),
}

impl Generator {
    /// The world of one draw.
    fn world(&self, rng: &mut ChaCha8Rng) -> Result<World> {
        let scenario = match self {
            Generator::Corridors(c) => c.generate(rng).map_err(corridor_error)?,
            Generator::Field(f) => f.generate(rng).map_err(field_error)?,
        };
        Ok(scenario.world()?)
    }
}

/// `camp bench plan`.
#[derive(Debug, Args)]
pub struct PlanBenchArgs {
    /// Which random scenarios.
    #[arg(long, value_enum, default_value_t = Family::Corridors)]
    pub scenario: Family,
    /// Which obstacle size (corridors).
    #[arg(long, value_enum, default_value_t = Suite::Small)]
    pub suite: Suite,
    /// Trials per team size.
    #[arg(long, default_value_t = 100, value_parser = flags::count(1..=MAX_TRIALS))]
    pub trials: usize,
    /// One scenario for every trial, so the spread is the RRT's alone (Figs 6.10, 6.11).
    #[arg(long)]
    pub same_scenario: bool,
    /// Parallel paths in each scenario, comma-separated for a sweep over team sizes.
    #[arg(long, value_delimiter = ',', default_values_t = [5],
          value_parser = flags::count(2..=camp_coord::connectivity::MAX_ROBOTS))]
    pub paths: Vec<usize>,
    /// Path length, m (with 1 m spacing; the field's width).
    #[arg(long, default_value_t = 10.0, value_parser = flags::above(0.0, 1e6))]
    pub length: f64,
    /// No triangle centre closer than this to either end of the paths, m (corridors).
    #[arg(long, default_value_t = 1.0, value_parser = flags::real(0.0, 1e6))]
    pub margin: f64,
    #[command(flatten)]
    pub rrt: RrtArgs,
    /// Trials run at once [default: one per core]. Nothing but the times depends on it (and
    /// what a --time-limit cuts short).
    #[arg(long, value_parser = flags::count(1..=MAX_THREADS))]
    pub threads: Option<usize>,
    /// Write a histogram of the solution times here (.svg or .png; repeat for more files; one
    /// team size).
    #[arg(long, value_parser = figure_file)]
    pub plot: Vec<PathBuf>,
    /// Write log-log plots of the outage query's cost and the solution time against the team
    /// size here (.svg or .png; repeat for more files).
    #[arg(long, value_parser = figure_file)]
    pub cost_plot: Vec<PathBuf>,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// The most `--threads`.
const MAX_THREADS: usize = 1024;

/// Where an experiment's results go.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Write one row per trial (CSV) here.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print the summaries and the trials as JSON.
    #[arg(long)]
    pub json: bool,
}

/// One trial.
#[derive(Debug, Clone, Default, Serialize)]
struct Trial {
    paths: usize,
    trial: u64,
    scenario_seed: u64,
    rrt_seed: u64,
    solved: bool,
    /// "nodes" or "time" when a budget ended the trial, empty when solved.
    exhausted: &'static str,
    seconds: f64,
    nodes: usize,
    iterations: u64,
    outage_queries: u64,
    /// Links the detector followed over the trial's queries.
    outage_links: u64,
    /// Time spent in the detector's queries, s.
    outage_seconds: f64,
    waypoints: usize,
}

/// The statistics of one team size; times and nodes over the solved trials.
#[derive(Debug, Serialize)]
struct Summary {
    paths: usize,
    scenario: String,
    suite: String,
    variant: String,
    trials: u64,
    solved: u64,
    success_rate: f64,
    median_seconds: f64,
    mean_seconds: f64,
    p95_seconds: f64,
    median_nodes: f64,
    mean_nodes: f64,
    p95_nodes: f64,
    outage_queries: u64,
    outage_queries_per_second: f64,
    /// The cost of one outage query over every trial's queries, µs.
    mean_query_us: f64,
    median_query_us: f64,
    /// Links the detector followed per query.
    links_per_query: f64,
    max_nodes: usize,
}

#[derive(Debug, Serialize)]
struct Report {
    summaries: Vec<Summary>,
    rows: Vec<Trial>,
}

/// The `q`-quantile of sorted `v` (linear interpolation); NaN when empty.
fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let h = q * (v.len() - 1) as f64;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    v[lo] + (h - lo as f64) * (v[hi] - v[lo])
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// An outage detector that times every query of the one it wraps.
struct Timed<D> {
    inner: D,
    /// Each query's wall time, µs.
    micros: Vec<f32>,
}

impl<D: OutageDetector> OutageDetector for Timed<D> {
    fn robots(&self) -> usize {
        self.inner.robots()
    }

    fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach {
        let started = Instant::now();
        let reach = self.inner.reach(x, y);
        self.micros
            .push((started.elapsed().as_secs_f64() * 1e6) as f32);
        reach
    }

    fn free(&mut self, x: &[f64]) -> bool {
        self.inner.free(x)
    }

    fn counts(&self) -> Counts {
        self.inner.counts()
    }
}

/// Runs one trial: the RRT on `world` with `rrt`, its plan verified; returns the row and each
/// query's time, µs.
fn trial(world: &World, rrt: &RrtArgs, mut row: Trial) -> Result<(Trial, Vec<f32>)> {
    let mut detector = Timed {
        inner: ExactDetector::new(world, rrt.notion()),
        micros: Vec::new(),
    };
    let answer = planner::solve_with(world, &rrt.request(), &mut detector, |_| {})
        .map_err(|e| planner_error(e, &"a generated scenario"))?;
    let Stats::Rrt(s) = answer.stats else {
        unreachable!("an RRT request has the RRT's stats")
    };
    (row.seconds, row.nodes, row.iterations) = (s.seconds, s.nodes, s.iterations);
    match &answer.status {
        Status::Solved(plan) => (row.solved, row.waypoints) = (true, plan.waypoints.len()),
        Status::GaveUp { budget, unverified } => {
            row.exhausted = match budget {
                Budget::Time => "time",
                Budget::Nodes | Budget::Cells => "nodes",
            };
            // The time ran out while verifying a plan: the trial used its whole budget.
            if unverified.is_some() {
                row.seconds = rrt.time_limit;
            }
        }
        Status::Infeasible(_) => unreachable!("the RRT proves nothing infeasible"),
    }
    let counts = detector.counts();
    (row.outage_queries, row.outage_links) = (counts.queries, counts.links);
    row.outage_seconds = detector.micros.iter().map(|&m| f64::from(m)).sum::<f64>() * 1e-6;
    Ok((row, detector.micros))
}

fn plan(args: &PlanBenchArgs) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> = args
        .plot
        .iter()
        .map(|p| ("--plot", p.as_path()))
        .chain(args.cost_plot.iter().map(|p| ("--cost-plot", p.as_path())))
        .chain(args.out.csv.iter().map(|p| ("--csv", p.as_path())))
        .collect();
    check_outputs(&[], &outputs)?;
    if !args.plot.is_empty() && args.paths.len() > 1 {
        return Err(BadInput(
            "--plot draws the solution times of one team size: give one --paths, or use \
             --cost-plot for a sweep"
                .into(),
        )
        .into());
    }
    let trials = args.trials as u64;
    let base = match args.suite {
        Suite::Small => 0.2,
        Suite::Large => 0.5,
    };
    let specs = args
        .paths
        .iter()
        .map(|&paths| match args.scenario {
            Family::Corridors => CorridorArgs {
                paths,
                spacing: 1.0,
                length: args.length,
                triangles: 2,
                obstacles: None,
                base,
                margin: args.margin,
                seed: args.rrt.seed,
                output: None,
            }
            .corridors()
            .map(Generator::Corridors),
            Family::Field => {
                let defaults = camp_coord::scenario::Field::default();
                FieldArgs {
                    paths,
                    length: args.length,
                    spacing: defaults.spacing_m,
                    density: defaults.density_per_m2,
                    size: defaults.size_m,
                    margin: defaults.margin_m,
                    seed: args.rrt.seed,
                    output: None,
                }
                .field()
                .map(Generator::Field)
            }
        })
        .collect::<Result<Vec<_>>>()?;
    let bar = crate::progress::bar(
        Some(trials * specs.len() as u64),
        "{bar:30} {pos}/{len} trials [{elapsed}]",
    );
    let jobs: Vec<(usize, u64)> = (0..specs.len())
        .flat_map(|k| (0..trials).map(move |t| (k, t)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("starting the trials' threads")?;
    let run = |&(k, t): &(usize, u64)| -> Result<(Trial, Vec<f32>)> {
        // Trial t's scenario comes from stream t of the seed (stream 0 for every trial with
        // --same-scenario); its RRT from seed + t.
        let stream = if args.same_scenario { 0 } else { t };
        let mut rng = ChaCha8Rng::seed_from_u64(args.rrt.seed);
        rng.set_stream(stream);
        let world = specs[k].world(&mut rng)?;
        let mut rrt = args.rrt.clone();
        rrt.seed = args.rrt.seed.wrapping_add(t);
        let row = Trial {
            paths: args.paths[k],
            trial: t,
            scenario_seed: stream,
            rrt_seed: rrt.seed,
            ..Trial::default()
        };
        let done = trial(&world, &rrt, row);
        bar.inc(1);
        done
    };
    let results = pool.install(|| jobs.par_iter().map(run).collect::<Result<Vec<_>>>())?;
    bar.finish_and_clear();
    let summaries: Vec<Summary> = args
        .paths
        .iter()
        .map(|&paths| {
            let of_size: Vec<&(Trial, Vec<f32>)> =
                results.iter().filter(|(r, _)| r.paths == paths).collect();
            summarize(args, paths, &of_size)
        })
        .collect();
    let rows: Vec<Trial> = results.into_iter().map(|(r, _)| r).collect();
    for path in &args.plot {
        times_histogram(args, path, &summaries[0], &rows)?;
    }
    for path in &args.cost_plot {
        cost_plot(path, &summaries)?;
    }
    if let Some(path) = &args.out.csv {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    if args.out.json {
        return print_json(&Report { summaries, rows });
    }
    let mut text = String::new();
    for s in &summaries {
        text += &format!(
            "{} paths, {}, {} variant: {}/{} solved ({:.0} %) within {} nodes\n\
             solved: time median {:.3} s, mean {:.3} s, p95 {:.3} s; nodes median {:.0}, mean \
             {:.0}, p95 {:.0}\n{} outage queries, {:.0} per second: median {:.1} us, mean {:.1} \
             us, {:.1} links followed per query\n",
            s.paths,
            s.scenario(),
            s.variant,
            s.solved,
            s.trials,
            100.0 * s.success_rate,
            s.max_nodes,
            s.median_seconds,
            s.mean_seconds,
            s.p95_seconds,
            s.median_nodes,
            s.mean_nodes,
            s.p95_nodes,
            s.outage_queries,
            s.outage_queries_per_second,
            s.median_query_us,
            s.mean_query_us,
            s.links_per_query,
        );
    }
    emit(&text)
}

/// The statistics of the trials of one team size.
impl Summary {
    /// The scenario as the text shows it: corridors with their suite (the triangles' size); a
    /// field has none.
    fn scenario(&self) -> String {
        match self.scenario.as_str() {
            "corridors" => format!("corridors ({} suite)", self.suite),
            other => other.to_string(),
        }
    }
}

fn summarize(args: &PlanBenchArgs, paths: usize, trials: &[&(Trial, Vec<f32>)]) -> Summary {
    let solved = |f: fn(&Trial) -> f64| {
        let mut v: Vec<f64> = trials
            .iter()
            .filter(|t| t.0.solved)
            .map(|t| f(&t.0))
            .collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let seconds = solved(|t| t.seconds);
    let nodes = solved(|t| t.nodes as f64);
    let mut micros: Vec<f64> = trials
        .iter()
        .flat_map(|t| t.1.iter().map(|&m| f64::from(m)))
        .collect();
    micros.sort_by(f64::total_cmp);
    let sum = |f: fn(&Trial) -> f64| trials.iter().map(|t| f(&t.0)).sum::<f64>();
    let queries = sum(|t| t.outage_queries as f64);
    Summary {
        paths,
        scenario: format!("{:?}", args.scenario).to_lowercase(),
        suite: format!("{:?}", args.suite).to_lowercase(),
        variant: format!("{:?}", args.rrt.variant).to_lowercase(),
        trials: trials.len() as u64,
        solved: seconds.len() as u64,
        success_rate: seconds.len() as f64 / trials.len() as f64,
        median_seconds: quantile(&seconds, 0.5),
        mean_seconds: mean(&seconds),
        p95_seconds: quantile(&seconds, 0.95),
        median_nodes: quantile(&nodes, 0.5),
        mean_nodes: mean(&nodes),
        p95_nodes: quantile(&nodes, 0.95),
        outage_queries: queries as u64,
        outage_queries_per_second: queries / sum(|t| t.seconds),
        mean_query_us: 1e6 * sum(|t| t.outage_seconds) / queries,
        median_query_us: quantile(&micros, 0.5),
        links_per_query: sum(|t| t.outage_links as f64) / queries,
        max_nodes: args.rrt.max_nodes,
    }
}

/// The histogram of the solved trials' times, titled with what the thesis reports for the
/// same experiment (Figs 6.8-6.11) when the thesis' variant ran.
fn times_histogram(
    args: &PlanBenchArgs,
    path: &std::path::Path,
    summary: &Summary,
    rows: &[Trial],
) -> Result<()> {
    let thesis = match (args.suite, args.same_scenario) {
        (Suite::Small, false) => "; thesis: 100 % solved, mean 6.3 s",
        (Suite::Large, false) => "; thesis: 89 % solved, mean 78 s",
        (Suite::Small, true) => "; thesis: 97 % solved",
        (Suite::Large, true) => "; thesis: 98 % solved",
    };
    let title = format!(
        "{} triangles, {} RRT: {} of {} solved, mean {:.3} s{}",
        summary.suite,
        summary.variant,
        summary.solved,
        summary.trials,
        summary.mean_seconds,
        if args.rrt.variant == VariantArg::Thesis {
            thesis
        } else {
            ""
        }
    );
    let seconds: Vec<f64> = rows
        .iter()
        .filter(|r| r.solved)
        .map(|r| r.seconds)
        .collect();
    histogram(path, &title, "solution time (s)", &seconds, 20)
}

/// Log-log plots against the team size: the outage query's cost, and the solution time.
fn cost_plot(path: &std::path::Path, summaries: &[Summary]) -> Result<()> {
    let series = |label: &str, color, f: fn(&Summary) -> f64| Series {
        label: label.into(),
        points: summaries
            .iter()
            .map(|s| (s.paths as f64, f(s)))
            .filter(|p| p.1 > 0.0 && p.1.is_finite())
            .collect(),
        color,
        style: Style::Line,
    };
    let panels = [
        Panel {
            y_label: "outage query (us)".into(),
            series: vec![
                series("median", PALETTE[0], |s| s.median_query_us),
                series("mean", PALETTE[1], |s| s.mean_query_us),
            ],
        },
        Panel {
            y_label: "solution time (s)".into(),
            series: vec![
                series("median", PALETTE[0], |s| s.median_seconds),
                series("p95", PALETTE[1], |s| s.p95_seconds),
            ],
        },
    ];
    let s = &summaries[0];
    let title = format!(
        "{} RRT on {}: cost against the team size",
        s.variant,
        s.scenario()
    );
    loglog(path, &title, "robots", &panels)
}

fn exact(args: &ExactBenchArgs) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> = args
        .out
        .csv
        .iter()
        .map(|p| ("--csv", p.as_path()))
        .collect();
    check_outputs(&[], &outputs)?;
    let trials = args.trials as u64;
    let combinations: Vec<(usize, usize)> = args
        .paths
        .iter()
        .flat_map(|&n| args.obstacles.iter().map(move |&m| (n, m)))
        .collect();
    let mut specs = Vec::new();
    for &(paths, obstacles) in &combinations {
        let corridors = CorridorArgs {
            paths,
            spacing: 1.0,
            length: args.length,
            triangles: 2,
            obstacles: Some(obstacles),
            base: args.base,
            margin: 1.0,
            seed: args.seed,
            output: None,
        }
        .corridors()?;
        specs.push(corridors);
    }
    let bar = crate::progress::bar(
        Some(trials * combinations.len() as u64),
        "{bar:30} {pos}/{len} trials, {msg} [{elapsed}]",
    );
    let mut rows = Vec::new();
    let mut summaries = Vec::new();
    for (&(paths, obstacles), spec) in combinations.iter().zip(&specs) {
        let first = rows.len();
        for trial in 0..trials {
            let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
            rng.set_stream(trial);
            let world = spec.generate(&mut rng).map_err(corridor_error)?.world()?;
            let local = |x: &[f64]| world.free(x, Connectivity::Local);
            if !local(&vec![0.0; paths]) || !local(&world.goal()) {
                bar.inc(1);
                continue;
            }
            // The time limit counts the search and the check of its plan.
            let request = Request::Exact(cells::Settings {
                time_limit: Some(Duration::from_secs_f64(args.time_limit)),
                max_cells: None,
            });
            let answer = planner::solve(&world, &request, |_| {})
                .map_err(|e| planner_error(e, &format!("corridor trial {trial}")))?;
            let rrt = match args.crosscheck {
                None => "",
                Some(max_nodes) => {
                    let request = Request::Rrt {
                        settings: rrt::Settings {
                            variant: rrt::Variant::Bidirectional,
                            max_nodes,
                            seed: trial,
                            ..rrt::Settings::default()
                        },
                        connectivity: Connectivity::Local,
                    };
                    let crosscheck = planner::solve(&world, &request, |_| {})
                        .map_err(|e| planner_error(e, &format!("corridor trial {trial}")))?;
                    match crosscheck.status {
                        Status::Solved(_) => "solved",
                        _ => "gave_up",
                    }
                }
            };
            let Stats::Exact(s) = answer.stats else {
                unreachable!("an exact request has the exact planner's stats")
            };
            rows.push(ExactTrial {
                paths,
                obstacles,
                trial,
                status: match answer.status {
                    Status::Solved(_) => "solved",
                    Status::Infeasible(_) => "infeasible",
                    Status::GaveUp { .. } => "gave_up",
                },
                seconds: s.seconds,
                cells_explored: s.cells_explored,
                nearest_cells: s.nearest_cells,
                cells_found: s.cells_found,
                adjacency_tests: s.adjacency_tests,
                cells_on_path: s.cells_on_path,
                rrt,
            });
            bar.inc(1);
            bar.set_message(format!("N = {paths}, M = {obstacles}"));
        }
        let these = &rows[first..];
        let count = |status: &str| these.iter().filter(|r| r.status == status).count();
        let mut seconds: Vec<f64> = these.iter().map(|r| r.seconds).collect();
        seconds.sort_by(f64::total_cmp);
        let mean_of =
            |f: &dyn Fn(&ExactTrial) -> f64| mean(&these.iter().map(f).collect::<Vec<_>>());
        let solved_paths: Vec<f64> = these
            .iter()
            .filter(|r| r.status == "solved")
            .map(|r| r.cells_on_path as f64)
            .collect();
        summaries.push(ExactSummary {
            paths,
            obstacles,
            trials: these.len() as u64,
            solved: count("solved"),
            infeasible: count("infeasible"),
            gave_up: count("gave_up"),
            median_seconds: quantile(&seconds, 0.5),
            mean_seconds: mean(&seconds),
            max_seconds: seconds.last().copied().unwrap_or(f64::NAN),
            mean_cells_explored: mean_of(&|r| r.cells_explored as f64),
            mean_nearest_cells: mean_of(&|r| r.nearest_cells as f64),
            max_nearest_cells: these.iter().map(|r| r.nearest_cells).max().unwrap_or(0),
            mean_cells_on_path: mean(&solved_paths),
            rrt_solved: args
                .crosscheck
                .map(|_| these.iter().filter(|r| r.rrt == "solved").count()),
            contradictions: args.crosscheck.map(|_| {
                these
                    .iter()
                    .filter(|r| r.rrt == "solved" && r.status != "solved")
                    .count()
            }),
        });
    }
    bar.finish_and_clear();
    if let Some(path) = &args.out.csv {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    if args.out.json {
        return print_json(&ExactReport { summaries, rows });
    }
    let mut text = String::from(
        "paths obstacles trials solved infeasible gave_up  median_s   mean_s    max_s  \
         cells  n-cells (max)  path\n",
    );
    for s in &summaries {
        text += &format!(
            "{:>5} {:>9} {:>6} {:>6} {:>10} {:>7} {:>9.4} {:>8.4} {:>8.3} {:>6.0} {:>8.0} ({:>3}) {:>5}\n",
            s.paths,
            s.obstacles,
            s.trials,
            s.solved,
            s.infeasible,
            s.gave_up,
            s.median_seconds,
            s.mean_seconds,
            s.max_seconds,
            s.mean_cells_explored,
            s.mean_nearest_cells,
            s.max_nearest_cells,
            if s.solved > 0 {
                format!("{:.1}", s.mean_cells_on_path)
            } else {
                "-".into()
            }
        );
        if let (Some(solved), Some(bad)) = (s.rrt_solved, s.contradictions) {
            text += &format!(
                "      RRT (local, {} nodes) solved {solved} of the {} solvable; contradictions: {bad}\n",
                args.crosscheck.unwrap_or_default(),
                s.solved
            );
        }
    }
    emit(&text)
}

/// Runs a `camp bench` command.
pub fn run(command: &BenchCommand) -> Result<()> {
    match command {
        BenchCommand::Plan(args) => plan(args),
        BenchCommand::Exact(args) => exact(args),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.95), 4.8);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert!(quantile(&[], 0.5).is_nan());
    }
}
