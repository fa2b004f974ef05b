//! The rapidly exploring random tree of Algorithm 6.1 (L1600-1620), generic over the outage
//! detector: grow a tree from the start through connected configurations, trying the goal
//! every 100th iteration, until the goal is reached or a budget runs out.
//!
//! Two additions make the default search, and the thesis algorithm stays selectable
//! ([`Settings::thesis`]): a bidirectional variant (a second tree grows from the goal and each
//! new vertex of one tree is tried from the other), and a shortcut pass over the finished plan
//! that replaces runs of waypoints by straight moves the detector finds connected.

mod grow;
mod index;
mod least;
mod lines;
#[doc(hidden)]
pub mod tree;

use std::time::{Duration, Instant};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::outage::{OutageDetector, along};
pub use least::{AnytimeOutcome, AnytimeSettings, Improvement, least_outage};
use tree::{Nearest, Tree};

/// Which tree search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variant {
    /// Algorithm 6.1: one tree from the start, the goal tried every `goal_every` iterations.
    Thesis,
    /// Trees from the start and from the goal, each new vertex of one tried from the other:
    /// the faster, by 3-30 times on the thesis' experiments.
    #[default]
    Bidirectional,
}

/// How to search, and for how long.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// The tree search.
    pub variant: Variant,
    /// Give up once the trees hold this many vertices (the thesis: 50 000).
    pub max_nodes: usize,
    /// Give up after this long.
    pub time_limit: Option<Duration>,
    /// The seed of the random samples.
    pub seed: u64,
    /// The thesis variant tries the goal every this many iterations (the thesis: 100).
    pub goal_every: u64,
    /// Shorten the plan afterwards by straight moves the detector finds connected.
    pub shortcut: bool,
    /// The share in `[0, 1]` of random samples that move only a few robots (up to
    /// [`PARTIAL_ROBOTS`], drawn at random) of the tree's point nearest to a uniform sample,
    /// the others staying where they are. A move of a few robots keeps most links as they
    /// were, so it is far less likely to break the group than a move of all of them; in large
    /// teams this is what lets the trees grow (Settings::default: 0.5, 0 for the thesis).
    pub partial: f64,
}

impl Default for Settings {
    /// The best search: bidirectional, the plan shortcut.
    fn default() -> Self {
        Settings {
            variant: Variant::Bidirectional,
            shortcut: true,
            partial: 0.5,
            ..Settings::thesis()
        }
    }
}

impl Settings {
    /// Algorithm 6.1 as the thesis ran it: one tree, the goal every 100th sample, at most
    /// 50 000 nodes, the plan as the tree gave it.
    pub fn thesis() -> Self {
        Settings {
            variant: Variant::Thesis,
            max_nodes: 50_000,
            time_limit: None,
            seed: 0,
            goal_every: 100,
            shortcut: false,
            partial: 0.0,
        }
    }

    /// The settings a variant runs with unless told otherwise: [`Settings::thesis`] for the
    /// thesis' variant, the default for the bidirectional search.
    pub fn of(variant: Variant) -> Self {
        match variant {
            Variant::Thesis => Settings::thesis(),
            Variant::Bidirectional => Settings::default(),
        }
    }
}

/// How a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A plan reaches the goal.
    Solved,
    /// A budget ran out first; the RRT cannot tell an unsolvable problem from a hard one.
    GaveUp,
}

/// Which budget ran out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Budget {
    /// `max_nodes`.
    Nodes,
    /// `time_limit`.
    Time,
}

/// What a search did.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Stats {
    /// Wall time, s.
    pub seconds: f64,
    /// Vertices in the trees (split vertices included, as in the thesis).
    pub nodes: usize,
    /// Samples drawn (goal attempts included).
    pub iterations: u64,
    /// Queries to the outage detector, the shortcut pass's included.
    pub outage_queries: u64,
    /// Links the detector followed along those queries' moves.
    pub outage_links: u64,
    /// Waypoints of the plan the trees gave, before any shortcut.
    pub tree_waypoints: usize,
}

/// The result of a search.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Solved, or gave up.
    pub status: Status,
    /// The budget that ran out, when it gave up.
    pub exhausted: Option<Budget>,
    /// The plan: configurations from the start to the goal, each straight move between two
    /// connected throughout. Empty unless solved.
    pub waypoints: Vec<Vec<f64>>,
    /// What it took.
    pub stats: Stats,
}

/// How far a search has got, reported now and then while it runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Vertices so far.
    pub nodes: usize,
    /// Samples so far.
    pub iterations: u64,
}

/// How often progress is reported, in iterations.
const REPORT_EVERY: u64 = 256;

