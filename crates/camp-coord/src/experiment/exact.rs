//! The exact planner's experiment of Section 6.4: corridor scenarios over combinations of
//! paths and obstacles, optionally cross-checked against the RRT.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::{Generator, Job, Shard, TrialError, mean, quantile};
use crate::cells;
use crate::connectivity::Connectivity;
use crate::planner::{self, Request, Status};
use crate::rrt;

/// The exact planner's experiment of Section 6.4 on corridor scenarios, over combinations of
/// paths and obstacles, optionally cross-checked against the RRT.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactSuite {
    /// One generator per combination (corridors), with its paths and obstacles.
    pub combinations: Vec<(usize, usize, Generator)>,
    /// Trials per combination.
    pub trials: u64,
    /// Trial `t`'s scenario comes from stream `t` of this seed.
    pub seed: u64,
    /// Each trial's time limit, which counts the search and the check of its plan.
    pub time_limit: Option<Duration>,
    /// Also run the bidirectional RRT under local connectivity with this node budget (seed
    /// `t`), to count contradictions: an RRT plan where the exact planner says infeasible.
    pub crosscheck: Option<usize>,
}

/// How an exact trial ended; rows show it as `"solved"`, `"infeasible"` or `"gave_up"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExactStatus {
    /// A plan.
    Solved,
    /// A proof that there is none.
    Infeasible,
    /// Out of time.
    GaveUp,
}

/// The cross-checking RRT's answer; rows show it as `"solved"`, `"gave_up"`, or `""` without
/// a cross-check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RrtAnswer {
    /// No cross-check.
    #[serde(rename = "")]
    NotRun,
    /// A plan.
    #[serde(rename = "solved")]
    Solved,
    /// Out of nodes.
    #[serde(rename = "gave_up")]
    GaveUp,
}

/// One exact trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExactTrial {
    /// Robots.
    pub paths: usize,
    /// Triangles.
    pub obstacles: usize,
    /// The trial's number.
    pub trial: u64,
    /// `"solved"`, `"infeasible"` or `"gave_up"`.
    pub status: ExactStatus,
    /// The search's wall time, s.
    pub seconds: f64,
    /// Cells expanded.
    pub cells_explored: usize,
    /// n-cells in the graph.
    pub nearest_cells: usize,
    /// Cells in the graph.
    pub cells_found: usize,
    /// Slack programs solved.
    pub adjacency_tests: usize,
    /// Cells on the plan.
    pub cells_on_path: usize,
    /// With a cross-check, `"solved"` or `"gave_up"`: the RRT's answer (empty without).
    pub rrt: RrtAnswer,
}

/// The statistics of one combination's trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExactSummary {
    /// Robots.
    pub paths: usize,
    /// Triangles.
    pub obstacles: usize,
    /// Trials run (draws whose start or goal is not locally connected are skipped).
    pub trials: u64,
    /// Trials solved.
    pub solved: usize,
    /// Trials proved infeasible.
    pub infeasible: usize,
    /// Trials out of time.
    pub gave_up: usize,
    /// Search time, s.
    pub median_seconds: f64,
    /// Search time, s.
    pub mean_seconds: f64,
    /// Search time, s.
    pub max_seconds: f64,
    /// Cells expanded.
    pub mean_cells_explored: f64,
    /// n-cells in the graph.
    pub mean_nearest_cells: f64,
    /// n-cells in the graph.
    pub max_nearest_cells: usize,
    /// Cells on the plan, over the solved trials.
    pub mean_cells_on_path: f64,
    /// With a cross-check: trials the RRT solved.
    pub rrt_solved: Option<usize>,
    /// With a cross-check: RRT plans where the exact planner did not find one.
    pub contradictions: Option<usize>,
}

impl ExactSuite {
    /// Every trial of every combination in order, calling `observe(paths, obstacles)` after
    /// each (skipped or not); with each combination's summary.
    pub fn run(
        &self,
        observe: impl FnMut(usize, usize),
    ) -> Result<(Vec<ExactSummary>, Vec<ExactTrial>), TrialError> {
        let jobs = self.run_shard(Shard::WHOLE, observe)?;
        Ok(self.summarize(jobs.into_iter().map(|job| job.result).collect()))
    }

