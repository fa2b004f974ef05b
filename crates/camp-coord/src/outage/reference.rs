//! The detector as it was before it followed only the links that matter: every link against
//! every obstacle its swept box meets, all their events merged into one sorted list, the graph
//! tested after each. The lazy sweep must give its answers; the tests hold it to them.

use super::events::{Move, pair_events};
use super::{RESOLUTION, Reach, Scene, along, stops_before};
use crate::connectivity::Links;

/// An event of pair `pair`, and the pair's next event.
#[derive(Debug, Clone, Copy)]
struct Event {
    g: f64,
    pair: usize,
    next: f64,
}

/// Every link, every event.
pub(crate) struct Reference<'s, 'w> {
    scene: &'s Scene<'w>,
    motion: Move,
}

impl<'s, 'w> Reference<'s, 'w> {
    pub(crate) fn new(scene: &'s Scene<'w>) -> Self {
        Reference {
            scene,
            motion: Move::default(),
        }
    }

    /// Whether `x` is connected: every link tested.
    pub(crate) fn free(&self, x: &[f64]) -> bool {
        self.scene.world.free(x, self.scene.notion)
    }

    pub(crate) fn reach(&mut self, x: &[f64], y: &[f64]) -> Reach {
        let scene = self.scene;
        let world = scene.world;
        self.motion.set(world, x, y);
        let m = &self.motion;
        let mut pairs = Vec::new();
        for (l, link) in scene.links.iter().enumerate() {
            let swept = m.swept[link.i].union(m.swept[link.j]);
            for &k in &link.can_block {
                if scene.boxes[k].meets(&swept) {
                    pairs.push((l, k));
                }
            }
        }
        let mut events = Vec::new();
        let (mut found, mut pieces) = (Vec::new(), Vec::new());
        for (pair, &(l, k)) in pairs.iter().enumerate() {
            let link = &scene.links[l];
            found.clear();
            pieces.clear();
            m.pieces(world, (link.i, link.j), &mut pieces);
            let (polygon, convex) = (&world.obstacles()[k], &scene.convex[k]);
            pair_events(&pieces, polygon, convex, &mut found);
            events.extend(found.iter().map(|&g| Event { g, pair, next: 1.0 }));
        }
        events.sort_by(|a, b| a.g.total_cmp(&b.g));
        let mut next = vec![1.0; pairs.len()];
        for e in events.iter_mut().rev() {
            e.next = next[e.pair];
            next[e.pair] = e.g;
        }
        let blocks = |pair: usize, g: f64| {
            let (l, k) = pairs[pair];
            let link = &scene.links[l];
            let (a, b) = (m.position(world, link.i, g), m.position(world, link.j, g));
            world.obstacles()[k].blocks(a, b)
        };
        let mut blocking: Vec<bool> = (0..pairs.len()).map(|p| blocks(p, 0.5 * next[p])).collect();
        let mut blockers = vec![0usize; scene.links.len()];
        for (p, &b) in blocking.iter().enumerate() {
            blockers[pairs[p].0] += usize::from(b);
        }
        let mut graph = Links::empty(world.paths().len());
        let set = |graph: &mut Links, l: usize, blockers: &[usize]| {
            let link = &scene.links[l];
            if blockers[l] == 0 {
                graph.insert(link.i, link.j);
            } else {
                graph.remove(link.i, link.j);
            }
        };
        (0..scene.links.len()).for_each(|l| set(&mut graph, l, &blockers));
        // Applies the events at events[k].g; returns the index after them.
        let mut apply = |graph: &mut Links, mut k: usize| {
            let g = events[k].g;
            while k < events.len() && events[k].g == g {
                let e = events[k];
                let now = blocks(e.pair, 0.5 * (g + e.next));
                let l = pairs[e.pair].0;
                if now != blocking[e.pair] {
                    blocking[e.pair] = now;
                    blockers[l] = if now {
                        blockers[l] + 1
                    } else {
                        blockers[l] - 1
                    };
                }
                set(graph, l, &blockers);
                k += 1;
            }
            k
        };
        let holds = |graph: &Links| scene.notion.holds(graph);
        let (mut prev, mut k) = (0.0, 0);
        loop {
            if !holds(&graph) {
                let start = prev;
                let mut ahead = k;
                while ahead < events.len() && events[ahead].g < start + RESOLUTION && !holds(&graph)
                {
                    ahead = apply(&mut graph, ahead);
                }
                if !holds(&graph) {
                    let end = events.get(k).map_or(1.0, |e| e.g);
                    return self.stop(x, y, start, end);
                }
                k = ahead;
            }
            if k == events.len() {
                if !self.free(y) {
                    return self.stop(x, y, 1.0, 1.0);
                }
                return Reach {
                    fraction: 1.0,
                    outage: None,
                };
            }
            prev = events[k].g;
            k = apply(&mut graph, k);
        }
    }

