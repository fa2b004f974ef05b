//! The office of Fig 1.5 as a mission file (TOML): the robots' paths among the walls, which
//! block lines of sight, the base station outside, and the radio map of the link to it.
//!
//! A mission file is a scenario file of `camp-coord` (the same `robots[i].path` and
//! `obstacles[i].polygon`, checked by the same code, so errors read the same) with what the
//! mission adds: the base station, the radio, each robot's top speed, and which robot talks to
//! the base station.

use camp_coord::geometry::Point;
use camp_coord::scenario::{self, Format, Obstacle, Robot, Scenario, ScenarioError};
use camp_coord::schema::{self, MissingFields, Required};
use camp_coord::world::World;
use camp_radio::RadioError;
use camp_radio::field::{Composite, PlaneWaves, Shadowing};
use camp_radio::link::{LinkBudget, Transceiver};
use camp_radio::utility::Throughput;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Deserializer};

/// Why a mission file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum MissionError {
    /// Not TOML of the right shape.
    #[error("{0}")]
    Syntax(String),
    /// Required fields are missing.
    #[error(transparent)]
    Missing(#[from] MissingFields),
    /// The paths and walls are not a scenario camp can plan.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A field holds a value outside its range.
    #[error("{field} must be {expected}, got {value}")]
    Value {
        /// The field, as written in the file.
        field: String,
        /// What it must be.
        expected: &'static str,
        /// What it is.
        value: f64,
    },
    /// Not exactly one robot talks to the base station.
    #[error("exactly one robot must have base_link = true, but {0} do")]
    BaseLinks(usize),
    /// The radio parameters do not make a link.
    #[error("radio: {0}")]
    Radio(RadioError),
}

/// A mission file as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionFile {
    /// What it shows.
    #[serde(default)]
    pub name: String,
    /// Where the base station stands, m.
    #[serde(deserialize_with = "base_station")]
    pub base_station: Point,
    /// The radio link to it.
    #[serde(default)]
    pub radio: RadioFile,
    /// How far the base-station robot may lead or lag its reference, m: the slack the
    /// coordination layer grants its motion controller.
    #[serde(default = "default_tracking_bound")]
    pub tracking_bound_m: f64,
    /// The robots.
    pub robots: Vec<MissionRobot>,
    /// The walls: their interiors block sight (and by radio absorb their `attenuation_db`).
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Links among the robots by radio, as a scenario's `[radio]` section gives them; by line
    /// of sight without it.
    pub links: Option<scenario::Radio>,
}

/// One robot of a mission file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionRobot {
    /// Its path, polyline vertices in m: the route through the rooms it patrols.
    #[serde(deserialize_with = "path")]
    pub path: Vec<Point>,
    /// Whether it carries the link to the base station (exactly one robot does).
    #[serde(default)]
    pub base_link: bool,
    /// The speed its reference keeps to along the path, m/s.
    #[serde(default = "default_speed")]
    pub speed_m_per_s: f64,
    /// The fastest it can drive, to catch up with its reference, m/s (default: twice
    /// `speed_m_per_s`).
    pub max_speed_m_per_s: Option<f64>,
}

/// The fields a mission file must have (the others have defaults).
pub const REQUIRED: &Required = &[
    ("", &["base_station", "robots"]),
    ("robots", &["path"]),
    ("obstacles", &["polygon"]),
    ("links", &["path_loss_exponent", "threshold_db"]),
];

fn base_station<'de, D: Deserializer<'de>>(d: D) -> Result<Point, D::Error> {
    scenario::point(d, "base_station")
}

fn path<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Point>, D::Error> {
    scenario::points(d, "path")
}

fn default_speed() -> f64 {
    0.3
}

/// The most plane waves a radio map sums: every SNR costs one cosine per wave.
const MAX_WAVES: usize = 10_000;

fn default_tracking_bound() -> f64 {
    1.0
}

/// The radio of the base-station link: a Tmote Sky (CC2420) at 2.4 GHz, log-distance path loss,
/// lognormal shadowing and Rayleigh fading from plane waves in the plane.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RadioFile {
    /// Path-loss exponent n.
    pub path_loss_exponent: f64,
    /// Spread of the shadowing, dB.
    pub shadowing_db: f64,
    /// Distance over which the shadowing decorrelates (to 1/e), m.
    pub shadowing_decorrelation_m: f64,
    /// Plane waves summed for the fading.
    pub waves: usize,
    /// The seed the shadowing and fading are drawn from.
    pub seed: u64,
    /// The transmit power, dBm: one of the CC2420's settings, -25 to 0.
    pub tx_power_dbm: f64,
}

