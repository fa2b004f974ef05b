//! The coordination layer of camp: N robots on given paths among polygonal obstacles get
//! velocity profiles that keep the group connected by line of sight (thesis chapter 6).
//!
//! The pieces, bottom up: exact planar geometry ([`geometry`]), the connectivity graph with
//! both notions of connectedness ([`connectivity`]), the world of paths and obstacles
//! ([`world`]) and its file format ([`scenario`]), the exact outage detector FIRST_OUTAGE of
//! Algorithm 6.2 ([`outage`]), an independent verifier of plans ([`verify`]) and the exact
//! measure of every outage of a timed plan ([`outages`]), the RRT of Algorithm 6.1 with its
//! variants ([`rrt`]), the exact cell-decomposition planner of Section 6.4 ([`cells`]), which
//! proves infeasibility, and [`planner`], the one entry point to both that verifies what they
//! find. Plans, their files and timed trajectories are in [`plan`], what a viewer animates of
//! them in [`movie`], and the experiments of Figs 6.8-6.11 and Section 6.4 in [`experiment`].
//! Links are by line of sight, or by [`radio`]: a link budget through walls (on camp-radio's
//! model), detected as exactly along moves.
//!
//! From a scenario file to a verified plan, its timed trajectories and a viewer page:
//!
//! ```
//! use camp_coord::{movie::{Movie, plan_movie}, plan::TimedPlan, planner, scenario::*};
//!
//! let text = include_str!("../../../scenarios/fig6_4.toml");
//! let world = Scenario::parse(text, Format::Toml)?.world()?;
//! let answer = planner::solve(&world, &planner::Request::default(), |_| {})?;
//! let plan = answer.solution().expect("solved, and verified: every point is connected");
//! let timed = TimedPlan::new(world.clone(), plan.waypoints.clone(), &[0.5; 3])?;
//! let trajectories = timed.trajectories(); // per robot: time, arc length, x, y, speed
//! let (frames, _) = plan_movie(&timed, None);
//! let page = Movie::of(&world, "Fig 6.4".into(), String::new(), frames, None).page();
//! # assert_eq!(trajectories.len(), 3);
//! # assert_eq!(timed.at(timed.duration()).0, world.goal());
//! # assert!(page.contains("Fig 6.4"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#[cfg(test)]
mod fixtures;

#[cfg(feature = "exact")]
pub mod cells;
pub mod connectivity;
pub mod experiment;
pub mod geometry;
pub mod movie;
pub mod outage;
pub mod outages;
pub mod plan;
pub mod planner;
pub mod proof;
pub mod radio;
pub mod rrt;
pub mod scenario;
pub mod schema;
pub mod verify;
pub mod world;
