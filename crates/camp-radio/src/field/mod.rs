//! Static fading fields: the SNR as a deterministic function of position once drawn from a
//! random seed (the thesis' *static fading*, L404: only the robot moves, so standing still
//! means a constant SNR).
//!
//! A field is evaluated at a [`Point`]: `f64` for the arc length along a path, `[f64; 2]` for a
//! position in the plane. The fields are
//!
//! - [`IidField`]: independent Nakagami samples at a spacing (sparse sampling, Case A),
//! - [`ZhengXiao`]: the sum-of-sinusoids Rayleigh simulator of Zheng and Xiao (2003) with 100
//!   scatterers along a path, and [`PlaneWaves`], its isotropic counterpart in the plane, both
//!   with power correlation `J0(2 pi delta / lambda)^2` (dense sampling, Case B),
//! - [`NakagamiField`]: any Rayleigh field mapped to Nakagami-m, sample by sample,
//! - [`Shadowing`]: spatially correlated lognormal shadowing (Gudmundson's exponential model),
//! - [`Composite`]: path loss + shadowing + fading, the radio map of the mission simulator.
//! - [`RadioMap`]: which of them to draw, as a recipe (what `camp radio field` records).

mod composite;
mod iid;
mod map;
mod nakagami;
mod shadowing;
mod sinusoids;

pub use composite::Composite;
pub use iid::IidField;
pub use map::{Fading, RadioMap};
pub use nakagami::NakagamiField;
pub use shadowing::Shadowing;
pub use sinusoids::{DEFAULT_SCATTERERS, PlaneWaves, ZhengXiao};

use rand::{Rng, RngExt};
use std::f64::consts::PI;

/// A static SNR field: the linear SNR at a point.
pub trait Field<P: Point> {
    /// The SNR at `at`.
    fn snr(&self, at: P) -> f64;
}

impl<P: Point, F: Field<P> + ?Sized> Field<P> for Box<F> {
    fn snr(&self, at: P) -> f64 {
        (**self).snr(at)
    }
}

impl<P: Point, F: Field<P> + ?Sized> Field<P> for &F {
    fn snr(&self, at: P) -> f64 {
        (**self).snr(at)
    }
}

/// Where a field can be evaluated: arc length along a path (`f64`) or the plane (`[f64; 2]`).
pub trait Point: Copy + Send + Sync + 'static {
    /// Euclidean distance.
    fn distance(self, other: Self) -> f64;
    /// Inner product (for plane waves `cos(k . p + phase)`).
    fn dot(self, other: Self) -> f64;
    /// The index of the grid cell of side `spacing` whose centre is nearest.
    fn cell(self, spacing: f64) -> [i64; 2];
    /// A random wave vector from the spectral density of the exponential covariance
    /// `exp(-r / decorrelation)` in this dimension (Cauchy in 1-D; in 2-D the radial
    /// distribution `1 - (1 + k^2 d^2)^(-1/2)`), so random Fourier features reproduce it.
    fn exponential_wave_vector<R: Rng + ?Sized>(rng: &mut R, decorrelation: f64) -> Self;
}

impl Point for f64 {
    fn distance(self, other: Self) -> f64 {
        (self - other).abs()
    }
    fn dot(self, other: Self) -> f64 {
        self * other
    }
    fn cell(self, spacing: f64) -> [i64; 2] {
        [(self / spacing).round() as i64, 0]
    }
    fn exponential_wave_vector<R: Rng + ?Sized>(rng: &mut R, decorrelation: f64) -> Self {
        (PI * (rng.random::<f64>() - 0.5)).tan() / decorrelation
    }
}

impl Point for [f64; 2] {
    fn distance(self, other: Self) -> f64 {
        (self[0] - other[0]).hypot(self[1] - other[1])
    }
    fn dot(self, other: Self) -> f64 {
        self[0] * other[0] + self[1] * other[1]
    }
    fn cell(self, spacing: f64) -> [i64; 2] {
        [
            (self[0] / spacing).round() as i64,
            (self[1] / spacing).round() as i64,
        ]
    }
    fn exponential_wave_vector<R: Rng + ?Sized>(rng: &mut R, decorrelation: f64) -> Self {
        let tail: f64 = 1.0 - rng.random::<f64>();
        let k = (1.0 / (tail * tail) - 1.0).sqrt() / decorrelation;
        let angle = rng.random_range(-PI..PI);
        [k * angle.cos(), k * angle.sin()]
    }
}

/// A uniform number in (0, 1) that depends only on `key` and the cell: counter-based, so an
/// i.i.d. field can be evaluated anywhere without storing its samples (splitmix64 mixing).
pub(crate) fn cell_uniform(key: u64, cell: [i64; 2]) -> f64 {
    fn mix(mut z: u64) -> u64 {
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    let golden = 0x9E37_79B9_7F4A_7C15_u64;
    let h =
        mix(mix(key.wrapping_add(golden) ^ cell[0] as u64).wrapping_add(golden) ^ cell[1] as u64);
    ((h >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}
