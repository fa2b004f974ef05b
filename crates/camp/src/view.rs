//! `camp view`: one self-contained HTML file that animates robots keeping (or losing) their
//! lines of sight, with a time slider, and for two or three robots the configuration space
//! with the plan drawn through the sampled C-obstacles.
//!
//! The geometry is decided here, by `camp-coord`'s exact predicates, and handed to the page as
//! data: robots move in straight lines at constant speed between frames (the frames include
//! every waypoint and every path vertex a robot passes, so the page's linear interpolation is
//! exact), and each link carries the times at which it opens or closes, found by sampling and
//! bisection to 1e-12 of a frame. A link that closes and opens again between two samples (a
//! line of sight grazing a corner for less than a thousandth of the scene's size of motion) is
//! not shown. The page only looks things up; it computes no geometry of its own.

use std::path::PathBuf;

use anyhow::Result;
use camp_coord::connectivity::{Connectivity, Links};
use camp_coord::geometry::{Point, Polygon};
use camp_coord::plan::{Method, state_at, timed};
use camp_coord::verify::check_shape;
use camp_coord::world::World;
use clap::Args;
use serde::Serialize;

use crate::coord::{ConnectivityArg, SpeedArgs, load_plan, read_scenario};
use crate::{BadInput, check_outputs, emit, write_output};

/// The page, with `__CAMP_MOVIE__` where the data goes.
const TEMPLATE: &str = include_str!("../assets/view.html");
const SLOT: &str = "__CAMP_MOVIE__";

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
    /// The connectivity the configuration-space view shades [default: local for exact plans,
    /// general otherwise].
    #[arg(long, value_enum)]
    pub connectivity: Option<ConnectivityArg>,
    /// Samples per axis of the configuration-space view (2 or 3 robots) [default: 200 for two
    /// robots, 40 for three].
    #[arg(long, value_name = "N")]
    pub grid: Option<usize>,
}

/// What the page animates.
#[derive(Debug, Clone, Serialize)]
pub struct Movie {
    /// The heading.
    pub title: String,
    /// A line under it: what is shown.
    pub subtitle: String,
    /// Each robot's path, m.
    pub paths: Vec<Vec<Point>>,
    /// The obstacles' vertices, m.
    pub obstacles: Vec<Vec<Point>>,
    /// Frame times, s, increasing from 0.
    pub times: Vec<f64>,
    /// `positions[frame][robot]`, m; straight lines at constant speed in between.
    pub positions: Vec<Vec<Point>>,
    /// Every pair of robots, with the times its line of sight changes.
    pub links: Vec<LinkTrack>,
    /// The configuration-space view, for two or three robots following a plan.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cspace: Option<CSpace>,
    /// A base station and the robot that talks to it, drawn with their radio link.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub station: Option<Station>,
    /// Values shown beside the clock, one per frame, each shown for the frame nearest the
    /// slider's time.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub readouts: Vec<Readout>,
}

/// A base station in the workspace.
#[derive(Debug, Clone, Serialize)]
pub struct Station {
    /// Where it stands, m.
    pub at: Point,
    /// The robot it talks to.
    pub robot: usize,
}

/// A value per frame, shown as `label value unit` (e.g. the SNR of the base-station link).
#[derive(Debug, Clone, Serialize)]
pub struct Readout {
    /// What it is.
    pub label: String,
    /// Its unit.
    pub unit: String,
    /// Its value at each frame.
    pub values: Vec<f64>,
}

/// One pair of robots' line of sight over time.
#[derive(Debug, Clone, Serialize)]
pub struct LinkTrack {
    /// The two robots.
    pub robots: [usize; 2],
    /// `(time_s, open)`: the state from that time on; the first entry is at time 0.
    pub changes: Vec<(f64, bool)>,
}

/// The plan in configuration space, over the C-obstacles sampled on a grid.
#[derive(Debug, Clone, Serialize)]
pub struct CSpace {
    /// Each path's length: the box's sides, m.
    pub lengths: Vec<f64>,
    /// Samples per axis.
    pub grid: usize,
    /// The notion the shading follows: "general" or "local".
    pub notion: &'static str,
    /// One character per cell, '1' where the cell's centre is not connected; cell
    /// `(i, j, k)` is at `i + grid * (j + grid * k)`.
    pub blocked: String,
    /// The plan's configurations, m.
    pub waypoints: Vec<Vec<f64>>,
    /// When the robots reach each, s.
    pub waypoint_times: Vec<f64>,
}

