//! Scenario files: the robots' paths and the obstacles, in TOML or JSON of one shape (the
//! format is described in docs/formats.md), and two random generators: the corridors of the
//! experiment of Figs 6.8-6.11 ([`Corridors`]) and a field of obstacles crossed by
//! non-parallel paths ([`Field`]).

mod corridors;
mod field;

use serde::{Deserialize, Deserializer, Serialize};

use crate::connectivity::Connectivity;
use camp_radio::link::{LinkBudget, Transceiver};

use crate::geometry::{Point, Polygon, PolygonError, Polyline, PolylineError};
use crate::radio::RadioLinks;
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
    /// Links by radio as well as by sight: the link budget (see [`Radio`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radio: Option<Radio>,
}

/// The `[radio]` section: a link is open while its mean SNR, less what its walls absorb and a
/// fade margin, is at least `threshold_db` ([`crate::radio::RadioLinks`]). The radio defaults
/// are the thesis' Tmote Sky (CC2420): 0 dBm at 2.4 GHz over a -96 dBm noise floor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Radio {
    /// Transmit power, dBm.
    #[serde(default)]
    pub tx_power_dbm: f64,
    /// The carrier, Hz: the path loss at 1 m is free space's there.
    #[serde(default = "default_frequency")]
    pub frequency_hz: f64,
    /// Transmit and receive antenna gains together, dB: they lower the loss at 1 m.
    #[serde(default)]
    pub antenna_gains_db: f64,
    /// The path-loss exponent `n`: the loss grows by `10 n` dB per decade of distance.
    pub path_loss_exponent: f64,
    /// The receiver's noise floor, dBm.
    #[serde(default = "default_noise_floor")]
    pub noise_floor_dbm: f64,
    /// The least SNR a link needs, dB.
    pub threshold_db: f64,
    /// The margin kept for shadowing and multipath, dB; or give `outage_probability`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fade_margin_db: Option<f64>,
    /// The fade margin as the chance that a link budgeted open is faded out, with
    /// `shadowing_db` (lognormal, default 0) and `nakagami_m` (multipath, default 1: Rayleigh).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outage_probability: Option<f64>,
    /// The shadowing's standard deviation, dB (with `outage_probability`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shadowing_db: Option<f64>,
    /// The Nakagami parameter of the multipath fading (with `outage_probability`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nakagami_m: Option<f64>,
}

fn default_frequency() -> f64 {
    camp_radio::units::DEFAULT_FREQUENCY_HZ
}

fn default_noise_floor() -> f64 {
    Transceiver::TMOTE_SKY.noise_floor_dbm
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
    /// What a radio link loses passing through it, dB (`[radio]` only); opaque when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attenuation_db: Option<f64>,
}

impl Obstacle {
    /// An obstacle no radio link passes (the default).
    pub fn opaque(polygon: Vec<Point>) -> Self {
        Obstacle {
            polygon,
            attenuation_db: None,
        }
    }
}

