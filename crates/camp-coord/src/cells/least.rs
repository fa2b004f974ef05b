//! Least-outage plans for the restricted problem (the open question of the thesis' Section
//! 7.1.1): when no plan keeps the group locally connected, the plan whose longest outage is
//! shortest, then whose total time disconnected is least, timed at the robots' top speeds.
//!
//! Free space is the union of the cells (Definition 6.4.2), so it falls into components: the
//! classes of cells joined by meetings. A plan is a walk through components with outages in
//! between, and an outage that leaves the closure of one component and next reaches the
//! closure of another lasts at least the least time between them: the linear program of
//! [`super::slack::crossing`], minimised over their cells. Both the start and the goal are
//! regions of their own. So the least longest outage is the bottleneck value of the complete
//! graph on the regions weighted by those times, and the least total among the plans that
//! reach it is the shortest path over the edges no longer than it. The straight moves between
//! the programs' minimisers realise both: a straight crossing that passes through a third
//! component only splits into shorter outages, which a shorter walk would already use.
//!
//! Exact for convex obstacles, up to the slack program's resolution (a passage narrower is
//! crossed as an outage of that width) and the programs' accuracy. The cells see an obstacle as
//! its convex hull, so with a non-convex one the plan is only an upper bound, and no lower
//! bound is claimed.

use std::collections::{HashSet, VecDeque};
use std::time::Instant;

use super::cell::{ALL, Cell, LinkId, Topology};
use super::restricted::{Restricted, Row};
use super::slack::{Crossing, Region, SolverFailure, Witness, crossing, max_slack};
use super::{Budget, Error, Settings};
use crate::world::World;

/// A least-outage plan of the restricted problem, or how far its search got.
#[derive(Debug, Clone, PartialEq)]
pub struct LeastOutage {
    /// The plan from the start to the goal, robots in the world's order, m; empty if a budget
    /// ran out.
    pub waypoints: Vec<Vec<f64>>,
    /// The least longest outage, s, as the programs computed it (the verifier measures the
    /// plan's own).
    pub longest_s: f64,
    /// The least total time disconnected among plans with that longest outage, s.
    pub total_s: f64,
    /// Whether `longest_s` is also a lower bound for every plan: all obstacles convex.
    pub proven: bool,
    /// The budget that ran out, if one did.
    pub gave_up: Option<Budget>,
    /// What it took.
    pub stats: LeastStats,
}

/// What a least-outage search did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LeastStats {
    /// Wall time, s.
    pub seconds: f64,
    /// Cells that the slack program finds nonempty: every cell of the decomposition.
    pub cells: usize,
    /// Components of free space they form.
    pub components: usize,
    /// Slack programs solved (cells' interiors and meetings).
    pub adjacency_tests: usize,
    /// Crossing programs solved.
    pub crossing_tests: usize,
}

/// The least-outage plan for `world` at the robots' top `speeds` (m/s, the world's order).
///
/// # Panics
/// Unless there is one positive speed per robot.
pub fn least_outage(
    world: &World,
    speeds: &[f64],
    settings: &Settings,
) -> Result<LeastOutage, Error> {
    let began = Instant::now();
    let r = Restricted::new(world)?;
    assert!(
        speeds.len() == r.robots() && speeds.iter().all(|&v| v > 0.0),
        "one positive speed per robot"
    );
    let mut search = Search {
        r: &r,
        settings,
        began,
        speeds: r.order.iter().map(|&w| speeds[w]).collect(),
        cells: Vec::new(),
        rows: Vec::new(),
        holding: [0, 1].map(|end| r.cells_at(end).into_iter().collect()),
        stats: LeastStats::default(),
    };
    let mut answer = LeastOutage {
        waypoints: Vec::new(),
        longest_s: f64::INFINITY,
        total_s: f64::INFINITY,
        proven: world
            .obstacles()
            .iter()
            .all(|o| (0..o.vertices().len()).all(|i| o.convex_at(i))),
        gave_up: None,
        stats: LeastStats::default(),
    };
    match search.run() {
        Ok((below, longest_s, total_s)) => {
            answer.waypoints = below.iter().map(|s| r.world_order(s)).collect();
            *answer.waypoints.last_mut().expect("the goal") = world.goal();
            (answer.longest_s, answer.total_s) = (longest_s, total_s);
        }
        Err(Stop::Budget(budget)) => answer.gave_up = Some(budget),
        Err(Stop::Solver(e)) => return Err(e.into()),
    }
    answer.stats = LeastStats {
        seconds: began.elapsed().as_secs_f64(),
        ..search.stats
    };
    Ok(answer)
}

