//! `camp stopping`: channel-triggered stopping under a hard tracking bound (thesis chapter 3).

use std::path::PathBuf;

use anyhow::{Context, Result};
use camp_motion::stopping::{
    Case, Curve, CurveRow, DENSE_SAMPLE_COST, DenseAnalysis, DenseField, MonteCarlo, Scenario,
    Step, THESIS_BOUNDS, ThresholdCurve,
};
use camp_radio::utility::LinkUtility;
use camp_radio::{SnrDistribution, units};
use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;

use crate::channel::{ChannelArgs, OmegaSweep, in_flags};
use crate::length::{CarrierArgs, within};
use crate::plot::{INK, PALETTE, Panel, Series, Style, stacked};
use crate::{BadInput, flags};
use camp_motion::limits::{MAX_LENGTH_M, MAX_SIMULATION_COST, MAX_SPEED, MAX_TRAJECTORY_SAMPLES};
use camp_radio::units::Length;

/// The chapter 3 libraries' parameter names and the flags that set them; `bound` is the flag
/// the tracking bound came from.
fn names(bound: &'static str) -> [(&'static str, &'static str); 9] {
    [
        ("delta_max", bound),
        ("delta", "--delta"),
        ("dense_spacing", "--delta"),
        ("v_ref", "--v-ref"),
        ("v_max", "--v-max"),
        ("m", "--m"),
        ("wavelength", "--wavelength"),
        ("trials", "--trials"),
        ("samples_per_trial", "--samples"),
    ]
}

/// Commands of chapter 3.
#[derive(Debug, Subcommand)]
pub enum StoppingCommand {
    /// Stop thresholds gamma_bar(N) of the partially informed strategy, cases 1A and 1B
    /// (Figs 3.3, 3.5).
    Thresholds(ThresholdsArgs),
    /// Expected utility against the tracking bound for the five cases, analytic and simulated
    /// (Figs 3.10, 3.11).
    Curve(CurveArgs),
    /// One simulated trajectory (Fig 3.9): every decision as CSV, and a plot of Delta(t) and
    /// the SNR.
    Simulate(SimulateArgs),
    /// The SNR distribution each case produces (Figs 3.7, 3.8): densities as CSV and a plot.
    Pdf(PdfArgs),
}

/// The tracking window on the command line.
#[derive(Debug, Clone, Args)]
pub struct WindowArgs {
    /// Tracking bound Delta_max, metres or wavelengths (`lambda`, `4lambda`), up to 1 km; the
    /// horizon N_max it makes must stay within 10 000 (240 for the dense cases 1B, 2B)
    /// [default: lambda].
    #[arg(long, value_name = "LENGTH", allow_negative_numbers = true)]
    pub delta_max: Option<Length>,
    /// Sample spacing, metres or wavelengths, up to 1 km; default lambda/2 for sparse cases
    /// (0, 1A, 2A) and lambda/12 for dense ones (1B, 2B).
    #[arg(long, value_name = "LENGTH", allow_negative_numbers = true)]
    pub delta: Option<Length>,
    /// Reference speed v_ref, m/s: above 0 and below --v-max.
    #[arg(long, default_value_t = 0.2, value_parser = flags::above(0.0, MAX_SPEED))]
    pub v_ref: f64,
    /// Top speed v_max, m/s, up to 100.
    #[arg(long, default_value_t = 1.0, value_parser = flags::above(0.0, MAX_SPEED))]
    pub v_max: f64,
    #[command(flatten)]
    pub carrier: CarrierArgs,
}

/// The correlated field the dense cases are simulated over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DenseFieldArg {
    /// The Zheng-Xiao sum of sinusoids: the physical field (J0^2 correlation at every lag).
    Sos,
    /// The exponentially correlated Markov chain the analysis assumes.
    Markov,
}

/// How case 1B is analysed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DenseAnalysisArg {
    /// The thesis' chain of pairwise conditional probabilities (3.6).
    Thesis,
    /// Exact for the exponentially correlated chain.
    Exact,
}

