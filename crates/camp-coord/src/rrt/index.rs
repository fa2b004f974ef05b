//! Nearest points among many in configuration space, for up to 6 dimensions, where an index
//! pays. Above, the tree scans its segments instead: at 10 000 edges the index answers in 13
//! and 33 us at 5 and 6 dimensions against the scan's 65 and 73, about as fast at 7, and
//! slower from 8 (147 against 93 us).
//!
//! The points live in static k-d trees of sizes `BLOCK 2^k` (Bentley and Saxe's logarithmic
//! method): new points gather in a scanned block, and a full block merges the smallest trees
//! into one, built afresh by median splits. Median splits cut by rank, not by value, so
//! points that share coordinates (an RRT that moves a few robots at a time makes many) or
//! repeat are no harder than any others, where a mutable k-d tree that splits leaves by value
//! (kiddo's) cannot split them. kiddo was about 1.3 times faster in searches with large
//! trees (docs/benchmarks.md).

use super::distance2;

/// Points with integer items, queried by Euclidean distance.
pub(super) trait PointIndex {
    /// Adds `point` (of the index's dimension) carrying `item`.
    fn add(&mut self, point: &[f64], item: usize);
    /// The nearest point's item and squared distance; `None` when empty.
    fn nearest(&self, point: &[f64]) -> Option<(usize, f64)>;
    /// The items of every point within squared distance `radius2`, appended to `out`.
    fn within(&self, point: &[f64], radius2: f64, out: &mut Vec<usize>);
}

/// An index for `dimension`-dimensional points, if one pays at that dimension.
pub(super) fn for_dimension(dimension: usize) -> Option<Box<dyn PointIndex>> {
    (1..=6).contains(&dimension).then(|| {
        Box::new(Forest {
            dimension,
            block: Vec::new(),
            block_items: Vec::new(),
            trees: Vec::new(),
        }) as Box<dyn PointIndex>
    })
}

/// Ranges of at most this many points are scanned rather than split.
const LEAF: usize = 8;

/// New points are scanned until this many gather: rebuilding the smallest trees at every point
/// cost more than the scan.
const BLOCK: usize = 256;

/// Static k-d trees, the `k`-th holding `BLOCK 2^k` points or none, and the newest points, in
/// a block that is scanned.
struct Forest {
    dimension: usize,
    /// The block's points, `dimension` coordinates each, and their items.
    block: Vec<f64>,
    block_items: Vec<usize>,
    trees: Vec<Option<KdTree>>,
}

impl Forest {
    /// The block's points with their items.
    fn block(&self) -> impl Iterator<Item = (&[f64], usize)> {
        self.block
            .chunks_exact(self.dimension)
            .zip(self.block_items.iter().copied())
    }
}

/// A static k-d tree over points in an implicit layout: the range `lo..hi` splits at its
/// middle point `m`, along `axes[m]`, into `lo..m` (not above it on that axis) and `m + 1..hi`
/// (not below); ranges of up to [`LEAF`] points are leaves.
struct KdTree {
    dimension: usize,
    /// The points, `dimension` coordinates each, in the tree's order.
    coordinates: Vec<f64>,
    items: Vec<usize>,
    axes: Vec<u8>,
}

impl KdTree {
    /// The tree of `points` (flat coordinates) carrying `items`.
    fn build(dimension: usize, points: &[f64], items: &[usize]) -> Self {
        let mut order: Vec<usize> = (0..items.len()).collect();
        let mut axes = vec![0u8; items.len()];
        Self::split(dimension, points, &mut order, &mut axes);
        KdTree {
            dimension,
            coordinates: order
                .iter()
                .flat_map(|&i| &points[i * dimension..(i + 1) * dimension])
                .copied()
                .collect(),
            items: order.iter().map(|&i| items[i]).collect(),
            axes,
        }
    }

    /// Orders `order` (indices into `points`) as the tree lays them out, splitting each range
    /// along the axis of its widest spread.
    fn split(dimension: usize, points: &[f64], order: &mut [usize], axes: &mut [u8]) {
        if order.len() <= LEAF {
            return;
        }
        let at = |i: usize, axis: usize| points[i * dimension + axis];
        let spread = |axis: usize| {
            let (lo, hi) = order
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                    (lo.min(at(i, axis)), hi.max(at(i, axis)))
                });
            hi - lo
        };
        let axis = (0..dimension)
            .map(|a| (a, spread(a)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(0, |(a, _)| a);
        let m = order.len() / 2;
        order.select_nth_unstable_by(m, |&i, &j| at(i, axis).total_cmp(&at(j, axis)));
        axes[m] = axis as u8;
        let (left, right) = order.split_at_mut(m);
        let (left_axes, right_axes) = axes.split_at_mut(m);
        Self::split(dimension, points, left, left_axes);
        Self::split(dimension, points, &mut right[1..], &mut right_axes[1..]);
    }

    fn point(&self, i: usize) -> &[f64] {
        &self.coordinates[i * self.dimension..(i + 1) * self.dimension]
    }

    /// Improves `best` (index in this tree, squared distance) by the points of `lo..hi`.
    fn nearest(&self, q: &[f64], lo: usize, hi: usize, best: &mut (usize, f64)) {
        if hi - lo <= LEAF {
            for i in lo..hi {
                let d = distance2(self.point(i), q);
                if d < best.1 {
                    *best = (i, d);
                }
            }
            return;
        }
        let m = lo + (hi - lo) / 2;
        let d = distance2(self.point(m), q);
        if d < best.1 {
            *best = (m, d);
        }
        let off = q[usize::from(self.axes[m])] - self.point(m)[usize::from(self.axes[m])];
        let (near, far) = if off < 0.0 {
            ((lo, m), (m + 1, hi))
        } else {
            ((m + 1, hi), (lo, m))
        };
        self.nearest(q, near.0, near.1, best);
        if off * off < best.1 {
            self.nearest(q, far.0, far.1, best);
        }
    }

    /// Appends the items of `lo..hi` within squared distance `radius2` of `q`.
    fn within(&self, q: &[f64], radius2: f64, lo: usize, hi: usize, out: &mut Vec<usize>) {
        if hi - lo <= LEAF {
            let inside = (lo..hi).filter(|&i| distance2(self.point(i), q) <= radius2);
            out.extend(inside.map(|i| self.items[i]));
            return;
        }
        let m = lo + (hi - lo) / 2;
        if distance2(self.point(m), q) <= radius2 {
            out.push(self.items[m]);
        }
        let off = q[usize::from(self.axes[m])] - self.point(m)[usize::from(self.axes[m])];
        if off <= 0.0 || off * off <= radius2 {
            self.within(q, radius2, lo, m, out);
        }
        if off >= 0.0 || off * off <= radius2 {
            self.within(q, radius2, m + 1, hi, out);
        }
    }
}

