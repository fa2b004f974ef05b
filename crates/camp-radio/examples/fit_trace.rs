//! Fitting a trace as in Table 3.3: simulate an RSS trace over Nakagami fading (m = 1.5) with
//! half a decibel of measurement noise, write it as CSV, read it back, and fit it: the
//! fading's m comes back from the driving samples, the noise from where the robot stood still.
//!
//! `cargo run --release -p camp-radio --example fit_trace`

#![allow(clippy::print_stdout)] // an example shows its results

use camp_radio::Nakagami;
use camp_radio::field::IidField;
use camp_radio::trace::{FitOptions, RssTrace, Simulation};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spacing = 0.125 / 12.0; // lambda / 12 at 2.4 GHz
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let fading = IidField::draw(Nakagami::new(1.5, 1.0)?, spacing, &mut rng)?;
    let simulation = Simulation {
        length_m: 20_000.0 * spacing,
        spacing_m: spacing,
        speed_m_s: 0.125,
        noise_floor_dbm: -96.0,
        measurement_noise_db: 0.5,
        stops: 4,
        stop_samples: 1000,
        detection_threshold_dbm: None,
    };
    let trace = RssTrace::simulate(&fading, &simulation, &mut rng)?;
    let mut csv = Vec::new();
    trace.write_csv(&mut csv)?;
    let fit = RssTrace::from_reader(csv.as_slice(), "simulated")?.fit(&FitOptions::default())?;
    println!(
        "driving: m = {:.3} from {} samples (KS distance {:.4}, 1 % critical {:.4})",
        fit.m, fit.samples, fit.ks_distance, fit.ks_critical_1_percent
    );
    if let Some(m) = fit.m_total {
        println!(
            "standing still: m = {m:.1} ({} stops; 0.5 dB of noise alone is m = 75)",
            fit.stops.len()
        );
    }
    Ok(())
}
