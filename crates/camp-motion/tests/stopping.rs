//! Chapter 3 end to end: the analysis against the event-driven simulation, and the bound.

use camp_motion::stopping::{
    Case, DenseAnalysis, DenseField, FullyInformed, MonteCarlo, PartiallyInformed, Scenario,
    StopAndGo, Thresholds, TrackingWindow, Uninformed, run_path,
};
use camp_radio::Nakagami;
use camp_radio::units::{default_wavelength, from_db};
use camp_radio::utility::{Capacity, Throughput, Utility};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::Distribution;

/// The tracking bounds of Figs 3.10 and 3.11, in wavelengths.
const BOUNDS: [f64; 7] = [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0];

fn scenario(fading: Nakagami, bound: f64) -> Scenario {
    let wavelength = default_wavelength();
    Scenario::thesis(fading, wavelength, bound * wavelength)
}

/// For the sparse cases the analysis is exact, so it must agree with the simulation within 1 %
/// at every bound, with enough paths that the standard error is below 0.3 %.
fn check_sparse_cases(fading: Nakagami, utility: &(impl Utility + Sync), trials: usize) {
    let mc = MonteCarlo {
        trials,
        samples_per_trial: 2000,
        warmup: 100,
        seed: 3,
    };
    for bound in BOUNDS {
        let s = scenario(fading, bound);
        for case in [Case::Uninformed, Case::PartialSparse, Case::FullSparse] {
            let analytic = s.analytic(case, utility).expect("valid scenario");
            let simulated = s.simulated(case, utility, &mc).expect("valid scenario");
            let e = simulated.utilities[0];
            assert!(
                e.stderr < 0.003 * e.mean,
                "{case} at {bound} lambda: standard error {e:?}"
            );
            assert!(
                (e.mean / analytic - 1.0).abs() < 0.01,
                "{case} at {bound} lambda: analytic {analytic}, simulated {e:?}"
            );
            assert!(simulated.max_abs_delta_m <= s.delta_max * (1.0 + 1e-12));
        }
    }
}

#[test]
fn sparse_analysis_matches_simulation_for_capacity() {
    let fading = Nakagami::rayleigh(1.0).unwrap();
    check_sparse_cases(fading, &Capacity::normalized(&fading), 200);
}

#[test]
fn sparse_analysis_matches_simulation_for_throughput() {
    // Omega = 3 dB with the BER convention that matches the thesis' 0.11 packets/s (kappa = 2).
    let fading = Nakagami::rayleigh(from_db(3.0)).unwrap();
    check_sparse_cases(fading, &Throughput::new(1.0, 65, 2.0).unwrap(), 600);
}

/// Over the exponentially correlated chain the analysis of 2B, and the exact analysis of 1B,
/// must agree with the simulation within 1 %, with standard errors below 0.3 %; the thesis'
/// own 1B formula overestimates it (reported in docs/stopping.md).
#[test]
fn dense_analysis_is_exact_for_the_markov_chain() {
    let fading = Nakagami::rayleigh(1.0).unwrap();
    let capacity = Capacity::normalized(&fading);
    let mc = MonteCarlo {
        trials: 300,
        samples_per_trial: 2000,
        warmup: 300,
        seed: 5,
    };
    for bound in [0.5, 2.0] {
        let mut s = scenario(fading, bound);
        s.dense_field = DenseField::MarkovChain;
        let thesis_1b = s.analytic(Case::PartialDense, &capacity).unwrap();
        s.dense_analysis = DenseAnalysis::ExactChain;
        for case in [Case::PartialDense, Case::FullDense] {
            let analytic = s.analytic(case, &capacity).unwrap();
            let e = s.simulated(case, &capacity, &mc).unwrap().utilities[0];
            assert!(e.stderr < 0.003 * e.mean, "{case} at {bound} lambda: {e:?}");
            assert!(
                (e.mean / analytic - 1.0).abs() < 0.01,
                "{case} at {bound} lambda: {analytic} vs {e:?}"
            );
            if case == Case::PartialDense {
                assert!(
                    thesis_1b > analytic * 1.02,
                    "the pairwise chain overestimates: {thesis_1b} vs {analytic}"
                );
            }
        }
    }
}

