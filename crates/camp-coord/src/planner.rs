//! One entry point for both planners. [`solve`] runs the planner a [`Request`] names, checks
//! any plan it finds with the independent verifier ([`crate::verify`]) within the same time
//! limit, and answers with one [`Status`]: solved, with the plan as a [`Verified`] value;
//! infeasible, with the exact planner's proof; or gave up, with the budget that ran out.

use std::time::{Duration, Instant};

#[cfg(feature = "exact")]
use crate::cells::{self, Explanation};
use crate::connectivity::Connectivity;
use crate::outage::{ExactDetector, OutageDetector};
use crate::outages::{Cost, Outage, outages};
use crate::plan::{Method, Objective, Plan, PlanStats, PlanStatus, Switch, TimedPlan};
use crate::proof::{Infeasibility, Unconnected};
use crate::rrt;
use crate::verify::{PlanError, Verified, Verifier};
use crate::world::World;

/// The largest time limit front ends take, s (about 11.6 days).
pub const MAX_TIME_LIMIT_S: f64 = 1e6;
/// The time limit front ends use unless told otherwise, s: a search that would run for hours
/// gives up instead.
pub const DEFAULT_TIME_LIMIT_S: f64 = 300.0;
/// The time limit of a least-outage search unless told otherwise, s: the anytime search
/// improves its plan this long.
pub const DEFAULT_LEAST_OUTAGE_S: f64 = 10.0;
/// The largest node or cell budget front ends take.
pub const MAX_BUDGET: usize = 100_000_000;

/// What to plan with.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// The RRT of Section 6.3 with the exact outage detector: any paths, either notion of
    /// connectivity, no proof of infeasibility.
    Rrt {
        /// The search.
        settings: rrt::Settings,
        /// What the group must keep.
        connectivity: Connectivity,
    },
    /// The cell decomposition of Section 6.4: parallel straight paths under local
    /// connectivity; a plan or a proof that none exists.
    #[cfg(feature = "exact")]
    Exact(cells::Settings),
}

impl Default for Request {
    /// The best search for any paths: the bidirectional RRT under general connectivity.
    fn default() -> Self {
        Request::Rrt {
            settings: rrt::Settings::default(),
            connectivity: Connectivity::General,
        }
    }
}

impl Request {
    /// The notion of connectivity the plan keeps (local for the exact planner).
    pub fn connectivity(&self) -> Connectivity {
        match self {
            Request::Rrt { connectivity, .. } => *connectivity,
            #[cfg(feature = "exact")]
            Request::Exact(_) => Connectivity::Local,
        }
    }

    /// The planner, as plan files name it.
    pub fn method(&self) -> Method {
        match self {
            Request::Rrt { .. } => Method::Rrt,
            #[cfg(feature = "exact")]
            Request::Exact(_) => Method::Exact,
        }
    }

    /// The time limit, which counts the search and the check of its plan.
    fn time_limit(&self) -> Option<Duration> {
        match self {
            Request::Rrt { settings, .. } => settings.time_limit,
            #[cfg(feature = "exact")]
            Request::Exact(settings) => settings.time_limit,
        }
    }
}

/// How far a search has got.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Progress {
    /// The RRT's, reported every few hundred samples.
    Rrt(rrt::Progress),
    /// The exact planner's, reported after every cell it expands.
    #[cfg(feature = "exact")]
    Exact(cells::Progress),
}

/// A plan: configurations from the start to the goal, and where its topology changes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Solution {
    /// Entry `i` of each is robot `i`'s distance along its path, m; the plan is the straight
    /// moves between them.
    pub waypoints: Vec<Vec<f64>>,
    /// The exact planner's changes of topology (none for the RRT).
    pub switches: Vec<Switch>,
}

impl AsRef<[Vec<f64>]> for Solution {
    fn as_ref(&self) -> &[Vec<f64>] {
        &self.waypoints
    }
}

/// The budget that ran out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Budget {
    /// The RRT's node budget.
    Nodes,
    /// The exact planner's cell budget.
    Cells,
    /// The time limit.
    Time,
}