impl WindowArgs {
    /// The tracking bound of `--delta-max`, m.
    fn delta_max(&self) -> Result<f64> {
        let bound = self.delta_max.unwrap_or(Length::Wavelengths(1.0));
        Ok(within(
            bound,
            "delta-max",
            self.carrier.wavelength(),
            0.0,
            MAX_LENGTH_M,
        )?)
    }

    /// The scenario for `case` with this window over `channel`'s fading, with the tracking
    /// bound of `--delta-max`, or `bound` (m) given by the flag `flag`.
    fn scenario(&self, case: Case, channel: &ChannelArgs) -> Result<Scenario> {
        let scenario = self.template(channel.fading()?, self.delta_max()?)?;
        scenario
            .validate(case)
            .map_err(|e| in_flags(e.into(), &names("--delta-max")))?;
        Ok(scenario)
    }

    /// The scenario of these flags over `fading` with the bound `delta_max` (m), unchecked:
    /// `--delta` sets the spacing of sparse and dense cases alike.
    fn template(&self, fading: camp_radio::Nakagami, delta_max: f64) -> Result<Scenario> {
        let lambda = self.carrier.wavelength();
        let mut scenario = Scenario::thesis(fading, lambda, delta_max);
        if let Some(delta) = self.delta {
            let spacing = within(delta, "delta", lambda, 0.0, MAX_LENGTH_M)?;
            scenario.dense_spacing = spacing;
            scenario.sparse_spacing = spacing;
        }
        scenario.v_ref = self.v_ref;
        scenario.v_max = self.v_max;
        Ok(scenario)
    }
}

/// Arguments of `camp stopping thresholds`.
#[derive(Debug, Args)]
pub struct ThresholdsArgs {
    /// Case 1A (independent samples) or 1B (correlated samples).
    #[arg(long, default_value = "1A", value_parser = parse_partial_case)]
    pub case: Case,
    #[command(flatten)]
    pub window: WindowArgs,
    #[command(flatten)]
    pub channel: ChannelArgs,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Plot gamma_bar(N) against N (SVG, or PNG by the extension; repeat for more files).
    #[arg(long, value_name = "FILE")]
    pub plot: Vec<PathBuf>,
}

fn parse_partial_case(text: &str) -> Result<Case, String> {
    match text.parse::<Case>()? {
        case @ (Case::PartialSparse | Case::PartialDense) => Ok(case),
        other => Err(format!("case {other} has no thresholds; use 1A or 1B")),
    }
}

#[derive(Debug, Serialize)]
struct ThresholdsOut {
    case: Case,
    utility: crate::channel::UtilityKind,
    #[serde(flatten)]
    curve: ThresholdCurve,
}

