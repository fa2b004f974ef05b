//! The coordination layer of camp: N robots on given paths among polygonal obstacles get
//! velocity profiles that keep the group connected by line of sight (thesis chapter 6).
//!
//! The pieces, bottom up: exact planar geometry ([`geometry`]), the connectivity graph with
//! both notions of connectedness ([`connectivity`]), the world of paths and obstacles
//! ([`world`]) and its file format ([`scenario`]), the exact outage detector FIRST_OUTAGE of
//! Algorithm 6.2 ([`outage`]), an independent verifier of plans ([`verify`]), the RRT of
//! Algorithm 6.1 with its variants ([`rrt`]), plans with their timed trajectories
//! ([`plan`]) and what a viewer animates of them ([`movie`]), and the exact cell-decomposition planner of Section 6.4 ([`cells`]), which
//! proves infeasibility. The crate knows nothing of radio.
//!
//! From a scenario file to a verified plan, its timed trajectories and what a viewer shows:
//!
//! ```
//! use camp_coord::connectivity::Connectivity;
//! use camp_coord::movie::{Movie, plan_movie};
//! use camp_coord::outage::ExactDetector;
//! use camp_coord::plan::timed;
//! use camp_coord::rrt::{self, Settings, Status};
//! use camp_coord::scenario::{Format, Scenario};
//! use camp_coord::verify::verify;
//!
//! let text = include_str!("../../../scenarios/fig6_4.toml");
//! let world = Scenario::parse(text, Format::Toml)?.world()?;
//! let mut detector = ExactDetector::new(&world, Connectivity::General);
//! let outcome = rrt::plan(&mut detector, &world.goal(), &Settings::default(), |_| {});
//! assert_eq!(outcome.status, Status::Solved);
//! // The independent check: every point of every move keeps the group connected.
//! verify(&world, &outcome.waypoints, Connectivity::General)?;
//! let speeds = [0.5; 3]; // m/s, per robot
//! let (arrivals, trajectories) = timed(&world, &outcome.waypoints, &speeds);
//! assert_eq!(trajectories.len(), 3);
//! let (frames, _) = plan_movie(&world, &outcome.waypoints, &speeds, None);
//! let movie = Movie::of(&world, "Fig 6.4".into(), String::new(), frames, None);
//! assert_eq!(movie.times.last(), arrivals.last());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#[cfg(test)]
mod fixtures;

pub mod cells;
pub mod connectivity;
pub mod geometry;
pub mod movie;
pub mod outage;
pub mod plan;
pub mod rrt;
pub mod scenario;
pub mod schema;
pub mod verify;
pub mod world;