/// Trees index their edges every this fraction of the configuration space's diagonal.
const SPACING: f64 = 0.01;

/// The most robots a partial sample moves (see [`Settings::partial`]): 2 to 5 measured alike
/// on corridors and fields of 10-50 robots.
pub const PARTIAL_ROBOTS: usize = 3;

/// The shortest move that counts as progress, as a fraction of the diagonal (the scale of the
/// detector's [`crate::outage::BACKOFF`]).
const MIN_STEP: f64 = 1e-9;

/// Searches for a plan from the start (all zeros) to `goal` through configurations `detector`
/// finds connected; the start and goal must be connected. `observe` sees the progress.
pub fn plan(
    detector: &mut impl OutageDetector,
    goal: &[f64],
    settings: &Settings,
    mut observe: impl FnMut(&Progress),
) -> Outcome {
    let started = Instant::now();
    let before = detector.counts();
    let mut search = Search {
        rng: ChaCha8Rng::seed_from_u64(settings.seed),
        goal,
        settings,
        started,
        iterations: 0,
        diagonal: distance(goal, &vec![0.0; goal.len()]).max(f64::MIN_POSITIVE),
        sample: vec![0.0; goal.len()],
        near: vec![0.0; goal.len()],
        reached: vec![0.0; goal.len()],
    };
    let result = match settings.variant {
        Variant::Thesis => search.thesis(detector, &mut observe),
        Variant::Bidirectional => search.bidirectional(detector, &mut observe),
    };
    let (waypoints, nodes, exhausted) = match result {
        Ok((waypoints, nodes)) => (waypoints, nodes, None),
        Err((budget, nodes)) => (Vec::new(), nodes, Some(budget)),
    };
    let tree_waypoints = waypoints.len();
    let waypoints = if settings.shortcut && !waypoints.is_empty() {
        shortcut(detector, waypoints)
    } else {
        waypoints
    };
    Outcome {
        status: if exhausted.is_none() {
            Status::Solved
        } else {
            Status::GaveUp
        },
        exhausted,
        waypoints,
        stats: Stats {
            seconds: started.elapsed().as_secs_f64(),
            nodes,
            iterations: search.iterations,
            outage_queries: detector.counts().queries - before.queries,
            outage_links: detector.counts().links - before.links,
            tree_waypoints,
        },
    }
}

/// A plan and the trees' size, or the budget that ran out and the trees' size.
type Found = Result<(Vec<Vec<f64>>, usize), (Budget, usize)>;

struct Search<'a> {
    rng: ChaCha8Rng,
    goal: &'a [f64],
    settings: &'a Settings,
    started: Instant,
    iterations: u64,
    /// The length of the configuration space's diagonal.
    diagonal: f64,
    sample: Vec<f64>,
    near: Vec<f64>,
    reached: Vec<f64>,
}

