//! The exact planner where a line of sight at the start or goal grazes an obstacle, or clears
//! it by less than any fixed tolerance. Grazing is open (the verifier's rule), so such scenes are
//! solved and their plans verify; the same scenes with the contact turned into a crossing, or
//! with no way on from it, stay unsolved. No answer changes when a scene is scaled by a power of
//! ten or translated.

#![cfg(feature = "exact")]

use camp_coord::cells::{self, Settings, Status};
use camp_coord::connectivity::Connectivity;
use camp_coord::experiment::Generator;
use camp_coord::geometry::{Point, Polygon, Polyline};
use camp_coord::outage::ExactDetector;
use camp_coord::planner::{self, Request};
use camp_coord::rrt::{self, Variant};
use camp_coord::scenario::Corridors;
use camp_coord::verify::verify;
use camp_coord::world::World;

/// What touches the relay's line of sight.
#[derive(Debug, Clone, Copy)]
enum Contact {
    /// A vertex of the obstacle.
    Vertex,
    /// An edge of it, along the line.
    Edge,
}

/// Three robots, paths 10 m long on y = 0, 1 and 2, robot 2's 2 m ahead. At the start the block
/// B cuts the link 0-1 and the relay 0-2 runs along x = y, with the triangle A just right of it
/// at `gap` (horizontal, m: 0 grazes, below 0 crosses). Robots 0 and 2 cannot move before robot
/// 1 has opened the link 0-1 past B (at 0.625 m), which its path allows when `far`. `at_goal` mirrors the scene
/// (x to -x, paths reversed), so that all this happens at the goal. The contact's line passes
/// through the origin, so scaling keeps a graze a graze.
fn scene(contact: Contact, gap: f64, far: bool, at_goal: bool) -> World {
    let turn = |p: Point| if at_goal { [-p[0], p[1]] } else { p };
    let path = |from: Point, to: Point| {
        let (a, b) = if at_goal { (to, from) } else { (from, to) };
        Polyline::new(vec![turn(a), turn(b)]).expect("distinct ends")
    };
    let polygon = |v: &[Point]| Polygon::new(v.iter().map(|&p| turn(p)).collect()).expect("simple");
    let a = match contact {
        Contact::Vertex => polygon(&[[0.5 + gap, 0.5], [2.0, 0.3], [2.0, 0.7]]),
        Contact::Edge => polygon(&[[0.5 + gap, 0.5], [0.75 + gap, 0.75], [2.0, 0.3]]),
    };
    let b = polygon(&[[-1.0, 0.4], [0.25, 0.4], [0.25, 0.6], [-1.0, 0.6]]);
    let one = if far { 10.0 } else { 0.375 };
    let paths = vec![
        path([0.0, 0.0], [10.0, 0.0]),
        path([0.0, 1.0], [one, 1.0]),
        path([2.0, 2.0], [12.0, 2.0]),
    ];
    World::new(paths, vec![a, b]).expect("paths clear of the obstacles")
}

/// How the exact planner answers, its plan checked by the verifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Answer {
    Solved,
    Infeasible,
    /// The start or goal is not locally connected.
    Unconnected,
}

fn answer(world: &World) -> Answer {
    let ends = [vec![0.0; world.paths().len()], world.goal()];
    if ends.iter().any(|x| !world.free(x, Connectivity::Local)) {
        return Answer::Unconnected;
    }
    let out = cells::plan(world, &Settings::default(), |_| {}).expect("a restricted instance");
    match out.status {
        Status::Solved => {
            if let Err(e) = verify(world, &out.waypoints, Connectivity::Local) {
                panic!("the plan fails the verifier: {e}\n{:?}", out.waypoints);
            }
            Answer::Solved
        }
        Status::Infeasible => Answer::Infeasible,
        Status::GaveUp(b) => panic!("no budget was set, yet {b:?}"),
    }
}

/// Every contact, at both ends, with the answer it must have.
fn cases() -> Vec<(String, World, Answer)> {
    let mut out = Vec::new();
    for contact in [Contact::Vertex, Contact::Edge] {
        for at_goal in [false, true] {
            let end = if at_goal { "goal" } else { "start" };
            for gap in [0.0, 1e-9, 5e-8, 5e-7] {
                let name = format!("{contact:?} at the {end}, gap {gap:e}");
                out.push((name, scene(contact, gap, true, at_goal), Answer::Solved));
            }
            let name = format!("{contact:?} crossed by 1e-9 at the {end}");
            out.push((
                name,
                scene(contact, -1e-9, true, at_goal),
                Answer::Unconnected,
            ));
            let name = format!("{contact:?} grazed at the {end}, robot 1 short of B");
            out.push((
                name,
                scene(contact, 0.0, false, at_goal),
                Answer::Infeasible,
            ));
        }
    }
    out
}

