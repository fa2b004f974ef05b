//! The exact outage detector against the independent verifier and dense sampling, on random
//! worlds and moves, with links by sight and by radio.
//!
//! Worlds are built on a half-metre grid so that the cases an exact method must get right are
//! common: sight lines through several obstacle vertices at once, obstacle edges collinear with
//! each other and with robots, robots standing still or passing path vertices together. By
//! radio, ranges of 3 m are tangent to every move that brings two robots abreast on
//! neighbouring paths (3 m apart).

use camp_coord::connectivity::Connectivity;
use camp_coord::geometry::{Point, Polygon, Polyline};
use camp_coord::outage::{ExactDetector, OutageDetector, Reach, along};
use camp_coord::radio::RadioLinks;
use camp_coord::verify::{PlanError, Verifier};
use camp_coord::world::World;
use camp_radio::link::{LinkBudget, Transceiver};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

/// How far the obstacles' grid is shifted from the paths' grid. Without it, two robots'
/// segments can lie on one line through an obstacle vertex: the sight line then slides along
/// itself through the vertex and rounding puts it 1e-16 on either side, which no floating-point
/// method decides (docs/coord.md). Degeneracies among obstacles and among paths remain.
const SHIFT: [f64; 2] = [0.013_7, 0.007_1];

/// Paths along y = 3k with integer x and jogs of half a metre, and small polygons on a
/// half-metre grid in the corridors between them (clear of the paths by about half a metre).
fn world() -> impl Strategy<Value = World> {
    let path = proptest::collection::vec((0i32..=12, -1i32..=1), 1..=3);
    let obstacle = (
        0usize..3,
        proptest::collection::vec((0i32..=24, 2i32..=4), 3..=4),
    );
    (
        proptest::collection::vec(path, 2..=4),
        proptest::collection::vec(obstacle, 1..=4),
    )
        .prop_filter_map("a valid world", |(paths, obstacles)| {
            let corridors = paths.len() - 1;
            let paths: Vec<Polyline> = paths
                .into_iter()
                .enumerate()
                .map(|(k, steps)| {
                    let y0 = 3.0 * k as f64;
                    let mut xs: Vec<i32> = steps.iter().map(|s| s.0).collect();
                    xs.push(0);
                    xs.push(12);
                    xs.sort_unstable();
                    xs.dedup();
                    let vertices: Vec<Point> = xs
                        .iter()
                        .enumerate()
                        .map(|(v, &x)| {
                            let jog = steps.get(v).map_or(0, |s| s.1);
                            [f64::from(x), y0 + 0.5 * f64::from(jog)]
                        })
                        .collect();
                    Polyline::new(vertices)
                })
                .collect::<Result<_, _>>()
                .ok()?;
            let obstacles: Vec<Polygon> = obstacles
                .into_iter()
                .filter_map(|(corridor, o)| {
                    let y0 = 3.0 * (corridor % corridors) as f64;
                    let v = o
                        .into_iter()
                        .map(|(x, y)| {
                            [
                                0.5 * f64::from(x) + SHIFT[0],
                                y0 + 0.5 * f64::from(y) + SHIFT[1],
                            ]
                        })
                        .collect();
                    Polygon::new(v).ok()
                })
                .collect();
            World::new(paths, obstacles).ok()
        })
}

/// A configuration: per robot a fraction of its path, from a coarse grid half the time.
fn fractions(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(
        prop_oneof![(0u32..=8).prop_map(|k| f64::from(k) / 8.0), 0.0..=1.0f64],
        n,
    )
}

fn scaled(world: &World, f: &[f64]) -> Vec<f64> {
    world
        .paths()
        .iter()
        .zip(f)
        .map(|(p, &t)| t * p.length())
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn every_answer_is_connected_throughout_and_stops_only_at_an_outage(
        world in world(),
        starts in proptest::collection::vec(fractions(4), 8),
        fy in fractions(4),
        fz in fractions(4),
        local in proptest::bool::weighted(0.25),
    ) {
        let notion = if local { Connectivity::Local } else { Connectivity::General };
        let n = world.paths().len();
        let verifier = Verifier::new(&world, notion);
        let mut detector = ExactDetector::new(&world, notion);
        let starts: Vec<Vec<f64>> = starts.iter().map(|f| scaled(&world, &f[..n])).collect();
        for x in &starts {
            prop_assert_eq!(detector.free(x), verifier.free(x), "static tests disagree at {:?}", x);
        }
        // The first free candidate start (the detector's contract).
        let Some(x) = starts.into_iter().find(|x| verifier.free(x)) else {
            return Ok(());
        };
        let y = scaled(&world, &fy[..n]);
        // From a free start, then on from where it stopped (near the boundary, as the RRT
        // does), towards a second target.
        let end = check_move(&mut detector, &verifier, &x, &y)?;
        let z = scaled(&world, &fz[..n]);
        check_move(&mut detector, &verifier, &end, &z)?;
    }
}

