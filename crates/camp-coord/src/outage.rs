//! The exact outage detector FIRST_OUTAGE of Algorithm 6.2 (L1622-1660): how far the group
//! can move from `x` straight towards `y` before its connectivity graph breaks.
//!
//! Along `x + g (y - x)` each robot moves affinely in `g` between breakpoints where it passes a
//! vertex of its path. Between breakpoints, the line of sight `i-j` passes an obstacle vertex
//! `w` exactly when `cross(r_i(g) - w, r_j(g) - w) = 0`, a quadratic in `g`. A link can change
//! state only at such events, so one exact test inside each interval between a link's events
//! gives its state on the whole interval, and the first interval in which the graph is
//! disconnected is the first outage. Testing inside intervals, never at the events where
//! everything is tangent, is what makes the answer robust without special cases.
//!
//! Why those events suffice: a link's state is locally constant wherever no obstacle vertex
//! lies on the closed segment `r_i r_j` and neither robot is on an obstacle boundary, which
//! paths keep clear of ([`crate::world::MIN_CLEARANCE`]). Reflex vertices never matter (a line
//! through one is blocked on both sides) and convex ones are the quadratics above. Where a
//! quadratic vanishes identically, the line of sight pivots about the vertex and changes where
//! either robot crosses the line of an edge at it; those crossings are added.

use crate::connectivity::{Connectivity, Links};
use crate::geometry::{
    Aabb, Motion, Point, convex_hull, convex_polygons_meet, cross, quadratic_roots,
};
use crate::world::World;

/// How far a straight move from `x` towards `y` stays connected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// The fraction `g` in `[0, 1]` of the move that stays connected: the configuration
    /// [`along`]`(x, y, fraction)`, strictly free. 1 when the move reaches `y`.
    pub fraction: f64,
    /// Where the outage that stops the move starts, and the next event after it: the graph is
    /// disconnected throughout this open interval (and perhaps beyond), or at `y` itself when
    /// it is `[1, 1]`. `None` when the move reaches `y`.
    pub outage: Option<[f64; 2]>,
}

/// A planner's whole view of the world (as OMPL's motion validator is): how far a straight
/// move stays connected.
pub trait OutageDetector {
    /// The number of robots, the dimension of a configuration.
    fn robots(&self) -> usize;
    /// How far from `x` towards `y` the group stays connected.
    fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach;
    /// Whether the configuration `x` is connected.
    fn free(&mut self, x: &[f64]) -> bool;
    /// The number of `reach` queries answered so far.
    fn queries(&self) -> u64;
}

/// Writes to `out` the configuration a fraction `g` of the way from `x` to `y`: exactly `x`
/// at 0 and exactly `y` at 1, so that reaching a goal means being at it.
pub fn along(x: &[f64], y: &[f64], g: f64, out: &mut [f64]) {
    for ((o, &a), &b) in out.iter_mut().zip(x).zip(y) {
        *o = if g == 1.0 { b } else { a + g * (b - a) };
    }
}

/// How far before the first outage the detector stops, as a fraction of the move. The
/// configuration it returns is then strictly free rather than on the boundary of `C_free`, so
/// a query that starts there is not numerically sensitive (L1650-1656) and a verifier in
/// floating point sees it free.
pub const BACKOFF: f64 = 1e-9;

/// The resolution of connectivity along a move, as a fraction of it: a disconnected stretch
/// narrower than this is rounding, not an outage. It arises where a path runs exactly through
/// an obstacle vertex: the robot's computed position can fall 1e-16 inside the obstacle.
/// The verifier uses the same resolution.
pub const RESOLUTION: f64 = 1e-12;

/// Roots this close (as a fraction) outside a piece of the move still count, clamped into it,
/// so that an event at a path vertex is not lost between the two pieces it touches.
const ROOT_WINDOW: f64 = 1e-9;

/// A quadratic whose coefficients are this small relative to its scale counts as vanishing.
const VANISHING: f64 = 1e-12;

