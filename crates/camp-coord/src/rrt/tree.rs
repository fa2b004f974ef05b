//! The tree of an RRT with NEAREST over its edges, not only its vertices (L1604-1606): the
//! nearest point of the tree may lie inside an edge, which is then split there.
//!
//! Every edge ever added is kept as a straight *segment* whose interior vertices (the splits)
//! are listed along it, and as its line (start, direction, squared length, see [`Lines`]).
//! Above 6 dimensions NEAREST measures every line with the exact point-segment distance, a
//! block of [`LANES`] at a time, leaving a block once its partial sums of squares all reach the
//! best so far. Up to 6, where a k-d tree pays, the segments are also indexed by points spaced
//! at most `spacing` apart along each, so any point of a segment is within `spacing / 2` of one
//! of its index points: the nearest index point gives a first distance `d`, and only segments
//! with an index point within `d + spacing / 2` are measured. Both answer the first segment,
//! in the order they were added, strictly nearest by the same arithmetic.
//!
//! Public only for the crate's benches; not part of the API.

use super::index::{PointIndex, for_dimension};
use super::lines::{LANES, Lines, Measured};

/// A rapidly exploring tree in configuration space.
pub struct Tree {
    dimension: usize,
    /// Vertex coordinates, `dimension` per vertex.
    vertices: Vec<f64>,
    /// Each vertex's parent; the root's is itself.
    parents: Vec<usize>,
    segments: Vec<Segment>,
    /// The segments' lines, in the order of `segments`.
    lines: Lines,
    /// The index points, where a k-d tree pays.
    index: Option<Index>,
}

/// Points along the segments, each carrying its segment.
struct Index {
    points: Box<dyn PointIndex>,
    spacing: f64,
    candidates: Vec<usize>,
}

impl Index {
    /// Indexes segment `id`, from `a` to `b` and `length` long, by points at most `spacing`
    /// apart.
    fn add(&mut self, a: &[f64], b: &[f64], length: f64, id: usize) {
        let pieces = (length / self.spacing).ceil().max(1.0) as usize;
        let mut point = vec![0.0; a.len()];
        for k in 0..pieces {
            let t = (k as f64 + 0.5) / pieces as f64;
            for ((o, &p), &q) in point.iter_mut().zip(a).zip(b) {
                *o = p + t * (q - p);
            }
            self.points.add(&point, id);
        }
    }
}

/// An edge as it was added: from `from` to `to`, with the vertices later inserted into it,
/// ascending in the parameter `t` in (0, 1).
struct Segment {
    from: usize,
    to: usize,
    splits: Vec<(f64, usize)>,
}

/// The point of the tree nearest to a query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Nearest {
    /// A vertex.
    Vertex(usize),
    /// A point inside segment `segment`, at parameter `t` in (0, 1).
    Inside {
        /// The segment.
        segment: usize,
        /// Where along it.
        t: f64,
    },
}

/// The nearest segment found so far: which, where along it, and its squared distance.
#[derive(Clone, Copy)]
struct Best {
    segment: usize,
    t: f64,
    distance2: f64,
}

impl Best {
    const NONE: Best = Best {
        segment: usize::MAX,
        t: 0.0,
        distance2: f64::INFINITY,
    };

    /// This, or segment `s` measured in `m` (its block) if strictly closer.
    fn or(self, s: usize, m: &Measured) -> Best {
        let (t, distance2) = (m.t[s % LANES], m.distance2[s % LANES]);
        if distance2 < self.distance2 {
            Best {
                segment: s,
                t,
                distance2,
            }
        } else {
            self
        }
    }
}

impl Tree {
    /// A tree holding only `root`; segments are indexed every `spacing` (in configuration
    /// space units, positive) where the dimension calls for an index.
    pub fn new(root: &[f64], spacing: f64) -> Self {
        Tree {
            dimension: root.len(),
            vertices: root.to_vec(),
            parents: vec![0],
            segments: Vec::new(),
            lines: Lines::new(root.len()),
            index: for_dimension(root.len()).map(|points| Index {
                points,
                spacing,
                candidates: Vec::new(),
            }),
        }
    }