impl PointIndex for Forest {
    fn add(&mut self, point: &[f64], item: usize) {
        self.block.extend_from_slice(point);
        self.block_items.push(item);
        if self.block_items.len() < BLOCK {
            return;
        }
        let mut points = std::mem::take(&mut self.block);
        let mut items = std::mem::take(&mut self.block_items);
        for slot in &mut self.trees {
            match slot.take() {
                Some(tree) => {
                    points.extend_from_slice(&tree.coordinates);
                    items.extend_from_slice(&tree.items);
                }
                None => {
                    *slot = Some(KdTree::build(self.dimension, &points, &items));
                    return;
                }
            }
        }
        self.trees
            .push(Some(KdTree::build(self.dimension, &points, &items)));
    }

    fn nearest(&self, point: &[f64]) -> Option<(usize, f64)> {
        let mut best = self
            .block()
            .map(|(p, item)| (item, distance2(p, point)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        for tree in self.trees.iter().flatten() {
            let mut found = (usize::MAX, best.map_or(f64::INFINITY, |b| b.1));
            tree.nearest(point, 0, tree.items.len(), &mut found);
            if found.0 != usize::MAX {
                best = Some((tree.items[found.0], found.1));
            }
        }
        best
    }

    fn within(&self, point: &[f64], radius2: f64, out: &mut Vec<usize>) {
        let inside = self.block().filter(|(p, _)| distance2(p, point) <= radius2);
        out.extend(inside.map(|(_, item)| item));
        for tree in self.trees.iter().flatten() {
            tree.within(point, radius2, 0, tree.items.len(), out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tree_agrees_with_a_scan_of_every_point() {
        for dimension in [3, 6] {
            let mut index = for_dimension(dimension).expect("an index pays");
            assert!(index.nearest(&vec![0.0; dimension]).is_none());
            let points: Vec<Vec<f64>> = (0..500)
                .map(|i: usize| {
                    (0..dimension)
                        .map(|k| ((i * 7919 + k * 104_729) % 1000) as f64 / 100.0)
                        .collect()
                })
                .collect();
            for (i, p) in points.iter().enumerate() {
                index.add(p, i);
            }
            let q = vec![5.0; dimension];
            let scan = points
                .iter()
                .enumerate()
                .map(|(i, p)| (i, distance2(p, &q)))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            assert_eq!(index.nearest(&q), scan);
            let radius2 = 8.0 * dimension as f64;
            let mut found = Vec::new();
            index.within(&q, radius2, &mut found);
            found.sort_unstable();
            let within: Vec<usize> = (0..points.len())
                .filter(|&i| distance2(&points[i], &q) <= radius2)
                .collect();
            assert_eq!(found, within);
            assert!(!found.is_empty());
        }
    }

    #[test]
    fn near_repeats_and_shared_axes_do_not_break_the_tree() {
        let mut index = for_dimension(2).expect("an index pays");
        for i in 0..5000 {
            let f = f64::from(i);
            index.add(&[1.0 + f * 1e-15, 2.0], i as usize);
            index.add(&[3.0, 4.0 - f * 1e-16], 5000 + i as usize);
            index.add(&[5.0, 5.0], 10_000 + i as usize);
        }
        assert!(index.nearest(&[5.0, 5.0]).is_some());
        // Axis-parallel lines of points, as moves of one robot at a time make them.
        let mut index = for_dimension(3).expect("an index pays");
        for i in 0..3000 {
            let f = f64::from(i % 1000) / 100.0;
            let point = [[f, 1.0, 2.0], [3.0, f, 2.0], [1.0, 2.0, f]][i as usize / 1000];
            index.add(&point, i as usize);
        }
        assert_eq!(index.nearest(&[5.02, 1.0, 2.0]), Some((502, 0.0)));
        let mut found = Vec::new();
        index.within(&[3.0, 1.0, 2.0], 0.0101 * 0.0101, &mut found);
        found.sort_unstable();
        assert_eq!(found, [299, 300, 301, 1099, 1100, 1101]);
    }
}
