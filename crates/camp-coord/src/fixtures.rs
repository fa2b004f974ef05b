//! Small worlds the unit tests share.

use camp_radio::link::{LinkBudget, Transceiver};

use crate::experiment::Generator;
use crate::geometry::{Polygon, Polyline};
use crate::radio::RadioLinks;
use crate::scenario::Corridors;
use crate::world::World;

/// A straight path along `y` from x = 0 to `length`.
pub fn line(y: f64, length: f64) -> Polyline {
    Polyline::new(vec![[0.0, y], [length, y]]).expect("two distinct vertices")
}

/// The rectangle `[x0, x1] x [y0, y1]`.
pub fn block(x0: f64, x1: f64, y0: f64, y1: f64) -> Polygon {
    Polygon::new(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]).expect("a rectangle is simple")
}

/// An L in the 2 m square, its reflex vertex at (1, 1).
pub fn l_shape() -> Polygon {
    Polygon::new(vec![
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
    ])
    .expect("an L is simple")
}

/// Random 8 m corridors of `paths` robots and `triangles` triangles of 90 % of the spacing,
/// which few connected plans cross (the least-outage planners' test instances).
pub fn cut_corridors(paths: usize, triangles: usize) -> Generator {
    Generator::corridors(Corridors {
        paths,
        triangles,
        length_m: 8.0,
        base: 0.9,
        ..Corridors::default()
    })
    .expect("valid")
}

/// Two robots on y = 0 and y = 2 with the square wall [4, 5] x [0.5, 1.5] between them,
/// robot 0's path 9 m long and robot 1's `top` m.
pub fn walled(top: f64) -> World {
    let paths = vec![line(0.0, 9.0), line(2.0, top)];
    World::new(paths, vec![block(4.0, 5.0, 0.5, 1.5)]).expect("paths clear of the wall")
}

/// The CC2420 in free space (exponent 2), its threshold set so that links reach `range_m` in
/// the open: a 10 dB wall divides the range by sqrt(10).
pub fn radio(range_m: f64, attenuation_db: Vec<f64>) -> RadioLinks {
    let budget = LinkBudget::new(&Transceiver::TMOTE_SKY, 2.0).expect("a valid exponent");
    RadioLinks {
        threshold_db: budget.snr_db(range_m),
        budget,
        fade_margin_db: 0.0,
        attenuation_db,
    }
}
