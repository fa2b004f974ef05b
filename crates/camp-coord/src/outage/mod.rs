//! The exact outage detector FIRST_OUTAGE of Algorithm 6.2 (L1622-1660): how far the group
//! can move from `x` straight towards `y` before its connectivity graph breaks.
//!
//! Along `x + g (y - x)` each robot moves affinely in `g` between breakpoints where it passes a
//! vertex of its path. A link changes state only at the events of its pairs with the obstacles
//! it may meet ([`events`]), so one exact test inside each interval between a pair's events
//! gives the pair's state on the whole interval, and the first interval in which the graph is
//! disconnected is the first outage. Testing inside intervals, never at the events where
//! everything is tangent, is what makes the answer robust without special cases.
//!
//! Why those events suffice: a link's state is locally constant wherever no obstacle vertex
//! lies on the closed segment `r_i r_j` and neither robot is on an obstacle boundary, which
//! paths keep clear of ([`crate::world::MIN_CLEARANCE`]). Reflex vertices never matter (a line
//! through one is blocked on both sides) and convex ones are the events.
//!
//! **Only the links that matter are followed.** Both notions of connectivity are monotone
//! (adding a link never disconnects), so the graph of the links followed so far, known open,
//! certifies connectivity wherever it is connected. The sweep starts with no link and, wherever
//! that graph is disconnected, follows one more link that could reconnect it (the shortest
//! link between two of its components, [`Connectivity::wanted`]) until it is connected again
//! or no such link is left: then the whole graph is disconnected, an outage. A closed link is
//! followed through one obstacle that blocks it (its witness), until that obstacle's next
//! event; only an open link follows every obstacle it may meet. A move that stays connected
//! so costs about a spanning tree of open links, and an outage the links across the cut,
//! each usually settled by one blocking obstacle. The answers are those of following every
//! link against every obstacle (tested against that by sight, and against the verifier by
//! sight and by radio).
//!
//! **By radio** ([`crate::radio`]) a link is open while its budget through the obstacles it
//! passes is met. Its walls change only at its pairs' events, and between two of them it is
//! open within a range, so a link not behind an opaque obstacle is followed by its timeline:
//! those events, and the instants between them where its distance crosses the range.

mod events;
#[cfg(test)]
mod reference;
mod timeline;

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::connectivity::{Candidates, Connectivity, Links, pairs};
use crate::geometry::{Aabb, Point, convex_hull, convex_polygons_meet};
use crate::radio::{RadioLinks, distance};
use crate::world::World;
use events::{Move, Piece, pair_events};
use timeline::Timeline;

/// How far a straight move from `x` towards `y` stays connected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// The fraction `g` in `[0, 1]` of the move that stays connected: the configuration
    /// [`along`]`(x, y, fraction)`, strictly free. 1 when the move reaches `y`.
    pub fraction: f64,
    /// Where the outage that stops the move starts, and an event after it: the graph is
    /// disconnected throughout this open interval (and perhaps beyond), or at `y` itself when
    /// it is `[1, 1]`. `None` when the move reaches `y`.
    pub outage: Option<[f64; 2]>,
}

/// What a detector has done so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    /// `reach` queries answered.
    pub queries: u64,
    /// Links followed along a move, over all queries (a detector that follows every link
    /// counts them all).
    pub links: u64,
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
    /// What it has done so far.
    fn counts(&self) -> Counts;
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

/// Where a move stops before an outage that starts at `g`: the first of these fractions, in
/// order, at which the static test finds the group connected (else 0). The whole move before
/// `g` is connected (but for stretches narrower than [`RESOLUTION`]), so they depend on `g`
/// alone, not on which events a detector passed on the way.
fn stops_before(g: f64) -> impl Iterator<Item = f64> {
    [g - BACKOFF.min(0.5 * g), 0.5 * g]
        .into_iter()
        .filter(|&f| f > 0.0)
}

