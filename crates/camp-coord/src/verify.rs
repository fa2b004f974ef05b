//! An independent check that a plan keeps the group connected at every point, not only at
//! samples: the `camp verify` of a plan, by a different route than the outage detector.
//!
//! Each obstacle is cut into triangles (ear clipping). A closed segment misses an open
//! triangle exactly when some axis separates them: both ends weakly outside one edge, or all
//! three corners weakly on one side of the segment's line (the separating axis theorem for a
//! segment and a triangle). Along a straight piece of the plan those are sign conditions on
//! linear and quadratic polynomials in the fraction travelled, so each link's free set is a
//! union of closed intervals whose ends are among the polynomials' roots. The check finds
//! those intervals for every pair of robots, then tests the graph at every interval end and
//! between every two consecutive ends, and each waypoint by the exact static test. Outages
//! narrower than [`RESOLUTION`] of a segment are rounding (see there) and pass.
//!
//! By radio ([`crate::radio`]) a link's walls are fixed between two of the line-of-sight roots,
//! and so is its range: the roots of `|b(g) - a(g)|^2 = range^2` there cut the intervals too,
//! and each stretch's state is the link budget at its middle. That quadratic is expanded in
//! `g`, so where the range is nearly tangent to the move its roots are good only to about
//! 1e-8 of the move (the detector writes it about the closest approach instead): the two may
//! place the ends of so brief a closure differently, or the verifier miss one narrower than
//! that; each stretch's state is still the exact budget at its middle.
//!
//! It assumes nothing the detector assumes (no convex-vertex reasoning, no culling, no
//! special cases for robots touching obstacles) and shares with it only the robots' motion
//! along their paths, the notion of connectivity and, by radio, the link budget's formulas
//! ([`RadioLinks::margin_db`] and the range and walls derived from it, and the distance).

use std::time::Instant;

use crate::connectivity::{Connectivity, Links};
use crate::geometry::{Motion, Point, Polygon, cross, orient, quadratic_roots};
use crate::outage::RESOLUTION;
use crate::proof::Unconnected;
use crate::radio::{RadioLinks, distance};
use crate::world::World;

/// What a passing verification looked at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Report {
    /// Straight pieces of the plan.
    pub segments: usize,
    /// Configurations at which the graph was tested.
    pub tests: usize,
}

/// Why a plan does not keep the group connected, or is not a plan for the world.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Fewer than one waypoint.
    #[error("a plan needs at least one waypoint")]
    Empty,
    /// A waypoint has the wrong number of entries.
    #[error("waypoint {waypoint} has {got} entries, but the world has {robots} robots")]
    Dimension {
        /// Which waypoint.
        waypoint: usize,
        /// Its entries.
        got: usize,
        /// The robots.
        robots: usize,
    },
    /// An entry is not a distance along its robot's path.
    #[error("waypoint {waypoint}: robot {robot} at {value} m is off its path of {length} m")]
    OffPath {
        /// Which waypoint.
        waypoint: usize,
        /// Which robot.
        robot: usize,
        /// The entry.
        value: f64,
        /// The path's length.
        length: f64,
    },
    /// The plan does not start at the start or end at the goal.
    #[error("the {which} waypoint is {got:?}, not the {which} configuration {expected:?}")]
    Endpoint {
        /// "first" or "last".
        which: &'static str,
        /// The waypoint.
        got: Vec<f64>,
        /// The start (all zeros) or the goal (every path's length).
        expected: Vec<f64>,
    },
    /// The group is disconnected somewhere on the plan.
    #[error(
        "outage on segment {segment} (waypoints {segment} -> {}), {fraction:.9} of the way, at \
         {configuration:?}: {}",
        segment + 1,
        lost(cut_off, down)
    )]
    Outage {
        /// The straight piece, by its first waypoint.
        segment: usize,
        /// How far along it.
        fraction: f64,
        /// The configuration there.
        configuration: Vec<f64>,
        /// The robots robot 0 cannot reach (under general connectivity; under local
        /// connectivity possibly none, when only the locality is lost).
        cut_off: Vec<usize>,
        /// Under local connectivity, the neighbour links that are down there.
        down: Vec<DownLink>,
    },
}

/// A neighbour link that is down, and what blocks it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DownLink {
    /// The two robots.
    pub robots: [usize; 2],
    /// The obstacles whose interiors the line of sight crosses (by sight, none when it only
    /// grazes one at an instant of a change).
    pub obstacles: Vec<usize>,
    /// Whether links are by radio: then it is down because its budget through those
    /// obstacles (or through none, out of range) falls short.
    pub by_radio: bool,
}

