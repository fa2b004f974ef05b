//! Chapter 5's computations: relaxed dynamic programming and the controller it leaves.

use std::hint::black_box;
use std::time::Duration;

use camp_motion::hybrid::{
    BufferRobot, Controller, Plant, Problem, Pruning, Relaxation, RelaxedDp, Rule, Simulation,
    State,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn relaxed_dp() -> RelaxedDp {
    let robot = BufferRobot::thesis(1.0).expect("valid");
    let relaxation = Relaxation::symmetric(2.0).expect("valid");
    RelaxedDp::new(Problem::thesis(robot), relaxation, Pruning::default()).expect("valid")
}

fn solve(c: &mut Criterion) {
    let dp = relaxed_dp();
    let mut group = c.benchmark_group("relaxed DP");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(120));
    group.bench_function("100 iterations (alpha = 2, eta = 0.9)", |b| {
        b.iter(|| dp.solve(black_box(100), |_, _| {}))
    });
    group.finish();
    let mut group = c.benchmark_group("relaxed DP, one iteration");
    group.sample_size(10);
    let mut at = Vec::new();
    dp.solve(60, |k, c| {
        if k == 30 || k == 60 {
            at.push(c.to_vec());
        }
    });
    for (k, table) in [30, 60].iter().zip(&at) {
        group.bench_function(format!("k = {k} (N = {})", table.len()), |b| {
            b.iter(|| dp.step(black_box(table)))
        });
    }
    group.finish();
    let table = at.pop().expect("iteration 60");
    let controller =
        Controller::new(dp.problem().clone(), dp.relaxation(), 60, table).expect("valid");
    let x = State::from([0.3, 1.2, -0.1, 1.0, 1.0]);
    for rule in Rule::ALL {
        let controller = controller.clone().with_rule(rule);
        c.bench_function(&format!("controller decision, {rule:?}"), |b| {
            b.iter(|| controller.decide(black_box(&x)))
        });
    }
    let plant = Plant {
        robot: *dp.problem().robot(),
        stand_noise_std: 0.0,
        impulses: Vec::new(),
    };
    c.bench_function("60 s closed loop (600 decisions, 12 000 steps)", |b| {
        b.iter(|| Simulation::default().run(&controller, &plant, black_box([0.0; 4])))
    });
}

criterion_group!(benches, solve);
criterion_main!(benches);
