//! The motion-control layer of camp: a robot tracks a reference trajectory along its path and
//! may lag or lead it, within a bound the coordination layer allows, to spend more time where
//! the radio channel is good (thesis chapters 3-5).
//!
//! - [`stopping`]: channel-triggered optimal stopping under a hard tracking bound (chapter 3).
//! - [`timed`]: time-triggered stopping with a tracking feedback loop (chapter 4).
//! - [`hybrid`]: state-triggered stopping by relaxed dynamic programming (chapter 5).
//! - [`control`]: the interface a mission drives them through, a robot's speed at each
//!   sample ([`control::MotionController`]), with a reference follower and the three behind it.
//!
//! The channel is seen only through [`camp_radio`]: SNR distributions, fields and utilities.
//!
//! A robot that may lag its reference by half a metre, sampling a Rayleigh channel every half
//! wavelength, stops where the SNR beats the threshold for the samples it has left (case 1A of
//! chapter 3), and gains capacity over the robot that never stops (case 0):
//!
//! ```
//! use camp_motion::stopping::{Case, Scenario};
//! use camp_radio::{Nakagami, utility::Capacity};
//!
//! let scenario = Scenario::thesis(Nakagami::rayleigh(10.0)?, 0.125, 0.5);
//! let capacity = Capacity::new(1.0)?;
//! let thresholds = scenario.thresholds(Case::PartialSparse, &capacity)?.expect("case 1A");
//! // The more samples are left, the pickier the robot.
//! assert!(thresholds.as_slice().windows(2).all(|t| t[0] <= t[1]));
//! let gain = scenario.analytic(Case::PartialSparse, &capacity)?
//!     / scenario.analytic(Case::Uninformed, &capacity)?;
//! assert!(gain > 1.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod control;
mod error;
pub mod hybrid;
pub mod limits;
mod roots;
pub mod stopping;
pub mod timed;

pub use camp_radio as radio;
pub use error::MotionError;
