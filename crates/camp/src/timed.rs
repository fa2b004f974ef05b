//! `camp timed`: time-triggered stopping (thesis chapter 4).

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::Result;
use camp_motion::timed::{
    ClosedLoop, LoopSettings, MAX_ESTIMATOR_WINDOW, PolicyComparison, StopBudget, THESIS_OMEGAS_DB,
    Table, TableResult,
};
use camp_radio::units;
use clap::{Args, Subcommand};

use crate::channel::{ChannelArgs, OmegaSweep, in_flags, omega_values};
use crate::length::CarrierArgs;
use crate::plot::{PALETTE, Panel, Series, Style, stacked};
use crate::{BadInput, MAX_DB, flags};
use camp_motion::limits::{
    MAX_DISTANCE_M, MAX_SIGMA2, MAX_SPEED, MAX_START_M, MAX_TABLE_SAMPLES, MAX_TAU_S,
};

/// The chapter 4 libraries' parameter names and the flags that set them; `pole` is the flag
/// the closed-loop pole came from.
fn names(pole: &'static str) -> [(&'static str, &'static str); 9] {
    [
        ("tau_d", "--tau-d"),
        ("sigma2", "--sigma2"),
        ("v_ref", "--v-ref"),
        ("v_d", "--v-d"),
        ("a", pole),
        ("M_E", "--estimator-window"),
        ("distance", "--distance"),
        ("start", "--start"),
        ("estimator_spacing", "(lambda/2)"),
    ]
}

/// Commands of chapter 4.
#[derive(Debug, Subcommand)]
pub enum TimedCommand {
    /// Stop-length policies: the optimal one (the quantized QCQP, solved as a second-order cone
    /// program) and the threshold one, against driving at constant speed (Figs 4.2, 4.3).
    Policy(PolicyArgs),
    /// The closed-loop trade-off of Table 4.1: RMS position error and throughput improvement
    /// over driving for closed-loop poles a, over 5 km runs, beside the open-loop row (4.2).
    Table(TableArgs),
    /// A step response (Fig 4.13): start behind the reference and record every cycle (CSV), with
    /// a plot of Delta(t) and of the SNR against the threshold (Fig 4.11).
    Step(StepArgs),
}

/// The loop's settings shared by `table` and `step`.
#[derive(Debug, Clone, Args)]
pub struct LoopArgs {
    /// Reference speed, m/s, below --v-d.
    #[arg(long, default_value_t = 0.1, value_parser = flags::above(0.0, MAX_SPEED))]
    pub v_ref: f64,
    /// Driving speed v_d, m/s, up to 100 (a run may take at most 5e6 field samples).
    #[arg(long, default_value_t = 0.2, value_parser = flags::above(0.0, MAX_SPEED))]
    pub v_d: f64,
    /// Estimator window M_E, samples (taken every half wavelength while driving), up to 10 000.
    #[arg(long, default_value_t = 100, value_parser = flags::count(1..=MAX_ESTIMATOR_WINDOW))]
    pub estimator_window: usize,
    /// Receiver detection threshold, dB of SNR (within +-300): weaker packets are lost
    /// (default: none lost).
    #[arg(long, allow_negative_numbers = true, value_parser = flags::real(-MAX_DB, MAX_DB))]
    pub detection_db: Option<f64>,
    /// Initial controller offset u[0], dB (within +-300).
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        value_parser = flags::real(-MAX_DB, MAX_DB)
    )]
    pub initial_offset_db: f64,
    /// Seed of the field.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub carrier: CarrierArgs,
}

impl LoopArgs {
    /// The closed loop with pole `a`, given by the flag `pole`.
    fn closed_loop(
        &self,
        tau_d: f64,
        sigma2: f64,
        a: f64,
        pole: &'static str,
    ) -> Result<ClosedLoop> {
        let settings = LoopSettings {
            v_ref: self.v_ref,
            v_drive: self.v_d,
            estimator_window: self.estimator_window,
            estimator_spacing: self.carrier.wavelength() / 2.0,
            detection_snr: self.detection_db.map(units::from_db),
            initial_offset_db: self.initial_offset_db,
        };
        StopBudget::new(tau_d, sigma2)
            .and_then(|budget| ClosedLoop::new(budget, a, &settings))
            .map_err(|e| in_flags(e.into(), &names(pole)))
    }
}