/// What an outage breaks, in words.
fn lost(cut_off: &[usize], down: &[DownLink]) -> String {
    let links: Vec<String> = down
        .iter()
        .map(|d| {
            let [i, j] = d.robots;
            match (d.by_radio, d.obstacles.as_slice()) {
                (false, []) => format!("{i}-{j} (grazing an obstacle)"),
                (false, [k]) => format!("{i}-{j} (blocked by obstacle {k})"),
                (false, ks) => format!("{i}-{j} (blocked by obstacles {ks:?})"),
                (true, []) => format!("{i}-{j} (out of radio range)"),
                (true, [k]) => {
                    format!("{i}-{j} (short of its radio budget, passing through obstacle {k})")
                }
                (true, ks) => {
                    format!("{i}-{j} (short of its radio budget, passing through obstacles {ks:?})")
                }
            }
        })
        .collect();
    let links = if links.is_empty() {
        String::new()
    } else {
        format!(
            "neighbour links {} are down, more than local connectivity (Definition 6.4.1) allows",
            links.join(", ")
        )
    };
    match (cut_off.is_empty(), links.is_empty()) {
        (false, true) => format!("robots {cut_off:?} are cut off from robot 0"),
        (false, false) => format!("robots {cut_off:?} are cut off from robot 0; {links}"),
        _ => links,
    }
}

/// The waypoints whose consecutive pairs are a plan's straight moves: a plan of one
/// configuration is the move that stays there.
pub(crate) fn moves(waypoints: &[Vec<f64>]) -> std::borrow::Cow<'_, [Vec<f64>]> {
    match waypoints {
        [only] => vec![only.clone(), only.clone()].into(),
        _ => waypoints.into(),
    }
}

/// Checks that `waypoints` is a plan for `world` (from the start to the goal) whose every
/// point is connected under `notion`.
pub fn verify(
    world: &World,
    waypoints: &[Vec<f64>],
    notion: Connectivity,
) -> Result<Report, PlanError> {
    Verifier::new(world, notion).plan(waypoints)
}

/// A plan (anything that holds waypoints) that the verifier passed: only
/// [`Verifier::certify`] makes one, so holding one is the proof that every point of its
/// waypoints keeps the group connected.
#[derive(Debug, Clone, PartialEq)]
pub struct Verified<T> {
    value: T,
    report: Report,
}

impl<T> Verified<T> {
    /// What the verifier looked at.
    pub fn report(&self) -> Report {
        self.report
    }

    /// The plan, no longer vouched for.
    pub fn into_inner(self) -> T {
        self.value
    }
}

impl<T> std::ops::Deref for Verified<T> {
    type Target = T;

    fn deref(&self) -> &T {
        &self.value
    }
}

/// The checks of this module over one world.
pub struct Verifier<'w> {
    world: &'w World,
    solids: Vec<Solid>,
    notion: Connectivity,
}

impl<'w> Verifier<'w> {
    /// The verifier for `world` under `notion`.
    pub fn new(world: &'w World, notion: Connectivity) -> Self {
        Verifier {
            world,
            solids: world.obstacles().iter().map(Solid::new).collect(),
            notion,
        }
    }

    /// Checks a whole plan, as [`verify`] does.
    pub fn plan(&self, waypoints: &[Vec<f64>]) -> Result<Report, PlanError> {
        self.plan_until(waypoints, None)
            .map(|v| v.expect("without a deadline the check runs to the end"))
    }

    /// Checks `plan`'s waypoints unless `deadline` passes first (then `Ok(None)`, so that a
    /// planner's time budget can include the check of its plan), and vouches for it if they
    /// pass.
    pub fn certify<T: AsRef<[Vec<f64>]>>(
        &self,
        plan: T,
        deadline: Option<Instant>,
    ) -> Result<Option<Verified<T>>, PlanError> {
        Ok(self
            .plan_until(plan.as_ref(), deadline)?
            .map(|report| Verified {
                value: plan,
                report,
            }))
    }

    fn plan_until(
        &self,
        waypoints: &[Vec<f64>],
        deadline: Option<Instant>,
    ) -> Result<Option<Report>, PlanError> {
        check_shape(self.world, waypoints)?;
        let mut tests = 0;
        for (segment, pair) in moves(waypoints).windows(2).enumerate() {
            match self
                .segment_until(&pair[0], &pair[1], deadline)
                .map_err(|e| e.on_segment(segment))?
            {
                Some(t) => tests += t,
                None => return Ok(None),
            }
        }
        Ok(Some(Report {
            segments: waypoints.len().saturating_sub(1),
            tests,
        }))
    }

    /// The world it checks plans for.
    pub fn world(&self) -> &'w World {
        self.world
    }

    /// The notion of connectivity it checks.
    pub fn notion(&self) -> Connectivity {
        self.notion
    }

    /// Whether the configuration `x` is connected (the exact static test).
    pub fn free(&self, x: &[f64]) -> bool {
        self.notion.holds(&self.graph_at(x))
    }
}

/// How far a waypoint may lie past either end of its robot's path, as a fraction of the
/// path's length: rounding in another tool's arithmetic, not a different plan (about four
/// million ulps of the length, whatever its scale).
pub const END_TOLERANCE: f64 = 1e-9;

