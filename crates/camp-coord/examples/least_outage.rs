//! Least-outage plans on random corridors (parallel paths, triangles of 90 % of the spacing)
//! that no connected plan crosses: the exact search's optimum and time, and how soon the
//! anytime roadmap search comes within 10 % of it, as a Markdown table (docs/coord.md); the
//! instances it misses go to stderr.
//!
//! `cargo run --release -p camp-coord --example least_outage -- [SECONDS] [TRIALS]`
//! (defaults: 10 s per anytime run, 8 instances per team size).

#![allow(clippy::print_stdout)] // an example shows its results

use std::time::Duration;

use camp_coord::cells;
use camp_coord::connectivity::Connectivity;
use camp_coord::experiment::Generator;
use camp_coord::rrt::{AnytimeSettings, least_outage};
use camp_coord::scenario::Corridors;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = args.next().map_or(Ok(10.0), |a| a.parse())?;
    let trials: u64 = args.next().map_or(Ok(8), |a| a.parse())?;
    println!(
        "| robots | instances (disconnected) | exact: median time | exact: median longest \
         outage | anytime: within 10 % in {seconds} s | anytime: median time to 10 % | anytime: median \
         ratio at {seconds} s |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (paths, triangles) in [(2, 2), (3, 6), (4, 8), (5, 10)] {
        let generator = Generator::corridors(Corridors {
            paths,
            triangles,
            length_m: 8.0,
            base: 0.9,
            ..Corridors::default()
        })?;
        let (mut exact_s, mut longest, mut reached, mut ratio) = (vec![], vec![], vec![], vec![]);
        let mut disconnected = 0;
        for seed in 0..trials {
            let world = generator.world(seed, 0)?;
            let speeds: Vec<f64> = (0..paths).map(|r| 1.0 + 0.5 * r as f64).collect();
            let exact = cells::least_outage(&world, &speeds, &cells::Settings::default())?;
            exact_s.push(exact.stats.seconds);
            if exact.longest_s <= 0.0 {
                continue;
            }
            disconnected += 1;
            longest.push(exact.longest_s);
            let settings = AnytimeSettings {
                time_limit: Some(Duration::from_secs_f64(seconds)),
                seed,
                ..AnytimeSettings::default()
            };
            let outcome = least_outage(&world, Connectivity::Local, &speeds, &settings);
            match outcome
                .improvements
                .iter()
                .find(|i| i.cost.longest_s <= 1.1 * exact.longest_s)
            {
                Some(i) => reached.push(i.seconds),
                None => eprintln!(
                    "missed: {paths} robots, seed {seed}: {:.3} s against the optimum's {:.3} s",
                    outcome.cost.map_or(f64::INFINITY, |c| c.longest_s),
                    exact.longest_s
                ),
            }
            if let Some(cost) = outcome.cost {
                ratio.push(cost.longest_s / exact.longest_s);
            }
        }
        println!(
            "| {paths} | {trials} ({disconnected}) | {:.1} ms | {:.3} s | {}/{disconnected} | {:.2} s | {:.3} |",
            1e3 * median(exact_s),
            median(longest),
            reached.len(),
            median(reached),
            median(ratio)
        );
    }
    Ok(())
}
