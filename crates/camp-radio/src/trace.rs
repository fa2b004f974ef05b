//! RSS traces: reading and writing them, simulating them over a field, and fitting them as in
//! the thesis' model validation (L800-826, Table 3.3).
//!
//! A trace is a CSV file with the header `position_m,rss_dbm` and optionally `time_s` and
//! `moving` (1 while driving, 0 while standing still); a lost packet is a row with an empty
//! `rss_dbm`. Other files name their columns in a [`Layout`] (by header or position), and a
//! time-stamped log without positions gives them as a constant speed times its time. The fit isolates multipath fading from path loss and shadowing by subtracting a
//! moving average of the RSS in dB over a window of positions (1 m by default), estimates the
//! Nakagami `m` of the remaining deviations (2.6), measures the Kolmogorov-Smirnov distance to
//! the fitted CDF, and estimates `m` for each standing-still segment and for all of them pooled
//! (`m_total`): large `m` when standing still means the fading is static.

use std::io::{Read, Write};
use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use thiserror::Error;

use crate::error::RadioError;
use crate::field::{Field, RadioMap};
use crate::nakagami::Nakagami;
use crate::special::gamma_p;
use crate::{stats, units};

/// The fewest driving samples with an RSS that a fit accepts.
pub const MIN_DRIVING_SAMPLES: usize = 10;

/// The fewest driving samples the moving-average window must hold on average: with fewer, the
/// window's mean is mostly the sample itself, the deviations shrink towards zero and `m` is
/// meaningless (and can grow so large that the KS distance takes minutes).
pub const MIN_WINDOW_SAMPLES: f64 = 10.0;

/// Below this many samples per window the fit is made but warned about: subtracting the mean
/// of `k` samples removes a share of about `1/k` of the fading with the trend.
pub const FEW_WINDOW_SAMPLES: f64 = 50.0;

/// The largest `m` a fit reports: beyond it the deviations have essentially no spread (the
/// trace shows no fading), and the incomplete gamma function of the KS distance slows to a
/// crawl.
pub const MAX_FIT_M: f64 = 1e6;

/// The largest mean spacing, in wavelengths, that the fit takes without a warning: samples
/// farther apart than a quarter wavelength (neighbours' power correlation 0.22) no longer
/// resolve the fading between them.
pub const MAX_SPACING_WAVELENGTHS: f64 = 0.25;

/// One row of a trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RssSample {
    /// Position along the path, m.
    pub position_m: f64,
    /// Time of the sample, s, if recorded.
    pub time_s: Option<f64>,
    /// Whether the robot was driving (true when the trace has no `moving` column).
    pub moving: bool,
    /// Received signal strength, dBm; `None` for a lost packet.
    pub rss_dbm: Option<f64>,
}

/// A recorded or simulated RSS trace, with the name of where it came from for error messages.
#[derive(Debug, Clone, PartialEq)]
pub struct RssTrace {
    /// Where the trace came from (a file path, or a description).
    pub source: String,
    /// The rows, in recording order.
    pub samples: Vec<RssSample>,
}

/// What is wrong with a trace; each variant names the file and, where there is one, the line
/// (counting the header as line 1) and column.
#[derive(Debug, Error)]
pub enum TraceError {
    /// The file could not be opened or read.
    #[error("{source_name}: cannot read the trace: {error}")]
    Io {
        /// The file.
        source_name: String,
        /// The underlying error.
        error: std::io::Error,
    },
    /// The header lacks a required column.
    #[error("{source_name}: the header has no {column} (it has: {found}); {needs}")]
    MissingColumn {
        /// The file.
        source_name: String,
        /// The missing column.
        column: Column,
        /// The columns the header has.
        found: String,
        /// What a trace needs.
        needs: &'static str,
    },
    /// A cell does not hold what its column needs.
    #[error("{source_name}:{line}: column `{column}`: {problem}, got {value:?}")]
    BadCell {
        /// The file.
        source_name: String,
        /// The line of the file (the header is line 1).
        line: u64,
        /// The column's header.
        column: String,
        /// The cell's text.
        value: String,
        /// What the cell should hold.
        problem: &'static str,
    },
    /// A row cannot be parsed as CSV (e.g. a different number of fields than the header).
    #[error("{source_name}:{line}: malformed CSV row: {error}")]
    Csv {
        /// The file.
        source_name: String,
        /// The line of the file.
        line: u64,
        /// The underlying error.
        error: csv::Error,
    },
    /// A fit or layout option is out of range.
    #[error("{source_name}: {name} = {value} is invalid: {expected}")]
    BadOption {
        /// The file.
        source_name: String,
        /// The option (`window_m`, `wavelength_m`, `speed_m_s`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What a valid value looks like.
        expected: &'static str,
    },
    /// The moving-average window holds too few samples for the fit to mean anything.
    #[error(
        "{source_name}: a moving-average window of {window_m} m holds {per_window:.1} driving samples on average; the fit needs at least {needed} (a wider window)"
    )]
    WindowTooNarrow {
        /// The file.
        source_name: String,
        /// The window given.
        window_m: f64,
        /// The mean number of driving samples within half a window of each.
        per_window: f64,
        /// The fewest accepted ([`MIN_WINDOW_SAMPLES`]).
        needed: f64,
    },
    /// Not enough samples to fit.
    #[error(
        "{source_name}: {found} driving samples with an RSS, a fit needs at least {needed} (with some spread)"
    )]
    TooFewSamples {
        /// The file.
        source_name: String,
        /// The minimum.
        needed: usize,
        /// How many the trace has.
        found: usize,
    },
    /// The deviations from the moving average have essentially no spread.
    #[error(
        "{source_name}: the driving RSS barely varies about its moving average (m = {m:.3e}, more than {MAX_FIT_M:e}): the trace shows no fading to fit"
    )]
    NoFading {
        /// The file.
        source_name: String,
        /// The moment estimate of `m`.
        m: f64,
    },
}

