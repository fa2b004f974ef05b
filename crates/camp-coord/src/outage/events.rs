//! Where one obstacle may start or stop blocking one link during a move: the events of a
//! (link, obstacle) pair.
//!
//! Between breakpoints both robots move affinely in the fraction `g`, and the line of sight
//! passes a convex vertex `w` exactly when `cross(r_i(g) - w, r_j(g) - w) = 0`, a quadratic in
//! `g`. Where it vanishes identically the line of sight pivots about `w` and changes where
//! either robot crosses the line of an edge at `w`; those crossings are events too.

use crate::geometry::{Aabb, Motion, Point, Polygon, cross, quadratic_roots};
use crate::world::World;

/// Roots this close (as a fraction) outside a piece of the move still count, clamped into it,
/// so that an event at a path vertex is not lost between the two pieces it touches.
const ROOT_WINDOW: f64 = 1e-9;

/// A quadratic whose coefficients are this small relative to its scale counts as vanishing.
const VANISHING: f64 = 1e-12;

/// A straight move of the whole group: robot `r` goes from arc length `x[r]` by `d[r]`.
#[derive(Debug, Default)]
pub(super) struct Move {
    pub x: Vec<f64>,
    pub d: Vec<f64>,
    /// Per robot: the fractions in (0, 1) where it passes a vertex of its path, ascending.
    pub breaks: Vec<Vec<f64>>,
    /// Per robot: a box around the part of its path the move sweeps.
    pub swept: Vec<Aabb>,
}

impl Move {
    /// Sets the move from `x` to `y` in `world`.
    pub fn set(&mut self, world: &World, x: &[f64], y: &[f64]) {
        self.x.clear();
        self.x.extend_from_slice(x);
        self.d.clear();
        self.d.extend(x.iter().zip(y).map(|(a, b)| b - a));
        self.breaks.resize_with(x.len(), Vec::new);
        self.swept.clear();
        for (r, path) in world.paths().iter().enumerate() {
            let (from, to) = (x[r], y[r]);
            path.breaks(from, to - from, &mut self.breaks[r]);
            let (lo, hi) = (from.min(to), from.max(to));
            let mut swept = Aabb::around([path.at(lo), path.at(hi)]);
            for (v, &l) in path.vertex_lengths().iter().enumerate() {
                if lo < l && l < hi {
                    swept.add(path.vertices()[v]);
                }
            }
            self.swept.push(swept);
        }
    }

    /// Robot `r`'s position a fraction `g` along the move.
    pub fn position(&self, world: &World, r: usize, g: f64) -> Point {
        world.paths()[r].at(self.x[r] + g * self.d[r])
    }

    /// Robot `r`'s affine motion over the piece of the move holding fraction `g`.
    fn motion(&self, world: &World, r: usize, g: f64) -> Motion {
        world.paths()[r].motion(self.x[r], self.d[r], g)
    }

    /// Appends to `out` each piece of the move over which robots `i` and `j` both move
    /// affinely, in order.
    pub fn pieces(&self, world: &World, (i, j): (usize, usize), out: &mut Vec<Piece>) {
        let (bi, bj) = (&self.breaks[i], &self.breaks[j]);
        let (mut a, mut b) = (0, 0);
        let mut g0 = 0.0;
        while g0 < 1.0 {
            let next_i = bi.get(a).copied().unwrap_or(1.0);
            let next_j = bj.get(b).copied().unwrap_or(1.0);
            let g1 = next_i.min(next_j).min(1.0);
            if g1 > g0 {
                let mid = 0.5 * (g0 + g1);
                let ends = [self.motion(world, i, mid), self.motion(world, j, mid)];
                out.push(Piece { g0, g1, ends });
            }
            a += usize::from(next_i <= g1);
            b += usize::from(next_j <= g1);
            g0 = g1;
        }
    }
}

/// A stretch `[g0, g1]` of a move over which a link's two robots move affinely, as `ends`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    pub g0: f64,
    pub g1: f64,
    ends: [Motion; 2],
}