/// Arguments of `camp timed table`.
#[derive(Debug, Args)]
pub struct TableArgs {
    /// Closed-loop poles, comma-separated, each in (0, 1).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.99,0.95,0.9,0.8,0.5",
        value_parser = flags::open(0.0, 1.0)
    )]
    pub poles: Vec<f64>,
    /// Mean SNRs, dB (within +-300), comma-separated, instead of --omega-db
    /// [default: 0,3,6,10].
    #[arg(
        long,
        value_delimiter = ',',
        allow_negative_numbers = true,
        conflicts_with = "omega_db",
        value_parser = flags::real(-MAX_DB, MAX_DB)
    )]
    pub omegas_db: Vec<f64>,
    /// Length of each run, m, up to 1e5 (and at most 5e6 field samples in all runs, one per
    /// lambda/2 driven).
    #[arg(long, default_value_t = 5000.0, value_parser = flags::above(0.0, MAX_DISTANCE_M))]
    pub distance: f64,
    #[command(flatten)]
    pub channel: ChannelArgs,
    #[command(flatten)]
    pub run: LoopArgs,
    /// Drive time tau_d, s, up to 1e4.
    #[arg(long, default_value_t = 5.0, value_parser = flags::above(0.0, MAX_TAU_S))]
    pub tau_d: f64,
    /// Stop-length variance sigma^2, s^2, up to 1e8 (alpha = sigma^2 / tau_d^2 + 1).
    #[arg(long, default_value_t = 75.0, value_parser = flags::above(0.0, MAX_SIGMA2))]
    pub sigma2: f64,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

fn table(args: &TableArgs) -> Result<()> {
    let omegas = omega_values(&args.omegas_db, &args.channel, &THESIS_OMEGAS_DB);
    // Every pole's loop first, so that a bad one is refused before any run.
    let loops = args
        .poles
        .iter()
        .map(|&a| args.run.closed_loop(args.tau_d, args.sigma2, a, "--poles"))
        .collect::<Result<Vec<_>>>()?;
    let budget = budget(args.tau_d, args.sigma2)?;
    let channels = omegas
        .iter()
        .map(|&omega_db| {
            let channel = args.channel.at(omega_db);
            let fading = channel.fading()?;
            Ok((omega_db, fading, channel.utility(&fading)?))
        })
        .collect::<Result<Vec<_>>>()?;
    let experiment = Table {
        budget,
        loops,
        channels,
        distance_m: args.distance,
        seed: args.run.seed,
    };
    let samples = experiment.samples();
    if samples > MAX_TABLE_SAMPLES {
        return Err(BadInput(format!(
            "--distance {} m for {} poles x {} Omegas draws {samples:.3e} field samples (one every \
             lambda/2 = {:.4} m driven), more than {MAX_TABLE_SAMPLES:e}",
            args.distance,
            experiment.loops.len(),
            omegas.len(),
            args.run.carrier.wavelength() / 2.0
        ))
        .into());
    }
    let out = experiment
        .run()
        .map_err(|e| in_flags(e.into(), &names("--a")))?;
    if args.json {
        return crate::print_json(&out);
    }
    crate::emit(&table_text(args.distance, &omegas, &out))
}

/// What `camp timed table` prints of the table of `distance` m runs at mean SNRs `omegas`.
fn table_text(distance: f64, omegas: &[f64], out: &TableResult) -> String {
    let header: Vec<String> = omegas.iter().map(|o| format!("{o:>7} dB")).collect();
    let mut text = format!(
        "Table 4.1: {} m runs over independent Rayleigh samples\n{:>10}  {:>9}  {}\n",
        distance,
        "",
        "RMS error",
        header.join("")
    );
    let cells = |m: &BTreeMap<String, f64>| {
        omegas
            .iter()
            .map(|o| percent(m[&format!("{o}")]))
            .collect::<String>()
    };
    text += &format!(
        "{:>10}  {:>9}  {}\n",
        "(4.2)",
        "n/a",
        cells(&out.open_loop_improvement_percent)
    );
    for r in &out.rows {
        let note = if r.circle_criterion_holds {
            ""
        } else {
            "  (stability not guaranteed)"
        };
        text += &format!(
            "{:>10}  {:>7.2} m  {}{note}\n",
            format!("a = {}", r.a),
            r.rms_position_error_m,
            cells(&r.improvement_percent)
        );
    }
    text += &format!(
        "stability is guaranteed while the estimation error stays within Omega_bar = {:.1} dB\n",
        out.omega_bar_db
    );
    text
}

/// A gain in per cent for the table, `n/a` where it is not a number (no utility while driving).
fn percent(gain: f64) -> String {
    if gain.is_finite() {
        format!("{gain:>8.0} %")
    } else {
        format!("{:>10}", "n/a")
    }
}

