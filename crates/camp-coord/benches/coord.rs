//! Chapter 6's computations: outage queries on the 7-robot, 19-obstacle scenario, whole RRT
//! solves of both example scenarios, exact solves of Figs 6.14 and 6.15's sizes, the detector
//! against the team's size (5, 15 and 50 robots), and the RRT tree's NEAREST at 15 and 50
//! robots. (By radio against by sight: `examples/radio_cost.rs`.)

use std::hint::black_box;

use camp_coord::cells;
use camp_coord::connectivity::Connectivity;
use camp_coord::experiment::chained_moves;
use camp_coord::outage::{ExactDetector, OutageDetector, along};
use camp_coord::rrt::tree::Tree;
use camp_coord::rrt::{Settings, Variant, plan};
use camp_coord::scenario::{Corridors, Format, Scenario};
use camp_coord::world::World;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn world(name: &str) -> World {
    let path = format!("{}/../../scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("the scenario is in the repository");
    Scenario::parse(&text, Format::Toml)
        .and_then(|s| s.world())
        .expect("a valid scenario")
}

/// `n` moves from free configurations to uniform random ones, as the RRT asks.
fn moves(world: &World, n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
    let goal = world.goal();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut draw = || -> Vec<f64> { goal.iter().map(|&l| rng.random_range(0.0..=l)).collect() };
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let x = draw();
        if world.free(&x, Connectivity::General) {
            out.push((x, draw()));
        }
    }
    out
}

fn outage_queries(c: &mut Criterion) {
    let world = world("fig6_7.toml");
    let moves = moves(&world, 1000);
    let mut detector = ExactDetector::new(&world, Connectivity::General);
    let mut group = c.benchmark_group("outage detector, 7 robots / 19 obstacles");
    group.throughput(Throughput::Elements(moves.len() as u64));
    group.bench_function("1000 random moves", |b| {
        b.iter(|| {
            for (x, y) in &moves {
                black_box(detector.reach(x, y));
            }
        })
    });
    group.finish();
}

/// The detector against the team's size: large-triangle corridors of 5, 15 and 50 robots.
fn team_sizes(c: &mut Criterion) {
    let mut group = c.benchmark_group("outage detector, corridors with large triangles");
    for n in [5, 15, 50] {
        let corridors = Corridors {
            paths: n,
            triangles: 2 * (n - 1),
            base: 0.5,
            ..Corridors::default()
        };
        let scenario = corridors
            .generate(&mut ChaCha8Rng::seed_from_u64(3))
            .expect("corridors draw");
        let world = scenario.world().expect("a valid scenario");
        let moves = chained_moves(&world, 200, 2);
        let mut detector = ExactDetector::new(&world, Connectivity::General);
        group.throughput(Throughput::Elements(moves.len() as u64));
        group.bench_function(format!("{n} robots, 200 chained moves"), |b| {
            b.iter(|| {
                for (x, y) in &moves {
                    black_box(detector.reach(x, y));
                }
            })
        });
    }
    group.finish();
}

fn solves(c: &mut Criterion) {
    let mut group = c.benchmark_group("RRT solve");
    group.sample_size(10);
    for (name, label) in [
        ("fig6_4.toml", "3 robots / 2 obstacles"),
        ("fig6_7.toml", "7 robots / 19 obstacles"),
    ] {
        let world = world(name);
        for variant in [Variant::Thesis, Variant::Bidirectional] {
            group.bench_function(format!("{label}, {variant:?}, seeds 0-9"), |b| {
                b.iter(|| {
                    for seed in 0..10 {
                        let settings = Settings {
                            variant,
                            seed,
                            ..Settings::thesis()
                        };
                        let mut detector = ExactDetector::new(&world, Connectivity::General);
                        black_box(plan(&mut detector, &world.goal(), &settings, |_| {}));
                    }
                })
            });
        }
    }
    group.finish();
}

fn exact_solves(c: &mut Criterion) {
    let mut group = c.benchmark_group("exact solve");
    group.sample_size(10);
    for (name, label) in [
        ("fig6_14.toml", "4 robots / 3 obstacles"),
        ("fig6_15.toml", "6 robots / 10 obstacles"),
    ] {
        let world = world(name);
        group.bench_function(label, |b| {
            b.iter(|| black_box(cells::plan(&world, &cells::Settings::default(), |_| {})))
        });
    }
    group.finish();
}

/// A uniform random point of the unit cube.
fn uniform(rng: &mut ChaCha8Rng, dimension: usize) -> Vec<f64> {
    (0..dimension)
        .map(|_| rng.random_range(0.0..=1.0))
        .collect()
}

/// A tree grown as the RRT grows one in the unit cube, each move stopped at a uniform random
/// fraction of the way (as an outage would stop it), until it holds `edges` edges.
fn grown_tree(dimension: usize, edges: usize, rng: &mut ChaCha8Rng) -> Tree {
    let spacing = 0.01 * (dimension as f64).sqrt();
    let mut tree = Tree::new(&vec![0.0; dimension], spacing);
    let (mut near, mut reached) = (vec![0.0; dimension], vec![0.0; dimension]);
    for _ in 0..edges {
        let target = uniform(rng, dimension);
        let at = tree.nearest(&target);
        tree.point(at, &mut near);
        along(&near, &target, rng.random_range(0.0..=1.0), &mut reached);
        tree.grow(at, &reached);
    }
    tree
}

fn nearest(c: &mut Criterion) {
    let mut group = c.benchmark_group("RRT nearest, 2000 grown edges");
    group.sample_size(10);
    let queries = 200;
    group.throughput(Throughput::Elements(queries as u64));
    for dimension in [15, 50] {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut tree = grown_tree(dimension, 2000, &mut rng);
        let targets: Vec<Vec<f64>> = (0..queries).map(|_| uniform(&mut rng, dimension)).collect();
        group.bench_function(format!("{dimension} robots, {queries} queries"), |b| {
            b.iter(|| {
                for y in &targets {
                    black_box(tree.nearest(y));
                }
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    outage_queries,
    team_sizes,
    solves,
    exact_solves,
    nearest
);
criterion_main!(benches);
