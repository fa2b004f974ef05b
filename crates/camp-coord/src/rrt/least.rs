//! Least-outage plans for any scenario: an anytime RRT* (Karaman and Frazzoli's rewiring
//! tree) whose cost is the exact outage measure of the verifier along its edges. It keeps the
//! best plan to the goal found so far, which only ever improves, and stops at its budget.
//!
//! A plan's cost is not a sum over its edges: an outage may run on across a vertex. So each
//! vertex carries the cost of its path so far together with the length of the outage still
//! running at it (if any), and the edge from it extends both. Vertices are compared by what
//! the path would cost if it ended there. Time is the metric: a straight move takes the
//! largest of its robots' times at their top speeds, as a timed plan does. Each new best plan
//! is also shortened by straight moves that do not raise its cost.

use std::time::{Duration, Instant};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Budget, Stats};
use crate::connectivity::Connectivity;
use crate::outages::Cost;
use crate::verify::Verifier;
use crate::world::World;

/// How the anytime search runs, and for how long.
#[derive(Debug, Clone, PartialEq)]
pub struct AnytimeSettings {
    /// Stop once the tree holds this many vertices.
    pub max_nodes: usize,
    /// Stop after this long.
    pub time_limit: Option<Duration>,
    /// The seed of the random samples.
    pub seed: u64,
    /// The share of samples that are the goal.
    pub goal_bias: f64,
    /// The longest edge, as a fraction of the time the slowest robot needs for its whole path.
    pub step: f64,
}

impl Default for AnytimeSettings {
    /// 10 s or 50 000 vertices (`camp plan`'s budgets for it), a twentieth of the samples at
    /// the goal, edges up to a fifth of the longest path's time.
    fn default() -> Self {
        AnytimeSettings {
            max_nodes: 50_000,
            time_limit: Some(Duration::from_secs(10)),
            seed: 0,
            goal_bias: 0.05,
            step: 0.2,
        }
    }
}

/// A new best plan, found this far into the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Improvement {
    /// Time since the start, s.
    pub seconds: f64,
    /// Samples drawn so far.
    pub iterations: u64,
    /// The plan's cost.
    pub cost: Cost,
}

/// The best plan an anytime search found.
#[derive(Debug, Clone, PartialEq)]
pub struct AnytimeOutcome {
    /// The plan from the start to the goal; empty if the tree never reached the goal.
    pub waypoints: Vec<Vec<f64>>,
    /// Its cost (`None` with no plan).
    pub cost: Option<Cost>,
    /// Every new best, in order: the costs decrease.
    pub improvements: Vec<Improvement>,
    /// The budget that ended the search; `None` when it stopped at a connected plan, which
    /// nothing betters.
    pub exhausted: Option<Budget>,
    /// What it took (`outage_queries` counts the edges measured).
    pub stats: Stats,
}