impl Search<'_> {
    fn spacing(&self) -> f64 {
        SPACING * self.diagonal
    }

    /// The budget that has run out with `nodes` vertices, if any.
    fn exhausted(&self, nodes: usize) -> Option<Budget> {
        if nodes >= self.settings.max_nodes {
            Some(Budget::Nodes)
        } else if self
            .settings
            .time_limit
            .is_some_and(|limit| self.started.elapsed() >= limit)
        {
            Some(Budget::Time)
        } else {
            None
        }
    }

    fn tick(&mut self, nodes: usize, observe: &mut impl FnMut(&Progress)) -> Result<(), Budget> {
        self.iterations += 1;
        if self.iterations.is_multiple_of(REPORT_EVERY) {
            observe(&Progress {
                nodes,
                iterations: self.iterations,
            });
        }
        self.exhausted(nodes).map_or(Ok(()), Err)
    }

    /// Draws a random sample for `tree` into `self.sample`, uniform or partial
    /// ([`Settings::partial`]), and returns the tree's point to grow towards it from.
    fn draw(&mut self, tree: &mut Tree) -> Nearest {
        for (s, &l) in self.sample.iter_mut().zip(self.goal) {
            *s = self.rng.random_range(0.0..=l);
        }
        let near = tree.nearest(&self.sample);
        if self.settings.partial > 0.0 && self.rng.random_bool(self.settings.partial) {
            // The nearest point, with the drawn robots where the uniform sample has them.
            tree.point(near, &mut self.near);
            let n = self.sample.len();
            let moving = self.rng.random_range(1..=PARTIAL_ROBOTS.min(n));
            for r in rand::seq::index::sample(&mut self.rng, n, moving) {
                self.near[r] = self.sample[r];
            }
            self.sample.copy_from_slice(&self.near);
        }
        near
    }

    /// Grows `tree` from its point `near` as far towards `target` as stays connected;
    /// returns the new vertex and whether it is `target` itself.
    fn extend(
        &mut self,
        tree: &mut Tree,
        detector: &mut impl OutageDetector,
        near: Nearest,
        target: &[f64],
    ) -> Option<(usize, bool)> {
        tree.point(near, &mut self.near);
        let reach = detector.reach(&self.near, target);
        along(&self.near, target, reach.fraction, &mut self.reached);
        // Progress (L1609) means moving: a tip pressed against an outage would otherwise creep
        // on by steps of a few ulps, below what positions in floating point resolve.
        let step = distance(&self.reached, &self.near);
        (step > MIN_STEP * self.diagonal)
            .then(|| (tree.grow(near, &self.reached), reach.fraction == 1.0))
    }

    fn thesis(
        &mut self,
        detector: &mut impl OutageDetector,
        observe: &mut impl FnMut(&Progress),
    ) -> Found {
        let mut tree = Tree::new(&vec![0.0; self.goal.len()], self.spacing());
        loop {
            self.tick(tree.len(), observe)
                .map_err(|b| (b, tree.len()))?;
            let goal_attempt = self.iterations.is_multiple_of(self.settings.goal_every);
            let (near, target) = if goal_attempt {
                (tree.nearest(self.goal), self.goal.to_vec())
            } else {
                (self.draw(&mut tree), self.sample.clone())
            };
            if let Some((v, true)) = self.extend(&mut tree, detector, near, &target)
                && goal_attempt
            {
                return Ok((tree.path_to(v), tree.len()));
            }
        }
    }

    fn bidirectional(
        &mut self,
        detector: &mut impl OutageDetector,
        observe: &mut impl FnMut(&Progress),
    ) -> Found {
        let spacing = self.spacing();
        let mut trees = [
            Tree::new(&vec![0.0; self.goal.len()], spacing),
            Tree::new(self.goal, spacing),
        ];
        // `a` grows towards the sample; the other tries to reach what it grew.
        let mut a = 0;
        loop {
            let nodes = trees[0].len() + trees[1].len();
            self.tick(nodes, observe).map_err(|b| (b, nodes))?;
            let [first, second] = &mut trees;
            let (grow, other) = if a == 0 {
                (first, second)
            } else {
                (second, first)
            };
            let near = self.draw(grow);
            let sample = self.sample.clone();
            if let Some((va, _)) = self.extend(grow, detector, near, &sample) {
                let joint = grow.vertex(va).to_vec();
                let near = other.nearest(&joint);
                if let Some((vb, true)) = self.extend(other, detector, near, &joint) {
                    let (from_start, from_goal) = if a == 0 {
                        (grow.path_to(va), other.path_to(vb))
                    } else {
                        (other.path_to(vb), grow.path_to(va))
                    };
                    let mut path = from_start;
                    path.extend(from_goal.into_iter().rev().skip(1));
                    return Ok((path, trees[0].len() + trees[1].len()));
                }
            }
            a = 1 - a;
        }
    }
}

/// The squared Euclidean distance between two configurations.
fn distance2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    distance2(a, b).sqrt()
}