    /// The experiment's jobs: one per trial of each combination. Job `j` is trial
    /// `j % trials` of combination `j / trials`.
    pub fn jobs(&self) -> u64 {
        (self.combinations.len() as u64).saturating_mul(self.trials)
    }

    /// The jobs of `shard` in order, each with its number and its trial (`None` when
    /// skipped), calling `observe(paths, obstacles)` after each; a job gives the same trial in
    /// any shard as in the whole.
    pub fn run_shard(
        &self,
        shard: Shard,
        mut observe: impl FnMut(usize, usize),
    ) -> Result<Vec<Job<Option<ExactTrial>>>, TrialError> {
        let mut jobs = Vec::new();
        for job in shard.jobs(self.jobs()) {
            let (paths, obstacles, generator) = &self.combinations[(job / self.trials) as usize];
            let result = self.trial(generator, (*paths, *obstacles), job % self.trials)?;
            observe(*paths, *obstacles);
            jobs.push(Job { job, result });
        }
        Ok(jobs)
    }

    /// Each combination's summary and the rows of the trials run, from every job's result in
    /// order (as [`ExactSuite::run_shard`] gives them for [`Shard::WHOLE`], or
    /// [`super::merge`] of all shards); results beyond [`ExactSuite::jobs`] are ignored.
    pub fn summarize(
        &self,
        results: Vec<Option<ExactTrial>>,
    ) -> (Vec<ExactSummary>, Vec<ExactTrial>) {
        let mut results = results.into_iter();
        let mut rows = Vec::new();
        let mut summaries = Vec::new();
        for (paths, obstacles, _) in &self.combinations {
            let first = rows.len();
            rows.extend(results.by_ref().take(self.trials as usize).flatten());
            summaries.push(self.summary(*paths, *obstacles, &rows[first..]));
        }
        (summaries, rows)
    }

    /// Trial `t`, or `None` when its start or goal is not locally connected.
    fn trial(
        &self,
        generator: &Generator,
        (paths, obstacles): (usize, usize),
        t: u64,
    ) -> Result<Option<ExactTrial>, TrialError> {
        let world = generator.world(self.seed, t)?;
        let local = |x: &[f64]| world.free(x, Connectivity::Local);
        if !local(&vec![0.0; paths]) || !local(&world.goal()) {
            return Ok(None);
        }
        let request = Request::Exact(cells::Settings {
            time_limit: self.time_limit,
            max_cells: None,
        });
        let answer = planner::solve(&world, &request, |_| {})?;
        let rrt = match self.crosscheck {
            None => RrtAnswer::NotRun,
            Some(max_nodes) => {
                let request = Request::Rrt {
                    settings: rrt::Settings {
                        variant: rrt::Variant::Bidirectional,
                        max_nodes,
                        seed: t,
                        ..rrt::Settings::default()
                    },
                    connectivity: Connectivity::Local,
                };
                match planner::solve(&world, &request, |_| {})?.status {
                    Status::Solved(_) => RrtAnswer::Solved,
                    _ => RrtAnswer::GaveUp,
                }
            }
        };
        let s = *answer
            .stats
            .exact()
            .expect("an exact request has the exact planner's stats");
        Ok(Some(ExactTrial {
            paths,
            obstacles,
            trial: t,
            status: match answer.status {
                Status::Solved(_) => ExactStatus::Solved,
                Status::Infeasible(_) => ExactStatus::Infeasible,
                Status::GaveUp { .. } => ExactStatus::GaveUp,
            },
            seconds: s.seconds,
            cells_explored: s.cells_explored,
            nearest_cells: s.nearest_cells,
            cells_found: s.cells_found,
            adjacency_tests: s.adjacency_tests,
            cells_on_path: s.cells_on_path,
            rrt,
        }))
    }

