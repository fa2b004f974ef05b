//! The exact planner of Section 6.4: for parallel paths under local connectivity, free space is
//! a union of overlapping convex cells, one per topology and choice of sides of the obstacles
//! (Definition 6.4.2), and A* over the cells that meet either finds a sequence from the start
//! to the goal or proves in finite time that there is none (Algorithm 6.3).
//!
//! Cells are closed, as the verifier's rule has it: a line of sight grazing an obstacle is
//! open. The plan runs through one certified configuration in each intersection of consecutive
//! cells; straight moves between them stay inside a convex cell, so every point is locally
//! connected. Contacts at the start and goal are decided exactly, by holding robots there;
//! elsewhere "infeasible" means no passage with a clearance the slack programs certify above
//! the instance's resolution, about 1e-14 of its largest coordinate.

mod cell;
mod explain;
mod least;
mod proof;
mod restricted;
mod search;
mod slack;

use std::time::{Duration, Instant};

use cell::{Cell, Topology};
pub use explain::Explanation;
pub use least::{LeastOutage, LeastStats, least_outage};
use restricted::Restricted;
pub use restricted::{MAX_PER_LINK, NotRestricted, STRAIGHT};
use search::Graph;
pub use slack::SolverFailure;
use slack::Witness;

use crate::connectivity::Connectivity;
use crate::plan::Switch;
use crate::proof::Infeasibility;
use crate::verify::Verifier;
use crate::world::World;
use search::End;

/// Budgets of a search; unbounded by default (the search always ends).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Settings {
    /// Stop after this long.
    pub time_limit: Option<Duration>,
    /// Stop after expanding this many cells.
    pub max_cells: Option<usize>,
}

/// Which budget ran out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Budget {
    /// [`Settings::time_limit`].
    Time,
    /// [`Settings::max_cells`].
    Cells,
}

/// How far a search has got, reported after every cell it expands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Cells expanded.
    pub cells_explored: usize,
    /// Cells in the graph.
    pub cells_found: usize,
    /// Slack programs solved.
    pub adjacency_tests: usize,
    /// Time so far, s.
    pub seconds: f64,
}

/// How the search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// A plan reaches the goal.
    Solved,
    /// No plan exists: every cell reachable from the start was explored.
    Infeasible,
    /// A budget ran out first.
    GaveUp(Budget),
}

/// What a search did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Wall time, s.
    pub seconds: f64,
    /// Cells expanded.
    pub cells_explored: usize,
    /// Cells in the graph, expanded or not.
    pub cells_found: usize,
    /// n-cells (`T_0`) in the graph: the thesis' count ("381 T0 cells").
    pub nearest_cells: usize,
    /// Slack programs solved.
    pub adjacency_tests: usize,
    /// Cells on the solution, start and goal cells included (0 unless solved).
    pub cells_on_path: usize,
}

/// The answer of the exact planner.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Solved, infeasible, or stopped by a budget.
    pub status: Status,
    /// Configurations from the start to the goal (empty unless solved), robots in the world's
    /// order, m.
    pub waypoints: Vec<Vec<f64>>,
    /// Where the topology changes: at each waypoint between the first and the last.
    pub switches: Vec<Switch>,
    /// The cells of the solution, by index in the graph.
    path: Vec<usize>,
    /// For an infeasible instance, why.
    pub proof: Option<Infeasibility>,
    /// The explored cell adjacency graph ([`Explanation`] shows it).
    graph: Graph,
    /// The instance in its rotated frame.
    restricted: Restricted,
    /// What it took.
    pub stats: Stats,
}

