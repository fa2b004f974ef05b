//! Every interval of disconnection on a timed plan, measured exactly: when it starts, how long
//! it lasts, who is cut off, and what blocks the lines of sight. (The [`crate::outage`]
//! detector finds a move's first outage for the planners; this measures all of a plan's.)
//!
//! It is the verifier's check ([`Verifier::plan`]) run to the end instead of stopping at the
//! first outage. On each straight piece of the plan every link's state changes only at the
//! ends of its free intervals (the roots of the polynomials that decide its line of sight),
//! so the graph is constant between two consecutive ends; the outages are the runs of
//! stretches and ends where it fails the notion (each waypoint by the exact static test),
//! merged where they touch, also across waypoints. A timed plan moves every robot at constant
//! speed along each piece, so a fraction `g` of piece `k` is the instant
//! `t_k + g (t_{k+1} - t_k)`. Outages the verifier passes as rounding (narrower than
//! [`crate::outage::RESOLUTION`] of a piece) are left out, and those it flags are all kept (an
//! isolated instant as one of duration 0): a plan has no outages exactly when the verifier
//! passes it. Touching outages are one: an isolated instant of connection is no use to the
//! group.

use std::collections::{BTreeSet, HashMap};

use serde::{Deserialize, Serialize};

use crate::connectivity::{Connectivity, Links, pairs};
pub use crate::plan::Outage;
use crate::plan::TimedPlan;
use crate::verify::{PlanError, Probe, Verifier, moves};
use crate::world::World;

/// What a least-outage plan minimises, in this order: its longest outage, then its total time
/// disconnected. (The robots cut off are reported with each outage, not weighed.)
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// The longest outage, s (0 for a connected plan).
    pub longest_s: f64,
    /// The total time disconnected, s.
    pub total_s: f64,
}

impl Cost {
    /// A connected plan's.
    pub const CONNECTED: Cost = Cost {
        longest_s: 0.0,
        total_s: 0.0,
    };

    /// The cost of a plan with these outages.
    pub fn of(outages: &[Outage]) -> Self {
        Cost {
            longest_s: outages.iter().map(|o| o.duration_s).fold(0.0, f64::max),
            total_s: outages.iter().map(|o| o.duration_s).sum(),
        }
    }

    /// The order of costs: by the longest outage, then the total.
    pub fn compare(&self, other: &Cost) -> std::cmp::Ordering {
        self.longest_s
            .total_cmp(&other.longest_s)
            .then(self.total_s.total_cmp(&other.total_s))
    }

    /// Whether this cost is lower than `other`.
    pub fn below(&self, other: &Cost) -> bool {
        self.compare(other).is_lt()
    }
}

/// Every maximal interval of time during which `plan`'s group is disconnected under `notion`,
/// in time order (empty exactly when [`Verifier::plan`] passes the plan's waypoints).
pub fn outages(plan: &TimedPlan, notion: Connectivity) -> Vec<Outage> {
    let verifier = Verifier::new(plan.world(), notion);
    let (waypoints, times) = (plan.waypoints(), plan.times());
    let mut spans = Vec::new();
    for (x, &t) in waypoints.iter().zip(times) {
        let graph = verifier.graph_at(x);
        if !notion.holds(&graph) {
            let probe = Probe {
                probe: 0.0,
                span: [0.0, 0.0],
                graph,
            };
            spans.push(verifier.span(&[probe], &mut Move::new(&verifier, x, x), |_| t));
        }
    }
    for (k, pair) in moves(waypoints).windows(2).enumerate() {
        let (x, y) = (&pair[0][..], &pair[1][..]);
        let (t0, t1) = (times[k], times.get(k + 1).copied().unwrap_or(times[k]));
        let time = |g: f64| if g >= 1.0 { t1 } else { t0 + g * (t1 - t0) };
        let free = verifier.free_links(x, y, None).expect("no deadline");
        let (_, runs) = verifier.failing_runs(x.len(), &free);
        let mut mv = Move::new(&verifier, x, y);
        spans.extend(runs.iter().map(|run| verifier.span(run, &mut mv, time)));
    }
    merge(spans, plan.world().radio().is_some())
}

