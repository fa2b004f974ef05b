//! `camp bench`: whole experiments with timing statistics. `camp bench plan` is the experiment
//! of Figs 6.8-6.11: the RRT on 100 random corridor scenarios (or one scenario 100 times), and
//! over team sizes the cost of its outage queries.
//! `camp bench exact` measures the exact planner of Section 6.4 against the number of robots and
//! obstacles. With `--shard I/N` either runs only its share of the trials and prints a shard
//! file; `camp bench merge` checks and reassembles the shards and prints what the whole run
//! prints.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{Context, Result};
use camp_coord::connectivity::Connectivity;
use camp_coord::experiment::{
    self, ExactSuite, ExactSummary, ExactTrial, Generator, RrtRun, RrtStatistics, RrtSuite,
    RrtTrial, Shard, ShardFile, TrialError,
};
use camp_coord::planner::{DEFAULT_TIME_LIMIT_S, MAX_BUDGET, MAX_TIME_LIMIT_S};
use camp_coord::rrt;
use clap::{Args, Subcommand, ValueEnum};
use serde::{Deserialize, Serialize};

use crate::coord::{CorridorArgs, FieldArgs, RrtArgs, draw_error, planner_error};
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
    /// Merge the shard files of one `camp bench plan` or `camp bench exact` run with `--shard`
    /// and print what the command prints without it (--plot, --cost-plot: plan shards).
    Merge(MergeArgs),
}

/// `camp bench merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard files (JSON), shards 1 to N of one command each once, in any order.
    #[arg(required = true, value_name = "SHARD.json")]
    pub shards: Vec<PathBuf>,
    /// Plots (shards of `camp bench plan` only).
    #[command(flatten)]
    pub plots: PlotArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// Which share of the trials to run.
#[derive(Debug, Args)]
pub struct ShardArgs {
    /// Run only shard I of N (1 <= I <= N): job j, counting trials within each team size or
    /// combination in turn, when j % N = I - 1; print a shard file (JSON) for `camp bench
    /// merge` [default: every trial].
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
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
    #[arg(long, value_parser = flags::count(2..=MAX_BUDGET))]
    pub crosscheck: Option<usize>,
    #[command(flatten)]
    pub shard: ShardArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// The most trials of an experiment.
const MAX_TRIALS: usize = 1_000_000;

/// What determines the results of `camp bench exact`: its flags but the outputs. Shard files
/// carry it, so that `camp bench merge` refuses shards of different commands.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct ExactSettings {
    paths: Vec<usize>,
    obstacles: Vec<usize>,
    base: f64,
    length: f64,
    trials: u64,
    seed: u64,
    time_limit: Duration,
    crosscheck: Option<usize>,
}

#[derive(Debug, Serialize)]
struct ExactReport {
    summaries: Vec<ExactSummary>,
    rows: Vec<ExactTrial>,
}

/// The two obstacle sizes of the thesis' experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Suite {
    /// Triangles of side 20 % of the path spacing (Fig 6.8: 100 % solved, mean 6.3 s).
    Small,
    /// Side 50 % (Fig 6.9: 89 % solved within 50 000 nodes, mean 78 s).
    Large,
}

/// The random scenarios of `camp bench plan`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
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
    #[command(flatten)]
    pub plots: PlotArgs,
    #[command(flatten)]
    pub shard: ShardArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// The figures of `camp bench plan`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Write a histogram of the solution times here (.svg or .png; repeat for more files; one
    /// team size).
    #[arg(long, value_parser = figure_file)]
    pub plot: Vec<PathBuf>,
    /// Write log-log plots of the outage query's cost and the solution time against the team
    /// size here (.svg or .png; repeat for more files).
    #[arg(long, value_parser = figure_file)]
    pub cost_plot: Vec<PathBuf>,
}

/// What determines the results of `camp bench plan`: its flags but `--threads` and the
/// outputs, resolved (the search's settings as the library takes them). Shard files carry it,
/// so that `camp bench merge` refuses shards of different commands.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct PlanSettings {
    scenario: Family,
    suite: Suite,
    paths: Vec<usize>,
    length: f64,
    margin: f64,
    trials: u64,
    same_scenario: bool,
    /// The search; its seed is the scenarios' too.
    rrt: rrt::Settings,
    connectivity: Connectivity,
}