/// Arguments of `camp timed step`.
#[derive(Debug, Args)]
pub struct StepArgs {
    /// Closed-loop pole a, in (0, 1).
    #[arg(long, default_value_t = 0.9, value_parser = flags::open(0.0, 1.0))]
    pub a: f64,
    /// Where the robot starts, m from its reference (negative: behind), within +-1e6.
    #[arg(
        long,
        default_value_t = -30.0,
        allow_negative_numbers = true,
        value_parser = flags::real(-MAX_START_M, MAX_START_M)
    )]
    pub start: f64,
    /// How far it drives, m, up to 1e5.
    #[arg(long, default_value_t = 300.0, value_parser = flags::above(0.0, MAX_DISTANCE_M))]
    pub distance: f64,
    /// Drive time tau_d, s, up to 1e4 (3 in Fig 4.13).
    #[arg(long, default_value_t = 3.0, value_parser = flags::above(0.0, MAX_TAU_S))]
    pub tau_d: f64,
    /// Stop-length variance, s^2, up to 1e8 (default keeps alpha = 4).
    #[arg(long, default_value_t = 27.0, value_parser = flags::above(0.0, MAX_SIGMA2))]
    pub sigma2: f64,
    #[command(flatten)]
    pub channel: ChannelArgs,
    #[command(flatten)]
    pub run: LoopArgs,
    /// Write the cycles as CSV here instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Plot Delta(t) and the SNR against the threshold (SVG, or PNG by the extension; repeat for more files).
    #[arg(long, value_name = "FILE")]
    pub plot: Vec<PathBuf>,
}

fn step(args: &StepArgs) -> Result<()> {
    let closed = args
        .run
        .closed_loop(args.tau_d, args.sigma2, args.a, "--a")?;
    let fading = args.channel.fading()?;
    let utility = args.channel.utility(&fading)?;
    let run = closed
        .run_seeded(
            fading,
            &utility,
            args.distance,
            args.start,
            true,
            args.run.seed,
        )
        .map_err(|e| in_flags(e.into(), &names("--a")))?;
    crate::write_output(args.output.as_deref(), &crate::csv_of(&run.trace)?)?;
    for path in &args.plot {
        let delta = run.trace.iter().map(|c| (c.time_s, c.delta_m)).collect();
        let snr = run.trace.iter().map(|c| (c.time_s, c.snr_db)).collect();
        let threshold = run
            .trace
            .iter()
            .map(|c| (c.time_s, c.threshold_db))
            .collect();
        let panels = [
            Panel {
                y_label: "tracking error Delta (m)".into(),
                series: vec![Series {
                    label: format!("a = {}", args.a),
                    points: delta,
                    color: PALETTE[1],
                    style: Style::Line,
                }],
            },
            Panel {
                y_label: "SNR (dB)".into(),
                series: vec![
                    Series {
                        label: "SNR at each stop".into(),
                        points: snr,
                        color: PALETTE[0],
                        style: Style::Markers,
                    },
                    Series {
                        label: "threshold".into(),
                        points: threshold,
                        color: PALETTE[2],
                        style: Style::Line,
                    },
                ],
            },
        ];
        stacked(
            path,
            "Step response of the tracking loop (cf. Figs 4.11, 4.13)",
            "time (s)",
            &panels,
        )?;
    }
    Ok(())
}

/// Arguments of `camp timed policy`.
#[derive(Debug, Args)]
pub struct PolicyArgs {
    #[command(flatten)]
    pub channel: ChannelArgs,
    /// Drive time tau_d between stops, s, up to 1e4.
    #[arg(
        long,
        default_value_t = 5.0,
        allow_negative_numbers = true,
        value_parser = flags::above(0.0, MAX_TAU_S)
    )]
    pub tau_d: f64,
    /// Largest stop-length variance sigma^2, s^2, up to 1e8.
    #[arg(
        long,
        default_value_t = 75.0,
        allow_negative_numbers = true,
        value_parser = flags::above(0.0, MAX_SIGMA2)
    )]
    pub sigma2: f64,
    #[command(flatten)]
    pub sweep: OmegaSweep,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Plot the policies' shapes (one Omega, Fig 4.2) or their throughput against Omega (a sweep,
    /// Fig 4.3), as SVG or PNG by the extension; repeat for more files.
    #[arg(long, value_name = "FILE")]
    pub plot: Vec<PathBuf>,
}

