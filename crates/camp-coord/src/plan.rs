//! Plan files (JSON, described in docs/formats.md): what a planner found, and the timed plan
//! and trajectories a plan becomes under speed bounds.

use serde::{Deserialize, Serialize};

use crate::geometry::Point;
use crate::verify::{PlanError, check_shape};
use crate::world::World;

/// A planner's answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Solved, a least-outage plan, proven infeasible, or gave up.
    pub status: PlanStatus,
    /// Which planner.
    pub method: Method,
    /// The problem it solved (a file without one is a connected plan's).
    #[serde(default)]
    pub objective: Objective,
    /// Configurations from the start to the goal (empty unless solved): entry `i` is robot
    /// `i`'s distance along its path, m. The plan is the straight moves between them.
    pub waypoints: Vec<Vec<f64>>,
    /// What it took (optional in a file: another tool's plan need not say).
    #[serde(default)]
    pub stats: PlanStats,
    /// Exact method: where the plan changes topology.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub switches: Vec<Switch>,
    /// Exact method, infeasible: why, in words (kept on the least-outage plan found next).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Every outage of the plan, timed at `speeds`, as the verifier measures them (empty for a
    /// connected plan).
    #[serde(default)]
    pub outages: Vec<Outage>,
    /// Least-outage plans: the robots' top speeds the outages are timed at, m/s.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub speeds: Vec<f64>,
    /// Least-outage plans: a lower bound on the longest outage of every plan, s, where one is
    /// known (the exact method's, for convex obstacles: its plan's, which is then optimal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower_bound_s: Option<f64>,
}

/// The problem a plan solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// Keep the group connected throughout (Definitions 6.1.1 and 6.4.1).
    #[default]
    Connected,
    /// The least longest outage, then the least total time disconnected, at the robots' top
    /// speeds (Section 7.1.1).
    LeastOutage,
}

/// A change of network topology on a plan of the exact method: at a waypoint the group is in
/// two cells at once, and gives up links of one for links of the other.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Switch {
    /// The waypoint where the switch happens.
    pub waypoint: usize,
    /// The topology before (`T0`, `Tk+`, `Tk-`; corridors counted from 0 below).
    pub from: String,
    /// The topology after.
    pub to: String,
    /// Links given up, robots as in the world.
    pub gives_up: Vec<[usize; 2]>,
    /// Links established.
    pub establishes: Vec<[usize; 2]>,
}

/// How a planner ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// The waypoints reach the goal, connected throughout.
    Solved,
    /// The waypoints reach the goal with the least outages a planner found (objective
    /// least-outage): the plan of another problem, not connected.
    LeastOutage,
    /// No plan exists (only the exact method can say so).
    Infeasible,
    /// A budget ran out first.
    GaveUp,
}

/// The planner that made a plan: camp's two by name, any other tool's by the name it gives,
/// kept as written.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(from = "String", into = "String")]
pub enum Method {
    /// The RRT of Section 6.3 (`rrt`).
    Rrt,
    /// The exact cell decomposition of Section 6.4 (`exact`).
    Exact,
    /// Another planner.
    Other(String),
}

impl From<String> for Method {
    fn from(name: String) -> Self {
        match name.as_str() {
            "rrt" => Method::Rrt,
            "exact" => Method::Exact,
            _ => Method::Other(name),
        }
    }
}

impl From<Method> for String {
    fn from(method: Method) -> Self {
        method.to_string()
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Method::Rrt => "rrt",
            Method::Exact => "exact",
            Method::Other(name) => name,
        })
    }
}

/// What a planner did; fields that do not apply to a method are left out.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PlanStats {
    /// Wall time, s (left out by `camp plan --no-timing`, so that runs compare byte for byte).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seconds: Option<f64>,
    /// RRT vertices.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodes: Option<usize>,
    /// RRT samples drawn.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iterations: Option<u64>,
    /// Outage detector queries.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outage_queries: Option<u64>,
    /// Links the outage detector followed along those queries' moves.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outage_links: Option<u64>,
    /// RRT: waypoints of the plan the trees gave, before shortcuts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tree_waypoints: Option<usize>,
    /// Exact method: cells explored.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cells_explored: Option<usize>,
    /// Exact method: cells on the solution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cells_on_path: Option<usize>,
    /// Exact method: n-cells in the explored graph (the thesis' count).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nearest_cells: Option<usize>,
    /// Exact method: slack programs solved.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adjacency_tests: Option<usize>,
    /// Exact least-outage search: every cell with an interior.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cells: Option<usize>,
    /// Exact least-outage search: the components of free space they form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub components: Option<usize>,
    /// Exact least-outage search: crossing programs solved.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crossing_tests: Option<usize>,
}