impl Default for RadioFile {
    fn default() -> Self {
        RadioFile {
            path_loss_exponent: 3.0,
            shadowing_db: 4.0,
            shadowing_decorrelation_m: 5.0,
            waves: 100,
            seed: 1,
            tx_power_dbm: 0.0,
        }
    }
}

/// A checked mission: the world the coordination layer plans in, and what the motion layer
/// of the base-station robot needs.
#[derive(Debug, Clone)]
pub struct Office {
    /// What it shows.
    pub name: String,
    /// The robots' paths and the walls.
    pub world: World,
    /// Where the base station stands, m.
    pub base_station: Point,
    /// The robot that talks to it.
    pub base_robot: usize,
    /// Each robot's reference speed: the coordinator times its plan so that no robot's
    /// reference is faster, m/s.
    pub speeds: Vec<f64>,
    /// Each robot's top speed, above its reference speed so that it can catch up, m/s.
    pub top_speeds: Vec<f64>,
    /// How far the base robot may lead or lag its reference, m.
    pub tracking_bound_m: f64,
    /// The radio link.
    pub radio: RadioFile,
}

/// The radio map of the link to the base station, SNR at every point of the plane.
pub type RadioMap = Composite<[f64; 2], PlaneWaves>;

/// The office patrol of Fig 1.5 (`scenarios/office.toml`), built in so that it runs anywhere.
pub const OFFICE: &str = include_str!("../../../scenarios/office.toml");

impl Office {
    /// The mission in `text` (a mission file), its radio map drawn from `seed` instead of the
    /// file's `radio.seed` when given, and named `name` when the file gives it none.
    pub fn read(text: &str, name: &str, seed: Option<u64>) -> Result<Office, MissionError> {
        let mut file = MissionFile::parse(text)?;
        if let Some(seed) = seed {
            file.radio.seed = seed;
        }
        let mut office = file.office()?;
        if office.name.is_empty() {
            office.name = name.to_string();
        }
        Ok(office)
    }
}

impl MissionFile {
    /// Reads a mission file (TOML); every missing field is reported at once.
    pub fn parse(text: &str) -> Result<MissionFile, MissionError> {
        toml::from_str(text).map_err(|e| {
            let e = e.to_string();
            schema::all_missing(&e, text, Format::Toml, REQUIRED)
                .map_or(MissionError::Syntax(e), MissionError::Missing)
        })
    }

    /// The checked mission.
    pub fn office(&self) -> Result<Office, MissionError> {
        let scenario = Scenario {
            name: self.name.clone(),
            robots: self
                .robots
                .iter()
                .map(|r| Robot {
                    path: r.path.clone(),
                })
                .collect(),
            obstacles: self.obstacles.clone(),
            radio: self.links.clone(),
        };
        // The scenario's `[radio]` is this file's `[links]`.
        let world = scenario.world().map_err(|e| match e {
            ScenarioError::Radio {
                field,
                value,
                expected,
            } => ScenarioError::Radio {
                field: field.replacen("radio.", "links.", 1),
                value,
                expected: expected.replace("[radio]", "[links]"),
            },
            other => other,
        })?;
        let finite = |field: String, value: f64, ok: bool, expected| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(MissionError::Value {
                    field,
                    expected,
                    value,
                })
            }
        };
        let mut top_speeds = Vec::with_capacity(self.robots.len());
        for (i, r) in self.robots.iter().enumerate() {
            let v = r.speed_m_per_s;
            finite(
                format!("robots[{i}].speed_m_per_s"),
                v,
                v > 0.0,
                "a positive speed",
            )?;
            let top = r.max_speed_m_per_s.unwrap_or(2.0 * v);
            finite(
                format!("robots[{i}].max_speed_m_per_s"),
                top,
                top > v,
                "a speed above speed_m_per_s, to catch up with",
            )?;
            top_speeds.push(top);
        }
        finite(
            "tracking_bound_m".into(),
            self.tracking_bound_m,
            self.tracking_bound_m >= 0.0,
            "a distance >= 0",
        )?;
        let waves = self.radio.waves as f64;
        finite(
            "radio.waves".into(),
            waves,
            (1.0..=MAX_WAVES as f64).contains(&waves),
            "a number of plane waves from 1 to 10000",
        )?;
        let tx = self.radio.tx_power_dbm;
        finite(
            "radio.tx_power_dbm".into(),
            tx,
            (-25.0..=0.0).contains(&tx),
            "a CC2420 power from -25 to 0 dBm",
        )?;
        for (d, value) in self.base_station.iter().enumerate() {
            finite(
                format!("base_station[{d}]"),
                *value,
                true,
                "a finite coordinate",
            )?;
        }
        let links: Vec<usize> = (0..self.robots.len())
            .filter(|&i| self.robots[i].base_link)
            .collect();
        let [base_robot] = links[..] else {
            return Err(MissionError::BaseLinks(links.len()));
        };
        let office = Office {
            name: self.name.clone(),
            world,
            base_station: self.base_station,
            base_robot,
            speeds: self.robots.iter().map(|r| r.speed_m_per_s).collect(),
            top_speeds,
            tracking_bound_m: self.tracking_bound_m,
            radio: self.radio.clone(),
        };
        office.radio_map()?;
        Ok(office)
    }
}