fn thresholds(args: &ThresholdsArgs) -> Result<()> {
    let scenario = args.window.scenario(args.case, &args.channel)?;
    let utility = args.channel.utility(&scenario.fading)?;
    let curve = scenario
        .threshold_curve(args.case, &utility)?
        .context("a partially informed case")?;
    let out = ThresholdsOut {
        case: args.case,
        utility: args.channel.utility,
        curve,
    };
    for path in &args.plot {
        let finite = out
            .curve
            .thresholds_db
            .iter()
            .enumerate()
            .filter(|(_, db)| db.is_finite());
        let points: Vec<(f64, f64)> = finite.map(|(n, &db)| ((n + 1) as f64, db)).collect();
        let series = vec![Series {
            label: format!("case {}", out.case),
            points,
            color: PALETTE[0],
            style: Style::Markers,
        }];
        let panel = Panel {
            y_label: "stop threshold gamma_bar(N) (dB)".into(),
            series,
        };
        stacked(
            path,
            "Stop thresholds (cf. Figs 3.3, 3.5)",
            "samples ahead N",
            &[panel],
        )?;
    }
    if args.json {
        return crate::print_json(&out);
    }
    let mut text = format!(
        "case {}, {:?}, Delta_max = {:.4} m, delta = {:.4} m (lambda = {:.4} m), \
         v_ref = {} m/s, v_max = {} m/s\n\
         N is how many samples ahead the robot can reach without stopping: 0 at the front edge of \
         its window, N_max = {} at the rear (Delta = -Delta_max). It stands at a sample while the \
         SNR there exceeds gamma_bar(N).\n\
         N_max = floor(2 Delta_max / q) with q = delta (1 - v_ref / v_max) = {:.4} m: the \
         thresholds depend on --v-ref and --v-max only through N_max.\n   N  gamma_bar(N) (dB)\n",
        out.case,
        out.utility,
        out.curve.delta_max_m,
        out.curve.spacing_m,
        out.curve.wavelength_m,
        out.curve.v_ref,
        out.curve.v_max,
        out.curve.n_max,
        out.curve.quantum_m
    );
    for (n, db) in out.curve.thresholds_db.iter().enumerate() {
        text += &format!("{:>4}  {:>8.3}\n", n + 1, db);
    }
    crate::emit(&text)
}

/// Arguments of `camp stopping curve`.
#[derive(Debug, Args)]
pub struct CurveArgs {
    /// The cases, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0,1A,1B,2A,2B")]
    pub cases: Vec<Case>,
    /// The tracking bounds, comma-separated, metres or wavelengths, instead of --delta-max
    /// [default: lambda/4,lambda/2,lambda,3lambda/2,2lambda,3lambda,4lambda].
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "LENGTH",
        conflicts_with = "delta_max"
    )]
    pub bounds: Vec<Length>,
    #[command(flatten)]
    pub window: WindowArgs,
    #[command(flatten)]
    pub channel: ChannelArgs,
    /// Simulated paths per point (0: analysis only; else at least 2, at most 100 000).
    #[arg(long, default_value_t = 200, value_parser = flags::count(0..=100_000))]
    pub trials: usize,
    /// Sample points per path, more than --warmup + N_max + 1 (at most 1e7); trials x samples
    /// x points may not exceed 6e8, a point of a dense case counting 20 times.
    #[arg(long, default_value_t = 3000, value_parser = flags::count(1..=10_000_000))]
    pub samples: usize,
    /// Sample points driven before the average starts (at most 1e7).
    #[arg(long, default_value_t = 400, value_parser = flags::count(0..=10_000_000))]
    pub warmup: usize,
    /// Seed of the simulation.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The correlated field of the dense cases' simulation.
    #[arg(long, value_enum, default_value_t = DenseFieldArg::Sos)]
    pub dense_field: DenseFieldArg,
    /// How the analysis of case 1B treats correlation: the thesis' pairwise chain (3.6), or
    /// exactly for the exponentially correlated samples it assumes.
    #[arg(long, value_enum, default_value_t = DenseAnalysisArg::Thesis)]
    pub dense_analysis: DenseAnalysisArg,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Also write the rows as CSV here.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub sweep: OmegaSweep,
    /// Plot analytic lines and simulated markers (SVG, or PNG by the extension; repeat for more files), against the
    /// bound, or against Omega with --omegas-db.
    #[arg(long, value_name = "FILE")]
    pub plot: Vec<PathBuf>,
}

#[derive(Debug, Serialize)]
struct CurveOut {
    utility: crate::channel::UtilityKind,
    omega_db: f64,
    m: f64,
    rows: Vec<CurveRow>,
}

/// The tracking bounds of `stopping curve`, m, and the flag they came from.
fn bounds(args: &CurveArgs) -> Result<(Vec<f64>, &'static str)> {
    let lambda = args.window.carrier.wavelength();
    if args.bounds.is_empty() && args.window.delta_max.is_some() {
        return Ok((vec![args.window.delta_max()?], "--delta-max"));
    }
    let given: Vec<Length> = if args.bounds.is_empty() {
        THESIS_BOUNDS.map(Length::Wavelengths).to_vec()
    } else {
        args.bounds.clone()
    };
    let metres = given
        .iter()
        .map(|&b| within(b, "bounds", lambda, 0.0, MAX_LENGTH_M))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((metres, "--bounds"))
}

