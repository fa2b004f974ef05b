//! Time-triggered stopping with a tracking loop (thesis chapter 4).
//!
//! For robots with slow channel sensors: drive for `tau_d`, stop, measure the SNR, and stand for
//! a time that depends on it, as a stop-length policy says ([`ThresholdPolicy`], or the
//! [`OptimalPolicy`] of the quantized problem, cross-checked by the [`AffinePolicy`] its KKT
//! conditions give). A PI [`TrackingLoop`] biases the channel estimate to keep the robot near
//! its reference; the circle criterion (4.8) says for which poles that is guaranteed stable.

mod closed_loop;
mod compare;
mod policy;
mod table;
mod tracking;

pub use closed_loop::{
    ClosedLoop, Cycle, LoopRun, LoopSettings, MAX_ESTIMATOR_WINDOW, MAX_RUN_SAMPLES, MAX_START_M,
    StopDecision, Stopper,
};
pub use compare::{PolicyComparison, PolicyPoint};
pub use policy::{
    AffinePolicy, BIN_DB, BIN_RANGE_DB, FINE_BIN_DB, OptimalPolicy, PolicyPerformance, SnrBins,
    StopBudget, ThresholdPolicy, driving_utility,
};
pub use table::{THESIS_OMEGAS_DB, Table, TableResult, TableRow};
pub use tracking::{CircleCheck, TrackingLoop};
