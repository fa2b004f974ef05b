//! `camp plan`, `camp verify`, `camp trajectory` and `camp scenario`: keeping N robots on
//! given paths connected by line of sight (thesis chapter 6).

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{Context, Result};
use camp_coord::connectivity::Connectivity;
use camp_coord::outage::ExactDetector;
use camp_coord::plan::{Method, Plan, PlanStats, PlanStatus, timed};
use camp_coord::rrt::{self, Outcome, Settings, Status, Variant};
use camp_coord::scenario::{Corridors, Format, Scenario};
use camp_coord::verify::{PlanError, Verifier};
use camp_coord::world::World;
use clap::{Args, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::{BadInput, Unsolved, csv_of, emit, print_json, write_output};

/// Reads and checks a scenario file; every complaint names the file.
pub fn load_scenario(path: &Path) -> Result<World> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    Scenario::parse(&text, Format::of(path))
        .and_then(|s| s.world())
        .map_err(|e| BadInput(format!("{}: {e}", path.display())).into())
}

fn load_plan(path: &Path) -> Result<Plan> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    let plan: Plan = serde_json::from_str(&text)
        .map_err(|e| BadInput(format!("{}: not a plan: {e}", path.display())))?;
    if plan.status != PlanStatus::Solved {
        return Err(BadInput(format!(
            "{}: the plan's status is {:?}: it has no waypoints to follow",
            path.display(),
            plan.status
        ))
        .into());
    }
    Ok(plan)
}

/// The connectivity a plan must keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ConnectivityArg {
    /// Any connected graph (Definition 6.1.1).
    General,
    /// Local connectivity over parallel paths (Definition 6.4.1).
    Local,
}

impl From<ConnectivityArg> for Connectivity {
    fn from(c: ConnectivityArg) -> Self {
        match c {
            ConnectivityArg::General => Connectivity::General,
            ConnectivityArg::Local => Connectivity::Local,
        }
    }
}

/// The planners built so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// The RRT of Algorithm 6.1 with the exact outage detector.
    Rrt,
}

/// The RRT's variants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VariantArg {
    /// Algorithm 6.1 as in the thesis: one tree, the goal tried every 100th iteration.
    Thesis,
    /// Trees from the start and the goal, each new vertex tried from the other tree.
    Bidirectional,
}

impl From<VariantArg> for Variant {
    fn from(v: VariantArg) -> Self {
        match v {
            VariantArg::Thesis => Variant::Thesis,
            VariantArg::Bidirectional => Variant::Bidirectional,
        }
    }
}

/// How the RRT searches, and for how long.
#[derive(Debug, Clone, Args)]
pub struct RrtArgs {
    /// The tree search.
    #[arg(long, value_enum, default_value_t = VariantArg::Thesis)]
    pub variant: VariantArg,
    /// Shorten the plan by straight moves the outage detector finds connected.
    #[arg(long)]
    pub shortcut: bool,
    /// The seed of the random samples.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Give up once the tree holds this many vertices (the thesis' bound).
    #[arg(long, default_value_t = 50_000)]
    pub max_nodes: usize,
    /// Give up after this many seconds.
    #[arg(long)]
    pub time_limit: Option<f64>,
    /// The connectivity the group must keep.
    #[arg(long, value_enum, default_value_t = ConnectivityArg::General)]
    pub connectivity: ConnectivityArg,
}

impl RrtArgs {
    /// The search settings, checked.
    pub fn settings(&self) -> Result<Settings> {
        let time_limit = match self.time_limit {
            None => None,
            Some(s) if s.is_finite() && s > 0.0 => Some(Duration::from_secs_f64(s)),
            Some(s) => {
                return Err(
                    BadInput(format!("--time-limit must be positive seconds, got {s}")).into(),
                );
            }
        };
        if self.max_nodes < 2 {
            return Err(BadInput(format!(
                "--max-nodes must be at least 2, got {}",
                self.max_nodes
            ))
            .into());
        }
        Ok(Settings {
            variant: self.variant.into(),
            max_nodes: self.max_nodes,
            time_limit,
            seed: self.seed,
            shortcut: self.shortcut,
            ..Settings::default()
        })
    }
}

/// Plan velocities that keep the group connected (Section 6.3).
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The scenario (TOML, or JSON by its extension).
    pub scenario: PathBuf,
    /// The planner.
    #[arg(long, value_enum, default_value_t = MethodArg::Rrt)]
    pub method: MethodArg,
    #[command(flatten)]
    pub rrt: RrtArgs,
    /// Write the plan (JSON) here.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print the plan as JSON on stdout instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs the RRT on `world` with a progress bar, and checks any plan it returns with the
