//! Links by radio as well as by sight: a link is open while the mean SNR of a log-distance link
//! budget, less what every obstacle its segment passes through absorbs and a fade margin for
//! shadowing and multipath, stays at or above a threshold (the multi-wall model). An obstacle
//! of infinite attenuation is opaque, so with every obstacle opaque and no path loss the links
//! are exactly those of line of sight.
//!
//! Between the instants where its segment starts or stops passing through an obstacle (the
//! line-of-sight events camp finds exactly), a link's walls are fixed and its margin depends on
//! the distance alone: it is open within a range, [`RadioLinks::range_m`].

use camp_radio::link::LinkBudget;
use serde::Serialize;

use crate::geometry::{Point, Polygon};

/// A radio link model over a world's obstacles.
#[derive(Debug, Clone, PartialEq)]
pub struct RadioLinks {
    /// Transmit power, path loss and noise: the mean SNR at a distance.
    pub budget: LinkBudget,
    /// The least SNR a link needs, dB.
    pub threshold_db: f64,
    /// The margin kept for shadowing and multipath fading, dB.
    pub fade_margin_db: f64,
    /// What a link loses through each obstacle of the world, dB (infinite: opaque).
    pub attenuation_db: Vec<f64>,
}

/// One link's budget at a configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkMargin {
    /// The robots, the lower index first.
    pub robots: [usize; 2],
    /// Their distance, m.
    pub distance_m: f64,
    /// The obstacles its segment passes through (grazing one does not count).
    pub walls: Vec<usize>,
    /// The path loss at that distance, dB.
    pub path_loss_db: f64,
    /// What the walls absorb, dB (infinite through an opaque one).
    pub walls_db: f64,
    /// The mean SNR less the walls and the fade margin, dB.
    pub snr_db: f64,
    /// `snr_db` less the threshold, dB: the link is open when it is at least 0.
    pub margin_db: f64,
}

impl LinkMargin {
    /// Whether the link is open.
    pub fn open(&self) -> bool {
        self.margin_db >= 0.0
    }
}

impl RadioLinks {
    /// The budget of every link among robots at `positions` past `obstacles`, in the order
    /// `0-1, 0-2, ..., 1-2, ...`.
    pub fn margins(&self, obstacles: &[Polygon], positions: &[Point]) -> Vec<LinkMargin> {
        let mut out = Vec::new();
        for i in 0..positions.len() {
            for j in i + 1..positions.len() {
                let (a, b) = (positions[i], positions[j]);
                let walls: Vec<usize> = (0..obstacles.len())
                    .filter(|&o| obstacles[o].blocks(a, b))
                    .collect();
                let walls_db = self.walls_db(walls.iter().copied());
                let distance_m = distance(a, b);
                let snr_db = self.budget.snr_db(distance_m) - walls_db - self.fade_margin_db;
                out.push(LinkMargin {
                    robots: [i, j],
                    distance_m,
                    walls,
                    path_loss_db: self.budget.path_loss_db(distance_m),
                    walls_db,
                    snr_db,
                    margin_db: self.margin_db(distance_m, walls_db),
                });
            }
        }
        out
    }

    /// What the obstacles `walls` absorb together, dB.
    pub fn walls_db(&self, walls: impl IntoIterator<Item = usize>) -> f64 {
        walls
            .into_iter()
            .fold(0.0, |sum, o| sum + self.attenuation_db[o])
    }

    /// What a link of `distance_m` through walls absorbing `walls_db` has to spare over the
    /// threshold, dB: the one formula of a link's budget, which [`RadioLinks::margins`], the
    /// viewer and every method along moves share, as they share the line-of-sight predicate.
    pub fn margin_db(&self, distance_m: f64, walls_db: f64) -> f64 {
        self.budget.snr_db(distance_m) - walls_db - self.fade_margin_db - self.threshold_db
    }

    /// Whether a link of `distance_m` through walls absorbing `walls_db` is open.
    pub fn open(&self, distance_m: f64, walls_db: f64) -> bool {
        self.margin_db(distance_m, walls_db) >= 0.0
    }

    /// Whether `obstacle` is opaque: no link through it is open.
    pub fn opaque(&self, obstacle: usize) -> bool {
        self.attenuation_db[obstacle] == f64::INFINITY
    }

