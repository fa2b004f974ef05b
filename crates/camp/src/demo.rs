//! `camp demo`: the office patrol of Fig 1.5 through the whole stack. Three robots patrol an
//! office, the coordination layer keeps them connected among the walls, and the robot that
//! talks to the base station runs each motion controller in turn (constant speed, then the
//! channel-, time- and state-triggered ones of chapters 3-5) on the same plan and radio map.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Result;
use camp_coord::planner::DEFAULT_TIME_LIMIT_S;
use camp_coord::rrt::Settings;
use camp_mission::evaluate::{Patrol, Patrolled, REFADED_DRAWS, Report};
use camp_mission::layers::RrtCoordinator;
use camp_mission::mission::{BaseController, Mission, MissionRunError, Outcome};
use camp_mission::office::{OFFICE, Office};
use camp_mission::sim::Veto;
use camp_radio::field::Field;
use camp_radio::units;
use camp_radio::utility::Utility;
use clap::{Args, ValueEnum};
use serde::Serialize;

use crate::coord::looks;
use crate::plot::scene::{self, Snapshot};
use crate::plot::{PALETTE, Panel, Series, Style, stacked};

use crate::{BadInput, Unsolved, check_outputs, csv_of, emit, print_json, write_output};

/// Arguments of `camp demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// The mission file (TOML; default: the office of Fig 1.5, scenarios/office.toml).
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// The base robot's fading controllers to run beside the constant-speed nominal;
    /// repeat for several (default: all three).
    #[arg(long, value_enum)]
    pub controller: Vec<ControllerArg>,
    /// Seed of the radio map (default: the mission file's `radio.seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Seed of the coordinator's RRT.
    #[arg(long, default_value_t = 1)]
    pub plan_seed: u64,
    /// Folder for the outputs (created if missing).
    #[arg(long, default_value = "camp-demo", value_name = "DIR")]
    pub out: PathBuf,
    /// Print the results as JSON on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// A fading controller of the base robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ControllerArg {
    /// Channel-triggered stopping under the hard bound (chapter 3).
    Channel,
    /// Time-triggered stopping with the tracking loop (chapter 4).
    Time,
    /// State-triggered stopping by relaxed dynamic programming (chapter 5).
    State,
}

impl From<ControllerArg> for BaseController {
    fn from(c: ControllerArg) -> Self {
        match c {
            ControllerArg::Channel => BaseController::Channel,
            ControllerArg::Time => BaseController::Time,
            ControllerArg::State => BaseController::State,
        }
    }
}

/// What `camp demo --json` prints (and writes to `summary.json`).
#[derive(Debug, Serialize)]
struct Summary {
    #[serde(flatten)]
    report: Report,
    outputs: Vec<PathBuf>,
}

/// One sample of one run, for `runs.csv`.
#[derive(Debug, Serialize)]
struct Row<'a> {
    controller: &'a str,
    time_s: f64,
    base_position_m: f64,
    base_reference_m: f64,
    base_lead_m: f64,
    base_snr_db: f64,
    base_throughput_packets_per_s: f64,
    connected: bool,
    /// Why the guard refused the controller's step ending here: `bound`, `connectivity`, or
    /// empty.
    veto: &'static str,
}

/// The mission to run, and how to name its file in errors.
fn read_mission(args: &DemoArgs) -> Result<(Office, String)> {
    let (text, name) = match &args.scenario {
        Some(path) => (
            std::fs::read_to_string(path)
                .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?,
            path.display().to_string(),
        ),
        None => (OFFICE.to_string(), "scenarios/office.toml".to_string()),
    };
    let office =
        Office::read(&text, &name, args.seed).map_err(|e| BadInput(format!("{name}: {e}")))?;
    Ok((office, name))
}

