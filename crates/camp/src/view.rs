//! `camp view`: one self-contained HTML file that animates robots keeping (or losing) their
//! lines of sight, with a time slider, and for two or three robots the configuration space
//! with the plan drawn through the sampled C-obstacles.
//!
//! The geometry is decided by `camp-coord` ([`camp_coord::movie`]) and handed to the page as
//! data: robots move in straight lines at constant speed between frames, and each link carries
//! the exact times at which it opens or closes, and the plan's outages
//! ([`camp_coord::outages`]) are marked under the time slider. The page only looks things up;
//! it computes no geometry of its own.

use std::path::PathBuf;

use anyhow::Result;
use camp_coord::connectivity::Connectivity;
use camp_coord::movie::{Movie, plan_movie};
use camp_coord::outages::outages;
use camp_coord::plan::{Method, Objective, TimedPlan};
use clap::Args;

use crate::coord::{ConnectivityArg, SpeedArgs, load_plan, read_scenario};
use crate::{BadInput, check_outputs, emit, write_output};

/// Write an animated viewer of a scenario and a plan: one HTML file, no network needed.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// The scenario (TOML, or JSON by its extension).
    pub scenario: PathBuf,
    /// The plan (JSON, as `camp plan -o` writes). Without one, every robot drives its whole
    /// path at constant speed and all arrive together: the motion no planner coordinated.
    pub plan: Option<PathBuf>,
    /// Write the page here.
    #[arg(short, long, value_name = "FILE.html")]
    pub output: PathBuf,
    #[command(flatten)]
    pub speeds: SpeedArgs,
    /// The connectivity the configuration-space view shades and the outages marked under the
    /// time slider follow [default: local for exact plans, general otherwise].
    #[arg(long, value_enum)]
    pub connectivity: Option<ConnectivityArg>,
    /// Samples per axis of the configuration-space view (2 or 3 robots) [default: 200 for two
    /// robots, 40 for three].
    #[arg(long, value_name = "N")]
    pub grid: Option<usize>,
}

/// `camp view`.
pub fn run(args: &ViewArgs) -> Result<()> {
    let mut inputs = vec![("the scenario", args.scenario.as_path())];
    inputs.extend(args.plan.iter().map(|p| ("the plan", p.as_path())));
    check_outputs(&inputs, &[("--output", &args.output)])?;
    let scenario = read_scenario(&args.scenario)?;
    let world = crate::coord::world_of(&scenario, &args.scenario)?;
    let n = world.paths().len();
    let plan = args.plan.as_deref().map(load_plan).transpose()?;
    let speeds = args.speeds.resolve_for(n, plan.as_ref())?;
    let (timed, what, notion) = match (args.plan.as_deref(), plan) {
        (Some(file), Some(plan)) => {
            let (method, notion) = match &plan.method {
                Method::Exact => ("the exact planner".to_string(), Connectivity::Local),
                Method::Rrt => ("the RRT".to_string(), Connectivity::General),
                Method::Other(name) => (name.clone(), Connectivity::General),
            };
            let kind = match plan.objective {
                Objective::Connected => "plan",
                Objective::LeastOutage => "least-outage plan",
            };
            let what = format!("{method}'s {kind}, {} waypoints", plan.waypoints.len());
            let timed = TimedPlan::new(world.clone(), plan.waypoints, &speeds)
                .map_err(|e| BadInput(format!("{}: {e}", file.display())))?;
            (timed, what, notion)
        }
        _ => (
            TimedPlan::new(world.clone(), vec![vec![0.0; n], world.goal()], &speeds)
                .expect("start to goal is a plan"),
            "no plan: every robot at constant speed, all arriving together".to_string(),
            Connectivity::General,
        ),
    };
    let notion = args.connectivity.map_or(notion, Connectivity::from);
    if args.grid.is_some() && !(2..=3).contains(&n) {
        return Err(BadInput(format!(
            "--grid sets the configuration-space view of 2 or 3 robots; this scenario has {n}"
        ))
        .into());
    }
    let grid = match (args.grid, n) {
        (Some(g), 2 | 3) if !(2..=if n == 2 { 1000 } else { 100 }).contains(&g) => {
            return Err(BadInput(format!(
                "--grid must be 2 to {} for {n} robots, got {g}",
                if n == 2 { 1000 } else { 100 }
            ))
            .into());
        }
        (g, 2) => Some(g.unwrap_or(200)),
        (g, 3) => Some(g.unwrap_or(40)),
        _ => None,
    };
    let (frames, cspace) = plan_movie(&timed, grid.map(|g| (notion, g)));
    let duration = frames.0.last().copied().unwrap_or(0.0);
    let name = if scenario.name.is_empty() {
        args.scenario.display().to_string()
    } else {
        scenario.name.clone()
    };
    let subtitle = format!("{what}; {duration:.1} s at the robots' top speeds");
    let mut movie = Movie::of(&world, name, subtitle, frames, cspace);
    movie.outages = outages(&timed, notion);
    write_output(Some(&args.output), movie.page().as_bytes())?;
    emit(&format!(
        "wrote {} ({n} robots, {duration:.1} s)\n",
        args.output.display()
    ))
}