/// independent verifier (a failure there is a bug, not bad input).
pub fn solve(world: &World, args: &RrtArgs, quiet: bool) -> Result<Outcome> {
    let settings = args.settings()?;
    let notion = Connectivity::from(args.connectivity);
    let verifier = Verifier::new(world, notion);
    for (which, x) in [
        ("start", vec![0.0; world.paths().len()]),
        ("goal", world.goal()),
    ] {
        if !verifier.free(&x) {
            let how = if notion == Connectivity::Local {
                "locally connected (Definition 6.4.1)"
            } else {
                "connected"
            };
            return Err(BadInput(format!("the {which} configuration is not {how}")).into());
        }
    }
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(settings.max_nodes as u64)
    }
    .with_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} nodes, {msg} [{elapsed}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut detector = ExactDetector::new(world, notion);
    let outcome = rrt::plan(&mut detector, &world.goal(), &settings, |p| {
        bar.set_position(p.nodes as u64);
        bar.set_message(format!("{} samples", p.iterations));
    });
    bar.finish_and_clear();
    if outcome.status == Status::Solved {
        verifier
            .plan(&outcome.waypoints)
            .context("the RRT's plan failed the independent verification (a bug in camp)")?;
    }
    Ok(outcome)
}

/// `camp plan`.
pub fn plan(args: &PlanArgs) -> Result<()> {
    let world = load_scenario(&args.scenario)?;
    let MethodArg::Rrt = args.method;
    let outcome = solve(&world, &args.rrt, args.quiet)?;
    let plan = Plan {
        status: match outcome.status {
            Status::Solved => PlanStatus::Solved,
            Status::GaveUp => PlanStatus::GaveUp,
        },
        method: Method::Rrt,
        waypoints: outcome.waypoints.clone(),
        stats: PlanStats {
            seconds: outcome.stats.seconds,
            nodes: Some(outcome.stats.nodes),
            iterations: Some(outcome.stats.iterations),
            outage_queries: Some(outcome.stats.outage_queries),
            ..PlanStats::default()
        },
    };
    let text = serde_json::to_string_pretty(&plan)? + "\n";
    if let Some(path) = &args.output {
        write_output(Some(path), text.as_bytes())?;
    }
    if args.json {
        emit(&text)?;
    }
    let s = &outcome.stats;
    match outcome.status {
        Status::Solved => {
            if !args.json {
                emit(&format!(
                    "solved in {:.3} s: {} nodes, {} samples, {} outage queries; {} waypoints \
                     (verified)\n",
                    s.seconds,
                    s.nodes,
                    s.iterations,
                    s.outage_queries,
                    plan.waypoints.len()
                ))?;
            }
            Ok(())
        }
        Status::GaveUp => Err(Unsolved::GaveUp(format!(
            "gave up after {} nodes and {:.1} s ({} budget) without reaching the goal; the RRT \
             cannot tell a hard problem from an unsolvable one",
            s.nodes,
            s.seconds,
            match outcome.exhausted {
                Some(rrt::Budget::Time) => "time",
                _ => "node",
            }
        ))
        .into()),
    }
}

/// Check, independently of the planner, that every point of a plan is connected.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// The scenario.
    pub scenario: PathBuf,
    /// The plan (JSON, as `camp plan -o` writes).
    pub plan: PathBuf,
    /// Check local connectivity (Definition 6.4.1) instead of general.
    #[arg(long)]
    pub local: bool,
    /// Print the verdict as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct Verdict {
    connected: bool,
    segments: usize,
    tests: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    outage: Option<String>,
}

/// `camp verify`.
pub fn verify(args: &VerifyArgs) -> Result<()> {
    let world = load_scenario(&args.scenario)?;
    let plan = load_plan(&args.plan)?;
    let notion = if args.local {
        Connectivity::Local
    } else {
        Connectivity::General
    };
    match Verifier::new(&world, notion).plan(&plan.waypoints) {
        Ok(v) => {
            if args.json {
                print_json(&Verdict {
                    connected: true,
                    segments: v.segments,
                    tests: v.tests,
                    outage: None,
                })
            } else {
                emit(&format!(
                    "connected throughout: {} segments, {} configurations tested\n",
                    v.segments, v.tests
                ))
            }
        }
        Err(e @ PlanError::Outage { .. }) => {
            if args.json {
                print_json(&Verdict {
                    connected: false,
                    segments: plan.waypoints.len().saturating_sub(1),
                    tests: 0,
                    outage: Some(e.to_string()),
                })?;
            }
            Err(anyhow::anyhow!("{}: {e}", args.plan.display()))
        }
        Err(e) => Err(BadInput(format!("{}: {e}", args.plan.display())).into()),
    }
}

/// Time a plan under per-robot speed bounds: one CSV per robot.
#[derive(Debug, Args)]
pub struct TrajectoryArgs {
    /// The scenario.
    pub scenario: PathBuf,
    /// The plan.
    pub plan: PathBuf,
    /// Every robot's top speed, m/s.
    #[arg(long, default_value_t = 1.0, conflicts_with = "speeds")]
    pub speed: f64,
    /// Each robot's top speed, m/s, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub speeds: Option<Vec<f64>>,
    /// Write robot_<i>.csv here (time_s, arc_length_m, x_m, y_m, speed_m_per_s).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print the waypoint times as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct Timing {
    duration_s: f64,
    waypoint_times_s: Vec<f64>,
}