    /// The number of vertices.
    pub(super) fn len(&self) -> usize {
        self.parents.len()
    }

    /// Vertex `v`'s coordinates.
    pub(super) fn vertex(&self, v: usize) -> &[f64] {
        &self.vertices[v * self.dimension..(v + 1) * self.dimension]
    }

    /// The point of the tree nearest to `y`.
    pub fn nearest(&mut self, y: &[f64]) -> Nearest {
        let best = match self.index.take() {
            Some(mut index) => {
                let best = self.indexed(&mut index, y);
                self.index = Some(index);
                best
            }
            None => self.nearest_among(0..self.lines.len(), y),
        };
        let Some(segment) = self.segments.get(best.segment) else {
            return Nearest::Vertex(0);
        };
        if best.t <= 0.0 {
            Nearest::Vertex(segment.from)
        } else if best.t >= 1.0 {
            Nearest::Vertex(segment.to)
        } else {
            Nearest::Inside {
                segment: best.segment,
                t: best.t,
            }
        }
    }

    /// The nearest segment among those `index` names as candidates.
    fn indexed(&self, index: &mut Index, y: &[f64]) -> Best {
        let Some((first, _)) = index.points.nearest(y) else {
            return Best::NONE;
        };
        let radius = self.nearest_among([first], y).distance2.sqrt() + 0.5 * index.spacing;
        index.candidates.clear();
        index
            .points
            .within(y, radius * radius, &mut index.candidates);
        index.candidates.sort_unstable();
        index.candidates.dedup();
        self.nearest_among(index.candidates.iter().copied(), y)
    }

    /// The segment of `segments` (ascending) strictly nearest to `y`, the first of equals;
    /// each block they fall in is measured once.
    fn nearest_among(&self, segments: impl IntoIterator<Item = usize>, y: &[f64]) -> Best {
        let mut best = Best::NONE;
        let mut block: Option<(usize, Option<Measured>)> = None;
        for s in segments {
            if block.as_ref().is_none_or(|&(b, _)| b != s / LANES) {
                block = Some((s / LANES, self.lines.measure(s / LANES, y, best.distance2)));
            }
            if let Some((_, Some(m))) = &block {
                best = best.or(s, m);
            }
        }
        best
    }

    /// Writes the coordinates of `near` to `out`.
    pub fn point(&self, near: Nearest, out: &mut [f64]) {
        match near {
            Nearest::Vertex(v) => out.copy_from_slice(self.vertex(v)),
            Nearest::Inside { segment, t } => {
                let s = &self.segments[segment];
                let (a, b) = (self.vertex(s.from), self.vertex(s.to));
                for ((o, &p), &q) in out.iter_mut().zip(a).zip(b) {
                    *o = p + t * (q - p);
                }
            }
        }
    }

    /// Makes `near` a vertex (splitting its edge if it lies inside one) and joins a new
    /// vertex `y` to it; returns the new vertex.
    pub fn grow(&mut self, near: Nearest, y: &[f64]) -> usize {
        let from = self.vertex_at(near);
        let to = self.push_vertex(y, from);
        let id = self.segments.len();
        self.segments.push(Segment {
            from,
            to,
            splits: Vec::new(),
        });
        let dimension = self.dimension;
        let vertex = |v: usize| &self.vertices[v * dimension..(v + 1) * dimension];
        let (a, b) = (vertex(from), vertex(to));
        self.lines.push(a, b);
        if let Some(index) = &mut self.index {
            index.add(a, b, self.lines.length2(id).sqrt(), id);
        }
        to
    }

    /// The vertices from the root to `v`.
    pub(super) fn path_to(&self, mut v: usize) -> Vec<Vec<f64>> {
        let mut path = vec![self.vertex(v).to_vec()];
        while self.parents[v] != v {
            v = self.parents[v];
            path.push(self.vertex(v).to_vec());
        }
        path.reverse();
        path
    }

