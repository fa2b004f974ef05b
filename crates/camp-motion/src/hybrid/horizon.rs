//! A near-optimal reference for the chapter's laws: receding-horizon enumeration of switching
//! sequences, each followed with its optimal inputs, under an exactly modelled buffer.
//!
//! The buffer decouples from the motion: `z` moves at a rate set by the mode alone, no input
//! reaches it, and `Q` is diagonal. So the cost (5.1) of a switching sequence splits into the
//! motion's optimal quadratic cost, by the Riccati recursion (5.3) with `z`'s weight left out,
//! and the buffer's cost, summed exactly along its clamped path `z <- max(0, z + (R_in - U) tau)`
//! (a lossless buffer that cannot go below empty). Relaxed DP instead fits quadratics over all
//! of `R^5`, which know nothing of the floor.

use rayon::prelude::*;

use super::{Decision, Law, Matrix, Mode, Problem, State, riccati_step};
use crate::MotionError;

/// Every sample, the cheapest of all switching sequences of `horizon` samples with at most
/// `max_switches` switches (cost (5.1) truncated at the horizon), whose first step it applies.
#[derive(Debug, Clone)]
pub struct RecedingHorizon {
    problem: Problem,
    horizon: usize,
    max_switches: usize,
    motion_q: Matrix,
}

/// The longest horizon, in samples: the enumeration grows as `horizon^(max_switches + 1)`.
pub const MAX_HORIZON: usize = 200;
/// The most switches per sequence.
pub const MAX_SWITCHES: usize = 6;

/// The cheapest sequence found so far: its cost, first mode and first gain's input.
#[derive(Debug, Clone, Copy)]
struct Best {
    cost: f64,
    decision: Decision,
}

impl Best {
    const NONE: Best = Best {
        cost: f64::INFINITY,
        decision: Decision {
            mode: Mode::Drive,
            u: 0.0,
        },
    };

    fn min(self, other: Best) -> Best {
        if other.cost < self.cost { other } else { self }
    }
}

impl RecedingHorizon {
    /// The law for `problem` over `horizon` samples (`1..=MAX_HORIZON`) and sequences of at most
    /// `max_switches` switches (`0..=MAX_SWITCHES`).
    pub fn new(problem: Problem, horizon: usize, max_switches: usize) -> Result<Self, MotionError> {
        MotionError::check(
            (1..=MAX_HORIZON).contains(&horizon),
            "horizon",
            horizon as f64,
            format!("1 to {MAX_HORIZON} samples"),
        )?;
        MotionError::check(
            max_switches <= MAX_SWITCHES,
            "max_switches",
            max_switches as f64,
            format!("at most {MAX_SWITCHES} switches"),
        )?;
        let mut motion_q = problem.q();
        motion_q[(3, 3)] = 0.0;
        Ok(RecedingHorizon {
            problem,
            horizon,
            max_switches,
            motion_q,
        })
    }

    /// The horizon, in samples.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// The most switches per sequence.
    pub fn max_switches(&self) -> usize {
        self.max_switches
    }

    /// The truncated cost (5.1) of the cheapest sequence from `x`, and its first step.
    pub fn plan(&self, x: &State) -> (f64, Decision) {
        let best = Mode::BOTH
            .par_iter()
            .map(|&last| {
                let mut segments = Vec::with_capacity(self.max_switches + 1);
                self.extend(&Matrix::zeros(), self.horizon, last, 0, &mut segments, x)
            })
            .reduce(|| Best::NONE, Best::min);
        (best.cost, best.decision)
    }

    /// The cheapest sequence whose samples `end..horizon` are `segments` (latest first), with
    /// motion cost-to-go `x' p_end x` from `end`, and whose segment before them is in `mode`.
    fn extend(
        &self,
        p_end: &Matrix,
        end: usize,
        mode: Mode,
        switches: usize,
        segments: &mut Vec<(Mode, usize)>,
        x: &State,
    ) -> Best {
        let other = match mode {
            Mode::Stand => Mode::Drive,
            Mode::Drive => Mode::Stand,
        };
        let (phi, gamma) = self.problem.sampled(mode);
        let eta = self.problem.eta();
        let r = self.problem.r();
        let mut p = *p_end;
        let mut best = Best::NONE;
        for start in (0..end).rev() {
            let (next, gain) = riccati_step(&p, phi, gamma, &self.motion_q, r, eta);
            p = next;
            segments.push((mode, end - start));
            let found = if start == 0 {
                let motion = (x.transpose() * p * x)[(0, 0)];
                let u = match mode {
                    Mode::Stand => 0.0,
                    Mode::Drive => -(gain * x)[(0, 0)],
                };
                Best {
                    cost: motion + self.buffer_cost(segments, x[3]),
                    decision: Decision { mode, u },
                }
            } else if switches < self.max_switches {
                self.extend(&p, start, other, switches + 1, segments, x)
            } else {
                Best::NONE
            };
            segments.pop();
            best = best.min(found);
        }
        best
    }

