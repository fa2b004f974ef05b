//! The layered motion-planning stack of the thesis (chapters 1 and 7), end to end: a mission
//! planner picks waypoints, the coordination layer ([`camp_coord`]) turns them into reference
//! trajectories that keep the team connected, and the motion-control layer ([`camp_motion`])
//! tracks them while the robot that talks to the base station exploits multipath fading.
//!
//! - [`office`]: the mission file (a scenario with a base station, a radio, speeds and the
//!   base robot's tracking bound) and its radio map.
//! - [`layers`]: the three layers as traits (mission planner, coordinator, motion controller)
//!   with the file's routes, the RRT coordinator and the reference follower.
//! - [`fading`]: the base robot's controllers of chapters 3-5 behind the motion-control trait.
//! - [`robot`]: the differential-drive robot driven through its offset point (L255-276).
//! - [`sim`]: the team in closed loop under the connectivity guard, every step checked exactly.
//! - [`mission`]: the office patrol of Fig. 1.5, run once per base-robot controller.

pub mod fading;
pub mod layers;
pub mod mission;
pub mod office;
pub mod robot;
pub mod sim;

pub use camp_coord as coord;
pub use camp_motion as motion;