/// Why a search stopped early.
enum Stop {
    Budget(Budget),
    Solver(SolverFailure),
}

impl From<SolverFailure> for Stop {
    fn from(e: SolverFailure) -> Self {
        Stop::Solver(e)
    }
}

struct Search<'a> {
    r: &'a Restricted,
    settings: &'a Settings,
    began: Instant,
    /// Top speeds, robots from below.
    speeds: Vec<f64>,
    /// Every nonempty cell, with a configuration inside it.
    cells: Vec<(Cell, Witness)>,
    /// Each cell's rows, the inequalities of its closure.
    rows: Vec<Vec<Row>>,
    /// The cells whose closures hold the start and the goal, decided exactly.
    holding: [HashSet<Cell>; 2],
    stats: LeastStats,
}

/// A plan (robots from below) with its longest and total outage.
type Found = (Vec<Vec<f64>>, f64, f64);

/// Two cells that meet, and a configuration inside both.
type Meeting = (usize, usize, Vec<f64>);

/// A crossing between two regions: the cell (or end) it leaves, the one it reaches, and the
/// move.
type Edge = (usize, usize, Crossing);

impl Search<'_> {
    fn run(&mut self) -> Result<Found, Stop> {
        let n = self.r.robots();
        let everywhere = self.slack(&[])?.expect("the box has an interior");
        for topology in Topology::all(n) {
            let cell = Cell {
                topology,
                near: vec![0; self.r.corridors()],
                hop: 0,
            };
            let slots: Vec<(LinkId, usize)> = cell
                .links(self.r.corridors())
                .flat_map(|(l, _)| (0..self.r.link(l).obstacles.len()).map(move |b| (l, b)))
                .collect();
            self.grow(cell, &slots, 0, everywhere.clone())?;
        }
        self.stats.cells = self.cells.len();
        self.rows = self
            .cells
            .iter()
            .map(|(cell, _)| self.cell_rows(cell))
            .collect();
        let (component, meetings) = self.components()?;
        let components = component.iter().max().map_or(0, |&c| c + 1);
        self.stats.components = components;
        // Regions: the cells, then the start and the goal; groups: the components, then the
        // start and the goal.
        let (start, goal) = (self.cells.len(), self.cells.len() + 1);
        let group = |node: usize| match node {
            _ if node == start => components,
            _ if node == goal => components + 1,
            _ => component[node],
        };
        let groups = components + 2;
        let mut best: Vec<Vec<Option<Edge>>> = vec![vec![None; groups]; groups];
        let ends = [vec![0.0; n], self.r.length.clone()];
        for a in 0..self.cells.len() + 2 {
            for b in a + 1..self.cells.len() + 2 {
                let (ga, gb) = (group(a), group(b));
                if ga == gb {
                    continue;
                }
                self.check()?;
                let c = match b.checked_sub(start) {
                    // The end is in the cell's closure: no move at all.
                    Some(end) if a < start && self.holding[end].contains(&self.cells[a].0) => {
                        Crossing {
                            from: ends[end].clone(),
                            to: ends[end].clone(),
                            seconds: 0.0,
                        }
                    }
                    _ => {
                        self.stats.crossing_tests += 1;
                        let (ra, rb) = (self.region(a, &ends), self.region(b, &ends));
                        crossing(ra, rb, &self.r.length, &self.speeds)?
                    }
                };
                if best[ga][gb]
                    .as_ref()
                    .is_none_or(|(_, _, old)| c.seconds < old.seconds)
                {
                    let back = Crossing {
                        from: c.to.clone(),
                        to: c.from.clone(),
                        seconds: c.seconds,
                    };
                    best[gb][ga] = Some((b, a, back));
                    best[ga][gb] = Some((a, b, c));
                }
            }
        }
        let weight = |g: usize, h: usize| best[g][h].as_ref().map(|(_, _, c)| c.seconds);
        let (s, t) = (components, components + 1);
        let longest = dijkstra(groups, s, weight, f64::max).0[t];
        // Among the walks whose crossings are no longer than the bottleneck (to rounding),
        // the shortest in total. The start and the goal are always joined directly.
        let limit = longest * (1.0 + 1e-12) + 1e-15;
        let within = |g: usize, h: usize| weight(g, h).filter(|&w| w <= limit);
        let (total, previous) = dijkstra(groups, s, within, |a, b| a + b);
        let mut walk = vec![t];
        while walk[walk.len() - 1] != s {
            walk.push(previous[walk[walk.len() - 1]]);
        }
        walk.reverse();
        let total = total[t];
        let mut waypoints = vec![ends[0].clone()];
        let mut at = start;
        for pair in walk.windows(2) {
            let (from, to, c) = best[pair[0]][pair[1]]
                .as_ref()
                .expect("an edge of the walk");
            if at < start {
                waypoints.extend(self.route(at, *from, &meetings));
            }
            waypoints.extend([c.from.clone(), c.to.clone()]);
            at = *to;
        }
        waypoints.dedup();
        Ok((waypoints, longest, total))
    }

    /// Decides the cell's sides slot by slot (a link's obstacles in the order the robots meet
    /// them), keeping only sides whose rows so far hold somewhere: a mask whose first sides
    /// cannot hold together has no completion that can. `witness` is inside the rows decided.
    fn grow(
        &mut self,
        cell: Cell,
        slots: &[(LinkId, usize)],
        decided: usize,
        witness: Witness,
    ) -> Result<(), Stop> {
        if decided == slots.len() {
            if self
                .settings
                .max_cells
                .is_some_and(|m| self.cells.len() >= m)
            {
                return Err(Stop::Budget(Budget::Cells));
            }
            self.cells.push((cell, witness));
            return Ok(());
        }
        let corridors = self.r.corridors();
        let (link, bit) = slots[decided];
        for side in 0..2 {
            self.check()?;
            let next = cell.with(link, cell.mask(link, corridors) | side << bit, corridors);
            let rows: Vec<Row> = slots[..=decided]
                .iter()
                .flat_map(|&(l, b)| self.r.link(l).rows(next.mask(l, corridors), 1 << b))
                .copied()
                .collect();
            if let Some(w) = self.slack(&rows)? {
                self.grow(next, slots, decided + 1, w)?;
            }
        }
        Ok(())
    }

    /// Each cell's component, and the meetings found that join them (a spanning forest of
    /// each component, with a configuration inside both cells of each). Only cells that may
    /// meet by Properties 6.4.3 and 6.4.4 are tested, and only while in different components.
    fn components(&mut self) -> Result<(Vec<usize>, Vec<Meeting>), Stop> {
        let count = self.cells.len();
        let mut parent: Vec<usize> = (0..count).collect();
        fn root(parent: &mut [usize], mut a: usize) -> usize {
            while parent[a] != a {
                parent[a] = parent[parent[a]];
                a = parent[a];
            }
            a
        }
        let mut meetings = Vec::new();
        for a in 0..count {
            for b in a + 1..count {
                if !may_meet(&self.cells[a].0, &self.cells[b].0) {
                    continue;
                }
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                if ra == rb {
                    continue;
                }
                self.check()?;
                let rows = [&self.rows[a][..], &self.rows[b][..]].concat();
                if let Some(w) = self.slack(&rows)? {
                    parent[ra] = rb;
                    meetings.push((a, b, w.point));
                }
            }
        }
        let mut label = vec![usize::MAX; count];
        let mut next = 0;
        let component = (0..count)
            .map(|a| {
                let r = root(&mut parent, a);
                if label[r] == usize::MAX {
                    label[r] = next;
                    next += 1;
                }
                label[r]
            })
            .collect();
        Ok((component, meetings))
    }

    /// Configurations from inside cell `from` to inside cell `to` of one component, through
    /// the meetings between them: each straight move stays in one convex cell.
    fn route(&self, from: usize, to: usize, meetings: &[Meeting]) -> Vec<Vec<f64>> {
        if from == to {
            return vec![self.cells[from].1.point.clone()];
        }
        let mut previous = vec![None; self.cells.len()];
        let mut queue = VecDeque::from([from]);
        previous[from] = Some((from, usize::MAX));
        while let Some(a) = queue.pop_front() {
            for (m, (p, q, _)) in meetings.iter().enumerate() {
                let b = match a {
                    _ if a == *p => *q,
                    _ if a == *q => *p,
                    _ => continue,
                };
                if previous[b].is_none() {
                    previous[b] = Some((a, m));
                    queue.push_back(b);
                }
            }
        }
        let mut points = Vec::new();
        let mut at = to;
        while at != from {
            let (before, m) = previous[at].expect("cells of one component are joined");
            points.push(meetings[m].2.clone());
            at = before;
        }
        points.reverse();
        points
    }

    /// Node `node` as a region: a cell's closure, or (past the cells) the start or the goal
    /// of `ends`.
    fn region<'a>(&'a self, node: usize, ends: &'a [Vec<f64>; 2]) -> Region<'a> {
        match node.checked_sub(self.cells.len()) {
            None => Region::Closure(&self.rows[node], &self.cells[node].1.held),
            Some(end) => Region::At(&ends[end]),
        }
    }

    /// Every row of a cell.
    fn cell_rows(&self, cell: &Cell) -> Vec<Row> {
        cell.links(self.r.corridors())
            .flat_map(|(l, m)| self.r.link(l).rows(m, ALL))
            .copied()
            .collect()
    }

    fn slack(&mut self, rows: &[Row]) -> Result<Option<Witness>, Stop> {
        self.stats.adjacency_tests += 1;
        Ok(max_slack(rows, self.r)?)
    }

    /// Stops once the time limit has passed.
    fn check(&self) -> Result<(), Stop> {
        match self.settings.time_limit {
            Some(t) if self.began.elapsed() >= t => Err(Stop::Budget(Budget::Time)),
            _ => Ok(()),
        }
    }
}

