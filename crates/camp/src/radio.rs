//! `camp radio`: fit measured RSS traces (Table 3.3), simulate traces to fit, and look at the
//! link budgets of a scenario's links by radio.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use camp_radio::Nakagami;
use camp_radio::field::{DEFAULT_SCATTERERS, Fading, RadioMap};
use camp_radio::trace::{
    Column, FitOptions, Layout, Positions, RssTrace, Simulation, TraceError, TraceFit,
};
use clap::{Args, Subcommand, ValueEnum};

use crate::channel::in_flags;
use crate::length::{CarrierArgs, within};
use crate::{BadInput, MAX_DB, flags};
use camp_motion::limits::MAX_SPEED;
use camp_radio::limits::{
    MAX_LENGTH_M, MAX_PATH_LOSS_EXPONENT, MAX_ROWS, MAX_SCATTERERS, MAX_SPREAD_DB,
    MAX_WAVE_EVALUATIONS, MIN_DISTANCE_M, MIN_SPEED,
};
use camp_radio::units::Length;

/// Commands of the radio layer (thesis chapter 2).
#[derive(Debug, Subcommand)]
pub enum RadioCommand {
    /// Fit a measured RSS trace: Nakagami m of the fading while driving, its
    /// Kolmogorov-Smirnov distance, and m while standing still (Table 3.3).
    Fit(FitArgs),
    /// Simulate an RSS trace along a straight path over a static fading field, as CSV
    /// (`position_m,time_s,moving,rss_dbm`), e.g. to fit it back with `camp radio fit`.
    Field(FieldArgs),
    /// Every link's budget at one configuration of a scenario with a `[radio]` section: path
    /// loss, the walls it passes through, SNR and margin over the threshold, and whether the
    /// links open by radio connect the group.
    Margin(crate::margin::MarginArgs),
}

/// Arguments of `camp radio fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// The trace: CSV with a header `position_m,rss_dbm` and optionally `time_s` and `moving`
    /// (1 driving, 0 standing still); an empty `rss_dbm` is a lost packet. Other headers are
    /// named with the column flags.
    pub trace: PathBuf,
    /// Width of the moving average subtracted to remove path loss and shadowing, metres
    /// (or wavelengths, e.g. `8lambda`); it must hold at least 10 driving samples on average.
    #[arg(
        long,
        default_value = "1.0",
        value_name = "LENGTH",
        allow_negative_numbers = true
    )]
    pub window: Length,
    /// The column of positions, m: its header, or its place counting from 1
    /// [default: position_m].
    #[arg(long, value_name = "COLUMN", conflicts_with = "speed")]
    pub position_col: Option<Column>,
    /// The column of RSS readings, dBm: its header, or its place from 1 [default: rss_dbm].
    #[arg(long, value_name = "COLUMN")]
    pub rss_col: Option<Column>,
    /// The column of times, s: its header, or its place from 1 [default: time_s, if present].
    #[arg(long, value_name = "COLUMN")]
    pub time_col: Option<Column>,
    /// The column saying whether the robot drove (1) or stood (0) [default: moving, if
    /// present; without one every row is driving].
    #[arg(long, value_name = "COLUMN")]
    pub moving_col: Option<Column>,
    /// A time-stamped log without positions: the robot drove at this constant speed, m/s (up
    /// to 100), so each position is the speed times the time column's value.
    #[arg(long, value_parser = flags::above(0.0, MAX_SPEED))]
    pub speed: Option<f64>,
    #[command(flatten)]
    pub carrier: CarrierArgs,
    /// Print the fit as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

impl FitArgs {
    /// Which columns hold what.
    fn layout(&self) -> Layout {
        let default = Layout::default();
        Layout {
            position: match (self.speed, &self.position_col) {
                (Some(speed_m_s), _) => Positions::FromTime { speed_m_s },
                (None, Some(column)) => Positions::Column(column.clone()),
                (None, None) => default.position,
            },
            rss: self.rss_col.clone().unwrap_or(default.rss),
            time: self.time_col.clone(),
            moving: self.moving_col.clone(),
        }
    }
}

