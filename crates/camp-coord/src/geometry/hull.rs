//! Bounding boxes and convex hulls: the conservative tests that cull obstacles which cannot
//! block a link. They may keep an obstacle that does not matter, never drop one that does.

use super::{Point, cross, orient};

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// The lower-left corner.
    pub min: Point,
    /// The upper-right corner.
    pub max: Point,
}

impl Aabb {
    /// The box around `points`; empty (min above max) when there are none.
    pub fn around(points: impl IntoIterator<Item = Point>) -> Self {
        let mut b = Aabb {
            min: [f64::INFINITY; 2],
            max: [f64::NEG_INFINITY; 2],
        };
        points.into_iter().for_each(|p| b.add(p));
        b
    }

    /// Grows the box to hold `p`.
    pub fn add(&mut self, p: Point) {
        self.min = [self.min[0].min(p[0]), self.min[1].min(p[1])];
        self.max = [self.max[0].max(p[0]), self.max[1].max(p[1])];
    }

    /// The smallest box holding both.
    pub fn union(self, other: Aabb) -> Aabb {
        let mut b = self;
        b.add(other.min);
        b.add(other.max);
        b
    }

    /// Whether the closed boxes share a point.
    pub fn meets(&self, other: &Aabb) -> bool {
        (0..2).all(|k| self.min[k] <= other.max[k] && other.min[k] <= self.max[k])
    }
}

/// The convex hull of `points`, counter-clockwise without collinear points (Andrew's
/// monotone chain on exact orientations). Fewer than three points come back as they are,
/// deduplicated.
pub fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut hull: Vec<Point> = Vec::with_capacity(2 * p.len());
    for pass in [&p[..], &p.iter().rev().copied().collect::<Vec<_>>()[..]] {
        let base = hull.len();
        for &q in pass {
            while hull.len() >= base + 2
                && orient(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// Whether two convex polygons (counter-clockwise, as [`convex_hull`] returns; a point or a
/// segment is allowed) may share a point. Separating axes: the edge normals of both, and for a
/// segment its normal. Conservative: a gap within a relative 1e-9 of the extent counts as
/// touching.
pub fn convex_polygons_meet(a: &[Point], b: &[Point]) -> bool {
    let extent = Aabb::around(a.iter().chain(b).copied());
    let scale = (extent.max[0] - extent.min[0]).max(extent.max[1] - extent.min[1]);
    let slack = 1e-9 * scale;
    let separates = |poly: &[Point], other: &[Point]| {
        (0..poly.len()).any(|i| {
            let (u, v) = (poly[i], poly[(i + 1) % poly.len()]);
            let (e, length) = ([v[0] - u[0], v[1] - u[1]], (v[0] - u[0]).hypot(v[1] - u[1]));
            if length == 0.0 {
                return false;
            }
            // The signed distances of `other` to the left of u -> v, and of `poly` itself.
            let side = |q: &Point| cross(e, [q[0] - u[0], q[1] - u[1]]) / length;
            let (lo_other, hi_other) = bounds(other.iter().map(side));
            let (lo_poly, hi_poly) = bounds(poly.iter().map(side));
            lo_other > hi_poly + slack || hi_other < lo_poly - slack
        })
    };
    !(separates(a, b) || separates(b, a))
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_of_a_square_with_inner_and_edge_points_is_its_corners() {
        let pts = [
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.0],
            [2.0, 2.0],
            [1.0, 1.0],
            [0.0, 2.0],
            [0.0, 2.0],
        ];
        assert_eq!(
            convex_hull(&pts),
            vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]
        );
        assert_eq!(convex_hull(&[[1.0, 1.0], [1.0, 1.0]]), vec![[1.0, 1.0]]);
    }

    #[test]
    fn separated_hulls_do_not_meet_and_touching_ones_do() {
        let square = convex_hull(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        let far = convex_hull(&[[2.0, 0.0], [3.0, 0.0], [2.5, 1.0]]);
        let touching = convex_hull(&[[1.0, 0.5], [2.0, 0.0], [2.0, 1.0]]);
        // Overlapping boxes, separated only along the diagonal x + y = 2.15.
        let diagonal = convex_hull(&[[1.5, 0.8], [0.8, 1.5], [1.5, 1.5]]);
        assert!(!convex_polygons_meet(&square, &far));
        assert!(convex_polygons_meet(&square, &touching));
        assert!(Aabb::around(square.clone()).meets(&Aabb::around(diagonal.clone())));
        assert!(!convex_polygons_meet(&square, &diagonal));
        let segment = [[-1.0, 0.5], [3.0, 0.5]];
        assert!(convex_polygons_meet(&square, &segment));
        assert!(!convex_polygons_meet(&far, &[[0.0, 2.0], [4.0, 2.0]]));
    }
}
