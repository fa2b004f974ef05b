//! The restricted problem of Definition 6.4.1: straight parallel paths walked the same way,
//! every obstacle inside one corridor, local connectivity. In the frame whose x axis is the
//! common direction, robot `k` (counted from below) is at `(origin_k + s_k, offset_k)`, and
//! the line of sight of a link `{i, j}` passes an obstacle vertex `w` on the left exactly when
//! `(1 - a) X_i + a X_j < w_x` with `a = (w_y - y_i) / (y_j - y_i)`: a linear inequality in
//! `s`, whose slack is the horizontal clearance in metres.

use crate::geometry::{Point, convex_hull, convex_polygons_meet, orient};
use crate::world::World;

/// How far a path may stray from straight, or from parallel to robot 0's over its length, as
/// a fraction of the longest path (beyond the coordinates' rounding), and still qualify: user
/// coordinates carry rounding. What an instance does stray is its model error, and every
/// certified clearance exceeds its effect on a line of sight (the slack programs'
/// resolution), so the model cannot turn a certified configuration into an outage.
pub const STRAIGHT: f64 = 1e-10;

/// The rounding a row's slack carries, as a fraction of the largest coordinate: the rows are
/// built in a rotated frame, some tens of ulps off at most.
const ROUNDING: f64 = 1e-14;

/// Why a world is not an instance of the restricted problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NotRestricted {
    /// Links by a radio budget, which its cells (bounded by lines of sight) do not follow.
    #[error(
        "its links are by radio ([radio]); the exact method decides links by line of sight \
         only: plan with the RRT (--method rrt)"
    )]
    Radio,
    /// A path with a vertex off the line between its ends.
    #[error(
        "robot {robot}'s path is not straight: vertex {vertex} is {off_m} m off the line \
         through its ends (the exact method needs straight parallel paths, Definition 6.4.1)"
    )]
    Bent {
        /// The robot.
        robot: usize,
        /// The vertex.
        vertex: usize,
        /// How far off, m.
        off_m: f64,
    },
    /// A path along one line that turns back on it.
    #[error(
        "robot {robot}'s path turns back at vertex {vertex}: it is no further along the line \
         than the vertex before (the exact method needs straight paths walked one way, \
         Definition 6.4.1)"
    )]
    TurnsBack {
        /// The robot.
        robot: usize,
        /// The vertex.
        vertex: usize,
    },
    /// A path not parallel to robot 0's, or walked the other way.
    #[error(
        "robot {robot}'s path is at {angle_deg:.6} degrees to robot 0's; the exact method needs \
         parallel paths walked the same way (Definition 6.4.1)"
    )]
    NotParallel {
        /// The robot.
        robot: usize,
        /// The angle between the directions, degrees.
        angle_deg: f64,
    },
    /// Two paths on one line.
    #[error(
        "robots {first} and {second} share the line at offset {offset_m} m; parallel paths \
         need distinct offsets"
    )]
    SameLine {
        /// The earlier robot.
        first: usize,
        /// The later one.
        second: usize,
        /// The offset across the direction of travel, m.
        offset_m: f64,
    },
    /// Robots not listed in the order of their paths across the direction of travel.
    #[error(
        "robot {robot} is out of order: list the robots by their paths' offset across the \
         direction of travel (bottom to top or top to bottom), as local connectivity \
         (Definition 6.4.1) links each robot to its neighbours in the list"
    )]
    Unordered {
        /// The first robot out of order.
        robot: usize,
    },
    /// An obstacle across a path's line (even beyond the path's ends).
    #[error(
        "obstacle {obstacle} reaches the line of robot {robot}'s path (offset {offset_m} m); the \
         exact method needs every obstacle strictly inside one corridor between neighbouring paths"
    )]
    AcrossPath {
        /// The obstacle.
        obstacle: usize,
        /// The robot whose line it reaches.
        robot: usize,
        /// That line's offset, m.
        offset_m: f64,
    },
    /// More obstacles can meet one link than a cell can record.
    #[error(
        "{count} obstacles can block the link between robots {first} and {second}; the exact \
         method handles at most {MAX_PER_LINK} (its cells grow as 2^count)"
    )]
    Crowded {
        /// The lower robot of the link (scenario index).
        first: usize,
        /// The upper one.
        second: usize,
        /// How many obstacles.
        count: usize,
    },
}