/// An interval of time during which the group is disconnected under a notion of connectivity,
/// as [`crate::outages::outages`] measures it and plan files list it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outage {
    /// When it starts, s since the start of the plan.
    pub start_s: f64,
    /// How long it lasts, s: 0 for an isolated instant, which only a move that takes no time
    /// can give (a line of sight that merely touches an obstacle is open, and a link is open
    /// at an instant only if it is open just before or just after it).
    pub duration_s: f64,
    /// The robots that robot 0 cannot reach at some time during it, ascending. Under local
    /// connectivity this may be empty: the group can stay connected while it loses the
    /// locality (Definition 6.4.1).
    pub cut_off: Vec<usize>,
    /// The links that are down and make the outage, ascending: under general connectivity
    /// every link between robot 0's side of the cut and the robots cut off; under local
    /// connectivity the neighbour links `{i, i+1}` that are down.
    pub down: Vec<[usize; 2]>,
    /// The obstacles whose interiors those links' lines of sight cross during it, ascending:
    /// over a stretch of positive length wherever it lasts, at the instant itself for one of
    /// duration 0.
    pub obstacles: Vec<usize>,
    /// Whether links are by radio: then those links are down because their budget through
    /// those obstacles (or through none, out of range) falls short. Absent by sight.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub by_radio: bool,
}

impl std::fmt::Display for Outage {
    /// One line: when, who is cut off, which links are down and what blocks them.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let end = self.start_s + self.duration_s;
        write!(
            f,
            "outage from {:.6} s to {end:.6} s ({:.6} s): ",
            self.start_s, self.duration_s
        )?;
        if self.cut_off.is_empty() {
            write!(f, "no robot cut off from robot 0")?;
        } else {
            write!(f, "robots {:?} cut off from robot 0", self.cut_off)?;
        }
        let links: Vec<String> = self.down.iter().map(|[i, j]| format!("{i}-{j}")).collect();
        write!(f, "; links {} down", links.join(", "))?;
        match (self.by_radio, self.obstacles.as_slice()) {
            (false, []) => write!(f, " (grazing)"),
            (false, [k]) => write!(f, ", blocked by obstacle {k}"),
            (false, ks) => write!(f, ", blocked by obstacles {ks:?}"),
            (true, []) => write!(f, ", out of radio range"),
            (true, [k]) => write!(
                f,
                ", short of their radio budget, passing through obstacle {k}"
            ),
            (true, ks) => write!(
                f,
                ", short of their radio budget, passing through obstacles {ks:?}"
            ),
        }
    }
}

/// The slowest top speed a robot may have, m/s: with it and
/// [`crate::geometry::MAX_COORDINATE`], every plan's duration is finite and sensible (the
/// range front ends take for speed bounds).
pub const MIN_SPEED: f64 = 1e-3;
/// The fastest top speed, m/s.
pub const MAX_SPEED: f64 = 1e3;

/// One robot's timed motion: samples at which it is at a waypoint or passes a path vertex,
/// moving at constant speed along its path in between.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The samples, in time order.
    pub samples: Vec<Sample>,
}

/// A robot at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Since the start, s.
    pub time_s: f64,
    /// Distance along its path, m.
    pub arc_length_m: f64,
    /// Position, m.
    pub x_m: f64,
    /// Position, m.
    pub y_m: f64,
    /// Speed until the next sample, m/s.
    pub speed_m_per_s: f64,
}

/// How long the straight move from `x` to `y` takes at the robots' top `speeds`: as long as
/// its slowest robot needs, the others slowed to arrive with it.
pub(crate) fn move_duration(x: &[f64], y: &[f64], speeds: &[f64]) -> f64 {
    x.iter()
        .zip(y)
        .zip(speeds)
        .map(|((a, b), v)| (b - a).abs() / v)
        .fold(0.0, f64::max)
}

