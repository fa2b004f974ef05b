//! The experiments of Figs 6.8-6.11 and of Section 6.4 (with the `exact` feature) as library
//! calls: random scenarios
//! drawn from a seed, one planner run per trial, and the statistics of the runs. Trial `t`'s
//! scenario comes from stream `t` of the seed, so any trial can be rerun alone.

use std::time::Instant;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::connectivity::Connectivity;
use crate::outage::{Counts, ExactDetector, OutageDetector, Reach};
use crate::planner::{self, Budget, Request, Status};
use crate::rrt;
use crate::scenario::{CorridorError, Corridors, Field, FieldError, Scenario, ScenarioError};

use crate::world::World;

#[cfg(feature = "exact")]
mod exact;
mod histogram;
mod shard;
#[cfg(feature = "exact")]
pub use exact::{ExactStatus, ExactSuite, ExactSummary, ExactTrial, RrtAnswer};
pub use histogram::{BINS_PER_OCTAVE, HistogramError, LogHistogram};
pub use shard::{Job, MergeError, Shard, ShardError, ShardFile, merge};

/// `n` moves as an RRT's tips make them, for measuring a detector: from the start towards
/// configurations drawn uniformly from `seed`, each from where the exact detector says the
/// last one stopped.
pub fn chained_moves(world: &World, n: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let goal = world.goal();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut detector = ExactDetector::new(world, Connectivity::General);
    let mut x = vec![0.0; goal.len()];
    (0..n)
        .map(|_| {
            let y: Vec<f64> = goal.iter().map(|&l| rng.random_range(0.0..=l)).collect();
            let reach = detector.reach(&x, &y);
            let mut next = vec![0.0; x.len()];
            crate::outage::along(&x, &y, reach.fraction, &mut next);
            (std::mem::replace(&mut x, next), y)
        })
        .collect()
}

/// Random scenarios of one kind and size, checked when made, so that every draw ends (each
/// generator tries a bounded number of times).
#[derive(Debug, Clone, PartialEq)]
pub struct Generator(Kind);

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Corridors(Corridors),
    Field(Field),
}

/// Why a scenario could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DrawError {
    /// The corridor generator's complaint.
    #[error(transparent)]
    Corridors(#[from] CorridorError),
    /// The field generator's complaint.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The scenario drawn is not a world (a bug in a generator).
    #[error(transparent)]
    World(#[from] ScenarioError),
}

impl Generator {
    /// Parallel paths with triangles between them (Figs 6.8-6.11).
    pub fn corridors(spec: Corridors) -> Result<Self, CorridorError> {
        spec.check()?;
        Ok(Generator(Kind::Corridors(spec)))
    }

    /// Straight paths across a field of random obstacles.
    pub fn field(spec: Field) -> Result<Self, FieldError> {
        spec.check()?;
        Ok(Generator(Kind::Field(spec)))
    }

    /// Robots in each scenario.
    pub fn robots(&self) -> usize {
        match &self.0 {
            Kind::Corridors(c) => c.paths,
            Kind::Field(f) => f.paths,
        }
    }

    /// The scenario drawn from stream `stream` of `seed`.
    pub fn scenario(&self, seed: u64, stream: u64) -> Result<Scenario, DrawError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Ok(match &self.0 {
            Kind::Corridors(c) => c.generate(&mut rng)?,
            Kind::Field(f) => f.generate(&mut rng)?,
        })
    }

    /// The world of [`Generator::scenario`].
    pub fn world(&self, seed: u64, stream: u64) -> Result<World, DrawError> {
        Ok(self.scenario(seed, stream)?.world()?)
    }
}

/// Why a trial has no result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrialError {
    /// Its scenario could not be drawn.
    #[error(transparent)]
    Draw(#[from] DrawError),
    /// The planner refused it, or failed.
    #[error(transparent)]
    Planner(#[from] planner::Error),
}

/// The RRT experiment of Figs 6.8-6.11, over one or more team sizes.
#[derive(Debug, Clone, PartialEq)]
pub struct RrtSuite {
    /// One generator per team size.
    pub generators: Vec<Generator>,
    /// Trials per team size.
    pub trials: u64,
    /// One scenario (stream 0) for every trial, so that the spread is the RRT's alone (Figs
    /// 6.10, 6.11).
    pub same_scenario: bool,
    /// The seed of the scenarios; trial `t`'s RRT has seed `seed + t`.
    pub seed: u64,
    /// The search (its seed is replaced by each trial's).
    pub settings: rrt::Settings,
    /// What the group must keep.
    pub connectivity: Connectivity,
}

/// Which budget ended an RRT trial; rows show it as `""`, `"nodes"` or `"time"`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Exhausted {
    /// None: the trial was solved.
    #[default]
    #[serde(rename = "")]
    Neither,
    /// The node budget (or the cell budget).
    #[serde(rename = "nodes")]
    Nodes,
    /// The time limit.
    #[serde(rename = "time")]
    Time,
}