/// At most this many obstacles may meet one link: a cell records its side of each in a bit.
pub const MAX_PER_LINK: usize = 64;

/// One inequality `a s_i + b s_j + t <= c` of a cell, `t` the common slack: the line of sight
/// of link `{i, j}` passing one vertex of an obstacle on one side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// The lower robot (from below) and its coefficient.
    pub i: usize,
    /// Coefficient of `s_i`.
    pub a: f64,
    /// The upper robot.
    pub j: usize,
    /// Coefficient of `s_j`.
    pub b: f64,
    /// The bound.
    pub c: f64,
    /// The obstacle, by its index in [`Restricted::obstacles`].
    pub obstacle: usize,
    /// Whether the line of sight passes it on the left.
    pub left: bool,
}

impl Row {
    /// The slack `c - a s_i - b s_j` at `s`.
    pub fn slack(&self, s: &[f64]) -> f64 {
        self.c - self.a * s[self.i] - self.b * s[self.j]
    }
}

/// A link the topologies of Definition 6.4.1 may use: `{k, k+1}` or `{k, k+2}`, robots
/// counted from below, with the obstacles its line of sight can meet.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The lower robot, from below.
    pub lo: usize,
    /// The upper robot.
    pub hi: usize,
    /// The obstacles (indices into [`Restricted::obstacles`]) some line of sight of this link
    /// meets; the side of each is one bit of a cell's mask.
    pub obstacles: Vec<usize>,
    /// For a hop, where each of its obstacles sits for the neighbour links it spans: the
    /// corridor offset (0 or 1 above `lo`) and the obstacle's slot in that link, if it can meet
    /// it. Empty for a neighbour link.
    slots: Vec<(usize, Option<usize>)>,
    /// `rows[r][side]`: the inequalities keeping the line of sight on `side` (0 right, 1
    /// left) of obstacle `obstacles[r]`, one per vertex of its convex hull.
    rows: Vec<[Vec<Row>; 2]>,
}

impl Link {
    /// The inequalities of a mask: bit `r` set keeps the line of sight left of obstacle `r`,
    /// for the obstacles whose bit in `known` is set.
    pub fn rows(&self, mask: u64, known: u64) -> impl Iterator<Item = &Row> {
        self.rows
            .iter()
            .enumerate()
            .filter(move |(r, _)| known >> r & 1 == 1)
            .flat_map(move |(r, sides)| sides[(mask >> r & 1) as usize].iter())
    }
}

/// An obstacle in the rotated frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its index in the world.
    pub index: usize,
    /// The corridor it lies in (between robots `c` and `c + 1` from below), if any: obstacles
    /// below or above every path never meet a line of sight.
    pub corridor: Option<usize>,
    /// Its convex hull, rotated.
    pub hull: Vec<Point>,
    /// Its vertices, as the world gives them: sides at the ends are decided on them exactly.
    pub vertices: Vec<Point>,
}

/// A world that is an instance of the restricted problem, in the rotated frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Restricted {
    /// `order[k]` is the world's index of the `k`-th robot from below.
    pub order: Vec<usize>,
    /// Each path's offset across the direction of travel, increasing, m.
    pub offset: Vec<f64>,
    /// Where each path starts along the direction of travel, m.
    pub origin: Vec<f64>,
    /// Each path's length, m: the box of configurations.
    pub length: Vec<f64>,
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The least slack a certified configuration has, m: above the rows' rounding and the
    /// instance's model error (how far its paths stray from straight and parallel).
    pub resolution: f64,
    /// The near links `{k, k+1}` at `0..N-1`, then the hops `{k, k+2}`.
    links: Vec<Link>,
    /// The world's start and goal positions, unrotated, from below: the sides of the lines of
    /// sight there are decided exactly on them.
    ends: [Vec<Point>; 2],
}