/// A motion as frames: the times, and where each robot is at each.
pub type Frames = (Vec<f64>, Vec<Vec<Point>>);

impl Movie {
    /// The movie of `world`'s robots at `positions` (a row per frame, at `times`), with every
    /// line of sight tracked between frames ([`link_tracks`], sampled every thousandth of the
    /// scene's diagonal).
    pub fn of(
        world: &World,
        title: String,
        subtitle: String,
        (times, positions): Frames,
        cspace: Option<CSpace>,
    ) -> Movie {
        let b = world.bounds();
        let step = (b.max[0] - b.min[0]).hypot(b.max[1] - b.min[1]) / 1000.0;
        Movie {
            title,
            subtitle,
            paths: world
                .paths()
                .iter()
                .map(|p| p.vertices().to_vec())
                .collect(),
            obstacles: world
                .obstacles()
                .iter()
                .map(|o| o.vertices().to_vec())
                .collect(),
            links: link_tracks(&times, &positions, world.obstacles(), step),
            times,
            positions,
            cspace,
            station: None,
            readouts: Vec::new(),
        }
    }

    /// The page: the template with this movie inlined as JSON.
    pub fn html(&self) -> Result<String> {
        // No `<` may reach the script element (`</script>`, `<!--` change how it parses):
        // JSON strings may spell it, and `>` and `&`, as \u escapes.
        let json = serde_json::to_string(self)?
            .replace('<', "\\u003c")
            .replace('>', "\\u003e")
            .replace('&', "\\u0026");
        Ok(TEMPLATE.replacen(SLOT, &json, 1))
    }
}

/// A plan's motion as frames: the union of every robot's trajectory samples, so each robot
/// moves on one straight piece of its path at constant speed between two frames.
pub fn frames(world: &World, waypoints: &[Vec<f64>], speeds: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (waypoint_times, robots) = timed(world, waypoints, speeds);
    let mut times: Vec<f64> = robots
        .iter()
        .flat_map(|r| r.samples.iter().map(|s| s.time_s))
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    (times, waypoint_times)
}

