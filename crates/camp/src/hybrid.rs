//! `camp hybrid`: state-triggered stopping by hybrid optimal control (thesis chapter 5).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use camp_motion::hybrid::{
    BufferRobot, Candidate, Controller, Health, Impulse, Law, MAX_HORIZON, MAX_SWITCHES, Mode,
    Plant, Problem, PruneCounts, PruneMethod, Pruning, RecedingHorizon, Relaxation, RelaxedDp,
    Rule, Run, Simulation, SinePath, Solve, SolveReport, Solved, Spread, SpreadSummary, State,
    Trajectory,
};
use clap::{Args, Parser, Subcommand, ValueEnum};
use serde::Serialize;

use crate::plot::{Heatmap, INK, PALETTE, Panel, Series, Style, heatmap, plane, stacked};
use crate::{BadInput, check_outputs, csv_of, emit, flags, print_json, write_output};

/// Commands of chapter 5.
#[derive(Debug, Subcommand)]
pub enum HybridCommand {
    /// Relaxed dynamic programming (Algorithm 5.1): the controller's lookup table, N_k per
    /// iteration beside 2^k (Fig 5.2), a check of the relaxation (5.5) at sampled states, and a
    /// closed-loop health check of the table shipped.
    Solve(SolveArgs),
    /// Simulate a controller: the limit cycle and an impulse of data (Fig 5.5), noisy stand
    /// throughput (Fig 5.6), and the robot on a sinusoidal path in the plane (Fig 5.4).
    Simulate(SimulateArgs),
    /// The control law over (Delta, z) at v = 0, Delta_I = 0, with u = 0 where the robot
    /// stands (Fig 5.3).
    Law(LawArgs),
    /// How the closed loop varies with the iteration and the pruning tolerance: the controller
    /// of every iteration in a range, simulated and checked.
    Spread(SpreadArgs),
    /// Every rule reading the table beside a near-optimal reference (receding-horizon
    /// enumeration of switching sequences, the buffer modelled exactly): period, stop fraction,
    /// the cost (5.1) from the start, and each law's gap to the reference.
    Compare(CompareArgs),
}

/// The model and cost, by default the thesis' (L1483: k_v = 100, R_in = 2, U_hat = 3,
/// U_bar = 1, R = 1, Q = diag(1, 0, 1, 5, 0), eta = 0.9, tau = 0.1 s).
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// Braking rate k_v, 1/s.
    #[arg(long, default_value_t = BufferRobot::THESIS_BRAKING,
          value_parser = flags::above(0.0, BufferRobot::MAX_BRAKING))]
    pub k_v: f64,
    /// Reference speed v_ref, m/s.
    #[arg(long, default_value_t = 1.0, value_parser = flags::above(0.0, BufferRobot::MAX_RATE))]
    pub v_ref: f64,
    /// Data inflow R_in, between --drive-throughput and --stand-throughput.
    #[arg(long, default_value_t = BufferRobot::THESIS_INFLOW,
          value_parser = flags::real(0.0, BufferRobot::MAX_RATE))]
    pub inflow: f64,
    /// Throughput when standing at a good spot, U_hat.
    #[arg(long, default_value_t = BufferRobot::THESIS_STAND_THROUGHPUT,
          value_parser = flags::real(0.0, BufferRobot::MAX_RATE))]
    pub stand_throughput: f64,
    /// Mean throughput while driving, U_bar.
    #[arg(long, default_value_t = BufferRobot::THESIS_DRIVE_THROUGHPUT,
          value_parser = flags::real(0.0, BufferRobot::MAX_RATE))]
    pub drive_throughput: f64,
    /// Controller sample time tau, s.
    #[arg(long, default_value_t = Problem::THESIS_TAU_S,
          value_parser = flags::above(0.0, Problem::MAX_TAU_S))]
    pub tau: f64,
    /// Diagonal of Q over (Delta, v, Delta_I, z, 1), comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,0,1,5,0",
          value_parser = flags::real(0.0, 1e12))]
    pub q: Vec<f64>,
    /// Input weight R.
    #[arg(long, default_value_t = Problem::THESIS_R, value_parser = flags::above(0.0, 1e12))]
    pub r: f64,
    /// Discount eta per sample, in (0, 1).
    #[arg(long, default_value_t = Problem::THESIS_ETA, value_parser = flags::open(0.0, 1.0))]
    pub eta: f64,
}

