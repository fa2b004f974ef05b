//! The three layers of Fig 1.4 as interfaces, with the implementations the office mission
//! uses. Communication awareness lives inside a layer and leaves the interfaces alone: the
//! coordinator keeps the robots' links (by sight or by radio), a motion controller may exploit
//! fading within the slack the coordinator grants.
//!
//! - [`MissionPlanner`]: which places each robot visits, in order.
//! - [`Coordinator`]: paths through those places and a timed plan for all robots together (a
//!   [`TimedPlan`], the robots' references) that keeps the group connected.
//! - The motion controller, one robot's speed along its path at each sample from what it
//!   senses, is the motion-control layer's own ([`camp_motion::control::MotionController`]).

use camp_coord::connectivity::Connectivity;
use camp_coord::geometry::{Point, Polyline};
use camp_coord::plan::TimedPlan;
use camp_coord::planner::{self, Request, Status, solve};
use camp_coord::rrt::Settings;
use camp_coord::world::{World, WorldError};

use crate::office::Office;

/// Why a layer could not do its part.
#[derive(Debug, thiserror::Error)]
pub enum LayerError {
    /// The mission's waypoints do not make paths clear of the walls.
    #[error("the mission's paths: {0}")]
    Paths(#[from] WorldError),
    /// A robot was given fewer than two waypoints, or two equal in a row.
    #[error("robot {robot}'s waypoints do not make a path: {reason}")]
    Waypoints {
        /// The robot.
        robot: usize,
        /// What is wrong.
        reason: String,
    },
    /// The coordinator found no plan within its budget.
    #[error(
        "the coordinator found no connected plan within {nodes} RRT nodes ({seconds:.1} s); \
         raise its node budget or move the waypoints"
    )]
    Unsolved {
        /// The tree's size when it gave up.
        nodes: usize,
        /// How long it searched.
        seconds: f64,
    },
    /// The planner could not start (the team is disconnected at the start or the goal), or
    /// its plan failed the independent verifier (a bug, not a user error).
    #[error("the coordinator: {0}")]
    Planner(#[from] planner::Error),
}

/// The mission layer: the places each robot must visit, in order, m.
pub trait MissionPlanner {
    /// One list of waypoints per robot.
    fn waypoints(&self, office: &Office) -> Vec<Vec<Point>>;
}

/// The patrol routes written in the mission file, as they are.
#[derive(Debug, Clone, Copy, Default)]
pub struct FileRoutes;

impl MissionPlanner for FileRoutes {
    fn waypoints(&self, office: &Office) -> Vec<Vec<Point>> {
        office
            .world
            .paths()
            .iter()
            .map(|p| p.vertices().to_vec())
            .collect()
    }
}

/// The coordination layer: from waypoints to a timed plan that keeps the group connected.
pub trait Coordinator {
    /// Paths through each robot's waypoints among `office`'s walls (the plan's world), and
    /// the plan timed at the robots' top speeds.
    fn coordinate(
        &self,
        office: &Office,
        waypoints: &[Vec<Point>],
    ) -> Result<TimedPlan, LayerError>;
}

/// Straight paths between the waypoints, and the RRT of chapter 6 (Algorithm 6.1 with the
/// exact outage detector) for the velocity profiles, under general connectivity. Its plan is
/// checked by the independent verifier before it is returned.
#[derive(Debug, Clone)]
pub struct RrtCoordinator {
    /// The search.
    pub settings: Settings,
}

impl Default for RrtCoordinator {
    /// The bidirectional RRT with shortcuts: the fastest to a short plan (docs/coord.md).
    fn default() -> Self {
        RrtCoordinator {
            settings: Settings {
                seed: 1,
                ..Settings::default()
            },
        }
    }
}

impl Coordinator for RrtCoordinator {
    fn coordinate(
        &self,
        office: &Office,
        waypoints: &[Vec<Point>],
    ) -> Result<TimedPlan, LayerError> {
        let paths = waypoints
            .iter()
            .enumerate()
            .map(|(robot, w)| {
                Polyline::new(w.clone()).map_err(|e| LayerError::Waypoints {
                    robot,
                    reason: e.to_string(),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let world = World::new(paths, office.world.obstacles().to_vec())?;
        let world = match office.world.radio() {
            Some(radio) => world.with_radio(radio.clone())?,
            None => world,
        };
        let request = Request::Rrt {
            settings: self.settings.clone(),
            connectivity: Connectivity::General,
        };
        let answer = solve(&world, &request, |_| {})?;
        let stats = *answer
            .stats
            .rrt()
            .expect("an RRT request has the RRT's stats");
        let Status::Solved(plan) = answer.status else {
            return Err(LayerError::Unsolved {
                nodes: stats.nodes,
                seconds: stats.seconds,
            });
        };
        let waypoints = plan.into_inner().waypoints;
        Ok(TimedPlan::new(world, waypoints, &office.speeds)
            .expect("a verified plan is a plan for its world"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::office::MissionFile;
    use camp_coord::verify::Verifier;

    fn office() -> Office {
        MissionFile::parse(include_str!("../../../scenarios/office.toml"))
            .expect("TOML")
            .office()
            .expect("a valid mission")
    }

    #[test]
    fn the_layers_give_the_office_a_connected_plan_within_the_speed_limits() {
        let office = office();
        let waypoints = FileRoutes.waypoints(&office);
        let reference = RrtCoordinator::default()
            .coordinate(&office, &waypoints)
            .expect("the office can be patrolled");
        Verifier::new(reference.world(), Connectivity::General)
            .plan(reference.waypoints())
            .expect("connected throughout");
        let (start, _) = reference.at(0.0);
        assert!(start.iter().all(|&s| s == 0.0));
        assert_eq!(
            reference.at(reference.duration()).0,
            reference.world().goal()
        );
        // No robot's reference outruns it.
        let steps = 2000;
        for k in 0..steps {
            let t = reference.duration() * k as f64 / steps as f64;
            let (_, v) = reference.at(t);
            for (r, (v, top)) in v.iter().zip(&office.speeds).enumerate() {
                assert!(
                    v.abs() <= top * (1.0 + 1e-12),
                    "robot {r} at {v} m/s, t = {t}"
                );
            }
        }
    }

    #[test]
    fn waypoints_through_a_wall_are_refused() {
        let office = office();
        let mut waypoints = FileRoutes.waypoints(&office);
        waypoints[1] = vec![[1.0, 4.6], [1.0, 2.0]];
        let error = RrtCoordinator::default()
            .coordinate(&office, &waypoints)
            .expect_err("robot 1 walks through the southern wall");
        assert!(error.to_string().contains("robot 1"), "{error}");
    }
}
