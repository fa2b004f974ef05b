//! Channel-triggered stopping under a hard tracking bound (thesis chapter 3).
//!
//! A robot samples the SNR every `delta` metres along its path and may lag or lead its
//! reference by at most `Delta_max`. Inside that [`TrackingWindow`] it stops where the SNR is
//! high and catches up later; with the SNR distribution known it stops when the current sample
//! beats the [`Thresholds`] of an optimal stopping rule. A [`StopAndGo`] controller runs any
//! [`Strategy`], on a robot or in the event-driven simulator ([`run_path`], [`monte_carlo`]).
//! [`ResultingSnr`] is the analysis: the SNR distribution each strategy produces. A
//! [`Scenario`] puts them together for the five [`Case`]s of Table 3.1; [`Curve`] runs them
//! against the tracking bound and the mean SNR (Figs 3.10, 3.11, 3.20).

mod analysis;
mod curve;
mod experiment;
mod kink;
mod online;
mod simulate;
mod strategy;
mod thresholds;
mod window;

pub use analysis::ResultingSnr;
pub use curve::{Curve, CurveRow, DENSE_SAMPLE_COST, THESIS_BOUNDS, ThresholdCurve};
pub use experiment::{
    Case, CaseStrategy, DenseAnalysis, DenseField, MAX_DENSE_HORIZON, MAX_NEIGHBOUR_CORRELATION,
    Scenario,
};
pub use online::Online;
pub use simulate::{
    Estimate, MonteCarlo, MonteCarloOutcome, PathOutcome, Step, monte_carlo, run_path,
};
pub use strategy::{
    Decision, FullyInformed, PartiallyInformed, Situation, StopAndGo, Strategy, Uninformed,
};
pub use thresholds::{MARKOV_PANELS_PER_ROOT_SCALE, Thresholds};
pub use window::{MAX_HORIZON, TrackingWindow};