impl ModelArgs {
    fn problem(&self) -> Result<Problem> {
        // Outside U_bar < R_in < U_hat there is no trade-off (L1323-1325): the robot either never
        // needs to stop or cannot keep its buffer bounded, and no table settles into a cycle.
        if !(self.drive_throughput < self.inflow && self.inflow < self.stand_throughput) {
            return Err(BadInput(format!(
                "--inflow must lie strictly between --drive-throughput and --stand-throughput \
                 (U_bar < R_in < U_hat), got {} < {} < {}",
                self.drive_throughput, self.inflow, self.stand_throughput
            ))
            .into());
        }
        let robot = BufferRobot::new(
            self.k_v,
            self.v_ref,
            self.inflow,
            self.stand_throughput,
            self.drive_throughput,
        )?;
        let q: [f64; 5] = self.q.as_slice().try_into().map_err(|_| {
            BadInput(format!(
                "--q needs 5 weights (Delta, v, Delta_I, z, 1), got {}",
                self.q.len()
            ))
        })?;
        Ok(Problem::new(robot, self.tau, q, self.r, self.eta)?)
    }
}

/// How the pruning test is decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Kelley's cutting planes (pure Rust).
    CuttingPlanes,
    /// Clarabel's PSD cone (only in a build with `--features sdp`).
    Sdp,
}

/// How the controller reads its table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RuleArg {
    /// One step of value iteration through the table (the default: the cheapest cycle).
    Lookahead,
    /// The first mode of the cheapest kept sequence and that sequence's stored gain.
    Sequence,
    /// The thesis' literal law: the first mode of the cheapest kept sequence P*, and (5.4)
    /// with P* and R.
    Thesis,
}

impl From<RuleArg> for Rule {
    fn from(r: RuleArg) -> Self {
        match r {
            RuleArg::Lookahead => Rule::Lookahead,
            RuleArg::Sequence => Rule::Sequence,
            RuleArg::Thesis => Rule::Thesis,
        }
    }
}

/// The relaxed DP settings.
#[derive(Debug, Clone, Args)]
pub struct SolverArgs {
    /// Relaxation alpha_hi (> 1).
    #[arg(long, default_value_t = 2.0, value_parser = flags::above(1.0, 1e3))]
    pub alpha: f64,
    /// Relaxation alpha_lo (in (0, 1); default 1 / alpha).
    #[arg(long, value_parser = flags::open(0.0, 1.0))]
    pub alpha_lo: Option<f64>,
    /// Iterations of relaxed DP.
    #[arg(long, default_value_t = 100, value_parser = flags::count(1..=10_000))]
    pub iterations: usize,
    /// Relative tolerance of the pruning test.
    #[arg(long, default_value_t = 1e-9, value_parser = flags::real(0.0, 0.1))]
    pub tolerance: f64,
    /// How the pruning test is decided.
    #[arg(long, value_enum, default_value_t = Method::CuttingPlanes)]
    pub method: Method,
    /// How the controller reads its table.
    #[arg(long, value_enum, default_value_t = RuleArg::Lookahead)]
    pub rule: RuleArg,
}

impl SolverArgs {
    fn relaxed_dp(&self, problem: Problem) -> Result<RelaxedDp> {
        let relaxation = Relaxation::new(self.alpha_lo.unwrap_or(1.0 / self.alpha), self.alpha)?;
        let method = match self.method {
            Method::CuttingPlanes => PruneMethod::CuttingPlanes,
            #[cfg(feature = "sdp")]
            Method::Sdp => PruneMethod::Sdp,
            #[cfg(not(feature = "sdp"))]
            Method::Sdp => {
                return Err(BadInput(
                    "--method sdp needs a build with `--features sdp` (and libopenblas-dev)".into(),
                )
                .into());
            }
        };
        let pruning = Pruning {
            method,
            tolerance: self.tolerance,
            ..Pruning::default()
        };
        Ok(RelaxedDp::new(problem, relaxation, pruning)?)
    }
}

/// Arguments of `camp hybrid solve`.
#[derive(Debug, Args)]
pub struct SolveArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
    /// States sampled to check the relaxation inequality (5.5).
    #[arg(long, default_value_t = 2000, value_parser = flags::count(1..=100_000))]
    pub check_states: usize,
    /// Seed of the sampled states.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the controller (JSON lookup table) here.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Write N_k per iteration as CSV here.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Draw N_k beside 2^k (Fig 5.2) to this SVG; repeat for more files/PNG.
    #[arg(long)]
    pub plot: Vec<PathBuf>,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// One row of Fig 5.2.
#[derive(Debug, Serialize)]
struct SizeRow {
    iteration: usize,
    candidates: usize,
    log10_full_enumeration: f64,
    needed: usize,
    dominated: usize,
    undecided: usize,
}

