//! Chapter 5: relaxed dynamic programming, its controller and the closed loop.

use camp_motion::MotionError;
use camp_motion::hybrid::{
    BufferRobot, Candidate, Controller, Decision, HEALTH_RUN_S, Health, Impulse, Law, Matrix, Mode,
    Plant, Problem, Pruning, RecedingHorizon, Relaxation, RelaxedDp, Rule, Simulation, State,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The rates of Figs 5.4-5.5 (R_in - U_hat = -1, R_in - U_bar = 1) at v_ref = 1 m/s.
fn robot() -> BufferRobot {
    BufferRobot::thesis(1.0).expect("the thesis' robot")
}

fn relaxed_dp() -> RelaxedDp {
    RelaxedDp::new(
        Problem::thesis(robot()),
        Relaxation::symmetric(2.0).expect("alpha = 2"),
        Pruning::default(),
    )
    .expect("the thesis' settings")
}

/// States where the closed loop lives, with the constant 1 (quadratic forms are homogeneous,
/// so this slice stands for every ray with a non-zero last coordinate).
fn states(n: usize, seed: u64) -> Vec<State> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            State::from([
                rng.random_range(-3.0..3.0),
                rng.random_range(-1.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(-1.0..4.0),
                1.0,
            ])
        })
        .collect()
}

/// The exact k-step costs of all 2^k switching sequences, each with optimal inputs.
fn all_sequences(problem: &Problem, k: usize) -> Vec<Matrix> {
    (0..k).fold(vec![Matrix::zeros()], |set, _| {
        set.iter()
            .flat_map(|p| Mode::BOTH.map(|m| problem.backup(p, m, 1.0).0))
            .collect()
    })
}

fn min_form(matrices: impl Iterator<Item = Matrix>, x: &State) -> f64 {
    matrices
        .map(|p| (x.transpose() * p * x)[(0, 0)])
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn pruning_keeps_the_value_function_within_the_relaxation_of_full_enumeration() {
    let dp = relaxed_dp();
    let k = 11;
    let exact = all_sequences(dp.problem(), k);
    assert_eq!(exact.len(), 1 << k);
    let pruned = dp.solve(k, |_, _| {}).candidates;
    assert!(pruned.len() < exact.len() / 50, "kept {}", pruned.len());
    let (lo, hi) = (dp.relaxation().lower(), dp.relaxation().upper());
    let mut ratios = (f64::INFINITY, f64::NEG_INFINITY);
    for x in states(3000, 1) {
        let v_star = min_form(exact.iter().copied(), &x);
        let v = min_form(pruned.iter().map(|c| c.p), &x);
        let r = v / v_star;
        ratios = (ratios.0.min(r), ratios.1.max(r));
        assert!(
            r >= lo * (1.0 - 1e-6) && r <= hi * (1.0 + 1e-6),
            "V_k / V*_k = {r} at {x:?}"
        );
    }
    // The bound is not vacuous: the kept matrices are alpha_lo-scaled costs of sequences, so
    // the ratio sits near alpha_lo where a kept sequence is optimal.
    assert!(ratios.0 < lo * 1.01, "ratios {ratios:?}");
}

#[test]
fn every_iteration_satisfies_the_relaxation_against_the_previous_one() {
    let dp = relaxed_dp();
    let mut tables: Vec<Vec<Candidate>> = Vec::new();
    dp.solve(30, |_, c| tables.push(c.to_vec()));
    let xs = states(500, 2);
    for k in [5, 15, 29] {
        let check = dp.check_step(&tables[k - 1], &tables[k], &xs);
        assert!(check.holds(), "iteration {}: {check:?}", k + 1);
    }
}

#[test]
fn the_number_of_matrices_stops_growing_far_below_two_to_the_k() {
    let sizes = relaxed_dp().solve(56, |_, _| {}).sizes;
    let n = |k: usize| sizes[k - 1] as f64;
    let peak = |a: usize, b: usize| (a..=b).map(n).fold(0.0, f64::max);
    // Growth: more than doubling from k = 36 to 46, then less than a fifth more to k = 56
    // (thesis Fig 5.2: N_k stops growing after about 50 iterations).
    assert!(n(46) > 2.0 * n(36), "{sizes:?}");
    assert!(peak(47, 56) < 1.2 * n(46), "{sizes:?}");
    assert!(n(56) < 1e3 && n(56) < 2f64.powi(56) * 1e-13);
}

/// The controller that ships after 40 iterations.
fn shipped() -> (Controller, Health) {
    let dp = relaxed_dp();
    let (tables, counts) = dp.tables(40, |_, _| {});
    assert_eq!((tables.len(), counts.len()), (40, 40));
    let (controller, health) = dp
        .ship(Rule::Lookahead, &tables)
        .expect("a simulation")
        .expect("a healthy iteration");
    // It is the latest healthy table: every later one fails the same check.
    for (i, table) in tables.iter().enumerate().skip(controller.iterations()) {
        let later = Controller::new(dp.problem().clone(), dp.relaxation(), i + 1, table.clone())
            .expect("a table of the search")
            .with_rule(Rule::Lookahead);
        assert!(
            !Health::assess(&later, HEALTH_RUN_S)
                .expect("a simulation")
                .healthy,
            "iteration {}",
            i + 1
        );
    }
    (controller, health)
}

fn plant(noise: f64, impulses: Vec<Impulse>) -> Plant {
    Plant {
        robot: robot(),
        stand_noise_std: noise,
        impulses,
    }
}

#[test]
fn the_limit_cycle_keeps_the_robot_on_its_reference_and_the_buffer_level() {
    let (controller, health) = shipped();
    assert!(health.healthy);
    let run = Simulation::default()
        .run(&controller, &plant(0.0, vec![]), [0.0; 4])
        .unwrap();
    let cycle = run.limit_cycle(20.0, 60.0).expect("a cycle");
    assert!(cycle.cycles >= 3, "{cycle:?}");
    // Delta oscillates around zero: its mean over whole cycles is small beside its swing.
    let settled: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.time_s >= 20.0)
        .map(|s| s.delta_m)
        .collect();
    let mean = settled.iter().sum::<f64>() / settled.len() as f64;
    let swing = settled.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - settled.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(mean.abs() < 0.15 * swing, "mean {mean}, swing {swing}");
    assert!(run.max_buffer() < 5.0 && run.longest_stop_s() < cycle.period_s);
}

