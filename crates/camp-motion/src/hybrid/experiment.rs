//! The chapter 5 experiments as library calls: relaxed DP solved to a shipped controller with
//! its checks (Fig 5.2, `camp hybrid solve`), and a controller's closed loop measured (Figs
//! 5.4-5.6, `camp hybrid simulate`), and how the loop varies with the iteration and the pruning
//! tolerance (`camp hybrid spread`).

use std::time::Instant;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::{
    Candidate, Controller, HEALTH_RUN_S, Health, Impulse, Plant, Problem, PruneCounts, Pruning,
    Relaxation, RelaxationCheck, RelaxedDp, Rule, Simulation, State, Trajectory,
};
use crate::MotionError;

/// Relaxed DP run for a number of iterations, the table that ships, and its checks.
#[derive(Debug, Clone, PartialEq)]
pub struct Solve {
    /// The iteration.
    pub dp: RelaxedDp,
    /// How many iterations to run.
    pub iterations: usize,
    /// How the shipped controller reads its table.
    pub rule: Rule,
    /// States sampled to check the relaxation inequality (5.5).
    pub check_states: usize,
    /// The seed of the sampled states.
    pub seed: u64,
}

/// What relaxed DP gave, as `camp hybrid solve --json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolveReport {
    /// The iterations run.
    pub iterations: usize,
    /// The iteration whose table shipped.
    pub shipped_iteration: usize,
    /// The matrices of the shipped table.
    pub candidates: usize,
    /// `N_k` for every iteration `k` (Fig 5.2).
    pub sizes: Vec<usize>,
    /// The first iteration at which `N_k` reaches 90 % of its largest value.
    pub stopped_growing_at: Option<usize>,
    /// Pruning tests that ended undecided, over all iterations.
    pub undecided_tests: usize,
    /// The relaxation inequality (5.5) at the sampled states.
    pub relaxation_check: RelaxationCheck,
    /// The shipped controller's closed-loop check.
    pub health: Health,
    /// How long the iterations took, s.
    pub elapsed_s: f64,
}

/// A solved controller.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// The table that shipped.
    pub controller: Controller,
    /// The report.
    pub report: SolveReport,
    /// Each iteration's pruning counts.
    pub counts: Vec<PruneCounts>,
}

impl Solve {
    /// Runs the iterations, calling `observe(k, Pi_k)` after each, and ships the latest healthy
    /// table; `None` if no iteration gave one.
    pub fn run(
        &self,
        observe: impl FnMut(usize, &[Candidate]),
    ) -> Result<Option<Solved>, MotionError> {
        let started = Instant::now();
        let (tables, counts) = self.dp.tables(self.iterations, observe);
        let elapsed_s = started.elapsed().as_secs_f64();
        let Some((controller, health)) = self.dp.ship(self.rule, &tables)? else {
            return Ok(None);
        };
        let relaxation_check = self.dp.check(
            controller.candidates(),
            &sample_states(self.check_states, self.seed),
        );
        let sizes: Vec<usize> = tables.iter().map(Vec::len).collect();
        let report = SolveReport {
            iterations: self.iterations,
            shipped_iteration: controller.iterations(),
            candidates: controller.candidates().len(),
            stopped_growing_at: stopped_growing(&sizes),
            undecided_tests: counts.iter().map(|c| c.undecided).sum(),
            sizes,
            relaxation_check,
            health,
            elapsed_s,
        };
        Ok(Some(Solved {
            controller,
            report,
            counts,
        }))
    }
}

/// The first iteration at which N_k reaches 90 % of its largest value: where the growth stops.
fn stopped_growing(sizes: &[usize]) -> Option<usize> {
    let last_max = *sizes.iter().max()?;
    sizes
        .iter()
        .position(|&n| n as f64 >= 0.9 * last_max as f64)
        .map(|i| i + 1)
}

/// States in the region the closed loop visits, with the constant 1.
fn sample_states(n: usize, seed: u64) -> Vec<State> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            State::from([
                rng.random_range(-3.0..3.0),
                rng.random_range(0.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(0.0..4.0),
                1.0,
            ])
        })
        .collect()
}

/// A controller's closed loop on its own model, with disturbances, measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// How long, how finely, and the noise's seed.
    pub simulation: Simulation,
    /// Standard deviation of white Gaussian noise on `U_hat`, drawn every sample.
    pub stand_noise_std: f64,
    /// Data added to the buffer at given times.
    pub impulses: Vec<Impulse>,
    /// The initial `(Delta, v, Delta_I, z)`.
    pub x0: [f64; 4],
    /// The limit cycle is measured from this time, s, until the first impulse or the end.
    pub settle_s: f64,
}