/// Relaxed DP with a progress bar, keeping every iteration's table.
fn iterate(dp: &RelaxedDp, iterations: usize) -> (Vec<Vec<Candidate>>, Vec<PruneCounts>) {
    let bar = crate::progress::bar(
        Some(iterations as u64),
        "{bar:30} {pos}/{len} {msg} [{elapsed}]",
    );
    let tables = dp.tables(iterations, |k, candidates| {
        bar.set_position(k as u64);
        bar.set_message(format!("N_k = {}", candidates.len()));
    });
    bar.finish_and_clear();
    tables
}

/// The table that ships, or why none does.
fn ship(dp: &RelaxedDp, rule: Rule, tables: &[Vec<Candidate>]) -> Result<(Controller, Health)> {
    dp.ship(rule, tables)?.ok_or_else(unshipped)
}

/// Why no table shipped.
fn unshipped() -> anyhow::Error {
    anyhow::anyhow!(
        "no iteration gave a controller that settles into a regular stop-and-go cycle; try \
         another --tolerance, --rule or more --iterations"
    )
}

/// Each file flag as `(flag, path)`: the given `(flag, one path)` and `(flag, many)`.
fn outputs<'a>(
    one: &[(&'a str, &'a Option<PathBuf>)],
    many: &[(&'a str, &'a [PathBuf])],
) -> Vec<(&'a str, &'a Path)> {
    let one = one
        .iter()
        .filter_map(|(flag, p)| Some((*flag, p.as_deref()?)));
    let many = many
        .iter()
        .flat_map(|(flag, ps)| ps.iter().map(|p| (*flag, p.as_path())));
    one.chain(many).collect()
}

fn solve(args: &SolveArgs) -> Result<()> {
    check_outputs(
        &[],
        &outputs(
            &[("--output", &args.output), ("--csv", &args.csv)],
            &[("--plot", &args.plot)],
        ),
    )?;
    let solve = Solve {
        dp: args.solver.relaxed_dp(args.model.problem()?)?,
        iterations: args.solver.iterations,
        rule: args.solver.rule.into(),
        check_states: args.check_states,
        seed: args.seed,
    };
    let bar = crate::progress::bar(
        Some(solve.iterations as u64),
        "{bar:30} {pos}/{len} {msg} [{elapsed}]",
    );
    let solved = solve.run(|k, candidates| {
        bar.set_position(k as u64);
        bar.set_message(format!("N_k = {}", candidates.len()));
    })?;
    bar.finish_and_clear();
    let Solved {
        controller,
        report: out,
        counts,
    } = solved.ok_or_else(unshipped)?;
    if let Some(path) = &args.output {
        let text = serde_json::to_string_pretty(&controller)?;
        write_output(Some(path), text.as_bytes())?;
    }
    let rows: Vec<SizeRow> = out
        .sizes
        .iter()
        .zip(&counts)
        .enumerate()
        .map(|(i, (&n, c))| SizeRow {
            iteration: i + 1,
            candidates: n,
            log10_full_enumeration: (i + 1) as f64 * 2f64.log10(),
            needed: c.needed,
            dominated: c.dominated,
            undecided: c.undecided,
        })
        .collect();
    if let Some(path) = &args.csv {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    // Fig 5.2's parameters, where the thesis reports N_k levelling off near k = 50.
    let thesis = args.solver.alpha == 2.0 && args.model.eta == 0.9;
    for path in &args.plot {
        plot_sizes(path, &rows, (args.solver.alpha, args.model.eta), thesis)?;
    }
    if args.json {
        return print_json(&out);
    }
    emit(&solve_text(&out, controller.rule()))
}

/// What `camp hybrid solve` prints of its result, the shipped table read by `rule`.
fn solve_text(out: &SolveReport, rule: Rule) -> String {
    let cycle = out.health.cycle.map_or("none".to_string(), |c| {
        format!(
            "period {:.1} s, stop fraction {:.2}",
            c.period_s, c.stop_fraction
        )
    });
    format!(
        "relaxed DP: {} iterations in {:.2} s; N_k = {} at the end, stopped growing near k = {}\n\
         shipped: iteration {} ({} matrices, rule {:?}); closed loop: {cycle}\n\
         relaxation (5.5) at {} states: lower ratio <= {:.4}, upper ratio >= {:.4} ({})\n",
        out.iterations,
        out.elapsed_s,
        out.sizes.last().copied().unwrap_or(0),
        out.stopped_growing_at.unwrap_or(0),
        out.shipped_iteration,
        out.candidates,
        rule,
        out.relaxation_check.states,
        out.relaxation_check.lower_worst,
        out.relaxation_check.upper_worst,
        if out.relaxation_check.holds() {
            "holds"
        } else {
            "violated"
        },
    )
}

fn plot_sizes(path: &Path, rows: &[SizeRow], (alpha, eta): (f64, f64), thesis: bool) -> Result<()> {
    let n: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.iteration as f64, (r.candidates as f64).log10()))
        .collect();
    let m: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.iteration as f64, r.log10_full_enumeration))
        .collect();
    let top = n.iter().map(|p| p.1).fold(0.0, f64::max);
    let mut series = vec![
        Series {
            label: "N_k (kept)".into(),
            points: n,
            color: PALETTE[0],
            style: Style::Line,
        },
        Series {
            label: "M_k = 2^k (all switching sequences)".into(),
            points: m,
            color: PALETTE[2],
            style: Style::Dashed,
        },
    ];
    if thesis {
        series.push(Series {
            label: "thesis: N_k stops growing near k = 50".into(),
            points: vec![(50.0, 0.0), (50.0, top)],
            color: INK,
            style: Style::Dashed,
        });
    }
    stacked(
        path,
        &format!("Fig 5.2: matrices kept by relaxed DP (alpha = {alpha}, eta = {eta})"),
        "iteration k",
        &[Panel {
            y_label: "log10 of the count".into(),
            series,
        }],
    )
}