/// The resolution of connectivity along a move, as a fraction of it: a disconnected stretch
/// narrower than this is rounding, not an outage. It arises where a path runs exactly through
/// an obstacle vertex: the robot's computed position can fall 1e-16 inside the obstacle.
/// The verifier uses the same resolution.
pub const RESOLUTION: f64 = 1e-12;

/// What a detector knows of a world before any move: the links that matter under the notion
/// and the obstacles that can block each.
#[derive(Debug)]
struct Scene<'w> {
    world: &'w World,
    /// The links' radio model; by sight when `None`.
    radio: Option<&'w RadioLinks>,
    notion: Connectivity,
    links: Vec<Link>,
    /// `link_of[i * n + j]`: the link between robots `i` and `j`, if it matters.
    link_of: Vec<Option<u32>>,
    /// Per obstacle: its bounding box, and which vertices are strictly convex.
    boxes: Vec<Aabb>,
    convex: Vec<Vec<bool>>,
}

/// A link that matters under the notion, and `K(e)`: the obstacles that meet the convex hull
/// of both paths, the only ones that can ever block it.
#[derive(Debug)]
struct Link {
    i: usize,
    j: usize,
    can_block: Vec<usize>,
}

impl<'w> Scene<'w> {
    fn new(world: &'w World, notion: Connectivity) -> Self {
        let n = world.paths().len();
        let obstacles = world.obstacles();
        let obstacle_hulls: Vec<Vec<Point>> = obstacles
            .iter()
            .map(|o| convex_hull(o.vertices()))
            .collect();
        let path_hulls: Vec<Vec<Point>> = world
            .paths()
            .iter()
            .map(|p| convex_hull(p.vertices()))
            .collect();
        let mut link_of = vec![None; n * n];
        let links = pairs(n)
            .filter(|&[i, j]| notion.counts(i, j))
            .enumerate()
            .map(|(l, [i, j])| {
                let both: Vec<Point> = [i, j]
                    .iter()
                    .flat_map(|&r| path_hulls[r].iter().copied())
                    .collect();
                let hull = convex_hull(&both);
                let can_block = (0..obstacles.len())
                    .filter(|&k| convex_polygons_meet(&hull, &obstacle_hulls[k]))
                    .collect();
                let id = u32::try_from(l).expect("at most 64 robots");
                link_of[i * n + j] = Some(id);
                link_of[j * n + i] = Some(id);
                Link { i, j, can_block }
            })
            .collect();
        Scene {
            world,
            radio: world.radio(),
            notion,
            links,
            link_of,
            boxes: obstacles
                .iter()
                .map(|o| Aabb::around(o.vertices().iter().copied()))
                .collect(),
            convex: obstacles
                .iter()
                .map(|o| (0..o.vertices().len()).map(|i| o.convex_at(i)).collect())
                .collect(),
        }
    }

    fn robots(&self) -> usize {
        self.world.paths().len()
    }

    /// Whether link `l` is open between robots at `positions`, by the exact static test.
    fn open_at(&self, l: usize, positions: &[Point]) -> bool {
        let link = &self.links[l];
        self.open_between(l, positions[link.i], positions[link.j])
    }

    /// Whether link `l` is open between its robots at `a` and `b`: by sight, or by its radio
    /// budget through the obstacles it passes.
    fn open_between(&self, l: usize, a: Point, b: Point) -> bool {
        let link = &self.links[l];
        let sight = Aabb::around([a, b]);
        let mut walls = link
            .can_block
            .iter()
            .copied()
            .filter(|&k| self.boxes[k].meets(&sight) && self.world.obstacles()[k].blocks(a, b));
        match self.radio {
            None => walls.next().is_none(),
            Some(radio) => radio.open(distance(a, b), radio.walls_db(walls)),
        }
    }

    /// Whether no link through obstacle `k` is open: every obstacle by sight, the opaque ones
    /// by radio.
    fn opaque(&self, k: usize) -> bool {
        self.radio.is_none_or(|radio| radio.opaque(k))
    }

