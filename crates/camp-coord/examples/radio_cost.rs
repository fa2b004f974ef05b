//! What an outage query costs by radio against by sight: on Fig 6.7 (7 robots, 19 obstacles)
//! and on 15-robot corridors, the exact detector answers the same 200 chained moves (each from
//! where the last stopped, as an RRT's tips make them) with links by sight, by radio through
//! opaque obstacles with no path loss (the same answers as by sight), and by radio through
//! 6 dB walls with a range of half the world's diagonal. The models take turns round by round,
//! so that a shared machine's load falls on all of them alike (docs/benchmarks.md).
//!
//! `cargo run --release -p camp-coord --example radio_cost -- [ROUNDS]` (default 20): the
//! median cost per query of each, and its ratio to sight's. With `-- ROUNDS WORLD MODEL`
//! (`fig` or `corridors`; `sight`, `opaque` or `walls`) only that one runs, for an
//! instruction count under `valgrind --tool=callgrind` (subtract a run of 0 rounds).

#![allow(clippy::print_stdout)] // an example shows its results

use std::time::Instant;

use camp_coord::connectivity::Connectivity;
use camp_coord::experiment::chained_moves;
use camp_coord::outage::{ExactDetector, OutageDetector};
use camp_coord::radio::RadioLinks;
use camp_coord::scenario::{Corridors, Format, Scenario};
use camp_coord::world::World;
use camp_radio::link::{LinkBudget, Transceiver};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const MOVES: usize = 200;

/// The CC2420 at path-loss exponent `exponent`, reaching `range_m` in the open (with no path
/// loss: at any range, through walls of up to 5 dB), every obstacle absorbing `walls_db`.
fn by_radio(world: &World, exponent: f64, range_m: f64, walls_db: f64) -> World {
    let budget = LinkBudget::new(&Transceiver::TMOTE_SKY, exponent).expect("a valid exponent");
    let threshold_db = if exponent == 0.0 {
        budget.snr_db(1.0) - 5.0
    } else {
        budget.snr_db(range_m)
    };
    let radio = RadioLinks {
        budget,
        threshold_db,
        fade_margin_db: 0.0,
        attenuation_db: vec![walls_db; world.obstacles().len()],
    };
    world
        .clone()
        .with_radio(radio)
        .expect("one attenuation per obstacle")
}

/// The world's three models, by name.
fn models(sight: World) -> Vec<(&'static str, World)> {
    let b = sight.bounds();
    let half_diagonal = 0.5 * (b.max[0] - b.min[0]).hypot(b.max[1] - b.min[1]);
    vec![
        ("opaque", by_radio(&sight, 0.0, 1.0, f64::INFINITY)),
        ("walls", by_radio(&sight, 3.0, half_diagonal, 6.0)),
        ("sight", sight),
    ]
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rounds: usize = args.first().map_or(Ok(20), |a| a.parse())?;
    let only = args.get(1..3);
    let fig = {
        let path = format!("{}/../../scenarios/fig6_7.toml", env!("CARGO_MANIFEST_DIR"));
        Scenario::parse(&std::fs::read_to_string(path)?, Format::Toml)?.world()?
    };
    let corridors = Corridors {
        paths: 15,
        triangles: 28,
        base: 0.5,
        ..Corridors::default()
    }
    .generate(&mut ChaCha8Rng::seed_from_u64(3))?
    .world()?;
    println!(
        "| world | links | us per query | vs sight | moves stopped | links followed per query |"
    );
    println!("|---|---|---|---|---|---|");
    for (name, sight) in [("fig", fig), ("corridors", corridors)] {
        let runs: Vec<_> = models(sight)
            .into_iter()
            .filter(|(model, _)| only.is_none_or(|o| o[0] == name && o[1] == *model))
            .map(|(model, world)| {
                let moves = chained_moves(&world, MOVES, 2);
                (model, world, moves)
            })
            .collect();
        let mut detectors: Vec<_> = runs
            .iter()
            .map(|(_, w, _)| ExactDetector::new(w, Connectivity::General))
            .collect();
        let mut times = vec![Vec::new(); runs.len()];
        let mut stopped = vec![0; runs.len()];
        for _ in 0..rounds {
            for (k, (_, _, moves)) in runs.iter().enumerate() {
                let began = Instant::now();
                stopped[k] = moves
                    .iter()
                    .filter(|(x, y)| detectors[k].reach(x, y).outage.is_some())
                    .count();
                times[k].push(began.elapsed().as_secs_f64() / MOVES as f64);
            }
        }
        if rounds == 0 {
            continue;
        }
        let medians: Vec<f64> = times.into_iter().map(median).collect();
        let sight = runs.iter().position(|r| r.0 == "sight").map(|k| medians[k]);
        for (k, (model, _, _)) in runs.iter().enumerate() {
            let counts = detectors[k].counts();
            println!(
                "| {name} | {model} | {:.1} | {} | {} of {MOVES} | {:.1} |",
                medians[k] * 1e6,
                sight.map_or("-".into(), |s| format!("{:.2}", medians[k] / s)),
                stopped[k],
                counts.links as f64 / counts.queries as f64,
            );
        }
    }
    Ok(())
}
