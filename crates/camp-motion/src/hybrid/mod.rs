//! State-triggered stopping by hybrid optimal control (thesis chapter 5).
//!
//! A robot with a data buffer chooses from its state whether to stand and transmit or drive
//! and catch up.
//!
//! - [`BufferRobot`]: the switched affine model in the augmented state
//!   `(Delta, v, Delta_I, z, 1)`, discretized exactly; [`Problem`]: the discounted cost (5.1).
//! - [`RelaxedDp`]: Algorithm 5.1, value iteration over both modes that keeps only the
//!   switching sequences the value function needs, within the factors of [`Relaxation`]; the
//!   pruning test is an LMI decided by [`Pruning`].
//! - [`Controller`]: the lookup table the iteration leaves (matrices, first modes, gains), read
//!   by one of three [`Rule`]s; [`RecedingHorizon`]: a near-optimal reference law that
//!   enumerates switching sequences with the buffer modelled exactly. Both are a [`Law`].
//! - [`Simulation`]: the continuous plant with the buffer floor, throughput noise and buffer
//!   impulses; [`Trajectory::limit_cycle`] measures what it settles into.
//! - [`Solve`] and [`Run`]: the two as experiments, relaxed DP to a shipped and checked
//!   controller, and a controller's closed loop measured.

mod controller;
mod experiment;
mod game;
mod horizon;
mod model;
mod path;
mod problem;
mod prune;
mod relaxed;
mod riccati;
mod simulate;

pub use controller::{Controller, Decision, Law, Rule};
pub use experiment::{
    Run, RunReport, Solve, SolveReport, Solved, Spread, SpreadRow, SpreadSummary,
};
pub use horizon::{MAX_HORIZON, MAX_SWITCHES, RecedingHorizon};
pub use model::{BufferRobot, Matrix, Mode, STATE, State};
pub use path::SinePath;
pub use problem::{Gain, Problem};
pub use prune::{PruneMethod, Pruning, Verdict};
pub use relaxed::{
    Candidate, PruneCounts, RELAXATION_SLACK, Relaxation, RelaxationCheck, RelaxedDp, Solution,
};
pub use riccati::riccati_step;
pub use simulate::{
    HEALTH_RUN_S, Health, Impulse, LimitCycle, MIN_PERIOD_SAMPLES, Plant, STOP_FRACTION_SLACK,
    Sample, Simulation, Trajectory,
};
