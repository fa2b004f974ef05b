//! Scenario files: the robots' paths and the obstacles, in TOML or JSON of one shape (the
//! format is described in docs/formats.md), and the random corridor scenarios of the
//! experiment of Figs 6.8-6.11.

use std::f64::consts::TAU;

use rand::{Rng, RngExt};
use serde::{Deserialize, Deserializer, Serialize};

use crate::connectivity::{Connectivity, MAX_ROBOTS};
use crate::geometry::{MAX_COORDINATE, Point, Polygon, PolygonError, Polyline, PolylineError};
pub use crate::schema::Format;
use crate::schema::{self, MissingFields, Required};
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
    #[serde(deserialize_with = "path")]
    pub path: Vec<Point>,
}

/// An obstacle: a simple polygon in either orientation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Its vertices, m; the last joins the first.
    #[serde(deserialize_with = "polygon")]
    pub polygon: Vec<Point>,
}

/// The fields a scenario file must have (the others have defaults).
pub const REQUIRED: &Required = &[
    ("", &["robots"]),
    ("robots", &["path"]),
    ("obstacles", &["polygon"]),
];

fn path<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Point>, D::Error> {
    points(d, "path")
}

fn polygon<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Point>, D::Error> {
    points(d, "polygon")
}

/// Reads the list of points `field` (for `deserialize_with`): each exactly `[x, y]`, so that
/// a third coordinate is refused rather than dropped.
pub fn points<'de, D: Deserializer<'de>>(d: D, field: &str) -> Result<Vec<Point>, D::Error> {
    Vec::<Vec<f64>>::deserialize(d)?
        .iter()
        .enumerate()
        .map(|(i, p)| planar(p, &format!("{field}[{i}]")))
        .collect()
}

/// Reads the point `field` (for `deserialize_with`): exactly `[x, y]`.
pub fn point<'de, D: Deserializer<'de>>(d: D, field: &str) -> Result<Point, D::Error> {
    planar(&Vec::<f64>::deserialize(d)?, field)
}

fn planar<E: serde::de::Error>(p: &[f64], field: &str) -> Result<Point, E> {
    match *p {
        [x, y] => Ok([x, y]),
        _ => Err(E::custom(format!(
            "{field}: a point is [x, y] in metres, got {} numbers {p:?}",
            p.len()
        ))),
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
    /// Required fields are missing.
    #[error(transparent)]
    Missing(#[from] MissingFields),
    /// Paths and obstacles do not make a world.
    #[error(transparent)]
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
        let parsed = match format {
            Format::Toml => toml::from_str(text).map_err(|e| e.to_string()),
            Format::Json => serde_json::from_str(text).map_err(|e| e.to_string()),
        };
        parsed.map_err(|e| {
            schema::all_missing(&e, text, format, REQUIRED)
                .map_or(ScenarioError::Syntax(e), ScenarioError::Missing)
        })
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

/// The most triangles a corridor scenario holds.
pub const MAX_TRIANGLES: usize = 10_000;

/// The narrowest spacing of corridor paths, m: a thousand times the clearance a path keeps
/// from a triangle ([`crate::world::MIN_CLEARANCE`]).
pub const MIN_SPACING: f64 = 1e-3;

/// The most scenarios [`Corridors::generate`] draws before it gives up. Unlucky parameters
/// need many (triangles of 90 % of the spacing clear both paths in about half their
/// orientations, so ten of them in one draw of two thousand); impossible ones need a bound.
pub const MAX_DRAWS: usize = 100_000;

/// Why corridor parameters cannot give a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CorridorError {
    /// A parameter is outside its range.
    #[error("{field} must be {expected}, got {value}")]
    Value {
        /// The field of [`Corridors`].
        field: &'static str,
        /// Its range, in words.
        expected: String,
        /// What it is.
        value: f64,
    },
    /// Every draw was refused.
    #[error(
        "none of {draws} random scenarios could be used: {disconnected} had the start or goal \
         configuration disconnected by a triangle, {blocked} had a triangle on or within \
         1e-6 m of a path (triangles of side base * spacing_m with centres from margin_m to \
         length_m - margin_m must fit between the paths and leave the ends in sight)"
    )]
    NoDraw {
        /// Draws made.
        draws: usize,
        /// Refused for a disconnected start or goal.
        disconnected: usize,
        /// Refused for a triangle touching or crossing a path.
        blocked: usize,
    },
}