/// What `camp verify --json` and Python's `camp.verify` say of a plan: the verifier's verdict
/// and, when it fails, every outage at the robots' speed bounds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Whether every point of the plan is connected.
    pub connected: bool,
    /// Straight pieces of the plan.
    pub segments: usize,
    /// Configurations the verifier tested (0 when it found an outage).
    pub tests: usize,
    /// The verifier's first outage, in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outage: Option<String>,
    /// Every outage, in time order (empty when connected).
    pub outages: Vec<Outage>,
}

/// The verdict on `waypoints` for `world` under `notion`, its outages timed at the robots'
/// top `speeds`, m/s: an error unless the waypoints are a plan for the world.
///
/// # Panics
/// Unless there is one positive speed per robot.
pub fn verdict(
    world: &World,
    waypoints: &[Vec<f64>],
    speeds: &[f64],
    notion: Connectivity,
) -> Result<Verdict, PlanError> {
    match Verifier::new(world, notion).plan(waypoints) {
        Ok(report) => Ok(Verdict {
            connected: true,
            segments: report.segments,
            tests: report.tests,
            outage: None,
            outages: Vec::new(),
        }),
        Err(e @ PlanError::Outage { .. }) => {
            let timed = TimedPlan::new(world.clone(), waypoints.to_vec(), speeds)?;
            Ok(Verdict {
                connected: false,
                segments: waypoints.len().saturating_sub(1),
                tests: 0,
                outage: Some(e.to_string()),
                outages: outages(&timed, notion),
            })
        }
        Err(e) => Err(e),
    }
}

/// A straight move from `x` by `d`, its robots' `breaks`, and the intervals over which each
/// obstacle alone leaves a link free, as far as they were needed.
struct Move<'a> {
    x: &'a [f64],
    d: Vec<f64>,
    breaks: Vec<Vec<f64>>,
    free: HashMap<([usize; 2], usize), Vec<[f64; 2]>>,
}

impl<'a> Move<'a> {
    fn new(verifier: &Verifier<'_>, x: &'a [f64], y: &[f64]) -> Self {
        let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| b - a).collect();
        Move {
            breaks: verifier.breaks(x, &d),
            x,
            d,
            free: HashMap::new(),
        }
    }
}

/// An outage while it is gathered: its times and sets.
struct Span {
    from: f64,
    to: f64,
    cut_off: BTreeSet<usize>,
    down: BTreeSet<[usize; 2]>,
    obstacles: BTreeSet<usize>,
}