#[test]
fn an_impulse_of_data_is_worked_off() {
    let (controller, _) = shipped();
    let quiet = Simulation::default()
        .run(&controller, &plant(0.0, vec![]), [0.0; 4])
        .unwrap();
    let hit = Simulation::default()
        .run(
            &controller,
            &plant(
                0.0,
                vec![Impulse {
                    time_s: 40.0,
                    data: 5.0,
                }],
            ),
            [0.0; 4],
        )
        .unwrap();
    let peak = |run: &camp_motion::hybrid::Trajectory, from: f64, to: f64| {
        run.samples
            .iter()
            .filter(|s| (from..to).contains(&s.time_s))
            .map(|s| s.buffer)
            .fold(0.0, f64::max)
    };
    let level = peak(&quiet, 30.0, 40.0);
    assert!(peak(&hit, 40.0, 41.0) >= 5.0, "the data arrived");
    // Within 15 s the buffer is back within 10 % of its undisturbed cycle.
    assert!(
        peak(&hit, 55.0, 60.0) < 1.1 * level,
        "{} vs {level}",
        peak(&hit, 55.0, 60.0)
    );
}

#[test]
fn noisy_stand_throughput_leaves_delta_and_the_buffer_bounded() {
    let (controller, _) = shipped();
    for seed in 1..=3 {
        let run = Simulation {
            duration_s: 300.0,
            seed,
            ..Simulation::default()
        }
        .run(&controller, &plant(2.0, vec![]), [0.0; 4])
        .unwrap();
        let late: Vec<f64> = run
            .samples
            .iter()
            .filter(|s| s.time_s >= 150.0)
            .map(|s| s.delta_m)
            .collect();
        let mean = late.iter().sum::<f64>() / late.len() as f64;
        assert!(
            run.max_abs_delta() < 5.0,
            "seed {seed}: {}",
            run.max_abs_delta()
        );
        assert!(run.max_buffer() < 10.0, "seed {seed}: {}", run.max_buffer());
        assert!(mean.abs() < 0.5, "seed {seed}: mean Delta {mean}");
    }
}

