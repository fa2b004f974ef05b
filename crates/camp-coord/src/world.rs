//! The world of Section 6.1: N robots on given paths among polygonal obstacles. A configuration
//! `x` holds each robot's arc length along its own path, `x in [0, L_1] x ... x [0, L_N]`.

use crate::connectivity::{Connectivity, Links, MAX_ROBOTS, pairs};
use crate::geometry::{Aabb, Point, Polygon, Polyline};
use crate::radio::RadioLinks;

/// Paths and obstacles, and what links two robots: line of sight, or a radio link budget.
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    paths: Vec<Polyline>,
    obstacles: Vec<Polygon>,
    radio: Option<RadioLinks>,
}

/// Why paths and obstacles do not make a world.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorldError {
    /// No robots, or more than one graph row holds.
    #[error("a world needs 1 to {MAX_ROBOTS} robots, got {0}")]
    Robots(usize),
    /// A path comes closer to an obstacle than [`MIN_CLEARANCE`] without entering it.
    #[error(
        "robot {robot}'s path passes {clearance_m:e} m from obstacle {obstacle} on its segment \
         {segment}; keep at least {MIN_CLEARANCE:e} m clear"
    )]
    PathTouchesObstacle {
        /// The robot, from 0.
        robot: usize,
        /// The segment, by the index of its first vertex.
        segment: usize,
        /// The obstacle, from 0.
        obstacle: usize,
        /// The distance between them, m.
        clearance_m: f64,
    },
    /// A path runs through an obstacle's interior.
    #[error("robot {robot}'s path enters obstacle {obstacle} on its segment {segment}")]
    PathEntersObstacle {
        /// The robot, from 0.
        robot: usize,
        /// The segment, by the index of its first vertex.
        segment: usize,
        /// The obstacle, from 0.
        obstacle: usize,
    },
    /// A radio model whose attenuations do not match the obstacles one to one.
    #[error("the radio model has {got} obstacle attenuations for {obstacles} obstacles")]
    Attenuations {
        /// Attenuations given.
        got: usize,
        /// Obstacles in the world.
        obstacles: usize,
    },
    /// A radio model with a value no link budget can use.
    #[error("the radio model's {field} is {value}; it must be {expected}")]
    Radio {
        /// The field, as [`RadioLinks`] and its budget name it.
        field: String,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

/// What a value of a radio model must be.
#[derive(Debug, Clone, Copy)]
enum Must {
    Finite,
    Positive,
    NotNegative,
    /// At least 0 dB, infinite for an opaque obstacle.
    Attenuation,
}

impl Must {
    fn holds(self, v: f64) -> bool {
        match self {
            Must::Finite => v.is_finite(),
            Must::Positive => v.is_finite() && v > 0.0,
            Must::NotNegative => v.is_finite() && v >= 0.0,
            Must::Attenuation => v >= 0.0,
        }
    }

    fn says(self) -> &'static str {
        match self {
            Must::Finite => "finite",
            Must::Positive => "finite and > 0",
            Must::NotNegative => "finite and >= 0",
            Must::Attenuation => ">= 0 (infinite: opaque)",
        }
    }
}

/// How far every path must stay from every obstacle, m. A robot cannot drive touching a wall,
/// and a path on an obstacle's boundary would leave the robot's computed position a rounding
/// error inside or outside it, so that its lines of sight flicker.
pub const MIN_CLEARANCE: f64 = 1e-6;

/// Whether `path` keeps [`MIN_CLEARANCE`] from `obstacle`, as [`World::new`] asks of every
/// pair: for generators that redraw one obstacle rather than a whole world.
pub fn clear_of(path: &Polyline, obstacle: &Polygon) -> bool {
    path.vertices()
        .windows(2)
        .all(|w| fault(w[0], w[1], obstacle).is_none())
}

/// How a path segment fails to keep clear of an obstacle.
enum Fault {
    Enters,
    /// Closer than [`MIN_CLEARANCE`], by this distance, m.
    Touches(f64),
}

fn fault(a: Point, b: Point, obstacle: &Polygon) -> Option<Fault> {
    if obstacle.blocks(a, b) {
        return Some(Fault::Enters);
    }
    let clearance_m = obstacle.distance_to_segment(a, b);
    (clearance_m < MIN_CLEARANCE).then_some(Fault::Touches(clearance_m))
}