fn curve(args: &CurveArgs) -> Result<()> {
    let (bounds, bound_flag) = bounds(args)?;
    let experiment = curve_experiment(args, bounds)?;
    let cost = experiment.simulation_cost();
    if cost > MAX_SIMULATION_COST {
        let (points, dense) = experiment.points();
        return Err(BadInput(format!(
            "--trials {} x --samples {} over {} sparse and {dense} dense points (cases x bounds x \
             Omegas; a dense sample costs {DENSE_SAMPLE_COST} sparse ones) is {cost:.3e} \
             samples' work, more than {MAX_SIMULATION_COST:e}",
            args.trials,
            args.samples,
            points - dense
        ))
        .into());
    }
    let omegas = experiment.channels.len();
    if !args.plot.is_empty() && experiment.bounds_m.len() > 1 && omegas > 1 {
        return Err(BadInput(
            "--plot draws against the bound or against Omega: give one of them a single value"
                .into(),
        )
        .into());
    }
    let bar = crate::progress::bar(
        Some(experiment.points().0 as u64),
        "{bar:30} {pos}/{len} {msg} [{elapsed}]",
    );
    let lambda = experiment.scenario.wavelength;
    let mut done = 0;
    let rows = experiment
        .run(|case, omega_db, bound| {
            bar.set_position(done);
            bar.set_message(format!(
                "case {case}, Delta_max = {:.3} lambda, Omega = {omega_db} dB",
                bound / lambda
            ));
            done += 1;
        })
        .map_err(|e| in_flags(e.into(), &names(bound_flag)))?;
    bar.finish_and_clear();
    if let Some(path) = &args.output {
        crate::write_output(Some(path), &crate::csv_of(&rows)?)?;
    }
    let thesis = thesis_marks(&args.channel, omegas > 1);
    for path in &args.plot {
        plot_curve(
            path,
            args.channel.utility,
            &args.cases,
            &rows,
            omegas > 1,
            &thesis,
        )?;
    }
    let out = CurveOut {
        utility: args.channel.utility,
        omega_db: args.channel.omega_db(),
        m: args.channel.m,
        rows,
    };
    if args.json {
        return crate::print_json(&out);
    }
    crate::emit(&curve_text(&out))
}

/// The experiment `stopping curve` runs: each case at each mean SNR and bound (m).
fn curve_experiment(args: &CurveArgs, bounds: Vec<f64>) -> Result<Curve<LinkUtility>> {
    let channels = args
        .sweep
        .values(&args.channel)
        .into_iter()
        .map(|omega_db| {
            let channel = args.channel.at(omega_db);
            let fading = channel.fading()?;
            Ok((omega_db, fading, channel.utility(&fading)?))
        })
        .collect::<Result<Vec<_>>>()?;
    let fading = channels
        .first()
        .map(|c| c.1)
        .context("at least one Omega")?;
    let mut scenario = args
        .window
        .template(fading, bounds.first().copied().unwrap_or(1.0))?;
    scenario.dense_field = match args.dense_field {
        DenseFieldArg::Sos => DenseField::SumOfSinusoids,
        DenseFieldArg::Markov => DenseField::MarkovChain,
    };
    scenario.dense_analysis = match args.dense_analysis {
        DenseAnalysisArg::Thesis => DenseAnalysis::Thesis,
        DenseAnalysisArg::Exact => DenseAnalysis::ExactChain,
    };
    Ok(Curve {
        cases: args.cases.clone(),
        bounds_m: bounds,
        channels,
        scenario,
        monte_carlo: (args.trials > 0).then_some(MonteCarlo {
            trials: args.trials,
            samples_per_trial: args.samples,
            warmup: args.warmup,
            seed: args.seed,
        }),
    })
}