impl Budget {
    /// `"node"`, `"cell"` or `"time"`.
    pub fn name(self) -> &'static str {
        match self {
            Budget::Nodes => "node",
            Budget::Cells => "cell",
            Budget::Time => "time",
        }
    }
}

/// How planning ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// A plan, which the verifier passed.
    Solved(Verified<Solution>),
    /// No plan exists (only the exact planner can say so), and why.
    Infeasible(Infeasibility),
    /// A budget ran out first.
    GaveUp {
        /// Which.
        budget: Budget,
        /// Set when the time ran out while the verifier checked a plan of this many
        /// waypoints.
        unverified: Option<usize>,
    },
}

/// What the search did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stats {
    /// The RRT's counts.
    Rrt(rrt::Stats),
    /// The exact planner's counts.
    #[cfg(feature = "exact")]
    Exact(cells::Stats),
}

impl Stats {
    /// The RRT's counts, if the RRT searched.
    pub fn rrt(&self) -> Option<&rrt::Stats> {
        match self {
            Stats::Rrt(s) => Some(s),
            #[cfg(feature = "exact")]
            Stats::Exact(_) => None,
        }
    }

    /// The exact planner's counts, if it searched.
    #[cfg(feature = "exact")]
    pub fn exact(&self) -> Option<&cells::Stats> {
        match self {
            Stats::Exact(s) => Some(s),
            Stats::Rrt(_) => None,
        }
    }

    /// The search's wall time (without the check of its plan), s.
    pub fn seconds(&self) -> f64 {
        match self {
            Stats::Rrt(s) => s.seconds,
            #[cfg(feature = "exact")]
            Stats::Exact(s) => s.seconds,
        }
    }
}

/// A planner's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Answer {
    /// How it ended.
    pub status: Status,
    /// What the search did.
    pub stats: Stats,
    /// The exact planner's search, for [`Answer::explanation`].
    #[cfg(feature = "exact")]
    cells: Option<Box<cells::Outcome>>,
}

impl Answer {
    /// The plan, if solved.
    pub fn solution(&self) -> Option<&Verified<Solution>> {
        match &self.status {
            Status::Solved(solution) => Some(solution),
            _ => None,
        }
    }

    /// The exact planner's explored cell graph (`None` for the RRT).
    #[cfg(feature = "exact")]
    pub fn explanation(&self) -> Option<Explanation> {
        self.cells.as_deref().map(Explanation::of)
    }

    /// The plan file of this answer.
    pub fn plan(&self) -> Plan {
        let (status, solution, reason) = match &self.status {
            Status::Solved(s) => (PlanStatus::Solved, Some(&**s), None),
            Status::Infeasible(proof) => (PlanStatus::Infeasible, None, Some(proof.to_string())),
            Status::GaveUp { .. } => (PlanStatus::GaveUp, None, None),
        };
        let (method, stats) = match self.stats {
            Stats::Rrt(s) => (
                Method::Rrt,
                PlanStats {
                    seconds: Some(s.seconds),
                    nodes: Some(s.nodes),
                    iterations: Some(s.iterations),
                    outage_queries: Some(s.outage_queries),
                    outage_links: Some(s.outage_links),
                    tree_waypoints: Some(s.tree_waypoints),
                    ..PlanStats::default()
                },
            ),
            #[cfg(feature = "exact")]
            Stats::Exact(s) => (
                Method::Exact,
                PlanStats {
                    seconds: Some(s.seconds),
                    cells_explored: Some(s.cells_explored),
                    cells_on_path: Some(s.cells_on_path),
                    nearest_cells: Some(s.nearest_cells),
                    adjacency_tests: Some(s.adjacency_tests),
                    ..PlanStats::default()
                },
            ),
        };
        let solution = solution.cloned().unwrap_or_default();
        Plan {
            status,
            method,
            waypoints: solution.waypoints,
            stats,
            switches: solution.switches,
            reason,
            objective: Objective::Connected,
            outages: Vec::new(),
            speeds: Vec::new(),
            lower_bound_s: None,
        }
    }
}