#[test]
fn grazing_and_hairline_contacts_at_the_ends_are_solved_and_blocked_ones_are_not() {
    for (name, world, expected) in cases() {
        assert_eq!(answer(&world), expected, "{name}");
    }
}

#[test]
fn a_graze_with_no_way_on_is_beyond_the_rrt_too() {
    // The infeasible variants cross-checked: an RRT plan would prove them solvable.
    for (name, world, expected) in cases() {
        if expected != Answer::Infeasible {
            continue;
        }
        let mut detector = ExactDetector::new(&world, Connectivity::Local);
        let settings = rrt::Settings {
            variant: Variant::Bidirectional,
            max_nodes: 2000,
            ..rrt::Settings::default()
        };
        let out = rrt::plan(&mut detector, &world.goal(), &settings, |_| {});
        assert_ne!(out.status, rrt::Status::Solved, "{name}");
    }
}

#[test]
fn past_a_graze_with_no_way_on_the_least_outage_is_the_one_the_verifier_measures() {
    // The exact least-outage search holds robots 0 and 2 at the grazing end too; its optimum,
    // a lower bound on every plan's longest outage, is what the verifier measures on its plan.
    let request = Request::Exact(Settings::default());
    for (name, world, expected) in cases() {
        if expected != Answer::Infeasible {
            continue;
        }
        let least = planner::least_outage(&world, &request, &[1.0; 3]).expect("connected ends");
        let bound = least.lower_bound_s.expect("convex obstacles: proven");
        let longest = least.cost().longest_s;
        assert!(
            bound > 0.1 && (longest - bound).abs() < 1e-9,
            "{name}: {longest} vs {bound}"
        );
    }
}

/// `world` with every point mapped by `f`, if that is a world.
fn mapped(world: &World, f: impl Fn(Point) -> Point) -> Option<World> {
    let paths = world
        .paths()
        .iter()
        .map(|p| Polyline::new(p.vertices().iter().map(|&v| f(v)).collect()).expect("distinct"))
        .collect();
    let obstacles = world
        .obstacles()
        .iter()
        .map(|o| Polygon::new(o.vertices().iter().map(|&v| f(v)).collect()).expect("simple"))
        .collect();
    World::new(paths, obstacles).ok()
}

/// Scaling by `10^k` about the origin.
fn scale(k: i32) -> impl Fn(Point) -> Point {
    move |p: Point| p.map(|x| x * 10f64.powi(k))
}

/// Random corridor instances of 3 to 5 robots, of 3 to 8 triangles of 70 % of the spacing:
/// generic, so rounding never decides them. Only those that stay worlds when shrunk a
/// thousandfold: a path must keep 1e-6 m from every obstacle, a rule in metres.
fn random(count: u64) -> Vec<(String, World)> {
    (0..count)
        .filter_map(|trial| {
            let paths = 3 + (trial % 3) as usize;
            let spec = Corridors {
                paths,
                triangles: paths + (trial % 4) as usize,
                base: 0.7,
                ..Corridors::default()
            };
            let world = Generator::corridors(spec)
                .expect("valid parameters")
                .world(23, trial)
                .expect("the generator draws valid worlds");
            mapped(&world, scale(-3))?;
            Some((format!("random trial {trial}"), world))
        })
        .collect()
}

#[test]
fn no_answer_changes_when_a_scene_is_scaled_by_a_power_of_ten_or_translated() {
    // Scaling about the origin keeps the contacts' lines (through the origin) exact, and the
    // translations are dyadic, so on the hand-made scenes these transformations change no
    // geometry, only its units; the contacts that are not exact (the gaps) and the random
    // scenes only need the planner's tolerances to be relative. Translations are of the
    // unscaled scenes, whose coordinates they keep exact.
    let shift = |d: Point| move |p: Point| [p[0] + d[0], p[1] + d[1]];
    let hand = cases().into_iter().map(|(name, world, _)| (name, world));
    let (mut seen, mut kinds) = (0, std::collections::BTreeSet::new());
    let copy = |world: &World, f: &dyn Fn(Point) -> Point| {
        answer(&mapped(world, f).expect("the copy is a world"))
    };
    for (name, world) in hand.chain(random(40)) {
        let base = answer(&world);
        kinds.insert(format!("{base:?}"));
        for k in [-3, -2, -1, 1, 2, 3] {
            assert_eq!(copy(&world, &scale(k)), base, "{name} scaled by 1e{k}");
        }
        for d in [[1024.0, -512.0], [-3.25, 7.5]] {
            assert_eq!(copy(&world, &shift(d)), base, "{name} moved by {d:?}");
        }
        seen += 1;
    }
    eprintln!("{seen} scenes, answers {kinds:?}");
    assert!(seen > 50 && kinds.len() == 3);
}