/// The least-outage search over `world` under `notion` at the robots' top `speeds` (m/s).
///
/// # Panics
/// Unless there is one positive speed per robot.
pub fn least_outage(
    world: &World,
    notion: Connectivity,
    speeds: &[f64],
    settings: &AnytimeSettings,
) -> AnytimeOutcome {
    let began = Instant::now();
    let goal = world.goal();
    let n = goal.len();
    assert!(
        speeds.len() == n && speeds.iter().all(|&v| v > 0.0),
        "one positive speed per robot"
    );
    let verifier = Verifier::new(world, notion);
    let mut search = Tree {
        verifier,
        speeds,
        nodes: vec![Node {
            x: vec![0.0; n],
            parent: 0,
            children: Vec::new(),
            edge: Edge::default(),
            label: Label::default(),
        }],
        measured: 0,
    };
    let diameter = search.time(&vec![0.0; n], &goal);
    let step = settings.step * diameter;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut goal_links: Vec<(usize, Edge)> = Vec::new();
    let mut best: Option<Best> = None;
    let mut improvements = Vec::new();
    let mut iterations = 0;
    let mut spread = step / 4.0;
    let exhausted = loop {
        // A connected plan cannot be bettered.
        if best.as_ref().is_some_and(|b| b.cost == Cost::CONNECTED) {
            break None;
        }
        if search.nodes.len() >= settings.max_nodes {
            break Some(Budget::Nodes);
        }
        if settings.time_limit.is_some_and(|t| began.elapsed() >= t) {
            break Some(Budget::Time);
        }
        iterations += 1;
        let mut record = |cost: Cost| {
            improvements.push(Improvement {
                seconds: began.elapsed().as_secs_f64(),
                iterations,
                cost,
            })
        };
        // Half the iterations refine the best plan, once there is one.
        if let Some(b) = best.as_mut()
            && rng.random::<f64>() < REFINE
        {
            match search.refine(b, spread, &mut rng) {
                Some(true) => {
                    record(b.cost);
                    spread = (spread * 1.5).min(step);
                }
                Some(false) => spread = (spread * 0.98).max(1e-9 * diameter),
                None => {}
            }
            continue;
        }
        let sample: Vec<f64> = if rng.random::<f64>() < settings.goal_bias {
            goal.clone()
        } else {
            goal.iter().map(|&l| rng.random::<f64>() * l).collect()
        };
        let nearest = search.nearest(&sample);
        let from = &search.nodes[nearest].x;
        let gap = search.time(from, &sample);
        if gap < 1e-9 * diameter {
            continue;
        }
        let scale = (step / gap).min(1.0);
        let x: Vec<f64> = from
            .iter()
            .zip(&sample)
            .map(|(a, b)| a + scale * (b - a))
            .collect();
        let count = search.nodes.len() as f64;
        let radius = step.min(2.0 * diameter * (count.ln() / count).powf(1.0 / n as f64));
        let near = search.within(&x, radius.max(gap.min(step)), nearest);
        let (new, into) = search.add(x, &near);
        let mut changed = search.rewire(new, &near, &into);
        if search.time(&search.nodes[new].x, &goal) <= step {
            let edge = search.measure(&search.nodes[new].x.clone(), &goal);
            goal_links.push((new, edge));
            changed = true;
        }
        if !changed {
            continue;
        }
        let candidate = goal_links
            .iter()
            .map(|(node, edge)| (search.nodes[*node].label.then(edge).cost(), *node))
            .min_by(|a, b| a.0.compare(&b.0));
        if let Some((cost, node)) = candidate
            && best.as_ref().is_none_or(|b| cost.below(&b.cost))
        {
            let mut path = search.path(node);
            path.push(goal.clone());
            let found = search.shorten(path);
            if best.as_ref().is_none_or(|b| found.cost.below(&b.cost)) {
                record(found.cost);
                best = Some(found);
            }
        }
    };
    // The splits of the local search leave waypoints a straight move can replace.
    let (cost, waypoints) = match best.map(|b| search.shorten(b.path)) {
        Some(b) => (Some(b.cost), b.path),
        None => (None, Vec::new()),
    };
    if let (Some(cost), Some(last)) = (cost, improvements.last())
        && cost.below(&last.cost)
    {
        improvements.push(Improvement {
            seconds: began.elapsed().as_secs_f64(),
            iterations,
            cost,
        });
    }
    AnytimeOutcome {
        waypoints,
        cost,
        improvements,
        exhausted,
        stats: Stats {
            seconds: began.elapsed().as_secs_f64(),
            nodes: search.nodes.len(),
            iterations,
            outage_queries: search.measured,
            outage_links: 0,
            tree_waypoints: 0,
        },
    }
}

/// The outages of a straight move: its disconnected stretches, s from its start, and how
/// long it takes.
#[derive(Debug, Clone, Default, PartialEq)]
struct Edge {
    spans: Vec<[f64; 2]>,
    duration: f64,
}

impl Edge {
    /// The same move the other way.
    fn reversed(&self) -> Edge {
        let d = self.duration;
        Edge {
            spans: self
                .spans
                .iter()
                .rev()
                .map(|&[a, b]| [d - b, d - a])
                .collect(),
            duration: d,
        }
    }
}

/// The cost of a path so far, and the outage still running at its end.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Label {
    longest: f64,
    total: f64,
    /// How long the outage running at the end has lasted, if one is.
    running: Option<f64>,
}

impl Label {
    /// Whether a path with this label is better than one with `other` for every way on from
    /// here: no worse in the longest outage, the total and the outage still running, and
    /// better if it ended here. (A lower cost with a longer running outage could make a
    /// descendant worse.)
    fn improves(&self, other: &Label) -> bool {
        let running = |l: &Label| l.running.unwrap_or(0.0);
        self.longest <= other.longest
            && self.total <= other.total
            && running(self) <= running(other)
            && self.cost().below(&other.cost())
    }

    /// The path's cost if it ended here.
    fn cost(&self) -> Cost {
        Cost {
            longest_s: self.longest.max(self.running.unwrap_or(0.0)),
            total_s: self.total,
        }
    }

