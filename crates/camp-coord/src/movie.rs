//! What a viewer animates: robots moving along their paths in frames, every link (by sight or
//! by radio) with the exact times it opens and closes, and for two or three robots the
//! configuration space.
//!
//! Robots move in straight lines at constant speed between frames (a plan's frames include
//! every waypoint and every path vertex a robot passes, so linear interpolation between them is
//! exact). Each link's changes come from the verifier's free intervals over each frame
//! ([`Verifier::free_along`]), the roots of the polynomials that decide the line of sight, so
//! a blockage however short is shown. A page only has to look things up.

use serde::Serialize;

use crate::connectivity::{Connectivity, pairs};
use crate::geometry::Point;
use crate::outages::Outage;
use crate::plan::TimedPlan;
use crate::radio::RadioLinks;
use crate::verify::Verifier;
use crate::world::World;

/// What a viewer animates.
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
    /// Every pair of robots, with the times its link changes.
    pub links: Vec<LinkTrack>,
    /// Links by radio: how to draw their margins.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radio: Option<RadioView>,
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
    /// A plan's outages ([`crate::outages::outages`]), marked on the time line.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub outages: Vec<Outage>,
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

/// One pair of robots' link over time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkTrack {
    /// The two robots.
    pub robots: [usize; 2],
    /// `(time_s, open)`: the state from that time on; the first entry is at time 0.
    pub changes: Vec<(f64, bool)>,
    /// By radio, `(time_s, dB)`: what the obstacles between the two absorb from that time on
    /// (JSON `null` through an opaque one); the first entry is at time 0. Empty by sight.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub walls_db: Vec<(f64, f64)>,
}

/// What a viewer needs to draw each radio link's margin over its threshold: at distance `d`
/// through walls absorbing `W` dB it is `margin_at_db - 10 n log10(max(d, d0) / d0) - W`.
#[derive(Debug, Clone, Serialize)]
pub struct RadioView {
    /// The margin of a link of `min_distance_m` through no wall, dB.
    pub margin_at_db: f64,
    /// `n`.
    pub path_loss_exponent: f64,
    /// `d0`, below which the loss stops growing, m.
    pub min_distance_m: f64,
}

impl RadioView {
    /// The view of `radio`'s margins.
    pub fn of(radio: &RadioLinks) -> Self {
        let d0 = radio.budget.min_distance_m;
        RadioView {
            margin_at_db: radio.margin_db(d0, 0.0),
            path_loss_exponent: radio.budget.path_loss_exponent,
            min_distance_m: d0,
        }
    }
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
    /// line of sight tracked exactly between frames ([`link_tracks`]).
    pub fn of(
        world: &World,
        title: String,
        subtitle: String,
        (times, positions): Frames,
        cspace: Option<CSpace>,
    ) -> Movie {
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
            links: link_tracks(world, &times, &positions),
            radio: world.radio().map(RadioView::of),
            times,
            positions,
            cspace,
            station: None,
            readouts: Vec::new(),
            outages: Vec::new(),
        }
    }
}

/// The viewer page, with `__CAMP_MOVIE__` where the data goes.
const TEMPLATE: &str = include_str!("../assets/view.html");
const SLOT: &str = "__CAMP_MOVIE__";

impl Movie {
    /// The movie as one self-contained HTML page that animates it, with a time slider (and
    /// for two or three robots the configuration space); it needs no network.
    pub fn page(&self) -> String {
        // No `<` may reach the script element (`</script>`, `<!--` change how it parses):
        // JSON strings may spell it, and `>` and `&`, as \u escapes.
        let json = serde_json::to_string(self)
            .expect("a movie is plain data")
            .replace('<', "\\u003c")
            .replace('>', "\\u003e")
            .replace('&', "\\u0026");
        TEMPLATE.replacen(SLOT, &json, 1)
    }
}