/// The kind of small-scale fading of a simulated trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FadingKind {
    /// Independent Nakagami-m samples, one per `--spacing` (sparse sampling).
    Iid,
    /// Correlated Rayleigh fading by the Zheng-Xiao sum of sinusoids (m = 1).
    Sos,
    /// Correlated Nakagami-m fading: the sum of sinusoids mapped to Nakagami-m.
    Nakagami,
}

/// Arguments of `camp radio field`.
#[derive(Debug, Clone, Args)]
pub struct FieldArgs {
    /// The small-scale fading.
    #[arg(long, value_enum, default_value_t = FadingKind::Nakagami)]
    pub kind: FadingKind,
    /// Nakagami m of the fading, 0.5 to 100 (1 is Rayleigh; `sos` is always 1).
    #[arg(
        long,
        default_value_t = 1.0,
        value_parser = flags::real(Nakagami::MIN_M, Nakagami::MAX_M)
    )]
    pub m: f64,
    /// Mean SNR at the start of the path, dB (within +-300).
    #[arg(
        long,
        default_value_t = 10.0,
        allow_negative_numbers = true,
        value_parser = flags::real(-MAX_DB, MAX_DB)
    )]
    pub omega_db: f64,
    /// Path length, metres or wavelengths, up to 1e6 m (and at most 1e6 rows in all, 1e8
    /// rows times scatterers).
    #[arg(
        long,
        default_value = "100",
        value_name = "LENGTH",
        allow_negative_numbers = true
    )]
    pub length: Length,
    /// Distance between samples, metres or wavelengths.
    #[arg(
        long,
        default_value = "lambda/12",
        value_name = "LENGTH",
        allow_negative_numbers = true
    )]
    pub spacing: Length,
    /// Seed of the random field and noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Add log-distance path loss: the robot drives straight away from the base station.
    #[arg(long)]
    pub path_loss: bool,
    /// Path-loss exponent n, 0 to 10 (with --path-loss) [default: 3].
    #[arg(
        long,
        requires = "path_loss",
        value_parser = flags::real(0.0, MAX_PATH_LOSS_EXPONENT)
    )]
    pub path_loss_exponent: Option<f64>,
    /// Distance from the base station at the start of the path, metres or wavelengths, 1 mm
    /// to 1e6 m (with --path-loss) [default: 5].
    #[arg(
        long,
        value_name = "LENGTH",
        allow_negative_numbers = true,
        requires = "path_loss"
    )]
    pub start_distance: Option<Length>,
    /// Standard deviation of lognormal shadowing, dB, 0 to 50 (0: none).
    #[arg(long, default_value_t = 0.0, value_parser = flags::real(0.0, MAX_SPREAD_DB))]
    pub shadowing_db: f64,
    /// Distance over which the shadowing decorrelates (to 1/e), metres or wavelengths, 1 mm
    /// to 1e6 m (with --shadowing-db) [default: 2].
    #[arg(
        long,
        value_name = "LENGTH",
        allow_negative_numbers = true,
        requires = "shadowing_db"
    )]
    pub shadowing_decorrelation: Option<Length>,
    /// Number of stops spread along the path, where the robot stands still.
    #[arg(long, default_value_t = 0, value_parser = flags::count(0..=1_000_000))]
    pub stops: usize,
    /// Samples recorded during each stop (with --stops) [default: 500].
    #[arg(long, requires = "stops", value_parser = flags::count(1..=10_000_000))]
    pub stop_samples: Option<usize>,
    /// Standard deviation of Gaussian noise on each RSS reading, dB, 0 to 50.
    #[arg(long, default_value_t = 0.0, value_parser = flags::real(0.0, MAX_SPREAD_DB))]
    pub measurement_noise_db: f64,
    /// Driving speed, m/s, 1e-6 to 100 (sets `time_s`; stops sample at the same rate).
    #[arg(long, default_value_t = 0.125, value_parser = flags::real(MIN_SPEED, MAX_SPEED))]
    pub speed: f64,
    /// Receiver noise floor, dBm (within +-300): the RSS of a unit SNR (Tmote Sky: -96).
    #[arg(
        long,
        default_value_t = -96.0,
        allow_negative_numbers = true,
        value_parser = flags::real(-MAX_DB, MAX_DB)
    )]
    pub noise_floor_dbm: f64,
    /// Readings below this RSS are lost packets, dBm (within +-300; default: none is lost).
    #[arg(long, allow_negative_numbers = true, value_parser = flags::real(-MAX_DB, MAX_DB))]
    pub detection_threshold_dbm: Option<f64>,
    /// Number of scatterers of the sum of sinusoids, 1 to 100 000 (not with --kind iid)
    /// [default: 100].
    #[arg(long, value_parser = flags::count(1..=MAX_SCATTERERS))]
    pub scatterers: Option<usize>,
    #[command(flatten)]
    pub carrier: CarrierArgs,
    /// Write the CSV here instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Runs a radio command.
