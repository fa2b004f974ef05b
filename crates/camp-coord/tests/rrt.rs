//! The RRT on real worlds through the exact detector: every plan of every variant passes the
//! independent verifier, and a problem without a solution is never "solved".

use camp_coord::connectivity::Connectivity;
use camp_coord::geometry::{Polygon, Polyline};
use camp_coord::outage::ExactDetector;
use camp_coord::rrt::{Budget, Settings, Status, Variant, plan};
use camp_coord::scenario::{Corridors, Format, Scenario};
use camp_coord::verify::verify;
use camp_coord::world::World;

fn fig_6_4() -> World {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/fig6_4.toml"
    ))
    .expect("the scenario file is in the repository");
    Scenario::parse(&text, Format::Toml)
        .and_then(|s| s.world())
        .expect("a valid scenario")
}

#[test]
fn every_variant_solves_fig_6_4_with_plans_the_verifier_accepts() {
    let world = fig_6_4();
    assert!(
        verify(&world, &[vec![0.0; 3], world.goal()], Connectivity::General).is_err(),
        "moving abreast in one straight line must not work, or the scenario shows nothing"
    );
    for variant in [Variant::Thesis, Variant::Bidirectional] {
        for (shortcut, partial) in [(false, 0.0), (true, 0.0), (true, 0.5)] {
            for seed in 0..5 {
                let settings = Settings {
                    variant,
                    shortcut,
                    partial,
                    seed,
                    ..Settings::default()
                };
                let mut detector = ExactDetector::new(&world, Connectivity::General);
                let out = plan(&mut detector, &world.goal(), &settings, |_| {});
                assert_eq!(out.status, Status::Solved, "{variant:?} seed {seed}");
                if let Err(e) = verify(&world, &out.waypoints, Connectivity::General) {
                    panic!("{variant:?}, shortcut {shortcut}, partial {partial}, seed {seed}: {e}");
                }
            }
        }
    }
}

#[test]
fn two_robots_with_a_block_between_their_paths_are_never_solved() {
    let line = |y: f64| Polyline::new(vec![[0.0, y], [10.0, y]]).expect("distinct vertices");
    let block = Polygon::new(vec![[4.0, 0.5], [6.0, 0.5], [6.0, 1.5], [4.0, 1.5]])
        .expect("a square is simple");
    let world = World::new(vec![line(0.0), line(2.0)], vec![block]).expect("paths miss it");
    for variant in [Variant::Thesis, Variant::Bidirectional] {
        let settings = Settings {
            variant,
            max_nodes: 3000,
            ..Settings::default()
        };
        let mut detector = ExactDetector::new(&world, Connectivity::General);
        let out = plan(&mut detector, &world.goal(), &settings, |_| {});
        assert_eq!(
            (out.status, out.exhausted),
            (Status::GaveUp, Some(Budget::Nodes)),
            "{variant:?}"
        );
    }
}

#[test]
fn the_default_search_plans_for_thirty_robots_in_corridors() {
    // Large triangles, two per corridor: the uniform bidirectional search solved 15 of 20
    // such instances within 5 s, moving a few robots at a time all 20, each in under 0.1 s.
    for seed in 0..3 {
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed);
        let corridors = Corridors {
            paths: 30,
            triangles: 58,
            base: 0.5,
            ..Corridors::default()
        };
        let world = corridors.generate(&mut rng).unwrap().world().unwrap();
        let settings = Settings {
            seed,
            max_nodes: 5000,
            ..Settings::default()
        };
        let mut detector = ExactDetector::new(&world, Connectivity::General);
        let out = plan(&mut detector, &world.goal(), &settings, |_| {});
        assert_eq!(out.status, Status::Solved, "seed {seed}: {:?}", out.stats);
        if let Err(e) = verify(&world, &out.waypoints, Connectivity::General) {
            panic!("seed {seed}: {e}");
        }
    }
}