/// Where a controller comes from.
#[derive(Debug, Clone, Args)]
pub struct ControllerArgs {
    /// A controller written by `camp hybrid solve -o` (default: solve with its defaults first,
    /// which takes seconds).
    #[arg(long)]
    pub controller: Option<PathBuf>,
}

impl ControllerArgs {
    /// The controller file, if one is read, as an input no output may overwrite.
    fn inputs(&self) -> Vec<(&str, &Path)> {
        self.controller
            .as_deref()
            .map(|p| ("the controller", p))
            .into_iter()
            .collect()
    }

    /// The controller, read by `rule` if given, else by the file's rule.
    fn load(&self, rule: Option<RuleArg>) -> Result<Controller> {
        let controller = match &self.controller {
            Some(path) => load_controller(path)?,
            None => {
                let Defaults { model, solver } = Defaults::parse_from(["camp"]);
                let dp = solver.relaxed_dp(model.problem()?)?;
                let (tables, _) = iterate(&dp, solver.iterations);
                ship(&dp, solver.rule.into(), &tables)?.0
            }
        };
        Ok(match rule {
            Some(rule) => controller.with_rule(rule.into()),
            None => controller,
        })
    }
}

/// The model and solver as `camp hybrid solve` has them by default: its own flags, unset.
#[derive(Debug, Parser)]
struct Defaults {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    solver: SolverArgs,
}

/// Reads and checks a controller file.
pub fn load_controller(path: &Path) -> Result<Controller> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    serde_json::from_str(&text)
        .map_err(|e| BadInput(format!("{}: not a camp controller: {e}", path.display())).into())
}

/// How long, how finely and from where a closed loop runs.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Duration, s.
    #[arg(long, default_value_t = 60.0, value_parser = flags::above(0.0, 1e5))]
    pub duration: f64,
    /// Integration steps per controller sample.
    #[arg(long, default_value_t = 20, value_parser = flags::count(1..=1000))]
    pub substeps: usize,
    /// Initial (Delta, v, Delta_I, z).
    #[arg(
        long,
        value_delimiter = ',',
        allow_negative_numbers = true,
        default_value = "0,0,0,0",
        value_parser = flags::real(-1e6, 1e6)
    )]
    pub x0: Vec<f64>,
    /// Measure the limit cycle from this time, s (until the first impulse or the end).
    #[arg(long, default_value_t = 20.0, value_parser = flags::real(0.0, 1e5))]
    pub settle: f64,
}

impl RunArgs {
    fn x0(&self) -> Result<[f64; 4]> {
        self.x0.as_slice().try_into().map_err(|_| {
            BadInput(format!(
                "--x0 needs 4 values (Delta, v, Delta_I, z), got {}",
                self.x0.len()
            ))
            .into()
        })
    }

    fn simulation(&self, seed: u64) -> Simulation {
        Simulation {
            duration_s: self.duration,
            substeps: self.substeps,
            seed,
        }
    }
}