/// Checks that `waypoints` is a plan for `world`: a waypoint per step, one entry per robot
/// within its path, from the start to the goal, each within [`END_TOLERANCE`] of the path's
/// length on either side. Says nothing of connectivity.
pub fn check_shape(world: &World, waypoints: &[Vec<f64>]) -> Result<(), PlanError> {
    let robots = world.paths().len();
    let (first, last) = match (waypoints.first(), waypoints.last()) {
        (Some(f), Some(l)) => (f, l),
        _ => return Err(PlanError::Empty),
    };
    let lengths = world.goal();
    let slack: Vec<f64> = lengths.iter().map(|l| END_TOLERANCE * l).collect();
    for (waypoint, point) in waypoints.iter().enumerate() {
        if point.len() != robots {
            return Err(PlanError::Dimension {
                waypoint,
                got: point.len(),
                robots,
            });
        }
        for (robot, &value) in point.iter().enumerate() {
            let (length, tol) = (lengths[robot], slack[robot]);
            if !(-tol..=length + tol).contains(&value) {
                return Err(PlanError::OffPath {
                    waypoint,
                    robot,
                    value,
                    length,
                });
            }
        }
    }
    let close = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .zip(&slack)
            .all(|((x, y), tol)| (x - y).abs() <= *tol)
    };
    if !close(first, &vec![0.0; robots]) {
        return Err(PlanError::Endpoint {
            which: "first",
            got: first.clone(),
            expected: vec![0.0; robots],
        });
    }
    if !close(last, &lengths) {
        return Err(PlanError::Endpoint {
            which: "last",
            got: last.clone(),
            expected: lengths,
        });
    }
    Ok(())
}

/// An obstacle as triangles whose open interiors, with the open diagonals between them, make
/// up its open interior.
struct Solid {
    triangles: Vec<[Point; 3]>,
    diagonals: Vec<[Point; 2]>,
}

impl Solid {
    fn new(polygon: &Polygon) -> Self {
        let mut ring: Vec<Point> = polygon.vertices().to_vec();
        let (mut triangles, mut diagonals) = (Vec::new(), Vec::new());
        while ring.len() > 3 {
            let n = ring.len();
            let ear = (0..n)
                .find(|&i| is_ear(&ring, i, true))
                .or_else(|| (0..n).find(|&i| is_ear(&ring, i, false)))
                .expect("a simple polygon has an ear (the two ears theorem)");
            let (u, v, w) = (ring[(ear + n - 1) % n], ring[ear], ring[(ear + 1) % n]);
            triangles.push([u, v, w]);
            diagonals.push([u, w]);
            ring.remove(ear);
        }
        triangles.push([ring[0], ring[1], ring[2]]);
        Solid {
            triangles,
            diagonals,
        }
    }

    /// Whether the closed segment `a b` misses the open interior.
    fn misses(&self, a: Point, b: Point) -> bool {
        self.triangles.iter().all(|t| misses_triangle(t, a, b))
            && self.diagonals.iter().all(|d| !runs_along(d, a, b))
    }

    /// The polynomials (as coefficients `c0 + c1 g + c2 g^2`) whose signs decide `misses`
    /// while the ends move as `ma`, `mb`.
    fn conditions(&self, ma: &Motion, mb: &Motion, out: &mut Vec<[f64; 3]>) {
        let side = |u: Point, v: Point, m: &Motion| {
            let e = [v[0] - u[0], v[1] - u[1]];
            [cross(e, [m.a[0] - u[0], m.a[1] - u[1]]), cross(e, m.b), 0.0]
        };
        for t in &self.triangles {
            for k in 0..3 {
                let (u, v) = (t[k], t[(k + 1) % 3]);
                out.push(side(u, v, ma));
                out.push(side(u, v, mb));
                // orient(a, b, t_k) = cross(b - a, t_k - a) with a, b moving.
                let d0 = [mb.a[0] - ma.a[0], mb.a[1] - ma.a[1]];
                let d1 = [mb.b[0] - ma.b[0], mb.b[1] - ma.b[1]];
                let e0 = [u[0] - ma.a[0], u[1] - ma.a[1]];
                let e1 = [-ma.b[0], -ma.b[1]];
                out.push([cross(d0, e0), cross(d0, e1) + cross(d1, e0), cross(d1, e1)]);
            }
        }
        for d in &self.diagonals {
            out.push(side(d[0], d[1], ma));
            out.push(side(d[0], d[1], mb));
        }
    }
}

/// Whether vertex `i` of the counter-clockwise `ring` is an ear: strictly convex, with no other
/// vertex in its triangle (closed, or only open when `closed` is false).
fn is_ear(ring: &[Point], i: usize, closed: bool) -> bool {
    let n = ring.len();
    let (u, v, w) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
    if orient(u, v, w) <= 0.0 {
        return false;
    }
    ring.iter().all(|&p| {
        if p == u || p == v || p == w {
            return true;
        }
        let s = [orient(u, v, p), orient(v, w, p), orient(w, u, p)];
        if closed {
            s.iter().any(|&x| x < 0.0)
        } else {
            s.iter().any(|&x| x <= 0.0)
        }
    })
}

