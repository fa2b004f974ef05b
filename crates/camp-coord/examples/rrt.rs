//! Plan with the RRT: three robots of Fig 6.4 keep their lines of sight past two obstacles.
//! The plan the planner returns has passed the independent verifier; timed at each robot's top
//! speed, it says where every robot is at any instant.
//!
//! `cargo run --release -p camp-coord --example rrt`

#![allow(clippy::print_stdout)] // an example shows its results

use camp_coord::plan::TimedPlan;
use camp_coord::planner::{self, Request, Stats, Status};
use camp_coord::rrt::Settings;
use camp_coord::scenario::{Format, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let text = include_str!("../../../scenarios/fig6_4.toml");
    let world = Scenario::parse(text, Format::Toml)?.world()?;
    // The default search (bidirectional, with shortcuts), seeded for a repeatable plan.
    let request = Request::Rrt {
        settings: Settings {
            seed: 7,
            ..Settings::default()
        },
        connectivity: camp_coord::connectivity::Connectivity::General,
    };
    let answer = planner::solve(&world, &request, |_| {})?;
    let (Status::Solved(plan), Stats::Rrt(stats)) = (&answer.status, answer.stats) else {
        return Err(format!("no plan: {:?}", answer.status).into());
    };
    println!(
        "{} waypoints from {} tree nodes and {} outage queries; the verifier tested {} \
         configurations",
        plan.waypoints.len(),
        stats.nodes,
        stats.outage_queries,
        plan.report().tests
    );
    let timed = TimedPlan::new(world.clone(), plan.waypoints.clone(), &[0.5, 0.5, 1.0])?;
    for k in 0..=4 {
        let t = timed.duration() * f64::from(k) / 4.0;
        let (x, v) = timed.at(t);
        let links = world.links(&x);
        println!(
            "t = {t:5.2} s: along the paths {x:.2?} m at {v:.2?} m/s, {} lines of sight open",
            (0..3)
                .flat_map(|i| (i + 1..3).map(move |j| (i, j)))
                .filter(|&(i, j)| links.has(i, j))
                .count()
        );
    }
    Ok(())
}
