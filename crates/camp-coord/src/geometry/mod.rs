//! Planar geometry for line-of-sight connectivity: paths walked by arc length, simple polygons,
//! and the exact test of whether a segment sees through an obstacle.
//!
//! Every decision about position relative to a line is the exact orientation predicate of
//! Shewchuk (`robust::orient2d`) on the input coordinates, so tangencies, segments through
//! vertices and segments along edges are decided correctly rather than by a tolerance.

mod polygon;
mod polyline;

pub use polygon::{Polygon, PolygonError};
pub use polyline::{Polyline, PolylineError};

/// A point in the plane, metres.
pub type Point = [f64; 2];

/// The orientation of `c` relative to the directed line `a -> b`: positive if `c` is to the
/// left, negative to the right, zero exactly when the three are collinear.
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    let p = |q: Point| robust::Coord { x: q[0], y: q[1] };
    robust::orient2d(p(a), p(b), p(c))
}

/// The first point with an infinite or NaN coordinate.
fn first_non_finite(points: &[Point]) -> Option<usize> {
    points.iter().position(|p| !p.iter().all(|c| c.is_finite()))
}

/// Whether `p`, known to be collinear with `a != b`, lies strictly between them. Exact: it
/// compares x coordinates, or y coordinates for a vertical segment.
fn strictly_between(a: Point, b: Point, p: Point) -> bool {
    let axis = usize::from(a[0] == b[0]);
    let (lo, hi) = if a[axis] < b[axis] {
        (a[axis], b[axis])
    } else {
        (b[axis], a[axis])
    };
    lo < p[axis] && p[axis] < hi
}
