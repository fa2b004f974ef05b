//! Planar geometry for line-of-sight connectivity: paths walked by arc length, simple polygons,
//! and the exact test of whether a segment sees through an obstacle.
//!
//! Every decision about position relative to a line is the exact orientation predicate of
//! Shewchuk (`robust::orient2d`) on the input coordinates, so tangencies, segments through
//! vertices and segments along edges are decided correctly rather than by a tolerance.

mod hull;
mod polygon;
mod polyline;

pub use hull::{Aabb, convex_hull, convex_polygons_meet};
pub use polygon::{Polygon, PolygonError};
pub use polyline::{Motion, Polyline, PolylineError};

/// A point in the plane, metres.
pub type Point = [f64; 2];

/// The orientation of `c` relative to the directed line `a -> b`: positive if `c` is to the
/// left, negative to the right, zero exactly when the three are collinear.
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    let p = |q: Point| robust::Coord { x: q[0], y: q[1] };
    robust::orient2d(p(a), p(b), p(c))
}

/// The cross product `u x v` of two vectors.
pub fn cross(u: Point, v: Point) -> f64 {
    u[0] * v[1] - u[1] * v[0]
}

/// The real roots of `c0 + c1 g + c2 g^2`, in no order (the linear root when `c2 == 0`; none
/// when the polynomial is constant). Stable: the root of larger magnitude is computed without
/// cancellation and the other from the product of roots.
pub fn quadratic_roots(c0: f64, c1: f64, c2: f64) -> impl Iterator<Item = f64> {
    let mut roots = [f64::NAN; 2];
    if c2 == 0.0 {
        if c1 != 0.0 {
            roots[0] = -c0 / c1;
        }
    } else {
        let disc = c1 * c1 - 4.0 * c2 * c0;
        if disc >= 0.0 {
            let q = -0.5 * (c1 + disc.sqrt().copysign(c1));
            roots[0] = q / c2;
            if q != 0.0 {
                roots[1] = c0 / q;
            }
        }
    }
    roots.into_iter().filter(|r| r.is_finite())
}

/// The largest coordinate a path or obstacle may have, m (on either axis, either sign). At
/// 1e6 m a double still resolves 1e-10 m, four orders of magnitude below the clearance a path
/// keeps from an obstacle ([`crate::world::MIN_CLEARANCE`]), so the predicates and the exact
/// planner's programs keep their meaning; far beyond it they do not (a scenario scaled by 1e8
/// defeats the solver, and by 1e80 the outage detector).
pub const MAX_COORDINATE: f64 = 1e6;

/// Why a vertex cannot be a point of camp's plane.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum VertexError {
    /// A coordinate is infinite or NaN.
    #[error("vertex {index} has a non-finite coordinate {point:?}")]
    NotFinite {
        /// Which vertex.
        index: usize,
        /// Its coordinates.
        point: Point,
    },
    /// A coordinate is larger than [`MAX_COORDINATE`] in magnitude.
    #[error("vertex {index} at {point:?} lies beyond +-{MAX_COORDINATE:e} m on an axis")]
    TooFar {
        /// Which vertex.
        index: usize,
        /// Its coordinates.
        point: Point,
    },
}

/// The first vertex that is not finite or lies beyond [`MAX_COORDINATE`].
fn check_vertices(points: &[Point]) -> Result<(), VertexError> {
    for (index, &point) in points.iter().enumerate() {
        if !point.iter().all(|c| c.is_finite()) {
            return Err(VertexError::NotFinite { index, point });
        }
        if point.iter().any(|c| c.abs() > MAX_COORDINATE) {
            return Err(VertexError::TooFar { index, point });
        }
    }
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(c0: f64, c1: f64, c2: f64) -> Vec<f64> {
        let mut r: Vec<f64> = quadratic_roots(c0, c1, c2).collect();
        r.sort_by(f64::total_cmp);
        r
    }

    #[test]
    fn quadratic_roots_are_found_without_cancellation() {
        assert_eq!(sorted(2.0, -3.0, 1.0), vec![1.0, 2.0]);
        assert_eq!(sorted(1.0, 2.0, 0.0), vec![-0.5]);
        assert!(sorted(1.0, 0.0, 1.0).is_empty());
        assert!(sorted(1.0, 0.0, 0.0).is_empty());
        // Roots 1e-9 and 1e9: the naive formula loses the small one entirely.
        let r = sorted(1.0, -(1e9 + 1e-9), 1.0);
        assert!(
            (r[0] - 1e-9).abs() < 1e-24 && (r[1] - 1e9).abs() < 1e-6,
            "{r:?}"
        );
        // A double root at zero.
        assert_eq!(sorted(0.0, 0.0, 3.0), vec![0.0]);
    }
}