/// The exact detector over a [`World`], under a connectivity notion.
#[derive(Debug)]
pub struct ExactDetector<'w> {
    world: &'w World,
    notion: Connectivity,
    links: Vec<Link>,
    /// Per obstacle: its bounding box, and which vertices are strictly convex.
    boxes: Vec<Aabb>,
    convex: Vec<Vec<bool>>,
    queries: u64,
    scratch: Scratch,
}

/// A link that matters under the notion, and `K(e)`: the obstacles that meet the convex hull
/// of both paths, the only ones that can ever block it.
#[derive(Debug)]
struct Link {
    i: usize,
    j: usize,
    can_block: Vec<usize>,
}

/// Buffers reused by every query, so that queries do not allocate.
#[derive(Debug)]
struct Scratch {
    x: Vec<f64>,
    d: Vec<f64>,
    /// Per robot: the fractions in (0, 1) where it passes a vertex of its path, ascending.
    breaks: Vec<Vec<f64>>,
    /// Per robot: a box around the part of its path the move sweeps.
    swept: Vec<Aabb>,
    /// This query's pairs of a link and an obstacle of its `K(e)` whose box meets the swept
    /// boxes, link by link: `pairs[pair_start[l]..pair_start[l + 1]]` are link `l`'s obstacles.
    pairs: Vec<usize>,
    pair_start: Vec<usize>,
    pair_link: Vec<usize>,
    /// Per pair: whether the obstacle blocks the link now; per link: how many do.
    blocking: Vec<bool>,
    blockers: Vec<usize>,
    events: Vec<Event>,
    next: Vec<f64>,
    point: Vec<f64>,
    positions: Vec<Point>,
    /// The graph of the sweep, and of static tests.
    graph: Links,
    still: Links,
}

/// A fraction of the move where an obstacle may start or stop blocking a link (a pair), and
/// the pair's next such fraction.
#[derive(Debug, Clone, Copy)]
struct Event {
    g: f64,
    pair: usize,
    next: f64,
}