/// The separating axis test: the closed segment `a b` misses the open triangle `t`
/// (counter-clockwise).
fn misses_triangle(t: &[Point; 3], a: Point, b: Point) -> bool {
    let outside_edge = (0..3).any(|k| {
        let (u, v) = (t[k], t[(k + 1) % 3]);
        orient(u, v, a) <= 0.0 && orient(u, v, b) <= 0.0
    });
    if outside_edge || a == b {
        return outside_edge;
    }
    let s = t.map(|c| orient(a, b, c));
    s.iter().all(|&x| x >= 0.0) || s.iter().all(|&x| x <= 0.0)
}

/// Whether the segment `a b` runs along the open diagonal `d` over a positive length.
fn runs_along(d: &[Point; 2], a: Point, b: Point) -> bool {
    if orient(d[0], d[1], a) != 0.0 || orient(d[0], d[1], b) != 0.0 {
        return false;
    }
    let axis = usize::from((d[1][0] - d[0][0]).abs() < (d[1][1] - d[0][1]).abs());
    let (lo, hi) = (d[0][axis].min(d[1][axis]), d[0][axis].max(d[1][axis]));
    let (sa, sb) = (a[axis].min(b[axis]), a[axis].max(b[axis]));
    sa.max(lo) < sb.min(hi)
}

/// Whether the closed segment `a b` misses every one of `solids`.
fn sees(solids: &[Solid], a: Point, b: Point) -> bool {
    solids.iter().all(|s| s.misses(a, b))
}

/// A stretch `(g0, g1)` of a move over which a link's two robots move affinely, as the
/// motions.
type Piece = (f64, f64, [Motion; 2]);

/// The one piece of two points moving straight, from `a[0]` to `a[1]` and from `b[0]` to
/// `b[1]`, and where they are at each fraction.
fn straight(a: [Point; 2], b: [Point; 2]) -> ([Piece; 1], impl Fn(f64) -> [Point; 2]) {
    let motion = |[p, q]: [Point; 2]| Motion {
        a: p,
        b: [q[0] - p[0], q[1] - p[1]],
    };
    let ends = [motion(a), motion(b)];
    ([(0.0, 1.0, ends)], move |g| [ends[0].at(g), ends[1].at(g)])
}