/// A column of a trace file: by its header, or by its position (1 for the first).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Column {
    /// The column with this header.
    Name(String),
    /// The column at this position, counting from 1.
    Index(usize),
}

impl std::str::FromStr for Column {
    type Err = String;
    /// A whole number is a position (from 1), anything else a header.
    fn from_str(text: &str) -> Result<Self, String> {
        let text = text.trim();
        match text.parse::<usize>() {
            Ok(0) => Err("columns count from 1".into()),
            Ok(i) => Ok(Column::Index(i)),
            Err(_) if text.is_empty() => Err("expected a column's header or position".into()),
            Err(_) => Ok(Column::Name(text.to_string())),
        }
    }
}

impl std::fmt::Display for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Column::Name(name) => write!(f, "`{name}` column"),
            Column::Index(i) => write!(f, "column {i}"),
        }
    }
}

impl Column {
    fn named(name: &str) -> Self {
        Column::Name(name.to_string())
    }

    /// Its index in `header`, if it has one.
    fn find(&self, header: &csv::StringRecord) -> Option<usize> {
        match self {
            Column::Name(name) => header.iter().position(|h| h == name),
            Column::Index(i) => (*i <= header.len()).then(|| i - 1),
        }
    }
}

/// Where the positions of a trace come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Positions {
    /// A column of positions, m.
    Column(Column),
    /// The time column (s) times a constant driving speed (m/s): for time-stamped logs.
    FromTime {
        /// The speed, m/s.
        speed_m_s: f64,
    },
}

/// Which columns of a CSV file hold what: by default `position_m`, `rss_dbm` and, if present,
/// `time_s` and `moving`.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The positions.
    pub position: Positions,
    /// The RSS, dBm.
    pub rss: Column,
    /// The time, s; `None` takes `time_s` if the header has it.
    pub time: Option<Column>,
    /// Whether the robot drove (1) or stood (0); `None` takes `moving` if the header has it.
    pub moving: Option<Column>,
}

impl Default for Layout {
    fn default() -> Self {
        Layout {
            position: Positions::Column(Column::named("position_m")),
            rss: Column::named("rss_dbm"),
            time: None,
            moving: None,
        }
    }
}

/// The columns a layout found in a header (indices).
struct Found {
    position: FoundPosition,
    rss: usize,
    time: Option<usize>,
    moving: Option<usize>,
}

/// Where a row's position is: in a column, or its time times a speed.
enum FoundPosition {
    Column(usize),
    Time { column: usize, speed_m_s: f64 },
}

impl Layout {
    /// What a trace needs, for errors.
    const NEEDS: &'static str =
        "a trace needs `position_m,rss_dbm` (or the columns named, or a time column and a speed)";

    /// The columns of `header`, or which one is missing.
    fn find(&self, header: &csv::StringRecord, source: &str) -> Result<Found, TraceError> {
        let missing = |column: &Column| TraceError::MissingColumn {
            source_name: source.to_string(),
            column: column.clone(),
            found: header.iter().collect::<Vec<_>>().join(","),
            needs: Self::NEEDS,
        };
        let required = |column: &Column| column.find(header).ok_or_else(|| missing(column));
        let optional = |column: &Option<Column>, default: &str| match column {
            Some(c) => required(c).map(Some),
            None => Ok(Column::named(default).find(header)),
        };
        let time = optional(&self.time, "time_s")?;
        let position = match &self.position {
            Positions::Column(c) => FoundPosition::Column(required(c)?),
            Positions::FromTime { speed_m_s } => {
                if !(speed_m_s.is_finite() && *speed_m_s > 0.0) {
                    return Err(TraceError::BadOption {
                        source_name: source.to_string(),
                        name: "speed_m_s",
                        value: *speed_m_s,
                        expected: "a finite speed > 0 m/s",
                    });
                }
                let column = time.ok_or_else(|| {
                    missing(self.time.as_ref().unwrap_or(&Column::named("time_s")))
                })?;
                FoundPosition::Time {
                    column,
                    speed_m_s: *speed_m_s,
                }
            }
        };
        Ok(Found {
            position,
            rss: required(&self.rss)?,
            time,
            moving: optional(&self.moving, "moving")?,
        })
    }
}

impl RssTrace {
    /// Reads a trace from a CSV file with the default [`Layout`].
    pub fn read_csv(path: &Path) -> Result<Self, TraceError> {
        RssTrace::read_csv_with(path, &Layout::default())
    }

