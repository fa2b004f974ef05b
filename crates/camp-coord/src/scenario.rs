//! Scenario files: the robots' paths and the obstacles, in TOML or JSON of one shape (the
//! contract in DESIGN.md), and the random corridor scenarios of the experiment of Figs 6.8-6.11.

use std::f64::consts::TAU;

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use crate::connectivity::Connectivity;
use crate::geometry::{Point, Polygon, PolygonError, Polyline, PolylineError};
use crate::world::{World, WorldError};

/// A scenario as written in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// What it shows.
    #[serde(default)]
    pub name: String,
    /// One entry per robot.
    pub robots: Vec<Robot>,
    /// The obstacles; their interiors block sight.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
}

/// A robot: the path it follows from its first vertex to its last.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// Polyline vertices, m.
    pub path: Vec<Point>,
}

/// An obstacle: a simple polygon in either orientation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Its vertices, m; the last joins the first.
    pub polygon: Vec<Point>,
}

/// The two spellings of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// TOML, the usual one.
    Toml,
    /// JSON of the same shape.
    Json,
}

impl Format {
    /// The format a file name says: `.json` is JSON, anything else TOML.
    pub fn of(path: &std::path::Path) -> Format {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("json") => Format::Json,
            _ => Format::Toml,
        }
    }
}

/// What is wrong with a scenario: every message names the field or the robots concerned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// Not TOML or JSON of the right shape.
    #[error("{0}")]
    Syntax(String),
    /// A path is not a polyline.
    #[error("robots[{index}].path: {error}")]
    Path {
        /// The robot.
        index: usize,
        /// What is wrong.
        error: PolylineError,
    },
    /// An obstacle is not a simple polygon.
    #[error("obstacles[{index}].polygon: {error}")]
    Polygon {
        /// The obstacle.
        index: usize,
        /// What is wrong.
        error: PolygonError,
    },
    /// Paths and obstacles do not make a world.
    #[error("{0}")]
    World(#[from] WorldError),
    /// The start or goal configuration is in outage, so the problem has no solution.
    #[error(
        "the {which} configuration (every robot at the {end} of its path) is disconnected: \
         robots {cut_off:?} cannot see robot 0 or anyone who does"
    )]
    Disconnected {
        /// "start" or "goal".
        which: &'static str,
        /// "start" or "end".
        end: &'static str,
        /// The robots cut off from robot 0.
        cut_off: Vec<usize>,
    },
}

impl Scenario {
    /// Reads a scenario from text in `format`.
    pub fn parse(text: &str, format: Format) -> Result<Scenario, ScenarioError> {
        match format {
            Format::Toml => toml::from_str(text).map_err(|e| ScenarioError::Syntax(e.to_string())),
            Format::Json => {
                serde_json::from_str(text).map_err(|e| ScenarioError::Syntax(e.to_string()))
            }
        }
    }

