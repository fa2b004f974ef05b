//! The exact planner: a plan through cells of fixed topology, or a proof that there is none.
//! Two robots with a block between their paths cannot keep their line of sight past it; a
//! third robot above can relay for them, and the plan says where the topology switches.
//!
//! `cargo run --release -p camp-coord --example exact`

#![allow(clippy::print_stdout)] // an example shows its results

use camp_coord::cells;
use camp_coord::geometry::{Polygon, Polyline};
use camp_coord::planner::{self, Request, Status};
use camp_coord::proof::Infeasibility;
use camp_coord::world::World;

fn line(y: f64) -> Result<Polyline, Box<dyn std::error::Error>> {
    Ok(Polyline::new(vec![[0.0, y], [10.0, y]])?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let block = Polygon::new(vec![[4.0, 0.3], [6.0, 0.3], [6.0, 0.7], [4.0, 0.7]])?;
    let request = Request::Exact(cells::Settings::default());
    let two = World::new(vec![line(0.0)?, line(1.0)?], vec![block.clone()])?;
    match planner::solve(&two, &request, |_| {})?.status {
        Status::Infeasible(Infeasibility::Impassable { blocks }) => {
            for b in &blocks {
                println!(
                    "two robots: robots {:?} cannot pass obstacle {} (relays: {:?})",
                    b.robots, b.obstacle, b.relays
                );
            }
        }
        other => return Err(format!("expected a proof, got {other:?}").into()),
    }
    let three = World::new(vec![line(0.0)?, line(1.0)?, line(2.0)?], vec![block])?;
    let answer = planner::solve(&three, &request, |_| {})?;
    let plan = answer.solution().ok_or("three robots have a plan")?;
    println!("three robots: {} waypoints, verified", plan.waypoints.len());
    for s in &plan.switches {
        println!(
            "  at waypoint {}: {} -> {}, gives up {:?}, establishes {:?}",
            s.waypoint, s.from, s.to, s.gives_up, s.establishes
        );
    }
    Ok(())
}