/// Arguments of `camp hybrid simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub source: ControllerArgs,
    /// Read the table by this rule instead of the file's.
    #[arg(long, value_enum)]
    pub rule: Option<RuleArg>,
    #[command(flatten)]
    pub run: RunArgs,
    /// Data added to the buffer at a time, as TIME:DATA (repeatable; Fig 5.5: 40:5).
    #[arg(long, value_parser = parse_impulse)]
    pub impulse: Vec<Impulse>,
    /// Std of white Gaussian noise on U_hat, drawn every sample (Fig 5.6: 2).
    #[arg(long, default_value_t = 0.0, value_parser = flags::real(0.0, 1e3))]
    pub stand_noise_std: f64,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Sinusoidal reference path in the plane for Fig 5.4, as AMPLITUDE,WAVELENGTH in m.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub sine: Option<Vec<f64>>,
    /// Write the samples as CSV here.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Draw Delta(t) and z(t) (Figs 5.5, 5.6) to this SVG; repeat for more files/PNG.
    #[arg(long)]
    pub plot: Vec<PathBuf>,
    /// Draw the robot and its buffer on the sinusoidal path (Fig 5.4) to this SVG; repeat for more files.
    #[arg(long)]
    pub path_plot: Vec<PathBuf>,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

fn parse_impulse(text: &str) -> Result<Impulse, String> {
    let (t, d) = text
        .split_once(':')
        .ok_or_else(|| format!("expected TIME:DATA, got '{text}'"))?;
    let number =
        |s: &str, lo: f64, hi: f64| flags::real(lo, hi)(s).map_err(|e| format!("in '{text}': {e}"));
    Ok(Impulse {
        time_s: number(t, 0.0, 1e5)?,
        data: number(d, -1e6, 1e6)?,
    })
}

#[derive(Debug, Serialize)]
struct SampleRow {
    time_s: f64,
    delta_m: f64,
    speed_m_s: f64,
    delta_integral: f64,
    buffer: f64,
    mode: Mode,
    u: f64,
    x_m: Option<f64>,
    y_m: Option<f64>,
}

