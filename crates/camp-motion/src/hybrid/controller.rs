use serde::{Deserialize, Serialize};

use super::{Candidate, Matrix, Mode, Problem, Relaxation, State};
use crate::MotionError;

/// The state-triggered controller of Section 5.2: `P* = argmin_{P in Pi_k} x' P x` picks the
/// switching sequence; its first mode is `sigma`, its gain gives `u = -K x`.
///
/// It is a lookup table a small robot can store (matrices, first modes, gains) and is
/// exchanged as JSON; loading checks every entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Table", into = "Table")]
pub struct Controller {
    table: Table,
}

/// The serialized form of a [`Controller`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    problem: Problem,
    relaxation: Relaxation,
    iterations: usize,
    #[serde(default)]
    rule: Rule,
    candidates: Vec<Candidate>,
}

/// How the controller reads its table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rule {
    /// One step of value iteration (5.2) through the table.
    #[default]
    Lookahead,
    /// The first mode of `P* = argmin x' P x` and the optimal first gain of `P*`'s own
    /// switching sequence, stored beside it (the look-up table of feedback gains the thesis
    /// suggests for a small robot, consistent with the `alpha_lo` scale of the matrices).
    #[serde(alias = "first_mode")]
    Sequence,
    /// The thesis' literal law (L1445-1447): the first mode of `P*`, and
    /// `u = -(R + eta Gamma' P* Gamma)^-1 eta Gamma' P* Phi x`, i.e. (5.4) with `P*` substituted
    /// for `P[n+1]`. Since `P* ~ alpha_lo V*`, this weighs `u` by `1 / alpha_lo` more than (5.1).
    Thesis,
}

impl Rule {
    /// Every rule, the default first.
    pub const ALL: [Rule; 3] = [Rule::Lookahead, Rule::Sequence, Rule::Thesis];
}

/// What a control law decides at a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// `sigma`.
    pub mode: Mode,
    /// The acceleration `u`, m/s^2 (0 when standing).
    pub u: f64,
}

/// A state-triggered control law of chapter 5: a mode and an input at every sample.
pub trait Law {
    /// The problem it controls.
    fn problem(&self) -> &Problem;
    /// The mode and input at `x`.
    fn decide(&self, x: &State) -> Decision;
}

impl Controller {
    /// The controller of `Pi_k` after `iterations` steps of relaxed DP.
    pub fn new(
        problem: Problem,
        relaxation: Relaxation,
        iterations: usize,
        candidates: Vec<Candidate>,
    ) -> Result<Self, MotionError> {
        Self::try_from(Table {
            problem,
            relaxation,
            iterations,
            rule: Rule::default(),
            candidates,
        })
    }

    /// The problem it was computed for.
    pub fn problem(&self) -> &Problem {
        &self.table.problem
    }

    /// The mode and input at `x`, by its rule.
    pub fn decide(&self, x: &State) -> Decision {
        match self.rule() {
            Rule::Lookahead => self.look_ahead(x),
            Rule::Sequence | Rule::Thesis => self.first_mode(x),
        }
    }

    /// The relaxation it was computed with.
    pub fn relaxation(&self) -> Relaxation {
        self.table.relaxation
    }

    /// The iterations of relaxed DP behind it.
    pub fn iterations(&self) -> usize {
        self.table.iterations
    }

    /// The table.
    pub fn candidates(&self) -> &[Candidate] {
        &self.table.candidates
    }

    /// The approximate cost-to-go `V_k(x) = min_P x' P x`.
    pub fn value(&self, x: &State) -> f64 {
        self.candidates()
            .iter()
            .map(|c| c.cost(x))
            .fold(f64::INFINITY, f64::min)
    }

    /// The same table read by `rule`.
    pub fn with_rule(mut self, rule: Rule) -> Self {
        self.table.rule = rule;
        self
    }

    /// How it reads its table.
    pub fn rule(&self) -> Rule {
        self.table.rule
    }

    /// `argmin_{sigma, u} { eta V_k(f(x, u, sigma)) + alpha_lo l(x, u) }` (5.2) over the table,
    /// with the stage cost on the scale of the table's matrices (see [`Candidate`]).
    fn look_ahead(&self, x: &State) -> Decision {
        let problem = self.problem();
        let alpha = self.relaxation().lower();
        let modes: Vec<Mode> = Mode::BOTH
            .into_iter()
            .filter(|&m| problem.admissible(m, x))
            .collect();
        let mut best = (f64::INFINITY, Mode::Drive, 0);
        for (index, c) in self.candidates().iter().enumerate() {
            for &mode in &modes {
                let cost = problem.lookahead(&c.p, mode, alpha, x);
                if cost < best.0 {
                    best = (cost, mode, index);
                }
            }
        }
        let (_, mode, index) = best;
        let u = match mode {
            Mode::Stand => 0.0,
            Mode::Drive => {
                -(problem.backup(&self.candidates()[index].p, mode, alpha).1 * x)[(0, 0)]
            }
        };
        Decision { mode, u }
    }

    /// The first mode of the cheapest admissible sequence `P*`, with the gain `rule` gives it.
    fn first_mode(&self, x: &State) -> Decision {
        let c = &self.candidates()[self.best(x)];
        let gain = match (c.mode, self.rule()) {
            (Mode::Stand, _) => {
                return Decision {
                    mode: Mode::Stand,
                    u: 0.0,
                };
            }
            (Mode::Drive, Rule::Thesis) => self.problem().backup(&c.p, Mode::Drive, 1.0).1,
            (Mode::Drive, _) => c.gain,
        };
        Decision {
            mode: Mode::Drive,
            u: -(gain * x)[(0, 0)],
        }
    }

    fn best(&self, x: &State) -> usize {
        let allowed = Mode::BOTH.map(|m| self.problem().admissible(m, x));
        self.candidates()
            .iter()
            .enumerate()
            .filter(|(_, c)| allowed[c.mode as usize])
            .map(|(i, c)| (i, c.cost(x)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
            .unwrap_or_else(|| self.fallback())
    }

    /// A driving candidate, for a state where every candidate's first mode is inadmissible.
    fn fallback(&self) -> usize {
        self.candidates()
            .iter()
            .position(|c| c.mode == Mode::Drive)
            .unwrap_or(0)
    }
}

impl Law for Controller {
    fn problem(&self) -> &Problem {
        Controller::problem(self)
    }

    fn decide(&self, x: &State) -> Decision {
        Controller::decide(self, x)
    }
}

impl TryFrom<Table> for Controller {
    type Error = MotionError;

    fn try_from(table: Table) -> Result<Self, MotionError> {
        MotionError::check(
            !table.candidates.is_empty(),
            "candidates",
            0.0,
            "at least one candidate matrix",
        )?;
        for c in &table.candidates {
            check_matrix(&c.p)?;
            for &g in c.gain.iter() {
                MotionError::check(g.is_finite(), "gain", g, "finite gains")?;
            }
        }
        Ok(Controller { table })
    }
}

impl From<Controller> for Table {
    fn from(c: Controller) -> Self {
        c.table
    }
}

/// A cost matrix must be finite and symmetric (to rounding).
fn check_matrix(p: &Matrix) -> Result<(), MotionError> {
    for &v in p.iter() {
        MotionError::check(v.is_finite(), "p", v, "finite entries")?;
    }
    let asymmetry = (p - p.transpose()).amax();
    MotionError::check(
        asymmetry <= 1e-9 * p.amax().max(f64::MIN_POSITIVE),
        "p",
        asymmetry,
        "a symmetric matrix (this is the largest |p_ij - p_ji|)",
    )
}