    /// The label after the move `edge`: an outage running at its start goes on if the move
    /// starts disconnected.
    fn then(&self, edge: &Edge) -> Label {
        let (mut longest, mut total, mut running) = (self.longest, self.total, self.running);
        for &[a, b] in &edge.spans {
            let run = match running.take() {
                Some(t) if a <= 0.0 => t + b,
                Some(t) => {
                    longest = longest.max(t);
                    b - a
                }
                None => b - a,
            };
            total += b - a;
            if b >= edge.duration {
                running = Some(run);
            } else {
                longest = longest.max(run);
            }
        }
        if edge.spans.is_empty()
            && let Some(t) = running.take()
        {
            longest = longest.max(t);
        }
        Label {
            longest,
            total,
            running,
        }
    }
}

struct Node {
    x: Vec<f64>,
    parent: usize,
    children: Vec<usize>,
    /// The move from the parent.
    edge: Edge,
    label: Label,
}

struct Tree<'a> {
    verifier: Verifier<'a>,
    speeds: &'a [f64],
    nodes: Vec<Node>,
    /// Edges measured.
    measured: u64,
}

impl Tree<'_> {
    /// How long the straight move from `x` to `y` takes.
    fn time(&self, x: &[f64], y: &[f64]) -> f64 {
        x.iter()
            .zip(y)
            .zip(self.speeds)
            .map(|((a, b), v)| (b - a).abs() / v)
            .fold(0.0, f64::max)
    }

    fn measure(&mut self, x: &[f64], y: &[f64]) -> Edge {
        self.measured += 1;
        let duration = self.time(x, y);
        let spans = self
            .verifier
            .disconnected(x, y)
            .into_iter()
            .map(|[a, b]| [a * duration, if b >= 1.0 { duration } else { b * duration }])
            .collect();
        Edge { spans, duration }
    }

    fn nearest(&self, y: &[f64]) -> usize {
        (0..self.nodes.len())
            .min_by(|&a, &b| {
                self.time(&self.nodes[a].x, y)
                    .total_cmp(&self.time(&self.nodes[b].x, y))
            })
            .expect("the root")
    }

    /// The vertices within `radius` of `x`, at most the 32 nearest, `nearest` always among
    /// them.
    fn within(&self, x: &[f64], radius: f64, nearest: usize) -> Vec<usize> {
        let mut near: Vec<(f64, usize)> = (0..self.nodes.len())
            .map(|a| (self.time(&self.nodes[a].x, x), a))
            .filter(|&(d, a)| d <= radius || a == nearest)
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        near.truncate(32);
        near.into_iter().map(|(_, a)| a).collect()
    }

    /// Adds `x` under the vertex of `near` that gives it the least cost; the moves to it from
    /// each of them.
    fn add(&mut self, x: Vec<f64>, near: &[usize]) -> (usize, Vec<Edge>) {
        let mut choice: Option<(usize, Edge, Label)> = None;
        let mut edges = Vec::with_capacity(near.len());
        for &m in near {
            let edge = self.measure(&self.nodes[m].x.clone(), &x);
            let label = self.nodes[m].label.then(&edge);
            edges.push(edge.clone());
            if choice
                .as_ref()
                .is_none_or(|(_, _, l)| label.cost().below(&l.cost()))
            {
                choice = Some((m, edge, label));
            }
        }
        let (parent, edge, label) = choice.expect("the nearest vertex");
        let id = self.nodes.len();
        self.nodes[parent].children.push(id);
        self.nodes.push(Node {
            x,
            parent,
            children: Vec::new(),
            edge,
            label,
        });
        (id, edges)
    }

    /// Hangs every vertex of `near` that the new vertex `new` reaches better under it
    /// ([`Label::improves`]; the moves `into` it from them, reversed), and updates their
    /// subtrees; whether any moved.
    fn rewire(&mut self, new: usize, near: &[usize], into: &[Edge]) -> bool {
        let mut moved = false;
        for (&m, edge) in near.iter().zip(into) {
            if m == self.nodes[new].parent || m == 0 {
                continue;
            }
            let edge = edge.reversed();
            let label = self.nodes[new].label.then(&edge);
            if !label.improves(&self.nodes[m].label) {
                continue;
            }
            let old = self.nodes[m].parent;
            self.nodes[old].children.retain(|&c| c != m);
            self.nodes[new].children.push(m);
            self.nodes[m].parent = new;
            self.nodes[m].edge = edge;
            self.nodes[m].label = label;
            let mut stack = self.nodes[m].children.clone();
            while let Some(c) = stack.pop() {
                let parent = self.nodes[c].parent;
                self.nodes[c].label = self.nodes[parent].label.then(&self.nodes[c].edge);
                stack.extend(self.nodes[c].children.iter().copied());
            }
            moved = true;
        }
        moved
    }

    /// The configurations from the root to `node`.
    fn path(&self, mut node: usize) -> Vec<Vec<f64>> {
        let mut path = vec![self.nodes[node].x.clone()];
        while node != 0 {
            node = self.nodes[node].parent;
            path.push(self.nodes[node].x.clone());
        }
        path.reverse();
        path
    }

    /// `path` with runs of waypoints replaced by straight moves wherever that does not raise
    /// its cost, from the start on.
    fn shorten(&mut self, mut path: Vec<Vec<f64>>) -> Best {
        let mut edges: Vec<Edge> = path
            .windows(2)
            .map(|w| self.measure(&w[0], &w[1]))
            .collect();
        let mut cost = cost_of(&edges);
        let mut i = 0;
        while i + 2 < path.len() {
            for j in (i + 2..path.len()).rev() {
                let straight = self.measure(&path[i], &path[j]);
                let mut trial = edges[..i].to_vec();
                trial.push(straight);
                trial.extend_from_slice(&edges[j..]);
                let c = cost_of(&trial);
                if !cost.below(&c) {
                    path.drain(i + 1..j);
                    (edges, cost) = (trial, c);
                    break;
                }
            }
            i += 1;
        }
        Best { cost, path, edges }
    }

    /// One step of local search on the best plan: split one of its moves at the middle, or
    /// shift one or both ends of a move by up to `spread` seconds of each robot's travel.
    /// Whether the plan improved (`None` for a split, which keeps the cost).
    fn refine(&mut self, best: &mut Best, spread: f64, rng: &mut ChaCha8Rng) -> Option<bool> {
        let len = best.path.len();
        if len < 3 || (len < MAX_REFINED && rng.random::<f64>() < SPLIT) {
            let k = rng.random_range(0..len - 1);
            let mid: Vec<f64> = best.path[k]
                .iter()
                .zip(&best.path[k + 1])
                .map(|(a, b)| 0.5 * (a + b))
                .collect();
            let edges = [
                self.measure(&best.path[k], &mid),
                self.measure(&mid, &best.path[k + 1]),
            ];
            best.path.insert(k + 1, mid);
            best.edges.splice(k..=k, edges);
            return None;
        }
        // The waypoints to shift: one or both ends of a move, drawn half the time by the time
        // the move spends disconnected (where the plan's cost is), else uniformly.
        let weights: Vec<f64> = best
            .edges
            .iter()
            .map(|e| e.spans.iter().map(|[a, b]| b - a).sum::<f64>())
            .collect();
        let outage: f64 = weights.iter().sum();
        let e = if outage > 0.0 && rng.random::<f64>() < 0.5 {
            let mut pick = rng.random::<f64>() * outage;
            weights
                .iter()
                .position(|&w| {
                    pick -= w;
                    pick < 0.0
                })
                .unwrap_or(len - 2)
        } else {
            rng.random_range(0..len - 1)
        };
        let ends: Vec<usize> = [e, e + 1]
            .into_iter()
            .filter(|&k| 0 < k && k < len - 1)
            .collect();
        let (a, b) = match ends[..] {
            [k] => (k, k),
            [k, l] if rng.random::<f64>() < 0.5 => (k, l),
            [k, l] => {
                let m = if rng.random::<bool>() { k } else { l };
                (m, m)
            }
            _ => unreachable!("a plan of three waypoints or more has an interior end"),
        };
        let offset: Vec<f64> = self
            .speeds
            .iter()
            .map(|&v| spread * v * (2.0 * rng.random::<f64>() - 1.0))
            .collect();
        let limits = best.path[len - 1].clone();
        let mut path = best.path.clone();
        for x in &mut path[a..=b] {
            for ((s, d), l) in x.iter_mut().zip(&offset).zip(&limits) {
                *s = (*s + d).clamp(0.0, *l);
            }
        }
        let mut trial = best.edges.clone();
        for i in a - 1..=b {
            trial[i] = self.measure(&path[i], &path[i + 1]);
        }
        let cost = cost_of(&trial);
        if !cost.below(&best.cost) {
            return Some(false);
        }
        best.path = path;
        (best.edges, best.cost) = (trial, cost);
        Some(true)
    }
}