/// What `camp stopping curve` prints of its rows.
fn curve_text(out: &CurveOut) -> String {
    let mut text = format!(
        "expected {:?} against the tracking bound (Omega = {} dB, m = {})\ncase  Delta_max/lambda  N_max    analytic   simulated (+- stderr)      gap\n",
        out.utility, out.omega_db, out.m
    );
    for r in &out.rows {
        let sim = match (r.simulated, r.simulated_stderr) {
            (Some(s), Some(e)) => format!(
                "{s:>10.4} (+- {e:.4})  {:>+6.2} %",
                (s / r.analytic - 1.0) * 100.0
            ),
            _ => String::new(),
        };
        text += &format!(
            "{:>4}  {:>16.3}  {:>5}  {:>10.4}  {sim}\n",
            r.case, r.delta_max_over_lambda, r.n_max, r.analytic
        );
    }
    text
}

/// What the thesis reports on the figure these parameters draw: Fig 3.10's doubling at
/// 4 lambda (capacity, Rayleigh, 0 dB), Fig 3.11's nominal 0.11 packets/s and its five-fold
/// gain at 4 lambda (throughput, 3 dB, R0 = 1, under the BER its numbers follow, kappa = 2).
fn thesis_marks(channel: &ChannelArgs, against_omega: bool) -> Vec<(f64, f64)> {
    use crate::channel::UtilityKind::{Capacity, Throughput};
    let rayleigh = channel.m == 1.0 && !against_omega;
    match channel.utility {
        Capacity if rayleigh && channel.omega_db() == 0.0 => vec![(4.0, 2.0)],
        Throughput
            if rayleigh
                && channel.omega_db() == 3.0
                && channel.packet_rate.unwrap_or(1.0) == 1.0
                && channel.packet_bytes.unwrap_or(65) == 65
                && channel.ber_scale == Some(2.0) =>
        {
            vec![(4.0, 0.11), (4.0, 0.55)]
        }
        _ => Vec::new(),
    }
}

/// Figs 3.10, 3.11 and 3.20: each case's analytic curve as a line, its simulation as markers,
/// and the thesis' values as crosses.
fn plot_curve(
    path: &std::path::Path,
    utility: crate::channel::UtilityKind,
    cases: &[Case],
    rows: &[CurveRow],
    against_omega: bool,
    thesis: &[(f64, f64)],
) -> Result<()> {
    let x = |r: &CurveRow| {
        if against_omega {
            r.omega_db
        } else {
            r.delta_max_over_lambda
        }
    };
    let mut series = Vec::new();
    for (k, &case) in cases.iter().enumerate() {
        let mine: Vec<&CurveRow> = rows.iter().filter(|r| r.case == case).collect();
        let color = PALETTE[k % PALETTE.len()];
        series.push(Series {
            label: format!("case {case}"),
            points: mine.iter().map(|r| (x(r), r.analytic)).collect(),
            color,
            style: Style::Line,
        });
        let simulated: Vec<(f64, f64)> = mine
            .iter()
            .filter_map(|r| r.simulated.map(|s| (x(r), s)))
            .collect();
        if !simulated.is_empty() {
            series.push(Series {
                label: String::new(),
                points: simulated,
                color,
                style: Style::Markers,
            });
        }
    }
    if !thesis.is_empty() {
        series.push(Series {
            label: "thesis".into(),
            points: thesis.to_vec(),
            color: INK,
            style: Style::Thesis,
        });
    }
    let (y_label, title) = match utility {
        crate::channel::UtilityKind::Capacity => ("expected capacity (bit/s)", "Capacity"),
        crate::channel::UtilityKind::Throughput => {
            ("expected throughput (packets/s)", "Throughput")
        }
    };
    let x_label = if against_omega {
        "mean SNR Omega (dB)"
    } else {
        "tracking bound Delta_max (wavelengths)"
    };
    stacked(
        path,
        &format!("{title}: analysis (lines) and simulation (markers)"),
        x_label,
        &[Panel {
            y_label: y_label.into(),
            series,
        }],
    )
}

