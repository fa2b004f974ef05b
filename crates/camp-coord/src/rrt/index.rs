//! Nearest points among many in configuration space: a k-d tree (kiddo) for up to 6
//! dimensions, where it pays. Above, the tree scans its segments instead: at 10 000 edges the
//! scan answers 1.7 times faster at 7 dimensions, 3.5 times at 8.

use kiddo::SquaredEuclidean;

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
    macro_rules! kd {
        ($($k:literal)*) => {
            match dimension {
                $($k => Some(Box::new(Kd::<$k> {
                    tree: kiddo::MutableKdTree::default(),
                    overflow: Vec::new(),
                })),)*
                _ => None,
            }
        };
    }
    kd!(1 2 3 4 5 6)
}

/// A k-d tree, and the rare points it should not hold (repeats of a point), scanned.
struct Kd<const K: usize> {
    tree: kiddo::MutableKdTree<f64, K>,
    overflow: Vec<([f64; K], usize)>,
}

impl<const K: usize> Kd<K> {
    fn key(point: &[f64]) -> [f64; K] {
        point.try_into().expect("a point of the index's dimension")
    }
}

impl<const K: usize> PointIndex for Kd<K> {
    fn add(&mut self, point: &[f64], item: usize) {
        let key = Self::key(point);
        let id = u32::try_from(item).expect("fewer than 2^32 segments");
        // kiddo cannot hold many points at one spot: repeats go to the scanned list.
        let repeat = self.nearest(point).is_some_and(|(_, d)| d == 0.0);
        if repeat || self.tree.add(&key, id).is_err() {
            self.overflow.push((key, item));
        }
    }

    fn nearest(&self, point: &[f64]) -> Option<(usize, f64)> {
        let key = Self::key(point);
        let tree = (self.tree.size() > 0).then(|| {
            let n = self
                .tree
                .query(&key)
                .nearest_one::<SquaredEuclidean<f64>>()
                .execute();
            (n.item as usize, n.distance)
        });
        tree.into_iter()
            .chain(self.overflow.iter().map(|(p, i)| (*i, distance2(p, point))))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    fn within(&self, point: &[f64], radius2: f64, out: &mut Vec<usize>) {
        if self.tree.size() > 0 {
            let found = self
                .tree
                .query(&Self::key(point))
                .within::<SquaredEuclidean<f64>>(radius2)
                .unsorted()
                .execute();
            out.extend(found.into_iter().map(|n| n.item as usize));
        }
        out.extend(
            self.overflow
                .iter()
                .filter(|(p, _)| distance2(p, point) <= radius2)
                .map(|(_, i)| *i),
        );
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
    }
}
