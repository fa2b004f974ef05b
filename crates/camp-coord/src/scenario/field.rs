//! A field of random obstacles crossed by non-parallel paths: instances for teams of 5 to 50
//! robots whose obstacle count grows with the area, beside the thesis' corridors.

use std::f64::consts::TAU;

use rand::{Rng, RngExt};

use super::{MAX_TRIANGLES, MIN_SPACING, Obstacle, OutOfRange, Robot, Scenario};
use crate::connectivity::MAX_ROBOTS;
use crate::geometry::{MAX_COORDINATE, Point, Polygon, Polyline};
use crate::world::{MIN_CLEARANCE, clear_of};

/// A rectangle `length_m` wide and `paths * spacing_m` high. Each robot drives a straight path
/// from a random height on the left edge to a random height on the right edge, so that about
/// half the pairs cross; a path parallel to an earlier one is redrawn. `round(density_per_m2 *
/// area)` obstacles lie inside the field, at least `margin_m` from the left and right edges:
/// triangles or quadrilaterals (one or the other at random), convex, with their corners on a
/// circle of diameter `size_m`. All robots start on one vertical edge and end on the other,
/// which no obstacle reaches, so the start and goal configurations are connected. An obstacle
/// that comes within [`MIN_CLEARANCE`] of a path is redrawn, at most [`MAX_OBSTACLE_DRAWS`]
/// times.
///
/// The defaults (10 paths, 1 m per path, 10 m long, 0.1 obstacles per m^2 of size 1 m, a 1 m
/// margin) put one obstacle per robot on the field: sparse enough that the bidirectional RRT
/// solves almost every instance from 10 to 50 robots, dense enough that most need a search
/// (docs/coord.md has the measurements).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// The number of paths.
    pub paths: usize,
    /// The field's height per path, m.
    pub spacing_m: f64,
    /// The field's width, from the starts to the goals, m.
    pub length_m: f64,
    /// Obstacles per square metre of the field.
    pub density_per_m2: f64,
    /// The diameter of the circle an obstacle's corners lie on, m.
    pub size_m: f64,
    /// No obstacle is closer than this to the left or right edge, m.
    pub margin_m: f64,
}

impl Default for Field {
    fn default() -> Self {
        Field {
            paths: 10,
            spacing_m: 1.0,
            length_m: 10.0,
            density_per_m2: 0.1,
            size_m: 1.0,
            margin_m: 1.0,
        }
    }
}

/// The most obstacles a field holds: as many as a corridor scenario.
pub const MAX_OBSTACLES: usize = MAX_TRIANGLES;

/// The smallest obstacle, m: like the narrowest corridor, a thousand times the clearance a
/// path keeps from it.
pub const MIN_SIZE: f64 = MIN_SPACING;

/// The shortest field, m: room for the smallest obstacle between two margins.
pub const MIN_LENGTH: f64 = 2.0 * MIN_SIZE;

/// The densest field, obstacles per square metre: one per square of the smallest size.
pub const MAX_DENSITY: f64 = 1.0 / (MIN_SIZE * MIN_SIZE);

/// The most times one obstacle is drawn before [`Field::generate`] gives up.
pub const MAX_OBSTACLE_DRAWS: usize = 1000;

/// Why field parameters cannot give a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldError {
    /// A parameter of [`Field`] is outside its range.
    #[error(transparent)]
    Value(#[from] OutOfRange),
    /// One obstacle was refused every time.
    #[error(
        "obstacle {obstacle} of {obstacles} came within {MIN_CLEARANCE:e} m of a path in each of \
         {MAX_OBSTACLE_DRAWS} draws: obstacles of size_m {size_m} m do not fit between the paths \
         (a smaller size_m or density_per_m2, or a larger spacing_m, leaves them room)"
    )]
    NoDraw {
        /// The obstacle, from 0.
        obstacle: usize,
        /// Obstacles asked for.
        obstacles: usize,
        /// Their size, m.
        size_m: f64,
    },
}

impl Field {
    /// The field's height, m.
    pub fn height_m(&self) -> f64 {
        self.paths as f64 * self.spacing_m
    }

    /// The number of obstacles: the density times the field's area, rounded.
    pub fn obstacles(&self) -> usize {
        (self.density_per_m2 * self.length_m * self.height_m()).round() as usize
    }