    /// The longest open link whose walls absorb `walls_db`, m: infinite without path loss
    /// (exponent 0) when the budget allows the walls, 0 when not even the closest link (within
    /// the budget's least distance, where the loss stops growing) is open.
    pub fn range_m(&self, walls_db: f64) -> f64 {
        let b = &self.budget;
        let spare = self.margin_db(b.min_distance_m, walls_db);
        if spare.is_nan() || spare < 0.0 {
            return 0.0;
        }
        if b.path_loss_exponent == 0.0 {
            return f64::INFINITY;
        }
        b.min_distance_m * 10f64.powf(spare / (10.0 * b.path_loss_exponent))
    }
}

/// The distance between `a` and `b`, m, as every link budget measures it.
pub fn distance(a: Point, b: Point) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::connectivity::pairs;
    use crate::fixtures::{block, line};
    use crate::world::World;
    use camp_radio::link::Transceiver;
    use rand::{RngExt, SeedableRng};

    /// The CC2420 at exponent `n`, a 10 dB threshold and no fade margin.
    fn model(n: f64, attenuation_db: Vec<f64>) -> RadioLinks {
        RadioLinks {
            budget: LinkBudget::new(&Transceiver::TMOTE_SKY, n).unwrap(),
            threshold_db: 10.0,
            fade_margin_db: 0.0,
            attenuation_db,
        }
    }

    #[test]
    fn a_link_is_open_within_the_range_its_walls_leave() {
        // Two robots 1 m below and above a 10 dB wall, 5 m apart along their paths.
        let world = World::new(
            vec![line(0.0, 10.0), line(2.0, 10.0)],
            vec![block(4.0, 6.0, 0.5, 1.5)],
        )
        .unwrap();
        let radio = model(3.0, vec![10.0]);
        let through = radio.margins(world.obstacles(), &[[3.0, 0.0], [7.0, 2.0]]);
        assert_eq!(through[0].walls, vec![0]);
        assert_eq!(through[0].walls_db, 10.0);
        // The closed form: 0 dBm - 40.05 dB - 30 log10(d) - 10 dB + 96 dB - 10 dB.
        let d: f64 = 20f64.sqrt();
        let free_space =
            -20.0 * (Transceiver::TMOTE_SKY.wavelength() / (4.0 * std::f64::consts::PI)).log10();
        let expected = 96.0 - free_space - 30.0 * d.log10() - 10.0 - 10.0;
        assert!((through[0].margin_db - expected).abs() < 1e-9);
        // At the range the margin is zero, beyond it negative.
        for walls_db in [0.0, 10.0, 25.0] {
            let r = radio.range_m(walls_db);
            let margin = |d: f64| radio.budget.snr_db(d) - walls_db - radio.threshold_db;
            assert!(
                margin(r).abs() < 1e-9 && margin(1.001 * r) < 0.0,
                "{walls_db}: {r}"
            );
        }
        // A wall that absorbs more than the budget leaves no range; no path loss, no limit.
        assert_eq!(radio.range_m(100.0), 0.0);
        assert_eq!(model(0.0, vec![10.0]).range_m(10.0), f64::INFINITY);
        assert_eq!(radio.range_m(f64::INFINITY), 0.0);
    }

    #[test]
    fn opaque_obstacles_and_no_path_loss_give_the_links_of_sight() {
        let world = crate::fixtures::cut_corridors(5, 8)
            .world(3, 0)
            .expect("a corridor world");
        let radio = model(0.0, vec![f64::INFINITY; world.obstacles().len()]);
        let by_radio = world.clone().with_radio(radio).expect("a usable model");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let (mut cut, n) = (0, world.paths().len());
        for _ in 0..2000 {
            let x: Vec<f64> = world
                .goal()
                .iter()
                .map(|&l| rng.random_range(0.0..=l))
                .collect();
            let (radio_links, sight) = (by_radio.links(&x), world.links(&x));
            assert_eq!(radio_links, sight, "{x:?}");
            cut += pairs(n).filter(|&[i, j]| !sight.has(i, j)).count();
        }
        assert!(cut > 1000, "the obstacles must cut links: {cut}");
    }
}