/// A mission that cannot run, as the exit codes have it: a coordinator out of budget is 4, a
/// plan that fails verification a bug (1), anything else the mission file's fault (2).
fn mission_error(name: &str, error: MissionRunError) -> anyhow::Error {
    if error.gave_up() {
        Unsolved::GaveUp(format!("{name}: {error}")).into()
    } else if error.is_bad_input() {
        BadInput(format!("{name}: {error}")).into()
    } else {
        error.into()
    }
}

/// The files `camp demo` writes in its folder.
struct Files {
    summary: PathBuf,
    runs: PathBuf,
    /// The base robot's lead and packets, SVG and PNG.
    tracking: [PathBuf; 2],
    /// Snapshots of the office, SVG and PNG.
    office: [PathBuf; 2],
    /// A viewer page per controller.
    views: Vec<PathBuf>,
}

impl Files {
    fn in_folder(out: &Path, kinds: &[BaseController]) -> Files {
        let both = |name: &str| {
            [
                out.join(format!("{name}.svg")),
                out.join(format!("{name}.png")),
            ]
        };
        Files {
            summary: out.join("summary.json"),
            runs: out.join("runs.csv"),
            tracking: both("tracking"),
            office: both("office"),
            views: kinds
                .iter()
                .map(|k| out.join(format!("view-{k}.html")))
                .collect(),
        }
    }

    /// Every file, in the order `summary.json` lists them.
    fn all(&self) -> Vec<&Path> {
        [&self.summary, &self.runs]
            .into_iter()
            .chain(&self.tracking)
            .chain(&self.office)
            .chain(&self.views)
            .map(PathBuf::as_path)
            .collect()
    }
}

/// `camp demo`.
pub fn run(args: &DemoArgs) -> Result<()> {
    let mut kinds = vec![BaseController::Constant];
    if args.controller.is_empty() {
        kinds.extend(&BaseController::ALL[1..]);
    } else {
        kinds.extend(args.controller.iter().map(|&c| BaseController::from(c)));
    }
    kinds.sort();
    kinds.dedup();
    let runs = 2 * kinds.len() as u64 - 1;
    let files = Files::in_folder(&args.out, &kinds);
    let outputs: Vec<(&str, &Path)> = files.all().into_iter().map(|f| ("--out", f)).collect();
    let inputs: Vec<(&str, &Path)> = args
        .scenario
        .iter()
        .map(|p| ("the mission file", p.as_path()))
        .collect();
    check_outputs(&inputs, &outputs)?;
    let (office, name) = read_mission(args)?;
    std::fs::create_dir_all(&args.out).map_err(|e| {
        BadInput(format!(
            "{}: cannot create the folder: {e}",
            args.out.display()
        ))
    })?;
    // The same default time limit as camp plan's (the mission's own file may be hard).
    let patrol = Patrol {
        office,
        controllers: kinds,
        coordinator: RrtCoordinator {
            settings: Settings {
                seed: args.plan_seed,
                time_limit: Some(Duration::from_secs_f64(DEFAULT_TIME_LIMIT_S)),
                ..RrtCoordinator::default().settings
            },
        },
    };
    let bar = crate::progress::bar(Some(runs), "{bar:30} {pos}/{len} {msg}");
    let Patrolled {
        mission,
        measured,
        report,
    } = patrol
        .run(|kind, bound_only| {
            bar.inc(1);
            bar.set_message(if bound_only {
                format!("{kind}, guarding the bound only")
            } else {
                kind.name().to_string()
            });
        })
        .map_err(|e| mission_error(&name, e))?;
    bar.finish_and_clear();
    let outcomes: Vec<&Outcome> = measured.iter().map(|m| &m.outcome).collect();
    write_outputs(&files, &mission, &outcomes)?;
    let outputs = files.all().into_iter().map(Path::to_path_buf).collect();
    let summary = Summary { report, outputs };
    write_output(
        Some(&files.summary),
        (serde_json::to_string_pretty(&summary)? + "\n").as_bytes(),
    )?;
    if args.json {
        print_json(&summary)
    } else {
        print_table(&summary.report, &args.out)
    }
}