    fn stop(&self, x: &[f64], y: &[f64], g: f64, next: f64) -> Reach {
        let mut point = vec![0.0; x.len()];
        let fraction = stops_before(g)
            .find(|&f| {
                along(x, y, f, &mut point);
                self.free(&point)
            })
            .unwrap_or(0.0);
        Reach {
            fraction,
            outage: Some([g, next]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::connectivity::Connectivity;
    use crate::geometry::{Point, Polygon, Polyline};
    use crate::outage::{ExactDetector, OutageDetector};
    use crate::verify::Verifier;
    use crate::world::World;
    use rand::{Rng, RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// How far obstacle grids are shifted from path grids, so that two robots' segments do
    /// not lie on one line through an obstacle vertex (which no floating-point method decides;
    /// degeneracies among obstacles and among paths remain).
    const SHIFT: [f64; 2] = [0.013_7, 0.007_1];

    /// A point of the half-metre grid in `[0, w] x [0, h]`, shifted by `shift`.
    fn grid(rng: &mut impl Rng, w: i32, h: i32, shift: [f64; 2]) -> Point {
        [
            0.5 * f64::from(rng.random_range(0..=2 * w)) + shift[0],
            0.5 * f64::from(rng.random_range(0..=2 * h)) + shift[1],
        ]
    }

    /// A small polygon around a grid point: three or four vertices within a metre.
    fn polygon(rng: &mut impl Rng, centre: Point) -> Option<Polygon> {
        let corners = 3 + usize::from(rng.random_bool(0.5));
        let mut step = || 0.5 * f64::from(rng.random_range(-2..=2));
        let vertices = (0..corners)
            .map(|_| [centre[0] + step(), centre[1] + step()])
            .collect();
        Polygon::new(vertices).ok()
    }

    /// Keeps the obstacles that the paths clear.
    fn world(paths: Vec<Polyline>, candidates: Vec<Polygon>) -> Option<World> {
        let obstacles = candidates
            .into_iter()
            .filter(|o| World::new(paths.clone(), vec![o.clone()]).is_ok())
            .collect();
        World::new(paths, obstacles).ok()
    }

    /// Parallel paths 3 m apart with half-metre jogs, and polygons in the corridors.
    fn corridors(rng: &mut impl Rng, n: usize) -> Option<World> {
        let paths = (0..n)
            .map(|k| {
                let y = 3.0 * k as f64;
                let mut xs: Vec<i32> = (0..rng.random_range(0..=2))
                    .map(|_| rng.random_range(1..12))
                    .collect();
                xs.extend([0, 12]);
                xs.sort_unstable();
                xs.dedup();
                let vertices = xs
                    .iter()
                    .map(|&x| [f64::from(x), y + 0.5 * f64::from(rng.random_range(-1..=1))])
                    .collect();
                Polyline::new(vertices).ok()
            })
            .collect::<Option<Vec<_>>>()?;
        let obstacles = (0..rng.random_range(1..=2 * n))
            .filter_map(|_| {
                let corridor = rng.random_range(0..n - 1) as f64;
                let shift = [SHIFT[0], 3.0 * corridor + 1.5 + SHIFT[1]];
                let c = grid(rng, 12, 0, shift);
                polygon(rng, c)
            })
            .collect();
        world(paths, obstacles)
    }

    /// Paths crossing a square in all directions, and polygons scattered between them.
    fn scatter(rng: &mut impl Rng, n: usize) -> Option<World> {
        let side = 4 + n as i32 / 2;
        let paths = (0..n)
            .map(|_| {
                let vertices = (0..rng.random_range(2..=3))
                    .map(|_| grid(rng, side, side, [0.0; 2]))
                    .collect();
                Polyline::new(vertices).ok()
            })
            .collect::<Option<Vec<_>>>()?;
        let obstacles = (0..rng.random_range(1..=n))
            .filter_map(|_| {
                let c = grid(rng, side, side, SHIFT);
                polygon(rng, c)
            })
            .collect();
        world(paths, obstacles)
    }

    /// A configuration: per robot a fraction of its path, from a coarse grid half the time.
    fn configuration(rng: &mut impl Rng, world: &World) -> Vec<f64> {
        world
            .paths()
            .iter()
            .map(|p| {
                let t = if rng.random_bool(0.5) {
                    f64::from(rng.random_range(0..=8)) / 8.0
                } else {
                    rng.random_range(0.0..=1.0)
                };
                t * p.length()
            })
            .collect()
    }

    /// Moves as an RRT makes them: from connected configurations towards random ones, and on
    /// from where each stopped. Returns the moves compared.
    fn compare(world: &World, notion: Connectivity, rng: &mut impl Rng, moves: usize) -> usize {
        let mut detector = ExactDetector::new(world, notion);
        let scene = Scene::new(world, notion);
        let mut reference = Reference::new(&scene);
        let verifier = Verifier::new(world, notion);
        let Some(mut x) = (0..20)
            .map(|_| configuration(rng, world))
            .find(|x| reference.free(x))
        else {
            return 0;
        };
        let diagonal = world.goal().iter().map(|l| l * l).sum::<f64>().sqrt();
        for m in 0..moves {
            let mut y = configuration(rng, world);
            if rng.random_bool(0.5) {
                // As the RRT's partial samples: a few robots move, the others stay exactly.
                let moving = rng.random_range(1..=3.min(y.len()));
                for r in rand::seq::index::sample(rng, y.len(), y.len() - moving) {
                    y[r] = x[r];
                }
            }
            assert_eq!(
                detector.free(&y),
                reference.free(&y),
                "static tests at {y:?}"
            );
            let (lazy, all) = (detector.reach(&x, &y), reference.reach(&x, &y));
            let context = || {
                format!("{notion:?} {x:?} -> {y:?}: lazy {lazy:?}, every link {all:?} in {world:?}")
            };
            assert_eq!(lazy.fraction, all.fraction, "{}", context());
            match (lazy.outage, all.outage) {
                (None, None) => {}
                (Some([s, e]), Some([start, end])) => {
                    assert_eq!(s, start, "{}", context());
                    assert!(e >= end && (e > s || e == 1.0), "{}", context());
                }
                _ => panic!("{}", context()),
            }
            let mut reached = vec![0.0; x.len()];
            along(&x, &y, lazy.fraction, &mut reached);
            // As the RRT does, a step too short to resolve is no progress: the tip stays.
            let step: f64 = x.iter().zip(&reached).map(|(a, b)| (a - b).powi(2)).sum();
            if step.sqrt() <= 1e-9 * diagonal {
                continue;
            }
            if m % 8 == 0
                && let Err(e) = verifier.segment(&x, &reached)
            {
                panic!("{}: {e}", context());
            }
            x = reached;
        }
        moves
    }

    /// 10 000 moves, or `CAMP_AGREEMENT_MOVES` (100 000 and more were run before release).
    #[test]
    fn following_the_links_that_matter_answers_as_following_every_link() {
        let mut rng = ChaCha8Rng::seed_from_u64(18);
        let moves = std::env::var("CAMP_AGREEMENT_MOVES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(10_000);
        let (mut total, mut worlds) = (0, 0);
        while total < moves {
            let n = rng.random_range(2..=30);
            let world = if rng.random_bool(0.5) {
                corridors(&mut rng, n)
            } else {
                scatter(&mut rng, n)
            };
            let Some(world) = world else { continue };
            let notion = if rng.random_bool(0.2) {
                Connectivity::Local
            } else {
                Connectivity::General
            };
            total += compare(&world, notion, &mut rng, 50);
            worlds += 1;
        }
        assert!(worlds >= moves / 50, "{worlds} worlds");
    }
}