    /// Whether robots at `positions` are connected, testing only the links that decide it,
    /// those in `likely` first.
    fn connected_at(&self, positions: &[Point], likely: &Links, still: &mut Still) -> bool {
        still.open.clear();
        still.known.clear();
        self.notion.decide(
            &mut still.open,
            &mut still.known,
            likely,
            |i, j| distance2(positions[i], positions[j]),
            |i, j| self.open_at(self.link(i, j), positions),
            &mut still.queue,
        )
    }

    /// The link between robots `i` and `j`, which the notion must name.
    fn link(&self, i: usize, j: usize) -> usize {
        self.link_of[i * self.robots() + j].expect("the notion wants only links that matter")
            as usize
    }
}

/// The links a static test has tested, and found open.
#[derive(Debug, Default)]
struct Still {
    open: Links,
    known: Links,
    queue: Candidates,
}

fn distance2(a: Point, b: Point) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// The exact detector over a [`World`], under a connectivity notion.
#[derive(Debug)]
pub struct ExactDetector<'w> {
    scene: Scene<'w>,
    queries: u64,
    sweep: Sweep,
}

/// How the sweep follows a link along the current move.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Follow {
    /// Not followed: its state is not known.
    No,
    /// Open: every pair of it is followed, none blocks.
    Open,
    /// Blocked: only the pair of its witness, an opaque obstacle that blocks it, is followed
    /// (its stamp alone is current), until the pair's next event; no pair when both robots
    /// stay put, for the whole move.
    Closed,
    /// By radio, through no opaque obstacle: only its timeline is followed ([`timeline`]), a
    /// pair of no obstacle ([`TIMELINE`]) whose events are the instants the link flips.
    Radio,
}

/// The obstacle of a link's timeline pair.
const TIMELINE: u32 = u32::MAX;

/// A link and an obstacle that its swept box meets, along the current move.
#[derive(Debug, Clone, Copy)]
struct Pair {
    link: u32,
    obstacle: u32,
    /// Its events are `event_g[events.0..events.1]`, ascending, once computed.
    events: Option<(u32, u32)>,
    /// The first of its events after the sweep's position.
    cursor: u32,
    /// Whether it blocks from the sweep's position to its next event (known once its events
    /// are).
    blocking: bool,
    /// The stamp of its entry in the queue; older entries are void.
    stamp: u32,
}

/// The state of one query, kept between queries so that they do not allocate: the links
/// followed, and the certificate they make.
#[derive(Debug, Default)]
struct Sweep {
    tracks: Tracks,
    /// The links followed, and those of them open.
    known: Links,
    open: Links,
    /// The links open where the last query ended: likely open where the next one starts.
    likely: Links,
    candidates: Candidates,
    /// Where the robots are, for the test in hand.
    positions: Vec<Point>,
    /// For static tests.
    point: Vec<f64>,
    still: Still,
}

/// How each followed link is followed along the move: its pairs, their events and the queue
/// of the next ones.
#[derive(Debug, Default)]
struct Tracks {
    motion: Move,
    follow: Vec<Follow>,
    /// Per followed link: its pairs, `pairs[range.0..range.1]`, its pieces, and by radio its
    /// timeline pair once made (whose `cursor` is its index in `timelines`).
    link_pairs: Vec<(u32, u32)>,
    link_pieces: Vec<(u32, u32)>,
    timeline: Vec<Option<u32>>,
    pieces: Vec<Piece>,
    pairs: Vec<Pair>,
    event_g: Vec<f64>,
    /// The timelines of the links followed by radio, with their cuts and their pairs'
    /// states.
    timelines: Vec<Timeline>,
    cuts: Vec<(f64, u32)>,
    blocking: Vec<bool>,
    /// Each followed pair's next event: (fraction as ordered bits, pair, stamp).
    queue: BinaryHeap<Reverse<(u64, u32, u32)>>,
    found: Vec<f64>,
    /// Links followed over all queries.
    followed: u64,
}

