//! Chapter 4's stop-length policies: the threshold policy, the quantized optimum (Clarabel) and
//! the exact optimum its KKT conditions give.

use camp_motion::timed::{
    AffinePolicy, OptimalPolicy, StopBudget, ThresholdPolicy, driving_utility,
};
use camp_radio::Nakagami;
use camp_radio::units::from_db;
use camp_radio::utility::Throughput;

fn budget() -> StopBudget {
    StopBudget::new(5.0, 75.0).expect("a valid budget")
}

#[test]
fn the_threshold_policy_has_exactly_its_mean_and_variance() {
    for m in [1.0, 1.5] {
        for omega_db in [0.0, 3.0, 10.0] {
            let fading = Nakagami::new(m, from_db(omega_db)).unwrap();
            let policy = ThresholdPolicy::new(&budget(), &fading);
            assert!(
                (policy.alpha - 4.0).abs() < 1e-15,
                "alpha = sigma^2 / tau_d^2 + 1 = 4"
            );
            if m == 1.0 {
                assert!((policy.threshold / (fading.omega() * 4f64.ln()) - 1.0).abs() < 1e-12);
            }
            let p = policy.performance(&Throughput::default(), &fading);
            assert!((p.mean_stop_s - 5.0).abs() < 1e-12, "{p:?}");
            assert!((p.stop_variance_s2 - 75.0).abs() < 1e-10, "{p:?}");
        }
    }
}

#[test]
fn the_quantized_optimum_is_feasible_optimal_and_confirmed() {
    for (packet_bytes, kappa) in [(65, 1.0), (65, 4.0), (21, 1.0)] {
        let throughput = Throughput::new(64.0, packet_bytes, kappa).unwrap();
        for omega_db in [0.0, 3.0, 6.0, 10.0] {
            let fading = Nakagami::rayleigh(from_db(omega_db)).unwrap();
            let driving = driving_utility(&throughput, &fading);
            let optimal = OptimalPolicy::solve(&throughput, &fading, &budget()).unwrap();
            let p = optimal.performance(driving);
            let label = format!("Np {packet_bytes}, kappa {kappa}, {omega_db} dB");
            // Constraints to 1e-6.
            assert!((p.mean_stop_s - 5.0).abs() < 1e-6, "{label}: {p:?}");
            assert!(p.stop_variance_s2 <= 75.0 + 1e-6, "{label}: {p:?}");
            assert!(optimal.stops.iter().all(|&t| t >= 0.0));
            // A second method on the same bins: the KKT solution tau = max(0, tau_d + c (u - nu)).
            let affine = AffinePolicy::on_bins(&optimal.bins, &budget());
            let stops: Vec<f64> = optimal
                .bins
                .utility
                .iter()
                .map(|&u| (5.0 + affine.slope * (u - affine.level)).max(0.0))
                .collect();
            let second = optimal.bins.performance(&stops, driving, 5.0);
            // Clarabel's interior point ends a few 1e-6 (relative) short of it, in the tail bins
            // whose probability is below 1e-8, where the problem is ill-conditioned.
            assert!(
                second.average >= p.average * (1.0 - 1e-9),
                "{label}: the KKT solution is optimal"
            );
            assert!(
                (second.average - p.average) <= 1e-4 * p.average,
                "{label}: {second:?} vs {p:?}"
            );
            // The exact (continuous) optimum bounds both from above, and the threshold policy,
            // feasible for it, from below.
            let (_, exact) = AffinePolicy::continuous(&throughput, &fading, &budget());
            let threshold =
                ThresholdPolicy::new(&budget(), &fading).performance(&throughput, &fading);
            assert!(
                (exact.mean_stop_s - 5.0).abs() < 1e-6 && exact.stop_variance_s2 <= 75.0 + 1e-6,
                "{label}: {exact:?}"
            );
            assert!(
                exact.average >= threshold.average * (1.0 - 1e-6),
                "{label}: exact {exact:?} vs threshold {threshold:?}"
            );
            assert!(
                exact.average >= p.average * (1.0 - 1e-3),
                "{label}: exact {exact:?} vs quantized {p:?}"
            );
        }
    }
}

/// The optimum never loses to the threshold policy. The exact optimum cannot, since the
/// threshold policy is feasible for it. The 1 dB quantized optimum can, by a hair: a threshold
/// inside a bin is not a policy of the quantized problem (at 12 dB it is 1.4e-5 below).
#[test]
fn the_optimum_never_loses_to_the_threshold_policy() {
    // Fig 4.3's range, where at low SNR the optimum stands very long at rare good samples.
    let throughput = Throughput::default();
    for omega_db in [-2.0, 0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0] {
        let fading = Nakagami::rayleigh(from_db(omega_db)).unwrap();
        let driving = driving_utility(&throughput, &fading);
        let quantized = OptimalPolicy::solve(&throughput, &fading, &budget())
            .unwrap()
            .performance(driving);
        let (_, exact) = AffinePolicy::continuous(&throughput, &fading, &budget());
        let threshold = ThresholdPolicy::new(&budget(), &fading).performance(&throughput, &fading);
        assert!(
            exact.average >= threshold.average * (1.0 - 1e-6),
            "{omega_db} dB: {exact:?} vs {threshold:?}"
        );
        assert!(
            quantized.average >= threshold.average * (1.0 - 1e-4),
            "{omega_db} dB: {quantized:?} vs {threshold:?}"
        );
    }
}