    /// Reads a trace from a CSV file whose columns `layout` names.
    pub fn read_csv_with(path: &Path, layout: &Layout) -> Result<Self, TraceError> {
        let name = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|error| TraceError::Io {
            source_name: name.clone(),
            error,
        })?;
        RssTrace::from_reader_with(file, &name, layout)
    }

    /// Reads a trace from CSV text with the default [`Layout`]; `source_name` names it in
    /// errors.
    pub fn from_reader(reader: impl Read, source_name: &str) -> Result<Self, TraceError> {
        RssTrace::from_reader_with(reader, source_name, &Layout::default())
    }

    /// Reads a trace from CSV text whose columns `layout` names.
    pub fn from_reader_with(
        reader: impl Read,
        source_name: &str,
        layout: &Layout,
    ) -> Result<Self, TraceError> {
        let source = source_name.to_string();
        let mut csv = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(reader);
        let header = csv
            .headers()
            .map_err(|error| csv_error(&source, error))?
            .clone();
        let found = layout.find(&header, &source)?;
        let title = |index: usize| header.get(index).unwrap_or("").to_string();
        let mut samples = Vec::new();
        for record in csv.records() {
            let record = record.map_err(|error| csv_error(&source, error))?;
            let line = record.position().map_or(0, |p| p.line());
            let cell = |index: usize| record.get(index).unwrap_or("");
            let bad = |index: usize, problem, value: &str| TraceError::BadCell {
                source_name: source.clone(),
                line,
                column: title(index),
                value: value.to_string(),
                problem,
            };
            let number = |index: usize| -> Result<Option<f64>, TraceError> {
                let text = cell(index);
                if text.is_empty() {
                    return Ok(None);
                }
                match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(Some(v)),
                    _ => Err(bad(index, "expected a finite number", text)),
                }
            };
            let time_s = found.time.map(number).transpose()?.flatten();
            let position_m = match found.position {
                FoundPosition::Column(p) => {
                    number(p)?.ok_or_else(|| bad(p, "expected a position in metres", ""))?
                }
                FoundPosition::Time { column, speed_m_s } => {
                    speed_m_s
                        * number(column)?
                            .ok_or_else(|| bad(column, "expected a time in seconds", ""))?
                }
            };
            let moving = match found.moving {
                None => true,
                Some(index) => match cell(index) {
                    "1" | "true" => true,
                    "0" | "false" => false,
                    other => return Err(bad(index, "expected 1 (driving) or 0 (standing)", other)),
                },
            };
            samples.push(RssSample {
                position_m,
                time_s,
                moving,
                rss_dbm: number(found.rss)?,
            });
        }
        Ok(RssTrace { source, samples })
    }

    /// Writes the trace as CSV with all four columns.
    pub fn write_csv(&self, writer: impl Write) -> Result<(), csv::Error> {
        let mut csv = csv::Writer::from_writer(writer);
        csv.write_record(["position_m", "time_s", "moving", "rss_dbm"])?;
        let text = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v:.6}"));
        for s in &self.samples {
            csv.write_record([
                format!("{:.6}", s.position_m),
                text(s.time_s),
                if s.moving { "1" } else { "0" }.to_string(),
                text(s.rss_dbm),
            ])?;
        }
        csv.flush()?;
        Ok(())
    }

    /// Fits the trace as in Table 3.3 (see the module documentation).
    pub fn fit(&self, options: &FitOptions) -> Result<TraceFit, TraceError> {
        options.check(&self.source)?;
        let driving = self.driving();
        let too_few = |found| TraceError::TooFewSamples {
            source_name: self.source.clone(),
            needed: MIN_DRIVING_SAMPLES,
            found,
        };
        if driving.len() < MIN_DRIVING_SAMPLES {
            return Err(too_few(driving.len()));
        }
        let (deviations, per_window) = deviations_from_moving_average(&driving, options.window_m);
        if per_window < MIN_WINDOW_SAMPLES {
            return Err(TraceError::WindowTooNarrow {
                source_name: self.source.clone(),
                window_m: options.window_m,
                per_window,
                needed: MIN_WINDOW_SAMPLES,
            });
        }
        let ratios: Vec<f64> = deviations.iter().map(|&d| units::from_db(d)).collect();
        // The raw moment estimate (2.6), even outside the model's range of m: it is a
        // measurement, and the KS distance says how well a Gamma law of that shape fits.
        let m = stats::moment_m(&ratios);
        let omega = ratios.iter().sum::<f64>() / ratios.len() as f64;
        if !(m.is_finite() && m > 0.0) {
            return Err(too_few(ratios.len()));
        }
        if m > MAX_FIT_M {
            return Err(TraceError::NoFading {
                source_name: self.source.clone(),
                m,
            });
        }
        let ks_distance = stats::ks_distance(&ratios, |g| gamma_p(m, m * g / omega));
        let span = driving[driving.len() - 1].0 - driving[0].0;
        let mean_spacing_m = span / (driving.len() - 1) as f64;
        let stops = self.stops();
        let pooled: Vec<f64> = stops
            .iter()
            .flat_map(|s| s.ratios.iter().copied())
            .collect();
        Ok(TraceFit {
            samples: ratios.len(),
            lost_packets: self.samples.iter().filter(|s| s.rss_dbm.is_none()).count(),
            m,
            omega_db: units::to_db(omega),
            ks_distance,
            ks_critical_1_percent: stats::ks_critical_distance(ratios.len(), 0.01),
            ks_p_value: stats::ks_p_value(ks_distance, ratios.len()),
            samples_per_window: per_window,
            mean_spacing_m,
            warnings: FitWarning::all(m, per_window, mean_spacing_m, options.wavelength_m),
            stops: stops
                .iter()
                .map(|s| StopFit {
                    position_m: s.position_m,
                    samples: s.ratios.len(),
                    m: stats::moment_m(&s.ratios),
                })
                .collect(),
            m_total: (!pooled.is_empty()).then(|| stats::moment_m(&pooled)),
        })
    }

    /// The driving samples with an RSS, as `(position, rss)` sorted by position.
    fn driving(&self) -> Vec<(f64, f64)> {
        let mut driving: Vec<(f64, f64)> = self
            .samples
            .iter()
            .filter(|s| s.moving)
            .filter_map(|s| s.rss_dbm.map(|r| (s.position_m, r)))
            .collect();
        driving.sort_by(|a, b| a.0.total_cmp(&b.0));
        driving
    }

    /// Maximal runs of standing-still rows, as linear deviations from each run's mean dB.
    fn stops(&self) -> Vec<Stop> {
        let mut stops = Vec::new();
        for run in self
            .samples
            .chunk_by(|a, b| a.moving == b.moving)
            .filter(|run| !run[0].moving)
        {
            let db: Vec<f64> = run.iter().filter_map(|s| s.rss_dbm).collect();
            let mean = db.iter().sum::<f64>() / db.len() as f64;
            stops.push(Stop {
                position_m: run[0].position_m,
                ratios: db.iter().map(|d| units::from_db(d - mean)).collect(),
            });
        }
        stops
    }

    /// Draws `map` along the path from ChaCha8 seeded with `seed`, then records `sim` over it
    /// from the same generator (what `camp radio field` writes).
    pub fn record(map: &RadioMap, sim: &Simulation, seed: u64) -> Result<Self, RadioError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let field = map.draw_path(&mut rng)?;
        RssTrace::simulate(&field, sim, &mut rng)
    }

    /// Simulates a trace over `field` (an SNR field along the path, linear), see [`Simulation`].
    pub fn simulate<F: Field<f64>, R: Rng + ?Sized>(
        field: &F,
        sim: &Simulation,
        rng: &mut R,
    ) -> Result<Self, RadioError> {
        let positive = |v: f64| v > 0.0 && v.is_finite();
        RadioError::check(
            sim.length_m >= 0.0 && sim.length_m.is_finite(),
            "length_m",
            sim.length_m,
            "a finite length >= 0 m",
        )?;
        RadioError::check(
            positive(sim.spacing_m),
            "spacing_m",
            sim.spacing_m,
            "a finite spacing > 0 m",
        )?;
        RadioError::check(
            positive(sim.speed_m_s),
            "speed_m_s",
            sim.speed_m_s,
            "a finite speed > 0 m/s",
        )?;
        RadioError::check(
            sim.noise_floor_dbm.is_finite(),
            "noise_floor_dbm",
            sim.noise_floor_dbm,
            "a finite level",
        )?;
        RadioError::check(
            sim.measurement_noise_db >= 0.0 && sim.measurement_noise_db.is_finite(),
            "measurement_noise_db",
            sim.measurement_noise_db,
            "a finite spread >= 0 dB",
        )?;
        let noise =
            Normal::new(0.0, sim.measurement_noise_db).expect("a finite spread >= 0 is valid");
        let rows = sim.length_m / sim.spacing_m + sim.stops as f64 * sim.stop_samples as f64;
        RadioError::check(
            rows < 1e9,
            "rows",
            rows,
            "fewer than 1e9 samples in a trace",
        )?;
        let count = (sim.length_m / sim.spacing_m).floor() as usize + 1;
        let stop_at: Vec<usize> = (0..sim.stops)
            .map(|k| ((k as f64 + 0.5) / sim.stops as f64 * (count - 1) as f64).round() as usize)
            .collect();
        let dt = sim.spacing_m / sim.speed_m_s;
        let mut time = 0.0;
        let mut samples = Vec::with_capacity(rows as usize + 1);
        let mut measure = |position_m: f64, moving: bool, time: f64, rng: &mut R| {
            let rss = sim.noise_floor_dbm + units::to_db(field.snr(position_m)) + noise.sample(rng);
            let heard = sim.detection_threshold_dbm.is_none_or(|t| rss >= t);
            samples.push(RssSample {
                position_m,
                time_s: Some(time),
                moving,
                rss_dbm: heard.then_some(rss),
            });
        };
        // `stop_at` is sorted: walk it beside the path (a filter per sample was quadratic).
        let mut next_stop = stop_at.iter().peekable();
        for i in 0..count {
            let position = i as f64 * sim.spacing_m;
            measure(position, true, time, rng);
            time += dt;
            while next_stop.next_if(|&&s| s == i).is_some() {
                for _ in 0..sim.stop_samples {
                    measure(position, false, time, rng);
                    time += dt;
                }
            }
        }
        Ok(RssTrace {
            source: sim.describe(),
            samples,
        })
    }
}

