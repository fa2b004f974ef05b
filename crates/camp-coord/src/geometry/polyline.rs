use super::{Point, VertexError, check_vertices};

/// A path through the plane, walked by arc length.
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    vertices: Vec<Point>,
    /// Arc length at each vertex; the first is 0.
    lengths: Vec<f64>,
}

/// Why a list of points is not a path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolylineError {
    /// Fewer than two vertices.
    #[error("a path needs at least two vertices, got {0}")]
    TooShort(usize),
    /// A vertex is not finite, or too far out.
    #[error(transparent)]
    Vertex(#[from] VertexError),
    /// Two consecutive vertices coincide.
    #[error("vertices {index} and {} coincide at {point:?}", index + 1)]
    Repeated {
        /// The first of the two.
        index: usize,
        /// Where.
        point: Point,
    },
}

impl Polyline {
    /// The path through `vertices`, in order.
    pub fn new(vertices: Vec<Point>) -> Result<Self, PolylineError> {
        if vertices.len() < 2 {
            return Err(PolylineError::TooShort(vertices.len()));
        }
        check_vertices(&vertices)?;
        let mut lengths = Vec::with_capacity(vertices.len());
        lengths.push(0.0);
        for (index, w) in vertices.windows(2).enumerate() {
            let step = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
            if step == 0.0 {
                return Err(PolylineError::Repeated { index, point: w[0] });
            }
            lengths.push(lengths[index] + step);
        }
        Ok(Polyline { vertices, lengths })
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// The arc length at each vertex.
    pub fn vertex_lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// The total length, m.
    pub fn length(&self) -> f64 {
        self.lengths[self.lengths.len() - 1]
    }

    /// The segment that holds arc length `s` (clamped to the path): the index of its first
    /// vertex. A vertex belongs to the segment it starts, except the last.
    pub fn segment_at(&self, s: f64) -> usize {
        let last = self.vertices.len() - 2;
        self.lengths
            .partition_point(|&l| l <= s)
            .saturating_sub(1)
            .min(last)
    }

    /// The point at arc length `s`, clamped to `[0, length]`: at a vertex (the ends
    /// included), exactly that vertex, so a line of sight the scenario draws grazing still
    /// grazes there.
    pub fn at(&self, s: f64) -> Point {
        let s = s.clamp(0.0, self.length());
        let i = self.segment_at(s);
        let (a, b) = (self.vertices[i], self.vertices[i + 1]);
        let f = (s - self.lengths[i]) / (self.lengths[i + 1] - self.lengths[i]);
        if f == 1.0 {
            return b;
        }
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    }
}

/// A robot's motion `a + g b` along one segment of its path, for a fraction `g` of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Where the line of the motion is at `g = 0`.
    pub a: Point,
    /// The velocity per unit fraction.
    pub b: Point,
}

impl Motion {
    /// The position at fraction `g`.
    pub fn at(&self, g: f64) -> Point {
        [self.a[0] + g * self.b[0], self.a[1] + g * self.b[1]]
    }
}

impl Polyline {
    /// For a move from arc length `s` by `d`: the fractions of the move in (0, 1) where the
    /// robot passes a vertex, ascending, written to `out`. Between them it moves affinely.
    pub fn breaks(&self, s: f64, d: f64, out: &mut Vec<f64>) {
        out.clear();
        let (lo, hi) = (s.min(s + d), s.max(s + d));
        out.extend(
            self.lengths
                .iter()
                .filter(|&&l| lo < l && l < hi)
                .map(|&l| (l - s) / d),
        );
        if d < 0.0 {
            out.reverse();
        }
    }

    /// For a move from arc length `s` by `d`: the affine motion over the piece between breaks
    /// that holds fraction `g`.
    pub fn motion(&self, s: f64, d: f64, g: f64) -> Motion {
        let seg = self.segment_at(s + g * d);
        let (p, q) = (self.vertices[seg], self.vertices[seg + 1]);
        let length = self.lengths[seg + 1] - self.lengths[seg];
        let u = [(q[0] - p[0]) / length, (q[1] - p[1]) / length];
        let offset = s - self.lengths[seg];
        Motion {
            a: [p[0] + offset * u[0], p[1] + offset * u[1]],
            b: [d * u[0], d * u[1]],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_l_shaped_path_is_walked_by_arc_length() {
        let path = Polyline::new(vec![[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]).unwrap();
        assert_eq!(path.length(), 7.0);
        assert_eq!(path.at(1.5), [1.5, 0.0]);
        assert_eq!(path.at(3.0), [3.0, 0.0]);
        assert_eq!(path.at(5.0), [3.0, 2.0]);
        assert_eq!(path.at(-1.0), [0.0, 0.0]);
        assert_eq!(path.at(99.0), [3.0, 4.0]);
        assert_eq!(path.segment_at(3.0), 1);
        assert_eq!(path.segment_at(7.0), 1);
    }

    #[test]
    fn a_move_is_affine_between_the_vertices_it_passes() {
        let path = Polyline::new(vec![[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]).unwrap();
        let mut breaks = Vec::new();
        path.breaks(1.0, 4.0, &mut breaks);
        assert_eq!(breaks, vec![0.5]);
        path.breaks(5.0, -4.0, &mut breaks);
        assert_eq!(breaks, vec![0.5]);
        path.breaks(0.0, 3.0, &mut breaks);
        assert!(breaks.is_empty(), "ending on a vertex is not passing it");
        for (s, d) in [(1.0, 4.0), (5.0, -4.0)] {
            for g in [0.1, 0.4, 0.6, 0.9] {
                let m = path.motion(s, d, g);
                let (p, q) = (m.at(g), path.at(s + g * d));
                assert!((p[0] - q[0]).abs() < 1e-12 && (p[1] - q[1]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn bad_paths_are_named() {
        assert_eq!(
            Polyline::new(vec![[0.0, 0.0]]),
            Err(PolylineError::TooShort(1))
        );
        assert!(matches!(
            Polyline::new(vec![[0.0, 0.0], [f64::NAN, 1.0]]),
            Err(PolylineError::Vertex(VertexError::NotFinite {
                index: 1,
                ..
            }))
        ));
        // Beyond MAX_COORDINATE the predicates lose their meaning: refused, the bound itself not.
        assert!(matches!(
            Polyline::new(vec![[0.0, 0.0], [10.0, 1e15]]),
            Err(PolylineError::Vertex(VertexError::TooFar { index: 1, .. }))
        ));
        assert!(Polyline::new(vec![[-1e6, 0.0], [10.0, 1e6]]).is_ok());
        assert!(matches!(
            Polyline::new(vec![[0.0, 0.0], [1.0, 1.0], [1.0, 1.0]]),
            Err(PolylineError::Repeated { index: 1, .. })
        ));
    }
}