    /// Checks every parameter's range, and that the field lies within [`MAX_COORDINATE`].
    pub fn check(&self) -> Result<(), FieldError> {
        let n = self.paths;
        OutOfRange::unless(
            (2..=MAX_ROBOTS).contains(&n),
            "paths",
            format!("2 to {MAX_ROBOTS}"),
            n as f64,
        )?;
        let widest = MAX_COORDINATE / n as f64;
        OutOfRange::unless(
            (MIN_SPACING..=widest).contains(&self.spacing_m),
            "spacing_m",
            format!(
                "within [{MIN_SPACING}, {widest}] m for {n} paths (a field within \
                 {MAX_COORDINATE:e} m)"
            ),
            self.spacing_m,
        )?;
        OutOfRange::unless(
            (MIN_LENGTH..=MAX_COORDINATE).contains(&self.length_m),
            "length_m",
            format!("within [{MIN_LENGTH}, {MAX_COORDINATE:e}] m"),
            self.length_m,
        )?;
        let widest_margin = 0.5 * (self.length_m - MIN_SIZE);
        OutOfRange::unless(
            (MIN_CLEARANCE..=widest_margin).contains(&self.margin_m),
            "margin_m",
            format!(
                "within [{MIN_CLEARANCE:e}, {widest_margin}] m (room for an obstacle of \
                 {MIN_SIZE} m on a field of length_m {})",
                self.length_m
            ),
            self.margin_m,
        )?;
        let largest = self.height_m().min(self.length_m - 2.0 * self.margin_m);
        OutOfRange::unless(
            (MIN_SIZE..=largest).contains(&self.size_m),
            "size_m",
            format!(
                "within [{MIN_SIZE}, {largest}] m (the field's height, and its length less both \
                 margins)"
            ),
            self.size_m,
        )?;
        let area = self.length_m * self.height_m();
        let densest = MAX_DENSITY.min(MAX_OBSTACLES as f64 / area);
        OutOfRange::unless(
            (0.0..=densest).contains(&self.density_per_m2),
            "density_per_m2",
            format!(
                "within [0, {densest}] per m^2 (at most {MAX_OBSTACLES} obstacles on this \
                 {area} m^2 field, and one per {MIN_SIZE} m square)"
            ),
            self.density_per_m2,
        )?;
        Ok(())
    }