/// Arguments of `camp stopping simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The case.
    #[arg(long, default_value = "1A")]
    pub case: Case,
    #[command(flatten)]
    pub window: WindowArgs,
    #[command(flatten)]
    pub channel: ChannelArgs,
    /// Length of the trajectory, s, up to 1e4 (and at most 2e6 samples along it).
    #[arg(long, default_value_t = 8.0, value_parser = flags::above(0.0, 1e4))]
    pub duration: f64,
    /// Seed of the field.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the decisions as CSV here instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Draw Delta(t) and the SNR as in Fig 3.9 (SVG, or PNG by the extension; repeat for more files).
    #[arg(long, value_name = "FILE")]
    pub plot: Vec<PathBuf>,
}

#[derive(Debug, Serialize)]
struct StepRow {
    time_s: f64,
    position_m: f64,
    delta_m: f64,
    snr_db: f64,
    stand: u8,
}

fn simulate(args: &SimulateArgs) -> Result<()> {
    let scenario = args.window.scenario(args.case, &args.channel)?;
    let utility = args.channel.utility(&scenario.fading)?;
    let window = scenario.window(args.case)?;
    // The robot covers duration * v_ref of path; draw that many samples and its window more.
    let count = scenario.trajectory_samples(args.case, args.duration)?;
    if count > MAX_TRAJECTORY_SAMPLES {
        return Err(BadInput(format!(
            "--duration {} s at --v-ref {} m/s past samples {:.3e} m apart (--delta) needs \
             {count:.3e} samples, more than {MAX_TRAJECTORY_SAMPLES:e}",
            args.duration,
            window.v_ref(),
            window.spacing()
        ))
        .into());
    }
    let steps = scenario.trajectory(args.case, &utility, args.duration, args.seed)?;
    let rows: Vec<StepRow> = steps
        .iter()
        .map(|s| StepRow {
            time_s: s.time_s,
            position_m: s.position_m,
            delta_m: s.delta_m,
            snr_db: units::to_db(s.snr),
            stand: u8::from(s.stand),
        })
        .collect();
    crate::write_output(args.output.as_deref(), &crate::csv_of(&rows)?)?;
    for path in &args.plot {
        plot_trajectory(path, args.case, &scenario, &steps)?;
    }
    Ok(())
}

/// Fig 3.9: the tracking error with its bounds, and the SNR the robot experiences.
fn plot_trajectory(
    path: &std::path::Path,
    case: Case,
    scenario: &Scenario,
    steps: &[Step],
) -> Result<()> {
    let lambda = scenario.wavelength;
    // Between decisions Delta moves linearly and the SNR is the current sample's.
    let mut delta = Vec::new();
    let mut snr = Vec::new();
    for pair in steps.windows(2) {
        delta.push((pair[0].time_s, pair[0].delta_m / lambda));
        snr.push((pair[0].time_s, units::to_db(pair[0].snr)));
        snr.push((pair[1].time_s, units::to_db(pair[0].snr)));
    }
    let t_end = steps.last().map_or(0.0, |s| s.time_s);
    let bound = scenario.delta_max / lambda;
    let panels = [
        Panel {
            y_label: "tracking error Delta (wavelengths)".into(),
            series: vec![
                Series {
                    label: "Delta(t)".into(),
                    points: delta,
                    color: PALETTE[0],
                    style: Style::Line,
                },
                Series {
                    label: "+-Delta_max".into(),
                    points: vec![(0.0, bound), (t_end, bound)],
                    color: PALETTE[1],
                    style: Style::Dashed,
                },
                Series {
                    label: String::new(),
                    points: vec![(0.0, -bound), (t_end, -bound)],
                    color: PALETTE[1],
                    style: Style::Dashed,
                },
            ],
        },
        Panel {
            y_label: "SNR (dB)".into(),
            series: vec![Series {
                label: "SNR experienced".into(),
                points: snr,
                color: PALETTE[2],
                style: Style::Line,
            }],
        },
    ];
    stacked(
        path,
        &format!("Case {case}: a trajectory (cf. Fig 3.9)"),
        "time (s)",
        &panels,
    )
}