/// One RRT trial.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RrtTrial {
    /// Robots.
    pub paths: usize,
    /// The trial's number.
    pub trial: u64,
    /// The stream of the seed its scenario came from.
    pub scenario_seed: u64,
    /// The RRT's seed.
    pub rrt_seed: u64,
    /// Whether it found a plan (verified).
    pub solved: bool,
    /// `"nodes"` or `"time"` when a budget ended the trial, empty when solved.
    pub exhausted: Exhausted,
    /// The search's wall time (the whole budget when the time ran out while verifying), s.
    pub seconds: f64,
    /// Vertices in the trees.
    pub nodes: usize,
    /// Samples drawn.
    pub iterations: u64,
    /// Outage detector queries.
    pub outage_queries: u64,
    /// Links the detector followed over the trial's queries.
    pub outage_links: u64,
    /// Time spent in the detector's queries, s.
    pub outage_seconds: f64,
    /// Waypoints of the plan (0 unless solved).
    pub waypoints: usize,
}

/// A trial with the wall times of its outage queries, µs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RrtRun {
    /// The trial.
    pub trial: RrtTrial,
    /// Its outage queries' times, µs, in log bins 1.09 % wide (a median taken from them is
    /// within 0.54 % of the exact one).
    pub query_micros: LogHistogram,
}

/// An outage detector that times every query of the one it wraps. The times are binned once,
/// when the trial ends: a push per query keeps the search's own timing undisturbed.
struct Timed<D> {
    inner: D,
    micros: Vec<f32>,
    seconds: f64,
}

impl<D: OutageDetector> OutageDetector for Timed<D> {
    fn robots(&self) -> usize {
        self.inner.robots()
    }

    fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach {
        let started = Instant::now();
        let reach = self.inner.reach(x, y);
        let seconds = started.elapsed().as_secs_f64();
        self.micros.push((seconds * 1e6) as f32);
        self.seconds += seconds;
        reach
    }

    fn free(&mut self, x: &[f64]) -> bool {
        self.inner.free(x)
    }

    fn counts(&self) -> Counts {
        self.inner.counts()
    }
}

impl RrtSuite {
    /// Every trial of every team size, in parallel on the current rayon pool (nothing but the
    /// times depends on the pool), calling `progress` after each; in the order of
    /// `generators`, then trials.
    pub fn run(&self, progress: impl Fn() + Sync) -> Result<Vec<RrtRun>, TrialError> {
        let jobs = self.run_shard(Shard::WHOLE, progress)?;
        Ok(jobs.into_iter().map(|job| job.result).collect())
    }

    /// The experiment's jobs: one per trial of each team size. Job `j` is trial `j % trials`
    /// of team size `j / trials`.
    pub fn jobs(&self) -> u64 {
        (self.generators.len() as u64).saturating_mul(self.trials)
    }

    /// The jobs of `shard` as [`RrtSuite::run`] runs them all, each with its number; a job
    /// gives the same trial (seeds and all) in any shard as in the whole.
    pub fn run_shard(
        &self,
        shard: Shard,
        progress: impl Fn() + Sync,
    ) -> Result<Vec<Job<RrtRun>>, TrialError> {
        let jobs: Vec<u64> = shard.jobs(self.jobs()).collect();
        jobs.par_iter()
            .map(|&job| {
                let k = (job / self.trials) as usize;
                let run = self.trial(k, job % self.trials);
                progress();
                run.map(|result| Job { job, result })
            })
            .collect()
    }