/// Samples per move of the dense check: the connected stretch is tested at this many points
/// and the outage's first stretch at an eighth as many.
const SAMPLES: usize = 64;

/// Checks one answer of the detector against the verifier and against the static test at
/// dense samples; returns where it stopped.
fn check_move(
    detector: &mut ExactDetector<'_>,
    verifier: &Verifier<'_>,
    x: &[f64],
    y: &[f64],
) -> Result<Vec<f64>, TestCaseError> {
    let n = x.len();
    let reach = detector.reach(x, y);
    let mut end = vec![0.0; n];
    along(x, y, reach.fraction, &mut end);
    if let Err(e) = verifier.segment(x, &end) {
        prop_assert!(false, "{:?} -> {:?} reached {:?}, but: {}", x, y, reach, e);
    }
    let mut at = vec![0.0; n];
    let sample = |g: f64, at: &mut Vec<f64>| {
        along(x, y, g, at);
        verifier.free(at)
    };
    for k in 0..=SAMPLES {
        let g = reach.fraction * k as f64 / SAMPLES as f64;
        prop_assert!(
            sample(g, &mut at),
            "{:?} -> {:?}: {:?} is not free at {}",
            x,
            y,
            reach,
            g
        );
    }
    if let Reach {
        outage: Some([start, stop]),
        ..
    } = reach
    {
        let inside =
            (1..SAMPLES / 8).map(|k| start + (stop - start) * k as f64 / (SAMPLES / 8) as f64);
        if stop - start > 1e-6 {
            for g in inside {
                prop_assert!(
                    !sample(g, &mut at),
                    "{:?} -> {:?}: {:?} is free at {}",
                    x,
                    y,
                    reach,
                    g
                );
            }
        }
    }
    match reach.outage {
        None => prop_assert_eq!(reach.fraction, 1.0),
        Some([1.0, 1.0]) => prop_assert!(!verifier.free(y), "{:?} is free", y),
        Some([start, stop]) => {
            prop_assert!(reach.fraction <= start && start < stop, "{:?}", reach);
            // The stretch is the first between two events; when it is narrower than floating
            // point resolves (events meeting at a vertex), look just past it (not past y).
            let probe = if stop - start > 2e-9 {
                0.5 * (start + stop)
            } else {
                (start + 1e-9).min(1.0)
            };
            let mut inside = vec![0.0; n];
            along(x, y, probe, &mut inside);
            prop_assert!(
                !verifier.free(&inside),
                "{:?} -> {:?}: claimed outage {:?} is free at {:?}",
                x,
                y,
                reach,
                inside
            );
        }
    }
    Ok(end)
}

#[test]
fn the_verifier_finds_the_outage_the_detector_stops_at() {
    // Two robots, a block strictly between their parallel paths: no move across it is free.
    let line = |y: f64| Polyline::new(vec![[0.0, y], [10.0, y]]).expect("two distinct vertices");
    let block = Polygon::new(vec![[4.0, 0.5], [6.0, 0.5], [6.0, 1.5], [4.0, 1.5]])
        .expect("a square is simple");
    let world = World::new(vec![line(0.0), line(2.0)], vec![block]).expect("paths miss the block");
    let mut detector = ExactDetector::new(&world, Connectivity::General);
    let reach = detector.reach(&[0.0, 0.0], &[10.0, 10.0]);
    let verifier = Verifier::new(&world, Connectivity::General);
    let Err(PlanError::Outage { fraction, .. }) = verifier.segment(&[0.0, 0.0], &[10.0, 10.0])
    else {
        panic!("the straight move crosses the block")
    };
    let [start, stop] = reach.outage.expect("the detector stops too");
    assert!(
        start <= fraction && fraction <= stop,
        "{fraction} in {start}..{stop}"
    );
}

/// Links by the CC2420's budget at path-loss `exponent`, reaching `range_m` in the open (with
/// no path loss: through walls of up to 5 dB, at any range), obstacle `k` absorbing
/// `walls[k]` dB.
fn radio(exponent: f64, range_m: f64, walls: Vec<f64>) -> RadioLinks {
    let budget = LinkBudget::new(&Transceiver::TMOTE_SKY, exponent).expect("a valid exponent");
    let threshold_db = if exponent == 0.0 {
        budget.snr_db(1.0) - 5.0
    } else {
        budget.snr_db(range_m)
    };
    RadioLinks {
        budget,
        threshold_db,
        fade_margin_db: 0.0,
        attenuation_db: walls,
    }
}