fn simulate(args: &SimulateArgs) -> Result<()> {
    check_outputs(
        &args.source.inputs(),
        &outputs(
            &[("--output", &args.output)],
            &[("--plot", &args.plot), ("--path-plot", &args.path_plot)],
        ),
    )?;
    let x0 = args.run.x0()?;
    let path = sine_flag(args)?;
    let controller = args.source.load(args.rule)?;
    let experiment = Run {
        simulation: args.run.simulation(args.seed),
        stand_noise_std: args.stand_noise_std,
        impulses: args.impulse.clone(),
        x0,
        settle_s: args.run.settle,
    };
    let (run, out) = experiment.run(&controller)?;
    let v_ref = controller.problem().robot().v_ref;
    let sine = path
        .map(|(a, w)| {
            let extent = (v_ref.abs() * args.run.duration + run.max_abs_delta() + w).max(w);
            SinePath::new(a, w, extent)
        })
        .transpose()?;
    let rows = sample_rows(&run, sine.as_ref(), v_ref);
    if let Some(path) = &args.output {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    for p in &args.plot {
        plot_run(p, &run, &args.impulse, args.stand_noise_std)?;
    }
    if let Some(sine) = &sine {
        for p in &args.path_plot {
            plot_plane(p, &rows, sine)?;
        }
    }
    if args.json {
        return print_json(&out);
    }
    emit(&format!(
        "limit cycle: {}; max |Delta| {:.2} m, max buffer {:.2}, longest stop {:.1} s; \
             cost (5.1) from the start {:.2}\n",
        match (out.period_s, out.stop_fraction) {
            (Some(period), Some(fraction)) => format!(
                "period {period:.2} s ({} cycles), stop fraction {fraction:.3}",
                out.cycles
            ),
            _ => "none".into(),
        },
        out.max_abs_delta_m,
        out.max_buffer,
        out.longest_stop_s,
        out.discounted_cost
    ))
}

/// The sinusoidal path `--sine` asks for, checked (by default (2, 20) m when the path is
/// plotted).
fn sine_flag(args: &SimulateArgs) -> Result<Option<(f64, f64)>> {
    Ok(match &args.sine {
        Some(s) if !(s.len() == 2 && s[0].abs() <= 1e3 && s[1] > 0.0 && s[1] <= 1e4) => {
            return Err(BadInput(format!(
                "--sine needs AMPLITUDE,WAVELENGTH with |amplitude| <= 1000 m and a wavelength \
                 in (0, 10000] m, got {s:?}"
            ))
            .into());
        }
        Some(s) => Some((s[0], s[1])),
        None => (!args.path_plot.is_empty()).then_some((2.0, 20.0)),
    })
}

/// The samples of `run`, placed on `sine` if given.
fn sample_rows(run: &Trajectory, sine: Option<&SinePath>, v_ref: f64) -> Vec<SampleRow> {
    run.samples
        .iter()
        .map(|s| {
            let xy = sine.map(|p| p.at(v_ref * s.time_s + s.delta_m));
            SampleRow {
                time_s: s.time_s,
                delta_m: s.delta_m,
                speed_m_s: s.speed_m_s,
                delta_integral: s.delta_integral,
                buffer: s.buffer,
                mode: s.mode,
                u: s.u,
                x_m: xy.map(|p| p[0]),
                y_m: xy.map(|p| p[1]),
            }
        })
        .collect()
}

fn plot_run(path: &Path, run: &Trajectory, impulses: &[Impulse], noise: f64) -> Result<()> {
    let delta: Vec<(f64, f64)> = run.samples.iter().map(|s| (s.time_s, s.delta_m)).collect();
    let buffer: Vec<(f64, f64)> = run.samples.iter().map(|s| (s.time_s, s.buffer)).collect();
    let title = if noise > 0.0 {
        format!("Fig 5.6: noise of std {noise} on U_hat")
    } else if impulses.is_empty() {
        "Fig 5.5: the limit cycle".to_string()
    } else {
        "Fig 5.5: the limit cycle and an impulse of data".to_string()
    };
    stacked(
        path,
        &title,
        "time (s)",
        &[
            Panel {
                y_label: "Delta (m)".into(),
                series: vec![Series {
                    label: "Delta(t)".into(),
                    points: delta,
                    color: PALETTE[0],
                    style: Style::Line,
                }],
            },
            Panel {
                y_label: "buffer z".into(),
                series: vec![Series {
                    label: "z(t)".into(),
                    points: buffer,
                    color: PALETTE[2],
                    style: Style::Dashed,
                }],
            },
        ],
    )
}

fn plot_plane(path: &Path, rows: &[SampleRow], sine: &SinePath) -> Result<()> {
    let end = rows.iter().filter_map(|r| r.x_m).fold(0.0, f64::max);
    let reference: Vec<(f64, f64)> = (0..=2000)
        .map(|i| {
            let p = sine.at(sine.length() * f64::from(i) / 2000.0);
            (p[0], p[1])
        })
        .filter(|p| p.0 <= end + 1.0)
        .collect();
    // One marker a second: the first sample at or after each whole second.
    let mut next = 0.0;
    let stems: Vec<((f64, f64), f64)> = rows
        .iter()
        .filter(|r| {
            let due = r.time_s >= next - 1e-9;
            if due {
                next = r.time_s.floor() + 1.0;
            }
            due
        })
        .filter_map(|r| Some(((r.x_m?, r.y_m?), r.buffer)))
        .collect();
    plane(
        path,
        "Fig 5.4: the robot on its path, sampled every second; stems show the buffer",
        &[Series {
            label: "reference path".into(),
            points: reference,
            color: RGB_GREY,
            style: Style::Line,
        }],
        &stems,
    )
}

const RGB_GREY: plotters::style::RGBColor = plotters::style::RGBColor(120, 120, 120);

/// Arguments of `camp hybrid law`.
#[derive(Debug, Args)]
pub struct LawArgs {
    #[command(flatten)]
    pub source: ControllerArgs,
    /// Read the table by this rule instead of the file's.
    #[arg(long, value_enum)]
    pub rule: Option<RuleArg>,
    /// Range of Delta, m, as LOW,HIGH.
    #[arg(long, allow_hyphen_values = true, default_value = "-10,10", value_parser = flags::interval(-1e6, 1e6))]
    pub delta: (f64, f64),
    /// Range of the buffer z, as LOW,HIGH.
    #[arg(long, default_value = "0,10", value_parser = flags::interval(0.0, 1e6))]
    pub buffer: (f64, f64),
    /// Grid points per axis.
    #[arg(long, default_value_t = 121, value_parser = flags::count(2..=2000))]
    pub resolution: usize,
    /// Write the grid as CSV here (default: stdout, unless --plot or --json).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Draw the law (Fig 5.3) to this SVG; repeat for more files.
    #[arg(long)]
    pub plot: Vec<PathBuf>,
    /// Print a summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct LawRow {
    delta_m: f64,
    buffer: f64,
    mode: Mode,
    u_m_s2: f64,
}

#[derive(Debug, Serialize)]
struct LawOut {
    points: usize,
    stand_fraction: f64,
    u_min: f64,
    u_max: f64,
}

fn law(args: &LawArgs) -> Result<()> {
    check_outputs(
        &args.source.inputs(),
        &outputs(&[("--output", &args.output)], &[("--plot", &args.plot)]),
    )?;
    let (d, z) = (args.delta, args.buffer);
    let controller = args.source.load(args.rule)?;
    let n = args.resolution;
    let at = |(lo, hi): (f64, f64), i: usize| lo + (hi - lo) * i as f64 / (n - 1) as f64;
    let mut rows = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let (delta, buffer) = (at(d, i), at(z, j));
            let decision = controller.decide(&State::from([delta, 0.0, 0.0, buffer, 1.0]));
            rows.push(LawRow {
                delta_m: delta,
                buffer,
                mode: decision.mode,
                u_m_s2: decision.u,
            });
        }
    }
    for path in &args.plot {
        let (hx, hz) = (
            (d.1 - d.0) / (2 * (n - 1)) as f64,
            (z.1 - z.0) / (2 * (n - 1)) as f64,
        );
        let cells = rows
            .iter()
            .map(|r| {
                (
                    r.delta_m - hx,
                    r.delta_m + hx,
                    r.buffer - hz,
                    r.buffer + hz,
                    (r.mode == Mode::Drive).then_some(r.u_m_s2),
                )
            })
            .collect();
        heatmap(
            path,
            "Fig 5.3: the control law at v = 0, Delta_I = 0 (grey: stand)",
            &Heatmap {
                x_label: "Delta (m)".into(),
                y_label: "buffer z".into(),
                value_label: "u, m/s^2; red accelerates".into(),
                cells,
            },
        )?;
    }
    if args.output.is_some() || (args.plot.is_empty() && !args.json) {
        write_output(args.output.as_deref(), &csv_of(&rows)?)?;
    }
    if args.json {
        let us = rows.iter().map(|r| r.u_m_s2);
        print_json(&LawOut {
            points: rows.len(),
            stand_fraction: rows.iter().filter(|r| r.mode == Mode::Stand).count() as f64
                / rows.len() as f64,
            u_min: us.clone().fold(f64::INFINITY, f64::min),
            u_max: us.fold(f64::NEG_INFINITY, f64::max),
        })?;
    }
    Ok(())
}

