//! The tree of an RRT with NEAREST over its edges, not only its vertices (L1604-1606): the
//! nearest point of the tree may lie inside an edge, which is then split there.
//!
//! Every edge ever added is kept as a straight *segment* whose interior vertices (the splits)
//! are listed along it. The segments are indexed by points spaced at most `spacing` apart along
//! each, so any point of a segment is within `spacing / 2` of one of its index points: the
//! nearest index point gives a first distance `d`, and every segment that could be closer has
//! an index point within `d + spacing / 2`.
//!
//! Public only for the crate's benches; not part of the API.

use super::distance2;
use super::index::{PointIndex, for_dimension};

/// A rapidly exploring tree in configuration space.
pub struct Tree {
    dimension: usize,
    /// Vertex coordinates, `dimension` per vertex.
    vertices: Vec<f64>,
    /// Each vertex's parent; the root's is itself.
    parents: Vec<usize>,
    segments: Vec<Segment>,
    index: Box<dyn PointIndex>,
    spacing: f64,
    candidates: Vec<usize>,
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

impl Tree {
    /// A tree holding only `root`; segments are indexed every `spacing` (in configuration
    /// space units, positive).
    pub fn new(root: &[f64], spacing: f64) -> Self {
        Tree {
            dimension: root.len(),
            vertices: root.to_vec(),
            parents: vec![0],
            segments: Vec::new(),
            index: for_dimension(root.len()),
            spacing,
            candidates: Vec::new(),
        }
    }

    /// The number of vertices.
    pub fn len(&self) -> usize {
        self.parents.len()
    }

    /// Vertex `v`'s coordinates.
    pub fn vertex(&self, v: usize) -> &[f64] {
        &self.vertices[v * self.dimension..(v + 1) * self.dimension]
    }

    /// The point of the tree nearest to `y`.
    pub fn nearest(&mut self, y: &[f64]) -> Nearest {
        let Some((first, _)) = self.index.nearest(y) else {
            return Nearest::Vertex(0);
        };
        let (mut best_segment, (mut best_t, mut best)) = (first, self.closest(first, y));
        let radius = best.sqrt() + 0.5 * self.spacing;
        let mut candidates = std::mem::take(&mut self.candidates);
        candidates.clear();
        self.index.within(y, radius * radius, &mut candidates);
        for &s in &candidates {
            let (t, d) = self.closest(s, y);
            if d < best {
                (best_segment, best_t, best) = (s, t, d);
            }
        }
        self.candidates = candidates;
        let segment = &self.segments[best_segment];
        if best_t <= 0.0 {
            Nearest::Vertex(segment.from)
        } else if best_t >= 1.0 {
            Nearest::Vertex(segment.to)
        } else {
            Nearest::Inside {
                segment: best_segment,
                t: best_t,
            }
        }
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
        let (a, b) = (self.vertex(from).to_vec(), self.vertex(to).to_vec());
        let length = distance2(&a, &b).sqrt();
        let pieces = (length / self.spacing).ceil().max(1.0) as usize;
        let id = self.segments.len();
        let mut point = vec![0.0; self.dimension];
        for k in 0..pieces {
            let t = (k as f64 + 0.5) / pieces as f64;
            for ((o, &p), &q) in point.iter_mut().zip(&a).zip(&b) {
                *o = p + t * (q - p);
            }
            self.index.add(&point, id);
        }
        self.segments.push(Segment {
            from,
            to,
            splits: Vec::new(),
        });
        to
    }

    /// The vertices from the root to `v`.
    pub fn path_to(&self, mut v: usize) -> Vec<Vec<f64>> {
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

    /// Where on segment `s` the point nearest to `y` is (clamped parameter) and its squared
    /// distance.
    fn closest(&self, s: usize, y: &[f64]) -> (f64, f64) {
        let seg = &self.segments[s];
        let (a, b) = (self.vertex(seg.from), self.vertex(seg.to));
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
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