pub fn run(command: &RadioCommand) -> Result<()> {
    match command {
        RadioCommand::Fit(args) => fit(args),
        RadioCommand::Field(args) => field(args),
        RadioCommand::Margin(args) => crate::margin::run(args),
    }
}

fn fit(args: &FitArgs) -> Result<()> {
    let wavelength_m = args.carrier.wavelength();
    let window_m = within(args.window, "window", wavelength_m, 0.0, MAX_LENGTH_M)?;
    let trace = RssTrace::read_csv_with(&args.trace, &args.layout())?;
    let fit = trace
        .fit(&FitOptions {
            window_m,
            wavelength_m,
        })
        .map_err(|e| -> anyhow::Error {
            match e {
                TraceError::WindowTooNarrow { .. } => BadInput(format!("--window: {e}")).into(),
                other => other.into(),
            }
        })?;
    for warning in &fit.warnings {
        crate::note(&format!("warning: {}: {warning}\n", trace.source));
    }
    if args.json {
        crate::print_json(&fit)
    } else {
        print_fit(&trace.source, &fit)
    }
}

/// The fit as a short table, in the layout of Table 3.3.
pub fn print_fit(source: &str, fit: &TraceFit) -> Result<()> {
    let m = |m: f64| {
        if m.is_finite() {
            format!("{m:.3}")
        } else {
            "inf".to_string()
        }
    };
    let mut text = format!(
        "{source}: {} driving samples {:.4} m apart, {:.0} per moving-average window, {} lost packets\n\
         driving         m = {}   KS D = {:.4}  (1 % limit {:.4}, p = {:.3})\n\
         \x20               Omega = {:+.2} dB: the fading's mean power over the local mean of the RSS in dB\n",
        fit.samples,
        fit.mean_spacing_m,
        fit.samples_per_window,
        fit.lost_packets,
        m(fit.m),
        fit.ks_distance,
        fit.ks_critical_1_percent,
        fit.ks_p_value,
        fit.omega_db
    );
    if let Some(total) = fit.m_total {
        let stops: Vec<String> = fit.stops.iter().map(|s| m(s.m)).collect();
        text += &format!(
            "standing still  m = {}   m_total = {}\n",
            stops.join("  "),
            m(total)
        );
    }
    crate::emit(&text)
}

fn field(args: &FieldArgs) -> Result<()> {
    let trace = simulate(args)?;
    let write = |out: &mut dyn Write| trace.write_csv(out);
    match &args.output {
        Some(path) => {
            let file = std::fs::File::create(path)
                .map_err(|e| BadInput(format!("{}: cannot create: {e}", path.display())))?;
            write(&mut std::io::BufWriter::new(file))
                .with_context(|| format!("writing {}", path.display()))?;
        }
        None => write(&mut std::io::stdout().lock()).context("writing the trace to stdout")?,
    }
    Ok(())
}

/// The library's names of the simulation's parameters and the flags that set them.
const FIELD_NAMES: [(&str, &str); 10] = [
    ("m", "--m"),
    ("omega", "--omega-db"),
    ("length_m", "--length"),
    ("spacing_m", "--spacing"),
    ("speed_m_s", "--speed"),
    ("noise_floor_dbm", "--noise-floor-dbm"),
    ("measurement_noise_db", "--measurement-noise-db"),
    ("path_loss_exponent", "--path-loss-exponent"),
    ("shadowing_sigma_db", "--shadowing-db"),
    ("shadowing_decorrelation_m", "--shadowing-decorrelation"),
];