/// A random world linked by a random radio: ranges from shorter than the paths' spacing to
/// longer than the world, walls from transparent to opaque.
fn radio_world() -> impl Strategy<Value = World> {
    let exponent = prop_oneof![Just(0.0), Just(2.0), Just(3.5)];
    let range = prop_oneof![Just(1.5), Just(3.0), Just(4.5), Just(7.0), Just(12.0)];
    let wall = prop_oneof![
        Just(0.0),
        Just(2.0),
        Just(6.0),
        Just(15.0),
        Just(f64::INFINITY)
    ];
    (world(), exponent, range, proptest::collection::vec(wall, 4)).prop_map(
        |(world, exponent, range, walls)| {
            let walls = walls[..world.obstacles().len()].to_vec();
            world
                .with_radio(radio(exponent, range, walls))
                .expect("one attenuation per obstacle")
        },
    )
}

/// The moves of the radio agreement test, each checked by the verifier and by dense sampling.
const RADIO_MOVES: usize = 100_000;

#[test]
fn by_radio_the_detector_agrees_with_the_verifier_and_dense_sampling() {
    let mut runner = TestRunner::deterministic();
    let (mut moves, mut stopped, mut worlds) = (0, 0, 0);
    while moves < RADIO_MOVES {
        let world = radio_world()
            .new_tree(&mut runner)
            .expect("a world")
            .current();
        worlds += 1;
        let n = world.paths().len();
        let notion = if worlds % 4 == 0 {
            Connectivity::Local
        } else {
            Connectivity::General
        };
        let verifier = Verifier::new(&world, notion);
        let mut detector = ExactDetector::new(&world, notion);
        let mut draw = || {
            let f = fractions(n)
                .new_tree(&mut runner)
                .expect("fractions")
                .current();
            scaled(&world, &f)
        };
        for _ in 0..25 {
            let candidates: Vec<Vec<f64>> = (0..8).map(|_| draw()).collect();
            for x in &candidates {
                assert_eq!(detector.free(x), verifier.free(x), "static tests at {x:?}");
            }
            let Some(x) = candidates.into_iter().find(|x| verifier.free(x)) else {
                continue;
            };
            let (y, z) = (draw(), draw());
            let end = check_move(&mut detector, &verifier, &x, &y)
                .unwrap_or_else(|e| panic!("{world:?}: {e}"));
            let last = check_move(&mut detector, &verifier, &end, &z)
                .unwrap_or_else(|e| panic!("{world:?}: {e}"));
            stopped += usize::from(end != y) + usize::from(last != z);
            moves += 2;
        }
    }
    // Outages must be common, or the test would not test their detection.
    assert!(
        stopped > moves / 5,
        "{stopped} of {moves} moves stopped, over {worlds} worlds"
    );
}

#[test]
fn opaque_walls_and_no_path_loss_give_exactly_the_answers_by_sight() {
    let mut runner = TestRunner::deterministic();
    let (mut stopped, mut compared) = (0, 0);
    for case in 0..2000 {
        let sight = world().new_tree(&mut runner).expect("a world").current();
        let walls = vec![f64::INFINITY; sight.obstacles().len()];
        let by_radio = sight
            .clone()
            .with_radio(radio(0.0, 1.0, walls))
            .expect("one attenuation per obstacle");
        let notion = if case % 4 == 0 {
            Connectivity::Local
        } else {
            Connectivity::General
        };
        let (mut a, mut b) = (
            ExactDetector::new(&sight, notion),
            ExactDetector::new(&by_radio, notion),
        );
        let (va, vb) = (
            Verifier::new(&sight, notion),
            Verifier::new(&by_radio, notion),
        );
        let n = sight.paths().len();
        for _ in 0..25 {
            let x = scaled(
                &sight,
                &fractions(n).new_tree(&mut runner).expect("x").current(),
            );
            let y = scaled(
                &sight,
                &fractions(n).new_tree(&mut runner).expect("y").current(),
            );
            assert_eq!(a.free(&x), b.free(&x), "{x:?}");
            if !a.free(&x) {
                continue;
            }
            compared += 1;
            let (ra, rb) = (a.reach(&x, &y), b.reach(&x, &y));
            assert_eq!(ra.fraction, rb.fraction, "{x:?} -> {y:?}");
            assert_eq!(ra.outage.map(|o| o[0]), rb.outage.map(|o| o[0]));
            stopped += usize::from(ra.outage.is_some());
            let fraction = |r: Result<usize, PlanError>| match r {
                Ok(_) => None,
                Err(PlanError::Outage { fraction, .. }) => Some(fraction),
                Err(e) => panic!("{e}"),
            };
            assert_eq!(fraction(va.segment(&x, &y)), fraction(vb.segment(&x, &y)));
        }
    }
    assert!(
        compared > 10_000 && stopped > compared / 5,
        "{stopped} of {compared} moves stopped"
    );
}