fn csv_error(source: &str, error: csv::Error) -> TraceError {
    let line = error.position().map_or(0, |p| p.line());
    match error.kind() {
        csv::ErrorKind::Io(_) => TraceError::Io {
            source_name: source.to_string(),
            error: std::io::Error::other(error.to_string()),
        },
        _ => TraceError::Csv {
            source_name: source.to_string(),
            line,
            error,
        },
    }
}

struct Stop {
    position_m: f64,
    ratios: Vec<f64>,
}

/// `rss_i` minus the mean RSS (dB) of the samples within `window / 2` of its position, for
/// samples sorted by position (two pointers: linear time), and the mean number of samples a
/// window holds.
fn deviations_from_moving_average(sorted: &[(f64, f64)], window: f64) -> (Vec<f64>, f64) {
    let (mut lo, mut hi, mut sum, mut held) = (0, 0, 0.0, 0usize);
    let deviations = sorted
        .iter()
        .map(|&(x, rss)| {
            while hi < sorted.len() && sorted[hi].0 <= x + 0.5 * window {
                sum += sorted[hi].1;
                hi += 1;
            }
            while sorted[lo].0 < x - 0.5 * window {
                sum -= sorted[lo].1;
                lo += 1;
            }
            held += hi - lo;
            rss - sum / (hi - lo) as f64
        })
        .collect();
    (deviations, held as f64 / sorted.len().max(1) as f64)
}

