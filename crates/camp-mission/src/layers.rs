//! The three layers of Fig 1.4 as interfaces, with the implementations the office mission
//! uses. Communication awareness lives inside a layer and leaves the interfaces alone: the
//! coordinator keeps lines of sight, a motion controller may exploit fading within the slack
//! the coordinator grants.
//!
//! - [`MissionPlanner`]: which places each robot visits, in order.
//! - [`Coordinator`]: paths through those places and a timed plan for all robots together (a
//!   [`Reference`]) that keeps the group connected.
//! - The motion controller, one robot's speed along its path at each sample from what it
//!   senses, is the motion-control layer's own ([`camp_motion::control::MotionController`]).

use camp_coord::connectivity::Connectivity;
use camp_coord::geometry::{Point, Polyline};
use camp_coord::outage::ExactDetector;
use camp_coord::plan::{state_at, timed};
use camp_coord::rrt::{self, Settings, Status};
use camp_coord::verify::{PlanError, Verifier};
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
    /// A plan failed the independent verifier: a bug, not a user error.
    #[error("the coordinator's plan failed verification (a bug in camp): {0}")]
    Unverified(#[from] PlanError),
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

/// The coordination layer's output: every robot's path and one timed plan for all of them.
#[derive(Debug, Clone)]
pub struct Reference {
    /// The paths and the walls.
    pub world: World,
    /// The plan: configurations (each robot's distance along its path, m), connected
    /// throughout.
    pub waypoints: Vec<Vec<f64>>,
    /// When each waypoint is reached, s, with every robot within its top speed.
    pub times: Vec<f64>,
}

impl Reference {
    /// Times `waypoints` in `world` at the robots' top `speeds`.
    pub fn timed(world: World, waypoints: Vec<Vec<f64>>, speeds: &[f64]) -> Self {
        let (times, _) = timed(&world, &waypoints, speeds);
        Reference {
            world,
            waypoints,
            times,
        }
    }

    /// How long the plan takes, s.
    pub fn duration(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// Where each robot should be along its path at `t`, m, and how fast it moves then, m/s.
    pub fn at(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        state_at(&self.waypoints, &self.times, t)
    }
}

/// The coordination layer: from waypoints to a [`Reference`] that keeps the group connected.
pub trait Coordinator {
    /// Paths through each robot's waypoints among `office`'s walls, and the timed plan.
    fn coordinate(
        &self,
        office: &Office,
        waypoints: &[Vec<Point>],
    ) -> Result<Reference, LayerError>;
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
    ) -> Result<Reference, LayerError> {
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
        let mut detector = ExactDetector::new(&world, Connectivity::General);
        let outcome = rrt::plan(&mut detector, &world.goal(), &self.settings, |_| {});
        if outcome.status != Status::Solved {
            return Err(LayerError::Unsolved {
                nodes: outcome.stats.nodes,
                seconds: outcome.stats.seconds,
            });
        }
        Verifier::new(&world, Connectivity::General).plan(&outcome.waypoints)?;
        Ok(Reference::timed(world, outcome.waypoints, &office.speeds))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::office::MissionFile;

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
        Verifier::new(&reference.world, Connectivity::General)
            .plan(&reference.waypoints)
            .expect("connected throughout");
        let (start, _) = reference.at(0.0);
        assert!(start.iter().all(|&s| s == 0.0));
        assert_eq!(reference.at(reference.duration()).0, reference.world.goal());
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