/// What a run gives, as `camp hybrid simulate --json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// The limit cycle's mean period, s.
    pub period_s: Option<f64>,
    /// Its fraction of time standing.
    pub stop_fraction: Option<f64>,
    /// Whole cycles measured.
    pub cycles: usize,
    /// The shortest and longest period, s.
    pub period_range_s: Option<(f64, f64)>,
    /// `max |Delta|`, m.
    pub max_abs_delta_m: f64,
    /// `max z`.
    pub max_buffer: f64,
    /// The longest stop, s.
    pub longest_stop_s: f64,
    /// (5.1) from the initial state, summed at the controller's samples.
    pub discounted_cost: f64,
    /// (5.1)'s stage cost per second over the limit cycle's whole cycles.
    pub mean_stage_cost_per_s: Option<f64>,
    /// The iterations of relaxed DP behind the controller.
    pub controller_iterations: usize,
    /// How the controller read its table.
    pub rule: Rule,
}

impl Run {
    /// Runs `controller` on the plant of its own model with this run's disturbances.
    pub fn run(&self, controller: &Controller) -> Result<(Trajectory, RunReport), MotionError> {
        let plant = Plant {
            robot: *controller.problem().robot(),
            stand_noise_std: self.stand_noise_std,
            impulses: self.impulses.clone(),
        };
        let run = self.simulation.run(controller, &plant, self.x0)?;
        let until = self
            .impulses
            .iter()
            .map(|i| i.time_s)
            .fold(self.simulation.duration_s, f64::min);
        let cycle = run.limit_cycle(self.settle_s, until);
        let report = RunReport {
            period_s: cycle.map(|c| c.period_s),
            stop_fraction: cycle.map(|c| c.stop_fraction),
            cycles: cycle.map_or(0, |c| c.cycles),
            period_range_s: cycle.map(|c| c.period_range_s),
            max_abs_delta_m: run.max_abs_delta(),
            max_buffer: run.max_buffer(),
            longest_stop_s: run.longest_stop_s(),
            discounted_cost: run.discounted_cost(controller.problem()),
            mean_stage_cost_per_s: cycle
                .map(|c| run.mean_stage_cost_per_s(controller.problem(), &c)),
            controller_iterations: controller.iterations(),
            rule: controller.rule(),
        };
        Ok((run, report))
    }
}

/// How the closed loop varies with the iteration and the pruning tolerance: the controller of
/// every iteration in `from..=to`, for each tolerance, read by every rule and checked by
/// [`Health::assess`] (`camp hybrid spread`).
#[derive(Debug, Clone, PartialEq)]
pub struct Spread {
    /// The problem.
    pub problem: Problem,
    /// The relaxation.
    pub relaxation: Relaxation,
    /// The pruning test; its tolerance is each of `tolerances` in turn.
    pub pruning: Pruning,
    /// The first iteration checked (from 1).
    pub from: usize,
    /// The last iteration checked, at least `from`.
    pub to: usize,
    /// The pruning tolerances.
    pub tolerances: Vec<f64>,
}

/// One controller of a [`Spread`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpreadRow {
    /// The pruning tolerance.
    pub tolerance: f64,
    /// The iteration.
    pub iteration: usize,
    /// Its table's matrices.
    pub candidates: usize,
    /// How the table is read.
    pub rule: Rule,
    /// Whether the closed loop is healthy.
    pub healthy: bool,
    /// The limit cycle's period, s.
    pub period_s: Option<f64>,
    /// Its stop fraction.
    pub stop_fraction: Option<f64>,
    /// The longest stop, s.
    pub longest_stop_s: f64,
    /// `max |Delta|` over the check's second half, m.
    pub max_abs_delta_m: f64,
    /// The cost (5.1) from rest with an empty buffer.
    pub discounted_cost: f64,
}

/// Per tolerance and rule: how many controllers are healthy, their periods and median cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpreadSummary {
    /// The pruning tolerance.
    pub tolerance: f64,
    /// The rule.
    pub rule: Rule,
    /// Controllers checked.
    pub controllers: usize,
    /// Healthy ones.
    pub healthy: usize,
    /// The shortest and longest period of the healthy ones, s.
    pub healthy_period_range_s: Option<(f64, f64)>,
    /// The median over the healthy tables of the cost (5.1) from rest with an empty buffer.
    pub healthy_median_cost: Option<f64>,
}

