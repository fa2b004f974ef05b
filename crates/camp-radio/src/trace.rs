//! RSS traces: reading and writing them, simulating them over a field, and fitting them as in
//! the thesis' model validation (L800-826, Table 3.3).
//!
//! A trace is a CSV file with the header `position_m,rss_dbm` and optionally `time_s` and
//! `moving` (1 while driving, 0 while standing still); a lost packet is a row with an empty
//! `rss_dbm`. The fit isolates multipath fading from path loss and shadowing by subtracting a
//! moving average of the RSS in dB over a window of positions (1 m by default), estimates the
//! Nakagami `m` of the remaining deviations (2.6), measures the Kolmogorov-Smirnov distance to
//! the fitted CDF, and estimates `m` for each standing-still segment and for all of them pooled
//! (`m_total`): large `m` when standing still means the fading is static.

use std::io::{Read, Write};
use std::path::Path;

use rand::Rng;
use rand_distr::{Distribution, Normal};
use thiserror::Error;

use crate::error::RadioError;
use crate::field::Field;
use crate::special::gamma_p;
use crate::{stats, units};

/// The fewest driving samples with an RSS that a fit accepts.
pub const MIN_DRIVING_SAMPLES: usize = 10;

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
    #[error(
        "{source_name}: the header has no `{column}` column (it has: {found}); a trace needs `position_m,rss_dbm`"
    )]
    MissingColumn {
        /// The file.
        source_name: String,
        /// The missing column.
        column: &'static str,
        /// The columns the header has.
        found: String,
    },
    /// A cell does not hold what its column needs.
    #[error("{source_name}:{line}: column `{column}`: {problem}, got {value:?}")]
    BadCell {
        /// The file.
        source_name: String,
        /// The line of the file (the header is line 1).
        line: u64,
        /// The column.
        column: &'static str,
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
    /// A fit option is out of range.
    #[error(
        "{source_name}: cannot fit with a moving-average window of {window_m} m; it must be positive"
    )]
    BadWindow {
        /// The file.
        source_name: String,
        /// The window given.
        window_m: f64,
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
}

impl RssTrace {
    /// Reads a trace from a CSV file.
    pub fn read_csv(path: &Path) -> Result<Self, TraceError> {
        let name = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|error| TraceError::Io {
            source_name: name.clone(),
            error,
        })?;
        RssTrace::from_reader(file, &name)
    }

    /// Reads a trace from CSV text; `source_name` names it in errors.
    pub fn from_reader(reader: impl Read, source_name: &str) -> Result<Self, TraceError> {
        let source = source_name.to_string();
        let mut csv = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(reader);
        let header = csv
            .headers()
            .map_err(|error| csv_error(&source, error))?
            .clone();
        let find = |name: &str| header.iter().position(|h| h == name);
        let missing = |column| TraceError::MissingColumn {
            source_name: source.clone(),
            column,
            found: header.iter().collect::<Vec<_>>().join(","),
        };
        let position = find("position_m").ok_or_else(|| missing("position_m"))?;
        let rss = find("rss_dbm").ok_or_else(|| missing("rss_dbm"))?;
        let (time, moving) = (find("time_s"), find("moving"));
        let mut samples = Vec::new();
        for record in csv.records() {
            let record = record.map_err(|error| csv_error(&source, error))?;
            let line = record.position().map_or(0, |p| p.line());
            let cell = |index: usize| record.get(index).unwrap_or("");
            let bad = |column, problem, value: &str| TraceError::BadCell {
                source_name: source.clone(),
                line,
                column,
                value: value.to_string(),
                problem,
            };
            let number = |index: usize, column| -> Result<Option<f64>, TraceError> {
                let text = cell(index);
                if text.is_empty() {
                    return Ok(None);
                }
                match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(Some(v)),
                    _ => Err(bad(column, "expected a finite number", text)),
                }
            };
            let position_m = number(position, "position_m")?
                .ok_or_else(|| bad("position_m", "expected a position in metres", ""))?;
            let time_s = time.map(|t| number(t, "time_s")).transpose()?.flatten();
            let moving = match moving.map(cell) {
                None => true,
                Some("1" | "true") => true,
                Some("0" | "false") => false,
                Some(other) => {
                    return Err(bad("moving", "expected 1 (driving) or 0 (standing)", other));
                }
            };
            samples.push(RssSample {
                position_m,
                time_s,
                moving,
                rss_dbm: number(rss, "rss_dbm")?,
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
        if options.window_m.is_nan() || options.window_m <= 0.0 {
            return Err(TraceError::BadWindow {
                source_name: self.source.clone(),
                window_m: options.window_m,
            });
        }
        let mut driving: Vec<(f64, f64)> = self
            .samples
            .iter()
            .filter(|s| s.moving)
            .filter_map(|s| s.rss_dbm.map(|r| (s.position_m, r)))
            .collect();
        driving.sort_by(|a, b| a.0.total_cmp(&b.0));
        let deviations = deviations_from_moving_average(&driving, options.window_m);
        let ratios: Vec<f64> = deviations.iter().map(|&d| units::from_db(d)).collect();
        let too_few = || TraceError::TooFewSamples {
            source_name: self.source.clone(),
            needed: MIN_DRIVING_SAMPLES,
            found: ratios.len(),
        };
        if ratios.len() < MIN_DRIVING_SAMPLES {
            return Err(too_few());
        }
        // The raw moment estimate (2.6), even outside the model's range of m: it is a
        // measurement, and the KS distance says how well a Gamma law of that shape fits.
        let m = stats::moment_m(&ratios);
        let omega = ratios.iter().sum::<f64>() / ratios.len() as f64;
        if !(m.is_finite() && m > 0.0) {
            return Err(too_few());
        }
        let ks_distance = stats::ks_distance(&ratios, |g| gamma_p(m, m * g / omega));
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
        for i in 0..count {
            let position = i as f64 * sim.spacing_m;
            measure(position, true, time, rng);
            time += dt;
            for _ in stop_at.iter().filter(|&&s| s == i) {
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
/// samples sorted by position (two pointers: linear time).
fn deviations_from_moving_average(sorted: &[(f64, f64)], window: f64) -> Vec<f64> {
    let (mut lo, mut hi, mut sum) = (0, 0, 0.0);
    sorted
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
            rss - sum / (hi - lo) as f64
        })
        .collect()
}

/// How to fit a trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Width of the moving-average window that removes path loss and shadowing, m (1 m in the
    /// thesis, chosen so that both are about constant inside it).
    pub window_m: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions { window_m: 1.0 }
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
    /// Mean of the linear deviations, dB (near 0; above it by the Jensen gap of the fading).
    pub omega_db: f64,
    /// Kolmogorov-Smirnov distance between the deviations and the fitted Nakagami CDF.
    pub ks_distance: f64,
    /// The KS distance rejected at the 1 % level for this many samples.
    pub ks_critical_1_percent: f64,
    /// `P(D > ks_distance)` if the deviations were Nakagami with known parameters.
    pub ks_p_value: f64,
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
        for window_m in [0.0, -1.0, f64::NAN] {
            let err = trace.fit(&FitOptions { window_m }).unwrap_err();
            assert!(matches!(err, TraceError::BadWindow { .. }), "{err}");
        }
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

    #[test]
    fn moving_average_removes_a_linear_trend() {
        let sorted: Vec<(f64, f64)> = (0..1000)
            .map(|i| (f64::from(i) * 0.01, -50.0 - 3.0 * f64::from(i) * 0.01))
            .collect();
        // A window that no sample spacing divides, so rounding cannot make it lopsided.
        let dev = deviations_from_moving_average(&sorted, 0.995);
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