impl Restricted {
    /// The restricted instance `world` is, or what keeps it from being one.
    pub fn new(world: &World) -> Result<Self, NotRestricted> {
        if world.radio().is_some() {
            return Err(NotRestricted::Radio);
        }
        let paths = world.paths();
        let first = |r: usize| paths[r].vertices()[0];
        let last = |r: usize| *paths[r].vertices().last().expect("a path has two vertices");
        let direction = |r: usize| {
            let (a, b) = (first(r), last(r));
            let d = [b[0] - a[0], b[1] - a[1]];
            let n = d[0].hypot(d[1]);
            [d[0] / n, d[1] / n]
        };
        let longest = paths.iter().map(|p| p.length()).fold(0.0, f64::max);
        let magnitude = world
            .obstacles()
            .iter()
            .flat_map(|o| o.vertices())
            .chain(paths.iter().flat_map(|p| p.vertices()))
            .flat_map(|p| p.map(f64::abs))
            .fold(longest, f64::max);
        let tolerance = STRAIGHT * longest + ROUNDING * magnitude;
        let mut stray = 0.0_f64;
        for (robot, path) in paths.iter().enumerate() {
            let a = first(robot);
            let d = direction(robot);
            let mut along = f64::NEG_INFINITY;
            for (vertex, w) in path.vertices().iter().enumerate() {
                let v = [w[0] - a[0], w[1] - a[1]];
                let off_m = (d[0] * v[1] - d[1] * v[0]).abs();
                let here = d[0] * v[0] + d[1] * v[1];
                stray = stray.max(off_m);
                if off_m > tolerance {
                    return Err(NotRestricted::Bent {
                        robot,
                        vertex,
                        off_m,
                    });
                }
                if here <= along {
                    return Err(NotRestricted::TurnsBack { robot, vertex });
                }
                along = here;
            }
        }
        let u = direction(0);
        for (robot, path) in paths.iter().enumerate().skip(1) {
            let d = direction(robot);
            let (sin, cos) = (u[0] * d[1] - u[1] * d[0], u[0] * d[0] + u[1] * d[1]);
            let off_m = sin.abs() * path.length();
            stray = stray.max(off_m);
            if off_m > tolerance || cos < 0.0 {
                return Err(NotRestricted::NotParallel {
                    robot,
                    angle_deg: sin.atan2(cos).to_degrees().abs(),
                });
            }
        }
        // The frame (u, v) is u turned a quarter to the left, so orientations are preserved.
        let rotate = |p: Point| [u[0] * p[0] + u[1] * p[1], u[0] * p[1] - u[1] * p[0]];
        let offsets: Vec<f64> = (0..paths.len()).map(|r| rotate(first(r))[1]).collect();
        let increasing = offsets.len() < 2 || offsets[1] > offsets[0];
        for r in 1..offsets.len() {
            if offsets[r] == offsets[r - 1] {
                return Err(NotRestricted::SameLine {
                    first: r - 1,
                    second: r,
                    offset_m: offsets[r],
                });
            }
            if (offsets[r] > offsets[r - 1]) != increasing {
                return Err(NotRestricted::Unordered { robot: r });
            }
        }
        let order: Vec<usize> = if increasing {
            (0..paths.len()).collect()
        } else {
            (0..paths.len()).rev().collect()
        };
        let offset: Vec<f64> = order.iter().map(|&r| offsets[r]).collect();
        let mut obstacles = Vec::with_capacity(world.obstacles().len());
        for (index, o) in world.obstacles().iter().enumerate() {
            let hull = convex_hull(&o.vertices().iter().map(|&p| rotate(p)).collect::<Vec<_>>());
            let (low, high) = hull
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                    (l.min(p[1]), h.max(p[1]))
                });
            if let Some(k) = (0..offset.len()).find(|&k| low <= offset[k] && offset[k] <= high) {
                return Err(NotRestricted::AcrossPath {
                    obstacle: index,
                    robot: order[k],
                    offset_m: offsets[order[k]],
                });
            }
            let corridor = (0..offset.len().saturating_sub(1))
                .find(|&c| offset[c] < low && high < offset[c + 1]);
            obstacles.push(Obstacle {
                index,
                corridor,
                hull,
                vertices: o.vertices().to_vec(),
            });
        }
        let origin: Vec<f64> = order.iter().map(|&r| rotate(first(r))[0]).collect();
        let length: Vec<f64> = order.iter().map(|&r| paths[r].length()).collect();
        // A robot off its model position by `stray` moves a line of sight at an obstacle's
        // height by up to `stray` times one plus the line's slant (along over across).
        let along = (0..order.len())
            .map(|k| origin[k] + length[k])
            .fold(f64::NEG_INFINITY, f64::max)
            - origin.iter().copied().fold(f64::INFINITY, f64::min);
        let gap = offset
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let slant = if gap.is_finite() { along / gap } else { 0.0 };
        let mut restricted = Restricted {
            ends: [
                order.iter().map(|&r| first(r)).collect(),
                order.iter().map(|&r| last(r)).collect(),
            ],
            order,
            offset,
            origin,
            length,
            obstacles,
            resolution: (ROUNDING * magnitude).max(4.0 * stray * (1.0 + slant)),
            links: Vec::new(),
        };
        let n = restricted.robots();
        let pairs = (0..n.saturating_sub(1))
            .map(|k| (k, k + 1))
            .chain((0..n.saturating_sub(2)).map(|k| (k, k + 2)));
        // Neighbour links first: a hop refers to them.
        for (lo, hi) in pairs {
            let link = restricted.build_link(lo, hi)?;
            restricted.links.push(link);
        }
        Ok(restricted)
    }

    /// The length the slack programs are solved in units of: the longest path, m.
    pub fn scale(&self) -> f64 {
        self.length.iter().copied().fold(0.0, f64::max)
    }

    /// The number of robots.
    pub fn robots(&self) -> usize {
        self.order.len()
    }

    /// The number of corridors, `N - 1`.
    pub fn corridors(&self) -> usize {
        self.robots().saturating_sub(1)
    }

    /// A link by its index: `k` for `{k, k+1}`, then the hops.
    pub fn link(&self, id: usize) -> &Link {
        &self.links[id]
    }

    /// The link `{k, k+1}` across corridor `k`.
    pub fn near(&self, k: usize) -> &Link {
        &self.links[k]
    }

    /// The link `{k, k+2}` across corridors `k` and `k + 1`.
    pub fn hop(&self, k: usize) -> &Link {
        &self.links[self.corridors() + k]
    }

    /// The link `{lo, hi}`, `hi - lo` in `1..=2`, with the obstacles its lines of sight can
    /// meet: those in the corridors it spans whose hull meets the quadrilateral of all its
    /// lines of sight (conservatively: an obstacle kept needlessly only adds empty cells).
    fn build_link(&self, lo: usize, hi: usize) -> Result<Link, NotRestricted> {
        let end = |k: usize, s: f64| [self.origin[k] + s, self.offset[k]];
        let sweep = convex_hull(&[
            end(lo, 0.0),
            end(lo, self.length[lo]),
            end(hi, 0.0),
            end(hi, self.length[hi]),
        ]);
        let mut obstacles: Vec<usize> = (0..self.obstacles.len())
            .filter(|&o| {
                let ob = &self.obstacles[o];
                ob.corridor.is_some_and(|c| lo <= c && c < hi)
                    && convex_polygons_meet(&ob.hull, &sweep)
            })
            .collect();
        // In the order the robots meet them, so that a search over masks decides the sides of
        // the first obstacles first.
        let left_end = |o: &usize| {
            self.obstacles[*o]
                .hull
                .iter()
                .map(|p| p[0])
                .fold(f64::INFINITY, f64::min)
        };
        obstacles.sort_by(|a, b| left_end(a).total_cmp(&left_end(b)));
        if obstacles.len() > MAX_PER_LINK {
            return Err(NotRestricted::Crowded {
                first: self.order[lo],
                second: self.order[hi],
                count: obstacles.len(),
            });
        }
        let (yi, yj) = (self.offset[lo], self.offset[hi]);
        let (xi, xj) = (self.origin[lo], self.origin[hi]);
        let rows = obstacles
            .iter()
            .map(|&o| {
                // Left of w: (1 - a)(x_i + s_i) + a (x_j + s_j) + t <= w_x; right: negated.
                let side = |sign: f64| {
                    self.obstacles[o]
                        .hull
                        .iter()
                        .map(|w| {
                            let a = (w[1] - yi) / (yj - yi);
                            Row {
                                i: lo,
                                a: sign * (1.0 - a),
                                j: hi,
                                b: sign * a,
                                c: sign * (w[0] - (1.0 - a) * xi - a * xj),
                                obstacle: o,
                                left: sign > 0.0,
                            }
                        })
                        .collect()
                };
                [side(-1.0), side(1.0)]
            })
            .collect();
        let slots = if hi - lo == 2 {
            obstacles
                .iter()
                .map(|&o| {
                    let k = self.obstacles[o]
                        .corridor
                        .expect("a hop's obstacle is in a corridor");
                    let near = &self.links[k];
                    (k - lo, near.obstacles.iter().position(|&p| p == o))
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(Link {
            lo,
            hi,
            obstacles,
            slots,
            rows,
        })
    }

    /// Whether hop `{k, k+2}` with `mask` can be open together with its neighbour links
    /// `{k, k+1}` and `{k+1, k+2}` with the masks given (`None` for one not in the cell). The hop
    /// and the two links leave from the same robots, and the hop crosses the middle robot's
    /// line at a point Q: if Q is left of the middle robot, the hop runs left of both links
    /// throughout both corridors, so it passes on the left every obstacle they pass on the
    /// left; if Q is right, it passes on the right every obstacle they pass on the right.
    /// Masks come with the obstacles they speak for, as in [`Link::rows`].
    pub fn nested(
        &self,
        k: usize,
        (mask, known): (u64, u64),
        near: [Option<(u64, u64)>; 2],
    ) -> bool {
        let (mut compared, mut left) = (0u64, 0u64);
        for (r, &(offset, slot)) in self.hop(k).slots.iter().enumerate() {
            if let (Some((m, m_known)), Some(q)) = (near[offset], slot)
                && known >> r & 1 == 1
                && m_known >> q & 1 == 1
            {
                compared |= 1 << r;
                left |= (m >> q & 1) << r;
            }
        }
        let hop = mask & compared;
        left & !hop == 0 || hop & !left == 0
    }

    /// The mask of `link` at the start (`end` 0) or goal (1): bit `r` set when the line of
    /// sight passes obstacle `r` on the left; `None` when an obstacle blocks it. Exact, as
    /// [`Restricted::passes`] decides.
    pub fn mask_at(&self, link: &Link, end: usize) -> Option<u64> {
        let (p, q) = (self.ends[end][link.lo], self.ends[end][link.hi]);
        let mut mask = 0;
        for (r, &o) in link.obstacles.iter().enumerate() {
            match (self.passes(p, q, o, true), self.passes(p, q, o, false)) {
                (false, false) => return None,
                (true, false) => mask |= 1 << r,
                _ => {}
            }
        }
        Some(mask)
    }

    /// Whether `row` holds with its robots at the ends of their paths given (0 the start, 1
    /// the goal), decided exactly.
    pub fn holds_at(&self, row: &Row, [i, j]: [usize; 2]) -> bool {
        let (p, q) = (self.ends[i][row.i], self.ends[j][row.j]);
        self.passes(p, q, row.obstacle, row.left)
    }

    /// Whether the line of sight from `p` (the lower robot) to `q` passes obstacle `o` on the
    /// left (or the right): exact, by the orientation predicate on the world's own
    /// coordinates. A vertex on the line (a tangency, allowed) takes no side.
    fn passes(&self, p: Point, q: Point, o: usize, left: bool) -> bool {
        // w left of the upward line of sight means the line passes it on the right.
        let sign = if left { 1.0 } else { -1.0 };
        self.obstacles[o]
            .vertices
            .iter()
            .all(|&w| sign * orient(p, q, w) <= 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cells::cell::ALL;
    use crate::fixtures::{block, line};
    use crate::geometry::{Polygon, Polyline};

    fn world(paths: Vec<Polyline>, obstacles: Vec<Polygon>) -> World {
        World::new(paths, obstacles).unwrap()
    }

    #[test]
    fn a_rotated_instance_keeps_its_geometry() {
        // Three paths heading north-east, listed top to bottom (offset decreasing), one block in
        // the lower corridor.
        let (c, s) = (0.6, 0.8);
        let turn = |p: Point| [c * p[0] - s * p[1], s * p[0] + c * p[1]];
        let path = |y: f64| Polyline::new(vec![turn([0.0, y]), turn([10.0, y])]).unwrap();
        let square = Polygon::new(
            [[4.0, 0.2], [5.0, 0.2], [5.0, 0.8], [4.0, 0.8]]
                .map(turn)
                .to_vec(),
        )
        .unwrap();
        let w = world(vec![path(2.0), path(1.0), path(0.0)], vec![square]);
        let r = Restricted::new(&w).unwrap();
        assert_eq!(r.order, vec![2, 1, 0]);
        for (k, y) in [0.0, 1.0, 2.0].iter().enumerate() {
            assert!((r.offset[k] - y).abs() < 1e-12);
            assert!(r.origin[k].abs() < 1e-12 && (r.length[k] - 10.0).abs() < 1e-12);
        }
        assert_eq!(r.obstacles[0].corridor, Some(0));
        assert_eq!(r.near(0).obstacles, vec![0]);
        assert!(r.near(1).obstacles.is_empty());
        assert_eq!(r.hop(0).obstacles, vec![0]);
        // At the start every line of sight passes the block on the left, at the goal on the
        // right; the rows agree with the exact sides.
        for (end, s, left) in [(0, 0.0, true), (1, 10.0, false)] {
            assert_eq!(r.mask_at(r.near(0), end), Some(u64::from(left)));
            let at = vec![s; 3];
            assert!(
                r.near(0)
                    .rows(u64::from(left), ALL)
                    .all(|row| row.slack(&at) > 0.0)
            );
            assert!(
                r.near(0)
                    .rows(u64::from(!left), ALL)
                    .any(|row| row.slack(&at) < 0.0)
            );
        }
        // Halfway, robot 0 under the block: blocked for the slack rows of both sides.
        let at = [5.0, 4.5, 4.5];
        for mask in 0..2 {
            assert!(r.near(0).rows(mask, ALL).any(|row| row.slack(&at) < 0.0));
        }
    }

    #[test]
    fn the_slack_is_the_horizontal_clearance() {
        let w = world(
            vec![line(0.0, 10.0), line(2.0, 10.0)],
            vec![block(4.0, 5.0, 0.5, 1.5)],
        );
        let r = Restricted::new(&w).unwrap();
        // Both robots at 3: the vertical line of sight is 1 m left of the block.
        let left = r.near(0).rows(1, ALL).map(|row| row.slack(&[3.0, 3.0]));
        assert!((left.fold(f64::INFINITY, f64::min) - 1.0).abs() < 1e-12);
        // Robot 0 at 6, robot 1 at 8: the line of sight crosses y = 0.5 at x = 6.5, 1.5 m right
        // of the block's corner (5, 0.5).
        let right = r.near(0).rows(0, ALL).map(|row| row.slack(&[6.0, 8.0]));
        assert!((right.fold(f64::INFINITY, f64::min) - 1.5).abs() < 1e-12);
    }

    /// A link's mask at `s` by its rows: an obstacle's side is the one all of whose rows have
    /// positive slack; `None` when neither has (the link is cut or grazes).
    fn mask_of(link: &Link, s: &[f64]) -> Option<u64> {
        let mut mask = 0;
        for (r, sides) in link.rows.iter().enumerate() {
            let clear = |side: usize| sides[side].iter().all(|row| row.slack(s) > 0.0);
            match (clear(0), clear(1)) {
                (false, true) => mask |= 1 << r,
                (true, false) => {}
                _ => return None,
            }
        }
        Some(mask)
    }

    #[test]
    fn a_hop_is_nested_with_the_links_beside_it_wherever_all_three_are_open() {
        use rand::{RngExt, SeedableRng};
        // Three paths, three triangles in each corridor: the masks of the hop and the two
        // links at random configurations must always pass the test, and the test must reject
        // some masks, or it prunes nothing.
        let tri =
            |x: f64, y: f64| Polygon::new(vec![[x, y - 0.2], [x + 0.4, y], [x, y + 0.2]]).unwrap();
        let obstacles = [2.0, 5.0, 8.0]
            .iter()
            .flat_map(|&x| [tri(x, 0.5), tri(x + 0.7, 1.5)])
            .collect();
        let w = world(
            vec![line(0.0, 10.0), line(1.0, 10.0), line(2.0, 10.0)],
            obstacles,
        );
        let r = Restricted::new(&w).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut open = 0;
        for _ in 0..20_000 {
            let s: Vec<f64> = (0..3).map(|_| rng.random_range(0.0..10.0)).collect();
            let masks = (
                mask_of(r.hop(0), &s),
                mask_of(r.near(0), &s),
                mask_of(r.near(1), &s),
            );
            if let (Some(h), Some(a), Some(b)) = masks {
                open += 1;
                let (h, a, b) = ((h, ALL), (a, ALL), (b, ALL));
                assert!(
                    r.nested(0, h, [Some(a), Some(b)]),
                    "{s:?}: {h:?} {a:?} {b:?}"
                );
                assert!(r.nested(0, h, [Some(a), None]) && r.nested(0, h, [None, Some(b)]));
                // Knowing fewer sides never rejects more.
                assert!(r.nested(0, (h.0, 0b011), [Some((a.0, 0b1)), Some(b)]));
            }
        }
        assert!(open > 1000, "{open} configurations with all three open");
        let rejected = (0..64u64)
            .filter(|&h| !r.nested(0, (h, ALL), [Some((0b101, ALL)), Some((0b010, ALL))]))
            .count();
        assert!(rejected > 0);
    }

    #[test]
    fn what_breaks_the_restriction_is_named() {
        let bent = Polyline::new(vec![[0.0, 0.0], [5.0, 0.1], [10.0, 0.0]]).unwrap();
        let err = |paths, obstacles| Restricted::new(&world(paths, obstacles)).unwrap_err();
        assert!(matches!(
            err(vec![bent, line(1.0, 10.0)], vec![]),
            NotRestricted::Bent {
                robot: 0,
                vertex: 1,
                ..
            }
        ));
        let turning = Polyline::new(vec![[0.0, 1.0], [6.0, 1.0], [4.0, 1.0], [10.0, 1.0]]).unwrap();
        let e = err(vec![line(0.0, 10.0), turning], vec![]);
        assert_eq!(
            e,
            NotRestricted::TurnsBack {
                robot: 1,
                vertex: 2
            }
        );
        assert!(e.to_string().contains("turns back at vertex 2"), "{e}");
        let back = Polyline::new(vec![[10.0, 1.0], [0.0, 1.0]]).unwrap();
        assert!(matches!(
            err(vec![line(0.0, 10.0), back], vec![]),
            NotRestricted::NotParallel { robot: 1, .. }
        ));
        assert!(matches!(
            err(
                vec![line(0.0, 10.0), line(2.0, 10.0), line(1.0, 10.0)],
                vec![]
            ),
            NotRestricted::Unordered { robot: 2 }
        ));
        assert!(matches!(
            err(vec![line(0.0, 10.0), line(0.0, 10.0)], vec![]),
            NotRestricted::SameLine { .. }
        ));
        // A block straddling robot 1's line beyond the end of its path.
        assert_eq!(
            err(
                vec![line(0.0, 10.0), line(1.0, 10.0), line(2.0, 10.0)],
                vec![block(11.0, 12.0, 0.5, 1.5)]
            ),
            NotRestricted::AcrossPath {
                obstacle: 0,
                robot: 1,
                offset_m: 1.0
            }
        );
        // Outside every corridor is allowed and never meets a link.
        let r = Restricted::new(&world(
            vec![line(0.0, 10.0), line(1.0, 10.0)],
            vec![block(4.0, 5.0, 2.0, 3.0)],
        ))
        .unwrap();
        assert_eq!(r.obstacles[0].corridor, None);
        assert!(r.near(0).obstacles.is_empty());
    }
}
