//! The exact planner against the RRT under local connectivity on random parallel-path
//! instances: two independent methods that must never contradict each other. The RRT is
//! incomplete, so it may miss a solution the exact planner finds, but an RRT plan proves a
//! solution exists (the exact planner must find one), and an exact "infeasible" means no RRT
//! may ever solve the instance. Every exact plan must pass the independent verifier.

#![cfg(feature = "exact")]

use camp_coord::cells::{self, Status};
use camp_coord::connectivity::Connectivity;
use camp_coord::outage::ExactDetector;
use camp_coord::rrt::{self, Variant};
use camp_coord::scenario::Corridors;
use camp_coord::verify::verify;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Instances: 3 to 6 robots, one to two triangles per corridor, of sides 50, 70 or 90 % of the
/// spacing (smaller ones are rarely infeasible).
const INSTANCES: u64 = 200;

#[test]
fn exact_and_rrt_never_contradict_each_other() {
    let (mut feasible, mut infeasible, mut rrt_solved) = (0, 0, 0);
    for trial in 0..INSTANCES {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        rng.set_stream(trial);
        let paths = 3 + (trial % 4) as usize;
        let corridors = paths - 1;
        let spec = Corridors {
            paths,
            triangles: rng.random_range(corridors..=2 * corridors),
            base: [0.5, 0.7, 0.9][rng.random_range(0..3)],
            ..Corridors::default()
        };
        let world = spec
            .generate(&mut rng)
            .expect("the parameters give a scenario")
            .world()
            .expect("the generator draws valid worlds");
        if !world.free(&vec![0.0; paths], Connectivity::Local)
            || !world.free(&world.goal(), Connectivity::Local)
        {
            continue;
        }
        let exact = cells::plan(&world, &cells::Settings::default(), |_| {})
            .expect("corridor worlds are restricted instances");
        let mut detector = ExactDetector::new(&world, Connectivity::Local);
        let settings = rrt::Settings {
            variant: Variant::Bidirectional,
            max_nodes: 2000,
            seed: trial,
            ..rrt::Settings::default()
        };
        let sampled = rrt::plan(&mut detector, &world.goal(), &settings, |_| {});
        let by_rrt = sampled.status == rrt::Status::Solved;
        rrt_solved += usize::from(by_rrt);
        match exact.status {
            Status::Solved => {
                feasible += 1;
                if let Err(e) = verify(&world, &exact.waypoints, Connectivity::Local) {
                    panic!("trial {trial}: the exact plan fails the verifier: {e}");
                }
            }
            Status::Infeasible => {
                infeasible += 1;
                assert!(
                    !by_rrt,
                    "trial {trial}: exact says infeasible ({:?}) but the RRT solved it",
                    exact.proof
                );
            }
            Status::GaveUp(b) => panic!("trial {trial}: no budget was set, yet {b:?}"),
        }
        if by_rrt {
            assert_eq!(exact.status, Status::Solved, "trial {trial}");
        }
    }
    eprintln!("{feasible} feasible, {infeasible} infeasible, the RRT solved {rrt_solved}");
    // Both answers must be common, or the test says little.
    assert!(
        feasible >= 40 && infeasible >= 40,
        "{feasible} / {infeasible}"
    );
}