impl Tracks {
    /// Starts the move from `x` to `y`: no link followed.
    fn start(&mut self, scene: &Scene, x: &[f64], y: &[f64]) {
        self.motion.set(scene.world, x, y);
        self.follow.clear();
        self.follow.resize(scene.links.len(), Follow::No);
        self.link_pairs.resize(scene.links.len(), (0, 0));
        self.link_pieces.resize(scene.links.len(), (0, 0));
        self.timeline.clear();
        self.timeline.resize(scene.links.len(), None);
        self.timelines.clear();
        self.cuts.clear();
        self.blocking.clear();
        self.pieces.clear();
        self.pairs.clear();
        self.event_g.clear();
        self.queue.clear();
    }

    /// Follows link `l` from just after `g`; returns whether it is open then.
    fn follow_link(&mut self, scene: &Scene, l: usize, g: f64) -> bool {
        self.followed += 1;
        let link = &scene.links[l];
        let first = self.pairs.len() as u32;
        if self.motion.d[link.i] == 0.0 && self.motion.d[link.j] == 0.0 {
            // Both robots stay put (a move of a few robots): the link keeps its state, and
            // follows no obstacle.
            self.link_pairs[l] = (first, first);
            let at = |r| self.motion.position(scene.world, r, g);
            let open = scene.open_between(l, at(link.i), at(link.j));
            self.follow[l] = if open { Follow::Open } else { Follow::Closed };
            return open;
        }
        let swept = self.motion.swept[link.i].union(self.motion.swept[link.j]);
        for &k in &link.can_block {
            if scene.boxes[k].meets(&swept) {
                self.pairs.push(Pair {
                    link: l as u32,
                    obstacle: k as u32,
                    events: None,
                    cursor: 0,
                    blocking: false,
                    stamp: 0,
                });
            }
        }
        self.link_pairs[l] = (first, self.pairs.len() as u32);
        let before = self.pieces.len() as u32;
        self.motion
            .pieces(scene.world, (link.i, link.j), &mut self.pieces);
        self.link_pieces[l] = (before, self.pieces.len() as u32);
        self.settle(scene, l, g)
    }