#[test]
fn the_controller_round_trips_through_json_and_bad_files_are_refused() {
    let (controller, _) = shipped();
    let text = serde_json::to_string(&controller).unwrap();
    let back: Controller = serde_json::from_str(&text).unwrap();
    for x in states(200, 3) {
        assert_eq!(back.decide(&x), controller.decide(&x));
    }
    let no_table = text.replace(
        &text[text.find("\"candidates\"").unwrap()..text.len() - 1],
        "\"candidates\":[]",
    );
    let err = serde_json::from_str::<Controller>(&no_table).unwrap_err();
    assert!(err.to_string().contains("candidates"), "{err}");
    let bad_alpha = text.replace("\"alpha_hi\":2.0", "\"alpha_hi\":0.5");
    let err = serde_json::from_str::<Controller>(&bad_alpha).unwrap_err();
    assert!(err.to_string().contains("alpha_hi = 0.5"), "{err}");
    assert!(serde_json::from_str::<Controller>("{\"problem\": 3}").is_err());
    // Files written before the rules were renamed name the sequence rule `first_mode`.
    let sequence = serde_json::to_string(&controller.clone().with_rule(Rule::Sequence)).unwrap();
    let old: Controller =
        serde_json::from_str(&sequence.replace("\"sequence\"", "\"first_mode\"")).unwrap();
    assert_eq!(old.rule(), Rule::Sequence);
}