/// How to fit a trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Width of the moving-average window that removes path loss and shadowing, m (1 m in the
    /// thesis, chosen so that both are about constant inside it). It must hold at least
    /// [`MIN_WINDOW_SAMPLES`] driving samples on average.
    pub window_m: f64,
    /// The carrier wavelength, m, against which the sample spacing is judged.
    pub wavelength_m: f64,
}

impl Default for FitOptions {
    /// The thesis' 1 m window at 2.4 GHz.
    fn default() -> Self {
        FitOptions {
            window_m: 1.0,
            wavelength_m: units::default_wavelength(),
        }
    }
}

impl FitOptions {
    fn check(&self, source: &str) -> Result<(), TraceError> {
        let bad = |name, value, expected| TraceError::BadOption {
            source_name: source.to_string(),
            name,
            value,
            expected,
        };
        let positive = |v: f64| v > 0.0 && v.is_finite();
        if !positive(self.window_m) {
            return Err(bad("window_m", self.window_m, "a finite width > 0 m"));
        }
        if !positive(self.wavelength_m) {
            return Err(bad(
                "wavelength_m",
                self.wavelength_m,
                "a finite wavelength > 0 m",
            ));
        }
        Ok(())
    }
}

/// Something that makes a fit less meaningful than its numbers look.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FitWarning {
    /// The window holds fewer than [`FEW_WINDOW_SAMPLES`] samples on average.
    FewSamplesPerWindow {
        /// The mean number of samples per window.
        per_window: f64,
    },
    /// The samples are farther apart than [`MAX_SPACING_WAVELENGTHS`] wavelengths.
    SparseSamples {
        /// The mean distance between driving samples, m.
        mean_spacing_m: f64,
        /// The wavelength, m.
        wavelength_m: f64,
    },
    /// `m` lies outside [`Nakagami::MIN_M`, `Nakagami::MAX_M`], the fading camp's models
    /// take.
    OutsideNakagami {
        /// The fitted `m`.
        m: f64,
    },
}

impl FitWarning {
    fn all(m: f64, per_window: f64, mean_spacing_m: f64, wavelength_m: f64) -> Vec<Self> {
        let mut warnings = Vec::new();
        if per_window < FEW_WINDOW_SAMPLES {
            warnings.push(FitWarning::FewSamplesPerWindow { per_window });
        }
        if mean_spacing_m > MAX_SPACING_WAVELENGTHS * wavelength_m {
            warnings.push(FitWarning::SparseSamples {
                mean_spacing_m,
                wavelength_m,
            });
        }
        if !(Nakagami::MIN_M..=Nakagami::MAX_M).contains(&m) {
            warnings.push(FitWarning::OutsideNakagami { m });
        }
        warnings
    }
}

impl std::fmt::Display for FitWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FitWarning::FewSamplesPerWindow { per_window } => write!(
                f,
                "the moving-average window holds {per_window:.1} samples on average (fewer than \
                 {FEW_WINDOW_SAMPLES}): subtracting its mean removes about 1/{per_window:.0} of \
                 the fading with the trend, which biases m; a wider window holds more"
            ),
            FitWarning::SparseSamples {
                mean_spacing_m,
                wavelength_m,
            } => write!(
                f,
                "the driving samples are {mean_spacing_m:.4} m apart on average, more than \
                 lambda/4 = {:.4} m (lambda = {wavelength_m:.4} m): fading varies over \
                 lambda/2, so samples must be well under lambda/2 apart (e.g. lambda/12) for \
                 the fit to resolve it",
                MAX_SPACING_WAVELENGTHS * wavelength_m
            ),
            FitWarning::OutsideNakagami { m } => write!(
                f,
                "m = {m:.3} lies outside [{}, {}], the Nakagami fading camp's models take: \
                 check the window and the sample spacing",
                Nakagami::MIN_M,
                Nakagami::MAX_M
            ),
        }
    }
}

