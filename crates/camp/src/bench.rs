//! `camp bench`: whole experiments with timing statistics. `camp bench plan` is the experiment
//! of Figs 6.8-6.11: the RRT on 100 random corridor scenarios (or one scenario 100 times).
//! `camp bench exact` measures the exact planner of Section 6.4 against the number of robots and
//! obstacles.

use std::path::PathBuf;

use anyhow::{Context, Result};
use camp_coord::cells;
use camp_coord::connectivity::Connectivity;
use camp_coord::outage::ExactDetector;
use camp_coord::rrt::{self, Budget, Status};
use camp_coord::verify::Verifier;
use clap::{Args, Subcommand, ValueEnum};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::coord::{
    CorridorArgs, DEFAULT_TIME_LIMIT_S, MAX_TIME_LIMIT_S, RrtArgs, VariantArg, corridor_error,
    deadline, gave_up, left, solve,
};
use crate::plot::{figure_file, histogram};
use crate::{check_outputs, csv_of, emit, flags, print_json, write_output};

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

/// `camp bench plan`.
#[derive(Debug, Args)]
pub struct PlanBenchArgs {
    /// Which obstacle size.
    #[arg(long, value_enum, default_value_t = Suite::Small)]
    pub suite: Suite,
    /// Trials.
    #[arg(long, default_value_t = 100, value_parser = flags::count(1..=MAX_TRIALS))]
    pub trials: usize,
    /// One scenario for every trial, so the spread is the RRT's alone (Figs 6.10, 6.11).
    #[arg(long)]
    pub same_scenario: bool,
    /// Parallel paths in each scenario.
    #[arg(long, default_value_t = 5,
          value_parser = flags::count(2..=camp_coord::connectivity::MAX_ROBOTS))]
    pub paths: usize,
    /// Path length, m (with 1 m spacing).
    #[arg(long, default_value_t = 10.0, value_parser = flags::above(0.0, 1e6))]
    pub length: f64,
    /// No triangle centre closer than this to either end of the paths, m.
    #[arg(long, default_value_t = 1.0, value_parser = flags::real(0.0, 1e6))]
    pub margin: f64,
    #[command(flatten)]
    pub rrt: RrtArgs,
    /// Write a histogram of the solution times here (.svg or .png; repeat for more files).
    #[arg(long, value_parser = figure_file)]
    pub plot: Vec<PathBuf>,
    #[command(flatten)]
    pub out: OutputArgs,
}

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
#[derive(Debug, Clone, Serialize)]
struct Trial {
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
    waypoints: usize,
}

/// The experiment's statistics; times and nodes over the solved trials.
#[derive(Debug, Serialize)]
struct Summary {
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
    max_nodes: usize,
}