/// Shortens a plan greedily: from each waypoint, the farthest later one reachable by one
/// connected straight move (the detector's answer), keeping the original move when none is.
pub fn shortcut(detector: &mut impl OutageDetector, waypoints: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut kept = vec![0];
    let mut i = 0;
    while i + 1 < waypoints.len() {
        let next = (i + 2..waypoints.len())
            .rev()
            .find(|&j| detector.reach(&waypoints[i], &waypoints[j]).fraction == 1.0)
            .unwrap_or(i + 1);
        kept.push(next);
        i = next;
    }
    kept.into_iter().map(|k| waypoints[k].clone()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outage::{Counts, Reach};

    /// A detector for a 2-D configuration space with one square obstacle: the move stops at
    /// the first point inside the square (sampled finely; enough for testing the search).
    struct Square {
        queries: u64,
    }

    impl Square {
        fn inside(p: &[f64]) -> bool {
            (0.3..0.7).contains(&p[0]) && (0.0..0.8).contains(&p[1])
        }
    }

    impl OutageDetector for Square {
        fn robots(&self) -> usize {
            2
        }

        fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach {
            self.queries += 1;
            let mut p = [0.0; 2];
            for k in 1..=1000 {
                let g = f64::from(k) / 1000.0;
                along(x, y, g, &mut p);
                if Self::inside(&p) {
                    let before = f64::from(k - 1) / 1000.0;
                    return Reach {
                        fraction: before,
                        outage: Some([before, g]),
                    };
                }
            }
            Reach {
                fraction: 1.0,
                outage: None,
            }
        }

        fn free(&mut self, x: &[f64]) -> bool {
            !Self::inside(x)
        }

        fn counts(&self) -> Counts {
            Counts {
                queries: self.queries,
                links: 0,
            }
        }
    }

    #[test]
    fn both_variants_find_a_way_around_the_square_and_shortcuts_keep_it_free() {
        for variant in [Variant::Thesis, Variant::Bidirectional] {
            for shortcut in [false, true] {
                let settings = Settings {
                    variant,
                    shortcut,
                    seed: 7,
                    ..Settings::default()
                };
                let mut detector = Square { queries: 0 };
                let out = plan(&mut detector, &[1.0, 1.0], &settings, |_| {});
                assert_eq!(out.status, Status::Solved, "{variant:?}");
                assert_eq!(out.waypoints.first().unwrap(), &vec![0.0, 0.0]);
                assert_eq!(out.waypoints.last().unwrap(), &vec![1.0, 1.0]);
                for w in out.waypoints.windows(2) {
                    assert_eq!(detector.reach(&w[0], &w[1]).fraction, 1.0, "{w:?}");
                }
                if shortcut {
                    assert!(out.waypoints.len() <= out.stats.tree_waypoints);
                }
                assert_eq!(
                    out.stats.outage_queries + out.waypoints.len() as u64 - 1,
                    detector.counts().queries
                );
            }
        }
    }

    #[test]
    fn partial_samples_move_one_to_three_robots_from_the_nearest_point() {
        /// Ten robots that never lose each other; records every move.
        struct Free(Vec<(Vec<f64>, Vec<f64>)>);
        impl OutageDetector for Free {
            fn robots(&self) -> usize {
                10
            }
            fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach {
                self.0.push((x.to_vec(), y.to_vec()));
                Reach {
                    fraction: 1.0,
                    outage: None,
                }
            }
            fn free(&mut self, _: &[f64]) -> bool {
                true
            }
            fn counts(&self) -> Counts {
                Counts::default()
            }
        }
        // One tree, every sample partial, the goal never tried: every move is a sample's.
        let settings = Settings {
            partial: 1.0,
            goal_every: u64::MAX,
            max_nodes: 300,
            ..Settings::thesis()
        };
        let mut free = Free(Vec::new());
        plan(&mut free, &[1.0; 10], &settings, |_| {});
        let mut seen = [0; PARTIAL_ROBOTS + 1];
        for (x, y) in &free.0 {
            // A drawn robot may already be where the sample has it: the nearest point of an
            // edge that moves only it.
            let moved = x.iter().zip(y).filter(|(a, b)| a != b).count();
            assert!(moved <= PARTIAL_ROBOTS, "{x:?} -> {y:?}");
            seen[moved] += 1;
        }
        // Each count is drawn a third of the time: all appear in 300 moves.
        assert!(seen[1..].iter().all(|&k| k > 50), "{seen:?}");
    }

    #[test]
    fn a_walled_off_goal_exhausts_the_node_budget() {
        struct Wall;
        impl OutageDetector for Wall {
            fn robots(&self) -> usize {
                2
            }
            fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach {
                // Nothing crosses x0 = 0.5.
                if y[0] <= 0.5 {
                    return Reach {
                        fraction: 1.0,
                        outage: None,
                    };
                }
                let g = (0.5 - x[0]) / (y[0] - x[0]) * (1.0 - 1e-9);
                Reach {
                    fraction: g.max(0.0),
                    outage: Some([g, 1.0]),
                }
            }
            fn free(&mut self, x: &[f64]) -> bool {
                x[0] <= 0.5
            }
            fn counts(&self) -> Counts {
                Counts::default()
            }
        }
        let settings = Settings {
            max_nodes: 500,
            ..Settings::thesis()
        };
        let out = plan(&mut Wall, &[1.0, 1.0], &settings, |_| {});
        assert_eq!(
            (out.status, out.exhausted),
            (Status::GaveUp, Some(Budget::Nodes))
        );
        assert!(out.waypoints.is_empty() && out.stats.nodes >= 500);
        let settings = Settings {
            max_nodes: usize::MAX,
            time_limit: Some(Duration::from_millis(50)),
            ..Settings::thesis()
        };
        let out = plan(&mut Wall, &[1.0, 1.0], &settings, |_| {});
        assert_eq!(out.exhausted, Some(Budget::Time));
    }
}