impl Verifier<'_> {
    /// The stretches of the straight move from `x` to `y` over which the group fails the
    /// notion, as fractions of the move in order, those that touch merged: what [`outages`]
    /// finds on one piece, without saying who is cut off or why.
    pub fn disconnected(&self, x: &[f64], y: &[f64]) -> Vec<[f64; 2]> {
        let free = self.free_links(x, y, None).expect("no deadline");
        let (_, runs) = self.failing_runs(x.len(), &free);
        let mut spans: Vec<[f64; 2]> = Vec::new();
        for run in runs {
            let [a, b] = [run[0].span[0], run[run.len() - 1].span[1]];
            match spans.last_mut() {
                Some(last) if a <= last[1] => last[1] = last[1].max(b),
                _ => spans.push([a, b]),
            }
        }
        spans
    }

    /// The outage of a run of failing stretches of the move from `x` to `y`, whose fraction
    /// `g` is the instant `time(g)`.
    fn span(&self, run: &[Probe], mv: &mut Move<'_>, time: impl Fn(f64) -> f64) -> Span {
        let (first, last) = (run[0].span[0], run[run.len() - 1].span[1]);
        let mut span = Span {
            from: time(first),
            to: time(last),
            cut_off: BTreeSet::new(),
            down: BTreeSet::new(),
            obstacles: BTreeSet::new(),
        };
        let obstacles = self.world().obstacles().len();
        for probe in run {
            let reached = probe.graph.reached_from(0);
            let n = probe.graph.robots();
            span.cut_off
                .extend((0..n).filter(|&r| reached >> r & 1 == 0));
            for link in self.down_links(&probe.graph) {
                span.down.insert(link);
                let [a, b] = probe.span;
                if a == b {
                    let at: Vec<f64> = mv.x.iter().zip(&mv.d).map(|(p, d)| p + a * d).collect();
                    let p = self.world().positions(&at);
                    span.obstacles.extend(self.blockers(p[link[0]], p[link[1]]));
                    continue;
                }
                for k in 0..obstacles {
                    let free = mv
                        .free
                        .entry((link, k))
                        .or_insert_with(|| self.free_past(k, (mv.x, &mv.d, &mv.breaks), link));
                    if !free.iter().any(|iv| iv[0] <= a && b <= iv[1]) {
                        span.obstacles.insert(k);
                    }
                }
            }
        }
        span
    }

    /// The links down in `graph` that make it fail the notion (see [`Outage::down`]).
    fn down_links(&self, graph: &Links) -> Vec<[usize; 2]> {
        let n = graph.robots();
        match self.notion() {
            Connectivity::General => {
                let reached = graph.reached_from(0);
                let side = |r: usize| reached >> r & 1;
                pairs(n).filter(|&[i, j]| side(i) != side(j)).collect()
            }
            Connectivity::Local => (0..n.saturating_sub(1))
                .filter(|&i| !graph.has(i, i + 1))
                .map(|i| [i, i + 1])
                .collect(),
        }
    }
}