/// The fields a scenario file must have (the others have defaults).
pub const REQUIRED: &Required = &[
    ("", &["robots"]),
    ("robots", &["path"]),
    ("obstacles", &["polygon"]),
    ("radio", &["path_loss_exponent", "threshold_db"]),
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
    /// A radio field out of its range, or given where nothing uses it.
    #[error("{field} = {value}: {expected}")]
    Radio {
        /// The field, as the file spells it (`radio.threshold_db`, `obstacles[2].attenuation_db`).
        field: String,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: String,
    },
    /// Link budgets asked of a scenario without a `[radio]` section.
    #[error("there is no [radio] section: its links are by line of sight")]
    NoRadio,
    /// The start or goal configuration is in outage, so the problem has no solution.
    #[error(
        "the {which} configuration (every robot at the {end} of its path) is disconnected: \
         robots {cut_off:?} cannot {link} robot 0 or anyone who does"
    )]
    Disconnected {
        /// "start" or "goal".
        which: &'static str,
        /// "start" or "end".
        end: &'static str,
        /// How robots link: "see", or "reach by radio".
        link: &'static str,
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

    /// The world of a scenario with a `[radio]` section, its links by radio: valid paths and
    /// polygons, paths clear of obstacles, and the section's values in range. The ends need
    /// not be connected: this is for looking at link budgets.
    pub fn radio_world(&self) -> Result<World, ScenarioError> {
        let world = self.layout()?;
        world.radio().ok_or(ScenarioError::NoRadio)?;
        Ok(world)
    }

    /// The paths, the obstacles and the links' model, checked, whether the ends are connected
    /// or not.
    fn layout(&self) -> Result<World, ScenarioError> {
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
        Ok(match self.radio_links()? {
            None => world,
            Some(radio) => world
                .with_radio(radio)
                .expect("the section has one attenuation per obstacle"),
        })
    }

    /// The radio link model of the `[radio]` section and the obstacles' attenuations, checked:
    /// `None` without a section (links are by sight).
    fn radio_links(&self) -> Result<Option<RadioLinks>, ScenarioError> {
        let bad = |field: String, value: f64, expected: &str| {
            Err(ScenarioError::Radio {
                field,
                value,
                expected: expected.into(),
            })
        };
        let Some(radio) = &self.radio else {
            return match self
                .obstacles
                .iter()
                .position(|o| o.attenuation_db.is_some())
            {
                Some(i) => bad(
                    format!("obstacles[{i}].attenuation_db"),
                    self.obstacles[i].attenuation_db.unwrap_or_default(),
                    "only links by radio use it: add a [radio] section",
                ),
                None => Ok(None),
            };
        };
        let ranges = [
            ("tx_power_dbm", radio.tx_power_dbm, -100.0, 100.0),
            ("frequency_hz", radio.frequency_hz, 1e6, 1e12),
            ("antenna_gains_db", radio.antenna_gains_db, -50.0, 50.0),
            ("path_loss_exponent", radio.path_loss_exponent, 0.0, 10.0),
            ("noise_floor_dbm", radio.noise_floor_dbm, -200.0, 0.0),
            ("threshold_db", radio.threshold_db, -50.0, 100.0),
            (
                "fade_margin_db",
                radio.fade_margin_db.unwrap_or_default(),
                0.0,
                100.0,
            ),
        ];
        for (field, value, lo, hi) in ranges {
            if !(lo..=hi).contains(&value) {
                return bad(
                    format!("radio.{field}"),
                    value,
                    &format!("must be within [{lo:e}, {hi:e}]"),
                );
            }
        }
        let fade_margin_db = match (radio.fade_margin_db, radio.outage_probability) {
            (Some(margin), None) => margin,
            (Some(margin), Some(_)) => {
                return bad(
                    "radio.fade_margin_db".into(),
                    margin,
                    "give it or outage_probability, not both",
                );
            }
            (None, Some(p)) => camp_radio::link::fade_margin_db(
                radio.nakagami_m.unwrap_or(1.0),
                radio.shadowing_db.unwrap_or(0.0),
                p,
            )
            .map_err(|e| match e {
                camp_radio::RadioError::InvalidParameter {
                    name,
                    value,
                    expected,
                } => ScenarioError::Radio {
                    field: format!("radio.{name}"),
                    value,
                    expected: format!("must be {expected}"),
                },
                other => ScenarioError::Syntax(other.to_string()),
            })?,
            (None, None) => {
                let unused = [
                    ("shadowing_db", radio.shadowing_db),
                    ("nakagami_m", radio.nakagami_m),
                ];
                if let Some((field, Some(value))) = unused.into_iter().find(|(_, v)| v.is_some()) {
                    return bad(
                        format!("radio.{field}"),
                        value,
                        "sets the fade margin for outage_probability, which is missing",
                    );
                }
                0.0
            }
        };
        let mut attenuation_db = Vec::with_capacity(self.obstacles.len());
        for (i, o) in self.obstacles.iter().enumerate() {
            let a = o.attenuation_db.unwrap_or(f64::INFINITY);
            if a.is_nan() || a < 0.0 {
                return bad(
                    format!("obstacles[{i}].attenuation_db"),
                    a,
                    "must be at least 0 dB (inf: opaque, the default)",
                );
            }
            attenuation_db.push(a);
        }
        let transceiver = Transceiver {
            frequency_hz: radio.frequency_hz,
            tx_power_dbm: radio.tx_power_dbm,
            noise_floor_dbm: radio.noise_floor_dbm,
            ..Transceiver::TMOTE_SKY
        };
        let mut budget = LinkBudget::new(&transceiver, radio.path_loss_exponent)
            .expect("the exponent is within its range, checked above");
        budget.antenna_gains_db = radio.antenna_gains_db;
        Ok(Some(RadioLinks {
            budget,
            threshold_db: radio.threshold_db,
            fade_margin_db,
            attenuation_db,
        }))
    }

    /// The world, checked: valid paths and polygons, paths clear of obstacles, links by sight
    /// or by the `[radio]` section, and start and goal configurations connected by them
    /// (otherwise nothing can be planned, Section 6.1).
    pub fn world(&self) -> Result<World, ScenarioError> {
        let world = self.layout()?;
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
                    link: if world.radio().is_some() {
                        "reach by radio"
                    } else {
                        "see"
                    },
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
    fn a_radio_section_is_read_checked_and_links_the_world() {
        let text = format!(
            "{FIG_6_4}attenuation_db = 6.0\n[radio]\npath_loss_exponent = 3.0\n\
             threshold_db = 10.0\noutage_probability = 0.01\n"
        );
        let s = Scenario::parse(&text, Format::Toml).unwrap();
        let world = s.radio_world().unwrap();
        let radio = world.radio().unwrap();
        assert_eq!(world.obstacles().len(), 1);
        assert_eq!(radio.attenuation_db, vec![6.0]);
        // The Tmote Sky's defaults, and the Rayleigh 1 % margin.
        assert_eq!(radio.budget.noise_floor_dbm, -96.0);
        let rayleigh = -10.0 * (-(0.99f64).ln()).log10();
        assert!((radio.fade_margin_db - rayleigh).abs() < 1e-9);
        // It survives a round trip, and the planners' world links by it.
        assert_eq!(Scenario::parse(&s.to_toml(), Format::Toml).unwrap(), s);
        assert_eq!(s.world().unwrap().radio(), Some(radio));
        let refused = |text: &str| {
            let s = Scenario::parse(text, Format::Toml).unwrap();
            s.radio_world().map(|_| ()).unwrap_err().to_string()
        };
        let radio = "[radio]\npath_loss_exponent = 3.0\nthreshold_db = 10.0\n";
        for (extra, message) in [
            (
                "fade_margin_db = 5.0\noutage_probability = 0.1\n",
                "radio.fade_margin_db = 5:",
            ),
            (
                "outage_probability = 1.5\n",
                "radio.outage_probability = 1.5:",
            ),
            (
                "nakagami_m = 2.0\n",
                "radio.nakagami_m = 2: sets the fade margin",
            ),
            (
                "noise_floor_dbm = 20.0\n",
                "radio.noise_floor_dbm = 20: must be within",
            ),
        ] {
            let e = refused(&format!("{FIG_6_4}{radio}{extra}"));
            assert!(e.starts_with(message), "{e}");
        }
        let e = refused(&format!("{FIG_6_4}attenuation_db = -1.0\n{radio}"));
        assert!(
            e.starts_with("obstacles[0].attenuation_db = -1: must be at least 0"),
            "{e}"
        );
        // An attenuation without a section is refused too, naming the obstacle.
        let s = Scenario::parse(&format!("{FIG_6_4}attenuation_db = 3.0\n"), Format::Toml);
        let e = s.unwrap().world().unwrap_err().to_string();
        assert!(
            e.starts_with("obstacles[0].attenuation_db = 3: only links by radio"),
            "{e}"
        );
        let missing = Scenario::parse(&format!("{FIG_6_4}[radio]\n"), Format::Toml);
        let e = missing.unwrap_err().to_string();
        assert!(
            e.contains("missing path_loss_exponent") && e.contains("threshold_db"),
            "{e}"
        );
        assert_eq!(
            Scenario::parse(FIG_6_4, Format::Toml)
                .unwrap()
                .radio_world(),
            Err(ScenarioError::NoRadio)
        );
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
        s.obstacles.push(Obstacle::opaque(vec![
            [-1.0, 0.5],
            [1.0, 0.5],
            [1.0, 1.5],
            [-1.0, 1.5],
        ]));
        assert_eq!(
            s.world().unwrap_err(),
            ScenarioError::Disconnected {
                which: "start",
                end: "start",
                link: "see",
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
            "path_loss_exponent" => "path_loss_exponent = 3.0\n",
            "threshold_db" => "threshold_db = 10.0\n",
            other => panic!("no text for {other}"),
        };
        let full = format!(
            "{}obstacles = [{{{}}}]\n[radio]\n{}{}",
            text_of("robots"),
            text_of("polygon"),
            text_of("path_loss_exponent"),
            text_of("threshold_db")
        );
        assert_eq!(
            schema::matches_serde::<Scenario>(REQUIRED, &full, text_of),
            Ok(())
        );
    }
}
