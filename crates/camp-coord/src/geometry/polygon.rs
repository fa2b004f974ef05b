use super::{Point, VertexError, check_vertices, orient, strictly_between};

/// A simple polygon (an obstacle), stored counter-clockwise.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    vertices: Vec<Point>,
    /// No reflex vertex: then a segment misses the interior exactly when an axis separates
    /// them, which [`Polygon::blocks`] decides with fewer tests.
    convex: bool,
}

/// Why a list of points is not a simple polygon.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three vertices.
    #[error("a polygon needs at least three vertices, got {0}")]
    TooFew(usize),
    /// A vertex is not finite, or too far out.
    #[error(transparent)]
    Vertex(#[from] VertexError),
    /// All vertices on one line.
    #[error("the polygon has no area (its vertices are collinear)")]
    Flat,
    /// Two edges touch or cross other than at the vertex two neighbours share.
    #[error("edges {first} and {second} intersect: the polygon is not simple")]
    NotSimple {
        /// An edge, by the index of its first vertex.
        first: usize,
        /// Another.
        second: usize,
    },
}

impl Polygon {
    /// The simple polygon through `vertices` in either orientation (the last joins the first).
    pub fn new(mut vertices: Vec<Point>) -> Result<Self, PolygonError> {
        let n = vertices.len();
        if n < 3 {
            return Err(PolygonError::TooFew(n));
        }
        check_vertices(&vertices)?;
        let edge = |i: usize| (vertices[i], vertices[(i + 1) % n]);
        for i in 0..n {
            for j in i + 1..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                let (a, b) = edge(i);
                let (c, d) = edge(j);
                let meet = if adjacent {
                    // Neighbours share one vertex; they must not also overlap along a line.
                    let (shared, far_i, far_j) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                    far_i == shared
                        || far_j == shared
                        || (orient(far_i, shared, far_j) == 0.0
                            && !strictly_between(far_i, far_j, shared))
                } else {
                    segments_meet(a, b, c, d)
                };
                if meet {
                    return Err(PolygonError::NotSimple {
                        first: i,
                        second: j,
                    });
                }
            }
        }
        if (0..n).all(|i| orient(vertices[0], vertices[1], vertices[i]) == 0.0) {
            return Err(PolygonError::Flat);
        }
        // The orientation, exactly: at the lowest (then leftmost) vertex the polygon turns the
        // way it runs. (A floating-point area can have the wrong sign for a needle.)
        let low = (0..n)
            .min_by(|&a, &b| {
                let (p, q) = (vertices[a], vertices[b]);
                p[1].total_cmp(&q[1]).then(p[0].total_cmp(&q[0]))
            })
            .expect("at least three vertices");
        if orient(
            vertices[(low + n - 1) % n],
            vertices[low],
            vertices[(low + 1) % n],
        ) < 0.0
        {
            vertices.reverse();
        }
        let convex = (0..n).all(|i| {
            orient(
                vertices[(i + n - 1) % n],
                vertices[i],
                vertices[(i + 1) % n],
            ) >= 0.0
        });
        Ok(Polygon { vertices, convex })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    fn edges(&self) -> impl Iterator<Item = (Point, Point)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// Whether `p` lies on an edge or vertex.
    pub fn on_boundary(&self, p: Point) -> bool {
        self.edges()
            .any(|(a, b)| p == a || (orient(a, b, p) == 0.0 && strictly_between(a, b, p)))
    }

    /// Whether vertex `i` is strictly convex: the interior angle there is below 180 degrees.
    /// Only such vertices can start or end a blockage of a passing line of sight; at a reflex
    /// or straight vertex the line is blocked on both sides or crosses an edge.
    pub fn convex_at(&self, i: usize) -> bool {
        let n = self.vertices.len();
        let (u, v, w) = (
            self.vertices[(i + n - 1) % n],
            self.vertices[i],
            self.vertices[(i + 1) % n],
        );
        orient(u, v, w) > 0.0
    }