impl World {
    /// The world, if every path keeps [`MIN_CLEARANCE`] from every obstacle.
    pub fn new(paths: Vec<Polyline>, obstacles: Vec<Polygon>) -> Result<Self, WorldError> {
        if paths.is_empty() || paths.len() > MAX_ROBOTS {
            return Err(WorldError::Robots(paths.len()));
        }
        for (robot, path) in paths.iter().enumerate() {
            for (segment, w) in path.vertices().windows(2).enumerate() {
                for (obstacle, o) in obstacles.iter().enumerate() {
                    match fault(w[0], w[1], o) {
                        None => {}
                        Some(Fault::Enters) => {
                            return Err(WorldError::PathEntersObstacle {
                                robot,
                                segment,
                                obstacle,
                            });
                        }
                        Some(Fault::Touches(clearance_m)) => {
                            return Err(WorldError::PathTouchesObstacle {
                                robot,
                                segment,
                                obstacle,
                                clearance_m,
                            });
                        }
                    }
                }
            }
        }
        Ok(World {
            paths,
            obstacles,
            radio: None,
        })
    }

    /// The same world with links by `radio` instead of by sight.
    pub fn with_radio(self, radio: RadioLinks) -> Result<Self, WorldError> {
        if radio.attenuation_db.len() != self.obstacles.len() {
            return Err(WorldError::Attenuations {
                got: radio.attenuation_db.len(),
                obstacles: self.obstacles.len(),
            });
        }
        let b = &radio.budget;
        let fields = [
            ("budget.tx_power_dbm", b.tx_power_dbm, Must::Finite),
            ("budget.antenna_gains_db", b.antenna_gains_db, Must::Finite),
            ("budget.noise_floor_dbm", b.noise_floor_dbm, Must::Finite),
            ("budget.wavelength_m", b.wavelength_m, Must::Positive),
            ("budget.min_distance_m", b.min_distance_m, Must::Positive),
            (
                "budget.path_loss_exponent",
                b.path_loss_exponent,
                Must::NotNegative,
            ),
            ("threshold_db", radio.threshold_db, Must::Finite),
            ("fade_margin_db", radio.fade_margin_db, Must::Finite),
        ]
        .map(|(field, value, must)| (field.to_string(), value, must));
        let walls = (radio.attenuation_db.iter().enumerate())
            .map(|(k, &a)| (format!("attenuation_db[{k}]"), a, Must::Attenuation));
        let mut all = fields.into_iter().chain(walls);
        if let Some((field, value, must)) = all.find(|(_, v, must)| !must.holds(*v)) {
            return Err(WorldError::Radio {
                field,
                value,
                expected: must.says(),
            });
        }
        Ok(World {
            radio: Some(radio),
            ..self
        })
    }

    /// The radio model of its links, `None` when they are by line of sight.
    pub fn radio(&self) -> Option<&RadioLinks> {
        self.radio.as_ref()
    }

    /// The paths, one per robot.
    pub fn paths(&self) -> &[Polyline] {
        &self.paths
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Polygon] {
        &self.obstacles
    }

    /// The box around every path and obstacle.
    pub fn bounds(&self) -> Aabb {
        Aabb::around(
            self.paths
                .iter()
                .flat_map(|p| p.vertices().iter().copied())
                .chain(
                    self.obstacles
                        .iter()
                        .flat_map(|o| o.vertices().iter().copied()),
                ),
        )
    }

    /// The goal configuration: every robot at the end of its path.
    pub fn goal(&self) -> Vec<f64> {
        self.paths.iter().map(Polyline::length).collect()
    }

    /// Where the robots are at configuration `x` (each clamped to its path).
    pub fn positions(&self, x: &[f64]) -> Vec<Point> {
        self.paths.iter().zip(x).map(|(p, &s)| p.at(s)).collect()
    }

    /// The links of `G_C(x)`: by sight, or by the radio model.
    pub fn links(&self, x: &[f64]) -> Links {
        let positions = self.positions(x);
        let mut links = Links::empty(positions.len());
        for [i, j] in pairs(positions.len()) {
            if self.linked(positions[i], positions[j]) {
                links.insert(i, j);
            }
        }
        links
    }

    /// Whether robots at `a` and `b` are linked: by sight, or by the radio model.
    pub fn linked(&self, a: Point, b: Point) -> bool {
        let mut walls = (0..self.obstacles.len()).filter(|&o| self.obstacles[o].blocks(a, b));
        match &self.radio {
            None => walls.next().is_none(),
            Some(radio) => radio.open(crate::radio::distance(a, b), radio.walls_db(walls)),
        }
    }

