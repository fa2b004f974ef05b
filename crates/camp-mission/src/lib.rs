//! The layered motion-planning stack of the thesis (chapters 1 and 7), end to end: a mission
//! planner picks waypoints, the coordination layer ([`camp_coord`]) turns them into reference
//! trajectories that keep the team connected, and the motion-control layer ([`camp_motion`])
//! tracks them while the robot that talks to the base station exploits multipath fading.
//!
//! This crate is being built; the office-patrol mission of Fig. 1.5 will live here. What is
//! here: [`layers`], the three layers as traits (mission planner, coordinator, motion
//! controller) with the file's routes, the RRT coordinator and a reference follower;
//! [`office`], the mission file (a scenario with a base station, a radio and speeds) and
//! its radio map; [`robot`], the differential-drive robot driven through its offset point
//! (L255-276) and the tracker that makes it follow a reference; [`sim`], the team in closed
//! loop with connectivity checked exactly on every step.

pub mod layers;
pub mod office;
pub mod robot;
pub mod sim;

pub use camp_coord as coord;
pub use camp_motion as motion;
