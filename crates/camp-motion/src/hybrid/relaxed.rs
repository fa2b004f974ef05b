//! Relaxed dynamic programming (Lincoln and Rantzer 2006; thesis Algorithm 5.1).
//!
//! Value iteration over a switched system must in principle follow all `2^k` switching
//! sequences. Relaxing the recursion by factors `alpha_lo < 1 < alpha_hi` on the stage cost lets
//! it keep only the sequences needed to represent the value function within those factors:
//! `alpha_lo V*_k <= V_k <= alpha_hi V*_k`.

use serde::{Deserialize, Serialize};

use super::prune::{Pruning, Verdict};
use super::simulate::{HEALTH_RUN_S, Health};
use super::{Controller, Gain, Matrix, Mode, Problem, Rule, State};
use crate::MotionError;

/// The relaxation factors of (5.5), `alpha_lo < 1 < alpha_hi`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Factors", into = "Factors")]
pub struct Relaxation {
    lower: f64,
    upper: f64,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Factors {
    alpha_lo: f64,
    alpha_hi: f64,
}

impl Relaxation {
    /// `alpha_hi = alpha`, `alpha_lo = 1 / alpha`, as in the thesis (`alpha = 2`).
    pub fn symmetric(alpha: f64) -> Result<Self, MotionError> {
        Self::new(1.0 / alpha, alpha)
    }

    /// `0 < alpha_lo < 1 < alpha_hi`, both finite.
    pub fn new(alpha_lo: f64, alpha_hi: f64) -> Result<Self, MotionError> {
        MotionError::check(
            alpha_hi > 1.0 && alpha_hi.is_finite(),
            "alpha_hi",
            alpha_hi,
            "a finite factor > 1",
        )?;
        MotionError::check(
            alpha_lo > 0.0 && alpha_lo < 1.0,
            "alpha_lo",
            alpha_lo,
            "a factor in (0, 1)",
        )?;
        Ok(Relaxation {
            lower: alpha_lo,
            upper: alpha_hi,
        })
    }

    /// `alpha_lo`.
    pub fn lower(&self) -> f64 {
        self.lower
    }

    /// `alpha_hi`.
    pub fn upper(&self) -> f64 {
        self.upper
    }
}

impl TryFrom<Factors> for Relaxation {
    type Error = MotionError;
    fn try_from(f: Factors) -> Result<Self, MotionError> {
        Relaxation::new(f.alpha_lo, f.alpha_hi)
    }
}

impl From<Relaxation> for Factors {
    fn from(r: Relaxation) -> Self {
        Factors {
            alpha_lo: r.lower,
            alpha_hi: r.upper,
        }
    }
}

/// One kept switching sequence: its cost matrix, its first mode, and the optimal first input
/// `u = -K x` of (5.4).
///
/// Every kept matrix is built from kept matrices with the stage cost scaled by `alpha_lo`, so
/// `P` is exactly `alpha_lo` times the cost of following the sequence with optimal inputs, and
/// `K`, the minimizer of that backup, is the sequence's own optimal gain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Candidate {
    /// `P`, symmetric.
    #[serde(with = "matrix_rows")]
    pub p: Matrix,
    /// The first mode of the sequence.
    pub mode: Mode,
    /// `K`, zero when standing.
    #[serde(with = "gain_row")]
    pub gain: Gain,
}

impl Candidate {
    /// `x' P x`.
    pub fn cost(&self, x: &State) -> f64 {
        (x.transpose() * self.p * x)[(0, 0)]
    }
}

/// The counts of one iteration's pruning tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct PruneCounts {
    /// Candidates kept because no combination dominated them.
    pub needed: usize,
    /// Candidates discarded.
    pub dominated: usize,
    /// Candidates kept because the test ran out of cuts (kept: sound, but larger).
    pub undecided: usize,
}

/// Algorithm 5.1 for one problem.
#[derive(Debug, Clone, PartialEq)]
pub struct RelaxedDp {
    problem: Problem,
    relaxation: Relaxation,
    pruning: Pruning,
}

/// What [`RelaxedDp::solve`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// `Pi_k` after the last iteration.
    pub candidates: Vec<Candidate>,
    /// `N_k` for `k = 1, 2, ...` (Fig 5.2).
    pub sizes: Vec<usize>,
    /// The pruning counts of every iteration.
    pub counts: Vec<PruneCounts>,
}

