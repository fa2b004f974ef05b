//! The layered motion-planning stack of the thesis (chapters 1 and 7), end to end: a mission
//! planner picks waypoints, the coordination layer ([`camp_coord`]) turns them into reference
//! trajectories that keep the team connected, and the motion-control layer ([`camp_motion`])
//! tracks them while the robot that talks to the base station exploits multipath fading.
//!
//! - [`office`]: the mission file (a scenario with a base station, a radio, speeds and the
//!   base robot's tracking bound) and its radio map.
//! - [`layers`]: the mission planner and the coordinator as traits, with the file's routes and
//!   the RRT coordinator; the motion controllers are camp-motion's
//!   ([`camp_motion::control`]).
//! - [`robot`]: the differential-drive robot driven through its offset point (L255-276).
//! - [`sim`]: the team in closed loop under the connectivity guard, every step checked exactly.
//! - [`mission`]: the office patrol of Fig. 1.5, run once per base-robot controller.
//! - [`evaluate`]: each controller's run measured beside its counterfactuals.
//!
//! A motion controller of your own plugs in as the base robot's: here, one that stands
//! wherever the SNR is above 10 dB and otherwise follows its reference. The guard keeps the
//! team connected and the robot within its tracking bound whatever the controller asks.
//!
//! ```
//! use camp_mission::layers::{FileRoutes, RrtCoordinator};
//! use camp_mission::mission::Mission;
//! use camp_motion::control::{Follow, MotionController, Sense};
//! use camp_mission::office::MissionFile;
//! use camp_mission::sim;
//!
//! struct StandAbove10Db;
//!
//! impl MotionController for StandAbove10Db {
//!     fn speed(&mut self, s: &Sense) -> f64 {
//!         if s.snr > 10.0 { 0.0 } else { Follow.speed(s) }
//!     }
//! }
//!
//! let file = MissionFile::parse(include_str!("../../../scenarios/office.toml"))?;
//! let mission = Mission::plan(file.office()?, &FileRoutes, &RrtCoordinator::default())?;
//! let mut controllers: Vec<Box<dyn MotionController>> = vec![
//!     Box::new(StandAbove10Db), // robot 0 talks to the base station
//!     Box::new(Follow),
//!     Box::new(Follow),
//! ];
//! let run = sim::run(
//!     &mission.office,
//!     &mission.reference,
//!     &mut controllers,
//!     &mission.map,
//!     &mission.stepping,
//! );
//! assert_eq!(run.connected_fraction(), 1.0);
//! assert!(run.max_tracking_error_m[0] <= mission.office.tracking_bound_m + 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod evaluate;
pub mod layers;
pub mod mission;
pub mod office;
pub mod robot;
pub mod sim;

pub use camp_coord as coord;
pub use camp_motion as motion;