/// The fit of a trace (one row of Table 3.3).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TraceFit {
    /// Driving samples with an RSS that entered the fit.
    pub samples: usize,
    /// Rows without an RSS (lost packets).
    pub lost_packets: usize,
    /// Nakagami `m` of the driving deviations from the moving average.
    pub m: f64,
    /// The mean power of the fading relative to the local mean, dB: the mean of the linear
    /// deviations `10^(d/10)` from the moving average of the RSS in dB. Since the average is
    /// taken in dB, this sits above 0 dB by the fading's Jensen gap (about 2.5 dB for
    /// Rayleigh fading, less for larger m); it is the fitted Nakagami's Omega.
    pub omega_db: f64,
    /// Kolmogorov-Smirnov distance between the deviations and the fitted Nakagami CDF.
    pub ks_distance: f64,
    /// The KS distance rejected at the 1 % level for this many samples.
    pub ks_critical_1_percent: f64,
    /// `P(D > ks_distance)` if the deviations were Nakagami with known parameters.
    pub ks_p_value: f64,
    /// The mean number of driving samples within the moving-average window.
    pub samples_per_window: f64,
    /// The mean distance between driving samples, m.
    pub mean_spacing_m: f64,
    /// What makes this fit less meaningful than it looks (empty for a sound fit).
    pub warnings: Vec<FitWarning>,
    /// Each standing-still segment.
    pub stops: Vec<StopFit>,
    /// `m` of all standing-still deviations pooled (each from its own segment's mean).
    pub m_total: Option<f64>,
}

/// The fit of one standing-still segment.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StopFit {
    /// Where the robot stood, m.
    pub position_m: f64,
    /// Samples with an RSS.
    pub samples: usize,
    /// Nakagami `m` of the deviations from the segment's mean (infinite without spread, shown
    /// as `null` in JSON; `NaN` below two samples).
    pub m: f64,
}

/// How to simulate a trace along a straight path over a field.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Path length, m.
    pub length_m: f64,
    /// Distance between samples while driving, m.
    pub spacing_m: f64,
    /// Driving speed, m/s (sets `time_s`; standing samples come at the same rate).
    pub speed_m_s: f64,
    /// RSS of a unit SNR: the receiver's noise floor, dBm.
    pub noise_floor_dbm: f64,
    /// Standard deviation of Gaussian measurement noise on each RSS reading, dB.
    pub measurement_noise_db: f64,
    /// Number of standing-still segments, spread evenly along the path.
    pub stops: usize,
    /// Samples recorded during each stop.
    pub stop_samples: usize,
    /// Readings below this RSS are lost packets (empty `rss_dbm`); `None` keeps every packet.
    pub detection_threshold_dbm: Option<f64>,
}