impl Office {
    /// The radio map drawn from the radio's seed: the same file always gives the same map.
    pub fn radio_map(&self) -> Result<RadioMap, MissionError> {
        self.draw_map(None)
    }

    /// The same path loss and shadowing with the fading drawn afresh, from stream `k` of the
    /// radio's seed: a map on which a controller's stands are not where it saw the fading
    /// peak, to tell what it earns from fading from what it earns from where it was.
    pub fn refaded_map(&self, k: u64) -> Result<RadioMap, MissionError> {
        self.draw_map(Some(k))
    }

    fn draw_map(&self, fading_stream: Option<u64>) -> Result<RadioMap, MissionError> {
        let r = &self.radio;
        let radio = Transceiver {
            tx_power_dbm: r.tx_power_dbm,
            ..Transceiver::TMOTE_SKY
        };
        let budget = LinkBudget::new(&radio, r.path_loss_exponent).map_err(MissionError::Radio)?;
        let mut rng = ChaCha8Rng::seed_from_u64(r.seed);
        let shadowing = Shadowing::draw(r.shadowing_db, r.shadowing_decorrelation_m, &mut rng)
            .map_err(MissionError::Radio)?;
        if let Some(k) = fading_stream {
            rng = ChaCha8Rng::seed_from_u64(r.seed);
            rng.set_stream(k.wrapping_add(1));
        }
        let fading = PlaneWaves::draw(1.0, radio.wavelength(), r.waves, &mut rng)
            .map_err(MissionError::Radio)?;
        Ok(Composite::new(budget, self.base_station, shadowing, fading))
    }