    /// A random field, the same for the same state of `rng`.
    pub fn generate(&self, rng: &mut impl Rng) -> Result<Scenario, FieldError> {
        self.check()?;
        let paths = self.draw_paths(rng);
        let count = self.obstacles();
        let obstacles = (0..count)
            .map(|obstacle| {
                self.draw_obstacle(rng, &paths).ok_or(FieldError::NoDraw {
                    obstacle,
                    obstacles: count,
                    size_m: self.size_m,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(Scenario {
            name: format!(
                "{} crossing paths on a {} m x {} m field, {count} obstacles of size {} m",
                self.paths,
                self.length_m,
                self.height_m(),
                self.size_m
            ),
            robots: paths
                .into_iter()
                .map(|p| Robot {
                    path: p.vertices().to_vec(),
                })
                .collect(),
            obstacles,
            radio: None,
        })
    }

    /// Straight paths from the left edge to the right, each redrawn while it is parallel to an
    /// earlier one (the same rise, which two uniform draws share with probability 1e-16).
    fn draw_paths(&self, rng: &mut impl Rng) -> Vec<Polyline> {
        let height = self.height_m();
        let mut ends: Vec<[f64; 2]> = Vec::with_capacity(self.paths);
        while ends.len() < self.paths {
            let end = [
                rng.random_range(0.0..=height),
                rng.random_range(0.0..=height),
            ];
            if ends.iter().all(|e| e[1] - e[0] != end[1] - end[0]) {
                ends.push(end);
            }
        }
        ends.iter()
            .map(|&[from, to]| {
                Polyline::new(vec![[0.0, from], [self.length_m, to]])
                    .expect("two distinct finite points within MAX_COORDINATE")
            })
            .collect()
    }

    /// An obstacle clear of every path, or `None` after [`MAX_OBSTACLE_DRAWS`] refusals.
    fn draw_obstacle(&self, rng: &mut impl Rng, paths: &[Polyline]) -> Option<Obstacle> {
        (0..MAX_OBSTACLE_DRAWS).find_map(|_| {
            let polygon = self.draw_polygon(rng);
            Polygon::new(polygon.clone())
                .ok()
                .filter(|o| paths.iter().all(|p| clear_of(p, o)))
                .map(|_| Obstacle::opaque(polygon))
        })
    }

    /// A triangle or quadrilateral with its corners on a circle of diameter `size_m`: corner `c`
    /// of `k` at `(c + u) / k` of a turn from a random start, `u` uniform in [0, 1/2), so that
    /// neighbours are less than half a turn apart (the centre is inside) and none is a sliver.
    fn draw_polygon(&self, rng: &mut impl Rng) -> Vec<Point> {
        let radius = 0.5 * self.size_m;
        // The spans a centre may take, never negative: at the largest size `margin + radius`
        // can round past `length - margin - radius`.
        let free = |room: f64| (room - self.size_m).max(0.0);
        let centre = [
            self.margin_m
                + radius
                + rng.random_range(0.0..=free(self.length_m - 2.0 * self.margin_m)),
            radius + rng.random_range(0.0..=free(self.height_m())),
        ];
        let corners: u32 = rng.random_range(3..=4);
        let turn = rng.random_range(0.0..TAU);
        (0..corners)
            .map(|c| {
                let a =
                    turn + TAU * (f64::from(c) + rng.random_range(0.0..0.5)) / f64::from(corners);
                [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::connectivity::Connectivity;
    use crate::geometry::orient;
    use crate::outage::ExactDetector;
    use crate::rrt::{self, Settings, Status, Variant};
    use crate::verify::verify;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn rng(seed: u64) -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(seed)
    }

    /// Each path's rise from its start to its end, m.
    fn rises(s: &Scenario) -> Vec<f64> {
        s.robots
            .iter()
            .map(|r| r.path[1][1] - r.path[0][1])
            .collect()
    }

    #[test]
    fn the_obstacle_count_is_the_density_times_the_area() {
        for (paths, spacing_m, length_m, density_per_m2) in [
            (10, 1.0, 10.0, 0.1),
            (5, 2.0, 7.5, 0.33),
            (20, 0.5, 30.0, 0.05),
            (3, 1.0, 10.0, 0.0),
        ] {
            let spec = Field {
                paths,
                spacing_m,
                length_m,
                density_per_m2,
                ..Field::default()
            };
            let s = spec.generate(&mut rng(1)).expect("a valid spec");
            let area = length_m * paths as f64 * spacing_m;
            assert_eq!(s.robots.len(), paths);
            assert_eq!(
                s.obstacles.len(),
                (density_per_m2 * area).round() as usize,
                "{spec:?}"
            );
        }
    }

    #[test]
    fn paths_cross_from_edge_to_edge_and_no_two_are_parallel() {
        let spec = Field::default();
        let (mut pairs, mut crossing) = (0, 0);
        for seed in 0..20 {
            let s = spec.generate(&mut rng(seed)).expect("a valid spec");
            for r in &s.robots {
                assert_eq!((r.path.len(), r.path[0][0], r.path[1][0]), (2, 0.0, 10.0));
                assert!(r.path.iter().all(|p| (0.0..=10.0).contains(&p[1])));
            }
            let rise = rises(&s);
            for i in 0..rise.len() {
                for j in i + 1..rise.len() {
                    assert_ne!(rise[i], rise[j], "paths {i} and {j} are parallel");
                    let (a, b) = (&s.robots[i].path, &s.robots[j].path);
                    pairs += 1;
                    crossing += usize::from((a[0][1] < b[0][1]) != (a[1][1] < b[1][1]));
                }
            }
        }
        let share = crossing as f64 / pairs as f64;
        assert!(
            (0.4..0.6).contains(&share),
            "{crossing} of {pairs} pairs cross"
        );
    }

    #[test]
    fn obstacles_keep_clear_of_paths_and_edges_and_the_ends_are_connected() {
        // Obstacles nearly as large as the spacing: most draws touch a path and are redrawn.
        let spec = Field {
            paths: 20,
            size_m: 0.8,
            density_per_m2: 0.3,
            ..Field::default()
        };
        for seed in 0..5 {
            let s = spec.generate(&mut rng(seed)).expect("a valid spec");
            assert_eq!(s.obstacles.len(), 60);
            let world = s.world().expect("paths clear, start and goal connected");
            let ends = [vec![0.0; spec.paths], world.goal()];
            assert!(ends.iter().all(|x| world.free(x, Connectivity::General)));
            for o in &s.obstacles {
                let p = &o.polygon;
                assert!((3..=4).contains(&p.len()));
                let n = p.len();
                assert!(
                    (0..n).all(|i| orient(p[i], p[(i + 1) % n], p[(i + 2) % n]) > 0.0),
                    "convex: {p:?}"
                );
                assert!(p.iter().all(|v| (1.0..=9.0).contains(&v[0])), "{p:?}");
                assert!(p.iter().all(|v| (0.0..=20.0).contains(&v[1])), "{p:?}");
            }
        }
    }

    #[test]
    fn the_largest_obstacles_are_drawn_even_where_their_room_rounds_below_zero() {
        // 1.3 + 3.7 rounds above 10 - 1.3 - 3.7: an empty range for the centre, once a panic.
        let tight = Field {
            paths: 2,
            spacing_m: 50.0,
            margin_m: 1.3,
            size_m: 7.4,
            density_per_m2: 0.01,
            ..Field::default()
        };
        assert!(tight.check().is_ok());
        let s = tight
            .generate(&mut rng(0))
            .expect("room above and below the paths");
        assert!(s.world().is_ok());
    }

    #[test]
    fn one_seed_gives_one_scenario() {
        let spec = Field::default();
        let first = spec.generate(&mut rng(7)).expect("a valid spec");
        assert_eq!(spec.generate(&mut rng(7)), Ok(first.clone()));
        assert_ne!(spec.generate(&mut rng(8)), Ok(first));
    }

    #[test]
    fn each_bad_parameter_is_named_and_impossible_sizes_give_up() {
        let field_of = |f: Field| match f.generate(&mut rng(0)) {
            Err(FieldError::Value(e)) => e.field,
            other => panic!("{f:?} gave {other:?}"),
        };
        let d = Field::default();
        for (spec, field) in [
            (Field { paths: 1, ..d }, "paths"),
            (Field { paths: 65, ..d }, "paths"),
            (
                Field {
                    spacing_m: 1e-4,
                    ..d
                },
                "spacing_m",
            ),
            (
                Field {
                    spacing_m: 2e5,
                    ..d
                },
                "spacing_m",
            ),
            (
                Field {
                    length_m: 1e-3,
                    ..d
                },
                "length_m",
            ),
            (
                Field {
                    length_m: f64::NAN,
                    ..d
                },
                "length_m",
            ),
            (Field { margin_m: 0.0, ..d }, "margin_m"),
            (Field { margin_m: 5.0, ..d }, "margin_m"),
            (Field { size_m: 8.5, ..d }, "size_m"),
            (Field { size_m: 1e-4, ..d }, "size_m"),
            (
                Field {
                    density_per_m2: -0.1,
                    ..d
                },
                "density_per_m2",
            ),
            (
                Field {
                    density_per_m2: 101.0,
                    ..d
                },
                "density_per_m2",
            ),
            (
                Field {
                    density_per_m2: f64::INFINITY,
                    ..d
                },
                "density_per_m2",
            ),
        ] {
            assert_eq!(field_of(spec), field, "{spec:?}");
        }
        // As tall as the field, an obstacle on 64 paths always meets one.
        let tall = Field {
            paths: 64,
            spacing_m: 0.1,
            size_m: 6.4,
            margin_m: 1.0,
            ..d
        };
        assert_eq!(
            tall.generate(&mut rng(0)),
            Err(FieldError::NoDraw {
                obstacle: 0,
                obstacles: tall.obstacles(),
                size_m: 6.4
            })
        );
    }

    #[test]
    fn the_bidirectional_rrt_solves_ten_robot_fields() {
        let mut detours = 0;
        for seed in 0..4 {
            let world = Field::default()
                .generate(&mut rng(seed))
                .expect("a valid spec")
                .world()
                .expect("a valid world");
            let settings = Settings {
                variant: Variant::Bidirectional,
                max_nodes: 5000,
                seed,
                ..Settings::default()
            };
            let mut detector = ExactDetector::new(&world, Connectivity::General);
            let outcome = rrt::plan(&mut detector, &world.goal(), &settings, |_| {});
            assert_eq!(outcome.status, Status::Solved, "seed {seed}");
            assert!(verify(&world, &outcome.waypoints, Connectivity::General).is_ok());
            let abreast = [vec![0.0; world.paths().len()], world.goal()];
            detours += usize::from(verify(&world, &abreast, Connectivity::General).is_err());
        }
        assert!(detours > 0, "every field was crossed in one straight move");
    }
}
