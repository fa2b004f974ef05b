//! The random corridor scenarios of the experiment of Figs 6.8-6.11.

use std::f64::consts::TAU;

use rand::{Rng, RngExt};

use super::{Obstacle, OutOfRange, Robot, Scenario, ScenarioError};
use crate::connectivity::MAX_ROBOTS;
use crate::geometry::MAX_COORDINATE;

/// The random scenarios of Figs 6.8-6.11: parallel straight paths, and in each corridor
/// between two neighbours a number of triangles, vertically centred, at random horizontal
/// positions and orientations. The thesis gives the number of paths (5), the triangles per
/// corridor (2) and their base as a fraction of the spacing (20 % or 50 %); it does not give
/// the shape, the spacing, the length or where along the paths the triangles may lie, which
/// are the defaults here: equilateral triangles, 1 m spacing, 10 m paths, and centres at
/// least one spacing from either end. Without that margin, a triangle at a path's start can
/// leave only a sliver of free configurations (a few millimetres wide) to leave by, which no
/// sampling planner finds; the thesis solved all its small-triangle instances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corridors {
    /// The number of paths.
    pub paths: usize,
    /// The distance between neighbouring paths, m.
    pub spacing_m: f64,
    /// The length of every path, m.
    pub length_m: f64,
    /// Triangles in all, spread over the corridors as evenly as possible (the lower corridors
    /// take any remainder), drawn corridor by corridor from below.
    pub triangles: usize,
    /// A triangle's side as a fraction of the spacing.
    pub base: f64,
    /// No triangle's centre is closer than this to either end of the paths, m.
    pub margin_m: f64,
}

impl Default for Corridors {
    fn default() -> Self {
        Corridors {
            paths: 5,
            spacing_m: 1.0,
            length_m: 10.0,
            triangles: 8,
            base: 0.2,
            margin_m: 1.0,
        }
    }
}

/// The most triangles a corridor scenario holds.
pub const MAX_TRIANGLES: usize = 10_000;

/// The narrowest spacing of corridor paths, m: a thousand times the clearance a path keeps
/// from a triangle ([`crate::world::MIN_CLEARANCE`]).
pub const MIN_SPACING: f64 = 1e-3;

/// The most scenarios [`Corridors::generate`] draws before it gives up. Unlucky parameters
/// need many (triangles of 90 % of the spacing clear both paths in about half their
/// orientations, so ten of them in one draw of two thousand); impossible ones need a bound.
pub const MAX_DRAWS: usize = 100_000;

/// Why corridor parameters cannot give a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CorridorError {
    /// A parameter of [`Corridors`] is outside its range.
    #[error(transparent)]
    Value(#[from] OutOfRange),
    /// Every draw was refused.
    #[error(
        "none of {draws} random scenarios could be used: {disconnected} had the start or goal \
         configuration disconnected by a triangle, {blocked} had a triangle on or within \
         1e-6 m of a path (triangles of side base * spacing_m with centres from margin_m to \
         length_m - margin_m must fit between the paths and leave the ends in sight)"
    )]
    NoDraw {
        /// Draws made.
        draws: usize,
        /// Refused for a disconnected start or goal.
        disconnected: usize,
        /// Refused for a triangle touching or crossing a path.
        blocked: usize,
    },
}

impl Corridors {
    /// Checks every parameter's range, and that the scenario fits within
    /// [`MAX_COORDINATE`].
    pub fn check(&self) -> Result<(), CorridorError> {
        let n = self.paths;
        OutOfRange::unless(
            (2..=MAX_ROBOTS).contains(&n),
            "paths",
            format!("2 to {MAX_ROBOTS}"),
            n as f64,
        )?;
        let widest = MAX_COORDINATE / (n - 1) as f64;
        OutOfRange::unless(
            (MIN_SPACING..=widest).contains(&self.spacing_m),
            "spacing_m",
            format!(
                "within [{MIN_SPACING}, {widest}] m for {n} paths (all within {MAX_COORDINATE:e} m)"
            ),
            self.spacing_m,
        )?;
        OutOfRange::unless(
            self.length_m > 0.0 && self.length_m <= MAX_COORDINATE,
            "length_m",
            format!("within (0, {MAX_COORDINATE:e}] m"),
            self.length_m,
        )?;
        OutOfRange::unless(
            self.triangles <= MAX_TRIANGLES,
            "triangles",
            format!("at most {MAX_TRIANGLES}"),
            self.triangles as f64,
        )?;
        OutOfRange::unless(
            self.base > 0.0 && self.base < 1.0,
            "base",
            "a fraction of the spacing in (0, 1)".into(),
            self.base,
        )?;
        OutOfRange::unless(
            self.margin_m >= 0.0 && 2.0 * self.margin_m <= self.length_m,
            "margin_m",
            format!("within [0, {}] m (half of length_m)", 0.5 * self.length_m),
            self.margin_m,
        )?;
        Ok(())
    }