    fn push_vertex(&mut self, point: &[f64], parent: usize) -> usize {
        self.vertices.extend_from_slice(point);
        self.parents.push(parent);
        self.parents.len() - 1
    }

    /// The vertex at `near`, inserted into its segment if it lies inside one.
    fn vertex_at(&mut self, near: Nearest) -> usize {
        let (segment, t) = match near {
            Nearest::Vertex(v) => return v,
            Nearest::Inside { segment, t } => (segment, t),
        };
        let at = self.segments[segment]
            .splits
            .partition_point(|&(u, _)| u < t);
        let splits = &self.segments[segment].splits;
        if let Some(&(u, v)) = splits.get(at)
            && u == t
        {
            return v;
        }
        // The sub-edge holding t runs from the split before it to the one after.
        let s = &self.segments[segment];
        let before = at.checked_sub(1).map_or(s.from, |k| s.splits[k].1);
        let after = s.splits.get(at).map_or(s.to, |&(_, v)| v);
        let mut point = vec![0.0; self.dimension];
        self.point(near, &mut point);
        let v = self.push_vertex(&point, before);
        self.parents[after] = v;
        self.segments[segment].splits.insert(at, (t, v));
        v
    }
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::super::distance2;
    use super::*;
    use crate::outage::along;

    #[test]
    fn the_nearest_point_may_split_an_edge() {
        let mut tree = Tree::new(&[0.0, 0.0], 0.25);
        let a = tree.grow(Nearest::Vertex(0), &[4.0, 0.0]);
        assert_eq!(tree.nearest(&[5.0, 1.0]), Nearest::Vertex(a));
        let inside = tree.nearest(&[1.0, 3.0]);
        assert_eq!(
            inside,
            Nearest::Inside {
                segment: 0,
                t: 0.25
            }
        );
        let b = tree.grow(inside, &[1.0, 3.0]);
        // The split vertex sits between the root and a, and is b's parent.
        assert_eq!(tree.len(), 4);
        assert_eq!(
            tree.path_to(a),
            vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![4.0, 0.0]]
        );
        assert_eq!(
            tree.path_to(b),
            vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 3.0]]
        );
        // A second split of the same segment, beyond the first.
        let near = tree.nearest(&[3.0, -1.0]);
        assert_eq!(
            near,
            Nearest::Inside {
                segment: 0,
                t: 0.75
            }
        );
        let c = tree.grow(near, &[3.0, -1.0]);
        assert_eq!(tree.path_to(a).len(), 4);
        assert_eq!(tree.path_to(c)[2], vec![3.0, 0.0]);
        // The same point again is the same vertex.
        assert_eq!(
            tree.vertex_at(Nearest::Inside {
                segment: 0,
                t: 0.75
            }),
            tree.parents[c]
        );
    }

    #[test]
    fn nearest_matches_a_brute_force_search_over_every_edge() {
        // A deterministic scatter of points, each joined to the nearest point of the tree.
        let mut tree = Tree::new(&[0.0, 0.0, 0.0], 0.3);
        let mut edges: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
        for i in 0..300u32 {
            let y: Vec<f64> = (0..3)
                .map(|k| f64::from((i * 7919 + k * 6151) % 1009) / 100.0)
                .collect();
            let near = tree.nearest(&y);
            let mut p = vec![0.0; 3];
            tree.point(near, &mut p);
            let brute = edges
                .iter()
                .map(|(a, b)| {
                    let ab2 = distance2(a, b);
                    let t = (a
                        .iter()
                        .zip(b)
                        .zip(&y)
                        .map(|((p, q), z)| (z - p) * (q - p))
                        .sum::<f64>()
                        / ab2)
                        .clamp(0.0, 1.0);
                    let c: Vec<f64> = a.iter().zip(b).map(|(p, q)| p + t * (q - p)).collect();
                    distance2(&c, &y)
                })
                .fold(distance2(&[0.0; 3], &y), f64::min);
            assert!((distance2(&p, &y) - brute).abs() < 1e-9, "query {i}");
            // Grow half-way towards y.
            let half: Vec<f64> = p.iter().zip(&y).map(|(a, b)| 0.5 * (a + b)).collect();
            edges.push((p, half.clone()));
            tree.grow(near, &half);
        }
    }

    /// Where on the segment from `a` to `b` the point nearest to `y` is (clamped parameter)
    /// and its squared distance, computed as the tree did before it kept lines.
    fn brute_closest(a: &[f64], b: &[f64], y: &[f64]) -> (f64, f64) {
        let (mut ab2, mut ay_ab) = (0.0, 0.0);
        for ((&p, &q), &z) in a.iter().zip(b).zip(y) {
            ab2 += (q - p) * (q - p);
            ay_ab += (z - p) * (q - p);
        }
        let t = if ab2 > 0.0 {
            (ay_ab / ab2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = a
            .iter()
            .zip(b)
            .zip(y)
            .map(|((&p, &q), &z)| {
                let c = p + t * (q - p) - z;
                c * c
            })
            .sum();
        (t, d)
    }

    /// `near` is a point of `tree` at the least distance to `y` over every segment, with that
    /// segment's own parameter.
    fn assert_nearest(tree: &Tree, y: &[f64], near: Nearest) {
        let all: Vec<(f64, f64)> = tree
            .segments
            .iter()
            .map(|s| brute_closest(tree.vertex(s.from), tree.vertex(s.to), y))
            .collect();
        let least = all.iter().map(|&(_, d)| d).fold(f64::INFINITY, f64::min);
        let ok = match near {
            Nearest::Inside { segment, t } => all[segment] == (t, least),
            Nearest::Vertex(v) => {
                all.is_empty() && v == 0
                    || all.iter().zip(&tree.segments).any(|(&(t, d), s)| {
                        d == least && (t <= 0.0 && s.from == v || t >= 1.0 && s.to == v)
                    })
            }
        };
        assert!(ok, "{near:?} is not nearest to {y:?}");
    }

    #[test]
    fn the_scan_and_the_index_find_the_least_distance_over_every_segment() {
        for dimension in [2, 5, 6, 7, 10, 15, 30, 50] {
            let mut rng = ChaCha8Rng::seed_from_u64(dimension as u64);
            let mut tree = Tree::new(&vec![0.0; dimension], 0.05);
            // The same tree scanned, where `tree` is indexed (up to 6 dimensions).
            let mut scanned = Tree {
                index: None,
                ..Tree::new(&vec![0.0; dimension], 0.05)
            };
            // Coordinates on a coarse lattice, so points repeat and distances tie.
            let lattice = |rng: &mut ChaCha8Rng| -> Vec<f64> {
                (0..dimension)
                    .map(|_| f64::from(rng.random_range(0..5u8)) / 4.0)
                    .collect()
            };
            let (mut p, mut reached) = (vec![0.0; dimension], vec![0.0; dimension]);
            for i in 0..300 {
                let y = if i % 3 == 0 {
                    lattice(&mut rng)
                } else {
                    (0..dimension)
                        .map(|_| rng.random_range(0.0..=1.0))
                        .collect()
                };
                let near = tree.nearest(&y);
                assert_nearest(&tree, &y, near);
                assert_eq!(scanned.nearest(&y), near, "{dimension}: query {i}");
                tree.point(near, &mut p);
                // None of the way (a zero-length edge), half of it, or all of it.
                let fraction = f64::from(rng.random_range(0..3u8)) / 2.0;
                along(&p, &y, fraction, &mut reached);
                tree.grow(near, &reached);
                scanned.grow(near, &reached);
            }
            let splits: usize = tree.segments.iter().map(|s| s.splits.len()).sum();
            assert!(splits > 10, "{dimension}: {splits} splits");
            assert!(
                tree.segments
                    .iter()
                    .any(|s| tree.vertex(s.from) == tree.vertex(s.to))
            );
        }
    }
}