/// Arguments of `camp stopping pdf`.
#[derive(Debug, Args)]
pub struct PdfArgs {
    /// The cases, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0,1A,1B,2A,2B")]
    pub cases: Vec<Case>,
    #[command(flatten)]
    pub window: WindowArgs,
    #[command(flatten)]
    pub channel: ChannelArgs,
    /// The largest SNR to tabulate, as a multiple of the mean Omega, up to 100 (far in every
    /// case's tail).
    #[arg(long, default_value_t = 6.0, value_parser = flags::above(0.0, 100.0))]
    pub max_over_omega: f64,
    /// Points of the table, 2 to 4001 (each density of the dense cases is a quadrature of its
    /// own: 4001 points of case 2B at 100 Omega take about a minute).
    #[arg(long, default_value_t = 241, value_parser = flags::count(2..=4001))]
    pub points: usize,
    /// Write the table as CSV here instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Plot the densities (SVG, or PNG by the extension; repeat for more files).
    #[arg(long, value_name = "FILE")]
    pub plot: Vec<PathBuf>,
}

fn pdf(args: &PdfArgs) -> Result<()> {
    let mut columns = Vec::new();
    for &case in &args.cases {
        let scenario = args.window.scenario(case, &args.channel)?;
        let utility = args.channel.utility(&scenario.fading)?;
        columns.push((
            case,
            scenario.resulting_snr(case, &utility)?,
            scenario.fading.omega(),
        ));
    }
    let omega = columns.first().map_or(1.0, |c| c.2);
    let grid: Vec<f64> = (0..args.points)
        .map(|i| args.max_over_omega * omega * i as f64 / (args.points - 1) as f64)
        .collect();
    let table: Vec<Vec<f64>> = columns
        .iter()
        .map(|(_, d, _)| grid.iter().map(|&g| d.pdf(g)).collect())
        .collect();
    let mut csv = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["snr".to_string()];
    header.extend(columns.iter().map(|(c, _, _)| format!("pdf_case_{c}")));
    csv.write_record(&header)?;
    for (i, g) in grid.iter().enumerate() {
        let mut row = vec![g.to_string()];
        row.extend(table.iter().map(|col| col[i].to_string()));
        csv.write_record(&row)?;
    }
    let text = csv.into_inner().context("buffering the CSV")?;
    crate::write_output(args.output.as_deref(), &text)?;
    for path in &args.plot {
        let series = columns
            .iter()
            .zip(&table)
            .enumerate()
            .map(|(k, ((case, _, _), col))| Series {
                label: format!("case {case}"),
                points: grid.iter().copied().zip(col.iter().copied()).collect(),
                color: PALETTE[k % PALETTE.len()],
                style: if *case == Case::Uninformed {
                    Style::Dashed
                } else {
                    Style::Line
                },
            })
            .collect();
        let panel = Panel {
            y_label: "probability density".into(),
            series,
        };
        stacked(
            path,
            "SNR experienced over time (cf. Figs 3.7, 3.8)",
            "SNR (linear)",
            &[panel],
        )?;
    }
    Ok(())
}

/// Runs a chapter 3 command.
pub fn run(command: &StoppingCommand) -> Result<()> {
    match command {
        StoppingCommand::Thresholds(args) => thresholds(args),
        StoppingCommand::Curve(args) => curve(args),
        StoppingCommand::Simulate(args) => simulate(args),
        StoppingCommand::Pdf(args) => pdf(args),
    }
}