impl Corridors {
    /// Checks every parameter's range, and that the scenario fits within
    /// [`MAX_COORDINATE`].
    pub fn check(&self) -> Result<(), CorridorError> {
        let value = |field, ok: bool, expected: String, value: f64| {
            if ok {
                Ok(())
            } else {
                Err(CorridorError::Value {
                    field,
                    expected,
                    value,
                })
            }
        };
        let n = self.paths;
        value(
            "paths",
            (2..=MAX_ROBOTS).contains(&n),
            format!("2 to {MAX_ROBOTS}"),
            n as f64,
        )?;
        let widest = MAX_COORDINATE / (n - 1) as f64;
        value(
            "spacing_m",
            (MIN_SPACING..=widest).contains(&self.spacing_m),
            format!(
                "within [{MIN_SPACING}, {widest}] m for {n} paths (all within {MAX_COORDINATE:e} m)"
            ),
            self.spacing_m,
        )?;
        value(
            "length_m",
            self.length_m > 0.0 && self.length_m <= MAX_COORDINATE,
            format!("within (0, {MAX_COORDINATE:e}] m"),
            self.length_m,
        )?;
        value(
            "triangles",
            self.triangles <= MAX_TRIANGLES,
            format!("at most {MAX_TRIANGLES}"),
            self.triangles as f64,
        )?;
        value(
            "base",
            self.base > 0.0 && self.base < 1.0,
            "a fraction of the spacing in (0, 1)".into(),
            self.base,
        )?;
        value(
            "margin_m",
            self.margin_m >= 0.0 && 2.0 * self.margin_m <= self.length_m,
            format!("within [0, {}] m (half of length_m)", 0.5 * self.length_m),
            self.margin_m,
        )
    }

    /// A random scenario whose start and goal are connected: the draw is repeated until they
    /// are, as the thesis assumes of every instance, at most [`MAX_DRAWS`] times.
    pub fn generate(&self, rng: &mut impl Rng) -> Result<Scenario, CorridorError> {
        self.check()?;
        let (mut disconnected, mut blocked) = (0, 0);
        for _ in 0..MAX_DRAWS {
            let scenario = self.draw(rng);
            match scenario.world() {
                Ok(_) => return Ok(scenario),
                Err(ScenarioError::Disconnected { .. }) => disconnected += 1,
                Err(_) => blocked += 1,
            }
        }
        Err(CorridorError::NoDraw {
            draws: MAX_DRAWS,
            disconnected,
            blocked,
        })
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
        let corridors = self.paths - 1;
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
    fn a_third_coordinate_is_refused_naming_the_field_not_dropped() {
        let toml = FIG_6_4.replacen("[6.0, 0.0]", "[6.0, 0.0, 5.0]", 1);
        let e = Scenario::parse(&toml, Format::Toml)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("path[1]: a point is [x, y] in metres, got 3 numbers [6.0, 0.0, 5.0]")
                && e.contains("line 4"),
            "{e}"
        );
        let json = r#"{"robots": [{"path": [[0, 0], [1, 0]]}], "obstacles": [{"polygon": [[0, 1], [1], [1, 2]]}]}"#;
        let e = Scenario::parse(json, Format::Json).unwrap_err().to_string();
        assert!(
            e.contains("polygon[1]: a point is [x, y] in metres, got 1 numbers [1.0]"),
            "{e}"
        );
    }

    #[test]
    fn every_missing_field_is_reported_at_once() {
        let text = "[[robots]]\n[[robots]]\npath = [[0.0, 0.0], [1.0, 0.0]]\n[[obstacles]]\n";
        let e = Scenario::parse(text, Format::Toml).unwrap_err().to_string();
        assert_eq!(
            e,
            "robots[0] (line 1): missing path; obstacles[0] (line 4): missing polygon"
        );
        let e = Scenario::parse("name = \"x\"\n", Format::Toml)
            .unwrap_err()
            .to_string();
        assert_eq!(e, "top level: missing robots");
    }

    #[test]
    fn the_required_fields_are_exactly_those_serde_requires() {
        // Each field's text in a file that has the required fields and no others.
        let text_of = |field: &str| match field {
            "robots" => "robots = [{path = [[0.0, 0.0], [1.0, 0.0]]}]\n",
            "path" => "path = [[0.0, 0.0], [1.0, 0.0]]",
            "polygon" => "polygon = []",
            other => panic!("no text for {other}"),
        };
        let full = format!(
            "{}obstacles = [{{{}}}]\n",
            text_of("robots"),
            text_of("polygon")
        );
        assert_eq!(
            schema::matches_serde::<Scenario>(REQUIRED, &full, text_of),
            Ok(())
        );
    }

    #[test]
    fn corridor_parameters_are_checked_and_impossible_ones_give_up() {
        let bad = [
            Corridors {
                triangles: usize::MAX,
                ..Corridors::default()
            },
            Corridors {
                spacing_m: 1e-6,
                ..Corridors::default()
            },
            Corridors {
                spacing_m: 1e6,
                ..Corridors::default()
            },
            Corridors {
                paths: 1,
                ..Corridors::default()
            },
            Corridors {
                margin_m: 6.0,
                ..Corridors::default()
            },
        ];
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        for spec in bad {
            assert!(
                matches!(spec.generate(&mut rng), Err(CorridorError::Value { .. })),
                "{spec:?}"
            );
        }
        // Triangles 23 m wide on 10 m paths always hide the start or the goal.
        let wide = Corridors {
            spacing_m: 100.0,
            ..Corridors::default()
        };
        assert_eq!(
            wide.generate(&mut rng),
            Err(CorridorError::NoDraw {
                draws: MAX_DRAWS,
                disconnected: MAX_DRAWS,
                blocked: 0
            })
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
            let s = spec.generate(&mut rng).expect("a valid spec");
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
