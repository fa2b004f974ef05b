//! `camp bench`: whole experiments with timing statistics. `camp bench plan` is the experiment
//! of Figs 6.8-6.11: the RRT on 100 random corridor scenarios (or one scenario 100 times).

use std::path::PathBuf;

use anyhow::Result;
use camp_coord::rrt::{Budget, Status};
use clap::{Args, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::coord::{CorridorArgs, RrtArgs, solve};
use crate::plot::histogram;
use crate::{BadInput, csv_of, emit, print_json, write_output};

/// Experiments.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// The RRT on random corridor scenarios (Figs 6.8-6.11): success rate and solution times.
    Plan(PlanBenchArgs),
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
    #[arg(long, default_value_t = 100)]
    pub trials: u64,
    /// One scenario for every trial, so the spread is the RRT's alone (Figs 6.10, 6.11).
    #[arg(long)]
    pub same_scenario: bool,
    /// Parallel paths in each scenario.
    #[arg(long, default_value_t = 5)]
    pub paths: usize,
    /// Path length, m (with 1 m spacing).
    #[arg(long, default_value_t = 10.0)]
    pub length: f64,
    /// No triangle centre closer than this to either end of the paths, m.
    #[arg(long, default_value_t = 1.0)]
    pub margin: f64,
    #[command(flatten)]
    pub rrt: RrtArgs,
    /// Write a histogram of the solution times (SVG) here.
    #[arg(long)]
    pub histogram: Option<PathBuf>,
    /// Write one row per trial (CSV) here.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print the summary and the trials as JSON.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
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
    if args.trials == 0 {
        return Err(BadInput("--trials must be at least 1".into()).into());
    }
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
    args.rrt.settings()?;
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(args.trials)
    }
    .with_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} trials, {msg} [{elapsed}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut rows = Vec::new();
    for trial in 0..args.trials {
        // Trial t's scenario comes from stream t of the seed (stream 0 for every trial with
        // --same-scenario); its RRT from seed + t.
        let stream = if args.same_scenario { 0 } else { trial };
        let mut rng = ChaCha8Rng::seed_from_u64(args.rrt.seed);
        rng.set_stream(stream);
        let world = corridors.generate(&mut rng).world()?;
        let mut rrt = args.rrt.clone();
        rrt.seed = args.rrt.seed.wrapping_add(trial);
        let outcome = solve(&world, &rrt, true)?;
        let s = outcome.stats;
        rows.push(Trial {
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
        });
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
        trials: args.trials,
        solved: seconds.len() as u64,
        success_rate: seconds.len() as f64 / args.trials as f64,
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
    if let Some(path) = &args.histogram {
        let title = format!(
            "{} triangles, {} RRT: {} of {} solved, mean {:.3} s",
            summary.suite, summary.variant, summary.solved, summary.trials, summary.mean_seconds
        );
        histogram(path, &title, "solution time (s)", &seconds, 20)?;
    }
    if let Some(path) = &args.csv {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    if args.json {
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

/// Runs a `camp bench` command.
pub fn run(command: &BenchCommand) -> Result<()> {
    match command {
        BenchCommand::Plan(args) => plan(args),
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