/// The stop budget, with errors in flags.
fn budget(tau_d: f64, sigma2: f64) -> Result<StopBudget> {
    StopBudget::new(tau_d, sigma2).map_err(|e| in_flags(e.into(), &names("--a")))
}

fn policy(args: &PolicyArgs) -> Result<()> {
    let budget = budget(args.tau_d, args.sigma2)?;
    let omegas = args.sweep.values(&args.channel);
    let rows = omegas
        .iter()
        .map(|&omega_db| {
            let channel = args.channel.at(omega_db);
            let fading = channel.fading()?;
            let utility = channel.utility(&fading)?;
            Ok(PolicyComparison::new(omega_db, &fading, &utility, &budget)?)
        })
        .collect::<Result<Vec<_>>>()?;
    for path in &args.plot {
        plot(path, args, &rows)?;
    }
    if args.json {
        return match rows.as_slice() {
            [one] => crate::print_json(one),
            _ => crate::print_json(&serde_json::json!({ "rows": rows })),
        };
    }
    let mut text = format!(
        "average {:?} (4.2), tau_d = {} s, sigma^2 = {} s^2\n Omega (dB)    driving  threshold   optimal (1 dB QCQP)   exact optimum\n",
        args.channel.utility, args.tau_d, args.sigma2
    );
    for r in &rows {
        let gain = |x: f64| format!("{x:>9.4} ({:>+5.0} %)", (x / r.driving - 1.0) * 100.0);
        text += &format!(
            "{:>11.1}  {:>9.4}  {}  {}  {}\n",
            r.omega_db,
            r.driving,
            gain(r.threshold),
            gain(r.optimal),
            gain(r.exact_optimum)
        );
    }
    crate::emit(&text)
}

fn plot(path: &std::path::Path, args: &PolicyArgs, rows: &[PolicyComparison]) -> Result<()> {
    if let [row] = rows {
        return plot_shapes(path, args.tau_d, row);
    }
    let line = |f: fn(&PolicyComparison) -> f64| {
        rows.iter().map(|r| (r.omega_db, f(r))).collect::<Vec<_>>()
    };
    let series = vec![
        Series {
            label: "optimal (1 dB QCQP)".into(),
            points: line(|r| r.optimal),
            color: PALETTE[0],
            style: Style::Line,
        },
        Series {
            label: "threshold".into(),
            points: line(|r| r.threshold),
            color: PALETTE[2],
            style: Style::Dashed,
        },
        Series {
            label: "driving".into(),
            points: line(|r| r.driving),
            color: PALETTE[3],
            style: Style::Dashed,
        },
    ];
    let panel = Panel {
        y_label: format!("average {:?}", args.channel.utility).to_lowercase(),
        series,
    };
    stacked(
        path,
        "Average throughput of the stop-length policies (cf. Fig 4.3)",
        "mean SNR Omega (dB)",
        &[panel],
    )
}

/// The stop-length policies at one mean SNR (Fig 4.2), beside the drive time `tau_d`.
fn plot_shapes(path: &std::path::Path, tau_d: f64, row: &PolicyComparison) -> Result<()> {
    let optimal = row
        .policy
        .iter()
        .map(|p| (p.snr_db, p.optimal_kkt_s))
        .collect();
    let threshold = row
        .policy
        .iter()
        .map(|p| (p.snr_db, p.threshold_s))
        .collect();
    let (lo, hi) = (
        row.policy.first().map_or(0.0, |p| p.snr_db),
        row.policy.last().map_or(1.0, |p| p.snr_db),
    );
    let series = vec![
        Series {
            label: "optimal (1 dB bins)".into(),
            points: optimal,
            color: PALETTE[0],
            style: Style::Line,
        },
        Series {
            label: "threshold".into(),
            points: threshold,
            color: PALETTE[1],
            style: Style::Dashed,
        },
        Series {
            label: "drive time tau_d".into(),
            points: vec![(lo, tau_d), (hi, tau_d)],
            color: PALETTE[3],
            style: Style::Dashed,
        },
    ];
    let panel = Panel {
        y_label: "stop length (s)".into(),
        series,
    };
    stacked(
        path,
        &format!(
            "Stop-length policies at Omega = {} dB (cf. Fig 4.2)",
            row.omega_db
        ),
        "SNR (dB)",
        &[panel],
    )
}

/// Runs a chapter 4 command.
pub fn run(command: &TimedCommand) -> Result<()> {
    match command {
        TimedCommand::Policy(args) => policy(args),
        TimedCommand::Table(args) => table(args),
        TimedCommand::Step(args) => step(args),
    }
}
