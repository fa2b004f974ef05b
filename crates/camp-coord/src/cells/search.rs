//! Algorithm 6.3: A* over the cell adjacency graph, built as it is searched. A cell is expanded
//! by testing the candidates of Properties 6.4.3 and 6.4.4 with the slack program; each
//! meeting found is an edge, kept with the configuration that proves it.

use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::time::Instant;

use super::cell::{Cell, LinkId, Topology, union};
use super::restricted::{Restricted, Row};
use super::slack::{SolverFailure, Witness, max_slack};
use super::{Budget, Progress, Settings};

/// A cell in the graph.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// The cell.
    pub cell: Cell,
    /// Whether its neighbours were explored.
    pub expanded: bool,
    /// Whether it contains the start (in its closure).
    pub start: bool,
    /// Whether it contains the goal (in its closure).
    pub goal: bool,
}

/// Two cells that meet, and a configuration in both (robots from below, m).
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    /// One cell, by its index in [`Graph::nodes`].
    pub from: usize,
    /// The other.
    pub to: usize,
    /// A configuration inside both, with its certified slack.
    pub witness: Witness,
}

/// The explored part of the cell adjacency graph.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Graph {
    /// The cells found.
    pub nodes: Vec<Node>,
    /// The meetings found.
    pub edges: Vec<Edge>,
}

/// The search's end.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// The cells from a start cell to a goal cell (indices into the graph), and for a single
    /// cell a configuration inside it.
    Path(Vec<usize>, Option<Witness>),
    /// Every cell reachable from the start was explored and none holds the goal.
    Exhausted,
    /// A budget ran out.
    Stopped(Budget),
}

/// The node A* starts from: it stands for the start configuration, joined at no cost to
/// every cell that holds it.
const START: usize = usize::MAX;

struct Search<'a, F> {
    world: &'a Restricted,
    settings: &'a Settings,
    began: Instant,
    graph: Graph,
    ids: HashMap<Cell, usize>,
    /// Neighbours found when each node was expanded.
    adjacent: Vec<Vec<usize>>,
    /// Whether one link with one mask alone has an interior (a cheap necessary condition).
    alone: HashMap<Vec<(LinkId, u64)>, bool>,
    starts: Vec<(usize, Witness)>,
    goals: HashSet<Cell>,
    /// The goal's mask of each neighbour link, `None` where an obstacle cuts it there.
    goal_near: Vec<Option<u64>>,
    /// Corridors some goal cell drops (its goal is reached in a t-cell).
    goal_drops: Vec<bool>,
    rows: Vec<Row>,
    explored: usize,
    tests: usize,
    stopped: Option<Budget>,
    failure: Option<SolverFailure>,
    observe: F,
}

/// Runs Algorithm 6.3 from the cells holding the start towards those holding the goal.
pub fn search(
    world: &Restricted,
    starts: &[Cell],
    goals: &[Cell],
    goal_near: Vec<Option<u64>>,
    settings: &Settings,
    observe: impl FnMut(&Progress),
) -> Result<(End, Graph, usize), SolverFailure> {
    let corridors = world.corridors();
    let mut goal_drops = vec![false; corridors];
    for k in goals.iter().filter_map(|g| g.topology.dropped()) {
        goal_drops[k] = true;
    }
    let mut s = Search {
        world,
        settings,
        began: Instant::now(),
        graph: Graph::default(),
        ids: HashMap::new(),
        adjacent: Vec::new(),
        alone: HashMap::new(),
        starts: Vec::new(),
        goals: goals.iter().cloned().collect(),
        goal_near,
        goal_drops,
        rows: Vec::new(),
        explored: 0,
        tests: 0,
        stopped: None,
        failure: None,
        observe,
    };
    for cell in starts {
        s.fill_rows(&cell.links(corridors).collect::<Vec<_>>());
        s.tests += 1;
        if let Some(w) = max_slack(&s.rows, &world.length)? {
            let id = s.intern(cell.clone());
            s.graph.nodes[id].start = true;
            s.starts.push((id, w));
        }
    }
    let s = RefCell::new(s);
    let found = pathfinding::directed::astar::astar(
        &START,
        |&id| s.borrow_mut().expand(id),
        |&id| s.borrow().heuristic(id),
        |&id| id != START && s.borrow().graph.nodes[id].goal,
    );
    let s = s.into_inner();
    if let Some(e) = s.failure {
        return Err(e);
    }
    let end = match (found, s.stopped) {
        (Some((path, _)), _) => {
            let cells: Vec<usize> = path.into_iter().filter(|&id| id != START).collect();
            let inside = (cells.len() == 1).then(|| {
                let (_, w) = s
                    .starts
                    .iter()
                    .find(|(id, _)| *id == cells[0])
                    .expect("a start");
                w.clone()
            });
            End::Path(cells, inside)
        }
        (None, Some(budget)) => End::Stopped(budget),
        (None, None) => End::Exhausted,
    };
    Ok((end, s.graph, s.tests))
}