#[test]
fn the_table_4_1_open_loop_row_follows_from_4_2() {
    // With the BER convention that matches Table 4.1 (kappa = 4): 150 / 100 / 40 / 13 %.
    let throughput = Throughput::new(64.0, 65, 4.0).unwrap();
    for (omega_db, thesis) in [(0.0, 150.0), (3.0, 100.0), (6.0, 40.0), (10.0, 13.0)] {
        let fading = Nakagami::rayleigh(from_db(omega_db)).unwrap();
        let p = ThresholdPolicy::new(&budget(), &fading).performance(&throughput, &fading);
        let improvement = (p.average / driving_utility(&throughput, &fading) - 1.0) * 100.0;
        assert!(
            (improvement - thesis).abs() < 2.0,
            "{omega_db} dB: {improvement:.1} % vs {thesis} %"
        );
    }
}

#[test]
fn bad_budgets_are_refused() {
    assert!(StopBudget::new(5.0, 0.0).is_err());
    assert!(StopBudget::new(0.0, 75.0).is_err());
    assert!(StopBudget::new(5.0, f64::NAN).is_err());
    // alpha = sigma^2 / tau_d^2 + 1 must be finite and above 1 (it made NaN thresholds).
    assert!(StopBudget::new(1e-308, 75.0).is_err());
    assert!(StopBudget::new(5.0, 1e-308).is_err());
}

fn closed_loop(a: f64) -> camp_motion::timed::ClosedLoop {
    use camp_motion::timed::{ClosedLoop, TrackingLoop};
    ClosedLoop {
        budget: budget(),
        tracking: TrackingLoop::new(5.0, 0.1, 0.2, 4.0, a).expect("the thesis' loop"),
        estimator_window: 100,
        estimator_spacing: camp_radio::units::default_wavelength() / 2.0,
        detection_snr: None,
        initial_offset_db: 0.0,
    }
}

/// Table 4.1's trade-off: a faster loop (smaller a) tracks tighter and gains less; the table's
/// open-loop row is (4.2)'s.
#[test]
fn table_4_1_trades_tracking_for_throughput() {
    use camp_motion::timed::Table;
    let throughput = Throughput::new(64.0, 65, 4.0).unwrap();
    let channels = [0.0, 3.0]
        .map(|db| (db, Nakagami::rayleigh(from_db(db)).unwrap(), throughput))
        .to_vec();
    let table = Table {
        budget: budget(),
        loops: [0.99, 0.95, 0.9, 0.8, 0.5].map(closed_loop).to_vec(),
        channels: channels.clone(),
        distance_m: 5000.0,
        seed: 1,
    };
    let samples = table.samples();
    assert_eq!(
        samples,
        2.0 * table.loops.iter().map(|l| l.samples(5000.0)).sum::<f64>()
    );
    let result = table.run().unwrap();
    for pair in result.rows.windows(2) {
        let (slow, fast) = (&pair[0], &pair[1]);
        assert!(
            fast.rms_position_error_m < slow.rms_position_error_m,
            "a = {}: RMS {} after {}",
            fast.a,
            fast.rms_position_error_m,
            slow.rms_position_error_m
        );
        for column in ["0", "3"] {
            let (gain, before) = (
                fast.improvement_percent[column],
                slow.improvement_percent[column],
            );
            assert!(
                gain < before,
                "a = {}, {column} dB: {gain} after {before}",
                fast.a
            );
        }
    }
    for (db, fading, utility) in &channels {
        let p = ThresholdPolicy::new(&budget(), fading).performance(utility, fading);
        let gain = (p.average / driving_utility(utility, fading) - 1.0) * 100.0;
        assert_eq!(result.open_loop_improvement_percent[&format!("{db}")], gain);
    }
}

/// Fig 4.13: from 30 m behind the robot catches up no faster than v_d - v_ref and settles.
#[test]
fn step_responses_rise_at_most_at_v_d_minus_v_ref_and_settle() {
    use camp_radio::field::IidField;
    use rand::SeedableRng;
    let throughput = Throughput::new(64.0, 65, 4.0).unwrap();
    let lambda = camp_radio::units::default_wavelength();
    let fast = StopBudget::new(3.0, 75.0 * 9.0 / 25.0).unwrap(); // tau_d = 3 s, alpha = 4
    for a in [0.9, 0.95, 0.99] {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let field = IidField::draw(
            Nakagami::rayleigh(from_db(3.0)).unwrap(),
            lambda / 2.0,
            &mut rng,
        )
        .unwrap();
        let mut cl = closed_loop(a);
        cl.budget = fast;
        cl.tracking = camp_motion::timed::TrackingLoop::new(3.0, 0.1, 0.2, 4.0, a).unwrap();
        let run = cl
            .run(&field, &throughput, 600.0, -30.0, true, &mut rng)
            .unwrap();
        for w in run.trace.windows(2) {
            let slope = (w[1].delta_m - w[0].delta_m) / (w[1].time_s - w[0].time_s);
            assert!(slope <= 0.1 + 1e-9, "a = {a}: rising at {slope} m/s");
        }
        // After the first 2000 s the robot stays within a few metres of its reference.
        let late: Vec<f64> = run
            .trace
            .iter()
            .filter(|c| c.time_s > 2000.0)
            .map(|c| c.delta_m.abs())
            .collect();
        assert!(
            !late.is_empty() && late.iter().all(|&d| d < 15.0),
            "a = {a}: {:?}",
            late.iter().fold(0.0_f64, |m, &d| m.max(d))
        );
    }
}