/// The lengths of `radio field`, m: path, spacing, start distance, shadowing decorrelation.
struct FieldLengths {
    path: f64,
    spacing: f64,
    start: f64,
    decorrelation: f64,
}

impl FieldArgs {
    /// The lengths, each checked against its flag's range.
    fn lengths(&self, lambda: f64) -> Result<FieldLengths> {
        let metres = |flag: &str, length: Length| within(length, flag, lambda, 0.0, MAX_LENGTH_M);
        let distance = |flag: &str, length: Option<Length>, default: f64| {
            within(
                length.unwrap_or(Length::Metres(default)),
                flag,
                lambda,
                MIN_DISTANCE_M,
                MAX_LENGTH_M,
            )
        };
        Ok(FieldLengths {
            path: metres("length", self.length)?,
            spacing: metres("spacing", self.spacing)?,
            start: distance("start-distance", self.start_distance, 5.0)?,
            decorrelation: distance("shadowing-decorrelation", self.shadowing_decorrelation, 2.0)?,
        })
    }

    /// Refuses flags that contradict the kind, and traces too large to draw in seconds.
    fn check_size(&self, lengths: &FieldLengths) -> Result<(), BadInput> {
        if self.kind == FadingKind::Sos && self.m != 1.0 {
            return Err(BadInput(format!(
                "--kind sos is Rayleigh fading (m = 1), got --m {}; use --kind nakagami for Nakagami-m",
                self.m
            )));
        }
        if self.kind == FadingKind::Iid && self.scatterers.is_some() {
            return Err(BadInput(
                "--scatterers sets the sum of sinusoids; --kind iid draws independent samples without one".into(),
            ));
        }
        let stop_samples = self.stop_samples.unwrap_or(500) as f64;
        let rows = lengths.path / lengths.spacing + self.stops as f64 * stop_samples;
        if rows > MAX_ROWS {
            return Err(BadInput(format!(
                "--length {} m at --spacing {} m with {} stops of {stop_samples} samples makes {rows:.3e} rows, more than {MAX_ROWS:e}",
                lengths.path, lengths.spacing, self.stops
            )));
        }
        let waves = rows * self.scatterers() as f64;
        if self.kind != FadingKind::Iid && waves > MAX_WAVE_EVALUATIONS {
            return Err(BadInput(format!(
                "{rows:.3e} rows of --scatterers {} make {waves:.3e} wave evaluations, more than {MAX_WAVE_EVALUATIONS:e}",
                self.scatterers()
            )));
        }
        Ok(())
    }

    fn scatterers(&self) -> usize {
        self.scatterers.unwrap_or(DEFAULT_SCATTERERS)
    }
}

/// Draws the field that `args` describe and records a trace over it.
pub fn simulate(args: &FieldArgs) -> Result<RssTrace> {
    draw(args).map_err(|e| in_flags(e, &FIELD_NAMES))
}

fn draw(args: &FieldArgs) -> Result<RssTrace> {
    let lambda = args.carrier.wavelength();
    let lengths = args.lengths(lambda)?;
    args.check_size(&lengths)?;
    let map = RadioMap {
        fading: match args.kind {
            FadingKind::Iid => Fading::Iid,
            FadingKind::Sos => Fading::SumOfSinusoids,
            FadingKind::Nakagami => Fading::Nakagami,
        },
        m: args.m,
        omega_db: args.omega_db,
        wavelength_m: lambda,
        spacing_m: lengths.spacing,
        scatterers: args.scatterers(),
        path_loss_exponent: args
            .path_loss
            .then(|| args.path_loss_exponent.unwrap_or(3.0)),
        start_distance_m: lengths.start,
        shadowing_db: args.shadowing_db,
        shadowing_decorrelation_m: lengths.decorrelation,
        noise_floor_dbm: args.noise_floor_dbm,
    };
    let sim = Simulation {
        length_m: lengths.path,
        spacing_m: lengths.spacing,
        speed_m_s: args.speed,
        noise_floor_dbm: args.noise_floor_dbm,
        measurement_noise_db: args.measurement_noise_db,
        stops: args.stops,
        stop_samples: args.stop_samples.unwrap_or(500),
        detection_threshold_dbm: args.detection_threshold_dbm,
    };
    Ok(RssTrace::record(&map, &sim, args.seed)?)
}