/// A shard file: the command it is a shard of, the shard, the command's settings and the
/// shard's jobs with their results.
#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "command")]
enum AnyShard {
    #[serde(rename = "bench plan")]
    Plan(ShardFile<PlanSettings, RrtRun>),
    #[serde(rename = "bench exact")]
    Exact(ShardFile<ExactSettings, Option<ExactTrial>>),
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
    let settings = PlanSettings::of(args);
    match args.shard.shard {
        Some(_) => whole_only(&[
            ("--json", args.out.json),
            ("--csv", args.out.csv.is_some()),
            ("--plot", !args.plots.plot.is_empty()),
            ("--cost-plot", !args.plots.cost_plot.is_empty()),
        ])?,
        None => plan_outputs(&[], &settings, &args.plots, &args.out)?,
    }
    let suite = settings.suite()?;
    let shard = args.shard.shard.unwrap_or(Shard::WHOLE);
    let bar = crate::progress::bar(
        Some(shard.size(suite.jobs())),
        "{bar:30} {pos}/{len} trials [{elapsed}]",
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("starting the trials' threads")?;
    let jobs = pool
        .install(|| suite.run_shard(shard, || bar.inc(1)))
        .map_err(trial_error)?;
    bar.finish_and_clear();
    if args.shard.shard.is_some() {
        return print_shard(&AnyShard::Plan(ShardFile {
            shard,
            settings,
            jobs,
        }));
    }
    let runs = jobs.into_iter().map(|job| job.result).collect();
    plan_report(&settings, runs, &args.plots, &args.out)
}

/// Refuses, in a shard run, each output flag given (`(flag, given)`) that needs the whole
/// experiment.
fn whole_only(flags: &[(&str, bool)]) -> Result<(), BadInput> {
    match flags.iter().find(|(_, given)| *given) {
        Some((flag, _)) => Err(BadInput(format!(
            "{flag} needs the whole experiment, and a --shard run prints only its shard file: \
             give {flag} to `camp bench merge`"
        ))),
        None => Ok(()),
    }
}

/// Prints a shard file on stdout (one line of JSON).
fn print_shard(shard: &AnyShard) -> Result<()> {
    emit(&(serde_json::to_string(shard)? + "\n"))
}

/// Checks `camp bench plan`'s outputs before anything runs: none is one of `inputs` or
/// written twice, and `--plot` is for one team size.
fn plan_outputs(
    inputs: &[(&str, &Path)],
    settings: &PlanSettings,
    plots: &PlotArgs,
    out: &OutputArgs,
) -> Result<()> {
    let outputs: Vec<(&str, &Path)> = plots
        .plot
        .iter()
        .map(|p| ("--plot", p.as_path()))
        .chain(plots.cost_plot.iter().map(|p| ("--cost-plot", p.as_path())))
        .chain(out.csv.iter().map(|p| ("--csv", p.as_path())))
        .collect();
    check_outputs(inputs, &outputs)?;
    if !plots.plot.is_empty() && settings.paths.len() > 1 {
        return Err(BadInput(
            "--plot draws the solution times of one team size: give one --paths, or use \
             --cost-plot for a sweep"
                .into(),
        )
        .into());
    }
    Ok(())
}

/// What `camp bench plan` prints and writes of its runs (all jobs, in order): the summaries,
/// the figures, the rows.
fn plan_report(
    settings: &PlanSettings,
    runs: Vec<RrtRun>,
    plots: &PlotArgs,
    out: &OutputArgs,
) -> Result<()> {
    let summaries: Vec<Summary> = settings
        .paths
        .iter()
        .map(|&paths| {
            let of_size: Vec<&RrtRun> = runs.iter().filter(|r| r.trial.paths == paths).collect();
            summarize(settings, paths, &of_size)
        })
        .collect();
    let rows: Vec<RrtTrial> = runs.into_iter().map(|r| r.trial).collect();
    if let Some(first) = summaries.first() {
        for path in &plots.plot {
            times_histogram(settings, path, first, &rows)?;
        }
        for path in &plots.cost_plot {
            cost_plot(path, first, &summaries)?;
        }
    }
    if let Some(path) = &out.csv {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    if out.json {
        return print_json(&Report { summaries, rows });
    }
    emit(&plan_text(&summaries))
}

impl PlanSettings {
    /// The settings of `args`.
    fn of(args: &PlanBenchArgs) -> Self {
        PlanSettings {
            scenario: args.scenario,
            suite: args.suite,
            paths: args.paths.clone(),
            length: args.length,
            margin: args.margin,
            trials: args.trials as u64,
            same_scenario: args.same_scenario,
            rrt: args.rrt.settings(),
            connectivity: args.rrt.notion(),
        }
    }

    /// The experiment they describe.
    fn suite(&self) -> Result<RrtSuite> {
        if self.paths.is_empty() || self.trials == 0 {
            return Err(BadInput("the settings hold no team size or no trial".into()).into());
        }
        Ok(RrtSuite {
            generators: generators(self)?,
            trials: self.trials,
            same_scenario: self.same_scenario,
            seed: self.rrt.seed,
            settings: self.rrt.clone(),
            connectivity: self.connectivity,
        })
    }
}

/// One generator per team size of `camp bench plan`, triangles of the suite's size for
/// corridors.
fn generators(settings: &PlanSettings) -> Result<Vec<Generator>> {
    let base = match settings.suite {
        Suite::Small => 0.2,
        Suite::Large => 0.5,
    };
    settings
        .paths
        .iter()
        .map(|&paths| match settings.scenario {
            Family::Corridors => CorridorArgs {
                paths,
                spacing: 1.0,
                length: settings.length,
                triangles: 2,
                obstacles: None,
                base,
                margin: settings.margin,
                seed: settings.rrt.seed,
                output: None,
            }
            .generator(),
            Family::Field => {
                let defaults = camp_coord::scenario::Field::default();
                FieldArgs {
                    paths,
                    length: settings.length,
                    spacing: defaults.spacing_m,
                    density: defaults.density_per_m2,
                    size: defaults.size_m,
                    margin: defaults.margin_m,
                    seed: settings.rrt.seed,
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

fn summarize(settings: &PlanSettings, paths: usize, runs: &[&RrtRun]) -> Summary {
    Summary {
        paths,
        scenario: format!("{:?}", settings.scenario).to_lowercase(),
        suite: format!("{:?}", settings.suite).to_lowercase(),
        variant: format!("{:?}", settings.rrt.variant).to_lowercase(),
        statistics: RrtStatistics::of(runs),
        max_nodes: settings.rrt.max_nodes,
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
    settings: &PlanSettings,
    path: &Path,
    summary: &Summary,
    rows: &[RrtTrial],
) -> Result<()> {
    let thesis = match (settings.suite, settings.same_scenario) {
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
        if settings.rrt.variant == rrt::Variant::Thesis {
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

/// Log-log plots against the team size: the outage query's cost, and the solution time; titled
/// by the `first` summary's search and scenario.
fn cost_plot(path: &Path, first: &Summary, summaries: &[Summary]) -> Result<()> {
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
    let title = format!(
        "{} RRT on {}: cost against the team size",
        first.variant,
        first.scenario()
    );
    loglog(path, &title, "robots", &panels)
}

fn exact(args: &ExactBenchArgs) -> Result<()> {
    let settings = ExactSettings::of(args);
    match args.shard.shard {
        Some(_) => whole_only(&[("--json", args.out.json), ("--csv", args.out.csv.is_some())])?,
        None => exact_outputs(&[], &args.out)?,
    }
    let suite = settings.suite()?;
    let shard = args.shard.shard.unwrap_or(Shard::WHOLE);
    let bar = crate::progress::bar(
        Some(shard.size(suite.jobs())),
        "{bar:30} {pos}/{len} trials, {msg} [{elapsed}]",
    );
    let jobs = suite
        .run_shard(shard, |paths, obstacles| {
            bar.inc(1);
            bar.set_message(format!("N = {paths}, M = {obstacles}"));
        })
        .map_err(trial_error)?;
    bar.finish_and_clear();
    if args.shard.shard.is_some() {
        return print_shard(&AnyShard::Exact(ShardFile {
            shard,
            settings,
            jobs,
        }));
    }
    let results = jobs.into_iter().map(|job| job.result).collect();
    exact_report(&settings, suite.summarize(results), &args.out)
}

/// Checks `camp bench exact`'s outputs before anything runs: none is one of `inputs`.
fn exact_outputs(inputs: &[(&str, &Path)], out: &OutputArgs) -> Result<()> {
    let outputs: Vec<(&str, &Path)> = out.csv.iter().map(|p| ("--csv", p.as_path())).collect();
    Ok(check_outputs(inputs, &outputs)?)
}

/// What `camp bench exact` prints and writes: the summaries, the rows.
fn exact_report(
    settings: &ExactSettings,
    (summaries, rows): (Vec<ExactSummary>, Vec<ExactTrial>),
    out: &OutputArgs,
) -> Result<()> {
    if let Some(path) = &out.csv {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    if out.json {
        return print_json(&ExactReport { summaries, rows });
    }
    emit(&exact_text(&summaries, settings.crosscheck))
}

impl ExactSettings {
    /// The settings of `args`.
    fn of(args: &ExactBenchArgs) -> Self {
        ExactSettings {
            paths: args.paths.clone(),
            obstacles: args.obstacles.clone(),
            base: args.base,
            length: args.length,
            trials: args.trials as u64,
            seed: args.seed,
            time_limit: Duration::from_secs_f64(args.time_limit),
            crosscheck: args.crosscheck,
        }
    }

    /// The experiment they describe: a generator per combination of paths and obstacles.
    fn suite(&self) -> Result<ExactSuite> {
        let mut suite = ExactSuite {
            combinations: Vec::new(),
            trials: self.trials,
            seed: self.seed,
            time_limit: Some(self.time_limit),
            crosscheck: self.crosscheck,
        };
        for &paths in &self.paths {
            for &obstacles in &self.obstacles {
                let corridors = CorridorArgs {
                    paths,
                    spacing: 1.0,
                    length: self.length,
                    triangles: 2,
                    obstacles: Some(obstacles),
                    base: self.base,
                    margin: 1.0,
                    seed: self.seed,
                    output: None,
                }
                .generator()?;
                suite.combinations.push((paths, obstacles, corridors));
            }
        }
        Ok(suite)
    }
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

/// `camp bench merge`: the shard files checked, their jobs in the unsharded order, and what
/// the unsharded command prints and writes of them.
fn merge(args: &MergeArgs) -> Result<()> {
    let mut plans = Vec::new();
    let mut exacts = Vec::new();
    for path in &args.shards {
        match read_shard(path)? {
            AnyShard::Plan(file) => plans.push((path.display().to_string(), file)),
            AnyShard::Exact(file) => exacts.push((path.display().to_string(), file)),
        }
    }
    let inputs: Vec<(&str, &Path)> = args
        .shards
        .iter()
        .map(|p| ("a shard file", p.as_path()))
        .collect();
    match (plans.first(), exacts.first()) {
        (Some((plan, _)), Some((exact, _))) => Err(BadInput(format!(
            "{plan} is a shard of `camp bench plan`, {exact} of `camp bench exact`: merge the \
             shards of one command"
        ))
        .into()),
        (Some((first, file)), None) => {
            let total = file
                .settings
                .suite()
                .map_err(|e| settings_error(first, e))?
                .jobs();
            let (settings, runs) = experiment::merge(total, plans).map_err(merge_error)?;
            plan_outputs(&inputs, &settings, &args.plots, &args.out)?;
            plan_report(&settings, runs, &args.plots, &args.out)
        }
        (None, _) => {
            let plots = [
                ("--plot", &args.plots.plot),
                ("--cost-plot", &args.plots.cost_plot),
            ];
            if let Some((flag, _)) = plots.iter().find(|(_, files)| !files.is_empty()) {
                return Err(BadInput(format!(
                    "{flag} draws `camp bench plan`'s results; these are shards of `camp bench \
                     exact`"
                ))
                .into());
            }
            let (first, file) = exacts.first().context("no shard files (a bug in camp)")?;
            let suite = file
                .settings
                .suite()
                .map_err(|e| settings_error(first, e))?;
            let (settings, results) =
                experiment::merge(suite.jobs(), exacts).map_err(merge_error)?;
            exact_outputs(&inputs, &args.out)?;
            exact_report(&settings, suite.summarize(results), &args.out)
        }
    }
}

/// The shard file at `path`; one that cannot be read or is not a shard file is bad input.
fn read_shard(path: &Path) -> Result<AnyShard> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("{shown}: cannot read: {e}")))?;
    serde_json::from_str(&text).map_err(|e| {
        BadInput(format!(
            "{shown}: not a shard file of `camp bench plan` or `camp bench exact` (--shard): {e}"
        ))
        .into()
    })
}

/// Settings in shard file `file` that make no experiment (a file edited by hand).
fn settings_error(file: &str, error: anyhow::Error) -> anyhow::Error {
    BadInput(format!(
        "{file}: its settings make no experiment: {error:#}"
    ))
    .into()
}

/// Shards that do not make one experiment: bad input, naming the file.
fn merge_error(error: experiment::MergeError) -> anyhow::Error {
    BadInput(error.to_string()).into()
}

/// Runs a `camp bench` command.
pub fn run(command: &BenchCommand) -> Result<()> {
    match command {
        BenchCommand::Plan(args) => plan(args),
        BenchCommand::Exact(args) => exact(args),
        BenchCommand::Merge(args) => merge(args),
    }
}