/// Why there is no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The start or the goal breaks the connectivity asked for: the least-outage planners
    /// start and end connected (a connected plan for such an end is infeasible instead).
    #[error("{0}; the least-outage planners need connected ends (outages come only between)")]
    End(Unconnected),
    /// The exact planner cannot take the world, or its solver failed.
    #[cfg(feature = "exact")]
    #[error(transparent)]
    Exact(#[from] cells::Error),
    /// A planner's plan failed the verifier: a bug in camp, not an answer.
    #[error("{method}'s plan failed the independent verification (a bug in camp): {error}")]
    Unverified {
        /// The planner.
        method: Method,
        /// What the verifier found.
        error: PlanError,
    },
}

impl Error {
    /// Whether the input is at fault (a start or goal that breaks the connectivity asked for,
    /// a world the exact method cannot take) rather than camp: a CLI exits 2 for it.
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::End(_) => true,
            #[cfg(feature = "exact")]
            Error::Exact(e) => matches!(e, cells::Error::NotRestricted(_)),
            Error::Unverified { .. } => false,
        }
    }
}

/// Plans for `world` as `request` asks, reporting progress to `observe`, and verifies the plan
/// found, all within the request's time limit.
pub fn solve(
    world: &World,
    request: &Request,
    observe: impl FnMut(&Progress),
) -> Result<Answer, Error> {
    let mut detector = ExactDetector::new(world, request.connectivity());
    solve_with(world, request, &mut detector, observe)
}

/// [`solve`], with `detector` answering the RRT's outage queries (the exact planner asks
/// none): a wrapper around the exact detector can count or time them. It must keep the
/// request's notion of connectivity.
pub fn solve_with(
    world: &World,
    request: &Request,
    detector: &mut impl OutageDetector,
    observe: impl FnMut(&Progress),
) -> Result<Answer, Error> {
    let deadline = request.time_limit().map(|t| Instant::now() + t);
    let left = || deadline.map(|d| d.saturating_duration_since(Instant::now()));
    let verifier = Verifier::new(world, request.connectivity());
    if let Some(end) = verifier.unconnected_end() {
        return Ok(Answer {
            status: Status::Infeasible(Infeasibility::End(end)),
            stats: match request {
                Request::Rrt { .. } => Stats::Rrt(rrt::Stats::default()),
                #[cfg(feature = "exact")]
                Request::Exact(_) => Stats::Exact(cells::Stats::default()),
            },
            #[cfg(feature = "exact")]
            cells: None,
        });
    }
    let search = match request {
        Request::Rrt { settings, .. } => search_rrt(world, settings, left(), detector, observe),
        #[cfg(feature = "exact")]
        Request::Exact(settings) => search_cells(world, settings, left(), observe)?,
    };
    let status = match (search.found, search.proof) {
        (Some(solution), _) => {
            let waypoints = solution.waypoints.len();
            match verifier.certify(solution, deadline) {
                Ok(Some(verified)) => Status::Solved(verified),
                Ok(None) => Status::GaveUp {
                    budget: Budget::Time,
                    unverified: Some(waypoints),
                },
                Err(error) => {
                    return Err(Error::Unverified {
                        method: request.method(),
                        error,
                    });
                }
            }
        }
        (None, Some(proof)) => Status::Infeasible(proof),
        (None, None) => Status::GaveUp {
            budget: search.budget,
            unverified: None,
        },
    };
    Ok(Answer {
        status,
        stats: search.stats,
        #[cfg(feature = "exact")]
        cells: search.cells,
    })
}

/// What a planner found, before the verifier has seen it.
struct Search {
    found: Option<Solution>,
    proof: Option<Infeasibility>,
    /// The budget that ran out, if nothing was found or proved.
    budget: Budget,
    stats: Stats,
    #[cfg(feature = "exact")]
    cells: Option<Box<cells::Outcome>>,
}

fn search_rrt(
    world: &World,
    settings: &rrt::Settings,
    time_limit: Option<Duration>,
    detector: &mut impl OutageDetector,
    mut observe: impl FnMut(&Progress),
) -> Search {
    let settings = rrt::Settings {
        time_limit,
        ..settings.clone()
    };
    let outcome = rrt::plan(detector, &world.goal(), &settings, |p| {
        observe(&Progress::Rrt(*p))
    });
    Search {
        found: (outcome.status == rrt::Status::Solved).then(|| Solution {
            waypoints: outcome.waypoints,
            switches: Vec::new(),
        }),
        proof: None,
        budget: match outcome.exhausted {
            Some(rrt::Budget::Time) => Budget::Time,
            _ => Budget::Nodes,
        },
        stats: Stats::Rrt(outcome.stats),
        #[cfg(feature = "exact")]
        cells: None,
    }
}