#[test]
fn bad_parameters_are_named() {
    let name = |e: MotionError| match e {
        MotionError::InvalidParameter { name, .. } => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(name(Relaxation::symmetric(1.0).unwrap_err()), "alpha_hi");
    assert_eq!(name(Relaxation::new(1.2, 2.0).unwrap_err()), "alpha_lo");
    let r = robot();
    assert_eq!(
        name(Problem::new(r, -0.1, [1.0; 5], 1.0, 0.9).unwrap_err()),
        "tau"
    );
    assert_eq!(
        name(Problem::new(r, 0.1, [1.0; 5], 1.0, 0.0).unwrap_err()),
        "eta"
    );
    let pruning = Pruning {
        tolerance: -1.0,
        ..Pruning::default()
    };
    let err = RelaxedDp::new(
        Problem::thesis(r),
        Relaxation::symmetric(2.0).unwrap(),
        pruning,
    );
    assert_eq!(name(err.unwrap_err()), "tolerance");
}

#[test]
fn the_buffer_guard_stops_the_robot_standing_at_an_empty_buffer() {
    // At z = 0 standing would drain the buffer below zero, which (5.1) forbids: both rules
    // drive there, whatever their table prefers.
    let (controller, _) = shipped();
    for rule in Rule::ALL {
        let c = controller.clone().with_rule(rule);
        for delta in [-2.0, -0.5, 0.0, 0.5] {
            let x = State::from([delta, 0.0, 0.0, 0.0, 1.0]);
            assert_eq!(
                c.decide(&x).mode,
                Mode::Drive,
                "{rule:?} at Delta = {delta}"
            );
        }
    }
}

/// A run of `law` from rest with an empty buffer on its nominal plant.
fn from_rest(law: &dyn Law, duration_s: f64, substeps: usize) -> camp_motion::hybrid::Trajectory {
    let plant = Plant {
        robot: *law.problem().robot(),
        stand_noise_std: 0.0,
        impulses: Vec::new(),
    };
    Simulation {
        duration_s,
        substeps,
        seed: 1,
    }
    .run(law, &plant, [0.0; 4])
    .expect("a simulation")
}

#[test]
fn no_rule_depends_on_how_finely_the_buffer_is_integrated() {
    // The buffer moves by +-0.1 a sample; summed over 1 or 50 substeps it lands a few ulps
    // either side of the 0.1 grid. The guard must decide alike, so every rule's whole run is
    // the same at every substep count: the same cycle and the same cost (5.1).
    let (controller, _) = shipped();
    for rule in Rule::ALL {
        let law = controller.clone().with_rule(rule);
        let runs: Vec<_> = [1, 3, 7, 20, 50]
            .into_iter()
            .map(|n| {
                let run = from_rest(&law, 120.0, n);
                let cycle = run.limit_cycle(60.0, 120.0).expect("a cycle");
                (n, cycle.period_range_s, run.discounted_cost(law.problem()))
            })
            .collect();
        for (n, range, cost) in &runs[1..] {
            let (_, range1, cost1) = runs[0];
            assert!(
                (range.0 - range1.0).abs() < 1e-9 && (range.1 - range1.1).abs() < 1e-9,
                "{rule:?}: periods {range:?} at {n} substeps, {range1:?} at 1"
            );
            assert!((cost - cost1).abs() <= 1e-9 * cost1, "{rule:?}: {runs:?}");
        }
    }
}

#[test]
fn the_thesis_law_is_5_4_with_the_cheapest_matrix_substituted() {
    // u = -(R + eta G' P* G)^-1 eta G' P* Phi x with the driving (Phi, G), computed here from
    // the table directly, wherever P*'s first mode is to drive.
    let (controller, _) = shipped();
    let law = controller.clone().with_rule(Rule::Thesis);
    let problem = controller.problem();
    let (phi, gamma) = problem.sampled(Mode::Drive);
    let mut checked = 0;
    for x in states(400, 7) {
        if x[3] < 0.0 || !problem.admissible(Mode::Stand, &x) {
            continue;
        }
        let p_star = controller
            .candidates()
            .iter()
            .min_by(|a, b| a.cost(&x).total_cmp(&b.cost(&x)))
            .expect("a table");
        let decision = law.decide(&x);
        assert_eq!(decision.mode, p_star.mode);
        if p_star.mode == Mode::Drive {
            let eta = problem.eta();
            let curvature = problem.r() + eta * (gamma.transpose() * p_star.p * gamma)[(0, 0)];
            let u = -eta * (gamma.transpose() * p_star.p * phi * x)[(0, 0)] / curvature;
            assert!(
                (decision.u - u).abs() <= 1e-9 * (1.0 + u.abs()),
                "{u} vs {decision:?}"
            );
            checked += 1;
        }
    }
    assert!(checked > 20, "only {checked} driving states");
}

#[test]
fn the_cost_of_standing_still_has_its_closed_form() {
    // A law that always stands, from rest with an empty buffer: v stays 0, the buffer stays
    // empty, Delta = -v_ref t and Delta_I = -v_ref t^2 / 2, so (5.1) is a plain sum.
    struct Stand(Problem);
    impl Law for Stand {
        fn problem(&self) -> &Problem {
            &self.0
        }
        fn decide(&self, _: &State) -> Decision {
            Decision {
                mode: Mode::Stand,
                u: 0.0,
            }
        }
    }
    let law = Stand(Problem::thesis(robot()));
    let run = from_rest(&law, 10.0, 20);
    let (tau, eta) = (0.1, 0.9f64);
    let expected: f64 = (0..100)
        .map(|n| {
            let t = n as f64 * tau;
            eta.powi(n) * (t * t + (t * t / 2.0).powi(2))
        })
        .sum();
    let cost = run.discounted_cost(law.problem());
    assert!(
        (cost - expected).abs() <= 1e-9 * expected,
        "{cost} vs {expected}"
    );
}

#[test]
fn the_receding_horizon_reference_costs_no_more_than_any_rule() {
    // The reference enumerates sequences under the exact buffer, so from rest it should do at
    // least as well as any rule reading the relaxed table (whose matrices are only within
    // [alpha_lo, alpha_hi] of the truth). A short horizon keeps the test quick; its ordering
    // already holds there, and a longer one only lowers the reference's cost.
    let (controller, _) = shipped();
    let reference = RecedingHorizon::new(controller.problem().clone(), 30, 2).expect("valid");
    let best = from_rest(&reference, 30.0, 1).discounted_cost(controller.problem());
    let costs: Vec<f64> = Rule::ALL
        .into_iter()
        .map(|rule| {
            from_rest(&controller.clone().with_rule(rule), 30.0, 1)
                .discounted_cost(controller.problem())
        })
        .collect();
    for (rule, cost) in Rule::ALL.iter().zip(&costs) {
        assert!(
            best <= *cost,
            "{rule:?}: {cost} below the reference's {best}"
        );
    }
    // The thesis' literal law weighs u by 1 / alpha_lo = 2 too much: it is the costliest.
    assert!(costs[2] > costs[0] && costs[2] > costs[1], "{costs:?}");
}

#[cfg(feature = "sdp")]
#[test]
fn the_sdp_and_the_cutting_planes_keep_the_same_matrices() {
    use camp_motion::hybrid::PruneMethod;
    let sdp = RelaxedDp::new(
        Problem::thesis(robot()),
        Relaxation::symmetric(2.0).unwrap(),
        Pruning {
            method: PruneMethod::Sdp,
            ..Pruning::default()
        },
    )
    .unwrap();
    let k = 30;
    let a = relaxed_dp().solve(k, |_, _| {});
    let b = sdp.solve(k, |_, _| {});
    assert_eq!(a.sizes, b.sizes);
    for (x, y) in a.candidates.iter().zip(&b.candidates) {
        assert!((x.p - y.p).norm() <= 1e-9 * x.p.norm() && x.mode == y.mode);
    }
}