    /// `sum_n eta^n q_z z[n]^2` along the clamped buffer path of `segments` (latest first) from
    /// `z0`.
    fn buffer_cost(&self, segments: &[(Mode, usize)], z0: f64) -> f64 {
        let weight = self.problem.q()[(3, 3)];
        let eta = self.problem.eta();
        let (mut z, mut discount, mut total) = (z0, 1.0, 0.0);
        for &(mode, length) in segments.iter().rev() {
            let change = self.problem.sampled(mode).0[(3, 4)];
            for _ in 0..length {
                total += discount * weight * z * z;
                z = (z + change).max(0.0);
                discount *= eta;
            }
        }
        total
    }
}

impl Law for RecedingHorizon {
    fn problem(&self) -> &Problem {
        &self.problem
    }

    fn decide(&self, x: &State) -> Decision {
        self.plan(x).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hybrid::BufferRobot;

    fn problem() -> Problem {
        Problem::thesis(BufferRobot::thesis(1.0).unwrap())
    }

    /// The cost of following `modes` from `x` with the inputs `inputs`, on the sampled plant
    /// with the clamped buffer: (5.1) summed over the samples.
    fn rollout(pr: &Problem, modes: &[Mode], inputs: &[f64], x: State) -> f64 {
        let (mut x, mut discount, mut total) = (x, 1.0, 0.0);
        for (&mode, &u) in modes.iter().zip(inputs) {
            total += discount * pr.stage_cost(&x, u);
            let (phi, gamma) = pr.sampled(mode);
            let z = (x[3] + phi[(3, 4)]).max(0.0);
            x = phi * x + gamma * u;
            x[3] = z;
            discount *= pr.eta();
        }
        total
    }

    /// Every sequence of `h` modes with at most `s` switches.
    fn sequences(h: usize, s: usize) -> Vec<Vec<Mode>> {
        let mut all = vec![vec![Mode::Stand], vec![Mode::Drive]];
        for _ in 1..h {
            all = all
                .into_iter()
                .flat_map(|seq| {
                    Mode::BOTH.into_iter().map(move |m| {
                        let mut next = seq.clone();
                        next.push(m);
                        next
                    })
                })
                .filter(|seq| seq.windows(2).filter(|w| w[0] != w[1]).count() <= s)
                .collect();
        }
        all
    }

    #[test]
    fn the_enumeration_finds_the_cheapest_of_all_short_sequences() {
        // Against brute force: every sequence of 8 samples with up to 3 switches, each with the
        // optimal inputs found by the time-varying Riccati recursion on the full state, rolled
        // out on the clamped plant. The buffer starts near empty so that the floor matters.
        let pr = problem();
        let law = RecedingHorizon::new(pr.clone(), 8, 3).unwrap();
        for x in [
            State::from([0.3, 0.8, -0.2, 0.15, 1.0]),
            State::from([-1.5, 0.0, 0.4, 0.0, 1.0]),
            State::from([0.8, 1.3, 0.0, 2.0, 1.0]),
        ] {
            let (cost, decision) = law.plan(&x);
            let mut brute = (f64::INFINITY, Mode::Drive, 0.0);
            for modes in sequences(8, 3) {
                // Optimal inputs of the motion part (the buffer does not depend on them).
                let mut q = pr.q();
                q[(3, 3)] = 0.0;
                let mut p = Matrix::zeros();
                let mut gains = Vec::new();
                for &m in modes.iter().rev() {
                    let (phi, gamma) = pr.sampled(m);
                    let (next, k) = riccati_step(&p, phi, gamma, &q, pr.r(), pr.eta());
                    p = next;
                    gains.push(k);
                }
                gains.reverse();
                let mut state = x;
                let mut inputs = Vec::new();
                for (&m, k) in modes.iter().zip(&gains) {
                    let u = -(k * state)[(0, 0)];
                    inputs.push(u);
                    let (phi, gamma) = pr.sampled(m);
                    let z = (state[3] + phi[(3, 4)]).max(0.0);
                    state = phi * state + gamma * u;
                    state[3] = z;
                }
                let c = rollout(&pr, &modes, &inputs, x);
                if c < brute.0 {
                    brute = (c, modes[0], inputs[0]);
                }
            }
            assert!(
                (cost - brute.0).abs() <= 1e-9 * brute.0,
                "{cost} vs brute force {brute:?}"
            );
            assert_eq!(decision.mode, brute.1);
            assert!((decision.u - brute.2).abs() <= 1e-9 * (1.0 + brute.2.abs()));
        }
    }

    #[test]
    fn bad_settings_are_named() {
        let name = |r: Result<RecedingHorizon, MotionError>| match r {
            Err(MotionError::InvalidParameter { name, .. }) => name,
            other => panic!("accepted: {other:?}"),
        };
        assert_eq!(name(RecedingHorizon::new(problem(), 0, 2)), "horizon");
        assert_eq!(
            name(RecedingHorizon::new(problem(), 10, 99)),
            "max_switches"
        );
    }
}