#[cfg(feature = "exact")]
fn search_cells(
    world: &World,
    settings: &cells::Settings,
    time_limit: Option<Duration>,
    mut observe: impl FnMut(&Progress),
) -> Result<Search, Error> {
    let settings = cells::Settings {
        time_limit,
        ..*settings
    };
    let mut outcome = cells::plan(world, &settings, |p| observe(&Progress::Exact(*p)))?;
    Ok(Search {
        found: (outcome.status == cells::Status::Solved).then(|| Solution {
            waypoints: std::mem::take(&mut outcome.waypoints),
            switches: std::mem::take(&mut outcome.switches),
        }),
        proof: outcome.proof.clone(),
        budget: match outcome.status {
            cells::Status::GaveUp(cells::Budget::Cells) => Budget::Cells,
            _ => Budget::Time,
        },
        stats: Stats::Exact(outcome.stats),
        cells: Some(Box::new(outcome)),
    })
}

/// A least-outage plan and what the search did.
#[derive(Debug, Clone, PartialEq)]
pub struct LeastAnswer {
    /// The plan, empty if the search found none within its budget.
    pub waypoints: Vec<Vec<f64>>,
    /// Its outages at `speeds`, measured by the verifier.
    pub outages: Vec<Outage>,
    /// The robots' top speeds, m/s.
    pub speeds: Vec<f64>,
    /// A lower bound on every plan's longest outage, s, if one is known.
    pub lower_bound_s: Option<f64>,
    /// The budget that ran out: before any plan (then there is none), or, for the anytime
    /// search, the one that ended its improvement.
    pub budget: Option<Budget>,
    /// The plan file's statistics.
    pub stats: PlanStats,
    /// The planner.
    pub method: Method,
}

impl LeastAnswer {
    /// The plan's cost by its measured outages.
    pub fn cost(&self) -> Cost {
        Cost::of(&self.outages)
    }

    /// The plan file: status `solved` when the plan has no outage, `least_outage` when it has,
    /// `gave_up` when there is no plan.
    pub fn plan(&self) -> Plan {
        let status = match (self.waypoints.is_empty(), self.outages.is_empty()) {
            (true, _) => PlanStatus::GaveUp,
            (false, true) => PlanStatus::Solved,
            (false, false) => PlanStatus::LeastOutage,
        };
        Plan {
            status,
            method: self.method.clone(),
            objective: Objective::LeastOutage,
            waypoints: self.waypoints.clone(),
            stats: self.stats.clone(),
            switches: Vec::new(),
            reason: None,
            outages: self.outages.clone(),
            speeds: self.speeds.clone(),
            lower_bound_s: self.lower_bound_s,
        }
    }
}

