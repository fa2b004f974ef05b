//! `camp radio margin`: every link's budget at one configuration of a scenario with a
//! `[radio]` section, and whether the links open by radio keep the group connected.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Result;
use camp_coord::connectivity::Connectivity;
use camp_coord::radio::LinkMargin;
use clap::Args;
use serde::Serialize;

use crate::BadInput;
use crate::coord::read_scenario;

/// Arguments of `camp radio margin`.
#[derive(Debug, Args)]
pub struct MarginArgs {
    /// The scenario (TOML, or JSON by its extension), with a `[radio]` section.
    pub scenario: PathBuf,
    /// The configuration: `start`, `goal`, or each robot's distance along its path,
    /// comma-separated, m.
    #[arg(long, default_value = "start", value_name = "CONFIG")]
    pub at: String,
    /// Print JSON: the configuration, the links and the connectivity.
    #[arg(long)]
    pub json: bool,
}

/// What `camp radio margin --json` prints.
#[derive(Debug, Serialize)]
struct Margins {
    /// Each robot's distance along its path, m.
    configuration: Vec<f64>,
    /// The fade margin the budgets keep, dB.
    fade_margin_db: f64,
    /// Every link; dB values are null where an opaque wall makes them infinite.
    links: Vec<LinkMargin>,
    /// Whether the open links connect the group (Definition 6.1.1).
    connected: bool,
    /// Whether they connect it locally (Definition 6.4.1).
    locally_connected: bool,
}

/// Runs `camp radio margin`.
pub fn run(args: &MarginArgs) -> Result<()> {
    let scenario = read_scenario(&args.scenario)?;
    let source = args.scenario.display();
    let world = scenario
        .radio_world()
        .map_err(|e| BadInput(format!("{source}: {e}")))?;
    let radio = world.radio().expect("a radio world");
    let goal = world.goal();
    let configuration = match args.at.as_str() {
        "start" => vec![0.0; goal.len()],
        "goal" => goal.clone(),
        list => configuration(list, &goal)?,
    };
    let positions = world.positions(&configuration);
    let links = radio.margins(world.obstacles(), &positions);
    let graph = world.links(&configuration);
    let margins = Margins {
        configuration,
        fade_margin_db: radio.fade_margin_db,
        connected: Connectivity::General.holds(&graph),
        locally_connected: Connectivity::Local.holds(&graph),
        links,
    };
    if args.json {
        return crate::print_json(&margins);
    }
    crate::emit(&table(&margins))
}

/// `list`'s distances, one per robot and each within its path of length `goal[k]`.
fn configuration(list: &str, goal: &[f64]) -> Result<Vec<f64>> {
    let bad = |why: String| BadInput(format!("--at {list}: {why}"));
    let values = list
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| bad(format!("{e} (give start, goal, or one distance per robot)")))?;
    if values.len() != goal.len() {
        return Err(bad(format!("{} values for {} robots", values.len(), goal.len())).into());
    }
    if let Some(k) = (0..goal.len()).find(|&k| !(0.0..=goal[k]).contains(&values[k])) {
        return Err(bad(format!(
            "robot {k} at {} m is off its path of {} m",
            values[k], goal[k]
        ))
        .into());
    }
    Ok(values)
}

/// The human-readable table.
fn table(m: &Margins) -> String {
    let db = |v: f64| {
        if v.is_finite() {
            format!("{v:.2}")
        } else {
            format!("{v}")
        }
    };
    let mut out = format!(
        "{:<7} {:>10} {:>14} {:>10} {:>10} {:>10} {:>10}  walls\n",
        "link", "distance_m", "path_loss_db", "walls_db", "snr_db", "margin_db", "open"
    );
    for l in &m.links {
        let walls: Vec<String> = l.walls.iter().map(|o| format!("obstacle {o}")).collect();
        let _ = writeln!(
            out,
            "{:<7} {:>10.3} {:>14} {:>10} {:>10} {:>10} {:>10}  {}",
            format!("{}-{}", l.robots[0], l.robots[1]),
            l.distance_m,
            db(l.path_loss_db),
            db(l.walls_db),
            db(l.snr_db),
            db(l.margin_db),
            if l.open() { "yes" } else { "no" },
            if walls.is_empty() {
                "-".into()
            } else {
                walls.join(", ")
            }
        );
    }
    let yes = |b: bool| if b { "yes" } else { "no" };
    let _ = writeln!(
        out,
        "fade margin {} dB; connected: {}; locally connected: {}",
        db(m.fade_margin_db),
        yes(m.connected),
        yes(m.locally_connected)
    );
    out
}