    /// The scenario as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario of numbers and strings is valid TOML")
    }

    /// The world, checked: valid paths and polygons, paths clear of obstacles, and start and
    /// goal configurations connected (otherwise nothing can be planned, Section 6.1).
    pub fn world(&self) -> Result<World, ScenarioError> {
        let paths = self
            .robots
            .iter()
            .enumerate()
            .map(|(index, r)| {
                Polyline::new(r.path.clone()).map_err(|error| ScenarioError::Path { index, error })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let obstacles = self
            .obstacles
            .iter()
            .enumerate()
            .map(|(index, o)| {
                Polygon::new(o.polygon.clone())
                    .map_err(|error| ScenarioError::Polygon { index, error })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let world = World::new(paths, obstacles)?;
        for (which, end, x) in [
            ("start", "start", vec![0.0; world.paths().len()]),
            ("goal", "end", world.goal()),
        ] {
            let links = world.links(&x);
            if !Connectivity::General.holds(&links) {
                let reached = links.reached_from(0);
                return Err(ScenarioError::Disconnected {
                    which,
                    end,
                    cut_off: (0..links.robots())
                        .filter(|&r| reached >> r & 1 == 0)
                        .collect(),
                });
            }
        }
        Ok(world)
    }
}

/// The random scenarios of Figs 6.8-6.11: parallel straight paths, and in each corridor
/// between two neighbours a number of triangles, vertically centred, at random horizontal
/// positions and orientations. The thesis gives the number of paths (5), the triangles per
/// corridor (2) and their base as a fraction of the spacing (20 % or 50 %); it does not give
/// the shape, the spacing, the length or where along the paths the triangles may lie, which
/// are the defaults here: equilateral triangles, 1 m spacing, 10 m paths, and centres at
/// least one spacing from either end. Without that margin, a triangle at a path's start can
/// leave only a sliver of free configurations (a few millimetres wide) to leave by, which no
/// sampling planner finds; the thesis solved all its small-triangle instances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corridors {
    /// The number of paths.
    pub paths: usize,
    /// The distance between neighbouring paths, m.
    pub spacing_m: f64,
    /// The length of every path, m.
    pub length_m: f64,
    /// Triangles in all, spread over the corridors as evenly as possible (the lower corridors
    /// take any remainder), drawn corridor by corridor from below.
    pub triangles: usize,
    /// A triangle's side as a fraction of the spacing.
    pub base: f64,
    /// No triangle's centre is closer than this to either end of the paths, m.
    pub margin_m: f64,
}

impl Default for Corridors {
    fn default() -> Self {
        Corridors {
            paths: 5,
            spacing_m: 1.0,
            length_m: 10.0,
            triangles: 8,
            base: 0.2,
            margin_m: 1.0,
        }
    }
}

impl Corridors {
    /// A random scenario whose start and goal are connected (the draw is repeated until they
    /// are, as the thesis assumes of every instance).
    pub fn generate(&self, rng: &mut impl Rng) -> Scenario {
        loop {
            let scenario = self.draw(rng);
            if scenario.world().is_ok() {
                return scenario;
            }
        }
    }

    fn draw(&self, rng: &mut impl Rng) -> Scenario {
        let robots = (0..self.paths)
            .map(|k| {
                let y = k as f64 * self.spacing_m;
                Robot {
                    path: vec![[0.0, y], [self.length_m, y]],
                }
            })
            .collect();
        let side = self.base * self.spacing_m;
        // The circumradius: corners at side / sqrt(3) from the centre.
        let radius = side / 3f64.sqrt();
        let corridors = self.paths.saturating_sub(1).max(1);
        let obstacles = (0..corridors)
            .flat_map(|k| {
                let here = self.triangles / corridors + usize::from(k < self.triangles % corridors);
                (0..here).map(move |_| k)
            })
            .map(|k| {
                let centre = [
                    rng.random_range(self.margin_m..=self.length_m - self.margin_m),
                    (k as f64 + 0.5) * self.spacing_m,
                ];
                let turn = rng.random_range(0.0..TAU);
                let polygon = (0..3)
                    .map(|c| {
                        let a = turn + TAU * f64::from(c) / 3.0;
                        [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
                    })
                    .collect();
                Obstacle { polygon }
            })
            .collect();
        Scenario {
            name: format!(
                "{} parallel paths, {} triangles of side {:.0} % of the spacing",
                self.paths,
                self.triangles,
                100.0 * self.base
            ),
            robots,
            obstacles,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    const FIG_6_4: &str = r#"
name = "three robots, two obstacles"
[[robots]]
path = [[0.0, 0.0], [6.0, 0.0], [9.0, 1.0]]
[[robots]]
path = [[0.0, 2.0], [9.0, 2.0]]
[[obstacles]]
polygon = [[3.0, 0.8], [4.0, 0.8], [3.5, 1.5]]
"#;

    #[test]
    fn the_design_example_loads_in_both_spellings() {
        let toml = Scenario::parse(FIG_6_4, Format::Toml).unwrap();
        assert_eq!(toml.robots.len(), 2);
        let json = serde_json::to_string(&toml).unwrap();
        assert_eq!(Scenario::parse(&json, Format::Json).unwrap(), toml);
        assert_eq!(
            Scenario::parse(&toml.to_toml(), Format::Toml).unwrap(),
            toml
        );
        assert!(toml.world().is_ok());
        assert_eq!(Format::of("a/b.JSON".as_ref()), Format::Json);
    }

    #[test]
    fn errors_name_the_field() {
        let typo = FIG_6_4.replace("polygon =", "polygn =");
        let e = Scenario::parse(&typo, Format::Toml)
            .unwrap_err()
            .to_string();
        assert!(e.contains("polygn"), "{e}");
        let mut s = Scenario::parse(FIG_6_4, Format::Toml).unwrap();
        s.robots[1].path = vec![[0.0, 2.0], [0.0, 2.0]];
        assert!(
            s.world()
                .unwrap_err()
                .to_string()
                .starts_with("robots[1].path:")
        );
        let mut s = Scenario::parse(FIG_6_4, Format::Toml).unwrap();
        s.obstacles[0].polygon.truncate(2);
        assert!(
            s.world()
                .unwrap_err()
                .to_string()
                .starts_with("obstacles[0].polygon:")
        );
        // A wall between the two starts.
        let mut s = Scenario::parse(FIG_6_4, Format::Toml).unwrap();
        s.obstacles.push(Obstacle {
            polygon: vec![[-1.0, 0.5], [1.0, 0.5], [1.0, 1.5], [-1.0, 1.5]],
        });
        assert_eq!(
            s.world().unwrap_err(),
            ScenarioError::Disconnected {
                which: "start",
                end: "start",
                cut_off: vec![1]
            }
        );
    }

    #[test]
    fn corridor_scenarios_keep_their_triangles_between_the_paths() {
        let spec = Corridors {
            base: 0.5,
            ..Corridors::default()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..20 {
            let s = spec.generate(&mut rng);
            assert_eq!((s.robots.len(), s.obstacles.len()), (5, 8));
            assert!(s.world().is_ok());
            for (i, o) in s.obstacles.iter().enumerate() {
                let corridor = (i / 2) as f64;
                let side = |a: Point, b: Point| (a[0] - b[0]).hypot(a[1] - b[1]);
                let p = &o.polygon;
                assert!((side(p[0], p[1]) - 0.5).abs() < 1e-12);
                assert!(p.iter().all(|v| v[1] > corridor && v[1] < corridor + 1.0));
                let centre = (p[0][0] + p[1][0] + p[2][0]) / 3.0;
                assert!((1.0..=9.0).contains(&centre), "{centre}: within the margin");
            }
        }
    }
}