#[derive(Debug, Serialize)]
struct Report {
    summary: Summary,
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

fn plan(args: &PlanBenchArgs) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> = args
        .plot
        .iter()
        .map(|p| ("--plot", p.as_path()))
        .chain(args.out.csv.iter().map(|p| ("--csv", p.as_path())))
        .collect();
    check_outputs(&[], &outputs)?;
    let trials = args.trials as u64;
    let corridors = CorridorArgs {
        paths: args.paths,
        spacing: 1.0,
        length: args.length,
        triangles: 2,
        obstacles: None,
        base: match args.suite {
            Suite::Small => 0.2,
            Suite::Large => 0.5,
        },
        margin: args.margin,
        seed: args.rrt.seed,
        output: None,
    }
    .corridors()?;
    let bar = crate::progress::bar(
        Some(trials),
        "{bar:30} {pos}/{len} trials, {msg} [{elapsed}]",
    );
    let mut rows = Vec::new();
    for trial in 0..trials {
        // Trial t's scenario comes from stream t of the seed (stream 0 for every trial with
        // --same-scenario); its RRT from seed + t.
        let stream = if args.same_scenario { 0 } else { trial };
        let mut rng = ChaCha8Rng::seed_from_u64(args.rrt.seed);
        rng.set_stream(stream);
        let world = corridors
            .generate(&mut rng)
            .map_err(corridor_error)?
            .world()?;
        let mut rrt = args.rrt.clone();
        rrt.seed = args.rrt.seed.wrapping_add(trial);
        let row = match solve(&world, &rrt, false) {
            Ok(outcome) => {
                let s = outcome.stats;
                Trial {
                    trial,
                    scenario_seed: stream,
                    rrt_seed: rrt.seed,
                    solved: outcome.status == Status::Solved,
                    exhausted: match outcome.exhausted {
                        None => "",
                        Some(Budget::Nodes) => "nodes",
                        Some(Budget::Time) => "time",
                    },
                    seconds: s.seconds,
                    nodes: s.nodes,
                    iterations: s.iterations,
                    outage_queries: s.outage_queries,
                    waypoints: outcome.waypoints.len(),
                }
            }
            // The time ran out while verifying a plan: not solved within the budget.
            Err(e) if gave_up(&e).is_some() => Trial {
                trial,
                scenario_seed: stream,
                rrt_seed: rrt.seed,
                solved: false,
                exhausted: "time",
                seconds: rrt.time_limit,
                nodes: 0,
                iterations: 0,
                outage_queries: 0,
                waypoints: 0,
            },
            Err(e) => return Err(e),
        };
        rows.push(row);
        let solved = rows.iter().filter(|r| r.solved).count();
        bar.inc(1);
        bar.set_message(format!("{solved} solved"));
    }
    bar.finish_and_clear();
    let mut seconds: Vec<f64> = rows
        .iter()
        .filter(|r| r.solved)
        .map(|r| r.seconds)
        .collect();
    let mut nodes: Vec<f64> = rows
        .iter()
        .filter(|r| r.solved)
        .map(|r| r.nodes as f64)
        .collect();
    seconds.sort_by(f64::total_cmp);
    nodes.sort_by(f64::total_cmp);
    let queries: u64 = rows.iter().map(|r| r.outage_queries).sum();
    let total_seconds: f64 = rows.iter().map(|r| r.seconds).sum();
    let summary = Summary {
        suite: format!("{:?}", args.suite).to_lowercase(),
        variant: format!("{:?}", args.rrt.variant).to_lowercase(),
        trials,
        solved: seconds.len() as u64,
        success_rate: seconds.len() as f64 / trials as f64,
        median_seconds: quantile(&seconds, 0.5),
        mean_seconds: mean(&seconds),
        p95_seconds: quantile(&seconds, 0.95),
        median_nodes: quantile(&nodes, 0.5),
        mean_nodes: mean(&nodes),
        p95_nodes: quantile(&nodes, 0.95),
        outage_queries: queries,
        outage_queries_per_second: queries as f64 / total_seconds,
        max_nodes: args.rrt.max_nodes,
    };
    for path in &args.plot {
        // What the thesis reports for the same experiment (Figs 6.8-6.11), its RRT variant.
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
        histogram(path, &title, "solution time (s)", &seconds, 20)?;
    }
    if let Some(path) = &args.out.csv {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    if args.out.json {
        return print_json(&Report { summary, rows });
    }
    emit(&format!(
        "{} suite, {} variant: {}/{} solved ({:.0} %) within {} nodes\n\
         solved: time median {:.3} s, mean {:.3} s, p95 {:.3} s; nodes median {:.0}, mean {:.0}, \
         p95 {:.0}\n{} outage queries, {:.0} per second\n",
        summary.suite,
        summary.variant,
        summary.solved,
        summary.trials,
        100.0 * summary.success_rate,
        summary.max_nodes,
        summary.median_seconds,
        summary.mean_seconds,
        summary.p95_seconds,
        summary.median_nodes,
        summary.mean_nodes,
        summary.p95_nodes,
        summary.outage_queries,
        summary.outage_queries_per_second
    ))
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
            let deadline = deadline(args.time_limit);
            let settings = cells::Settings {
                time_limit: Some(left(deadline)),
                max_cells: None,
            };
            let mut out = cells::plan(&world, &settings, |_| {})?;
            if out.status == cells::Status::Solved
                && Verifier::new(&world, Connectivity::Local)
                    .plan_until(&out.waypoints, Some(deadline))
                    .context("an exact plan failed the verifier (a bug in camp)")?
                    .is_none()
            {
                out.status = cells::Status::GaveUp(cells::Budget::Time);
            }
            let rrt = match args.crosscheck {
                None => "",
                Some(max_nodes) => {
                    let mut detector = ExactDetector::new(&world, Connectivity::Local);
                    let settings = rrt::Settings {
                        variant: rrt::Variant::Bidirectional,
                        max_nodes,
                        seed: trial,
                        ..rrt::Settings::default()
                    };
                    let o = rrt::plan(&mut detector, &world.goal(), &settings, |_| {});
                    if o.status == Status::Solved {
                        "solved"
                    } else {
                        "gave_up"
                    }
                }
            };
            let s = out.stats;
            rows.push(ExactTrial {
                paths,
                obstacles,
                trial,
                status: match out.status {
                    cells::Status::Solved => "solved",
                    cells::Status::Infeasible => "infeasible",
                    cells::Status::GaveUp(_) => "gave_up",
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