impl Piece {
    /// Where the link starts or stops being longer than `range` (positive, finite) in the
    /// open `(lo, hi)` within this piece, ascending: the distance is closest at `g*`, where it
    /// is `d_min = |cross(D0, D1)| / |D1|` for the link's vector `D0 + g D1`, and equals the
    /// range at `g* +- sqrt(range^2 - d_min^2) / |D1|`. Written about the closest approach,
    /// the roots keep their accuracy where the range is tangent to the move (a double root).
    pub fn range_events(&self, (lo, hi): (f64, f64), range: f64) -> [Option<f64>; 2] {
        let [mi, mj] = self.ends;
        let d0 = [mj.a[0] - mi.a[0], mj.a[1] - mi.a[1]];
        let d1 = [mj.b[0] - mi.b[0], mj.b[1] - mi.b[1]];
        let speed = d1[0].hypot(d1[1]);
        if speed == 0.0 {
            return [None; 2];
        }
        let closest = -(d0[0] * d1[0] + d0[1] * d1[1]) / (speed * speed);
        let d_min = cross(d0, d1).abs() / speed;
        if d_min > range {
            return [None; 2];
        }
        let half = ((range - d_min) * (range + d_min)).sqrt() / speed;
        [closest - half, closest + half].map(|g| (g > lo && g < hi).then_some(g))
    }
}

/// Pushes to `out` every event in (0, 1) of a link moving through `pieces` and `polygon`
/// (whose strictly convex vertices `convex` marks), in no order.
pub(super) fn pair_events(
    pieces: &[Piece],
    polygon: &Polygon,
    convex: &[bool],
    out: &mut Vec<f64>,
) {
    for &Piece { g0, g1, ends } in pieces {
        piece_events(&ends, polygon, convex, &mut |g| {
            if g >= g0 - ROOT_WINDOW && g <= g1 + ROOT_WINDOW {
                let g = g.clamp(g0, g1);
                if g > 0.0 && g < 1.0 {
                    out.push(g);
                }
            }
        });
    }
}

/// Calls `push` with every fraction (unclamped) at which the sight line between the moving
/// `ends` passes a convex vertex of `polygon`, or pivots across an edge's line about one.
fn piece_events(
    ends: &[Motion; 2],
    polygon: &Polygon,
    convex: &[bool],
    push: &mut impl FnMut(f64),
) {
    let [mi, mj] = *ends;
    let vertices = polygon.vertices();
    let m = vertices.len();
    let edge = |e: usize| (vertices[e], vertices[(e + 1) % m]);
    for (n, &w) in vertices.iter().enumerate() {
        if !convex[n] {
            continue;
        }
        let p = [mi.a[0] - w[0], mi.a[1] - w[1]];
        let q = [mj.a[0] - w[0], mj.a[1] - w[1]];
        let c0 = cross(p, q);
        let c1 = cross(p, mj.b) + cross(mi.b, q);
        let c2 = cross(mi.b, mj.b);
        for g in quadratic_roots(c0, c1, c2) {
            if sight_passes(mi.at(g), mj.at(g), w) {
                push(g);
            }
        }
        let scale = (size(p) + size(mi.b)) * (size(q) + size(mj.b));
        if c0.abs().max(c1.abs()).max(c2.abs()) <= VANISHING * scale {
            // The line of sight pivots about w: it changes where either robot crosses the
            // line of an edge at w.
            for e in [(n + m - 1) % m, n] {
                edge_crossings(edge(e), ends, push);
            }
        }
    }
}

/// Whether `w`, collinear with `a` and `b`, lies between them (with a little slack: an extra
/// event costs one test, a missed one an outage).
fn sight_passes(a: Point, b: Point, w: Point) -> bool {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let length2 = ab[0] * ab[0] + ab[1] * ab[1];
    if length2 == 0.0 {
        return true;
    }
    let lambda = ((w[0] - a[0]) * ab[0] + (w[1] - a[1]) * ab[1]) / length2;
    (-1e-9..=1.0 + 1e-9).contains(&lambda)
}

/// Pushes where either moving end crosses the line of `edge` (linear in the fraction).
fn edge_crossings(edge: (Point, Point), ends: &[Motion; 2], push: &mut impl FnMut(f64)) {
    let (v, w) = edge;
    let e = [w[0] - v[0], w[1] - v[1]];
    for end in ends {
        let slope = cross(e, end.b);
        if slope != 0.0 {
            push(-cross(e, [end.a[0] - v[0], end.a[1] - v[1]]) / slope);
        }
    }
}

/// The max-norm: within a factor sqrt(2) of the length, which a tolerance does not mind.
fn size(v: Point) -> f64 {
    v[0].abs().max(v[1].abs())
}