impl Simulation {
    fn describe(&self) -> String {
        format!(
            "simulated trace ({} m at {} m spacing)",
            self.length_m, self.spacing_m
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn parses_all_columns_and_lost_packets() {
        let text = "position_m,time_s,moving,rss_dbm\n0.0,0.0,1,-70.5\n0.1,0.5,1,\n0.1,1.0,0,-71\n";
        let trace = RssTrace::from_reader(text.as_bytes(), "t.csv").unwrap();
        assert_eq!(trace.samples.len(), 3);
        assert_eq!(trace.samples[1].rss_dbm, None);
        assert!(!trace.samples[2].moving);
        let mut out = Vec::new();
        trace.write_csv(&mut out).unwrap();
        let back = RssTrace::from_reader(out.as_slice(), "t.csv").unwrap();
        assert_eq!(back.samples, trace.samples);
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let bad = RssTrace::from_reader("position_m,rss_dbm\n0,-70\n1,abc\n".as_bytes(), "t.csv")
            .unwrap_err();
        assert_eq!(
            bad.to_string(),
            "t.csv:3: column `rss_dbm`: expected a finite number, got \"abc\""
        );
        let missing = RssTrace::from_reader("position,rss_dbm\n".as_bytes(), "t.csv").unwrap_err();
        assert!(
            missing.to_string().contains("no `position_m` column"),
            "{missing}"
        );
        let moving =
            RssTrace::from_reader("position_m,rss_dbm,moving\n0,-70,2\n".as_bytes(), "t.csv")
                .unwrap_err();
        assert!(
            moving.to_string().starts_with("t.csv:2: column `moving`"),
            "{moving}"
        );
        let ragged =
            RssTrace::from_reader("position_m,rss_dbm\n0,-70,5\n".as_bytes(), "t.csv").unwrap_err();
        assert!(
            ragged.to_string().starts_with("t.csv:2: malformed CSV row"),
            "{ragged}"
        );
        let few = RssTrace::from_reader("position_m,rss_dbm\n0,-70\n1,-72\n".as_bytes(), "t.csv")
            .unwrap();
        assert!(
            few.fit(&FitOptions::default())
                .unwrap_err()
                .to_string()
                .contains("2 driving samples")
        );
    }

    #[test]
    fn bad_options_are_refused_not_panicked_on() {
        let text: String = (0..20).map(|i| format!("{i},-{}\n", 60 + i % 7)).collect();
        let trace =
            RssTrace::from_reader(format!("position_m,rss_dbm\n{text}").as_bytes(), "t.csv")
                .unwrap();
        for window_m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let err = trace
                .fit(&FitOptions {
                    window_m,
                    ..FitOptions::default()
                })
                .unwrap_err();
            assert!(
                matches!(
                    err,
                    TraceError::BadOption {
                        name: "window_m",
                        ..
                    }
                ),
                "{err}"
            );
        }
        let err = trace
            .fit(&FitOptions {
                wavelength_m: 0.0,
                ..FitOptions::default()
            })
            .unwrap_err();
        assert!(matches!(
            err,
            TraceError::BadOption {
                name: "wavelength_m",
                ..
            }
        ));
        let field = crate::field::IidField::draw(
            crate::Nakagami::rayleigh(1.0).unwrap(),
            0.1,
            &mut rand_chacha::ChaCha8Rng::seed_from_u64(1),
        )
        .unwrap();
        let good = Simulation {
            length_m: 1.0,
            spacing_m: 0.1,
            speed_m_s: 0.1,
            noise_floor_dbm: -96.0,
            measurement_noise_db: 0.0,
            stops: 1,
            stop_samples: 3,
            detection_threshold_dbm: None,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        assert_eq!(
            RssTrace::simulate(&field, &good, &mut rng)
                .unwrap()
                .samples
                .len(),
            14
        );
        for bad in [
            Simulation {
                spacing_m: 0.0,
                ..good.clone()
            },
            Simulation {
                length_m: f64::INFINITY,
                ..good.clone()
            },
            Simulation {
                speed_m_s: -1.0,
                ..good.clone()
            },
            Simulation {
                measurement_noise_db: -0.5,
                ..good.clone()
            },
            Simulation {
                length_m: 1e12,
                spacing_m: 1e-3,
                ..good.clone()
            },
        ] {
            assert!(
                RssTrace::simulate(&field, &bad, &mut rng).is_err(),
                "{bad:?}"
            );
        }
    }

    /// A trace of `n` rows `spacing` m apart whose RSS cycles through a few dB.
    fn cycling(n: usize, spacing: f64) -> RssTrace {
        let text: String = (0..n)
            .map(|i| format!("{},-{}\n", i as f64 * spacing, 60 + (i * 7) % 11))
            .collect();
        RssTrace::from_reader(format!("position_m,rss_dbm\n{text}").as_bytes(), "t.csv").unwrap()
    }

    #[test]
    fn a_window_of_few_samples_is_refused_saying_how_many_it_holds() {
        // 0.02 m at lambda/12 held ~2 samples and the fit ran for minutes; 1e-308 for longer.
        let trace = cycling(2000, 0.0104);
        for window_m in [0.02, 1e-308, 0.09] {
            let err = trace
                .fit(&FitOptions {
                    window_m,
                    ..FitOptions::default()
                })
                .unwrap_err();
            let TraceError::WindowTooNarrow { per_window, .. } = err else {
                panic!("{err}");
            };
            assert!(per_window < MIN_WINDOW_SAMPLES, "{window_m}: {per_window}");
            assert!(
                err.to_string().contains("the fit needs at least 10"),
                "{err}"
            );
        }
        let fine = trace.fit(&FitOptions::default()).unwrap();
        assert!(fine.samples_per_window > FEW_WINDOW_SAMPLES && fine.warnings.is_empty());
    }

    #[test]
    fn sparse_samples_and_thin_windows_are_warned_about() {
        // 0.5 m apart at lambda = 0.125 m, with a window of 20 samples.
        let fit = cycling(500, 0.5)
            .fit(&FitOptions {
                window_m: 10.0,
                ..FitOptions::default()
            })
            .unwrap();
        assert!((fit.mean_spacing_m - 0.5).abs() < 1e-12);
        assert!(fit.warnings.contains(&FitWarning::SparseSamples {
            mean_spacing_m: fit.mean_spacing_m,
            wavelength_m: units::default_wavelength(),
        }));
        assert!(
            fit.warnings
                .iter()
                .any(|w| matches!(w, FitWarning::FewSamplesPerWindow { .. })),
            "{:?}",
            fit.warnings
        );
        // The same spacing is dense for a 10 m wavelength.
        let long_wave = cycling(500, 0.5)
            .fit(&FitOptions {
                window_m: 10.0,
                wavelength_m: 10.0,
            })
            .unwrap();
        assert!(
            !long_wave
                .warnings
                .iter()
                .any(|w| matches!(w, FitWarning::SparseSamples { .. }))
        );
    }

    #[test]
    fn a_trace_without_fading_is_refused() {
        let text: String = (0..100)
            .map(|i| {
                format!(
                    "{},{}\n",
                    f64::from(i) * 0.01,
                    -60.0 + 1e-9 * f64::from(i % 2)
                )
            })
            .collect();
        let trace =
            RssTrace::from_reader(format!("position_m,rss_dbm\n{text}").as_bytes(), "t.csv")
                .unwrap();
        let err = trace.fit(&FitOptions::default()).unwrap_err();
        assert!(matches!(err, TraceError::NoFading { .. }), "{err}");
    }

    #[test]
    fn columns_by_name_or_position_and_positions_from_time() {
        let text = "t,rssi,x\n0.0,-70,5\n0.5,-71,6\n1.0,,7\n";
        let by_name = Layout {
            position: Positions::Column("x".parse().unwrap()),
            rss: "rssi".parse().unwrap(),
            time: Some("t".parse().unwrap()),
            moving: None,
        };
        let by_index = Layout {
            position: Positions::Column("3".parse().unwrap()),
            rss: "2".parse().unwrap(),
            ..by_name.clone()
        };
        for layout in [&by_name, &by_index] {
            let trace = RssTrace::from_reader_with(text.as_bytes(), "log.csv", layout).unwrap();
            let positions: Vec<f64> = trace.samples.iter().map(|s| s.position_m).collect();
            assert_eq!(positions, [5.0, 6.0, 7.0]);
            assert_eq!(trace.samples[1].time_s, Some(0.5));
            assert_eq!(trace.samples[2].rss_dbm, None);
        }
        let from_time = Layout {
            position: Positions::FromTime { speed_m_s: 0.25 },
            ..by_name.clone()
        };
        let trace = RssTrace::from_reader_with(text.as_bytes(), "log.csv", &from_time).unwrap();
        let positions: Vec<f64> = trace.samples.iter().map(|s| s.position_m).collect();
        assert_eq!(positions, [0.0, 0.125, 0.25]);
        // A missing column is named as the layout gives it; a bad speed is refused.
        let missing = Layout {
            rss: "9".parse().unwrap(),
            ..by_name.clone()
        };
        let err = RssTrace::from_reader_with(text.as_bytes(), "log.csv", &missing).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("log.csv: the header has no column 9 (it has: t,rssi,x)"),
            "{err}"
        );
        let no_time = Layout {
            time: None,
            ..from_time.clone()
        };
        let err = RssTrace::from_reader_with(text.as_bytes(), "log.csv", &no_time).unwrap_err();
        assert!(err.to_string().contains("no `time_s` column"), "{err}");
        let still = Layout {
            position: Positions::FromTime { speed_m_s: 0.0 },
            ..by_name
        };
        assert!(RssTrace::from_reader_with(text.as_bytes(), "log.csv", &still).is_err());
        assert!("0".parse::<Column>().is_err() && "".parse::<Column>().is_err());
    }

    #[test]
    fn many_stops_cost_linear_time() {
        // A filter over every stop at every sample made 1e6 one-sample stops take minutes.
        let field = crate::field::IidField::draw(
            crate::Nakagami::rayleigh(1.0).unwrap(),
            0.01,
            &mut rand_chacha::ChaCha8Rng::seed_from_u64(1),
        )
        .unwrap();
        let sim = Simulation {
            length_m: 100.0,
            spacing_m: 0.01,
            speed_m_s: 0.1,
            noise_floor_dbm: -96.0,
            measurement_noise_db: 0.0,
            stops: 1_000_000,
            stop_samples: 1,
            detection_threshold_dbm: None,
        };
        let start = std::time::Instant::now();
        let trace =
            RssTrace::simulate(&field, &sim, &mut rand_chacha::ChaCha8Rng::seed_from_u64(2))
                .unwrap();
        assert_eq!(trace.samples.len(), 10_001 + 1_000_000);
        assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
    }

    #[test]
    fn moving_average_removes_a_linear_trend() {
        let sorted: Vec<(f64, f64)> = (0..1000)
            .map(|i| (f64::from(i) * 0.01, -50.0 - 3.0 * f64::from(i) * 0.01))
            .collect();
        // A window that no sample spacing divides, so rounding cannot make it lopsided.
        let (dev, per_window) = deviations_from_moving_average(&sorted, 0.995);
        // 99 or 100 samples in the middle, half as many at the ends.
        assert!((90.0..100.0).contains(&per_window), "{per_window}");
        // Away from the ends the centred window sees a symmetric slice of the line.
        assert!(dev[100..900].iter().all(|d| d.abs() < 1e-9));
    }
}

#[cfg(test)]
mod no_panic {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Any bytes at all: an `Ok` or a named error, never a panic; and a trace that parses
        /// either fits or says why not.
        #[test]
        fn any_input_is_answered_without_panic(text in "(position_m|rss_dbm|moving|time_s|[-0-9.e,]|\\n|nan|inf| ){0,200}") {
            if let Ok(trace) = RssTrace::from_reader(text.as_bytes(), "fuzz.csv") {
                let _ = trace.fit(&FitOptions::default());
            }
        }

        #[test]
        fn any_bytes_are_answered_without_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            let _ = RssTrace::from_reader(bytes.as_slice(), "fuzz.csv");
        }
    }
}
