//! Missions end to end: every controller of the base robot under the guard, checked step by
//! step with the verifier's own code path, independently of the simulator's bookkeeping.

use camp_coord::connectivity::Connectivity;
use camp_coord::verify::Verifier;
use camp_coord::world::World;
use camp_mission::layers::{FileRoutes, RrtCoordinator};
use camp_mission::mission::{BaseController, Mission, Outcome};
use camp_mission::office::MissionFile;
use camp_mission::sim::Guarding;

/// A corridor and one room north of it: robot 1 goes into the room and out, and robot 0, in
/// the corridor, talks to the base station west of it and sees robot 1 only through the door.
const SMALL: &str = r#"
name = "a corridor and a room"
base_station = [-4.0, 2.0]
tracking_bound_m = 0.6

[radio]
tx_power_dbm = -10.0
seed = 7

[[robots]]
path = [[0.5, 2.0], [7.0, 2.0]]
base_link = true

[[robots]]
path = [[1.0, 2.4], [3.5, 2.4], [3.5, 4.5], [3.5, 2.4], [6.5, 2.4]]
speed_m_per_s = 0.5

[[obstacles]]
polygon = [[0.0, 2.9], [3.0, 2.9], [3.0, 3.1], [0.0, 3.1]]
[[obstacles]]
polygon = [[4.0, 2.9], [8.0, 2.9], [8.0, 3.1], [4.0, 3.1]]
"#;

fn mission(text: &str) -> Mission {
    let office = MissionFile::parse(text)
        .expect("TOML")
        .office()
        .expect("a valid mission");
    let mut mission =
        Mission::plan(office, &FileRoutes, &RrtCoordinator::default()).expect("a plan");
    // Fewer iterations of relaxed DP than the demo's 100: the test profile is slower.
    mission.tuning.iterations = 60;
    mission
}

/// The run's steps that break the group's connectivity, re-checked by a fresh verifier.
fn disconnected_steps(mission: &Mission, outcome: &Outcome) -> usize {
    let verifier = Verifier::new(mission.reference.world(), Connectivity::General);
    outcome
        .run
        .frames
        .windows(2)
        .filter(|w| {
            verifier
                .segment(&w[0].positions_m, &w[1].positions_m)
                .is_err()
        })
        .count()
}

#[test]
fn every_controller_keeps_the_group_connected_at_every_step_and_within_its_bound() {
    let mission = mission(SMALL);
    let base = mission.office.base_robot;
    let bound = mission.office.tracking_bound_m;
    let margin = mission.office.top_speeds[base] - mission.office.speeds[base];
    let goal = mission.reference.world().goal();
    for kind in BaseController::ALL {
        let outcome = mission.run(kind).expect("runs");
        assert_eq!(disconnected_steps(&mission, &outcome), 0, "{kind}");
        assert_eq!(outcome.run.connected_fraction(), 1.0, "{kind}");
        // Tracking errors from the frames themselves: the reference is recomputed here.
        for f in &outcome.run.frames {
            let (target, _) = mission.reference.at(f.time_s);
            for (r, (x, t)) in f.positions_m.iter().zip(&target).enumerate() {
                let allowed = if r == base { bound } else { 0.0 };
                assert!(
                    (x - t).abs() <= allowed + 1e-9,
                    "{kind}: robot {r} is {} m from its reference at {} s",
                    x - t,
                    f.time_s
                );
            }
        }
        let last = outcome.run.frames.last().expect("frames");
        assert_eq!(last.positions_m, goal, "{kind}: the team arrives");
        // Once the plan is over, the base robot closes its error at its speed margin.
        let latest = mission.reference.duration() + bound / margin + mission.stepping.dt_s;
        assert!(last.time_s <= latest + 1e-9, "{kind}: {} s", last.time_s);
    }
}

#[test]
fn in_the_office_the_tracking_bound_alone_does_not_keep_the_team_connected() {
    let mut mission = mission(include_str!("../../../scenarios/office.toml"));
    let fading = &BaseController::ALL[1..];
    let disconnected = |mission: &Mission| -> Vec<usize> {
        fading
            .iter()
            .map(|&k| disconnected_steps(mission, &mission.run(k).expect("runs")))
            .collect()
    };
    assert_eq!(disconnected(&mission), vec![0; 3], "the full guard");
    mission.stepping.guard = Guarding::Bound;
    let bound_only = disconnected(&mission);
    assert!(
        bound_only.iter().any(|&n| n > 0),
        "standing within the bound never broke a line of sight: {bound_only:?}"
    );
}

#[test]
fn in_the_office_with_links_by_radio_every_step_is_connected_by_radio_not_by_sight() {
    let mission = mission(include_str!("../../../scenarios/office_radio.toml"));
    let world = mission.reference.world();
    assert!(world.radio().is_some(), "the plan's world links by radio");
    for kind in BaseController::ALL {
        let outcome = mission.run(kind).expect("runs");
        assert_eq!(disconnected_steps(&mission, &outcome), 0, "{kind}");
    }
    // The plan talks through plasterboard: by sight alone it is cut.
    let sight = World::new(world.paths().to_vec(), world.obstacles().to_vec()).expect("a world");
    let by_sight = Verifier::new(&sight, Connectivity::General).plan(mission.reference.waypoints());
    assert!(by_sight.is_err(), "{by_sight:?}");
}

#[test]
fn without_a_guard_every_run_still_arrives() {
    let mut mission = mission(SMALL);
    mission.stepping.guard = Guarding::Off;
    let goal = mission.reference.world().goal();
    for kind in BaseController::ALL {
        let outcome = mission.run(kind).expect("runs");
        let last = outcome.run.frames.last().expect("frames");
        assert_eq!(last.positions_m, goal, "{kind}");
    }
}

#[test]
fn a_robot_alone_runs_every_controller() {
    let alone = "base_station = [-4.0, 0.0]\n[radio]\ntx_power_dbm = -10.0\n\
                 [[robots]]\npath = [[0.0, 0.0], [5.0, 0.0]]\nbase_link = true";
    let mission = mission(alone);
    for kind in BaseController::ALL {
        let outcome = mission.run(kind).expect("runs");
        assert_eq!(outcome.run.connected_fraction(), 1.0, "{kind}");
        assert!(outcome.throughput > 0.0, "{kind}");
        assert!(
            outcome.run.max_tracking_error_m[0] <= mission.office.tracking_bound_m + 1e-9,
            "{kind}"
        );
    }
}

#[test]
fn in_the_office_every_fading_controller_delivers_more_than_the_nominal_reproducibly() {
    let mission = mission(include_str!("../../../scenarios/office.toml"));
    let outcomes: Vec<Outcome> = BaseController::ALL
        .iter()
        .map(|&k| mission.run(k).expect("runs"))
        .collect();
    let nominal = outcomes[0].throughput;
    assert!(nominal > 0.0);
    for o in &outcomes[1..] {
        assert!(
            o.throughput > nominal,
            "{}: {} packets/s against {nominal}",
            o.controller,
            o.throughput
        );
        assert_eq!(disconnected_steps(&mission, o), 0, "{}", o.controller);
    }
    // The same files and seeds give the same run.
    let again = mission.run(BaseController::Channel).expect("runs");
    assert_eq!(again.run, outcomes[1].run);
    // The differential-drive bodies follow their path points within 5 cm (they turn on the
    // spot at the paths' corners).
    for o in &outcomes {
        for (r, e) in o.run.max_body_error_m.iter().enumerate() {
            assert!(*e < 0.05, "{}: robot {r}'s body strays {e} m", o.controller);
        }
    }
}