/// Whether two cells can meet at all (Properties 6.4.3 and 6.4.4): an n-cell and a t-cell,
/// or two t-cells dropping the same link, whose neighbour links agree on every side.
fn may_meet(a: &Cell, b: &Cell) -> bool {
    let dropped = match (a.topology, b.topology) {
        (Topology::Nearest, Topology::Nearest) => return false,
        (Topology::Nearest, t) | (t, Topology::Nearest) => t.dropped(),
        (s, t) if s.dropped() == t.dropped() && s != t => s.dropped(),
        _ => return false,
    };
    (0..a.near.len()).all(|k| Some(k) == dropped || a.near[k] == b.near[k])
}

/// Dijkstra's algorithm from `s` over `nodes` nodes with edge weights `weight` (`None`: no
/// edge), a walk's value joining its edges by `join` (`+` for the length, `max` for the
/// longest edge; both never decrease along a walk): each node's least value and the node
/// before it on a walk that has it.
fn dijkstra(
    nodes: usize,
    s: usize,
    weight: impl Fn(usize, usize) -> Option<f64>,
    join: impl Fn(f64, f64) -> f64,
) -> (Vec<f64>, Vec<usize>) {
    let mut value = vec![f64::INFINITY; nodes];
    let mut previous = vec![usize::MAX; nodes];
    let mut done = vec![false; nodes];
    value[s] = 0.0;
    while let Some(a) = (0..nodes)
        .filter(|&a| !done[a] && value[a].is_finite())
        .min_by(|&a, &b| value[a].total_cmp(&value[b]))
    {
        done[a] = true;
        for b in (0..nodes).filter(|&b| !done[b]) {
            if let Some(w) = weight(a, b)
                && join(value[a], w) < value[b]
            {
                value[b] = join(value[a], w);
                previous[b] = a;
            }
        }
    }
    (value, previous)
}

