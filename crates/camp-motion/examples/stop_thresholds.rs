//! Stop thresholds of chapter 3: a robot that may lag its reference by up to 0.5 m, sampling a
//! Rayleigh channel every half wavelength, stops at a sample when its SNR beats the threshold
//! for the samples it has left. The more it has left, the pickier it is; the expected capacity
//! of each case of channel knowledge follows (Table 3.1).
//!
//! `cargo run --release -p camp-motion --example stop_thresholds`

#![allow(clippy::print_stdout)] // an example shows its results

use camp_motion::stopping::{Case, Scenario};
use camp_radio::Nakagami;
use camp_radio::units::to_db;
use camp_radio::utility::Capacity;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // 2.4 GHz (lambda = 0.125 m), mean SNR 10 dB, bound Delta_max = 0.5 m.
    let scenario = Scenario::thesis(Nakagami::rayleigh(10.0)?, 0.125, 0.5);
    let capacity = Capacity::new(1.0)?; // bit/s per Hz
    let thresholds = scenario
        .thresholds(Case::PartialSparse, &capacity)?
        .ok_or("case 1A has thresholds")?;
    println!("case 1A: stop when the SNR beats the threshold for the samples left");
    for n in [1, 2, 4, 8, thresholds.n_max() - 1] {
        println!("  {n:2} left: {:5.2} dB", to_db(thresholds.get(n)));
    }
    for case in Case::ALL {
        println!(
            "case {case:>2}: expected capacity {:.3} bit/s/Hz",
            scenario.analytic(case, &capacity)?
        );
    }
    Ok(())
}