impl Spread {
    /// Every controller, calling `observe(tolerance, k, Pi_k)` after each iteration.
    pub fn run(
        &self,
        mut observe: impl FnMut(f64, usize, &[Candidate]),
    ) -> Result<Vec<SpreadRow>, MotionError> {
        MotionError::check(
            (1..=self.to).contains(&self.from),
            "from",
            self.from as f64,
            format!("an iteration from 1 to to = {}", self.to),
        )?;
        let mut rows = Vec::new();
        for &tolerance in &self.tolerances {
            let pruning = Pruning {
                tolerance,
                ..self.pruning
            };
            let dp = RelaxedDp::new(self.problem.clone(), self.relaxation, pruning)?;
            let (tables, _) = dp.tables(self.to, |k, c| observe(tolerance, k, c));
            for (i, table) in tables.iter().enumerate().skip(self.from - 1) {
                for rule in Rule::ALL {
                    let c = Controller::new(
                        self.problem.clone(),
                        self.relaxation,
                        i + 1,
                        table.clone(),
                    )?
                    .with_rule(rule);
                    let h = Health::assess(&c, HEALTH_RUN_S)?;
                    rows.push(SpreadRow {
                        tolerance,
                        iteration: i + 1,
                        candidates: table.len(),
                        rule,
                        healthy: h.healthy,
                        period_s: h.cycle.map(|c| c.period_s),
                        stop_fraction: h.cycle.map(|c| c.stop_fraction),
                        longest_stop_s: h.longest_stop_s,
                        max_abs_delta_m: h.max_abs_delta_m,
                        discounted_cost: h.discounted_cost,
                    });
                }
            }
        }
        Ok(rows)
    }

    /// The rows summarised per tolerance and rule.
    pub fn summary(&self, rows: &[SpreadRow]) -> Vec<SpreadSummary> {
        let mut summary = Vec::new();
        for &tolerance in &self.tolerances {
            for rule in Rule::ALL {
                let mine: Vec<&SpreadRow> = rows
                    .iter()
                    .filter(|r| r.tolerance == tolerance && r.rule == rule)
                    .collect();
                let periods: Vec<f64> = mine
                    .iter()
                    .filter(|r| r.healthy)
                    .filter_map(|r| r.period_s)
                    .collect();
                let mut costs: Vec<f64> = mine
                    .iter()
                    .filter(|r| r.healthy)
                    .map(|r| r.discounted_cost)
                    .collect();
                costs.sort_by(f64::total_cmp);
                summary.push(SpreadSummary {
                    tolerance,
                    rule,
                    healthy_median_cost: costs.get(costs.len() / 2).copied(),
                    controllers: mine.len(),
                    healthy: mine.iter().filter(|r| r.healthy).count(),
                    healthy_period_range_s: (!periods.is_empty()).then(|| {
                        (
                            periods.iter().copied().fold(f64::INFINITY, f64::min),
                            periods.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                        )
                    }),
                });
            }
        }
        summary
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hybrid::BufferRobot;

    #[test]
    fn growth_stops_where_the_sizes_reach_their_plateau() {
        assert_eq!(stopped_growing(&[1, 2, 4, 8, 95, 100, 97, 99]), Some(5));
        assert_eq!(stopped_growing(&[]), None);
    }

    #[test]
    fn the_thesis_problem_ships_a_controller_that_cycles() {
        let problem = Problem::thesis(BufferRobot::thesis(1.0).expect("valid"));
        let relaxation = Relaxation::symmetric(2.0).expect("valid");
        let dp = RelaxedDp::new(problem, relaxation, Pruning::default()).expect("valid");
        let solve = Solve {
            dp,
            iterations: 40,
            rule: Rule::Lookahead,
            check_states: 50,
            seed: 1,
        };
        let solved = solve
            .run(|_, _| {})
            .expect("valid")
            .expect("a healthy table");
        assert_eq!(solved.report.sizes.len(), 40);
        assert_eq!(solved.counts.len(), 40);
        assert!(solved.report.health.healthy);
        let run = Run {
            simulation: Simulation::default(),
            stand_noise_std: 0.0,
            impulses: vec![Impulse {
                time_s: 40.0,
                data: 5.0,
            }],
            x0: [0.0; 4],
            settle_s: 20.0,
        };
        let (trajectory, report) = run.run(&solved.controller).expect("valid");
        assert!(report.cycles > 0 && report.max_buffer > 5.0, "{report:?}");
        assert!(!trajectory.samples.is_empty());
    }
}
