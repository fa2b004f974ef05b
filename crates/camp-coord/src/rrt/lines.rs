//! The tree's segments as lines (start `a`, direction `b - a`, squared length) in one flat
//! array, measured against a query [`LANES`] at a time.
//!
//! A block holds [`LANES`] segments coordinate by coordinate (`a[0]` of each, then `a[1]` of
//! each, ..., then the directions likewise), so one pass measures them all with SIMD and
//! independent sums. Each lane runs exactly the operations of one segment measured alone, in the
//! same order, so the parameter and distance do not depend on the layout.

/// Segments per block.
pub(super) const LANES: usize = 8;

/// Coordinates summed between two checks of the distances against the bound.
const CHUNK: usize = 8;

/// Segments in blocks of [`LANES`].
pub(super) struct Lines {
    dimension: usize,
    /// Per block, the starts' coordinates then the directions', `LANES` numbers per coordinate.
    blocks: Vec<f64>,
    /// Each segment's squared length, and zeros to the end of the last block.
    lengths2: Vec<f64>,
    len: usize,
}

/// Where along each segment of a block its point nearest to a query lies (clamped parameter),
/// and the squared distances.
pub(super) struct Measured {
    pub(super) t: [f64; LANES],
    pub(super) distance2: [f64; LANES],
}

impl Lines {
    pub(super) fn new(dimension: usize) -> Self {
        Lines {
            dimension,
            blocks: Vec::new(),
            lengths2: Vec::new(),
            len: 0,
        }
    }

    /// The number of segments.
    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// Adds the segment from `a` to `b`.
    pub(super) fn push(&mut self, a: &[f64], b: &[f64]) {
        let (block, lane) = (self.len / LANES, self.len % LANES);
        let width = self.dimension * LANES;
        if lane == 0 {
            self.blocks.resize(self.blocks.len() + 2 * width, 0.0);
            self.lengths2.resize(self.lengths2.len() + LANES, 0.0);
        }
        let (starts, directions) =
            self.blocks[2 * width * block..][..2 * width].split_at_mut(width);
        let mut length2 = 0.0;
        for (k, (&p, &q)) in a.iter().zip(b).enumerate() {
            starts[k * LANES + lane] = p;
            directions[k * LANES + lane] = q - p;
            length2 += (q - p) * (q - p);
        }
        self.lengths2[self.len] = length2;
        self.len += 1;
    }

    /// Segment `s`'s squared length.
    pub(super) fn length2(&self, s: usize) -> f64 {
        self.lengths2[s]
    }

    /// The segments of block `block` measured against `y`, or `None` once every one of them is
    /// at least `bound` away (squared). A lane past the last segment measures a point segment
    /// at the origin.
    pub(super) fn measure(&self, block: usize, y: &[f64], bound: f64) -> Option<Measured> {
        let width = self.dimension * LANES;
        let (starts, directions) = self.blocks[2 * width * block..][..2 * width].split_at(width);
        let (starts, directions) = (
            starts.as_chunks::<LANES>().0,
            directions.as_chunks::<LANES>().0,
        );
        let lengths2 = &self.lengths2[LANES * block..][..LANES];
        let mut ay_ab = [0.0; LANES];
        for ((a, q), &z) in starts.iter().zip(directions).zip(y) {
            for ((s, &p), &q) in ay_ab.iter_mut().zip(a).zip(q) {
                *s += (z - p) * q;
            }
        }
        let mut t = [0.0; LANES];
        for ((t, &s), &ab2) in t.iter_mut().zip(&ay_ab).zip(lengths2) {
            if ab2 > 0.0 {
                *t = (s / ab2).clamp(0.0, 1.0);
            }
        }
        let mut distance2 = [0.0; LANES];
        let chunks = starts.chunks(CHUNK).zip(directions.chunks(CHUNK));
        for ((a, q), y) in chunks.zip(y.chunks(CHUNK)) {
            for ((a, q), &z) in a.iter().zip(q).zip(y) {
                for (((d, &p), &q), &t) in distance2.iter_mut().zip(a).zip(q).zip(&t) {
                    let c = p + t * q - z;
                    *d += c * c;
                }
            }
            // The sums only grow: their terms are never negative.
            if distance2.iter().all(|&d| d >= bound) {
                return None;
            }
        }
        Some(Measured { t, distance2 })
    }
}