/// Each pair's line of sight along frames of straight moves: sampled so that no robot moves
/// more than `step` m between samples, and each change between two samples located by
/// bisection.
pub fn link_tracks(
    times: &[f64],
    positions: &[Vec<Point>],
    obstacles: &[Polygon],
    step: f64,
) -> Vec<LinkTrack> {
    let n = positions.first().map_or(0, Vec::len);
    let at = |k: usize, g: f64| -> Vec<Point> {
        positions[k]
            .iter()
            .zip(&positions[k + 1])
            .map(|(a, b)| [a[0] + g * (b[0] - a[0]), a[1] + g * (b[1] - a[1])])
            .collect()
    };
    let open = |p: &[Point], i: usize, j: usize| !obstacles.iter().any(|o| o.blocks(p[i], p[j]));
    let first = Links::of(&positions[0], obstacles);
    let mut tracks: Vec<LinkTrack> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| [i, j]))
        .map(|[i, j]| LinkTrack {
            robots: [i, j],
            changes: vec![(0.0, first.has(i, j))],
        })
        .collect();
    for k in 0..times.len().saturating_sub(1) {
        let moved = positions[k]
            .iter()
            .zip(&positions[k + 1])
            .map(|(a, b)| (b[0] - a[0]).hypot(b[1] - a[1]))
            .fold(0.0, f64::max);
        let samples = (moved / step).ceil().max(1.0) as usize;
        let (t0, dt) = (times[k], times[k + 1] - times[k]);
        let mut before = 0.0;
        for s in 1..=samples {
            let after = s as f64 / samples as f64;
            let p = at(k, after);
            for track in &mut tracks {
                let [i, j] = track.robots;
                let was = track
                    .changes
                    .last()
                    .expect("every track starts with its state")
                    .1;
                if open(&p, i, j) == was {
                    continue;
                }
                // The state flips in (lo, hi]: halve until the bracket is 1e-12 of the frame.
                let (mut lo, mut hi) = (before, after);
                while hi - lo > 1e-12 {
                    let mid = 0.5 * (lo + hi);
                    if open(&at(k, mid), i, j) == was {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                track.changes.push((t0 + hi * dt, !was));
            }
            before = after;
        }
    }
    tracks
}

/// The C-obstacles of `notion` sampled at cell centres of a `grid`-per-axis box: whether each
/// cell's centre is not connected, cell `(i, j, k)` at `i + grid * (j + grid * k)`.
pub fn sample_cspace(world: &World, notion: Connectivity, grid: usize) -> Vec<bool> {
    let lengths = world.goal();
    let cells = grid.pow(lengths.len() as u32);
    let mut x = vec![0.0; lengths.len()];
    (0..cells)
        .map(|c| {
            let mut rest = c;
            for (xi, l) in x.iter_mut().zip(&lengths) {
                *xi = ((rest % grid) as f64 + 0.5) / grid as f64 * l;
                rest /= grid;
            }
            !world.free(&x, notion)
        })
        .collect()
}

/// The frames of `world` following `waypoints` at the given top speeds (times, and where
/// each robot is), and its configuration space if asked for.
pub fn plan_movie(
    world: &World,
    waypoints: &[Vec<f64>],
    speeds: &[f64],
    cspace: Option<(Connectivity, usize)>,
) -> (Frames, Option<CSpace>) {
    let (times, waypoint_times) = frames(world, waypoints, speeds);
    let positions: Vec<Vec<Point>> = times
        .iter()
        .map(|&t| world.positions(&state_at(waypoints, &waypoint_times, t).0))
        .collect();
    let cspace = cspace.map(|(notion, grid)| CSpace {
        lengths: world.goal(),
        grid,
        notion: match notion {
            Connectivity::General => "general",
            Connectivity::Local => "local",
        },
        blocked: sample_cspace(world, notion, grid)
            .iter()
            .map(|&b| if b { '1' } else { '0' })
            .collect(),
        waypoints: waypoints.to_vec(),
        waypoint_times,
    });
    ((times, positions), cspace)
}

/// `camp view`.
pub fn run(args: &ViewArgs) -> Result<()> {
    let mut inputs = vec![("the scenario", args.scenario.as_path())];
    inputs.extend(args.plan.iter().map(|p| ("the plan", p.as_path())));
    check_outputs(&inputs, &[("--output", &args.output)])?;
    let scenario = read_scenario(&args.scenario)?;
    let world = crate::coord::world_of(&scenario, &args.scenario)?;
    let n = world.paths().len();
    let speeds = args.speeds.resolve(n)?;
    let (waypoints, what, notion) = match args.plan.as_deref() {
        Some(file) => {
            let plan = load_plan(file)?;
            check_shape(&world, &plan.waypoints)
                .map_err(|e| BadInput(format!("{}: {e}", file.display())))?;
            let (method, notion) = match &plan.method {
                Method::Exact => ("the exact planner".to_string(), Connectivity::Local),
                Method::Rrt => ("the RRT".to_string(), Connectivity::General),
                Method::Other(name) => (name.clone(), Connectivity::General),
            };
            (
                plan.waypoints.clone(),
                format!("{method}'s plan, {} waypoints", plan.waypoints.len()),
                notion,
            )
        }
        None => (
            vec![vec![0.0; n], world.goal()],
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
    let (frames, cspace) = plan_movie(&world, &waypoints, &speeds, grid.map(|g| (notion, g)));
    let duration = frames.0.last().copied().unwrap_or(0.0);
    let name = if scenario.name.is_empty() {
        args.scenario.display().to_string()
    } else {
        scenario.name.clone()
    };
    let subtitle = format!("{what}; {duration:.1} s at the robots' top speeds");
    let movie = Movie::of(&world, name, subtitle, frames, cspace);
    write_output(Some(&args.output), movie.html()?.as_bytes())?;
    emit(&format!(
        "wrote {} ({n} robots, {duration:.1} s)\n",
        args.output.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use camp_coord::geometry::Polyline;

    fn world() -> World {
        let low = Polyline::new(vec![[0.0, 0.0], [4.0, 0.0]]).expect("two distinct vertices");
        let high = Polyline::new(vec![[0.0, 2.0], [4.0, 2.0]]).expect("two distinct vertices");
        let block =
            Polygon::new(vec![[1.5, 0.5], [2.5, 0.5], [2.5, 1.5], [1.5, 1.5]]).expect("a square");
        World::new(vec![low, high], vec![block]).expect("paths clear of the block")
    }

    #[test]
    fn a_link_closes_and_opens_where_the_geometry_says() {
        // Robot 1 waits at (0, 2) while robot 0 drives under the block, then robot 1 drives.
        let w = world();
        let plan = vec![vec![0.0, 0.0], vec![4.0, 0.0], vec![4.0, 4.0]];
        let (frames, _) = plan_movie(&w, &plan, &[1.0, 1.0], None);
        let movie = Movie::of(&w, String::new(), String::new(), frames, None);
        assert_eq!(movie.times.first(), Some(&0.0));
        assert_eq!(movie.times.last(), Some(&8.0));
        let track = &movie.links[0];
        assert_eq!(track.robots, [0, 1]);
        // Closed when the line from (0, 2) to (s, 0) meets the block's corner (1.5, 0.5):
        // s = 1.5 * 2 / 1.5 = 2.
        assert_eq!(track.changes[0], (0.0, true));
        assert!(
            (track.changes[1].0 - 2.0).abs() < 1e-9,
            "{:?}",
            track.changes
        );
        assert!(!track.changes[1].1);
        // Opened again when robot 1 at (s, 2) sees (4, 0) past the corner (2.5, 1.5):
        // the line through (4, 0) and (2.5, 1.5) reaches y = 2 at x = 2, 4 s + 2 s in.
        let reopen = track.changes[2];
        assert!(
            reopen.1 && (reopen.0 - 6.0).abs() < 1e-9,
            "{:?}",
            track.changes
        );
        assert_eq!(track.changes.len(), 3);
        assert_eq!(movie.positions.last(), Some(&vec![[4.0, 0.0], [4.0, 2.0]]));
    }

    #[test]
    fn the_sampled_cspace_matches_the_world_cell_by_cell() {
        let w = world();
        let grid = 8;
        let blocked = sample_cspace(&w, Connectivity::General, grid);
        assert_eq!(blocked.len(), grid * grid);
        for (c, &b) in blocked.iter().enumerate() {
            let x = [
                ((c % grid) as f64 + 0.5) * 0.5,
                ((c / grid) as f64 + 0.5) * 0.5,
            ];
            assert_eq!(b, !w.free(&x, Connectivity::General), "cell {c}");
        }
        assert!(blocked.contains(&true) && blocked.contains(&false));
    }

    #[test]
    fn the_page_holds_the_movie_once_and_no_closing_script_tag_from_data() {
        let w = world();
        let (frames, cspace) = plan_movie(
            &w,
            &[vec![0.0, 0.0], w.goal()],
            &[1.0, 1.0],
            Some((Connectivity::General, 4)),
        );
        let title = "<!--<script></script><b>&amp;".to_string();
        let movie = Movie::of(&w, title, String::new(), frames, cspace);
        let html = movie.html().expect("serialisable");
        assert!(!html.contains(SLOT));
        assert_eq!(TEMPLATE.matches(SLOT).count(), 1);
        for tag in ["</script>", "<script", "<!--", "<b>"] {
            assert_eq!(
                html.matches(tag).count(),
                TEMPLATE.matches(tag).count(),
                "{tag}"
            );
        }
        // The data still reads back as the movie's JSON.
        let open = "type=\"application/json\">";
        let start = html.find(open).expect("the data element") + open.len();
        let end = start + html[start..].find("</script>").expect("its end");
        let back: serde_json::Value = serde_json::from_str(&html[start..end]).expect("JSON");
        assert_eq!(back["title"], "<!--<script></script><b>&amp;");
    }
}