/// The spans as outages in time order, those that overlap or touch merged.
fn merge(mut spans: Vec<Span>, by_radio: bool) -> Vec<Outage> {
    spans.sort_by(|a, b| a.from.total_cmp(&b.from).then(a.to.total_cmp(&b.to)));
    let mut merged: Vec<Span> = Vec::new();
    for span in spans {
        match merged.last_mut() {
            Some(last) if span.from <= last.to => {
                last.to = last.to.max(span.to);
                last.cut_off.extend(span.cut_off);
                last.down.extend(span.down);
                last.obstacles.extend(span.obstacles);
            }
            _ => merged.push(span),
        }
    }
    merged
        .into_iter()
        .map(|s| Outage {
            start_s: s.from,
            duration_s: s.to - s.from,
            cut_off: s.cut_off.into_iter().collect(),
            down: s.down.into_iter().collect(),
            obstacles: s.obstacles.into_iter().collect(),
            by_radio,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::experiment::Generator;
    use crate::fixtures::{block, line, walled};
    use crate::geometry::Polyline;
    use crate::planner;
    use crate::scenario::{Corridors, Format, Scenario};
    use crate::verify::verify;

    fn timed(world: &World, waypoints: Vec<Vec<f64>>, speeds: &[f64]) -> TimedPlan {
        TimedPlan::new(world.clone(), waypoints, speeds).expect("a plan for the world")
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    /// Dense sampling of the static test agrees with `found`: every disconnected sample lies
    /// in an outage (to the sampling step), and every outage longer than two steps holds one.
    fn agrees_with_sampling(plan: &TimedPlan, notion: Connectivity, found: &[Outage]) {
        let samples = 10_000;
        let step = plan.duration() / samples as f64;
        let out: Vec<f64> = (0..samples)
            .map(|i| (i as f64 + 0.5) * step)
            .filter(|&t| !plan.world().free(&plan.at(t).0, notion))
            .collect();
        let within = |t: f64, o: &Outage| {
            o.start_s - 1e-9 * step <= t && t <= o.start_s + o.duration_s + 1e-9 * step
        };
        for &t in &out {
            assert!(found.iter().any(|o| within(t, o)), "{t} s not in {found:?}");
        }
        for o in found.iter().filter(|o| o.duration_s > 2.0 * step) {
            assert!(out.iter().any(|&t| within(t, o)), "{o:?} has no samples");
        }
    }

    #[test]
    fn a_dash_past_a_wall_is_cut_while_the_line_crosses_it() {
        // The line from (x, 0) to (x, 2) crosses the wall's interior for 4 < x < 5: at 1 m/s
        // from 4 s for 1 s, with or without a waypoint in the middle of it.
        let world = walled(9.0);
        for plan in [
            vec![vec![0.0, 0.0], vec![9.0, 9.0]],
            vec![vec![0.0, 0.0], vec![4.5, 4.5], vec![9.0, 9.0]],
        ] {
            let plan = timed(&world, plan, &[1.0, 1.0]);
            let found = outages(&plan, Connectivity::General);
            let [o] = &found[..] else { panic!("{found:?}") };
            assert!(close(o.start_s, 4.0) && close(o.duration_s, 1.0), "{o:?}");
            assert_eq!((&o.cut_off[..], &o.down[..]), (&[1][..], &[[0, 1]][..]));
            assert_eq!(o.obstacles, [0]);
            agrees_with_sampling(&plan, Connectivity::General, &found);
        }
        let plan = [vec![0.0, 0.0], vec![9.0, 9.0]];
        let v = verdict(&world, &plan, &[1.0, 1.0], Connectivity::General).expect("a plan");
        assert!(
            !v.connected && v.outage.is_some() && v.outages.len() == 1,
            "{v:?}"
        );
        assert_eq!(
            v.outages[0].to_string(),
            "outage from 4.000000 s to 5.000000 s (1.000000 s): robots [1] cut off from robot \
             0; links 0-1 down, blocked by obstacle 0"
        );
        let short = [vec![0.0, 0.0], vec![9.0, 8.0]];
        assert!(verdict(&world, &short, &[1.0, 1.0], Connectivity::General).is_err());
    }

    #[test]
    fn a_staggered_dash_is_cut_for_its_own_closed_form() {
        // Robot 0 at (t, 0), robot 1 at (2 t, 2) (18 m in the same 9 s at 2 m/s). Between
        // y = 0.5 and 1.5 the line spans x from 1.25 t to 1.75 t, so it crosses the wall's
        // interior for 1.75 t > 4 and 1.25 t < 5: 16/7 s < t < 4 s.
        let world = walled(18.0);
        let plan = timed(&world, vec![vec![0.0, 0.0], vec![9.0, 18.0]], &[1.0, 2.0]);
        assert_eq!(plan.times(), [0.0, 9.0]);
        let found = outages(&plan, Connectivity::General);
        let [o] = &found[..] else { panic!("{found:?}") };
        assert!(close(o.start_s, 16.0 / 7.0), "{o:?}");
        assert!(close(o.duration_s, 4.0 - 16.0 / 7.0), "{o:?}");
        assert_eq!((&o.cut_off[..], &o.obstacles[..]), (&[1][..], &[0][..]));
        agrees_with_sampling(&plan, Connectivity::General, &found);
    }

    #[test]
    fn a_local_outage_names_its_neighbour_link() {
        // Abreast on y = 0, 2, 4 past the block [4, 6] x [0.5, 1.5]: robot 0 loses both its
        // links for 4 < x < 6 under either notion; under local connectivity the link down is
        // the neighbour link 0-1.
        let paths = vec![line(0.0, 10.0), line(2.0, 10.0), line(4.0, 10.0)];
        let world = World::new(paths, vec![block(4.0, 6.0, 0.5, 1.5)]).expect("clear");
        let plan = timed(&world, vec![vec![0.0; 3], vec![10.0; 3]], &[1.0; 3]);
        for (notion, down) in [
            (Connectivity::General, vec![[0, 1], [0, 2]]),
            (Connectivity::Local, vec![[0, 1]]),
        ] {
            let found = outages(&plan, notion);
            let [o] = &found[..] else { panic!("{found:?}") };
            assert!(close(o.start_s, 4.0) && close(o.duration_s, 2.0), "{o:?}");
            assert_eq!((&o.cut_off[..], o.down.clone()), (&[1, 2][..], down));
            assert_eq!(o.obstacles, [0]);
            agrees_with_sampling(&plan, notion, &found);
        }
    }

    fn scenario(name: &str) -> World {
        let path = format!("{}/../../scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("a scenario of the repo");
        Scenario::parse(&text, Format::Toml)
            .and_then(|s| s.world())
            .expect("a valid scenario")
    }

    fn solved(world: &World) -> Vec<Vec<f64>> {
        let answer = planner::solve(world, &planner::Request::default(), |_| {}).expect("runs");
        let plan = answer.solution().expect("solved");
        plan.waypoints.clone()
    }

    #[test]
    fn a_connected_plan_has_no_outages() {
        let world = scenario("fig6_4.toml");
        let plan = timed(&world, solved(&world), &[0.5, 1.0, 2.0]);
        assert_eq!(outages(&plan, Connectivity::General), []);
        // One waypoint: the start, connected or not.
        let world = walled(9.0);
        let stay = TimedPlan::new(world.clone(), vec![vec![0.0, 0.0]], &[1.0; 2]);
        assert!(stay.is_err(), "the start is not the goal");
        let bent = Polyline::new(vec![[4.5, 0.0], [4.5, -1.0]]).expect("two vertices");
        let one = World::new(vec![bent], vec![]).expect("clear");
        let plan = timed(&one, vec![vec![0.0], vec![1.0]], &[1.0]);
        assert_eq!(outages(&plan, Connectivity::Local), []);
    }

    /// A plan through `world` from `base` (a connected plan) with a random detour of `scale`
    /// times each path's length inserted into each move, or a random plan for a scale of 1.
    fn detour(world: &World, base: &[Vec<f64>], scale: f64, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        let goal = world.goal();
        let mut plan = vec![base[0].clone()];
        for pair in base.windows(2) {
            let mid = (0..goal.len()).map(|r| {
                let centre = 0.5 * (pair[0][r] + pair[1][r]);
                let offset = scale * goal[r] * (rng.random::<f64>() - 0.5);
                (centre + offset).clamp(0.0, goal[r])
            });
            plan.push(mid.collect());
            plan.push(pair[1].clone());
        }
        plan
    }

    #[test]
    fn a_plan_has_outages_exactly_when_the_verifier_fails_it() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let mut worlds: Vec<World> = ["fig6_4.toml", "two_robots.toml", "fig6_7.toml"]
            .iter()
            .map(|name| scenario(name))
            .collect();
        let corridors = Generator::corridors(Corridors {
            paths: 4,
            triangles: 6,
            ..Corridors::default()
        })
        .expect("a valid generator");
        worlds.extend((0..3).map(|seed| corridors.world(seed, 0).expect("a draw")));
        let (mut passed, mut failed) = (0, 0);
        for world in &worlds {
            let base = solved(world);
            let n = world.paths().len();
            for scale in [0.0, 0.001, 0.01, 0.03, 0.1, 0.3, 1.0] {
                for _ in 0..4 {
                    let plan = timed(world, detour(world, &base, scale, &mut rng), &vec![1.0; n]);
                    for notion in [Connectivity::General, Connectivity::Local] {
                        let found = outages(&plan, notion);
                        let verdict = verify(world, plan.waypoints(), notion);
                        assert_eq!(found.is_empty(), verdict.is_ok(), "{verdict:?} {found:?}");
                        if found.is_empty() {
                            passed += 1;
                        } else {
                            failed += 1;
                        }
                        if notion == Connectivity::General {
                            agrees_with_sampling(&plan, notion, &found);
                        }
                    }
                }
            }
        }
        assert!(
            passed > 20 && failed > 20,
            "{passed} passed, {failed} failed"
        );
    }
}