    fn summary(&self, paths: usize, obstacles: usize, these: &[ExactTrial]) -> ExactSummary {
        let count = |status| these.iter().filter(|r| r.status == status).count();
        let mut seconds: Vec<f64> = these.iter().map(|r| r.seconds).collect();
        seconds.sort_by(f64::total_cmp);
        let mean_of =
            |f: &dyn Fn(&ExactTrial) -> f64| mean(&these.iter().map(f).collect::<Vec<_>>());
        let solved_paths: Vec<f64> = these
            .iter()
            .filter(|r| r.status == ExactStatus::Solved)
            .map(|r| r.cells_on_path as f64)
            .collect();
        let crosschecked = |f: &dyn Fn(&ExactTrial) -> bool| {
            self.crosscheck
                .map(|_| these.iter().filter(|r| f(r)).count())
        };
        ExactSummary {
            paths,
            obstacles,
            trials: these.len() as u64,
            solved: count(ExactStatus::Solved),
            infeasible: count(ExactStatus::Infeasible),
            gave_up: count(ExactStatus::GaveUp),
            median_seconds: quantile(&seconds, 0.5),
            mean_seconds: mean(&seconds),
            max_seconds: seconds.last().copied().unwrap_or(f64::NAN),
            mean_cells_explored: mean_of(&|r| r.cells_explored as f64),
            mean_nearest_cells: mean_of(&|r| r.nearest_cells as f64),
            max_nearest_cells: these.iter().map(|r| r.nearest_cells).max().unwrap_or(0),
            mean_cells_on_path: mean(&solved_paths),
            rrt_solved: crosschecked(&|r| r.rrt == RrtAnswer::Solved),
            contradictions: crosschecked(&|r| {
                r.rrt == RrtAnswer::Solved && r.status != ExactStatus::Solved
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::shard_files;
    use super::super::{corridors, merge};
    use super::*;

    #[test]
    fn shards_of_the_exact_suite_merge_into_the_whole_run() {
        let suite = ExactSuite {
            combinations: vec![(3, 2, corridors(3, 2, 0.5)), (3, 4, corridors(3, 4, 0.7))],
            trials: 5,
            seed: 1,
            time_limit: None,
            crosscheck: Some(500),
        };
        let (summaries, rows) = suite.run(|_, _| {}).expect("trials run");
        let files = shard_files(3, |shard| {
            suite.run_shard(shard, |_, _| {}).expect("trials run")
        });
        let (_, results) = merge(suite.jobs(), files).expect("merges");
        assert_eq!(results.len() as u64, suite.jobs());
        let (merged_summaries, merged_rows) = suite.summarize(results);
        let untimed_row = |r: &ExactTrial| ExactTrial {
            seconds: 0.0,
            ..r.clone()
        };
        let untimed = |s: &ExactSummary| {
            let timing = 0.0;
            format!(
                "{:?}",
                ExactSummary {
                    median_seconds: timing,
                    mean_seconds: timing,
                    max_seconds: timing,
                    ..s.clone()
                }
            )
        };
        assert_eq!(rows.len(), merged_rows.len());
        for (a, b) in rows.iter().zip(&merged_rows) {
            assert_eq!(untimed_row(a), untimed_row(b));
        }
        let texts = |s: &[ExactSummary]| s.iter().map(untimed).collect::<Vec<_>>();
        assert_eq!(texts(&summaries), texts(&merged_summaries));
    }

    #[test]
    fn the_exact_suite_agrees_with_the_rrt_it_is_crosschecked_with() {
        let suite = ExactSuite {
            combinations: vec![(3, 4, corridors(3, 4, 0.5))],
            trials: 8,
            seed: 0,
            time_limit: None,
            crosscheck: Some(2000),
        };
        let mut seen = 0;
        let (summaries, rows) = suite.run(|_, _| seen += 1).expect("trials run");
        assert_eq!(seen, 8);
        let s = &summaries[0];
        assert_eq!(s.trials as usize, rows.len());
        assert_eq!(s.solved + s.infeasible + s.gave_up, rows.len());
        assert_eq!(s.gave_up, 0, "no budget was set");
        assert_eq!(s.contradictions, Some(0));
        assert!(s.rrt_solved.unwrap() <= s.solved);
    }
}