    /// Finds link `l`'s state just after `g`: a pair of an opaque obstacle that blocks it,
    /// tried first where the sight line at `g` meets the obstacle's box, or else by sight
    /// every pair clear, by radio its timeline; returns whether it is open.
    fn settle(&mut self, scene: &Scene, l: usize, g: f64) -> bool {
        let (first, end) = self.link_pairs[l];
        let link = &scene.links[l];
        let sight = Aabb::around([
            self.motion.position(scene.world, link.i, g),
            self.motion.position(scene.world, link.j, g),
        ]);
        let mut witness = None;
        'search: for near in [true, false] {
            for p in first..end {
                let obstacle = self.pairs[p as usize].obstacle as usize;
                if scene.opaque(obstacle)
                    && scene.boxes[obstacle].meets(&sight) == near
                    && self.blocks_after(scene, p, g)
                {
                    witness = Some(p);
                    break 'search;
                }
            }
        }
        match (witness, scene.radio) {
            (Some(w), _) => {
                self.follow_only(scene, l, w, Follow::Closed);
                false
            }
            (None, None) => {
                self.follow[l] = Follow::Open;
                (first..end).for_each(|p| self.schedule(scene, p));
                true
            }
            (None, Some(radio)) => {
                let (t, closed) = self.timeline(scene, radio, l, g);
                self.follow_only(scene, l, t, Follow::Radio);
                !closed
            }
        }
    }

    /// Follows link `l` by pair `w` alone, as `follow` says.
    fn follow_only(&mut self, scene: &Scene, l: usize, w: u32, follow: Follow) {
        let (first, end) = self.link_pairs[l];
        for p in (first..end).chain(self.timeline[l]) {
            self.pairs[p as usize].stamp += 1;
        }
        self.follow[l] = follow;
        self.schedule(scene, w);
    }

    /// Whether pair `p`'s obstacle blocks its link just after `g`, by the exact test in the
    /// middle of the pair's interval between events there (remembered until its next event);
    /// leaves its cursor at its first event after `g`.
    fn blocks_after(&mut self, scene: &Scene, p: u32, g: f64) -> bool {
        let pair = self.pairs[p as usize];
        if let Some((from, to)) = pair.events {
            let next = self.event_g[from as usize..to as usize]
                .get((pair.cursor - from) as usize)
                .copied()
                .unwrap_or(1.0);
            if g < next {
                return pair.blocking;
            }
        }
        let (from, to) = self.events(scene, p);
        let events = &self.event_g[from as usize..to as usize];
        let c = events.partition_point(|&e| e <= g);
        let lo = if c > 0 { events[c - 1] } else { 0.0 };
        let hi = events.get(c).copied().unwrap_or(1.0);
        let mid = 0.5 * (lo + hi);
        let l = pair.link as usize;
        let a = self.motion.position(scene.world, scene.links[l].i, mid);
        let b = self.motion.position(scene.world, scene.links[l].j, mid);
        let blocking = scene.world.obstacles()[pair.obstacle as usize].blocks(a, b);
        let pair = &mut self.pairs[p as usize];
        (pair.cursor, pair.blocking) = (from + c as u32, blocking);
        blocking
    }

    /// Pair `p`'s events, `event_g[from..to]`, computed on first use (a timeline's are made
    /// with it), for [`Tracks::blocks_after`] to test its state by.
    fn events(&mut self, scene: &Scene, p: u32) -> (u32, u32) {
        let pair = self.pairs[p as usize];
        if let Some(range) = pair.events {
            return range;
        }
        let l = pair.link as usize;
        let (from, to) = self.link_pieces[l];
        let k = pair.obstacle as usize;
        self.found.clear();
        pair_events(
            &self.pieces[from as usize..to as usize],
            &scene.world.obstacles()[k],
            &scene.convex[k],
            &mut self.found,
        );
        self.found.sort_unstable_by(f64::total_cmp);
        let start = self.event_g.len() as u32;
        self.event_g.extend_from_slice(&self.found);
        let range = (start, self.event_g.len() as u32);
        self.pairs[p as usize].events = Some(range);
        range
    }

    /// Queues pair `p`'s next event (a timeline's next flip), voiding any older entry.
    fn schedule(&mut self, scene: &Scene, p: u32) {
        if let (TIMELINE, Some(radio)) = (self.pairs[p as usize].obstacle, scene.radio) {
            return self.schedule_flip(scene, radio, p);
        }
        let pair = &mut self.pairs[p as usize];
        pair.stamp += 1;
        let (_, to) = pair.events.expect("a followed pair's events are known");
        if pair.cursor < to {
            let g = self.event_g[pair.cursor as usize];
            self.queue.push(Reverse((g.to_bits(), p, pair.stamp)));
        }
    }

    /// The fraction of the next event of a followed pair.
    fn next_event(&mut self) -> Option<f64> {
        while let Some(&Reverse((g, p, stamp))) = self.queue.peek() {
            if self.pairs[p as usize].stamp == stamp {
                return Some(f64::from_bits(g));
            }
            self.queue.pop();
        }
        None
    }

    /// Moves past every event at `g`, keeping `open` the followed links open.
    fn advance(&mut self, scene: &Scene, g: f64, open: &mut Links) {
        while let Some(&Reverse((bits, p, stamp))) = self.queue.peek() {
            if bits != g.to_bits() {
                break;
            }
            self.queue.pop();
            if self.pairs[p as usize].stamp != stamp {
                continue;
            }
            let l = self.pairs[p as usize].link as usize;
            let (i, j) = (scene.links[l].i, scene.links[l].j);
            if self.follow[l] == Follow::Radio {
                if self.flip(p) {
                    open.remove(i, j);
                } else {
                    open.insert(i, j);
                }
                self.schedule(scene, p);
                continue;
            }
            match (self.follow[l], self.blocks_after(scene, p, g)) {
                (Follow::Open, true) => {
                    self.follow_only(scene, l, p, Follow::Closed);
                    open.remove(i, j);
                }
                (Follow::Closed, false) => {
                    if self.settle(scene, l, g) {
                        open.insert(i, j);
                    }
                }
                _ => self.schedule(scene, p),
            }
        }
    }
}

