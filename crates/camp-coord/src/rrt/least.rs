//! Least-outage plans for any scenario: an anytime search over a roadmap of connected
//! configurations, whose cost is the exact outage measure of the verifier. It keeps the best
//! plan found so far, which only ever improves, and stops at its budget.
//!
//! A least-outage plan is a walk through the components of connected configurations with an
//! outage between each two (as the exact method of `cells` finds them for parallel paths). The
//! roadmap learns those components: its vertices are connected configurations, joined when the
//! straight move between them stays connected (the exact detector's answer) and otherwise
//! kept as a crossing, with the longest and total outage the verifier measures along it. The
//! walk that minimises the longest crossing, and then the total, is a bottleneck search over
//! the components. Samples are grown robot by robot through links ([`super::grow`]), drawn
//! around vertices that joined none of their nearest (PRM's expansion step), or around the
//! ends of the best plan's disconnected moves, where its cost is; a coarse layer of the
//! vertices lets each new one cross to components farther than its nearest; and a local
//! search moves the best plan's waypoints. Time is the metric: a straight move takes the
//! largest of its robots' times at their top speeds, as a timed plan does.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, VecDeque};
use std::time::{Duration, Instant};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::grow::grown;
use super::index::{PointIndex, for_dimension};
use super::{Budget, Stats, distance2};
use crate::connectivity::Connectivity;
use crate::outage::{ExactDetector, OutageDetector};
use crate::outages::Cost;
use crate::plan::move_duration;
use crate::verify::Verifier;
use crate::world::World;

/// How the anytime search runs, and for how long.
#[derive(Debug, Clone, PartialEq)]
pub struct AnytimeSettings {
    /// Stop once the roadmap holds this many vertices.
    pub max_nodes: usize,
    /// Stop after this long.
    pub time_limit: Option<Duration>,
    /// The seed of the random samples.
    pub seed: u64,
}