/// Arguments of `camp hybrid spread`.
#[derive(Debug, Args)]
pub struct SpreadArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Relaxation alpha_hi (alpha_lo = 1 / alpha).
    #[arg(long, default_value_t = 2.0, value_parser = flags::above(1.0, 1e3))]
    pub alpha: f64,
    /// First iteration whose controller is simulated.
    #[arg(long, default_value_t = 60, value_parser = flags::count(1..=10_000))]
    pub from: usize,
    /// Last iteration (at least --from).
    #[arg(long, default_value_t = 100, value_parser = flags::count(1..=10_000))]
    pub to: usize,
    /// Pruning tolerances, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1e-6,1e-9,1e-12", value_parser = flags::real(0.0, 0.1))]
    pub tolerances: Vec<f64>,
    /// Write every (tolerance, iteration, rule) as CSV here.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

fn spread(args: &SpreadArgs) -> Result<()> {
    check_outputs(&[], &outputs(&[("--output", &args.output)], &[]))?;
    if args.from > args.to {
        return Err(BadInput(format!(
            "--from must not exceed --to, got {} and {}",
            args.from, args.to
        ))
        .into());
    }
    let experiment = Spread {
        problem: args.model.problem()?,
        relaxation: Relaxation::new(1.0 / args.alpha, args.alpha)?,
        pruning: Pruning::default(),
        from: args.from,
        to: args.to,
        tolerances: args.tolerances.clone(),
    };
    let bar = crate::progress::bar(
        Some(args.to as u64),
        "{bar:30} {pos}/{len} {msg} [{elapsed}]",
    );
    let rows = experiment.run(|tolerance, k, candidates| {
        bar.set_position(k as u64);
        bar.set_message(format!(
            "tolerance {tolerance:e}: N_k = {}",
            candidates.len()
        ));
    })?;
    bar.finish_and_clear();
    if let Some(path) = &args.output {
        write_output(Some(path), &csv_of(&rows)?)?;
    }
    let summary = experiment.summary(&rows);
    if args.json {
        return print_json(&summary);
    }
    emit(&spread_text(&summary))
}

/// What `camp hybrid spread` prints of its summary.
fn spread_text(summary: &[SpreadSummary]) -> String {
    let mut text =
        String::from("tolerance  rule        healthy  period of the healthy (s)  median J(x0)\n");
    for s in summary {
        text += &format!(
            "{:<10e} {:<11} {:>3}/{:<3}  {:<25}  {}\n",
            s.tolerance,
            format!("{:?}", s.rule),
            s.healthy,
            s.controllers,
            s.healthy_period_range_s
                .map_or("-".into(), |(a, b)| format!("{a:.1} - {b:.1}")),
            s.healthy_median_cost
                .map_or("-".into(), |c| format!("{c:.2}"))
        );
    }
    text
}