/// `runs.csv`, the figures and a viewer page per run (one per kind `files` was made for).
fn write_outputs(files: &Files, mission: &Mission, outcomes: &[&Outcome]) -> Result<()> {
    write_output(Some(&files.runs), &csv_of(&rows(mission, outcomes))?)?;
    tracking_figure(&files.tracking, mission, outcomes)?;
    office_figure(&files.office, mission, outcomes)?;
    for (o, page_file) in outcomes.iter().zip(&files.views) {
        write_output(Some(page_file), mission.movie(o).page().as_bytes())?;
    }
    Ok(())
}

/// Every sample of every run, for `runs.csv`.
fn rows<'a>(mission: &Mission, outcomes: &[&'a Outcome]) -> Vec<Row<'a>> {
    let base = mission.office.base_robot;
    let utility = mission.office.throughput();
    let mut rows = Vec::new();
    for o in outcomes {
        for f in &o.run.frames {
            rows.push(Row {
                controller: o.controller.name(),
                time_s: f.time_s,
                base_position_m: f.positions_m[base],
                base_reference_m: f.references_m[base],
                base_lead_m: f.positions_m[base] - f.references_m[base],
                base_snr_db: units::to_db(f.snr),
                base_throughput_packets_per_s: utility.value(f.snr),
                connected: f.connected,
                veto: match f.veto {
                    None => "",
                    Some(Veto::Bound) => "bound",
                    Some(Veto::Connectivity) => "connectivity",
                },
            });
        }
    }
    rows
}

/// The base robot's lead on its reference and the packets it delivers, every run.
fn tracking_figure(figures: &[PathBuf], mission: &Mission, outcomes: &[&Outcome]) -> Result<()> {
    let base = mission.office.base_robot;
    let utility = mission.office.throughput();
    let series = |f: &dyn Fn(&Outcome) -> Vec<(f64, f64)>| -> Vec<Series> {
        outcomes
            .iter()
            .enumerate()
            .map(|(i, o)| Series {
                label: o.controller.name().into(),
                points: f(o),
                color: PALETTE[i % PALETTE.len()],
                style: Style::Line,
            })
            .collect()
    };
    let bound = mission.office.tracking_bound_m;
    let end = outcomes
        .iter()
        .map(|o| o.run.duration_s())
        .fold(0.0, f64::max);
    let mut leads = series(&|o| {
        o.run
            .frames
            .iter()
            .map(|f| (f.time_s, f.positions_m[base] - f.references_m[base]))
            .collect()
    });
    for b in [bound, -bound] {
        leads.push(Series {
            label: if b > 0.0 {
                "bound".into()
            } else {
                String::new()
            },
            points: vec![(0.0, b), (end, b)],
            color: crate::plot::INK,
            style: Style::Dashed,
        });
    }
    let delivered = series(&|o| {
        let means = mission.base_step_means(&o.run, |p| utility.value(mission.map.snr(p)));
        let mut total = 0.0;
        let mut points = vec![(0.0, 0.0)];
        for (w, mean) in o.run.frames.windows(2).zip(means) {
            total += mean * (w[1].time_s - w[0].time_s);
            points.push((w[1].time_s, total));
        }
        points
    });
    let panels = [
        Panel {
            y_label: "lead Delta (m)".into(),
            series: leads,
        },
        Panel {
            y_label: "packets delivered".into(),
            series: delivered,
        },
    ];
    for figure in figures {
        stacked(
            figure,
            &format!(
                "{}: the base robot's lead on its reference, and the packets it delivers",
                mission.office.name
            ),
            "time (s)",
            &panels,
        )?;
    }
    Ok(())
}