/// Over a correlated field with path loss and shadowing the estimator tracks the local mean,
/// and near the receiver's limit the lost-packet replacement keeps the loop closed.
#[test]
fn the_loop_follows_shadowing_and_survives_packet_loss() {
    use camp_radio::field::{Composite, NakagamiField, Shadowing, ZhengXiao};
    use camp_radio::link::{LinkBudget, Transceiver};
    use rand::SeedableRng;
    let lambda = camp_radio::units::default_wavelength();
    let throughput = Throughput::new(64.0, 65, 4.0).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let fading = NakagamiField::new(
        ZhengXiao::draw(1.0, lambda, 100, &mut rng).unwrap(),
        1.0,
        Nakagami::rayleigh(1.0).unwrap(),
    )
    .unwrap();
    // No path loss, 6 dB of shadowing decorrelating over 5 m, mean SNR 3 dB.
    let mut link = LinkBudget::new(&Transceiver::TMOTE_SKY, 0.0).unwrap();
    link.tx_power_dbm += 3.0 - link.snr_db(1.0);
    let field = Composite::new(
        link,
        -1.0,
        Shadowing::draw(6.0, 5.0, &mut rng).unwrap(),
        fading,
    );
    let free = closed_loop(0.9)
        .run(&field, &throughput, 2000.0, 0.0, false, &mut rng)
        .unwrap();
    assert!(
        free.average_utility > 1.2 * free.driving_utility,
        "{free:?}"
    );
    assert!(free.rms_position_error_m < 5.0, "{free:?}");
    // Packets below 0 dB are lost: the robot still gains and still tracks.
    let mut lossy = closed_loop(0.9);
    lossy.detection_snr = Some(1.0);
    lossy.initial_offset_db = -2.0;
    let run = lossy
        .run(&field, &throughput, 2000.0, 0.0, true, &mut rng)
        .unwrap();
    assert!(run.average_utility > run.driving_utility, "{run:?}");
    assert!(
        run.rms_position_error_m < 5.0,
        "{}",
        run.rms_position_error_m
    );
    assert!(run.trace[0].offset_db == -2.0);
    // A window of no samples is refused.
    let mut empty = closed_loop(0.9);
    empty.estimator_window = 0;
    assert!(
        empty
            .run(&field, &throughput, 10.0, 0.0, false, &mut rng)
            .is_err()
    );
}

/// A drive of 5e6 m per cycle (v_d = 1e6 m/s) sampled 80 million times ran for minutes; a
/// start of 1e308 m left the loop at once with no cycle, and 1e16 m would never have moved.
#[test]
fn runs_that_would_not_end_or_take_forever_are_refused() {
    use camp_motion::timed::{MAX_RUN_SAMPLES, TrackingLoop};
    use camp_radio::field::IidField;
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let field = IidField::draw(Nakagami::rayleigh(1.0).unwrap(), 0.0625, &mut rng).unwrap();
    let throughput = Throughput::default();
    let mut fast = closed_loop(0.9);
    fast.tracking = TrackingLoop::new(5.0, 0.1, 1e6, 4.0, 0.9).unwrap();
    let err = fast
        .run(&field, &throughput, 5000.0, 0.0, false, &mut rng)
        .unwrap_err();
    assert!(err.to_string().contains("field samples"), "{err}");
    let ok = closed_loop(0.9);
    for (distance, start) in [
        (300.0, 1e308),
        (300.0, 1e16),
        (1e-308, -30.0),
        (f64::NAN, 0.0),
    ] {
        assert!(
            ok.run(&field, &throughput, distance, start, false, &mut rng)
                .is_err(),
            "distance {distance}, start {start}"
        );
    }
    // Each decision averages the estimator's window: a million samples ran for minutes.
    let mut wide = closed_loop(0.9);
    wide.estimator_window = camp_motion::timed::MAX_ESTIMATOR_WINDOW + 1;
    assert!(
        wide.run(&field, &throughput, 300.0, 0.0, false, &mut rng)
            .is_err()
    );
    // The limit admits Table 4.1's runs with room to spare.
    assert!(ok.samples(5000.0) < MAX_RUN_SAMPLES / 10.0);
    assert!(
        ok.run(&field, &throughput, 5000.0, 0.0, false, &mut rng)
            .is_ok()
    );
    let run = ok
        .run(&field, &throughput, 300.0, -1e6, true, &mut rng)
        .unwrap();
    assert!(!run.trace.is_empty());
}