    /// A random scenario whose start and goal are connected: the draw is repeated until they
    /// are, as the thesis assumes of every instance, at most [`MAX_DRAWS`] times.
    pub fn generate(&self, rng: &mut impl Rng) -> Result<Scenario, CorridorError> {
        self.check()?;
        let (mut disconnected, mut blocked) = (0, 0);
        for _ in 0..MAX_DRAWS {
            let scenario = self.draw(rng);
            match scenario.world() {
                Ok(_) => return Ok(scenario),
                Err(ScenarioError::Disconnected { .. }) => disconnected += 1,
                Err(_) => blocked += 1,
            }
        }
        Err(CorridorError::NoDraw {
            draws: MAX_DRAWS,
            disconnected,
            blocked,
        })
    }

    fn draw(&self, rng: &mut impl Rng) -> Scenario {
        let robots = (0..self.paths)
            .map(|k| {
                let y = k as f64 * self.spacing_m;
                Robot {
                    path: vec![[0.0, y], [self.length_m, y]],
                }
            })
            .collect();
        let side = self.base * self.spacing_m;
        // The circumradius: corners at side / sqrt(3) from the centre.
        let radius = side / 3f64.sqrt();
        let corridors = self.paths - 1;
        let obstacles = (0..corridors)
            .flat_map(|k| {
                let here = self.triangles / corridors + usize::from(k < self.triangles % corridors);
                (0..here).map(move |_| k)
            })
            .map(|k| {
                let centre = [
                    rng.random_range(self.margin_m..=self.length_m - self.margin_m),
                    (k as f64 + 0.5) * self.spacing_m,
                ];
                let turn = rng.random_range(0.0..TAU);
                let polygon = (0..3)
                    .map(|c| {
                        let a = turn + TAU * f64::from(c) / 3.0;
                        [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
                    })
                    .collect();
                Obstacle::opaque(polygon)
            })
            .collect();
        Scenario {
            name: format!(
                "{} parallel paths, {} triangles of side {:.0} % of the spacing",
                self.paths,
                self.triangles,
                100.0 * self.base
            ),
            robots,
            obstacles,
            radio: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn corridor_parameters_are_checked_and_impossible_ones_give_up() {
        let bad = [
            Corridors {
                triangles: usize::MAX,
                ..Corridors::default()
            },
            Corridors {
                spacing_m: 1e-6,
                ..Corridors::default()
            },
            Corridors {
                spacing_m: 1e6,
                ..Corridors::default()
            },
            Corridors {
                paths: 1,
                ..Corridors::default()
            },
            Corridors {
                margin_m: 6.0,
                ..Corridors::default()
            },
        ];
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        for spec in bad {
            assert!(
                matches!(spec.generate(&mut rng), Err(CorridorError::Value(_))),
                "{spec:?}"
            );
        }
        // Triangles 23 m wide on 10 m paths always hide the start or the goal.
        let wide = Corridors {
            spacing_m: 100.0,
            ..Corridors::default()
        };
        assert_eq!(
            wide.generate(&mut rng),
            Err(CorridorError::NoDraw {
                draws: MAX_DRAWS,
                disconnected: MAX_DRAWS,
                blocked: 0
            })
        );
    }

    #[test]
    fn corridor_scenarios_keep_their_triangles_between_the_paths() {
        let spec = Corridors {
            base: 0.5,
            ..Corridors::default()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..20 {
            let s = spec.generate(&mut rng).expect("a valid spec");
            assert_eq!((s.robots.len(), s.obstacles.len()), (5, 8));
            assert!(s.world().is_ok());
            for (i, o) in s.obstacles.iter().enumerate() {
                let corridor = (i / 2) as f64;
                let side = |a: Point, b: Point| (a[0] - b[0]).hypot(a[1] - b[1]);
                let p = &o.polygon;
                assert!((side(p[0], p[1]) - 0.5).abs() < 1e-12);
                assert!(p.iter().all(|v| v[1] > corridor && v[1] < corridor + 1.0));
                let centre = (p[0][0] + p[1][0] + p[2][0]) / 3.0;
                assert!((1.0..=9.0).contains(&centre), "{centre}: within the margin");
            }
        }
    }
}