impl<'w> ExactDetector<'w> {
    /// The detector for `world` under `notion`. Local connectivity only looks at the links
    /// between neighbours and next neighbours (Definition 6.4.1), so it checks only those.
    pub fn new(world: &'w World, notion: Connectivity) -> Self {
        let n = world.paths().len();
        let obstacles = world.obstacles();
        let obstacle_hulls: Vec<Vec<Point>> = obstacles
            .iter()
            .map(|o| convex_hull(o.vertices()))
            .collect();
        let pairs: Vec<(usize, usize)> = match notion {
            Connectivity::General => (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                .collect(),
            Connectivity::Local => (0..n)
                .flat_map(|i| [(i, i + 1), (i, i + 2)])
                .filter(|&(_, j)| j < n)
                .collect(),
        };
        let links = pairs
            .into_iter()
            .map(|(i, j)| {
                let both: Vec<Point> = [i, j]
                    .iter()
                    .flat_map(|&r| world.paths()[r].vertices().iter().copied())
                    .collect();
                let hull = convex_hull(&both);
                let can_block = (0..obstacles.len())
                    .filter(|&k| convex_polygons_meet(&hull, &obstacle_hulls[k]))
                    .collect();
                Link { i, j, can_block }
            })
            .collect();
        ExactDetector {
            world,
            notion,
            links,
            boxes: obstacles
                .iter()
                .map(|o| Aabb::around(o.vertices().iter().copied()))
                .collect(),
            convex: obstacles
                .iter()
                .map(|o| (0..o.vertices().len()).map(|i| o.convex_at(i)).collect())
                .collect(),
            queries: 0,
            scratch: Scratch {
                x: Vec::with_capacity(n),
                d: Vec::with_capacity(n),
                breaks: vec![Vec::new(); n],
                swept: vec![Aabb::around([]); n],
                pairs: Vec::new(),
                pair_start: Vec::new(),
                pair_link: Vec::new(),
                blocking: Vec::new(),
                blockers: Vec::new(),
                events: Vec::new(),
                next: Vec::new(),
                point: Vec::with_capacity(n),
                positions: Vec::with_capacity(n),
                graph: Links::empty(n),
                still: Links::empty(n),
            },
        }
    }

    /// The notion of connectivity this detector keeps.
    pub fn notion(&self) -> Connectivity {
        self.notion
    }

    /// Robot `r`'s position a fraction `g` along the current move.
    fn position(&self, r: usize, g: f64) -> Point {
        let s = &self.scratch;
        self.world.paths()[r].at(s.x[r] + g * s.d[r])
    }

    /// Whether pair `p`'s obstacle blocks its link a fraction `g` along the current move.
    fn pair_blocks(&self, p: usize, g: f64) -> bool {
        let link = &self.links[self.scratch.pair_link[p]];
        let (a, b) = (self.position(link.i, g), self.position(link.j, g));
        self.world.obstacles()[self.scratch.pairs[p]].blocks(a, b)
    }

    /// Sets pair `p`'s state to that a fraction `g` along the move, and its link's in `graph`.
    fn update(&mut self, p: usize, g: f64, graph: &mut Links) {
        let blocks = self.pair_blocks(p, g);
        let s = &mut self.scratch;
        let l = s.pair_link[p];
        if blocks != s.blocking[p] {
            s.blocking[p] = blocks;
            if blocks {
                s.blockers[l] += 1;
            } else {
                s.blockers[l] -= 1;
            }
        }
        let (i, j) = (self.links[l].i, self.links[l].j);
        if s.blockers[l] == 0 {
            graph.insert(i, j);
        } else {
            graph.remove(i, j);
        }
    }

    /// Robot `r`'s affine motion over the piece of the move holding fraction `g`.
    fn motion(&self, r: usize, g: f64) -> Motion {
        self.world.paths()[r].motion(self.scratch.x[r], self.scratch.d[r], g)
    }

    /// Sets up the move from `x` to `y`: directions, breakpoints, swept boxes, culled obstacles.
    fn prepare(&mut self, x: &[f64], y: &[f64]) {
        let s = &mut self.scratch;
        s.x.clear();
        s.x.extend_from_slice(x);
        s.d.clear();
        s.d.extend(x.iter().zip(y).map(|(a, b)| b - a));
        for (r, path) in self.world.paths().iter().enumerate() {
            let (from, to) = (x[r], y[r]);
            path.breaks(from, to - from, &mut s.breaks[r]);
            let (lo, hi) = (from.min(to), from.max(to));
            let mut swept = Aabb::around([path.at(lo), path.at(hi)]);
            for (v, &l) in path.vertex_lengths().iter().enumerate() {
                if lo < l && l < hi {
                    swept.add(path.vertices()[v]);
                }
            }
            s.swept[r] = swept;
        }
        s.pairs.clear();
        s.pair_start.clear();
        s.pair_link.clear();
        for (l, link) in self.links.iter().enumerate() {
            s.pair_start.push(s.pairs.len());
            let swept = s.swept[link.i].union(s.swept[link.j]);
            for &k in &link.can_block {
                if self.boxes[k].meets(&swept) {
                    s.pairs.push(k);
                    s.pair_link.push(l);
                }
            }
        }
        s.pair_start.push(s.pairs.len());
    }

    /// Pushes link `l`'s events over the whole move, piece by piece.
    fn link_events(&mut self, l: usize, events: &mut Vec<Event>) {
        let (i, j) = (self.links[l].i, self.links[l].j);
        let (mut bi, mut bj) = (0, 0);
        let mut g0 = 0.0;
        while g0 < 1.0 {
            let next_i = self.scratch.breaks[i].get(bi).copied().unwrap_or(1.0);
            let next_j = self.scratch.breaks[j].get(bj).copied().unwrap_or(1.0);
            let g1 = next_i.min(next_j).min(1.0);
            if g1 > g0 {
                self.piece_events(l, g0, g1, events);
            }
            bi += usize::from(next_i <= g1);
            bj += usize::from(next_j <= g1);
            g0 = g1;
        }
    }

    /// Pushes link `l`'s events in the piece `[g0, g1]` where both robots move affinely.
    fn piece_events(&self, l: usize, g0: f64, g1: f64, events: &mut Vec<Event>) {
        let link = &self.links[l];
        let mid = 0.5 * (g0 + g1);
        let ends = [self.motion(link.i, mid), self.motion(link.j, mid)];
        let [mi, mj] = ends;
        let s = &self.scratch;
        for pair in s.pair_start[l]..s.pair_start[l + 1] {
            let k = s.pairs[pair];
            let mut push = |g: f64| {
                if g >= g0 - ROOT_WINDOW && g <= g1 + ROOT_WINDOW {
                    let g = g.clamp(g0, g1);
                    if g > 0.0 && g < 1.0 {
                        events.push(Event { g, pair, next: 1.0 });
                    }
                }
            };
            let polygon = &self.world.obstacles()[k];
            let vertices = polygon.vertices();
            let m = vertices.len();
            let edge = |e: usize| (vertices[e], vertices[(e + 1) % m]);
            for (n, &w) in vertices.iter().enumerate() {
                if !self.convex[k][n] {
                    continue;
                }
                let p = [mi.a[0] - w[0], mi.a[1] - w[1]];
                let q = [mj.a[0] - w[0], mj.a[1] - w[1]];
                let c0 = cross(p, q);
                let c1 = cross(p, mj.b) + cross(mi.b, q);
                let c2 = cross(mi.b, mj.b);
                for g in quadratic_roots(c0, c1, c2) {
                    if sight_passes(mi.at(g), mj.at(g), w) {
                        push(g);
                    }
                }
                let scale = (size(p) + size(mi.b)) * (size(q) + size(mj.b));
                if c0.abs().max(c1.abs()).max(c2.abs()) <= VANISHING * scale {
                    // The line of sight pivots about w: it changes where either robot crosses
                    // the line of an edge at w.
                    for e in [(n + m - 1) % m, n] {
                        edge_crossings(edge(e), &ends, &mut push);
                    }
                }
            }
        }
    }

    /// Applies every event at the fraction of `events[k]` to `graph`, each pair taking its
    /// state on the stretch up to its next event; returns the index of the first later event.
    fn apply(&mut self, events: &[Event], mut k: usize, graph: &mut Links) -> usize {
        let g = events[k].g;
        while k < events.len() && events[k].g == g {
            let e = events[k];
            self.update(e.pair, 0.5 * (g + e.next), graph);
            k += 1;
        }
        k
    }

    /// Whether the configuration `x` is connected, by the exact static test.
    fn connected_at(&mut self, x: &[f64]) -> bool {
        let mut positions = std::mem::take(&mut self.scratch.positions);
        positions.clear();
        positions.extend(self.world.paths().iter().zip(x).map(|(p, &s)| p.at(s)));
        let mut graph = std::mem::replace(&mut self.scratch.still, Links::empty(0));
        graph.clear();
        for link in &self.links {
            let (a, b) = (positions[link.i], positions[link.j]);
            if link
                .can_block
                .iter()
                .all(|&k| !self.world.obstacles()[k].blocks(a, b))
            {
                graph.insert(link.i, link.j);
            }
        }
        self.scratch.positions = positions;
        let connected = self.notion.holds(&graph);
        self.scratch.still = graph;
        connected
    }

    /// The answer when the graph is disconnected on `(g, next)` and connected on `(prev, g)`:
    /// a strictly free configuration just before `g`.
    fn stop(&mut self, x: &[f64], y: &[f64], prev: f64, g: f64, next: f64) -> Reach {
        let outage = Some([g, next]);
        let mut point = std::mem::take(&mut self.scratch.point);
        point.resize(x.len(), 0.0);
        let fraction = [g - BACKOFF.min(0.5 * (g - prev)), 0.5 * (prev + g)]
            .into_iter()
            .filter(|&f| f > 0.0)
            .find(|&f| {
                along(x, y, f, &mut point);
                self.connected_at(&point)
            })
            .unwrap_or(0.0);
        self.scratch.point = point;
        Reach { fraction, outage }
    }
}

impl OutageDetector for ExactDetector<'_> {
    fn robots(&self) -> usize {
        self.world.paths().len()
    }

    fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach {
        self.queries += 1;
        self.prepare(x, y);
        let mut events = std::mem::take(&mut self.scratch.events);
        events.clear();
        for l in 0..self.links.len() {
            self.link_events(l, &mut events);
        }
        events.sort_unstable_by(|a, b| a.g.total_cmp(&b.g));
        // Each event learns its pair's next event; `next` ends as each pair's first.
        let pairs = self.scratch.pairs.len();
        let mut next = std::mem::take(&mut self.scratch.next);
        next.clear();
        next.resize(pairs, 1.0);
        for e in events.iter_mut().rev() {
            e.next = next[e.pair];
            next[e.pair] = e.g;
        }
        let mut graph = std::mem::replace(&mut self.scratch.graph, Links::empty(0));
        graph.clear();
        let s = &mut self.scratch;
        s.blocking.clear();
        s.blocking.resize(pairs, false);
        s.blockers.clear();
        s.blockers.resize(self.links.len(), 0);
        for link in &self.links {
            graph.insert(link.i, link.j);
        }
        for (p, &first) in next.iter().enumerate() {
            if self.pair_blocks(p, 0.5 * first) {
                let s = &mut self.scratch;
                let l = s.pair_link[p];
                s.blocking[p] = true;
                s.blockers[l] += 1;
                graph.remove(self.links[l].i, self.links[l].j);
            }
        }
        let mut answer = Reach {
            fraction: 1.0,
            outage: None,
        };
        let (mut prev, mut k) = (0.0, 0);
        loop {
            if !self.notion.holds(&graph) {
                // An outage starts at `prev`, unless it is over within the resolution.
                let start = prev;
                let mut ahead = k;
                while ahead < events.len()
                    && events[ahead].g < start + RESOLUTION
                    && !self.notion.holds(&graph)
                {
                    ahead = self.apply(&events, ahead, &mut graph);
                }
                if !self.notion.holds(&graph) {
                    let end = events.get(k).map_or(1.0, |e| e.g);
                    let before = events[..k]
                        .iter()
                        .rev()
                        .map(|e| e.g)
                        .find(|&e| e < start)
                        .unwrap_or(0.0);
                    answer = self.stop(x, y, before, start, end);
                    break;
                }
                k = ahead;
            }
            if k == events.len() {
                // Connected up to y; y itself too, unless an event rounded past it.
                if !self.connected_at(y) {
                    answer = self.stop(x, y, prev, 1.0, 1.0);
                }
                break;
            }
            prev = events[k].g;
            k = self.apply(&events, k, &mut graph);
        }
        self.scratch.events = events;
        self.scratch.next = next;
        self.scratch.graph = graph;
        answer
    }