    /// Whether `x` is free (not in outage) under `notion`.
    pub fn free(&self, x: &[f64], notion: Connectivity) -> bool {
        notion.holds(&self.links(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{block, line};

    #[test]
    fn obstacles_cut_lines_of_sight() {
        let wall = Polygon::new(vec![[1.0, -1.0], [2.0, -1.0], [2.0, 1.0], [1.0, 1.0]]).unwrap();
        // Three robots at the starts of short paths, at (0, 0), (3, 0) and (1.5, 2).
        let path = |a: Point, b: Point| Polyline::new(vec![a, b]).unwrap();
        let world = World::new(
            vec![
                path([0.0, 0.0], [-1.0, 0.0]),
                path([3.0, 0.0], [4.0, 0.0]),
                path([1.5, 2.0], [1.5, 3.0]),
            ],
            vec![wall],
        )
        .unwrap();
        let links = world.links(&[0.0; 3]);
        assert!(!links.has(0, 1) && links.has(0, 2) && links.has(1, 2));
        assert!(links.connected());
    }

    #[test]
    fn two_robots_lose_sight_behind_a_block_between_their_paths() {
        let world = World::new(
            vec![line(0.0, 10.0), line(2.0, 10.0)],
            vec![block(4.0, 6.0, 0.5, 1.5)],
        )
        .unwrap();
        assert_eq!(world.goal(), vec![10.0, 10.0]);
        assert!(world.free(&[0.0, 0.0], Connectivity::General));
        assert!(
            !world.free(&[5.0, 5.0], Connectivity::General),
            "the block is between them"
        );
        assert!(
            world.free(&[5.0, 9.0], Connectivity::General),
            "seen past its corner"
        );
        assert_eq!(world.positions(&[5.0, 99.0]), vec![[5.0, 0.0], [10.0, 2.0]]);
    }

    #[test]
    fn radio_models_no_budget_can_use_are_refused_by_field() {
        let world = || crate::fixtures::walled(9.0);
        let radio = crate::fixtures::radio;
        assert!(world().with_radio(radio(5.0, vec![f64::INFINITY])).is_ok());
        let refused = |model: RadioLinks| match world().with_radio(model) {
            Err(WorldError::Radio { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(refused(radio(5.0, vec![-1.0])), "attenuation_db[0]");
        assert_eq!(refused(radio(5.0, vec![f64::NAN])), "attenuation_db[0]");
        let mut model = radio(5.0, vec![3.0]);
        model.budget.min_distance_m = 0.0;
        assert_eq!(refused(model), "budget.min_distance_m");
        let mut model = radio(5.0, vec![3.0]);
        model.fade_margin_db = f64::NAN;
        assert_eq!(refused(model), "fade_margin_db");
        assert_eq!(
            world().with_radio(radio(5.0, vec![])),
            Err(WorldError::Attenuations {
                got: 0,
                obstacles: 1
            })
        );
    }

    #[test]
    fn paths_through_obstacles_are_refused_by_robot_segment_and_obstacle() {
        let bent = Polyline::new(vec![[0.0, 3.0], [5.0, 3.0], [5.0, -3.0]]).unwrap();
        let err = World::new(vec![line(0.0, 2.0), bent], vec![block(4.0, 6.0, 0.5, 1.5)]);
        assert_eq!(
            err,
            Err(WorldError::PathEntersObstacle {
                robot: 1,
                segment: 1,
                obstacle: 0
            })
        );
        // Along an edge is refused too: the path must keep clear.
        let along = Polyline::new(vec![[0.0, 0.5], [10.0, 0.5]]).unwrap();
        assert!(matches!(
            World::new(vec![along], vec![block(4.0, 6.0, 0.5, 1.5)]),
            Err(WorldError::PathTouchesObstacle { clearance_m, .. }) if clearance_m == 0.0
        ));
        let near = Polyline::new(vec![[0.0, 0.5 - 1e-3], [10.0, 0.5 - 1e-3]]).unwrap();
        assert!(World::new(vec![near], vec![block(4.0, 6.0, 0.5, 1.5)]).is_ok());
        assert_eq!(World::new(vec![], vec![]), Err(WorldError::Robots(0)));
    }
}