    /// Trial `t` of team size `k`.
    pub fn trial(&self, k: usize, t: u64) -> Result<RrtRun, TrialError> {
        let generator = &self.generators[k];
        let stream = if self.same_scenario { 0 } else { t };
        let world = generator.world(self.seed, stream)?;
        let settings = rrt::Settings {
            seed: self.seed.wrapping_add(t),
            ..self.settings.clone()
        };
        let mut row = RrtTrial {
            paths: generator.robots(),
            trial: t,
            scenario_seed: stream,
            rrt_seed: settings.seed,
            ..RrtTrial::default()
        };
        let request = Request::Rrt {
            settings,
            connectivity: self.connectivity,
        };
        let mut detector = Timed {
            inner: ExactDetector::new(&world, self.connectivity),
            micros: Vec::new(),
            seconds: 0.0,
        };
        let answer = planner::solve_with(&world, &request, &mut detector, |_| {})?;
        let s = *answer
            .stats
            .rrt()
            .expect("an RRT request has the RRT's stats");
        (row.seconds, row.nodes, row.iterations) = (s.seconds, s.nodes, s.iterations);
        match &answer.status {
            Status::Solved(plan) => (row.solved, row.waypoints) = (true, plan.waypoints.len()),
            Status::GaveUp { budget, unverified } => {
                row.exhausted = match budget {
                    Budget::Time => Exhausted::Time,
                    Budget::Nodes | Budget::Cells => Exhausted::Nodes,
                };
                // The time ran out while verifying a plan: the trial used its whole budget.
                if let (Some(_), Some(limit)) = (unverified, self.settings.time_limit) {
                    row.seconds = limit.as_secs_f64();
                }
            }
            Status::Infeasible(_) => unreachable!("the RRT proves nothing infeasible"),
        }
        let counts = detector.counts();
        (row.outage_queries, row.outage_links) = (counts.queries, counts.links);
        row.outage_seconds = detector.seconds;
        Ok(RrtRun {
            trial: row,
            query_micros: detector
                .micros
                .iter()
                .fold(LogHistogram::default(), |mut h, &m| {
                    h.record(f64::from(m));
                    h
                }),
        })
    }
}

/// The statistics of a set of RRT trials; times and nodes over the solved ones.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RrtStatistics {
    /// Trials.
    pub trials: u64,
    /// Trials solved.
    pub solved: u64,
    /// Their share.
    pub success_rate: f64,
    /// Solution time, s.
    pub median_seconds: f64,
    /// Solution time, s.
    pub mean_seconds: f64,
    /// Solution time, s.
    pub p95_seconds: f64,
    /// Tree vertices when solved.
    pub median_nodes: f64,
    /// Tree vertices when solved.
    pub mean_nodes: f64,
    /// Tree vertices when solved.
    pub p95_nodes: f64,
    /// Outage queries over every trial.
    pub outage_queries: u64,
    /// Queries per second of search.
    pub outage_queries_per_second: f64,
    /// The cost of one outage query over every trial's queries, µs.
    pub mean_query_us: f64,
    /// The cost of one outage query over every trial's queries, µs: the median of their
    /// [`RrtRun::query_micros`] histograms, so within 0.54 % of the exact median (the bins are
    /// 1.09 % wide).
    pub median_query_us: f64,
    /// Links the detector followed per query.
    pub links_per_query: f64,
}

