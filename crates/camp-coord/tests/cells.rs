//! The exact planner on worlds whose answer is known by construction: plans pass the verifier
//! under local connectivity, and instances without a solution are proved infeasible.

#![cfg(feature = "exact")]

use camp_coord::cells::{self, Settings, Status};
use camp_coord::connectivity::Connectivity;
use camp_coord::geometry::{Polygon, Polyline};
use camp_coord::proof::{Block, Infeasibility};
use camp_coord::verify::verify;
use camp_coord::world::World;

fn line(y: f64) -> Polyline {
    Polyline::new(vec![[0.0, y], [10.0, y]]).expect("distinct vertices")
}

fn block(x0: f64, x1: f64, y0: f64, y1: f64) -> Polygon {
    Polygon::new(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]).expect("a rectangle is simple")
}

fn solve(world: &World) -> cells::Outcome {
    let out = cells::plan(world, &Settings::default(), |_| {}).expect("a restricted instance");
    if out.status == Status::Solved
        && let Err(e) = verify(world, &out.waypoints, Connectivity::Local)
    {
        panic!(
            "the exact plan fails the verifier: {e}\n{:?}",
            out.waypoints
        );
    }
    out
}

#[test]
fn two_robots_with_a_block_between_them_are_infeasible() {
    let world = World::new(vec![line(0.0), line(1.0)], vec![block(4.0, 6.0, 0.3, 0.7)])
        .expect("paths miss the block");
    let out = solve(&world);
    assert_eq!(out.status, Status::Infeasible);
    let proof = out.proof.expect("a proof");
    let blocked = Block {
        robots: [0, 1],
        obstacle: 0,
        relays: vec![],
    };
    assert_eq!(
        proof,
        Infeasibility::Impassable {
            blocks: vec![blocked]
        }
    );
    assert!(
        proof
            .to_string()
            .starts_with("robots 0 and 1 can never get past obstacle 0")
            && proof.to_string().contains("no third robot"),
        "{proof}"
    );
}

#[test]
fn a_third_robot_relays_around_a_block() {
    // The block sits in the lower corridor; robot 2 above relays for 0 and 1 while they pass.
    let world = World::new(
        vec![line(0.0), line(1.0), line(2.0)],
        vec![block(4.0, 6.0, 0.3, 0.7)],
    )
    .expect("paths miss the block");
    let out = solve(&world);
    assert_eq!(out.status, Status::Solved);
    // The start is in T0 and in T0+ (the hop 0-2 is open there too), the goal in T0 with the
    // block on the other side: the shortest sequence is T0+ then T0.
    let labels: Vec<(&str, &str)> = out
        .switches
        .iter()
        .map(|s| (s.from.as_str(), s.to.as_str()))
        .collect();
    assert_eq!(labels, [("T0+", "T0")]);
    assert_eq!(out.switches[0].gives_up, vec![[0, 2]]);
    assert_eq!(out.switches[0].establishes, vec![[0, 1]]);
    assert_eq!(out.stats.cells_on_path, 2);
}

#[test]
fn a_robot_hugged_by_a_wide_block_is_infeasible() {
    // A block 2 mm above robot 0's path along its middle cuts every line of sight from robot 0
    // while it passes underneath: no topology can keep it.
    let world = World::new(
        vec![line(0.0), line(1.0), line(2.0)],
        vec![block(2.0, 8.0, 0.002, 0.5)],
    )
    .expect("paths miss the block");
    let out = solve(&world);
    assert_eq!(out.status, Status::Infeasible, "{:?}", out.waypoints);
    // Robot 0 can keep neither link past the block: to robot 1, with robot 2 the only relay.
    let Some(Infeasibility::Impassable { blocks }) = out.proof else {
        panic!("{:?}", out.proof);
    };
    assert!(
        blocks
            .iter()
            .any(|b| b.robots == [0, 1] && b.obstacle == 0 && b.relays == [2]),
        "{blocks:?}"
    );
}

#[test]
fn an_empty_world_is_one_cell() {
    let world = World::new(vec![line(0.0), line(1.0)], vec![]).expect("no obstacles");
    let out = solve(&world);
    assert_eq!(out.status, Status::Solved);
    assert_eq!(out.stats.cells_on_path, 1);
    assert!(out.switches.is_empty());
}

#[test]
fn a_cell_budget_stops_the_search_with_what_it_found() {
    let world = World::new(
        vec![line(0.0), line(1.0), line(2.0)],
        vec![block(2.0, 3.0, 0.3, 0.7), block(6.0, 7.0, 1.3, 1.7)],
    )
    .expect("paths miss the blocks");
    let settings = Settings {
        max_cells: Some(1),
        ..Settings::default()
    };
    let out = cells::plan(&world, &settings, |_| {}).expect("a restricted instance");
    assert_eq!(out.status, Status::GaveUp(cells::Budget::Cells));
    assert_eq!(out.stats.cells_explored, 1);
    assert!(out.waypoints.is_empty());
    // Unbounded, the same instance is solved.
    assert_eq!(solve(&world).status, Status::Solved);
}