    fn free(&mut self, x: &[f64]) -> bool {
        self.connected_at(x)
    }

    fn queries(&self) -> u64 {
        self.queries
    }
}

/// Whether `w`, collinear with `a` and `b`, lies between them (with a little slack: an extra
/// event costs one test, a missed one an outage).
fn sight_passes(a: Point, b: Point, w: Point) -> bool {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let length2 = ab[0] * ab[0] + ab[1] * ab[1];
    if length2 == 0.0 {
        return true;
    }
    let lambda = ((w[0] - a[0]) * ab[0] + (w[1] - a[1]) * ab[1]) / length2;
    (-1e-9..=1.0 + 1e-9).contains(&lambda)
}

/// Pushes where either moving end crosses the line of `edge` (linear in the fraction).
fn edge_crossings(edge: (Point, Point), ends: &[Motion; 2], push: &mut impl FnMut(f64)) {
    let (v, w) = edge;
    let e = [w[0] - v[0], w[1] - v[1]];
    for end in ends {
        let slope = cross(e, end.b);
        if slope != 0.0 {
            push(-cross(e, [end.a[0] - v[0], end.a[1] - v[1]]) / slope);
        }
    }
}

/// The max-norm: within a factor sqrt(2) of the length, which a tolerance does not mind.
fn size(v: Point) -> f64 {
    v[0].abs().max(v[1].abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{block, line};

    #[test]
    fn two_robots_stop_where_the_block_cuts_their_line_of_sight() {
        let world = World::new(
            vec![line(0.0, 10.0), line(2.0, 10.0)],
            vec![block(4.0, 6.0, 0.5, 1.5)],
        )
        .unwrap();
        let mut detector = ExactDetector::new(&world, Connectivity::General);
        // Side by side, the sight line is vertical: it first touches the block at x = 4.
        let reach = detector.reach(&[0.0, 0.0], &[10.0, 10.0]);
        let [start, end] = reach.outage.unwrap();
        assert!(
            (start - 0.4).abs() < 1e-12 && (end - 0.6).abs() < 1e-12,
            "{reach:?}"
        );
        assert!(reach.fraction < 0.4 && reach.fraction > 0.4 - 2e-9);
        assert!(detector.free(&[4.0 - 1e-8, 4.0 - 1e-8]) && !detector.free(&[4.01, 4.01]));
        assert_eq!(detector.queries(), 1);
        let reach = detector.reach(&[0.0, 0.0], &[1.0, 1.0]);
        assert_eq!(
            reach,
            Reach {
                fraction: 1.0,
                outage: None
            }
        );
        // Robot 1 far ahead: the sight line crosses the block all along.
        let reach = detector.reach(&[0.0, 9.0], &[1.0, 10.0]);
        assert_eq!(
            reach,
            Reach {
                fraction: 0.0,
                outage: Some([0.0, 1.0])
            }
        );
    }

    #[test]
    fn a_third_robot_bridges_the_break_only_if_it_sees_past_the_block_in_time() {
        // Robot 2 on y = 4, ahead by `lead`: its sight line to robot 0 at (x, 0) crosses the
        // block's height at x + lead/8 .. x + 3 lead/8, so it clears the block once
        // x + lead/8 >= 6, while robots 0 and 1 abreast lose each other for 4 < x < 6.
        let paths = vec![line(0.0, 30.0), line(2.0, 30.0), line(4.0, 30.0)];
        let world = World::new(paths, vec![block(4.0, 6.0, 0.5, 1.5)]).unwrap();
        let mut detector = ExactDetector::new(&world, Connectivity::General);
        let reach = detector.reach(&[0.0, 0.0, 18.0], &[10.0, 10.0, 28.0]);
        assert_eq!(
            reach,
            Reach {
                fraction: 1.0,
                outage: None
            },
            "clears at x = 3.75"
        );
        let reach = detector.reach(&[0.0, 0.0, 14.0], &[10.0, 10.0, 24.0]);
        let [start, end] = reach.outage.unwrap();
        assert!(
            (start - 0.4).abs() < 1e-12 && (end - 0.425).abs() < 1e-12,
            "{reach:?}"
        );
        assert!(detector.free(&[4.3, 4.3, 18.3]) && !detector.free(&[4.1, 4.1, 18.1]));
    }

    #[test]
    fn local_connectivity_ignores_links_beyond_next_neighbours() {
        // Four robots abreast; a block cuts 1-2 (and so 0-2, 1-3, 0-3) between x = 4 and 6.
        let paths = (0..4).map(|r| line(2.0 * f64::from(r), 10.0)).collect();
        let world = World::new(paths, vec![block(4.0, 6.0, 2.5, 3.5)]).unwrap();
        for notion in [Connectivity::General, Connectivity::Local] {
            let mut detector = ExactDetector::new(&world, notion);
            let reach = detector.reach(&[0.0; 4], &[10.0; 4]);
            assert!(
                (reach.outage.unwrap()[0] - 0.4).abs() < 1e-12,
                "{notion:?}: {reach:?}"
            );
        }
        let local = ExactDetector::new(&world, Connectivity::Local);
        assert_eq!(
            local.links.len(),
            5,
            "three neighbour and two next-neighbour links"
        );
    }
}