/// The best plan so far, its moves' outages and its cost.
struct Best {
    cost: Cost,
    path: Vec<Vec<f64>>,
    edges: Vec<Edge>,
}

/// The cost of a plan of these moves.
fn cost_of(edges: &[Edge]) -> Cost {
    edges.iter().fold(Label::default(), |l, e| l.then(e)).cost()
}

/// The share of iterations that refine the best plan once there is one.
const REFINE: f64 = 0.5;
/// The share of refining steps that split a move, while the plan has fewer than
/// [`MAX_REFINED`] waypoints.
const SPLIT: f64 = 0.1;
/// Splits stop at this many waypoints.
const MAX_REFINED: usize = 64;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::walled;
    use crate::outages::outages;
    use crate::plan::TimedPlan;

    #[test]
    fn a_label_carries_an_outage_across_a_vertex() {
        let edge = |spans: Vec<[f64; 2]>, duration| Edge { spans, duration };
        // Disconnected over the last second of a 3 s move and the first 2 s of the next: one
        // outage of 3 s.
        let l = Label::default().then(&edge(vec![[2.0, 3.0]], 3.0));
        assert_eq!(l.running, Some(1.0));
        let l = l.then(&edge(vec![[0.0, 2.0], [2.5, 2.75]], 4.0));
        assert_eq!(
            l.cost(),
            Cost {
                longest_s: 3.0,
                total_s: 3.25
            }
        );
        assert_eq!(l.running, None);
        // A connected move ends the running outage.
        let l = Label::default()
            .then(&edge(vec![[1.0, 2.0]], 2.0))
            .then(&edge(vec![], 1.0));
        assert_eq!((l.longest, l.running), (1.0, None));
        // Reversed, a move's stretches mirror.
        assert_eq!(edge(vec![[0.0, 1.0]], 3.0).reversed().spans, [[2.0, 3.0]]);
    }

    #[test]
    fn the_best_cost_only_falls_and_is_the_verifiers_measure() {
        let world = walled(9.0);
        let speeds = [1.0, 2.0];
        let settings = AnytimeSettings {
            time_limit: None,
            max_nodes: 1500,
            ..AnytimeSettings::default()
        };
        let outcome = least_outage(&world, Connectivity::General, &speeds, &settings);
        let cost = outcome.cost.expect("the goal reached");
        for pair in outcome.improvements.windows(2) {
            assert!(
                pair[1].cost.below(&pair[0].cost),
                "{:?}",
                outcome.improvements
            );
        }
        assert_eq!(outcome.improvements.last().map(|i| i.cost), Some(cost));
        let timed =
            TimedPlan::new(world.clone(), outcome.waypoints.clone(), &speeds).expect("a plan");
        let measured = Cost::of(&outages(&timed, Connectivity::General));
        assert!(
            (measured.longest_s - cost.longest_s).abs() < 1e-9,
            "{measured:?} {cost:?}"
        );
        assert!(
            (measured.total_s - cost.total_s).abs() < 1e-9,
            "{measured:?} {cost:?}"
        );
        // The least outage is 0.8 s (cells::least_outage's closed form).
        assert!(
            cost.longest_s >= 0.8 - 1e-9 && cost.longest_s < 0.88,
            "{cost:?}"
        );
    }

    #[test]
    fn on_restricted_instances_it_nears_the_exact_optimum() {
        use crate::cells;
        use crate::fixtures::cut_corridors;
        // Within 10 % of the exact least outage after at most 4000 vertices (about 2 s in a
        // release build), on two- and three-robot corridors.
        for (paths, triangles, seeds) in [(2, 2, [0, 1]), (3, 6, [0, 3])] {
            let generator = cut_corridors(paths, triangles);
            for seed in seeds {
                let world = generator.world(seed, 0).expect("a draw");
                let speeds: Vec<f64> = (0..paths).map(|r| 1.0 + 0.5 * r as f64).collect();
                let exact = cells::least_outage(&world, &speeds, &cells::Settings::default())
                    .expect("restricted");
                assert!(
                    exact.longest_s > 0.0,
                    "{paths} robots, seed {seed}: connected"
                );
                let settings = AnytimeSettings {
                    time_limit: None,
                    max_nodes: 4000,
                    ..AnytimeSettings::default()
                };
                let outcome = least_outage(&world, Connectivity::Local, &speeds, &settings);
                let cost = outcome.cost.expect("the goal reached");
                assert!(
                    cost.longest_s >= exact.longest_s - 1e-7
                        && cost.longest_s <= 1.1 * exact.longest_s,
                    "{paths} robots, seed {seed}: {cost:?} against {}",
                    exact.longest_s
                );
            }
        }
    }
}
