use serde::{Deserialize, Serialize};

use super::{BufferRobot, Matrix, Mode, STATE, State, riccati_step};
use crate::MotionError;

/// A row vector acting on the state: the feedback gain of `u = -K x`.
pub type Gain = nalgebra::SMatrix<f64, 1, STATE>;

/// The discounted hybrid LQ problem (5.1): the robot sampled every `tau` seconds, the stage cost
/// `l(x, u) = x' diag(q) x + r u^2` and the discount `eta` per sample.
///
/// The buffer constraint `z >= 0` of (5.1) is left to the plant (the simulator clamps the
/// buffer), as in the thesis: the value function is a minimum of quadratics over all of `R^5`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Parameters", into = "Parameters")]
pub struct Problem {
    parameters: Parameters,
    sampled: [(Matrix, State); 2],
}

/// What defines a [`Problem`]; its serialized form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Parameters {
    robot: BufferRobot,
    tau_s: f64,
    state_weights: [f64; STATE],
    input_weight: f64,
    discount: f64,
}

impl Problem {
    /// The longest sample time, s.
    pub const MAX_TAU_S: f64 = 100.0;

    /// The problem with sample time `tau` (s), `Q = diag(state_weights)` (each `>= 0`),
    /// `R = input_weight > 0` and discount `eta` in `(0, 1)`.
    pub fn new(
        robot: BufferRobot,
        tau: f64,
        state_weights: [f64; STATE],
        input_weight: f64,
        eta: f64,
    ) -> Result<Self, MotionError> {
        Self::try_from(Parameters {
            robot,
            tau_s: tau,
            state_weights,
            input_weight,
            discount: eta,
        })
    }

    /// The thesis' sample time `tau`, s (L1483).
    pub const THESIS_TAU_S: f64 = 0.1;
    /// The thesis' state weights, `Q = diag(1, 0, 1, 5, 0)` over `(Delta, v, Delta_I, z, 1)`.
    pub const THESIS_Q: [f64; STATE] = [1.0, 0.0, 1.0, 5.0, 0.0];
    /// The thesis' input weight `R`.
    pub const THESIS_R: f64 = 1.0;
    /// The thesis' discount `eta` per sample.
    pub const THESIS_ETA: f64 = 0.9;

    /// The problem of L1483 for `robot`: sampled every [`Self::THESIS_TAU_S`], weighted by
    /// [`Self::THESIS_Q`] and [`Self::THESIS_R`], discounted by [`Self::THESIS_ETA`].
    pub fn thesis(robot: BufferRobot) -> Self {
        Problem::new(
            robot,
            Self::THESIS_TAU_S,
            Self::THESIS_Q,
            Self::THESIS_R,
            Self::THESIS_ETA,
        )
        .expect("the thesis' weights are valid")
    }

    /// The robot.
    pub fn robot(&self) -> &BufferRobot {
        &self.parameters.robot
    }

    /// The sample time `tau`, s.
    pub fn tau(&self) -> f64 {
        self.parameters.tau_s
    }

    /// The discount `eta` per sample.
    pub fn eta(&self) -> f64 {
        self.parameters.discount
    }

    /// `Q`.
    pub fn q(&self) -> Matrix {
        Matrix::from_diagonal(&State::from(self.parameters.state_weights))
    }

    /// `R`.
    pub fn r(&self) -> f64 {
        self.parameters.input_weight
    }

    /// The sampled `(Phi, Gamma)` of `mode`.
    pub fn sampled(&self, mode: Mode) -> &(Matrix, State) {
        &self.sampled[mode as usize]
    }

    /// The buffer constraint of (5.1), `z >= 0` at the next sample, for `mode` at `x`.
    ///
    /// The value function is computed without the constraint, so a law must check it: without
    /// this guard a minimizer can choose to stand for ever at `z = 0` while the robot falls
    /// behind. The buffer moves by `(R_in - U) tau` a sample, so a buffer that should land
    /// exactly on 0 may land an ulp below it; the comparison forgives rounding on the scale
    /// of the two terms, so that the decision does not depend on how the buffer was summed.
    pub fn admissible(&self, mode: Mode, x: &State) -> bool {
        let (phi, _) = self.sampled(mode);
        let change = phi[(3, 4)] * x[4];
        x[3] + change >= -1e-9 * (x[3].abs() + change.abs())
    }

    /// The stage cost `l(x, u)`.
    pub fn stage_cost(&self, x: &State, u: f64) -> f64 {
        (x.transpose() * self.q() * x)[(0, 0)] + self.r() * u * u
    }

    /// One step of (5.3) backwards through `mode` from the cost-to-go `x' p x`, with the stage
    /// cost scaled by `alpha` (the relaxation of (5.5); 1 for the plain cost): the new matrix
    /// and the minimizing gain of (5.4).
    pub fn backup(&self, p: &Matrix, mode: Mode, alpha: f64) -> (Matrix, Gain) {
        let (phi, gamma) = self.sampled(mode);
        riccati_step(
            p,
            phi,
            gamma,
            &(self.q() * alpha),
            self.r() * alpha,
            self.eta(),
        )
    }