/// A plan timed as fast as the speed bounds allow while keeping its curve in configuration
/// space: each straight move takes the longest any robot needs at its bound, and every robot
/// moves at constant speed during it. It owns its world, so that it can say where the robots
/// are at any instant.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPlan {
    world: World,
    waypoints: Vec<Vec<f64>>,
    times: Vec<f64>,
}

impl TimedPlan {
    /// Times `waypoints`, a plan for `world` (checked as [`check_shape`] does), at the robots'
    /// top `speeds`, m/s.
    ///
    /// # Panics
    /// Unless there is one positive speed per robot.
    pub fn new(world: World, waypoints: Vec<Vec<f64>>, speeds: &[f64]) -> Result<Self, PlanError> {
        check_shape(&world, &waypoints)?;
        assert!(
            speeds.len() == world.paths().len() && speeds.iter().all(|&v| v > 0.0),
            "one positive speed per robot"
        );
        let mut times = vec![0.0];
        for w in waypoints.windows(2) {
            times.push(times[times.len() - 1] + move_duration(&w[0], &w[1], speeds));
        }
        Ok(TimedPlan {
            world,
            waypoints,
            times,
        })
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The configurations.
    pub fn waypoints(&self) -> &[Vec<f64>] {
        &self.waypoints
    }

    /// When each waypoint is reached, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// How long the plan takes, s.
    pub fn duration(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// Where each robot is along its path at time `t`, m, and how fast it moves then, m/s: on
    /// the straight move between the waypoints around `t`. Before the start it is at the
    /// start, after the end at the goal, standing.
    pub fn at(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let (waypoints, times) = (&self.waypoints, &self.times);
        let n = waypoints[0].len();
        if waypoints.len() < 2 || t >= self.duration() {
            return (waypoints[waypoints.len() - 1].clone(), vec![0.0; n]);
        }
        if t < times[0] {
            return (waypoints[0].clone(), vec![0.0; n]);
        }
        let k = times
            .partition_point(|&w| w <= t)
            .clamp(1, waypoints.len() - 1);
        let (t0, t1) = (times[k - 1], times[k]);
        let g = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        let (a, b) = (&waypoints[k - 1], &waypoints[k]);
        (
            a.iter().zip(b).map(|(a, b)| a + g * (b - a)).collect(),
            a.iter().zip(b).map(|(a, b)| (b - a) / (t1 - t0)).collect(),
        )
    }

    /// Each robot's trajectory: a sample at every waypoint and wherever it passes a vertex of
    /// its path.
    pub fn trajectories(&self) -> Vec<Trajectory> {
        let (waypoints, times) = (&self.waypoints, &self.times);
        let mut breaks = Vec::new();
        self.world
            .paths()
            .iter()
            .enumerate()
            .map(|(r, path)| {
                let sample = |t: f64, s: f64, speed: f64| {
                    let p: Point = path.at(s);
                    Sample {
                        time_s: t,
                        arc_length_m: s,
                        x_m: p[0],
                        y_m: p[1],
                        speed_m_per_s: speed,
                    }
                };
                let mut samples = Vec::new();
                for (k, w) in waypoints.windows(2).enumerate() {
                    let (s, d, t0, dt) = (
                        w[0][r],
                        w[1][r] - w[0][r],
                        times[k],
                        times[k + 1] - times[k],
                    );
                    let speed = if dt > 0.0 { d.abs() / dt } else { 0.0 };
                    samples.push(sample(t0, s, speed));
                    path.breaks(s, d, &mut breaks);
                    samples.extend(
                        breaks
                            .iter()
                            .map(|&g| sample(t0 + g * dt, s + g * d, speed)),
                    );
                }
                let last = waypoints.len() - 1;
                samples.push(sample(self.duration(), waypoints[last][r], 0.0));
                Trajectory { samples }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Polyline;

    #[test]
    fn the_slowest_robot_sets_each_moves_duration() {
        let l = Polyline::new(vec![[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]).unwrap();
        let straight = Polyline::new(vec![[0.0, 5.0], [10.0, 5.0]]).unwrap();
        let world = World::new(vec![l, straight], vec![]).unwrap();
        let plan = vec![vec![0.0, 0.0], vec![7.0, 2.0], vec![7.0, 10.0]];
        let timed = TimedPlan::new(world, plan, &[1.0, 2.0]).unwrap();
        assert_eq!(timed.times(), [0.0, 7.0, 11.0]);
        // Robot 0 passes its corner at 3 m, 3 s in; robot 1 moves at 2/7 m/s, then 2 m/s.
        let robots = timed.trajectories();
        let corner = robots[0].samples[1];
        assert_eq!((corner.time_s, corner.x_m, corner.y_m), (3.0, 3.0, 0.0));
        assert!((robots[1].samples[0].speed_m_per_s - 2.0 / 7.0).abs() < 1e-15);
        assert_eq!(robots[1].samples[1].speed_m_per_s, 2.0);
        assert_eq!(robots[1].samples.last().unwrap().x_m, 10.0);
    }

    fn lines(lengths: &[f64]) -> World {
        let paths = lengths
            .iter()
            .enumerate()
            .map(|(r, &l)| Polyline::new(vec![[0.0, r as f64], [l, r as f64]]).unwrap())
            .collect();
        World::new(paths, vec![]).unwrap()
    }

    #[test]
    fn timed_plans_give_positions_and_speeds_between_waypoints() {
        let plan = vec![vec![0.0, 0.0], vec![2.0, 1.0], vec![2.0, 3.0]];
        let timed = TimedPlan::new(lines(&[2.0, 3.0]), plan, &[1.0, 1.0]).unwrap();
        assert_eq!(timed.times(), [0.0, 2.0, 4.0]);
        assert_eq!(timed.at(1.0), (vec![1.0, 0.5], vec![1.0, 0.5]));
        assert_eq!(timed.at(3.0), (vec![2.0, 2.0], vec![0.0, 1.0]));
        assert_eq!(timed.at(9.0), (vec![2.0, 3.0], vec![0.0, 0.0]));
        assert_eq!(timed.at(-1.0), (vec![0.0, 0.0], vec![0.0, 0.0]));
        // At the start the robots already move.
        assert_eq!(timed.at(0.0), (vec![0.0, 0.0], vec![1.0, 0.5]));
        // A waypoint reached twice at once (a zero-length move) is passed over.
        let stutter = vec![vec![0.0], vec![1.0], vec![1.0], vec![3.0]];
        let timed = TimedPlan::new(lines(&[3.0]), stutter, &[2.0]).unwrap();
        assert_eq!(timed.times(), [0.0, 0.5, 0.5, 1.5]);
        assert_eq!(timed.at(0.5), (vec![1.0], vec![2.0]));
        assert_eq!(timed.at(1.0), (vec![2.0], vec![2.0]));
    }

    #[test]
    fn only_a_plan_for_the_world_is_timed() {
        let world = lines(&[2.0, 3.0]);
        let short = vec![vec![0.0, 0.0], vec![2.0, 2.0]];
        assert!(matches!(
            TimedPlan::new(world, short, &[1.0, 1.0]),
            Err(PlanError::Endpoint { which: "last", .. })
        ));
    }

    #[test]
    fn plans_round_trip_through_json_without_unused_fields() {
        let plan = Plan {
            status: PlanStatus::Solved,
            method: Method::Rrt,
            waypoints: vec![vec![0.0, 0.0], vec![1.0, 2.0]],
            stats: PlanStats {
                seconds: Some(0.5),
                nodes: Some(3),
                ..PlanStats::default()
            },
            switches: Vec::new(),
            reason: None,
            objective: Objective::Connected,
            outages: Vec::new(),
            speeds: Vec::new(),
            lower_bound_s: None,
        };
        let text = serde_json::to_string(&plan).unwrap();
        assert!(
            text.contains(r#""status":"solved""#)
                && text.contains(r#""objective":"connected""#)
                && text.contains(r#""outages":[]"#)
                && !text.contains("cells")
                && !text.contains("switches")
                && !text.contains("speeds"),
            "{text}"
        );
        assert_eq!(serde_json::from_str::<Plan>(&text).unwrap(), plan);
        // Another tool's plan: any method name, kept as given; no stats needed.
        let foreign = r#"{"status":"solved","method":"my-planner 2.1","waypoints":[[0.0]]}"#;
        let plan: Plan = serde_json::from_str(foreign).unwrap();
        assert_eq!(plan.method, Method::Other("my-planner 2.1".into()));
        assert_eq!(plan.stats, PlanStats::default());
        assert!(
            serde_json::to_string(&plan)
                .unwrap()
                .contains(r#""method":"my-planner 2.1""#)
        );
    }
}
