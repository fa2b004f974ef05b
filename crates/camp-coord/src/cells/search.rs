//! Algorithm 6.3: A* over the cell adjacency graph, built as it is searched. A cell is expanded
//! by testing the candidates of Properties 6.4.3 and 6.4.4 with the slack program; each
//! meeting found is an edge, kept with the configuration that proves it.

use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::time::Instant;

use super::cell::{ALL, Cell, Constraint, Family, LinkId, Topology};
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
    /// Whether a window of constraints holds somewhere (a cheap necessary condition).
    alone: HashMap<Vec<Constraint>, bool>,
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
        s.fill_rows(
            &cell
                .links(corridors)
                .map(|(l, m)| (l, m, ALL))
                .collect::<Vec<_>>(),
        );
        s.tests += 1;
        if let Some(w) = max_slack(&s.rows, world)? {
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

    fn fill_rows(&mut self, constraints: &[Constraint]) {
        let world = self.world;
        self.rows.clear();
        for &(link, mask, known) in constraints {
            self.rows.extend(world.link(link).rows(mask, known));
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
        for family in cell.families(corridors) {
            let mut fixed: Vec<Constraint> = cell
                .links(corridors)
                .chain(family.cell.links(corridors))
                .filter(|&(l, _)| l != family.free)
                .map(|(l, m)| (l, m, ALL))
                .collect();
            fixed.sort_unstable();
            fixed.dedup();
            self.descend(id, &family, &fixed, 0, 0);
            if self.failure.is_some() {
                return Vec::new();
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

    /// Searches `family`'s masks side by side, from the first obstacle its free link meets:
    /// once the sides decided so far cannot hold together with the fixed links, no mask that
    /// extends them can, so the search stops there. A complete mask is a candidate, tested with
    /// the slack program over all the links of both cells.
    fn descend(
        &mut self,
        id: usize,
        family: &Family,
        fixed: &[Constraint],
        mask: u64,
        depth: usize,
    ) {
        if self.failure.is_some() || self.stopped.is_some() {
            return;
        }
        let corridors = self.world.corridors();
        let slots = self.world.link(family.free).obstacles.len();
        let known = if depth == slots {
            ALL
        } else {
            (1 << depth) - 1
        };
        let mut constraints = fixed.to_vec();
        constraints.push((family.free, mask, known));
        constraints.sort_unstable();
        if depth > 0 && !(self.nested(&constraints) && self.window(family.free, &constraints)) {
            return;
        }
        if depth < slots {
            for side in 0..2 {
                self.descend(id, family, fixed, mask | side << depth, depth + 1);
            }
            return;
        }
        // One expansion can take many programs: the time limit is honoured within it.
        if let Some(budget) = self.exhausted() {
            self.stopped = Some(budget);
            return;
        }
        let candidate = family.cell.with(family.free, mask, corridors);
        if self
            .ids
            .get(&candidate)
            .is_some_and(|&c| self.graph.nodes[c].expanded)
        {
            return;
        }
        self.fill_rows(&constraints);
        self.tests += 1;
        match max_slack(&self.rows, self.world) {
            Err(e) => self.failure = Some(e),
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

    /// Whether every hop among `constraints` is [`Restricted::nested`] with the neighbour
    /// links beside it.
    fn nested(&self, constraints: &[Constraint]) -> bool {
        let corridors = self.world.corridors();
        let near = |k: usize| {
            constraints
                .iter()
                .find(|&&(l, _, _)| l == k)
                .map(|&(_, m, known)| (m, known))
        };
        constraints
            .iter()
            .filter(|&&(l, _, _)| l >= corridors)
            .all(|&(l, mask, known)| {
                let k = l - corridors;
                self.world.nested(k, (mask, known), [near(k), near(k + 1)])
            })
    }

    /// A necessary condition for `constraints` to hold somewhere, on few links so that it
    /// recurs across cells and is cached: the links among the robots that `free` and the hops
    /// touching it span must have one.
    fn window(&mut self, free: LinkId, constraints: &[Constraint]) -> bool {
        let [mut lo, mut hi] = self.robots(free);
        for &(m, _, _) in constraints {
            let [a, b] = self.robots(m);
            if b - a == 2 && (a..=b).any(|r| r == lo || r == hi) {
                (lo, hi) = (lo.min(a), hi.max(b));
            }
        }
        let window: Vec<Constraint> = constraints
            .iter()
            .copied()
            .filter(|&(m, _, _)| {
                let [a, b] = self.robots(m);
                lo <= a && b <= hi
            })
            .collect();
        if let Some(&ok) = self.alone.get(&window) {
            return ok;
        }
        self.fill_rows(&window);
        self.tests += 1;
        let ok = match max_slack(&self.rows, self.world) {
            Ok(w) => w.is_some(),
            Err(e) => {
                self.failure = Some(e);
                false
            }
        };
        self.alone.insert(window, ok);
        ok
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

    /// A lower bound on the edges to a goal cell, consistent along edges. Changing the sides
    /// of a corridor's neighbour link means crossing an obstacle, so it takes a t-cell that
    /// drops that link, entered from and left to n-cells: two edges per corridor whose sides
    /// differ from the goal's. This is the thesis' h (L1777-1779) counted against the goal's
    /// sides rather than "obstacles still to the right", and one less when the goal itself may
    /// be reached in a t-cell, where the thesis' "+1" for t-cells would overestimate.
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