/// Every fraction, from 0 to 1 ascending, where the line of sight between ends moving
/// through `pieces` may start or stop missing `solids`, with the pieces' ends.
fn sight_cuts(solids: &[Solid], pieces: &[Piece]) -> Vec<f64> {
    let (mut cuts, mut conditions) = (vec![0.0, 1.0], Vec::new());
    for (g0, g1, [ma, mb]) in pieces {
        cuts.push(*g0);
        changes(solids, [ma, mb], (*g0, *g1), &mut conditions, &mut cuts);
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    cuts
}

/// Pushes to `out` every fraction in the open `(g0, g1)` where the line of sight between ends
/// moving as `ma` and `mb` may start or stop missing `solids`: the roots of the polynomials
/// whose signs decide it (`conditions` is scratch).
fn changes(
    solids: &[Solid],
    [ma, mb]: [&Motion; 2],
    (g0, g1): (f64, f64),
    conditions: &mut Vec<[f64; 3]>,
    out: &mut Vec<f64>,
) {
    conditions.clear();
    solids.iter().for_each(|s| s.conditions(ma, mb, conditions));
    out.extend(
        conditions
            .iter()
            .flat_map(|c| quadratic_roots(c[0], c[1], c[2]))
            .filter(|&g| g > g0 && g < g1),
    );
}

impl Verifier<'_> {
    /// Whether robots at `a` and `b` are linked past `solids`: they see each other or, in a
    /// world of links by `radio` (whose `solids` are all the obstacles), their budget through
    /// the obstacles they see each other through is met.
    fn linked(&self, solids: &[Solid], radio: Option<&RadioLinks>, a: Point, b: Point) -> bool {
        debug_assert!(radio.is_none() || solids.len() == self.solids.len());
        match radio {
            None => sees(solids, a, b),
            Some(radio) => radio.open(distance(a, b), self.walls_db(radio, a, b)),
        }
    }

    /// What the obstacles between `a` and `b` absorb, dB, by `radio`.
    fn walls_db(&self, radio: &RadioLinks, a: Point, b: Point) -> f64 {
        radio.walls_db((0..self.solids.len()).filter(|&k| !self.solids[k].misses(a, b)))
    }

    /// The closed intervals of fractions in `[0, 1]` over which the link between two points
    /// moving straight, one from `a[0]` to `a[1]` and the other from `b[0]` to `b[1]`, is
    /// open, by the same exact test as a plan's: a closure however short is kept, an isolated
    /// instant of an open link is not.
    pub fn free_along(&self, a: [Point; 2], b: [Point; 2]) -> Vec<[f64; 2]> {
        let (pieces, at) = straight(a, b);
        self.open_intervals(&self.solids, self.world.radio(), &pieces, at)
    }

    /// By radio, what the obstacles between two points moving straight as in
    /// [`Verifier::free_along`] absorb, dB: `(g, loss)` from each fraction `g` where it
    /// changes, the first at 0. Empty by sight.
    pub fn walls_along(&self, a: [Point; 2], b: [Point; 2]) -> Vec<(f64, f64)> {
        let Some(radio) = self.world.radio() else {
            return Vec::new();
        };
        let (pieces, at) = straight(a, b);
        let cuts = sight_cuts(&self.solids, &pieces);
        let mut out: Vec<(f64, f64)> = Vec::new();
        for (g0, walls_db, _) in self.walls(radio, &cuts, at) {
            if out.last().is_none_or(|&(_, last)| last != walls_db) {
                out.push((g0, walls_db));
            }
        }
        out
    }

    /// The stretches between consecutive `cuts` (the [`sight_cuts`] of ends at `at(g)`, past
    /// all the obstacles), each as its start, what the obstacles across it absorb by `radio`
    /// (fixed over it), and its end.
    fn walls(
        &self,
        radio: &RadioLinks,
        cuts: &[f64],
        at: impl Fn(f64) -> [Point; 2],
    ) -> Vec<(f64, f64, f64)> {
        cuts.windows(2)
            .map(|w| {
                let [a, b] = at(0.5 * (w[0] + w[1]));
                (w[0], self.walls_db(radio, a, b), w[1])
            })
            .collect()
    }

    /// The closed intervals of `[0, 1]` over which the link between ends moving affinely
    /// through `pieces` (ascending, covering `[0, 1]`), at `at(g)` exactly, is open past
    /// `solids`, by sight or by `radio`.
    ///
    /// Its state changes only where the line of sight starts or stops missing one of `solids`
    /// and, by radio, where the distance between the ends crosses the range that the walls
    /// between two such instants leave: a root of `|b(g) - a(g)|^2 = range^2`.
    fn open_intervals(
        &self,
        solids: &[Solid],
        radio: Option<&RadioLinks>,
        pieces: &[Piece],
        at: impl Fn(f64) -> [Point; 2],
    ) -> Vec<[f64; 2]> {
        let mut cuts = sight_cuts(solids, pieces);
        if let Some(radio) = radio {
            let stretches = self.walls(radio, &cuts, &at);
            for (lo, walls_db, hi) in stretches {
                let range = radio.range_m(walls_db);
                let mid = 0.5 * (lo + hi);
                let piece = pieces.iter().find(|p| p.0 <= mid && mid <= p.1);
                if let (Some((_, _, [ma, mb])), true) = (piece, range > 0.0 && range.is_finite()) {
                    let d0 = [mb.a[0] - ma.a[0], mb.a[1] - ma.a[1]];
                    let d1 = [mb.b[0] - ma.b[0], mb.b[1] - ma.b[1]];
                    let dot = |u: Point, v: Point| u[0] * v[0] + u[1] * v[1];
                    let c0 = dot(d0, d0) - range * range;
                    let roots = quadratic_roots(c0, 2.0 * dot(d0, d1), dot(d1, d1));
                    cuts.extend(roots.filter(|&g| g > lo && g < hi));
                }
            }
        }
        free_intervals(&mut cuts, |g| {
            let [a, b] = at(g);
            self.linked(solids, radio, a, b)
        })
    }

    /// The obstacles whose interiors the segment `a b` crosses.
    pub(crate) fn blockers(&self, a: Point, b: Point) -> Vec<usize> {
        (0..self.solids.len())
            .filter(|&k| !self.solids[k].misses(a, b))
            .collect()
    }

    /// The links among the robots at `x`, by the exact static test.
    pub(crate) fn graph_at(&self, x: &[f64]) -> Links {
        let positions = self.world.positions(x);
        let n = positions.len();
        let mut graph = Links::empty(n);
        for i in 0..n {
            for j in i + 1..n {
                if self.linked(&self.solids, self.world.radio(), positions[i], positions[j]) {
                    graph.insert(i, j);
                }
            }
        }
        graph
    }

    /// The outage at `x`, a `fraction` of the way along segment 0, where the links are
    /// `graph`: who is cut off, and which neighbour links are down and why.
    fn outage(&self, fraction: f64, x: Vec<f64>, graph: &Links) -> PlanError {
        let reached = graph.reached_from(0);
        let n = graph.robots();
        let down = if self.notion == Connectivity::Local {
            let p = self.world.positions(&x);
            (0..n.saturating_sub(1))
                .filter(|&i| !graph.has(i, i + 1))
                .map(|i| DownLink {
                    robots: [i, i + 1],
                    obstacles: self.blockers(p[i], p[i + 1]),
                    by_radio: self.world.radio().is_some(),
                })
                .collect()
        } else {
            Vec::new()
        };
        PlanError::Outage {
            segment: 0,
            fraction,
            configuration: x,
            cut_off: (0..n).filter(|&r| reached >> r & 1 == 0).collect(),
            down,
        }
    }

    /// The first end of every plan, the start or the goal, that breaks the notion, with
    /// what it lacks; `None` when both keep it.
    pub fn unconnected_end(&self) -> Option<Unconnected> {
        [
            ("start", vec![0.0; self.world.paths().len()]),
            ("goal", self.world.goal()),
        ]
        .into_iter()
        .find_map(|(which, x)| {
            let graph = self.graph_at(&x);
            if self.notion.holds(&graph) {
                return None;
            }
            // What it lacks, in words: the robots cut off and, under local connectivity, the
            // neighbour links down and their obstacles.
            let PlanError::Outage { cut_off, down, .. } = self.outage(0.0, x, &graph) else {
                unreachable!("an outage")
            };
            Some(Unconnected {
                which,
                connectivity: self.notion,
                lacks: lost(&cut_off, &down),
            })
        })
    }

    /// Checks that every point of the straight piece from `x` to `y` is connected, its ends
    /// by the exact static test; returns the number of configurations tested. An outage is
    /// reported on segment 0.
    pub fn segment(&self, x: &[f64], y: &[f64]) -> Result<usize, PlanError> {
        self.segment_until(x, y, None)
            .map(|t| t.expect("without a deadline the check runs to the end"))
    }

    /// [`Verifier::segment`], unless `deadline` passes first (then `Ok(None)`).
    fn segment_until(
        &self,
        x: &[f64],
        y: &[f64],
        deadline: Option<Instant>,
    ) -> Result<Option<usize>, PlanError> {
        for (fraction, end) in [(0.0, x), (1.0, y)] {
            let graph = self.graph_at(end);
            if !self.notion.holds(&graph) {
                return Err(self.outage(fraction, end.to_vec(), &graph));
            }
        }
        let Some(free) = self.free_links(x, y, deadline) else {
            return Ok(None);
        };
        let (tests, runs) = self.failing_runs(x.len(), &free);
        if let Some(first) = runs.first().and_then(|run| run.first()) {
            let at = first.probe;
            let configuration = x.iter().zip(y).map(|(a, b)| a + at * (b - a)).collect();
            return Err(self.outage(at, configuration, &first.graph));
        }
        Ok(Some(tests + 2))
    }

    /// Every pair of robots with the closed intervals of fractions of the straight piece from
    /// `x` to `y` over which they see each other, unless `deadline` passes first (then
    /// `None`).
    pub(crate) fn free_links(
        &self,
        x: &[f64],
        y: &[f64],
        deadline: Option<Instant>,
    ) -> Option<Vec<FreeLink>> {
        let n = x.len();
        let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| b - a).collect();
        let breaks = self.breaks(x, &d);
        let mut free = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                if deadline.is_some_and(|d| Instant::now() >= d) {
                    return None;
                }
                let model = (&self.solids[..], self.world.radio());
                let intervals = self.link_free(model, x, &d, [i, j], &breaks);
                free.push((i, j, intervals));
            }
        }
        Some(free)
    }

    /// Each robot's fractions of the move from `x` by `d` where it passes a vertex.
    pub(crate) fn breaks(&self, x: &[f64], d: &[f64]) -> Vec<Vec<f64>> {
        let paths = self.world.paths();
        (0..x.len())
            .map(|r| {
                let mut b = Vec::new();
                paths[r].breaks(x[r], d[r], &mut b);
                b
            })
            .collect()
    }

    /// The closed intervals of fractions of the move from `x` by `d` over which robots `i`
    /// and `j` are linked past `solids` (all the obstacles, or some), by sight or by `radio`,
    /// given every robot's `breaks`.
    fn link_free(
        &self,
        (solids, radio): (&[Solid], Option<&RadioLinks>),
        x: &[f64],
        d: &[f64],
        [i, j]: [usize; 2],
        breaks: &[Vec<f64>],
    ) -> Vec<[f64; 2]> {
        let paths = self.world.paths();
        let mut cuts: Vec<f64> = vec![0.0, 1.0];
        cuts.extend(&breaks[i]);
        cuts.extend(&breaks[j]);
        cuts.sort_by(f64::total_cmp);
        let pieces: Vec<Piece> = cuts
            .windows(2)
            .filter(|w| w[1] > w[0])
            .map(|w| {
                let mid = 0.5 * (w[0] + w[1]);
                let ends = [
                    paths[i].motion(x[i], d[i], mid),
                    paths[j].motion(x[j], d[j], mid),
                ];
                (w[0], w[1], ends)
            })
            .collect();
        self.open_intervals(solids, radio, &pieces, |g| {
            [paths[i].at(x[i] + g * d[i]), paths[j].at(x[j] + g * d[j])]
        })
    }

    /// The closed intervals of fractions of the move from `x` by `d` (its robots' `breaks`)
    /// over which obstacle `k` alone leaves the line of sight of `link` free, exactly (from its
    /// own polynomials' roots): it blocks the link's sight somewhere in an open stretch unless
    /// one interval covers it (by radio too: the link passes through it there).
    pub(crate) fn free_past(
        &self,
        k: usize,
        (x, d, breaks): (&[f64], &[f64], &[Vec<f64>]),
        link: [usize; 2],
    ) -> Vec<[f64; 2]> {
        self.link_free((&self.solids[k..=k], None), x, d, link, breaks)
    }

    /// The runs of probes along a straight piece, from free intervals `free` of its links
    /// among `n` robots, at which the graph fails the notion and that the verifier flags (all
    /// but those that fit within the resolution), in order; and the number of probes.
    ///
    /// The probes are every interval end and a point between every two consecutive ends: the
    /// graph is constant between two ends, so the runs are every stretch where it fails.
    pub(crate) fn failing_runs(&self, n: usize, free: &[FreeLink]) -> (usize, Vec<Vec<Probe>>) {
        let mut ends: Vec<f64> = free
            .iter()
            .flat_map(|(_, _, iv)| iv.iter().flatten().copied())
            .chain([0.0, 1.0])
            .collect();
        ends.sort_by(f64::total_cmp);
        ends.dedup();
        let probes = ends
            .windows(2)
            .flat_map(|w| [(w[0], [w[0], w[0]]), (0.5 * (w[0] + w[1]), [w[0], w[1]])])
            .chain([(1.0, [1.0, 1.0])]);
        let (mut tests, mut last_pass, mut failing) = (0, 0.0, Vec::new());
        let mut runs = Vec::new();
        // Past the end: the piece's end is tested by the exact static test instead.
        for probe in probes.map(Some).chain([None]) {
            let g = probe.map_or(f64::INFINITY, |(g, _)| g);
            if let Some((g, span)) = probe {
                tests += 1;
                let mut graph = Links::empty(n);
                for (i, j, intervals) in free {
                    if intervals.iter().any(|iv| iv[0] <= g && g <= iv[1]) {
                        graph.insert(*i, *j);
                    }
                }
                if !self.notion.holds(&graph) {
                    failing.push(Probe {
                        probe: g,
                        span,
                        graph,
                    });
                    continue;
                }
            }
            // A failing run is an outage unless it fits within the resolution.
            if !failing.is_empty() {
                let run = std::mem::take(&mut failing);
                if g.min(1.0) - last_pass >= RESOLUTION {
                    runs.push(run);
                }
            }
            last_pass = g;
        }
        (tests, runs)
    }
}