    /// `min_u { eta x+' p x+ + alpha l(x, u) }` with `x+ = Phi x + Gamma u` of `mode`: the
    /// one-step lookahead of (5.2) through the quadratic `p`.
    pub fn lookahead(&self, p: &Matrix, mode: Mode, alpha: f64, x: &State) -> f64 {
        let (phi, gamma) = self.sampled(mode);
        let eta = self.eta();
        let next = phi * x;
        let constant = eta * (next.transpose() * p * next)[(0, 0)]
            + alpha * (x.transpose() * self.q() * x)[(0, 0)];
        if mode == Mode::Stand {
            return constant;
        }
        let curvature = eta * (gamma.transpose() * p * gamma)[(0, 0)] + alpha * self.r();
        let slope = eta * (gamma.transpose() * p * next)[(0, 0)];
        constant - slope * slope / curvature
    }
}

impl TryFrom<Parameters> for Problem {
    type Error = MotionError;

    fn try_from(parameters: Parameters) -> Result<Self, MotionError> {
        let p = parameters;
        BufferRobot::new(
            p.robot.braking,
            p.robot.v_ref,
            p.robot.inflow,
            p.robot.stand_throughput,
            p.robot.drive_throughput,
        )?;
        MotionError::check(
            p.tau_s > 0.0 && p.tau_s <= Self::MAX_TAU_S,
            "tau",
            p.tau_s,
            format!("a sample time in (0, {}] s", Self::MAX_TAU_S),
        )?;
        for w in p.state_weights {
            MotionError::check(w >= 0.0 && w.is_finite(), "Q", w, "finite weights >= 0")?;
        }
        MotionError::check(
            p.input_weight > 0.0 && p.input_weight.is_finite(),
            "R",
            p.input_weight,
            "a finite weight > 0",
        )?;
        MotionError::check(
            p.discount > 0.0 && p.discount < 1.0,
            "eta",
            p.discount,
            "a discount in (0, 1)",
        )?;
        let sampled = Mode::BOTH.map(|mode| p.robot.discretize(mode, p.tau_s));
        Ok(Problem {
            parameters: p,
            sampled,
        })
    }
}

impl From<Problem> for Parameters {
    fn from(problem: Problem) -> Self {
        problem.parameters
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem() -> Problem {
        Problem::thesis(BufferRobot::thesis(1.0).unwrap())
    }

    #[test]
    fn the_lookahead_is_the_minimum_over_inputs_of_the_backed_up_cost() {
        let pr = problem();
        let p = pr
            .backup(
                &pr.backup(&Matrix::zeros(), Mode::Drive, 1.0).0,
                Mode::Stand,
                1.0,
            )
            .0;
        let x = State::from([0.4, 0.7, -0.3, 1.2, 1.0]);
        for mode in Mode::BOTH {
            // The backed-up matrix evaluated at x is the lookahead minimum (5.3).
            let (backed, gain) = pr.backup(&p, mode, 1.5);
            let direct = (x.transpose() * backed * x)[(0, 0)];
            let look = pr.lookahead(&p, mode, 1.5, &x);
            assert!(
                (direct - look).abs() <= 1e-10 * direct.abs(),
                "{direct} vs {look}"
            );
            // And the gain attains it: perturbing u only raises the cost.
            let (phi, gamma) = pr.sampled(mode);
            let cost = |u: f64| {
                let next = phi * x + gamma * u;
                pr.eta() * (next.transpose() * p * next)[(0, 0)] + 1.5 * pr.stage_cost(&x, u)
            };
            let u = -(gain * x)[(0, 0)];
            assert!((cost(u) - look).abs() <= 1e-10 * look.abs());
            if mode == Mode::Drive {
                assert!(cost(u + 0.01) > cost(u) && cost(u - 0.01) > cost(u));
            }
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        let robot = *problem().robot();
        let bad = [
            Problem::new(robot, 0.0, [1.0; 5], 1.0, 0.9),
            Problem::new(robot, 0.1, [1.0, -1.0, 0.0, 0.0, 0.0], 1.0, 0.9),
            Problem::new(robot, 0.1, [1.0; 5], 0.0, 0.9),
            Problem::new(robot, 0.1, [1.0; 5], 1.0, 1.0),
        ];
        let names: Vec<_> = bad
            .into_iter()
            .map(|r| match r {
                Err(MotionError::InvalidParameter { name, .. }) => name,
                other => panic!("accepted: {other:?}"),
            })
            .collect();
        assert_eq!(names, ["tau", "Q", "R", "eta"]);
    }

    #[test]
    fn the_problem_round_trips_through_json_and_checks_what_it_loads() {
        let pr = problem();
        let text = serde_json::to_string(&pr).unwrap();
        let back: Problem = serde_json::from_str(&text).unwrap();
        assert_eq!(back, pr);
        let broken = text.replace("\"discount\":0.9", "\"discount\":1.5");
        let err = serde_json::from_str::<Problem>(&broken).unwrap_err();
        assert!(err.to_string().contains("eta = 1.5"), "{err}");
    }
}