/// A timed plan's frame times: the union of every robot's trajectory samples, so that each
/// robot moves on one straight piece of its path at constant speed between two frames.
pub fn frames(plan: &TimedPlan) -> Vec<f64> {
    let mut times: Vec<f64> = plan
        .trajectories()
        .iter()
        .flat_map(|r| r.samples.iter().map(|s| s.time_s))
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

/// Each pair's link along frames of straight moves past `world`'s obstacles: its state at the
/// first frame, then every time it closes or opens, exactly, and by radio every time its
/// walls change.
pub fn link_tracks(world: &World, times: &[f64], positions: &[Vec<Point>]) -> Vec<LinkTrack> {
    let verifier = Verifier::new(world, Connectivity::General);
    let n = positions.first().map_or(0, Vec::len);
    let last = positions.len().saturating_sub(1);
    pairs(n)
        .map(|[i, j]| {
            let (mut changes, mut walls_db) = (Vec::<(f64, bool)>::new(), Vec::new());
            // A lone frame is a move that stays there.
            for k in 0..last.max(1) {
                let next = (k + 1).min(last);
                let ends = (
                    [positions[k][i], positions[next][i]],
                    [positions[k][j], positions[next][j]],
                );
                let free = verifier.free_along(ends.0, ends.1);
                let (t0, dt) = (times[k], times[next] - times[k]);
                for (g, db) in verifier.walls_along(ends.0, ends.1) {
                    if walls_db.last().is_none_or(|&(_, was)| was != db) {
                        walls_db.push((t0 + g * dt, db));
                    }
                }
                let mut set = |g: f64, open: bool| {
                    if changes.last().is_none_or(|&(_, was)| was != open) {
                        changes.push((t0 + g * dt, open));
                    }
                };
                set(0.0, free.first().is_some_and(|iv| iv[0] == 0.0));
                for iv in &free {
                    set(iv[0], true);
                    if iv[1] < 1.0 {
                        set(iv[1], false);
                    }
                }
            }
            LinkTrack {
                robots: [i, j],
                changes,
                walls_db,
            }
        })
        .collect()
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

/// A timed plan's frames (times, and where each robot is), and its configuration space
/// sampled on a grid if asked for.
pub fn plan_movie(
    plan: &TimedPlan,
    cspace: Option<(Connectivity, usize)>,
) -> (Frames, Option<CSpace>) {
    let world = plan.world();
    let times = frames(plan);
    let positions: Vec<Vec<Point>> = times
        .iter()
        .map(|&t| world.positions(&plan.at(t).0))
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
        waypoints: plan.waypoints().to_vec(),
        waypoint_times: plan.times().to_vec(),
    });
    ((times, positions), cspace)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{block, line};

    fn world() -> World {
        World::new(
            vec![line(0.0, 4.0), line(2.0, 4.0)],
            vec![block(1.5, 2.5, 0.5, 1.5)],
        )
        .expect("paths clear of the block")
    }

    #[test]
    fn a_link_closes_and_opens_where_the_geometry_says() {
        // Robot 1 waits at (0, 2) while robot 0 drives under the block, then robot 1 drives.
        let w = world();
        let plan = vec![vec![0.0, 0.0], vec![4.0, 0.0], vec![4.0, 4.0]];
        let timed = TimedPlan::new(w.clone(), plan, &[1.0, 1.0]).expect("a plan for the world");
        let (frames, _) = plan_movie(&timed, None);
        let movie = Movie::of(&w, String::new(), String::new(), frames, None);
        assert_eq!(movie.times.first(), Some(&0.0));
        assert_eq!(movie.times.last(), Some(&8.0));
        let track = &movie.links[0];
        assert_eq!(track.robots, [0, 1]);
        // Closed when the line from (0, 2) to (s, 0) meets the block's corner (1.5, 0.5):
        // s = 1.5 * 2 / 1.5 = 2. Opened again when robot 1 at (s, 2) sees (4, 0) past the
        // corner (2.5, 1.5): the line through them reaches y = 2 at x = 2, 4 s + 2 s in.
        let [open, close, reopen] = track.changes[..] else {
            panic!("{:?}", track.changes);
        };
        assert_eq!(open, (0.0, true));
        assert!(!close.1 && (close.0 - 2.0).abs() < 1e-12, "{close:?}");
        assert!(reopen.1 && (reopen.0 - 6.0).abs() < 1e-12, "{reopen:?}");
        assert_eq!(movie.positions.last(), Some(&vec![[4.0, 0.0], [4.0, 2.0]]));
    }

    #[test]
    fn a_blockage_far_shorter_than_a_frame_is_shown_to_the_instant() {
        // Abreast past a square of side 1e-4 m midway between the paths: the vertical line of
        // sight crosses it for 1e-4 s of the 4 s, between two samples a thousandth of the
        // scene apart, which is what the viewer used to look at.
        let square = block(2.0 - 5e-5, 2.0 + 5e-5, 1.0 - 5e-5, 1.0 + 5e-5);
        let w = World::new(vec![line(0.0, 4.0), line(2.0, 4.0)], vec![square]).expect("clear");
        let timed = TimedPlan::new(w.clone(), vec![vec![0.0, 0.0], w.goal()], &[1.0, 1.0])
            .expect("a plan for the world");
        let (frames, _) = plan_movie(&timed, None);
        let track = &Movie::of(&w, String::new(), String::new(), frames, None).links[0];
        let [_, close, open] = track.changes[..] else {
            panic!("{:?}", track.changes);
        };
        assert!(
            !close.1 && (close.0 - (2.0 - 5e-5)).abs() < 1e-12,
            "{close:?}"
        );
        assert!(open.1 && (open.0 - (2.0 + 5e-5)).abs() < 1e-12, "{open:?}");
        // The verifier's static test agrees just inside and outside the blockage.
        let v = Verifier::new(&w, Connectivity::General);
        for (s, sees) in [(2.0 - 6e-5, true), (2.0, false), (2.0 + 6e-5, true)] {
            assert_eq!(v.free(&[s, s]), sees, "at {s}");
        }
    }

    #[test]
    fn a_single_frame_keeps_its_state() {
        let w = world();
        let track = &link_tracks(&w, &[0.0], &[vec![[2.0, 0.0], [2.0, 2.0]]])[0];
        assert_eq!(track.changes, [(0.0, false)]);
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
        let timed = TimedPlan::new(w.clone(), vec![vec![0.0, 0.0], w.goal()], &[1.0, 1.0])
            .expect("a plan for the world");
        let (frames, cspace) = plan_movie(&timed, Some((Connectivity::General, 4)));
        let title = "<!--<script></script><b>&amp;".to_string();
        let html = Movie::of(&w, title, String::new(), frames, cspace).page();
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