#[cfg(test)]
mod tests {
    use std::collections::VecDeque;

    use super::*;
    use crate::connectivity::Connectivity;
    use crate::fixtures::{block, cut_corridors, line, walled};
    use crate::outages::outages;
    use crate::plan::TimedPlan;
    use crate::verify::verify;

    fn solve(world: &World, speeds: &[f64]) -> LeastOutage {
        let answer = least_outage(world, speeds, &Settings::default()).expect("restricted");
        assert_eq!(answer.gave_up, None);
        answer
    }

    /// The plan's outages as the verifier measures them: the longest and the total.
    fn measured(world: &World, answer: &LeastOutage, speeds: &[f64]) -> (f64, f64) {
        let timed = TimedPlan::new(world.clone(), answer.waypoints.clone(), speeds)
            .expect("a plan for the world");
        let found = outages(&timed, Connectivity::Local);
        let longest = found.iter().map(|o| o.duration_s).fold(0.0, f64::max);
        (longest, found.iter().map(|o| o.duration_s).sum())
    }

    /// Robots on y = 0 and y = 2 behind the wall [4, 5] x [0.5, 1.5]. The line of sight
    /// crosses y = 0.5 and y = 1.5 at `0.75 s_0 + 0.25 s_1` and `0.25 s_0 + 0.75 s_1`, and
    /// both must go from at most 4 to at least 5: at speeds `v` the least outage is
    /// `1 / min(0.75 v_0 + 0.25 v_1, 0.25 v_0 + 0.75 v_1)`.
    #[test]
    fn two_robots_pass_a_wall_in_the_closed_form_time() {
        let world = walled(9.0);
        for speeds in [[1.0, 1.0], [1.0, 2.0], [3.0, 0.5]] {
            let answer = solve(&world, &speeds);
            let [v0, v1] = speeds;
            let exact = 1.0 / (0.75 * v0 + 0.25 * v1).min(0.25 * v0 + 0.75 * v1);
            assert!(
                (answer.longest_s - exact).abs() < 1e-7,
                "{answer:?} against {exact}"
            );
            assert!((answer.total_s - exact).abs() < 1e-7, "{answer:?}");
            assert!(answer.proven && answer.stats.components == 2, "{answer:?}");
            let (longest, total) = measured(&world, &answer, &speeds);
            assert!(
                (longest - exact).abs() < 1e-7 && (total - exact).abs() < 1e-7,
                "{longest} {total}"
            );
        }
    }