impl Default for AnytimeSettings {
    /// 10 s or 50 000 vertices (`camp plan`'s budgets for it).
    fn default() -> Self {
        AnytimeSettings {
            max_nodes: 50_000,
            time_limit: Some(Duration::from_secs(10)),
            seed: 0,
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

impl Improvement {
    /// A new best of this `cost`, found now into a search that `began` then.
    fn now(began: Instant, iterations: u64, cost: Cost) -> Self {
        Improvement {
            seconds: began.elapsed().as_secs_f64(),
            iterations,
            cost,
        }
    }
}

/// The best plan an anytime search found.
#[derive(Debug, Clone, PartialEq)]
pub struct AnytimeOutcome {
    /// The plan from the start to the goal; empty if the roadmap never joined them.
    pub waypoints: Vec<Vec<f64>>,
    /// Its cost (`None` with no plan).
    pub cost: Option<Cost>,
    /// Every new best, in order: the costs decrease.
    pub improvements: Vec<Improvement>,
    /// The budget that ended the search; `None` when it stopped at a connected plan, which
    /// nothing betters.
    pub exhausted: Option<Budget>,
    /// What it took (`nodes` counts the roadmap's vertices, `outage_queries` the moves the
    /// verifier measured and the detector tested).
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
    let mut moves = Moves {
        verifier: Verifier::new(world, notion),
        speeds,
        measured: 0,
    };
    let diameter = moves.time(&vec![0.0; n], &goal);
    let mut roadmap = Roadmap::new(world, notion, speeds);
    roadmap.insert(vec![0.0; n], &mut moves);
    roadmap.insert(goal.clone(), &mut moves);
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut best: Option<Best> = None;
    let mut improvements = Vec::new();
    let mut iterations = 0;
    let mut spread = diameter / 20.0;
    // The roadmap's size when its best walk was last looked for.
    let mut walked = 0;
    let exhausted = loop {
        // A connected plan cannot be bettered.
        if best.as_ref().is_some_and(|b| b.cost == Cost::CONNECTED) {
            break None;
        }
        if roadmap.len() >= settings.max_nodes {
            break Some(Budget::Nodes);
        }
        if settings.time_limit.is_some_and(|t| began.elapsed() >= t) {
            break Some(Budget::Time);
        }
        iterations += 1;
        let mut record = |cost: Cost| improvements.push(Improvement::now(began, iterations, cost));
        let draw = rng.random::<f64>();
        if let Some(b) = best.as_mut()
            && draw < REFINE
        {
            match moves.refine(b, spread, &mut rng) {
                Some(true) => {
                    record(b.cost);
                    spread = (spread * 1.5).min(diameter / 5.0);
                }
                Some(false) => spread = (spread * 0.98).max(1e-9 * diameter),
                None => {}
            }
            continue;
        }
        let sample = match &best {
            Some(b) if draw < REFINE + FOCUS => around(
                &b.path[b.disconnected_end(&mut rng)],
                speeds,
                &goal,
                diameter,
                &mut rng,
            ),
            _ => match roadmap.lonely(&mut rng) {
                Some(v) if rng.random::<f64>() < EXPAND => {
                    around(&roadmap.points[v], speeds, &goal, diameter, &mut rng)
                }
                _ => grown(world, notion, &mut rng),
            },
        };
        if !world.free(&sample, notion) {
            continue;
        }
        roadmap.insert(sample, &mut moves);
        // The best walk changes only with the components and the crossings: look for it
        // again once the roadmap has grown by a fiftieth.
        let bound = best.as_ref().map_or(f64::INFINITY, |b| b.cost.longest_s);
        if roadmap.len() < walked + walked / 50 || !roadmap.changed(bound) {
            continue;
        }
        walked = roadmap.len();
        if let Some((cost, path)) = roadmap.walk()
            && best.as_ref().is_none_or(|b| cost.below(&b.cost))
        {
            let found = moves.shorten(path);
            if best.as_ref().is_none_or(|b| found.cost.below(&b.cost)) {
                record(found.cost);
                best = Some(found);
            }
        }
    };
    // The splits of the local search leave waypoints a straight move can replace.
    let (cost, waypoints) = match best.map(|b| moves.shorten(b.path)) {
        Some(b) => (Some(b.cost), b.path),
        None => (None, Vec::new()),
    };
    if let (Some(cost), Some(last)) = (cost, improvements.last())
        && cost.below(&last.cost)
    {
        improvements.push(Improvement::now(began, iterations, cost));
    }
    AnytimeOutcome {
        waypoints,
        cost,
        improvements,
        exhausted,
        stats: Stats {
            seconds: began.elapsed().as_secs_f64(),
            nodes: roadmap.len(),
            iterations,
            outage_queries: moves.measured + roadmap.detector.counts().queries,
            outage_links: 0,
            tree_waypoints: 0,
        },
    }
}

/// Connected configurations, the components their connected moves form, and the crossings
/// between them.
struct Roadmap<'w> {
    detector: ExactDetector<'w>,
    /// The robots' top speeds: neighbours are near in time.
    speeds: Vec<f64>,
    /// The box of paths in seconds of travel: its volume, and its diagonal squared.
    volume: f64,
    diagonal2: f64,
    points: Vec<Vec<f64>>,
    /// Every point, and every [`COARSE`]-th, in seconds of travel.
    all: Layer,
    coarse: Layer,
    /// Points that joined none of their nearest when added, until they have joined
    /// [`JOINED`].
    lonely: Vec<usize>,
    /// Union-find over the points: each one's parent towards its component's root.
    parent: Vec<usize>,
    /// The connected moves from each point.
    joined: Vec<Vec<usize>>,
    crossings: Vec<Crossing>,
    /// Whether components merged, or a crossing shorter than the bound of `changed` came,
    /// since it was last asked.
    merged: bool,
    shortest: f64,
}

/// Points of the roadmap, and an index over them in seconds of travel where one pays.
struct Layer {
    points: Vec<usize>,
    index: Option<Box<dyn PointIndex>>,
}

impl Layer {
    fn new(dimension: usize) -> Self {
        Layer {
            points: Vec::new(),
            index: for_dimension(dimension),
        }
    }

    fn add(&mut self, scaled: &[f64], id: usize) {
        self.points.push(id);
        if let Some(index) = self.index.as_mut() {
            index.add(scaled, id);
        }
    }
}

/// A straight move between two points of different components, and its outages.
#[derive(Debug, Clone, Copy)]
struct Crossing {
    from: usize,
    to: usize,
    longest: f64,
    total: f64,
}

impl<'w> Roadmap<'w> {
    fn new(world: &'w World, notion: Connectivity, speeds: &[f64]) -> Self {
        let side: Vec<f64> = world
            .goal()
            .iter()
            .zip(speeds)
            .map(|(l, v)| l / v)
            .collect();
        Roadmap {
            detector: ExactDetector::new(world, notion),
            speeds: speeds.to_vec(),
            volume: side.iter().product(),
            diagonal2: distance2(&side, &vec![0.0; side.len()]),
            points: Vec::new(),
            all: Layer::new(speeds.len()),
            coarse: Layer::new(speeds.len()),
            lonely: Vec::new(),
            parent: Vec::new(),
            joined: Vec::new(),
            crossings: Vec::new(),
            merged: false,
            shortest: f64::INFINITY,
        }
    }

    fn len(&self) -> usize {
        self.points.len()
    }

    /// `x` in seconds of travel, for the index.
    fn scaled(&self, x: &[f64]) -> Vec<f64> {
        x.iter().zip(&self.speeds).map(|(s, v)| s / v).collect()
    }

    fn root(&mut self, mut a: usize) -> usize {
        while self.parent[a] != a {
            self.parent[a] = self.parent[self.parent[a]];
            a = self.parent[a];
        }
        a
    }

    /// The `k` points of `layer` nearest `x` in time, among those its index finds within a
    /// Euclidean ball over the robots' travel times.
    fn nearest(&self, layer: &Layer, x: &[f64], k: usize) -> Vec<usize> {
        let at = self.scaled(x);
        let mut found = Vec::new();
        match &layer.index {
            Some(index) => {
                // The ball that would hold `k` points spread evenly over the box of paths,
                // doubled until it holds `k` or all.
                let d = x.len() as i32;
                let radius = (k as f64 * self.volume
                    / (layer.points.len().max(1) as f64 * unit_ball(d)))
                .powf(1.0 / f64::from(d));
                let mut radius2 = radius * radius;
                loop {
                    found.clear();
                    index.within(&at, radius2, &mut found);
                    if found.len() >= k || radius2 > self.diagonal2 {
                        break;
                    }
                    radius2 *= 4.0;
                }
            }
            None => found.extend_from_slice(&layer.points),
        }
        let mut near: Vec<(f64, usize)> = found
            .into_iter()
            .map(|a| (move_duration(&self.points[a], x, &self.speeds), a))
            .collect();
        if near.len() > k {
            near.select_nth_unstable_by(k, |a, b| a.0.total_cmp(&b.0));
            near.truncate(k);
        }
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        near.into_iter().map(|(_, a)| a).collect()
    }

    /// Adds the connected configuration `x`, joined to its nearest points by the connected
    /// moves and crossing to those of other components. Among its nearest points of the
    /// coarse layer it also crosses to the nearest of each of up to [`FAR_COMPONENTS`] other
    /// components: the nearest points of a dense roadmap are all close, and a crossing of a
    /// long outage needs a long move.
    fn insert(&mut self, x: Vec<f64>, moves: &mut Moves) {
        let count = self.len();
        let k = ((2.0 * std::f64::consts::E * (count.max(1) as f64).ln()).ceil() as usize)
            .clamp(MIN_NEIGHBOURS, MAX_NEIGHBOURS);
        let near = self.nearest(&self.all, &x, k);
        let far = self.nearest(&self.coarse, &x, FAR_NEIGHBOURS);
        let id = count;
        let scaled = self.scaled(&x);
        self.all.add(&scaled, id);
        if id.is_multiple_of(COARSE) {
            self.coarse.add(&scaled, id);
        }
        self.points.push(x);
        self.parent.push(id);
        self.joined.push(Vec::new());
        let mut apart = Vec::new();
        for m in near {
            if self
                .detector
                .reach(&self.points[m], &self.points[id])
                .outage
                .is_none()
            {
                self.joined[m].push(id);
                self.joined[id].push(m);
                let (a, b) = (self.root(m), self.root(id));
                if a != b {
                    self.parent[a] = b;
                    self.merged = true;
                }
            } else {
                apart.push(m);
            }
        }
        if self.joined[id].is_empty() {
            self.lonely.push(id);
        }
        let mut others = Vec::new();
        for m in far {
            let component = self.root(m);
            if others.len() < FAR_COMPONENTS
                && component != self.root(id)
                && !others.contains(&component)
                && !apart.contains(&m)
            {
                others.push(component);
                apart.push(m);
            }
        }
        // A crossing within a component is never part of a best walk.
        for m in apart {
            if self.root(m) == self.root(id) {
                continue;
            }
            let edge = moves.measure(&self.points[m], &self.points[id]);
            self.shortest = self.shortest.min(edge.longest_s());
            self.crossings.push(Crossing {
                from: m,
                to: id,
                longest: edge.longest_s(),
                total: edge.disconnected_s(),
            });
        }
    }

    /// A point drawn uniformly among those that joined none of their nearest when added
    /// (PRM's expansion step, which samples where the roadmap connects worst); one that has
    /// joined [`JOINED`] since leaves the list after this draw.
    fn lonely(&mut self, rng: &mut ChaCha8Rng) -> Option<usize> {
        if self.lonely.is_empty() {
            return None;
        }
        let i = rng.random_range(0..self.lonely.len());
        let v = self.lonely[i];
        if self.joined[v].len() >= JOINED {
            self.lonely.swap_remove(i);
        }
        Some(v)
    }

    /// Whether the best walk may have changed since last asked: components merged, or a
    /// crossing shorter than `bound` came.
    fn changed(&mut self, bound: f64) -> bool {
        let changed = self.merged || self.shortest < bound;
        self.merged = false;
        self.shortest = f64::INFINITY;
        changed
    }

    /// The walk from the start (point 0) to the goal (point 1) that crosses between
    /// components by the least longest crossing, then the least total, if the roadmap joins
    /// them: its cost by the crossings, and its points.
    fn walk(&mut self) -> Option<(Cost, Vec<Vec<f64>>)> {
        let roots: Vec<usize> = (0..self.len()).map(|a| self.root(a)).collect();
        let mut across: Vec<Vec<(usize, bool)>> = vec![Vec::new(); self.len()];
        for (c, x) in self.crossings.iter().enumerate() {
            let (a, b) = (roots[x.from], roots[x.to]);
            if a != b {
                across[a].push((c, true));
                across[b].push((c, false));
            }
        }
        // Dijkstra over the components, (longest, total) compared in that order.
        let (start, goal) = (roots[0], roots[1]);
        let mut cost = vec![(f64::INFINITY, f64::INFINITY); self.len()];
        let mut via: Vec<Option<(usize, bool)>> = vec![None; self.len()];
        let mut queue = BinaryHeap::from([Reverse((0u64, 0u64, start))]);
        cost[start] = (0.0, 0.0);
        while let Some(Reverse((longest, total, a))) = queue.pop() {
            let here = (f64::from_bits(longest), f64::from_bits(total));
            if here > cost[a] {
                continue;
            }
            if a == goal {
                break;
            }
            for &(c, forward) in &across[a] {
                let x = self.crossings[c];
                let b = roots[if forward { x.to } else { x.from }];
                let there = (here.0.max(x.longest), here.1 + x.total);
                if there < cost[b] {
                    cost[b] = there;
                    via[b] = Some((c, forward));
                    // Costs are not negative, so their bits order as they do.
                    queue.push(Reverse((there.0.to_bits(), there.1.to_bits(), b)));
                }
            }
        }
        if cost[goal].0 == f64::INFINITY {
            return None;
        }
        let mut hops = Vec::new();
        let mut at = goal;
        while at != start {
            let (c, forward) = via[at].expect("reached");
            let x = self.crossings[c];
            let (from, to) = if forward {
                (x.from, x.to)
            } else {
                (x.to, x.from)
            };
            hops.push((from, to));
            at = roots[from];
        }
        hops.reverse();
        let mut path = Vec::new();
        let mut at = 0;
        for (from, to) in hops {
            path.extend(self.within(at, from));
            at = to;
        }
        path.extend(self.within(at, 1));
        let cost = Cost {
            longest_s: cost[goal].0,
            total_s: cost[goal].1,
        };
        Some((
            cost,
            path.into_iter().map(|a| self.points[a].clone()).collect(),
        ))
    }

    /// The fewest connected moves from point `a` to point `b` of its component, as the
    /// points from `a` to `b`.
    fn within(&self, a: usize, b: usize) -> Vec<usize> {
        let mut back = vec![usize::MAX; self.len()];
        back[a] = a;
        let mut queue = VecDeque::from([a]);
        while let Some(p) = queue.pop_front() {
            if p == b {
                break;
            }
            for &q in &self.joined[p] {
                if back[q] == usize::MAX {
                    back[q] = p;
                    queue.push_back(q);
                }
            }
        }
        let mut path = vec![b];
        while *path.last().expect("b") != a {
            path.push(back[*path.last().expect("b")]);
        }
        path.reverse();
        path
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
    /// How long the move spends disconnected, s.
    fn disconnected_s(&self) -> f64 {
        self.spans.iter().map(|[a, b]| b - a).sum()
    }

    /// Its longest outage, s.
    fn longest_s(&self) -> f64 {
        self.spans.iter().map(|[a, b]| b - a).fold(0.0, f64::max)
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

/// Straight moves measured by the verifier at the robots' top speeds.
struct Moves<'a> {
    verifier: Verifier<'a>,
    speeds: &'a [f64],
    /// Moves measured.
    measured: u64,
}

impl Moves<'_> {
    /// How long the straight move from `x` to `y` takes.
    fn time(&self, x: &[f64], y: &[f64]) -> f64 {
        move_duration(x, y, self.speeds)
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
        let weights = best.disconnected_s();
        let e = if weights.iter().sum::<f64>() > 0.0 && rng.random::<f64>() < 0.5 {
            drawn_by(&weights, rng)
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

impl Best {
    /// How long each of its moves spends disconnected, s.
    fn disconnected_s(&self) -> Vec<f64> {
        self.edges.iter().map(Edge::disconnected_s).collect()
    }

    /// The waypoint at an end of one of the plan's disconnected moves, drawn by the time the
    /// move spends disconnected.
    fn disconnected_end(&self, rng: &mut ChaCha8Rng) -> usize {
        drawn_by(&self.disconnected_s(), rng) + usize::from(rng.random::<bool>())
    }
}

/// A configuration near `x`, within a distance drawn log-uniformly between a thousandth and a
/// fifth of `diameter` seconds of each robot's travel at its `speeds`, inside the `limits`.
fn around(
    x: &[f64],
    speeds: &[f64],
    limits: &[f64],
    diameter: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<f64> {
    let reach = diameter * 10f64.powf(-3.0 + 2.3 * rng.random::<f64>());
    x.iter()
        .zip(speeds)
        .zip(limits)
        .map(|((&s, &v), &l)| (s + reach * v * (2.0 * rng.random::<f64>() - 1.0)).clamp(0.0, l))
        .collect()
}

/// An index drawn with probability proportional to `weights` (not all 0), by one sample.
fn drawn_by(weights: &[f64], rng: &mut ChaCha8Rng) -> usize {
    let mut pick = rng.random::<f64>() * weights.iter().sum::<f64>();
    weights
        .iter()
        .position(|&w| {
            pick -= w;
            pick < 0.0
        })
        .unwrap_or(weights.len() - 1)
}

/// The volume of the unit ball in `d` dimensions.
fn unit_ball(d: i32) -> f64 {
    match d {
        0 => 1.0,
        1 => 2.0,
        _ => unit_ball(d - 2) * 2.0 * std::f64::consts::PI / f64::from(d),
    }
}

/// The cost of a plan of these moves.
fn cost_of(edges: &[Edge]) -> Cost {
    edges.iter().fold(Label::default(), |l, e| l.then(e)).cost()
}

/// The share of iterations that refine the best plan once there is one.
const REFINE: f64 = 0.15;
/// The share of iterations that sample around the best plan's disconnected moves.
const FOCUS: f64 = 0.5;
/// The share of refining steps that split a move, while the plan has fewer than
/// [`MAX_REFINED`] waypoints.
const SPLIT: f64 = 0.1;
/// Splits stop at this many waypoints.
const MAX_REFINED: usize = 64;
/// Each new point is joined to at least this many, and at most [`MAX_NEIGHBOURS`], of the
/// nearest (`2 e ln n` of `n`, as PRM* asks).
const MIN_NEIGHBOURS: usize = 4;
const MAX_NEIGHBOURS: usize = 40;
/// One point in this many is in the coarse layer.
const COARSE: usize = 32;
/// A new point looks this far into the coarse layer for other components...
const FAR_NEIGHBOURS: usize = 20;
/// ...and crosses to the nearest point of at most this many.
const FAR_COMPONENTS: usize = 4;
/// The share of the iterations that would grow a sample which instead sample around a point
/// that joined none of its nearest, while one has joined fewer than [`JOINED`].
const EXPAND: f64 = 0.2;
const JOINED: usize = 2;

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
    }

    #[test]
    fn a_walk_costs_what_the_verifier_measures_along_it() {
        // The detector joins components and the verifier measures crossings: along a walk,
        // the verifier must find the moves within components connected and the crossings'
        // outages, each between connected points, adding up to the walk's cost.
        let world = walled(9.0);
        let speeds = [1.0, 2.0];
        let mut moves = Moves {
            verifier: Verifier::new(&world, Connectivity::General),
            speeds: &speeds,
            measured: 0,
        };
        let mut roadmap = Roadmap::new(&world, Connectivity::General, &speeds);
        let goal = world.goal();
        roadmap.insert(vec![0.0; 2], &mut moves);
        roadmap.insert(goal.clone(), &mut moves);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut walks = 0;
        for round in 0..400 {
            let x: Vec<f64> = goal.iter().map(|&l| rng.random::<f64>() * l).collect();
            if world.free(&x, Connectivity::General) {
                roadmap.insert(x, &mut moves);
            }
            if round % 20 != 19 {
                continue;
            }
            let (cost, path) = roadmap.walk().expect("start and goal joined");
            let edges: Vec<Edge> = path
                .windows(2)
                .map(|w| moves.measure(&w[0], &w[1]))
                .collect();
            let measured = cost_of(&edges);
            assert!(
                (measured.longest_s - cost.longest_s).abs() < 1e-9
                    && (measured.total_s - cost.total_s).abs() < 1e-9,
                "{measured:?} {cost:?}"
            );
            // No plan beats the exact least outage, 0.8 s (cells::least_outage's closed form).
            assert!(cost.longest_s >= 0.8 - 1e-9, "{cost:?}");
            walks += 1;
        }
        assert_eq!(walks, 20);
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
        // Within 10 % of the exact least outage after at most 4000 vertices (well under a
        // second), on two- and three-robot corridors.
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