/// `camp trajectory`.
pub fn trajectory(args: &TrajectoryArgs) -> Result<()> {
    let world = load_scenario(&args.scenario)?;
    let plan = load_plan(&args.plan)?;
    let n = world.paths().len();
    let speeds = args.speeds.clone().unwrap_or_else(|| vec![args.speed; n]);
    if speeds.len() != n {
        return Err(BadInput(format!(
            "--speeds has {} values for {n} robots",
            speeds.len()
        ))
        .into());
    }
    if let Some(v) = speeds.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(BadInput(format!("speeds must be positive m/s, got {v}")).into());
    }
    Verifier::new(&world, Connectivity::General)
        .plan(&plan.waypoints)
        .map_err(|e| BadInput(format!("{}: {e}", args.plan.display())))?;
    let (times, robots) = timed(&world, &plan.waypoints, &speeds);
    if let Some(dir) = &args.output {
        std::fs::create_dir_all(dir)
            .map_err(|e| BadInput(format!("{}: cannot create: {e}", dir.display())))?;
        for (r, t) in robots.iter().enumerate() {
            write_output(
                Some(&dir.join(format!("robot_{r}.csv"))),
                &csv_of(&t.samples)?,
            )?;
        }
    }
    let duration_s = times.last().copied().unwrap_or(0.0);
    if args.json {
        print_json(&Timing {
            duration_s,
            waypoint_times_s: times,
        })
    } else {
        emit(&format!(
            "{} waypoints in {duration_s:.2} s{}\n",
            plan.waypoints.len(),
            args.output
                .as_ref()
                .map(|d| format!("; trajectories in {}", d.display()))
                .unwrap_or_default()
        ))
    }
}

/// Write scenario files.
#[derive(Debug, Subcommand)]
pub enum ScenarioCommand {
    /// The random scenarios of Figs 6.8-6.11: parallel paths with triangles between them.
    Corridors(CorridorArgs),
}

/// The corridor generator's parameters (the thesis' experiment: 5 paths, 2 triangles per
/// corridor, side 20 % or 50 % of the spacing).
#[derive(Debug, Clone, Args)]
pub struct CorridorArgs {
    /// Parallel paths.
    #[arg(long, default_value_t = 5)]
    pub paths: usize,
    /// Distance between neighbouring paths, m.
    #[arg(long, default_value_t = 1.0)]
    pub spacing: f64,
    /// Path length, m.
    #[arg(long, default_value_t = 10.0)]
    pub length: f64,
    /// Triangles per corridor.
    #[arg(long, default_value_t = 2)]
    pub triangles: usize,
    /// Triangle side as a fraction of the spacing (the thesis: 0.2 small, 0.5 large).
    #[arg(long, default_value_t = 0.2)]
    pub base: f64,
    /// No triangle centre closer than this to either end of the paths, m.
    #[arg(long, default_value_t = 1.0)]
    pub margin: f64,
    /// The seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write the scenario (TOML) here instead of stdout.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

impl CorridorArgs {
    /// The generator, checked.
    pub fn corridors(&self) -> Result<Corridors> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(BadInput(format!("--{name} must be positive, got {v}")))
            }
        };
        if !(2..=camp_coord::connectivity::MAX_ROBOTS).contains(&self.paths) {
            return Err(BadInput(format!(
                "--paths must be 2 to {}, got {}",
                camp_coord::connectivity::MAX_ROBOTS,
                self.paths
            ))
            .into());
        }
        if !(self.base > 0.0 && self.base < 1.0) {
            return Err(BadInput(format!(
                "--base must be a fraction of the spacing in (0, 1), got {}",
                self.base
            ))
            .into());
        }
        let length_m = positive("length", self.length)?;
        if !(self.margin >= 0.0 && 2.0 * self.margin <= length_m) {
            return Err(BadInput(format!(
                "--margin must be between 0 and half the length ({} m), got {}",
                0.5 * length_m,
                self.margin
            ))
            .into());
        }
        Ok(Corridors {
            paths: self.paths,
            spacing_m: positive("spacing", self.spacing)?,
            length_m,
            triangles: self.triangles,
            base: self.base,
            margin_m: self.margin,
        })
    }
}

/// `camp scenario`.
pub fn scenario(command: &ScenarioCommand) -> Result<()> {
    let ScenarioCommand::Corridors(args) = command;
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let mut s = args.corridors()?.generate(&mut rng);
    s.name = format!("{} (seed {})", s.name, args.seed);
    write_output(args.output.as_deref(), s.to_toml().as_bytes())
}