/// Snapshots of the office during the last run.
fn office_figure(figures: &[PathBuf], mission: &Mission, outcomes: &[&Outcome]) -> Result<()> {
    let base = mission.office.base_robot;
    let world = mission.reference.world();
    let last = outcomes.last().expect("the nominal at least");
    let frames = &last.run.frames;
    let shots: Vec<Snapshot> = (0..6)
        .map(|k| {
            let f = &frames[(frames.len() - 1) * k / 5];
            Snapshot {
                caption: format!("t = {:.1} s", f.time_s),
                robots: world.positions(&f.positions_m),
                links: looks(world, &f.positions_m),
            }
        })
        .collect();
    for floor in figures {
        scene::snapshots(
            floor,
            &format!(
                "{}: {} run (robot {base} talks to the base station at ({}, {}))",
                mission.office.name,
                last.controller,
                mission.office.base_station[0],
                mission.office.base_station[1]
            ),
            world,
            &shots,
            3,
        )?;
    }
    Ok(())
}

fn print_table(s: &Report, out: &Path) -> Result<()> {
    let mut text = format!(
        "camp demo: {} — {} robots; robot {} talks to the base station (mean SNR {:.1} dB along \
         its path) and may stray {} m from its reference.\n\
         The coordinator's plan: {:.1} s of motion, found and verified in {:.0} ms (RRT seed {}; \
         radio map seed {}).\n\n",
        s.mission,
        s.robots,
        s.base_robot,
        s.mean_snr_db,
        s.tracking_bound_m,
        s.plan_duration_s,
        1e3 * s.planning_s,
        s.plan_seed,
        s.radio_seed,
    );
    text += &format!(
        "{:<18} {:>10} {:>8} {:>13} {:>10} {:>12} {:>10} {:>7} {:>11}\n",
        "base controller",
        "packets/s",
        "gain",
        "other fading",
        "connected",
        "max |Delta|",
        "local SNR",
        "stands",
        "vetoes b/c",
    );
    for r in &s.evaluation.runs {
        let gain = match r.throughput_gain_percent {
            _ if r.controller == BaseController::Constant.name() => "nominal".to_string(),
            Some(g) => format!("{g:+.1} %"),
            None => "n/a".to_string(),
        };
        text += &format!(
            "{:<18} {:>10.2} {:>8} {:>13.2} {:>8.1} % {:>10.3} m {:>7.1} dB {:>5.0} % {:>11}\n",
            r.controller,
            r.throughput_packets_per_s,
            gain,
            r.refaded_throughput_packets_per_s,
            100.0 * r.connected_fraction,
            r.max_tracking_error_m[s.base_robot],
            r.local_mean_snr_db,
            100.0 * r.stand_fraction,
            format!("{}/{}", r.vetoes_bound, r.vetoes_connectivity),
        );
    }
    let unguarded: Vec<String> = s.evaluation.runs[1..]
        .iter()
        .filter_map(|r| {
            let f = r.bound_only_connected_fraction?;
            Some(format!("{} {:.1} %", r.controller, 100.0 * f))
        })
        .collect();
    text += &format!(
        "\nother fading: the same motion on {REFADED_DRAWS} maps with the fading drawn afresh \
         (same path loss and shadowing), packets/s: what a controller earns from where and when \
         it stood, not from the fading it saw.\nlocal SNR: the local mean SNR (path loss and \
         shadowing) where the base robot was, averaged over time.\nvetoes b/c: steps the guard \
         refused for the tracking bound / for connectivity.\n"
    );
    text += &format!(
        "\nEvery step of every run was checked exactly for connectivity (of the robots' points on \
         their paths); the other robots stay on their references.\nWith a guard that keeps the tracking bound only, the same controllers \
         keep the group connected for {} of the steps.\nThe differential-drive bodies keep within \
         {:.1} cm of their path points.\nOutputs in {}: summary.json, runs.csv, tracking.svg/png, \
         office.svg/png and a viewer page per run (view-*.html).\n",
        unguarded.join(", "),
        100.0 * s.evaluation.max_body_error_m,
        out.display()
    );
    emit(&text)
}