    /// The distance from the closed segment `a b` to the boundary, m (0 when they meet).
    pub fn distance_to_segment(&self, a: Point, b: Point) -> f64 {
        self.edges()
            .map(|(u, v)| {
                if segments_meet(a, b, u, v) {
                    0.0
                } else {
                    let d = |p, s, t| point_segment_distance(p, s, t);
                    d(a, u, v).min(d(b, u, v)).min(d(u, a, b)).min(d(v, a, b))
                }
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether `p` lies in the open interior (exact, by the crossing number with exact
    /// orientations).
    pub fn contains(&self, p: Point) -> bool {
        if self.on_boundary(p) {
            return false;
        }
        let mut inside = false;
        for (a, b) in self.edges() {
            // The edge crosses the horizontal ray to the right of p (half-open in y).
            if (a[1] > p[1]) != (b[1] > p[1]) {
                let side = orient(a, b, p);
                if (side > 0.0) == (b[1] > a[1]) {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// Whether the open segment from `a` to `b` meets the open interior: whether the polygon
    /// blocks the line of sight between robots at `a` and `b` (L1538). Grazing a vertex, running
    /// along an edge or ending on the boundary does not block.
    pub fn blocks(&self, a: Point, b: Point) -> bool {
        if a == b {
            return self.contains(a);
        }
        if self.convex {
            return !self.separated(a, b);
        }
        let n = self.vertices.len();
        for i in 0..n {
            let (u, v, w) = (
                self.vertices[(i + n - 1) % n],
                self.vertices[i],
                self.vertices[(i + 1) % n],
            );
            // A proper crossing of the edge v -> w enters the interior.
            let (s1, s2) = (orient(a, b, v), orient(a, b, w));
            let (s3, s4) = (orient(v, w, a), orient(v, w, b));
            if opposite(s1, s2) && opposite(s3, s4) {
                return true;
            }
            // Through the vertex v: it enters if either direction along the segment points
            // strictly into the interior angle at v.
            if s1 == 0.0 && strictly_between(a, b, v) && (into(u, v, w, a) || into(u, v, w, b)) {
                return true;
            }
            // From an endpoint on the boundary, towards the other.
            for (end, other) in [(a, b), (b, a)] {
                if end == v && into(u, v, w, other) {
                    return true;
                }
                let on_edge = orient(v, w, end) == 0.0 && strictly_between(v, w, end);
                if on_edge && orient(v, w, other) > 0.0 {
                    return true;
                }
            }
        }
        // No boundary contact leads inside: the segment is inside entirely or not at all.
        [a, b].iter().any(|&p| self.contains(p))
    }
}

impl Polygon {
    /// For a convex polygon and `a != b`: whether a line separates the segment from the open
    /// interior, weakly. In the plane the candidates are the edges' lines (both ends on or
    /// outside one) and the segment's line (every vertex on or to one side of it).
    fn separated(&self, a: Point, b: Point) -> bool {
        if self
            .edges()
            .any(|(v, w)| orient(v, w, a) <= 0.0 && orient(v, w, b) <= 0.0)
        {
            return true;
        }
        let (mut left, mut right) = (false, false);
        for &v in &self.vertices {
            let side = orient(a, b, v);
            left |= side > 0.0;
            right |= side < 0.0;
        }
        !(left && right)
    }
}

/// Whether two orientations have strictly opposite signs (compared, not multiplied, so that
/// tiny values cannot underflow to zero).
fn opposite(x: f64, y: f64) -> bool {
    (x > 0.0 && y < 0.0) || (x < 0.0 && y > 0.0)
}

/// Whether the closed segments `ab` and `cd` share a point (exact).
fn segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if opposite(d1, d2) && opposite(d3, d4) {
        return true;
    }
    let on = |p: Point, q: Point, r: Point, side: f64| {
        side == 0.0 && (r == p || r == q || strictly_between(p, q, r))
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

/// The distance from `p` to the closed segment `s t`.
fn point_segment_distance(p: Point, s: Point, t: Point) -> f64 {
    let st = [t[0] - s[0], t[1] - s[1]];
    let sp = [p[0] - s[0], p[1] - s[1]];
    let length2 = st[0] * st[0] + st[1] * st[1];
    let f = if length2 == 0.0 {
        0.0
    } else {
        ((sp[0] * st[0] + sp[1] * st[1]) / length2).clamp(0.0, 1.0)
    };
    (sp[0] - f * st[0]).hypot(sp[1] - f * st[1])
}

/// Whether the direction from the vertex `v` towards `t` points strictly into the interior
/// angle at `v` of a counter-clockwise polygon with neighbours `u` (before) and `w` (after).
fn into(u: Point, v: Point, w: Point, t: Point) -> bool {
    let (left_of_in, left_of_out) = (orient(u, v, t) > 0.0, orient(v, w, t) > 0.0);
    let corner = orient(u, v, w);
    if corner > 0.0 {
        left_of_in && left_of_out
    } else if corner < 0.0 {
        left_of_in || left_of_out
    } else {
        left_of_in
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Polygon {
        Polygon::new(vec![[0.0, 0.0], [0.0, 2.0], [2.0, 2.0], [2.0, 0.0]]).unwrap()
    }

    #[test]
    fn the_square_is_stored_counter_clockwise_and_classifies_points() {
        let s = square();
        assert!(orient(s.vertices()[0], s.vertices()[1], s.vertices()[2]) > 0.0);
        assert!(s.contains([1.0, 1.0]));
        assert!(!s.contains([2.0, 1.0]) && s.on_boundary([2.0, 1.0]));
        assert!(!s.contains([3.0, 1.0]) && !s.on_boundary([3.0, 1.0]));
        assert!(s.on_boundary([0.0, 0.0]));
    }

    #[test]
    fn lines_of_sight_past_a_square() {
        let s = square();
        let cases = [
            ([-1.0, 1.0], [3.0, 1.0], true, "straight through"),
            ([-1.0, 3.0], [3.0, 3.0], false, "above"),
            ([-1.0, 2.0], [3.0, 2.0], false, "along the top edge"),
            (
                [-1.0, -1.0],
                [3.0, 3.0],
                true,
                "through two opposite corners",
            ),
            ([-1.0, 1.0], [1.0, 3.0], false, "grazing the corner (0, 2)"),
            ([0.0, 1.0], [2.0, 1.0], true, "a chord from edge to edge"),
            ([0.0, 0.0], [0.0, 2.0], false, "an edge itself"),
            ([0.0, 0.0], [2.0, 2.0], true, "a diagonal, corner to corner"),
            (
                [0.0, 1.0],
                [-1.0, 1.0],
                false,
                "leaving the boundary outward",
            ),
            ([0.5, 0.5], [1.5, 1.5], true, "wholly inside"),
            ([1.0, 2.0], [1.0, 5.0], false, "leaving the top edge upward"),
        ];
        for (a, b, blocked, what) in cases {
            assert_eq!(s.blocks(a, b), blocked, "{what}");
            assert_eq!(s.blocks(b, a), blocked, "{what}, reversed");
        }
    }

    #[test]
    fn a_reflex_corner_is_seen_into_only_through_its_wide_angle() {
        // An L: the reflex vertex at (1, 1).
        let l = crate::fixtures::l_shape();
        assert!(
            !l.blocks([3.0, 3.0], [1.0, 1.0]),
            "ends at the reflex vertex from outside"
        );
        assert!(
            l.blocks([3.0, 3.0], [0.5, 0.5]),
            "through the reflex vertex into the L"
        );
        assert!(
            !l.blocks([2.0, 1.0], [1.0, 2.0]),
            "across the notch, corner to corner"
        );
        assert!(l.blocks([2.0, 0.5], [0.5, 2.0]), "cuts the corner of the L");
    }

    #[test]
    fn a_needle_is_oriented_exactly() {
        // Nearly collinear: the floating-point shoelace area of this triangle is unreliable.
        for v in [
            vec![[5.0137, 7.0071], [8.5137, 7.5071], [12.0137, 8.0071]],
            vec![[12.0137, 8.0071], [8.5137, 7.5071], [5.0137, 7.0071]],
        ] {
            let p = Polygon::new(v).unwrap();
            assert!((0..3).all(|i| p.convex_at(i)), "{:?}", p.vertices());
        }
    }

    #[test]
    fn non_simple_and_degenerate_polygons_are_refused() {
        let bow = Polygon::new(vec![[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]]);
        assert!(
            matches!(bow, Err(PolygonError::NotSimple { .. })),
            "{bow:?}"
        );
        let flat = Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]);
        assert!(flat.is_err(), "{flat:?}");
        let spike = Polygon::new(vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]]);
        assert!(
            matches!(spike, Err(PolygonError::NotSimple { .. })),
            "{spike:?}"
        );
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0]]),
            Err(PolygonError::TooFew(2))
        );
    }
}