/// Why the exact planner cannot answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The world is not an instance of the restricted problem.
    #[error("not an instance of the exact method's problem: {0}")]
    NotRestricted(#[from] NotRestricted),
    /// The linear-programming solver failed (a numerical failure, not an answer).
    #[error(transparent)]
    Solver(#[from] SolverFailure),
}

/// Plans for `world` by Algorithm 6.3, reporting progress after each cell it expands.
pub fn plan(
    world: &World,
    settings: &Settings,
    observe: impl FnMut(&Progress),
) -> Result<Outcome, Error> {
    let began = Instant::now();
    let r = Restricted::new(world)?;
    let corridors = r.corridors();
    let (starts, goals) = (r.cells_at(0), r.cells_at(1));
    let goal_near = (0..corridors).map(|k| r.mask_at(r.near(k), 1)).collect();
    let (end, graph, tests) = search::search(&r, &starts, &goals, goal_near, settings, observe)?;
    let mut outcome = Outcome {
        status: Status::Infeasible,
        waypoints: Vec::new(),
        switches: Vec::new(),
        path: Vec::new(),
        proof: None,
        stats: Stats {
            cells_explored: graph.nodes.iter().filter(|n| n.expanded).count(),
            cells_found: graph.nodes.len(),
            nearest_cells: graph
                .nodes
                .iter()
                .filter(|n| n.cell.topology == Topology::Nearest)
                .count(),
            adjacency_tests: tests,
            ..Stats::default()
        },
        graph,
        restricted: r,
    };
    match end {
        End::Path(path, inside) => {
            outcome.status = Status::Solved;
            outcome.finish(path, inside, world);
        }
        End::Stopped(budget) => outcome.status = Status::GaveUp(budget),
        End::Exhausted => {
            let verifier = Verifier::new(world, Connectivity::Local);
            outcome.proof = Some(match verifier.unconnected_end() {
                Some(end) => Infeasibility::End(end),
                None => Infeasibility::of(&outcome.restricted, &outcome.graph, &goals),
            })
        }
    }
    outcome.stats.seconds = began.elapsed().as_secs_f64();
    Ok(outcome)
}

impl Restricted {
    /// A configuration of robots from below in the world's order of robots.
    fn world_order(&self, below: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; below.len()];
        self.order.iter().zip(below).for_each(|(&w, &v)| x[w] = v);
        x
    }

    /// The cells whose closures hold the start (`end` 0) or the goal (1): those whose links
    /// are all open there, with the sides found there exactly.
    pub(super) fn cells_at(&self, end: usize) -> Vec<Cell> {
        let corridors = self.corridors();
        Topology::all(self.robots())
            .into_iter()
            .filter_map(|topology| {
                let mut cell = Cell {
                    topology,
                    near: vec![0; corridors],
                    hop: 0,
                };
                for k in (0..corridors).filter(|&k| topology.dropped() != Some(k)) {
                    cell.near[k] = self.mask_at(self.near(k), end)?;
                }
                if let Topology::Bypass { hop, .. } = topology {
                    cell.hop = self.mask_at(self.hop(hop), end)?;
                }
                Some(cell)
            })
            .collect()
    }
}

impl Outcome {
    /// The waypoints and switches of a path of cells.
    fn finish(&mut self, path: Vec<usize>, inside: Option<Witness>, world: &World) {
        let r = &self.restricted;
        let n = r.robots();
        let world_links = |t: Topology| -> Vec<[usize; 2]> {
            t.links(n)
                .into_iter()
                .map(|[a, b]| {
                    let (a, b) = (r.order[a], r.order[b]);
                    [a.min(b), a.max(b)]
                })
                .collect()
        };
        self.waypoints.push(vec![0.0; n]);
        for (i, w) in path.windows(2).enumerate() {
            let meeting = self
                .graph
                .meeting(w[0], w[1])
                .expect("consecutive cells meet");
            self.waypoints.push(r.world_order(&meeting.point));
            let (from, to) = (
                self.graph.nodes[w[0]].cell.topology,
                self.graph.nodes[w[1]].cell.topology,
            );
            let (before, after) = (world_links(from), world_links(to));
            self.switches.push(Switch {
                waypoint: i + 1,
                from: from.label(),
                to: to.label(),
                gives_up: before
                    .iter()
                    .filter(|l| !after.contains(l))
                    .copied()
                    .collect(),
                establishes: after
                    .iter()
                    .filter(|l| !before.contains(l))
                    .copied()
                    .collect(),
            });
        }
        if let Some(w) = inside {
            self.waypoints.push(r.world_order(&w.point));
        }
        self.waypoints.push(world.goal());
        self.stats.cells_on_path = path.len();
        self.path = path;
    }
}
