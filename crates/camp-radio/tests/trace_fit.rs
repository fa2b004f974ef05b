//! Fitting simulated traces recovers the fading they were drawn from (the Table 3.3 method).

use camp_radio::Nakagami;
use camp_radio::field::{Composite, Field, IidField, NakagamiField, Shadowing, ZhengXiao};
use camp_radio::link::{LinkBudget, Transceiver};
use camp_radio::trace::{FitOptions, RssTrace, Simulation};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const LAMBDA: f64 = 0.125;
/// 23 000 samples lambda/12 apart, as many as each of the thesis' histograms (L824).
const SAMPLES: usize = 23_000;

fn simulation(stops: usize, noise_db: f64) -> Simulation {
    let spacing = LAMBDA / 12.0;
    Simulation {
        length_m: (SAMPLES - 1) as f64 * spacing,
        spacing_m: spacing,
        speed_m_s: 0.125,
        noise_floor_dbm: -96.0,
        measurement_noise_db: noise_db,
        stops,
        stop_samples: 2000,
        detection_threshold_dbm: None,
    }
}

/// Path loss with exponent 3 from 5 m to 245 m away: the mean SNR falls by 50 dB.
fn with_path_loss<F: Field<f64>>(fading: F) -> Composite<f64, F> {
    let mut budget = LinkBudget::new(&Transceiver::TMOTE_SKY, 3.0).expect("3 is a valid exponent");
    budget.tx_power_dbm += 60.0 - budget.snr_db(5.0);
    Composite::new(budget, -5.0, Shadowing::none(), fading)
}

#[test]
fn independent_nakagami_trace_fits_back_with_and_without_a_path_loss_trend() {
    let truth = Nakagami::new(1.5, 1.0).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let fading = IidField::draw(truth, LAMBDA / 12.0, &mut rng).unwrap();
    let flat = RssTrace::simulate(&fading, &simulation(0, 0.0), &mut rng).unwrap();
    let trend = RssTrace::simulate(&with_path_loss(fading), &simulation(0, 0.0), &mut rng).unwrap();
    for (name, trace) in [("flat", flat), ("path loss", trend)] {
        let fit = trace.fit(&FitOptions::default()).unwrap();
        assert_eq!(fit.samples, SAMPLES);
        assert!((fit.m / 1.5 - 1.0).abs() < 0.05, "{name}: m = {}", fit.m);
        assert!(fit.ks_distance < 0.015, "{name}: D = {}", fit.ks_distance);
    }
}

#[test]
fn standing_still_measures_the_measurement_noise() {
    // Static fading: standing still, only 0.5 dB of measurement noise varies the RSS, which
    // as a lognormal factor has m = 1 / (exp(s^2) - 1) = 75.0 with s = 0.5 ln(10) / 10.
    let s = 0.5 * std::f64::consts::LN_10 / 10.0;
    let expected = 1.0 / (s * s).exp_m1();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let fading = IidField::draw(Nakagami::new(1.5, 1.0).unwrap(), LAMBDA / 12.0, &mut rng).unwrap();
    let trace = RssTrace::simulate(&with_path_loss(fading), &simulation(5, 0.5), &mut rng).unwrap();
    let fit = trace.fit(&FitOptions::default()).unwrap();
    assert_eq!(fit.stops.len(), 5);
    // Each stop's m has a standard error of ~sqrt(2 / 2000) = 3 % (the variance estimate's).
    for stop in &fit.stops {
        assert_eq!(stop.samples, 2000);
        assert!(
            (stop.m / expected - 1.0).abs() < 0.13,
            "stop m = {} vs {expected}",
            stop.m
        );
    }
    let total = fit.m_total.unwrap();
    assert!(
        (total / expected - 1.0).abs() < 0.06,
        "m_total = {total} vs {expected}"
    );
    // Noise while driving barely changes the fading's fit.
    assert!((fit.m / 1.5 - 1.0).abs() < 0.06, "m = {}", fit.m);
}

#[test]
fn a_one_metre_window_removes_part_of_correlated_fading() {
    // Spatially correlated fading decorrelates over ~lambda/2, so a 1 m window averages only
    // ~16 independent looks and its mean follows the fading: m comes out too high. A window
    // long against the correlation (with no trend to remove) recovers m.
    let truth = Nakagami::new(1.5, 1.0).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let field = NakagamiField::new(
        ZhengXiao::draw(1.0, LAMBDA, 100, &mut rng).unwrap(),
        1.0,
        truth,
    )
    .unwrap();
    let trace = RssTrace::simulate(&field, &simulation(0, 0.0), &mut rng).unwrap();
    let short = trace
        .fit(&FitOptions {
            window_m: 1.0,
            ..FitOptions::default()
        })
        .unwrap();
    let long = trace
        .fit(&FitOptions {
            window_m: 100.0,
            ..FitOptions::default()
        })
        .unwrap();
    assert!(short.m > 1.5 * 1.03, "1 m window: m = {}", short.m);
    assert!(
        (long.m / 1.5 - 1.0).abs() < 0.05,
        "100 m window: m = {}",
        long.m
    );
}
