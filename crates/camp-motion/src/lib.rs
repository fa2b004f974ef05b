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

pub mod control;
mod error;
pub mod hybrid;
mod roots;
pub mod stopping;
pub mod timed;

pub use camp_radio as radio;
pub use error::MotionError;