#[test]
fn the_thesis_claims_hold() {
    let fading = Nakagami::rayleigh(1.0).unwrap();
    let capacity = Capacity::normalized(&fading);
    // Capacity about doubles at 4 lambda with only the distribution known (L766).
    let at_4 = scenario(fading, 4.0)
        .analytic(Case::PartialSparse, &capacity)
        .unwrap();
    assert!((1.9..2.2).contains(&at_4), "case 1A at 4 lambda: {at_4}");
    // Throughput at 3 dB: 0.11 packets/s nominal (kappa = 2), five times or more at 4 lambda,
    // and case 1B above case 2A (L770-774).
    let fading = Nakagami::rayleigh(from_db(3.0)).unwrap();
    let throughput = Throughput::new(1.0, 65, 2.0).unwrap();
    let s = scenario(fading, 4.0);
    let nominal = s.analytic(Case::Uninformed, &throughput).unwrap();
    assert!(
        (nominal - 0.11).abs() < 0.01,
        "nominal throughput {nominal}"
    );
    let partial = s.analytic(Case::PartialSparse, &throughput).unwrap();
    assert!(
        partial > 5.0 * nominal,
        "case 1A at 4 lambda: {partial} vs {nominal}"
    );
    let dense = s.analytic(Case::PartialDense, &throughput).unwrap();
    let full = s.analytic(Case::FullSparse, &throughput).unwrap();
    assert!(dense > full, "case 1B {dense} vs case 2A {full}");
}

#[test]
fn simulations_refuse_what_they_cannot_average() {
    let fading = Nakagami::rayleigh(1.0).unwrap();
    let capacity = Capacity::normalized(&fading);
    let s = scenario(fading, 4.0);
    let short = MonteCarlo {
        trials: 10,
        samples_per_trial: 500,
        warmup: 400,
        seed: 1,
    };
    let err = s
        .simulated(Case::PartialDense, &capacity, &short)
        .unwrap_err();
    assert!(err.to_string().contains("samples_per_trial = 500"), "{err}");
    let single = MonteCarlo {
        trials: 1,
        samples_per_trial: 3000,
        warmup: 100,
        seed: 1,
    };
    assert!(s.simulated(Case::Uninformed, &capacity, &single).is_err());
    // Sparse cases never build the correlated chain, so its limits (m <= 20) do not apply.
    let static_fading = Nakagami::new(30.0, 1.0).unwrap();
    let ok = MonteCarlo {
        trials: 4,
        samples_per_trial: 600,
        warmup: 50,
        seed: 1,
    };
    assert!(
        scenario(static_fading, 1.0)
            .simulated(Case::PartialSparse, &capacity, &ok)
            .is_ok()
    );
    // Dense samples so close that they are nearly identical are refused, not ground through.
    let mut tight = scenario(fading, 1.0);
    tight.dense_spacing = default_wavelength() / 500.0;
    assert!(tight.thresholds(Case::PartialDense, &capacity).is_err());
}

