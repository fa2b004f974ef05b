//! `camp bench`: whole experiments with timing statistics. `camp bench plan` is the experiment
//! of Figs 6.8-6.11: the RRT on 100 random corridor scenarios (or one scenario 100 times), and
//! over team sizes the cost of its outage queries.
//! `camp bench exact` measures the exact planner of Section 6.4 against the number of robots and
//! obstacles.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result};
use camp_coord::experiment::{
    ExactSuite, ExactSummary, ExactTrial, Generator, RrtRun, RrtStatistics, RrtSuite, RrtTrial,
    TrialError,
};
use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;

use crate::coord::{
    CorridorArgs, DEFAULT_TIME_LIMIT_S, FieldArgs, MAX_TIME_LIMIT_S, RrtArgs, VariantArg,
    draw_error, planner_error,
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

/// The statistics of one team size; times and nodes over the solved trials.
#[derive(Debug, Serialize)]
struct Summary {
    paths: usize,
    scenario: String,
    suite: String,
    variant: String,
    #[serde(flatten)]
    statistics: RrtStatistics,
    max_nodes: usize,
}
#[derive(Debug, Serialize)]
struct Report {
    summaries: Vec<Summary>,
    rows: Vec<RrtTrial>,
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
    let generators = generators(args, base)?;
    let suite = RrtSuite {
        generators,
        trials,
        same_scenario: args.same_scenario,
        seed: args.rrt.seed,
        settings: args.rrt.settings(),
        connectivity: args.rrt.notion(),
    };
    let bar = crate::progress::bar(
        Some(trials * suite.generators.len() as u64),
        "{bar:30} {pos}/{len} trials [{elapsed}]",
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("starting the trials' threads")?;
    let results = pool
        .install(|| suite.run(|| bar.inc(1)))
        .map_err(trial_error)?;
    bar.finish_and_clear();
    let summaries: Vec<Summary> = args
        .paths
        .iter()
        .map(|&paths| {
            let of_size: Vec<&RrtRun> = results.iter().filter(|r| r.trial.paths == paths).collect();
            summarize(args, paths, &of_size)
        })
        .collect();
    let rows: Vec<RrtTrial> = results.into_iter().map(|r| r.trial).collect();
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
    emit(&plan_text(&summaries))
}

/// One generator per team size of `camp bench plan`, triangles of side `base` for corridors.
fn generators(args: &PlanBenchArgs, base: f64) -> Result<Vec<Generator>> {
    args.paths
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
            .generator(),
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
                .generator()
            }
        })
        .collect()
}

/// What `camp bench plan` prints of its summaries.
fn plan_text(summaries: &[Summary]) -> String {
    let mut text = String::new();
    for s in summaries {
        text += &format!(
            "{} paths, {}, {} variant: {}/{} solved ({:.0} %) within {} nodes\n\
             solved: time median {:.3} s, mean {:.3} s, p95 {:.3} s; nodes median {:.0}, mean \
             {:.0}, p95 {:.0}\n{} outage queries, {:.0} per second: median {:.1} us, mean {:.1} \
             us, {:.1} links followed per query\n",
            s.paths,
            s.scenario(),
            s.variant,
            s.statistics.solved,
            s.statistics.trials,
            100.0 * s.statistics.success_rate,
            s.max_nodes,
            s.statistics.median_seconds,
            s.statistics.mean_seconds,
            s.statistics.p95_seconds,
            s.statistics.median_nodes,
            s.statistics.mean_nodes,
            s.statistics.p95_nodes,
            s.statistics.outage_queries,
            s.statistics.outage_queries_per_second,
            s.statistics.median_query_us,
            s.statistics.mean_query_us,
            s.statistics.links_per_query,
        );
    }
    text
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

fn summarize(args: &PlanBenchArgs, paths: usize, runs: &[&RrtRun]) -> Summary {
    Summary {
        paths,
        scenario: format!("{:?}", args.scenario).to_lowercase(),
        suite: format!("{:?}", args.suite).to_lowercase(),
        variant: format!("{:?}", args.rrt.variant).to_lowercase(),
        statistics: RrtStatistics::of(runs),
        max_nodes: args.rrt.max_nodes,
    }
}

/// A trial's complaint for the user: a generator's names the flags that set what it names.
fn trial_error(error: TrialError) -> anyhow::Error {
    match error {
        TrialError::Draw(e) => draw_error(e),
        TrialError::Planner(e) => planner_error(e, &"a generated scenario"),
    }
}

/// The histogram of the solved trials' times, titled with what the thesis reports for the
/// same experiment (Figs 6.8-6.11) when the thesis' variant ran.
fn times_histogram(
    args: &PlanBenchArgs,
    path: &std::path::Path,
    summary: &Summary,
    rows: &[RrtTrial],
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
        summary.statistics.solved,
        summary.statistics.trials,
        summary.statistics.mean_seconds,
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
                series("median", PALETTE[0], |s| s.statistics.median_query_us),
                series("mean", PALETTE[1], |s| s.statistics.mean_query_us),
            ],
        },
        Panel {
            y_label: "solution time (s)".into(),
            series: vec![
                series("median", PALETTE[0], |s| s.statistics.median_seconds),
                series("p95", PALETTE[1], |s| s.statistics.p95_seconds),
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
    let mut suite = ExactSuite {
        combinations: Vec::new(),
        trials,
        seed: args.seed,
        time_limit: Some(Duration::from_secs_f64(args.time_limit)),
        crosscheck: args.crosscheck,
    };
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
        .generator()?;
        suite.combinations.push((paths, obstacles, corridors));
    }
    let bar = crate::progress::bar(
        Some(trials * combinations.len() as u64),
        "{bar:30} {pos}/{len} trials, {msg} [{elapsed}]",
    );
    let (summaries, rows) = suite
        .run(|paths, obstacles| {
            bar.inc(1);
            bar.set_message(format!("N = {paths}, M = {obstacles}"));
        })
        .map_err(trial_error)?;
    bar.finish_and_clear();
    if let Some(path) = &args.out.csv {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    if args.out.json {
        return print_json(&ExactReport { summaries, rows });
    }
    emit(&exact_text(&summaries, args.crosscheck))
}

/// What `camp bench exact` prints of its summaries, with the RRT's node budget if it
/// cross-checked.
fn exact_text(summaries: &[ExactSummary], crosscheck: Option<usize>) -> String {
    let mut text = String::from(
        "paths obstacles trials solved infeasible gave_up  median_s   mean_s    max_s  \
         cells  n-cells (max)  path\n",
    );
    for s in summaries {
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
                crosscheck.unwrap_or_default(),
                s.solved
            );
        }
    }
    text
}

/// Runs a `camp bench` command.
pub fn run(command: &BenchCommand) -> Result<()> {
    match command {
        BenchCommand::Plan(args) => plan(args),
        BenchCommand::Exact(args) => exact(args),
    }
}