impl RelaxedDp {
    /// The iteration for `problem` with the given relaxation and pruning test.
    pub fn new(
        problem: Problem,
        relaxation: Relaxation,
        pruning: Pruning,
    ) -> Result<Self, MotionError> {
        Ok(RelaxedDp {
            problem,
            relaxation,
            pruning: pruning.validated()?,
        })
    }

    /// The problem.
    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// The relaxation.
    pub fn relaxation(&self) -> Relaxation {
        self.relaxation
    }

    /// `Pi_0 = {0}`: no cost beyond the horizon.
    pub fn start(&self) -> Vec<Candidate> {
        vec![Candidate {
            p: Matrix::zeros(),
            mode: Mode::Drive,
            gain: Gain::zeros(),
        }]
    }

    /// Steps 4-12: back every kept matrix up through both modes, sort by the trace of the upper
    /// matrices, and keep a lower matrix only when no combination of those kept is below its
    /// upper one.
    pub fn step(&self, kept: &[Candidate]) -> (Vec<Candidate>, PruneCounts) {
        let mut proposals: Vec<(Matrix, Candidate)> = kept
            .iter()
            .flat_map(|parent| {
                Mode::BOTH.map(|mode| {
                    let upper = self
                        .problem
                        .backup(&parent.p, mode, self.relaxation.upper)
                        .0;
                    let (lower, gain) = self.problem.backup(&parent.p, mode, self.relaxation.lower);
                    (
                        upper,
                        Candidate {
                            p: lower,
                            mode,
                            gain,
                        },
                    )
                })
            })
            .collect();
        proposals.sort_by(|a, b| a.0.trace().total_cmp(&b.0.trace()));
        let mut next: Vec<Candidate> = Vec::new();
        let mut counts = PruneCounts::default();
        for (upper, candidate) in proposals {
            let matrices: Vec<&Matrix> = next.iter().map(|c| &c.p).collect();
            match self.pruning.test(&upper, &matrices) {
                Verdict::Dominated { .. } => counts.dominated += 1,
                Verdict::Needed { .. } => {
                    counts.needed += 1;
                    next.push(candidate);
                }
                Verdict::Undecided { .. } => {
                    counts.undecided += 1;
                    next.push(candidate);
                }
            }
        }
        (next, counts)
    }

    /// `iterations` steps from `Pi_0`, calling `observe(k, Pi_k)` after each.
    pub fn solve(
        &self,
        iterations: usize,
        mut observe: impl FnMut(usize, &[Candidate]),
    ) -> Solution {
        let mut candidates = self.start();
        let mut sizes = Vec::with_capacity(iterations);
        let mut counts = Vec::with_capacity(iterations);
        for k in 1..=iterations {
            let (next, c) = self.step(&candidates);
            candidates = next;
            sizes.push(candidates.len());
            counts.push(c);
            observe(k, &candidates);
        }
        Solution {
            candidates,
            sizes,
            counts,
        }
    }

    /// Every iteration's table `Pi_1 ..= Pi_iterations`, calling `observe(k, Pi_k)` after
    /// each, with each iteration's pruning counts.
    pub fn tables(
        &self,
        iterations: usize,
        mut observe: impl FnMut(usize, &[Candidate]),
    ) -> (Vec<Vec<Candidate>>, Vec<PruneCounts>) {
        let mut tables = Vec::with_capacity(iterations);
        let solution = self.solve(iterations, |k, candidates| {
            observe(k, candidates);
            tables.push(candidates.to_vec());
        });
        (tables, solution.counts)
    }

    /// The table that ships: the controller of the latest of `tables` (iterations `1..`, as
    /// [`RelaxedDp::tables`] makes them) that reads healthy under `rule` over a
    /// [`HEALTH_RUN_S`] check, with its health; `None` if no table does. The last iteration
    /// need not be the best: a table can lose the candidates that make the cycle regular.
    pub fn ship(
        &self,
        rule: Rule,
        tables: &[Vec<Candidate>],
    ) -> Result<Option<(Controller, Health)>, MotionError> {
        for (i, table) in tables.iter().enumerate().rev() {
            let controller =
                Controller::new(self.problem.clone(), self.relaxation, i + 1, table.clone())?
                    .with_rule(rule);
            let health = Health::assess(&controller, HEALTH_RUN_S)?;
            if health.healthy {
                return Ok(Some((controller, health)));
            }
        }
        Ok(None)
    }