    /// The utility of the link: the Tmote Sky's packet stream (64 packets/s of 65 bytes,
    /// QPSK), packets/s received at an SNR.
    pub fn throughput(&self) -> Throughput {
        Transceiver::TMOTE_SKY
            .throughput(1.0)
            .expect("the Tmote Sky's packet stream is a valid utility")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use camp_radio::field::Field;

    const OFFICE: &str = include_str!("../../../scenarios/office.toml");

    #[test]
    fn the_shipped_office_is_a_mission_with_one_base_link() {
        let office = MissionFile::parse(OFFICE)
            .expect("TOML")
            .office()
            .expect("a valid mission");
        assert_eq!(office.world.paths().len(), 3);
        assert_eq!(office.base_robot, 0);
        // The link weakens with distance: the local mean SNR falls by 10 n log10(d2/d1) dB
        // plus the shadowing difference.
        let map = office.radio_map().expect("a map");
        let near = map.mean_snr_db([office.base_station[0] + 2.0, office.base_station[1]]);
        let far = map.mean_snr_db([office.base_station[0] + 20.0, office.base_station[1]]);
        assert!(near > far, "{near} dB near, {far} dB far");
        let p = office.world.paths()[0].at(1.0);
        assert!(map.snr(p) > 0.0 && map.snr(p).is_finite());
        // The same seed, the same map.
        let again = office.radio_map().expect("a map");
        assert_eq!(map.snr(p), again.snr(p));
        // Refaded: the same local mean, other fading.
        let other = office.refaded_map(0).expect("a map");
        assert_eq!(other.mean_snr_db(p), map.mean_snr_db(p));
        assert_ne!(other.snr(p), map.snr(p));
    }

    #[test]
    fn bad_missions_are_refused_naming_the_field() {
        let cases = [
            (
                OFFICE.replacen("base_link = true", "base_link = false", 1),
                "exactly one robot must have base_link = true, but 0 do",
            ),
            (
                OFFICE.replacen("speed_m_per_s = 0.3", "speed_m_per_s = -1.0", 1),
                "robots[0].speed_m_per_s must be a positive speed, got -1",
            ),
            (
                OFFICE.replacen("shadowing_db = 4.0", "shadowing_db = -4.0", 1),
                "radio: ",
            ),
            (
                OFFICE.replacen("[radio]", "[radio]\nwaves = 0", 1),
                "radio.waves must be a number of plane waves from 1 to 10000, got 0",
            ),
            (
                OFFICE.replacen(
                    "speed_m_per_s = 0.3",
                    "speed_m_per_s = 0.3\nmax_speed_m_per_s = 0.2",
                    1,
                ),
                "robots[0].max_speed_m_per_s must be a speed above speed_m_per_s",
            ),
            (
                OFFICE.replacen("tx_power_dbm = -10.0", "tx_power_dbm = 3.0", 1),
                "radio.tx_power_dbm must be a CC2420 power from -25 to 0 dBm, got 3",
            ),
            (
                OFFICE.replacen("tracking_bound_m = 1.0", "tracking_bound_m = -1.0", 1),
                "tracking_bound_m must be a distance >= 0, got -1",
            ),
            (
                OFFICE.replacen("base_station = ", "base_statoin = ", 1),
                "unknown field `base_statoin`",
            ),
            (
                OFFICE.replacen(
                    "base_station = [-6.0, 5.0]",
                    "base_station = [-6.0, 5.0, 1.0]",
                    1,
                ),
                "base_station: a point is [x, y] in metres, got 3 numbers [-6.0, 5.0, 1.0]",
            ),
            (
                OFFICE.replacen(
                    "[[0.5, 5.0], [15.5, 5.0]]",
                    "[[0.5, 5.0, 0.0], [15.5, 5.0]]",
                    1,
                ),
                "path[0]: a point is [x, y] in metres, got 3 numbers",
            ),
        ];
        let links = "\n[links]\npath_loss_exponent = 3.0\nthreshold_db = 500.0\n";
        let cases = cases.into_iter().chain([
            (
                format!("{OFFICE}{links}"),
                "links.threshold_db = 500: must be within",
            ),
            (
                OFFICE.replacen("4.1]]", "4.1]]\nattenuation_db = 5.0", 1),
                "obstacles[0].attenuation_db = 5: only links by radio use it: add a [links] section",
            ),
        ]);
        for (text, message) in cases {
            let error = MissionFile::parse(&text)
                .and_then(|m| m.office())
                .expect_err("refused");
            assert!(error.to_string().contains(message), "{error}");
        }
    }

    #[test]
    fn every_missing_field_is_reported_at_once_with_its_tables_line() {
        let text = "name = \"bare\"\n[radio]\nseed = 2\n[[robots]]\nbase_link = true\n\
                    [[obstacles]]\n[[obstacles]]\npolygon = []\n";
        let error = MissionFile::parse(text).expect_err("fields are missing");
        assert_eq!(
            error.to_string(),
            "top level: missing base_station; robots[0] (line 4): missing path; \
             obstacles[0] (line 6): missing polygon"
        );
    }

    #[test]
    fn the_required_fields_are_exactly_those_serde_requires() {
        // Each field's text in a mission that has the required fields and no others.
        let text_of = |field: &str| match field {
            "base_station" => "base_station = [0.0, 0.0]\n",
            "robots" => "robots = [{path = [[0.0, 0.0], [1.0, 0.0]]}]\n",
            "path" => "path = [[0.0, 0.0], [1.0, 0.0]]",
            "polygon" => "polygon = []",
            "path_loss_exponent" => "path_loss_exponent = 3.0\n",
            "threshold_db" => "threshold_db = 10.0\n",
            other => panic!("no text for {other}"),
        };
        let full = format!(
            "{}{}obstacles = [{{{}}}]\n[links]\n{}{}",
            text_of("base_station"),
            text_of("robots"),
            text_of("polygon"),
            text_of("path_loss_exponent"),
            text_of("threshold_db")
        );
        assert_eq!(
            schema::matches_serde::<MissionFile>(REQUIRED, &full, text_of),
            Ok(())
        );
    }
}