/// Arguments of `camp hybrid compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub source: ControllerArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Horizon of the reference law, in controller samples.
    #[arg(long, default_value_t = 50, value_parser = flags::count(1..=MAX_HORIZON))]
    pub horizon: usize,
    /// Most switches per sequence the reference enumerates.
    #[arg(long, default_value_t = 3, value_parser = flags::count(0..=MAX_SWITCHES))]
    pub max_switches: usize,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// One law's closed loop under the common model and cost.
#[derive(Debug, Serialize)]
struct CompareRow {
    law: String,
    period_s: Option<f64>,
    stop_fraction: Option<f64>,
    discounted_cost: f64,
    mean_stage_cost_per_s: Option<f64>,
    /// `J / J_reference - 1`, per cent.
    cost_gap_percent: f64,
    elapsed_s: f64,
}

/// Runs `law` on its own nominal plant and measures it (the gap is filled in later).
fn measure(name: String, law: &dyn Law, args: &RunArgs) -> Result<CompareRow> {
    let plant = Plant {
        robot: *law.problem().robot(),
        stand_noise_std: 0.0,
        impulses: Vec::new(),
    };
    let started = Instant::now();
    let run = args.simulation(1).run(law, &plant, args.x0()?)?;
    let cycle = run.limit_cycle(args.settle, args.duration);
    Ok(CompareRow {
        law: name,
        period_s: cycle.map(|c| c.period_s),
        stop_fraction: cycle.map(|c| c.stop_fraction),
        discounted_cost: run.discounted_cost(law.problem()),
        mean_stage_cost_per_s: cycle.map(|c| run.mean_stage_cost_per_s(law.problem(), &c)),
        cost_gap_percent: 0.0,
        elapsed_s: started.elapsed().as_secs_f64(),
    })
}

fn compare(args: &CompareArgs) -> Result<()> {
    let controller = args.source.load(None)?;
    let reference = RecedingHorizon::new(
        controller.problem().clone(),
        args.horizon,
        args.max_switches,
    )?;
    let bar = crate::progress::bar(None, "{spinner} {msg} [{elapsed}]");
    let mut rows = Vec::new();
    for rule in Rule::ALL {
        bar.set_message(format!("{rule:?}"));
        let law = controller.clone().with_rule(rule);
        rows.push(measure(
            format!("{rule:?}").to_lowercase(),
            &law,
            &args.run,
        )?);
    }
    bar.set_message("the receding-horizon reference");
    let name = format!(
        "reference (horizon {}, <= {} switches)",
        args.horizon, args.max_switches
    );
    rows.push(measure(name, &reference, &args.run)?);
    bar.finish_and_clear();
    let best = rows.last().map_or(f64::NAN, |r| r.discounted_cost);
    for row in &mut rows {
        row.cost_gap_percent = 100.0 * (row.discounted_cost / best - 1.0);
    }
    if args.json {
        return print_json(&rows);
    }
    let mut text = format!(
        "{:<36} {:>9} {:>6} {:>10} {:>11} {:>8}\n",
        "law", "period s", "stand", "J(x0)", "cost per s", "gap"
    );
    for r in &rows {
        text += &format!(
            "{:<36} {:>9} {:>6} {:>10.2} {:>11} {:>7.1}%\n",
            r.law,
            r.period_s.map_or("-".into(), |p| format!("{p:.2}")),
            r.stop_fraction.map_or("-".into(), |f| format!("{f:.2}")),
            r.discounted_cost,
            r.mean_stage_cost_per_s
                .map_or("-".into(), |c| format!("{c:.2}")),
            r.cost_gap_percent
        );
    }
    emit(&text)
}

/// Runs a `camp hybrid` command.
pub fn run(command: &HybridCommand) -> Result<()> {
    match command {
        HybridCommand::Solve(args) => solve(args),
        HybridCommand::Simulate(args) => simulate(args),
        HybridCommand::Law(args) => law(args),
        HybridCommand::Spread(args) => spread(args),
        HybridCommand::Compare(args) => compare(args),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_model_flags_default_to_the_thesis_problem() {
        use clap::Parser;
        #[derive(Parser)]
        struct Flags {
            #[command(flatten)]
            model: ModelArgs,
        }
        let problem = Flags::parse_from(["hybrid"])
            .model
            .problem()
            .expect("valid");
        assert_eq!(
            problem,
            Problem::thesis(BufferRobot::thesis(1.0).expect("valid"))
        );
    }

    #[test]
    fn impulses_parse_and_bad_ones_are_explained() {
        assert_eq!(
            parse_impulse("40:5").unwrap(),
            Impulse {
                time_s: 40.0,
                data: 5.0
            }
        );
        assert!(parse_impulse("40").unwrap_err().contains("TIME:DATA"));
        assert!(parse_impulse("x:5").unwrap_err().contains("not a number"));
    }
}