    /// Checks the relaxation inequality (5.5) at `states`:
    /// `min_{u,sigma} {eta V(f) + alpha_lo l} <= V <= min_{u,sigma} {eta V(f) + alpha_hi l}`,
    /// with `V` the value function of `candidates` on both sides: the fixed-point condition that
    /// ends Algorithm 5.1.
    pub fn check(&self, candidates: &[Candidate], states: &[State]) -> RelaxationCheck {
        self.check_step(candidates, candidates, states)
    }

    /// The same inequality with `V_k` of `current` in the middle and `V_{k-1}` of `previous`
    /// in the lookahead: what every iteration guarantees by construction.
    pub fn check_step(
        &self,
        previous: &[Candidate],
        current: &[Candidate],
        states: &[State],
    ) -> RelaxationCheck {
        let value = |x: &State| {
            current
                .iter()
                .map(|c| c.cost(x))
                .fold(f64::INFINITY, f64::min)
        };
        let lookahead = |x: &State, alpha: f64| {
            previous
                .iter()
                .flat_map(|c| Mode::BOTH.map(|m| self.problem.lookahead(&c.p, m, alpha, x)))
                .fold(f64::INFINITY, f64::min)
        };
        let mut check = RelaxationCheck {
            states: states.len(),
            ..RelaxationCheck::default()
        };
        for x in states {
            let v = value(x);
            let lo = lookahead(x, self.relaxation.lower) / v;
            let hi = lookahead(x, self.relaxation.upper) / v;
            check.lower_worst = check.lower_worst.max(lo);
            check.upper_worst = check.upper_worst.min(hi);
            check.lower_violations += usize::from(lo > 1.0 + RELAXATION_SLACK);
            check.upper_violations += usize::from(hi < 1.0 - RELAXATION_SLACK);
        }
        check
    }
}

/// The relative slack allowed in (5.5): the pruning tolerance and rounding in the badly
/// conditioned matrices.
pub const RELAXATION_SLACK: f64 = 1e-6;

/// The result of checking (5.5) at sampled states, as ratios to `V(x)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RelaxationCheck {
    /// States checked.
    pub states: usize,
    /// `max_x lower(x) / V(x)`: at most 1 when the lower inequality holds everywhere.
    pub lower_worst: f64,
    /// `min_x upper(x) / V(x)`: at least 1 when the upper inequality holds everywhere.
    pub upper_worst: f64,
    /// States where the lower inequality fails by more than [`RELAXATION_SLACK`].
    pub lower_violations: usize,
    /// States where the upper one does.
    pub upper_violations: usize,
}

impl Default for RelaxationCheck {
    fn default() -> Self {
        RelaxationCheck {
            states: 0,
            lower_worst: f64::NEG_INFINITY,
            upper_worst: f64::INFINITY,
            lower_violations: 0,
            upper_violations: 0,
        }
    }
}

impl RelaxationCheck {
    /// Whether (5.5) held at every state.
    pub fn holds(&self) -> bool {
        self.lower_violations == 0 && self.upper_violations == 0
    }
}

/// Serializes a matrix as rows.
mod matrix_rows {
    use serde::{Deserialize, Deserializer, Serializer};

    use super::super::{Matrix, STATE};

    pub fn serialize<S: Serializer>(m: &Matrix, s: S) -> Result<S::Ok, S::Error> {
        let rows: [[f64; STATE]; STATE] =
            std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
        serde::Serialize::serialize(&rows, s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Matrix, D::Error> {
        let rows = <[[f64; STATE]; STATE]>::deserialize(d)?;
        Ok(Matrix::from_fn(|i, j| rows[i][j]))
    }
}

/// Serializes a gain as a plain array.
mod gain_row {
    use serde::{Deserialize, Deserializer, Serializer};

    use super::super::{Gain, STATE};

    pub fn serialize<S: Serializer>(g: &Gain, s: S) -> Result<S::Ok, S::Error> {
        let row: [f64; STATE] = std::array::from_fn(|j| g[(0, j)]);
        serde::Serialize::serialize(&row, s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Gain, D::Error> {
        Ok(Gain::from_row_slice(&<[f64; STATE]>::deserialize(d)?))
    }
}