    #[test]
    fn a_connected_instance_has_a_connected_plan() {
        // A third robot that can lead past the block relays for the other two.
        let world = World::new(
            vec![line(0.0, 10.0), line(1.0, 10.0), line(2.0, 10.0)],
            vec![block(4.0, 6.0, 0.3, 0.7)],
        )
        .expect("clear");
        let answer = solve(&world, &[1.0; 3]);
        assert_eq!((answer.longest_s, answer.total_s), (0.0, 0.0), "{answer:?}");
        verify(&world, &answer.waypoints, Connectivity::Local).expect("connected");
    }

    /// The least longest outage over walks on a grid of the configuration space whose moves
    /// each take `tau` at most (spacing `speeds_r tau` along robot `r`, king moves), by the
    /// static test alone: the least `m` for which the goal is reached with every run of
    /// disconnected grid points entered and left within `m` moves, times `tau`.
    fn grid_optimum(world: &World, speeds: &[f64], tau: f64) -> f64 {
        let goal = world.goal();
        let n = goal.len();
        let sizes: Vec<usize> = (0..n)
            .map(|r| (goal[r] / (speeds[r] * tau)).ceil() as usize + 1)
            .collect();
        let total: usize = sizes.iter().product();
        let coordinates = |mut p: usize| -> Vec<usize> {
            (0..n)
                .map(|r| {
                    let c = p % sizes[r];
                    p /= sizes[r];
                    c
                })
                .collect()
        };
        let at = |c: &[usize]| -> Vec<f64> {
            (0..n)
                .map(|r| (c[r] as f64 * speeds[r] * tau).min(goal[r]))
                .collect()
        };
        let free: Vec<bool> = (0..total)
            .map(|p| world.free(&at(&coordinates(p)), Connectivity::Local))
            .collect();
        let neighbours = |p: usize| -> Vec<usize> {
            let c = coordinates(p);
            let mut out = Vec::new();
            for code in 0..3usize.pow(n as u32) {
                let (mut q, mut stride, mut k, mut moved) = (0usize, 1usize, code, false);
                let mut inside = true;
                for r in 0..n {
                    let step = (k % 3) as isize - 1;
                    k /= 3;
                    moved |= step != 0;
                    let v = c[r] as isize + step;
                    inside &= (0..sizes[r] as isize).contains(&v);
                    q += v.max(0) as usize * stride;
                    stride *= sizes[r];
                }
                if moved && inside {
                    out.push(q);
                }
            }
            out
        };
        let graph: Vec<Vec<usize>> = (0..total).map(neighbours).collect();
        // Within `m` moves: the fewest moves since the last connected point, per point.
        let reaches = |m: usize| -> bool {
            let mut run = vec![usize::MAX; total];
            run[0] = 0;
            let mut queue = VecDeque::from([0]);
            while let Some(p) = queue.pop_front() {
                for &q in &graph[p] {
                    let next = match (free[p], free[q]) {
                        (_, true) if run[p] < m || free[p] => 0,
                        (_, false) if run[p] + 2 <= m => run[p] + 1,
                        _ => continue,
                    };
                    if next < run[q] {
                        run[q] = next;
                        queue.push_back(q);
                    }
                }
            }
            run[total - 1] == 0
        };
        let (mut lo, mut hi) = (0, sizes.iter().sum::<usize>());
        while lo < hi {
            let m = (lo + hi) / 2;
            if reaches(m) { hi = m } else { lo = m + 1 }
        }
        lo as f64 * tau
    }