/// A pair of robots and the closed intervals of fractions of a straight piece over which
/// they see each other.
pub(crate) type FreeLink = (usize, usize, Vec<[f64; 2]>);

/// A stretch of a straight piece over which the graph is constant and fails the notion.
#[derive(Debug, Clone)]
pub(crate) struct Probe {
    /// Where it was tested, a fraction of the piece.
    pub probe: f64,
    /// The stretch: `[g, g]` for an instant, else the open stretch between two interval ends.
    pub span: [f64; 2],
    /// The links there.
    pub graph: Links,
}

impl PlanError {
    /// The same error, placed on the plan's segment `segment`.
    fn on_segment(self, segment: usize) -> Self {
        match self {
            PlanError::Outage {
                fraction,
                configuration,
                cut_off,
                down,
                ..
            } => PlanError::Outage {
                segment,
                fraction,
                configuration,
                cut_off,
                down,
            },
            other => other,
        }
    }
}

/// The closed intervals where a link is free, given every point where its state can change
/// (`cuts`, from 0 to 1, which it sorts) and a test of its state: between two cuts the state
/// is that of the midpoint; a cut between two free stretches joins them, and one between two
/// blocked stretches is counted blocked (an isolated free instant is no use to a plan).
fn free_intervals(cuts: &mut Vec<f64>, sees_at: impl Fn(f64) -> bool) -> Vec<[f64; 2]> {
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut intervals: Vec<[f64; 2]> = Vec::new();
    for w in cuts.windows(2) {
        if sees_at(0.5 * (w[0] + w[1])) {
            match intervals.last_mut() {
                Some(last) if last[1] == w[0] => last[1] = w[1],
                _ => intervals.push([w[0], w[1]]),
            }
        }
    }
    intervals
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{block, l_shape, line};

    #[test]
    fn triangles_and_diagonals_see_what_the_polygon_sees() {
        let l = l_shape();
        let solid = Solid::new(&l);
        assert_eq!(solid.triangles.len(), 4);
        let grid: Vec<Point> = (-1..=3)
            .flat_map(|x| (-1..=3).map(move |y| [f64::from(x), f64::from(y)]))
            .chain([[0.5, 0.5], [1.5, 0.5], [0.5, 1.5]])
            .collect();
        for &a in &grid {
            for &b in &grid {
                if a != b && !l.contains(a) && !l.contains(b) {
                    assert_eq!(solid.misses(a, b), !l.blocks(a, b), "{a:?} -> {b:?}");
                }
            }
        }
    }

    #[test]
    fn two_robots_cannot_pass_a_block_between_their_paths() {
        let world = World::new(
            vec![line(0.0, 10.0), line(2.0, 10.0)],
            vec![block(4.0, 5.0, 0.5, 1.5)],
        )
        .unwrap();
        match verify(
            &world,
            &[vec![0.0, 0.0], vec![10.0, 10.0]],
            Connectivity::General,
        ) {
            Err(PlanError::Outage {
                segment: 0,
                fraction,
                cut_off,
                ..
            }) => {
                assert!(fraction > 0.4 && fraction < 0.5, "{fraction}");
                assert_eq!(cut_off, vec![1]);
            }
            other => panic!("expected an outage, got {other:?}"),
        }
    }

    #[test]
    fn a_local_outage_names_the_neighbour_links_down_and_their_obstacles() {
        // Abreast, robots 0 and 1 lose sight of each other under the block between them.
        let world = World::new(
            vec![line(0.0, 10.0), line(2.0, 10.0), line(4.0, 10.0)],
            vec![block(4.0, 6.0, 0.5, 1.5)],
        )
        .unwrap();
        let plan = [vec![0.0; 3], vec![10.0; 3]];
        match verify(&world, &plan, Connectivity::Local) {
            Err(e @ PlanError::Outage { .. }) => {
                let PlanError::Outage { ref down, .. } = e else {
                    unreachable!()
                };
                assert_eq!(
                    down,
                    &vec![DownLink {
                        robots: [0, 1],
                        obstacles: vec![0],
                        by_radio: false,
                    }]
                );
                assert!(
                    e.to_string()
                        .contains("neighbour links 0-1 (blocked by obstacle 0) are down"),
                    "{e}"
                );
            }
            other => panic!("expected an outage, got {other:?}"),
        }
    }

    #[test]
    fn ends_within_a_relative_tolerance_pass_on_both_sides() {
        let world = World::new(vec![line(0.0, 10.0)], vec![]).unwrap();
        let ulp = |x: f64, k: i64| f64::from_bits((x.to_bits() as i64 + k) as u64);
        for last in [ulp(10.0, 1), ulp(10.0, -1000), 10.0 + 9e-9, 10.0 - 9e-9] {
            assert!(verify(&world, &[vec![0.0], vec![last]], Connectivity::General).is_ok());
        }
        assert!(matches!(
            verify(
                &world,
                &[vec![0.0], vec![10.0 + 1e-7]],
                Connectivity::General
            ),
            Err(PlanError::OffPath { .. })
        ));
        assert!(matches!(
            verify(
                &world,
                &[vec![0.0], vec![10.0 - 1e-7]],
                Connectivity::General
            ),
            Err(PlanError::Endpoint { which: "last", .. })
        ));
        // A deadline already past stops the check before it is done.
        let pair = World::new(vec![line(0.0, 10.0), line(2.0, 10.0)], vec![]).unwrap();
        let plan = [vec![0.0, 0.0], vec![10.0, 10.0]];
        let v = Verifier::new(&pair, Connectivity::General);
        assert_eq!(v.plan_until(&plan, Some(Instant::now())).unwrap(), None);
        assert!(v.plan_until(&plan, None).unwrap().is_some());
    }

    #[test]
    fn a_third_robot_that_leads_far_enough_bridges_the_block() {
        // As in the detector's test: robot 2 on y = 4 leading by 18 m clears the block in time,
        // leading by 14 m it does not (outage for 4 < x < 4.25).
        let paths = vec![line(0.0, 30.0), line(2.0, 30.0), line(4.0, 30.0)];
        let world = World::new(paths, vec![block(4.0, 6.0, 0.5, 1.5)]).unwrap();
        let plan = |lead: f64| {
            vec![
                vec![0.0, 0.0, 0.0],
                vec![0.0, 0.0, lead],
                vec![10.0, 10.0, 10.0 + lead],
                vec![30.0, 30.0, 30.0],
            ]
        };
        let verified = verify(&world, &plan(18.0), Connectivity::General).unwrap();
        assert_eq!(verified.segments, 3);
        match verify(&world, &plan(14.0), Connectivity::General) {
            Err(PlanError::Outage {
                segment: 1,
                fraction,
                cut_off,
                ..
            }) => {
                assert!((0.4..=0.425).contains(&fraction), "{fraction}");
                assert_eq!(cut_off, vec![1, 2]);
            }
            other => panic!("expected an outage, got {other:?}"),
        }
        assert!(matches!(
            verify(&world, &plan(18.0)[1..], Connectivity::General),
            Err(PlanError::Endpoint { which: "first", .. })
        ));
        assert!(matches!(
            verify(
                &world,
                &[vec![0.0, 0.0, 0.0], vec![31.0, 30.0, 30.0]],
                Connectivity::General
            ),
            Err(PlanError::OffPath {
                waypoint: 1,
                robot: 0,
                ..
            })
        ));
    }
}