/// A dense horizon of 10 000 (41.6 m at lambda/12) took minutes to analyse; 8 lambda (240) is
/// the most the dense cases take, while the sparse ones go on to `MAX_HORIZON`.
#[test]
fn dense_horizons_beyond_their_limit_are_refused() {
    use camp_motion::stopping::MAX_DENSE_HORIZON;
    let fading = Nakagami::rayleigh(1.0).unwrap();
    let at_limit = scenario(fading, 8.0);
    for case in [Case::PartialDense, Case::FullDense] {
        assert_eq!(at_limit.window(case).unwrap().n_max(), MAX_DENSE_HORIZON);
        let err = scenario(fading, 8.1).window(case).unwrap_err();
        assert!(err.to_string().contains("at most 240"), "{err}");
    }
    assert!(scenario(fading, 100.0).window(Case::PartialSparse).is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Whatever the window, speeds, fading and strategy, the robot never leaves its window.
    #[test]
    fn the_tracking_bound_always_holds(
        spacing in 0.005f64..0.2,
        bound_over_spacing in 0.5f64..30.0,
        ratio in 0.02f64..0.95,
        m in 0.5f64..4.0,
        omega_db in -10.0f64..20.0,
        strategy in 0usize..3,
        seed in any::<u64>(),
    ) {
        let window = TrackingWindow::new(spacing, bound_over_spacing * spacing, ratio, 1.0).unwrap();
        let fading = Nakagami::new(m, from_db(omega_db)).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let samples: Vec<f64> = (0..400 + window.n_max()).map(|_| fading.sample(&mut rng)).collect();
        let capacity = Capacity::new(1.0).unwrap();
        let utilities: [&dyn Utility; 1] = [&capacity];
        let outcome = match strategy {
            0 => run_path(&mut StopAndGo::new(window, Uninformed::new(spacing)), &samples, &utilities, 0, false, None),
            1 => {
                let t = Thresholds::independent(&capacity, &fading, window.n_max());
                run_path(&mut StopAndGo::new(window, PartiallyInformed::new(t)), &samples, &utilities, 0, false, None)
            }
            _ => run_path(&mut StopAndGo::new(window, FullyInformed), &samples, &utilities, 0, true, None),
        };
        prop_assert!(outcome.max_abs_delta_m <= window.delta_max() * (1.0 + 1e-12));
    }
}

/// The online strategy of the experiments (L856-862) estimates the distribution from the
/// samples it drives over: on a stationary channel it does about as well as knowing the
/// distribution, and when path loss moves the mean it beats thresholds fixed in advance.
#[test]
fn online_thresholds_learn_and_follow_the_channel() {
    use camp_motion::stopping::{Online, monte_carlo};
    let lambda = default_wavelength();
    let window = TrackingWindow::new(lambda / 2.0, 2.0 * lambda, 0.2, 1.0).unwrap();
    let throughput = Throughput::new(1.0, 65, 2.0).unwrap();
    let utilities: [&(dyn Utility + Sync); 1] = [&throughput];
    let mc = MonteCarlo {
        trials: 150,
        samples_per_trial: 3000,
        warmup: 300,
        seed: 8,
    };
    let online = || {
        StopAndGo::new(
            window,
            Online::new(throughput, window.spacing(), window.n_max(), 300, 50, 25),
        )
    };

    // Stationary: 3 dB Rayleigh fading everywhere.
    let stationary = Nakagami::rayleigh(from_db(3.0)).unwrap();
    let known = Thresholds::independent(&throughput, &stationary, window.n_max());
    let draw =
        |rng: &mut ChaCha8Rng, n: usize| (0..n).map(|_| stationary.sample(rng)).collect::<Vec<_>>();
    let informed = monte_carlo(
        || StopAndGo::new(window, PartiallyInformed::new(known.clone())),
        draw,
        &utilities,
        false,
        &mc,
    );
    let learned = monte_carlo(online, draw, &utilities, false, &mc);
    let (a, b) = (informed.utilities[0].mean, learned.utilities[0].mean);
    assert!(
        (b / a - 1.0).abs() < 0.02,
        "known distribution {a}, learned {b}"
    );

    // Path loss: the mean SNR falls from 13 dB to -7 dB along the path (3 dB on average).
    let drifting = |rng: &mut ChaCha8Rng, n: usize| {
        (0..n)
            .map(|i| {
                Nakagami::rayleigh(from_db(13.0 - 20.0 * i as f64 / n as f64))
                    .unwrap()
                    .sample(rng)
            })
            .collect::<Vec<_>>()
    };
    let fixed = monte_carlo(
        || StopAndGo::new(window, PartiallyInformed::new(known.clone())),
        drifting,
        &utilities,
        false,
        &mc,
    );
    let followed = monte_carlo(online, drifting, &utilities, false, &mc);
    let (fixed, followed) = (fixed.utilities[0], followed.utilities[0]);
    assert!(
        followed.mean > fixed.mean + 4.0 * (fixed.stderr + followed.stderr),
        "fixed {fixed:?}, online {followed:?}"
    );
}
