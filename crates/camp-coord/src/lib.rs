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