impl RrtStatistics {
    /// The statistics of `runs`.
    pub fn of(runs: &[&RrtRun]) -> Self {
        let solved = |f: fn(&RrtTrial) -> f64| {
            let mut v: Vec<f64> = runs
                .iter()
                .filter(|r| r.trial.solved)
                .map(|r| f(&r.trial))
                .collect();
            v.sort_by(f64::total_cmp);
            v
        };
        let seconds = solved(|t| t.seconds);
        let nodes = solved(|t| t.nodes as f64);
        let mut micros = LogHistogram::default();
        runs.iter().for_each(|r| micros.add(&r.query_micros));
        let sum = |f: fn(&RrtTrial) -> f64| runs.iter().map(|r| f(&r.trial)).sum::<f64>();
        let queries = sum(|t| t.outage_queries as f64);
        RrtStatistics {
            trials: runs.len() as u64,
            solved: seconds.len() as u64,
            success_rate: seconds.len() as f64 / runs.len() as f64,
            median_seconds: quantile(&seconds, 0.5),
            mean_seconds: mean(&seconds),
            p95_seconds: quantile(&seconds, 0.95),
            median_nodes: quantile(&nodes, 0.5),
            mean_nodes: mean(&nodes),
            p95_nodes: quantile(&nodes, 0.95),
            outage_queries: queries as u64,
            outage_queries_per_second: queries / sum(|t| t.seconds),
            mean_query_us: 1e6 * sum(|t| t.outage_seconds) / queries,
            median_query_us: micros.quantile(0.5),
            links_per_query: sum(|t| t.outage_links as f64) / queries,
        }
    }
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

/// A checked corridor generator, for the tests of both suites.
#[cfg(test)]
fn corridors(paths: usize, triangles: usize, base: f64) -> Generator {
    Generator::corridors(Corridors {
        paths,
        triangles,
        base,
        ..Corridors::default()
    })
    .expect("a valid generator")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generators_are_checked_when_made_and_draw_by_stream() {
        let bad = Corridors {
            base: 1.5,
            ..Corridors::default()
        };
        assert!(Generator::corridors(bad).is_err());
        let g = corridors(3, 4, 0.2);
        assert_eq!(g.world(7, 2).unwrap(), g.world(7, 2).unwrap());
        assert_ne!(g.world(7, 2).unwrap(), g.world(7, 3).unwrap());
    }

    #[test]
    fn the_rrt_suite_runs_each_trial_alone_as_in_parallel() {
        let suite = RrtSuite {
            generators: vec![corridors(3, 4, 0.2), corridors(4, 6, 0.2)],
            trials: 3,
            same_scenario: false,
            seed: 5,
            settings: rrt::Settings::default(),
            connectivity: Connectivity::General,
        };
        let count = std::sync::atomic::AtomicUsize::new(0);
        let runs = suite
            .run(|| {
                count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            })
            .expect("trials run");
        assert_eq!((runs.len(), count.into_inner()), (6, 6));
        for (i, run) in runs.iter().enumerate() {
            let (k, t) = (i / 3, i as u64 % 3);
            let alone = suite.trial(k, t).expect("a trial");
            // Everything but the times.
            assert_eq!(untimed(&alone.trial), untimed(&run.trial));
            assert_eq!((run.trial.paths, run.trial.rrt_seed), ([3, 4][k], 5 + t));
            assert_eq!(run.query_micros.count(), run.trial.outage_queries);
        }
        let stats = RrtStatistics::of(&runs.iter().collect::<Vec<_>>());
        let solved = runs.iter().filter(|r| r.trial.solved).count() as u64;
        assert_eq!((stats.trials, stats.solved), (6, solved));
        assert!(stats.median_seconds <= stats.p95_seconds || solved == 0);
    }

    /// A trial without its times, which alone differ between runs.
    fn untimed(r: &RrtTrial) -> RrtTrial {
        RrtTrial {
            seconds: 0.0,
            outage_seconds: 0.0,
            ..r.clone()
        }
    }

    /// Statistics without their times, as text (so that NaNs compare equal).
    fn untimed_statistics(s: RrtStatistics) -> String {
        let timing = 0.0;
        format!(
            "{:?}",
            RrtStatistics {
                median_seconds: timing,
                mean_seconds: timing,
                p95_seconds: timing,
                outage_queries_per_second: timing,
                mean_query_us: timing,
                median_query_us: timing,
                ..s
            }
        )
    }

    /// `parts` shards of `run`'s jobs, through JSON and back as `camp bench` writes and reads
    /// them, with their file names.
    pub(super) fn shard_files<R: Serialize + serde::de::DeserializeOwned>(
        parts: u64,
        run: impl Fn(Shard) -> Vec<Job<R>>,
    ) -> Vec<(String, ShardFile<u8, R>)> {
        // Out of order, as a shell's glob may list them.
        (1..=parts)
            .rev()
            .map(|index| {
                let shard = Shard::new(index, parts).expect("a shard");
                let file = ShardFile {
                    shard,
                    settings: 7,
                    jobs: run(shard),
                };
                let text = serde_json::to_string(&file).expect("serializes");
                let read = serde_json::from_str(&text).expect("reads back");
                (format!("shard-{index}.json"), read)
            })
            .collect()
    }

    #[test]
    fn shards_of_the_rrt_suite_merge_into_the_whole_run() {
        let suite = RrtSuite {
            generators: vec![corridors(3, 4, 0.2), corridors(4, 6, 0.5)],
            trials: 4,
            same_scenario: false,
            seed: 3,
            settings: rrt::Settings::default(),
            connectivity: Connectivity::General,
        };
        let whole = suite.run(|| {}).expect("trials run");
        let files = shard_files(3, |shard| {
            suite.run_shard(shard, || {}).expect("trials run")
        });
        let mut numbers: Vec<u64> = files
            .iter()
            .flat_map(|(_, f)| f.jobs.iter().map(|j| j.job))
            .collect();
        numbers.sort_unstable();
        assert_eq!(
            numbers,
            (0..suite.jobs()).collect::<Vec<_>>(),
            "a partition"
        );
        let (settings, merged) = merge(suite.jobs(), files).expect("merges");
        assert_eq!((settings, merged.len(), suite.jobs()), (7, whole.len(), 8));
        for (a, b) in whole.iter().zip(&merged) {
            assert_eq!(untimed(&a.trial), untimed(&b.trial));
            assert_eq!(a.query_micros.count(), b.query_micros.count());
        }
        for paths in [3, 4] {
            let of = |runs: &[RrtRun]| {
                let these: Vec<&RrtRun> = runs.iter().filter(|r| r.trial.paths == paths).collect();
                untimed_statistics(RrtStatistics::of(&these))
            };
            assert_eq!(of(&whole), of(&merged));
        }
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.95), 4.8);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert!(quantile(&[], 0.5).is_nan());
    }
}