impl Sweep {
    /// Starts the move from `x` to `y`: no link followed, those open at the end of the last
    /// move likely.
    fn start(&mut self, scene: &Scene, x: &[f64], y: &[f64]) {
        self.tracks.start(scene, x, y);
        self.known.clear();
        std::mem::swap(&mut self.likely, &mut self.open);
        self.open.clear();
    }

    /// Whether the graph is connected just after `g`: follows more links until those open
    /// connect it, or none that could is left.
    fn connected_after(&mut self, scene: &Scene, g: f64) -> bool {
        if scene.notion.holds(&self.open) {
            return true;
        }
        let tracks = &mut self.tracks;
        self.positions.clear();
        let at = (0..scene.robots()).map(|r| tracks.motion.position(scene.world, r, g));
        self.positions.extend(at);
        let positions = &self.positions;
        scene.notion.decide(
            &mut self.open,
            &mut self.known,
            &self.likely,
            |i, j| distance2(positions[i], positions[j]),
            |i, j| tracks.follow_link(scene, scene.link(i, j), g),
            &mut self.candidates,
        )
    }

    /// Whether the configuration `x` is connected, by the exact static test.
    fn connected_at(&mut self, scene: &Scene, x: &[f64]) -> bool {
        self.positions.clear();
        let paths = scene.world.paths();
        self.positions
            .extend(paths.iter().zip(x).map(|(p, &s)| p.at(s)));
        scene.connected_at(&self.positions, &self.open, &mut self.still)
    }

    /// The answer when the graph is disconnected on `(g, next)` and connected before `g`: a
    /// strictly free configuration just before `g`.
    fn stop(&mut self, scene: &Scene, x: &[f64], y: &[f64], [g, next]: [f64; 2]) -> Reach {
        let mut point = std::mem::take(&mut self.point);
        point.resize(x.len(), 0.0);
        let fraction = stops_before(g)
            .find(|&f| {
                along(x, y, f, &mut point);
                self.connected_at(scene, &point)
            })
            .unwrap_or(0.0);
        self.point = point;
        Reach {
            fraction,
            outage: Some([g, next]),
        }
    }

    /// The first outage of the move from `x` to `y`.
    fn reach(&mut self, scene: &Scene, x: &[f64], y: &[f64]) -> Reach {
        self.start(scene, x, y);
        // The sweep is just after `at`, the last event passed.
        let mut at = 0.0;
        loop {
            if !self.connected_after(scene, at) {
                // An outage starts at `at`, unless it is over within the resolution.
                let start = at;
                let end = self.tracks.next_event().unwrap_or(1.0);
                let mut over = false;
                while let Some(g) = self.tracks.next_event().filter(|&g| g < start + RESOLUTION) {
                    self.tracks.advance(scene, g, &mut self.open);
                    if self.connected_after(scene, g) {
                        over = true;
                        break;
                    }
                }
                if !over {
                    return self.stop(scene, x, y, [start, end]);
                }
            }
            let Some(g) = self.tracks.next_event() else {
                // Connected up to y; y itself too, unless an event rounded past it.
                if !self.connected_at(scene, y) {
                    return self.stop(scene, x, y, [1.0, 1.0]);
                }
                return Reach {
                    fraction: 1.0,
                    outage: None,
                };
            };
            self.tracks.advance(scene, g, &mut self.open);
            at = g;
        }
    }
}