    /// Three robots on y = 0, 1, 2 and 10 m paths with `walls` between them.
    fn three(walls: Vec<crate::geometry::Polygon>, length: f64) -> World {
        let paths = (0..3).map(|y| line(y as f64, length)).collect();
        World::new(paths, walls).expect("clear")
    }

    #[test]
    fn the_least_outage_is_the_grid_optimum_to_its_resolution() {
        let mut worlds = vec![
            // Two robots behind a wall.
            (
                World::new(
                    vec![line(0.0, 6.0), line(2.0, 6.0)],
                    vec![block(2.0, 3.0, 0.5, 1.5)],
                )
                .expect("clear"),
                0.04,
            ),
            // A boxed robot: walls along both sides of robot 1's path cut both its links
            // while it is between them.
            (
                three(
                    vec![block(3.0, 6.0, 0.3, 0.7), block(3.0, 6.0, 1.3, 1.7)],
                    9.0,
                ),
                0.1,
            ),
            // A relay that cannot reach: robot 2 cannot lead far enough for the hop to clear
            // the wall that cuts robots 0 and 1.
            (three(vec![block(4.0, 6.0, 0.1, 0.9)], 7.0), 0.1),
        ];
        for (paths, triangles, tau) in [(2, 2, 0.04), (3, 6, 0.1)] {
            let generator = cut_corridors(paths, triangles);
            worlds.extend((0..4).map(|seed| (generator.world(seed, 0).expect("a draw"), tau)));
        }
        let mut disconnected = [0; 2];
        for (k, (world, tau)) in worlds.iter().enumerate() {
            let n = world.paths().len();
            let speeds: Vec<f64> = (0..n).map(|r| 1.0 + 0.5 * r as f64).collect();
            let answer = solve(world, &speeds);
            let grid = grid_optimum(world, &speeds, *tau);
            // A crossing's ends lie within a move of grid points, and a grid walk's run
            // within a move of the continuous one: two moves either way.
            assert!(
                (answer.longest_s - grid).abs() <= 2.0 * tau,
                "world {k}: exact {} s, grid {grid} s",
                answer.longest_s
            );
            let (longest, _) = measured(world, &answer, &speeds);
            assert!(
                (longest - answer.longest_s).abs() < 1e-7,
                "{longest} {answer:?}"
            );
            if answer.longest_s > 0.0 {
                disconnected[n - 2] += 1;
            }
        }
        assert!(
            disconnected[0] >= 4 && disconnected[1] >= 4,
            "{disconnected:?}"
        );
    }
}