/// The plan with the least longest outage, then the least total time disconnected, at the
/// robots' top `speeds` (m/s): for [`Request::Exact`] the exact search over the restricted
/// problem's cells, optimal and its own lower bound for convex obstacles; for
/// [`Request::Rrt`] the anytime roadmap search under its notion of connectivity, with the
/// request's seed, node budget and time limit, which returns the best plan it found. The
/// start and goal must be connected. The outages are measured by the verifier on the plan
/// found.
///
/// # Panics
/// Unless there is one positive speed per robot.
pub fn least_outage(
    world: &World,
    request: &Request,
    speeds: &[f64],
) -> Result<LeastAnswer, Error> {
    if let Some(end) = Verifier::new(world, request.connectivity()).unconnected_end() {
        return Err(Error::End(end));
    }
    let mut answer = LeastAnswer {
        waypoints: Vec::new(),
        outages: Vec::new(),
        speeds: speeds.to_vec(),
        lower_bound_s: None,
        budget: None,
        stats: PlanStats::default(),
        method: request.method(),
    };
    match request {
        Request::Rrt {
            settings,
            connectivity,
        } => {
            let anytime = rrt::AnytimeSettings {
                max_nodes: settings.max_nodes,
                time_limit: settings.time_limit,
                seed: settings.seed,
            };
            let outcome = rrt::least_outage(world, *connectivity, speeds, &anytime);
            answer.waypoints = outcome.waypoints;
            answer.budget = outcome.exhausted.map(|b| match b {
                rrt::Budget::Nodes => Budget::Nodes,
                rrt::Budget::Time => Budget::Time,
            });
            let s = outcome.stats;
            answer.stats = PlanStats {
                seconds: Some(s.seconds),
                nodes: Some(s.nodes),
                iterations: Some(s.iterations),
                outage_queries: Some(s.outage_queries),
                ..PlanStats::default()
            };
        }
        #[cfg(feature = "exact")]
        Request::Exact(settings) => {
            let outcome = cells::least_outage(world, speeds, settings)?;
            answer.waypoints = outcome.waypoints;
            answer.budget = outcome.gave_up.map(|b| match b {
                cells::Budget::Cells => Budget::Cells,
                cells::Budget::Time => Budget::Time,
            });
            answer.lower_bound_s =
                (outcome.proven && answer.budget.is_none()).then_some(outcome.longest_s);
            let s = outcome.stats;
            answer.stats = PlanStats {
                seconds: Some(s.seconds),
                cells: Some(s.cells),
                components: Some(s.components),
                adjacency_tests: Some(s.adjacency_tests),
                crossing_tests: Some(s.crossing_tests),
                ..PlanStats::default()
            };
        }
    }
    if !answer.waypoints.is_empty() {
        let timed =
            TimedPlan::new(world.clone(), answer.waypoints.clone(), speeds).map_err(|error| {
                Error::Unverified {
                    method: request.method(),
                    error,
                }
            })?;
        answer.outages = outages(&timed, request.connectivity());
    }
    Ok(answer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{block, line};
    use crate::outage::{Counts, Reach};
    use crate::verify::verify;

    /// Three robots abreast, a block in the lower corridor: robot 2 can relay for 0 and 1.
    fn relay() -> World {
        World::new(
            vec![line(0.0, 10.0), line(1.0, 10.0), line(2.0, 10.0)],
            vec![block(4.0, 6.0, 0.3, 0.7)],
        )
        .expect("paths miss the block")
    }

    #[test]
    fn both_planners_answer_with_plans_the_verifier_passes_again() {
        let world = relay();
        for request in [
            Request::default(),
            Request::Exact(cells::Settings::default()),
        ] {
            let answer = solve(&world, &request, |_| {}).expect("a restricted instance");
            let solution = answer.solution().expect("solved");
            verify(&world, &solution.waypoints, request.connectivity()).expect("connected");
            // The plan file says the same.
            let plan = answer.plan();
            assert_eq!(
                (plan.status, plan.method, &plan.waypoints, &plan.switches),
                (
                    PlanStatus::Solved,
                    request.method(),
                    &solution.waypoints,
                    &solution.switches
                )
            );
            assert_eq!(plan.stats.seconds, Some(answer.stats.seconds()));
            // Only the exact planner has a cell graph to explain, and switches of topology.
            assert_eq!(
                answer.explanation().is_some(),
                request.method() == Method::Exact
            );
            assert_eq!(
                solution.switches.is_empty(),
                request.method() == Method::Rrt
            );
        }
    }

    #[test]
    fn infeasibility_comes_with_its_proof_and_giving_up_with_the_budget_that_ran_out() {
        let two = World::new(
            vec![line(0.0, 10.0), line(1.0, 10.0)],
            vec![block(4.0, 6.0, 0.3, 0.7)],
        )
        .expect("paths miss the block");
        let answer = solve(&two, &Request::Exact(cells::Settings::default()), |_| {})
            .expect("a restricted instance");
        let Status::Infeasible(proof) = &answer.status else {
            panic!("{:?}", answer.status);
        };
        assert!(
            matches!(proof, Infeasibility::Impassable { blocks } if blocks[0].robots == [0, 1])
        );
        assert_eq!(answer.plan().reason, Some(proof.to_string()));
        assert!(answer.plan().waypoints.is_empty());
        // The RRT cannot prove it: it runs out of nodes.
        let rrt = Request::Rrt {
            settings: rrt::Settings {
                max_nodes: 200,
                ..rrt::Settings::default()
            },
            connectivity: Connectivity::Local,
        };
        let answer = solve(&two, &rrt, |_| {}).expect("ends connected");
        assert_eq!(
            answer.status,
            Status::GaveUp {
                budget: Budget::Nodes,
                unverified: None
            }
        );
        let cells = Request::Exact(cells::Settings {
            max_cells: Some(1),
            time_limit: None,
        });
        let answer = solve(&relay(), &cells, |_| {}).expect("a restricted instance");
        assert!(matches!(
            answer.status,
            Status::GaveUp {
                budget: Budget::Cells,
                ..
            }
        ));
    }

    #[test]
    fn a_disconnected_end_is_infeasible_before_any_search() {
        // The block stands between the robots at their goal.
        let world = World::new(
            vec![line(0.0, 10.0), line(1.0, 10.0)],
            vec![block(9.5, 10.5, 0.3, 0.7)],
        )
        .expect("paths miss the block");
        for request in [
            Request::default(),
            Request::Exact(cells::Settings::default()),
        ] {
            let answer = solve(&world, &request, |_| panic!("no search")).unwrap();
            let Status::Infeasible(Infeasibility::End(end)) = &answer.status else {
                panic!("{:?}", answer.status);
            };
            assert_eq!(
                (end.which, end.connectivity),
                ("goal", request.connectivity())
            );
            let text = answer.plan().reason.expect("a reason");
            assert!(
                text.starts_with("the goal configuration is not")
                    && text.contains(": robots [1] are cut off from robot 0")
                    && text.ends_with("so none keeps the connection"),
                "{text}"
            );
        }
        // The least-outage planners take only connected ends.
        let error = least_outage(&world, &Request::default(), &[1.0, 1.0]).unwrap_err();
        assert!(
            matches!(&error, Error::End(end) if end.which == "goal"),
            "{error:?}"
        );
        assert!(error.is_bad_input());
    }

    #[test]
    fn worlds_requests_and_answers_are_owned_values_that_threads_share() {
        fn owned<T: Clone + Send + Sync + 'static>() {}
        owned::<World>();
        owned::<Request>();
        owned::<Answer>();
        owned::<crate::plan::TimedPlan>();
        // One world, shared by two threads, plans the same in each.
        let world = std::sync::Arc::new(relay());
        let plans: Vec<Status> = (0..2)
            .map(|_| {
                let world = std::sync::Arc::clone(&world);
                std::thread::spawn(move || solve(&world, &Request::default(), |_| {}))
            })
            .map(|h| h.join().expect("no panic").expect("ends connected").status)
            .collect();
        assert!(matches!(plans[0], Status::Solved(_)));
        assert_eq!(plans[0], plans[1]);
    }

    /// The exact detector, counting the queries it answers.
    struct Counting<'w>(ExactDetector<'w>, u64);

    impl OutageDetector for Counting<'_> {
        fn robots(&self) -> usize {
            self.0.robots()
        }
        fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach {
            self.1 += 1;
            self.0.reach(x, y)
        }
        fn free(&mut self, x: &[f64]) -> bool {
            self.0.free(x)
        }
        fn counts(&self) -> Counts {
            self.0.counts()
        }
    }

    #[test]
    fn the_rrt_asks_the_detector_it_is_given() {
        let world = relay();
        let request = Request::default();
        let mut detector = Counting(ExactDetector::new(&world, Connectivity::General), 0);
        let answer = solve_with(&world, &request, &mut detector, |p| {
            assert!(matches!(p, Progress::Rrt(_)));
        })
        .expect("ends connected");
        let Stats::Rrt(stats) = answer.stats else {
            panic!("{:?}", answer.stats);
        };
        assert!(answer.solution().is_some());
        assert_eq!(stats.outage_queries, detector.1);
        assert!(detector.1 > 0);
        // Same seed, same search: the default detector gives the same plan.
        assert_eq!(
            solve(&world, &request, |_| {}).unwrap().status,
            answer.status
        );
    }
}
