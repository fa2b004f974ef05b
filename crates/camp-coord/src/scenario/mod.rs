//! Scenario files: the robots' paths and the obstacles, in TOML or JSON of one shape (the
//! format is described in docs/formats.md), and two random generators: the corridors of the
//! experiment of Figs 6.8-6.11 ([`Corridors`]) and a field of obstacles crossed by
//! non-parallel paths ([`Field`]).

mod corridors;
mod field;

use serde::{Deserialize, Deserializer, Serialize};

use crate::connectivity::Connectivity;
use crate::geometry::{Point, Polygon, PolygonError, Polyline, PolylineError};
pub use crate::schema::Format;
use crate::schema::{self, MissingFields, Required};
use crate::world::{World, WorldError};
pub use corridors::{CorridorError, Corridors, MAX_DRAWS, MAX_TRIANGLES, MIN_SPACING};
pub use field::{
    Field, FieldError, MAX_DENSITY, MAX_OBSTACLE_DRAWS, MAX_OBSTACLES, MIN_LENGTH, MIN_SIZE,
};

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

/// A generator's parameter outside its range ([`Corridors`], [`Field`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} must be {expected}, got {value}")]
pub struct OutOfRange {
    /// The generator's field.
    pub field: &'static str,
    /// Its range, in words.
    pub expected: String,
    /// What it is.
    pub value: f64,
}

impl OutOfRange {
    /// `Ok` when `ok`, else `field`'s error.
    fn unless(
        ok: bool,
        field: &'static str,
        expected: String,
        value: f64,
    ) -> Result<(), OutOfRange> {
        if ok {
            Ok(())
        } else {
            Err(OutOfRange {
                field,
                expected,
                value,
            })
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