impl<F: FnMut(&Progress)> Search<'_, F> {
    fn intern(&mut self, cell: Cell) -> usize {
        if let Some(&id) = self.ids.get(&cell) {
            return id;
        }
        let id = self.graph.nodes.len();
        self.graph.nodes.push(Node {
            goal: self.goals.contains(&cell),
            cell: cell.clone(),
            expanded: false,
            start: false,
        });
        self.adjacent.push(Vec::new());
        self.ids.insert(cell, id);
        id
    }

    fn fill_rows(&mut self, links: &[(LinkId, u64)]) {
        self.rows.clear();
        let corridors = self.world.corridors();
        for &(link, mask) in links {
            let l = if link < corridors {
                self.world.near(link)
            } else {
                self.world.hop(link - corridors)
            };
            self.rows.extend(l.rows(mask));
        }
    }

    fn exhausted(&self) -> Option<Budget> {
        if self.settings.max_cells.is_some_and(|m| self.explored >= m) {
            Some(Budget::Cells)
        } else if self
            .settings
            .time_limit
            .is_some_and(|t| self.began.elapsed() >= t)
        {
            Some(Budget::Time)
        } else {
            None
        }
    }

    /// NEW_NEIGHBORS: the candidates that meet `id` and are not yet expanded.
    fn expand(&mut self, id: usize) -> Vec<(usize, usize)> {
        if id == START {
            return self.starts.iter().map(|&(s, _)| (s, 0)).collect();
        }
        if self.graph.nodes[id].expanded {
            return self.adjacent[id].iter().map(|&n| (n, 1)).collect();
        }
        if self.failure.is_some() || self.stopped.is_some() {
            return Vec::new();
        }
        if let Some(budget) = self.exhausted() {
            self.stopped = Some(budget);
            return Vec::new();
        }
        self.graph.nodes[id].expanded = true;
        self.explored += 1;
        let corridors = self.world.corridors();
        let cell = self.graph.nodes[id].cell.clone();
        for candidate in cell.candidates(self.world) {
            if self
                .ids
                .get(&candidate)
                .is_some_and(|&c| self.graph.nodes[c].expanded)
            {
                continue;
            }
            let links = union(&cell, &candidate, corridors);
            if !self.nested(&links) {
                continue;
            }
            // Only the candidate's own links are new. Each, with the links among the robots it
            // and the hops touching it span, must have an interior: a necessary condition on a
            // few links, which recurs across cells and is cached.
            let new: Vec<LinkId> = candidate
                .links(corridors)
                .filter(|l| !cell.links(corridors).any(|m| m == *l))
                .map(|(l, _)| l)
                .collect();
            if !new.into_iter().all(|l| {
                let [mut lo, mut hi] = self.robots(l);
                for &(m, _) in &links {
                    let [a, b] = self.robots(m);
                    if b - a == 2 && (a..=b).any(|r| r == lo || r == hi) {
                        (lo, hi) = (lo.min(a), hi.max(b));
                    }
                }
                let window: Vec<(LinkId, u64)> = links
                    .iter()
                    .copied()
                    .filter(|&(m, _)| {
                        let [a, b] = self.robots(m);
                        lo <= a && b <= hi
                    })
                    .collect();
                self.alone(window)
            }) {
                continue;
            }
            self.fill_rows(&links);
            self.tests += 1;
            match max_slack(&self.rows, &self.world.length) {
                Err(e) => {
                    self.failure = Some(e);
                    return Vec::new();
                }
                Ok(None) => {}
                Ok(Some(witness)) => {
                    let other = self.intern(candidate);
                    self.graph.edges.push(Edge {
                        from: id,
                        to: other,
                        witness,
                    });
                    self.adjacent[id].push(other);
                }
            }
        }
        let progress = Progress {
            cells_explored: self.explored,
            cells_found: self.graph.nodes.len(),
            adjacency_tests: self.tests,
            seconds: self.began.elapsed().as_secs_f64(),
        };
        (self.observe)(&progress);
        self.adjacent[id].iter().map(|&n| (n, 1)).collect()
    }

    /// Whether every hop among `links` is [`Restricted::nested`] with the neighbour links.
    fn nested(&self, links: &[(LinkId, u64)]) -> bool {
        let corridors = self.world.corridors();
        let near = |k: usize| links.iter().find(|&&(l, _)| l == k).map(|&(_, m)| m);
        links
            .iter()
            .filter(|&&(l, _)| l >= corridors)
            .all(|&(l, mask)| {
                let k = l - corridors;
                self.world.nested(k, mask, [near(k), near(k + 1)])
            })
    }

    /// The robots of a link, lower first.
    fn robots(&self, link: LinkId) -> [usize; 2] {
        let corridors = self.world.corridors();
        if link < corridors {
            [link, link + 1]
        } else {
            [link - corridors, link - corridors + 2]
        }
    }

    /// Whether `links` alone have an interior, cached.
    fn alone(&mut self, links: Vec<(LinkId, u64)>) -> bool {
        if let Some(&ok) = self.alone.get(&links) {
            return ok;
        }
        self.fill_rows(&links);
        self.tests += 1;
        let ok = match max_slack(&self.rows, &self.world.length) {
            Ok(w) => w.is_some(),
            Err(e) => {
                self.failure = Some(e);
                false
            }
        };
        self.alone.insert(links, ok);
        ok
    }

    /// A lower bound on the edges to a goal cell, consistent along edges. Changing the sides
    /// of a corridor's neighbour link means crossing an obstacle, so it takes a t-cell that
    /// drops that link, entered from and left to n-cells: two edges per corridor whose sides
    /// differ from the goal's (the thesis' h, L1777-1779), one less when the goal itself may
    /// be reached in a t-cell.
    fn heuristic(&self, id: usize) -> usize {
        if id == START {
            return 0;
        }
        let cell = &self.graph.nodes[id].cell;
        let t_goal = usize::from(self.goal_drops.iter().any(|&d| d));
        let differ = |skip: Option<usize>| {
            (0..self.world.corridors())
                .filter(|&k| Some(k) != skip)
                .filter(|&k| self.goal_near[k].is_some_and(|m| m != cell.near[k]))
                .count()
        };
        match cell.topology {
            Topology::Nearest => match differ(None) {
                0 => 0,
                d => 2 * d - t_goal,
            },
            Topology::Bypass { dropped, .. } => match differ(Some(dropped)) {
                0 => usize::from(!self.goal_drops[dropped]),
                d => 1 + 2 * d - t_goal,
            },
        }
    }
}

impl Graph {
    /// The configuration proving that cells `a` and `b` meet, if they were found to.
    pub fn meeting(&self, a: usize, b: usize) -> Option<&Witness> {
        self.edges
            .iter()
            .find(|e| (e.from, e.to) == (a, b) || (e.from, e.to) == (b, a))
            .map(|e| &e.witness)
    }
}