impl<'w> ExactDetector<'w> {
    /// The detector for `world` under `notion`. Local connectivity only looks at the links
    /// between neighbours and next neighbours (Definition 6.4.1), so it checks only those.
    pub fn new(world: &'w World, notion: Connectivity) -> Self {
        let n = world.paths().len();
        ExactDetector {
            scene: Scene::new(world, notion),
            queries: 0,
            sweep: Sweep {
                known: Links::empty(n),
                open: Links::empty(n),
                likely: Links::empty(n),
                still: Still {
                    open: Links::empty(n),
                    known: Links::empty(n),
                    queue: Vec::new(),
                },
                ..Sweep::default()
            },
        }
    }

    /// The notion of connectivity this detector keeps.
    pub fn notion(&self) -> Connectivity {
        self.scene.notion
    }
}

impl OutageDetector for ExactDetector<'_> {
    fn robots(&self) -> usize {
        self.scene.robots()
    }

    fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach {
        self.queries += 1;
        self.sweep.reach(&self.scene, x, y)
    }

    fn free(&mut self, x: &[f64]) -> bool {
        self.sweep.connected_at(&self.scene, x)
    }

    fn counts(&self) -> Counts {
        Counts {
            queries: self.queries,
            links: self.sweep.tracks.followed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{block, line, radio};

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
        assert_eq!(detector.counts().queries, 1);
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
            local.scene.links.len(),
            5,
            "three neighbour and two next-neighbour links"
        );
    }

    #[test]
    fn by_radio_a_move_stops_where_the_range_its_walls_leave_runs_out() {
        // Robot 0 drives along y = 0, robot 1 waits at (0, 2): linked while within 2.5 m, so
        // while x <= 1.5. Through a 10 dB wall the range falls to 2.5 / sqrt(10) < 2.
        let paths = vec![line(0.0, 10.0), line(2.0, 10.0)];
        let open = World::new(paths.clone(), vec![])
            .unwrap()
            .with_radio(radio(2.5, vec![]))
            .unwrap();
        let mut detector = ExactDetector::new(&open, Connectivity::General);
        let reach = detector.reach(&[0.0, 0.0], &[10.0, 0.0]);
        let [start, _] = reach.outage.unwrap();
        assert!((start - 0.15).abs() < 1e-12, "{reach:?}");
        // Side by side the link is open all the way, and comes back as robot 1 catches up.
        let reach = detector.reach(&[0.0, 0.0], &[10.0, 10.0]);
        assert_eq!(reach.fraction, 1.0, "{reach:?}");
        let reach = detector.reach(&[5.0, 0.0], &[5.0, 10.0]);
        let [start, end] = reach.outage.unwrap();
        assert!(
            (start - 0.0).abs() < 1e-12 && end <= 0.35 + 1e-12,
            "{reach:?}"
        );
        // A wall between the paths at 4 < x < 6: abreast they lose each other there, unless it
        // absorbs little enough.
        for (attenuation_db, outage) in [(10.0, true), (1.0, false), (f64::INFINITY, true)] {
            let world = World::new(paths.clone(), vec![block(4.0, 6.0, 0.5, 1.5)])
                .unwrap()
                .with_radio(radio(2.5, vec![attenuation_db]))
                .unwrap();
            let mut detector = ExactDetector::new(&world, Connectivity::General);
            let reach = detector.reach(&[0.0, 0.0], &[10.0, 10.0]);
            assert_eq!(
                reach.outage.is_some(),
                outage,
                "{attenuation_db}: {reach:?}"
            );
            if outage {
                assert!((reach.outage.unwrap()[0] - 0.4).abs() < 1e-12, "{reach:?}");
            }
        }
    }
}
