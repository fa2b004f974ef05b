//! A radio map as a recipe: which fading, on top of which path loss and shadowing, drawn from a
//! seed; the field that `camp radio field` records a trace over, along a path or in the plane.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{
    Composite, DEFAULT_SCATTERERS, Field, IidField, NakagamiField, PlaneWaves, Point, Shadowing,
    ZhengXiao,
};
use crate::error::RadioError;
use crate::link::{LinkBudget, Transceiver};
use crate::nakagami::Nakagami;
use crate::units;

/// The small-scale fading of a [`RadioMap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Fading {
    /// Independent Nakagami-m samples, one per cell of side [`RadioMap::spacing_m`].
    Iid,
    /// Correlated Rayleigh fading by a sum of sinusoids (m = 1): [`ZhengXiao`] along a path,
    /// [`PlaneWaves`] in the plane.
    SumOfSinusoids,
    /// Correlated Nakagami-m fading: the sum of sinusoids mapped to Nakagami-m.
    #[default]
    Nakagami,
}

/// A field to draw: fading with Nakagami `m` and mean SNR `omega_db` at the start, alone or on
/// top of log-distance path loss from a base station `start_distance_m` behind the start and
/// lognormal shadowing. Along a path the base station is at arc length `-start_distance_m`,
/// in the plane at `(-start_distance_m, 0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadioMap {
    /// The fading.
    pub fading: Fading,
    /// Nakagami `m` (1 for [`Fading::SumOfSinusoids`]).
    pub m: f64,
    /// The mean SNR at the start, dB.
    pub omega_db: f64,
    /// The carrier wavelength, m.
    pub wavelength_m: f64,
    /// The side of an independent sample's cell, m ([`Fading::Iid`] only).
    pub spacing_m: f64,
    /// Scatterers of the sum of sinusoids.
    pub scatterers: usize,
    /// The path-loss exponent, or `None` for no path loss.
    pub path_loss_exponent: Option<f64>,
    /// The distance from the base station at the start, m (with path loss).
    pub start_distance_m: f64,
    /// The standard deviation of the shadowing, dB (0: none).
    pub shadowing_db: f64,
    /// The distance over which the shadowing decorrelates, m.
    pub shadowing_decorrelation_m: f64,
    /// The receiver's noise floor, dBm: the link budget's, whose transmit power is set so that
    /// the mean SNR at the start is `omega_db`.
    pub noise_floor_dbm: f64,
}

impl RadioMap {
    /// Nakagami-m fading alone (`camp radio field`'s defaults at 2.4 GHz: m = 1, 10 dB,
    /// cells of lambda/12, 100 scatterers; no path loss or shadowing).
    pub fn fading(fading: Fading, m: f64, omega_db: f64, wavelength_m: f64) -> Self {
        RadioMap {
            fading,
            m,
            omega_db,
            wavelength_m,
            spacing_m: wavelength_m / 12.0,
            scatterers: DEFAULT_SCATTERERS,
            path_loss_exponent: None,
            start_distance_m: 5.0,
            shadowing_db: 0.0,
            shadowing_decorrelation_m: 2.0,
            noise_floor_dbm: Transceiver::TMOTE_SKY.noise_floor_dbm,
        }
    }

    /// Whether path loss or shadowing come on top of the fading.
    fn composite(&self) -> bool {
        self.path_loss_exponent.is_some() || self.shadowing_db != 0.0
    }

    /// The field along a path (arc length, m), drawn from `rng`.
    pub fn draw_path<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
    ) -> Result<Box<dyn Field<f64> + Send + Sync>, RadioError> {
        self.draw(-self.start_distance_m, rng)
    }

    /// The field in the plane (m), drawn from `rng`.
    pub fn draw_plane<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
    ) -> Result<Box<dyn Field<[f64; 2]> + Send + Sync>, RadioError> {
        self.draw([-self.start_distance_m, 0.0], rng)
    }

    /// The field along a path drawn from ChaCha8 seeded with `seed`: the field `camp radio
    /// field --seed` records its trace over.
    pub fn path_from_seed(
        &self,
        seed: u64,
    ) -> Result<Box<dyn Field<f64> + Send + Sync>, RadioError> {
        self.draw_path(&mut ChaCha8Rng::seed_from_u64(seed))
    }

    /// The field in the plane drawn from ChaCha8 seeded with `seed`.
    pub fn plane_from_seed(
        &self,
        seed: u64,
    ) -> Result<Box<dyn Field<[f64; 2]> + Send + Sync>, RadioError> {
        self.draw_plane(&mut ChaCha8Rng::seed_from_u64(seed))
    }

    fn draw<P: Waves, R: Rng + ?Sized>(
        &self,
        base: P,
        rng: &mut R,
    ) -> Result<Box<dyn Field<P> + Send + Sync>, RadioError> {
        let composite = self.composite();
        // With path loss or shadowing on top, the fading has unit mean.
        let omega = if composite {
            1.0
        } else {
            units::from_db(self.omega_db)
        };
        let nakagami = Nakagami::new(self.m, omega)?;
        let fading: Box<dyn Field<P> + Send + Sync> = match self.fading {
            Fading::Iid => Box::new(IidField::draw(nakagami, self.spacing_m, rng)?),
            Fading::SumOfSinusoids => {
                RadioError::check(
                    self.m == 1.0,
                    "m",
                    self.m,
                    "1: the sum of sinusoids is Rayleigh fading (Nakagami fading maps it to m)",
                )?;
                P::waves(omega, self.wavelength_m, self.scatterers, rng)?
            }
            Fading::Nakagami => {
                let rayleigh = P::waves(1.0, self.wavelength_m, self.scatterers, rng)?;
                Box::new(NakagamiField::new(rayleigh, 1.0, nakagami)?)
            }
        };
        if !composite {
            return Ok(fading);
        }
        let mut budget = LinkBudget::new(
            &Transceiver::TMOTE_SKY,
            self.path_loss_exponent.unwrap_or(0.0),
        )?;
        budget.min_distance_m = self.start_distance_m.min(budget.min_distance_m);
        budget.noise_floor_dbm = self.noise_floor_dbm;
        // Set the transmit power so that the mean SNR at the start is `omega_db`.
        budget.tx_power_dbm += self.omega_db - budget.snr_db(self.start_distance_m);
        let shadowing = Shadowing::draw(self.shadowing_db, self.shadowing_decorrelation_m, rng)?;
        Ok(Box::new(Composite::new(budget, base, shadowing, fading)))
    }
}

/// Where a sum of sinusoids is drawn: [`ZhengXiao`] along a path, [`PlaneWaves`] in the plane.
trait Waves: Point {
    fn waves<R: Rng + ?Sized>(
        omega: f64,
        wavelength: f64,
        scatterers: usize,
        rng: &mut R,
    ) -> Result<Box<dyn Field<Self> + Send + Sync>, RadioError>;
}

impl Waves for f64 {
    fn waves<R: Rng + ?Sized>(
        omega: f64,
        wavelength: f64,
        scatterers: usize,
        rng: &mut R,
    ) -> Result<Box<dyn Field<f64> + Send + Sync>, RadioError> {
        Ok(Box::new(ZhengXiao::draw(
            omega, wavelength, scatterers, rng,
        )?))
    }
}

impl Waves for [f64; 2] {
    fn waves<R: Rng + ?Sized>(
        omega: f64,
        wavelength: f64,
        scatterers: usize,
        rng: &mut R,
    ) -> Result<Box<dyn Field<[f64; 2]> + Send + Sync>, RadioError> {
        Ok(Box::new(PlaneWaves::draw(
            omega, wavelength, scatterers, rng,
        )?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mean_snr_at_the_start_is_omega_with_path_loss_and_shadowing() {
        let mut map = RadioMap::fading(Fading::Iid, 1.0, 7.0, 0.125);
        map.path_loss_exponent = Some(3.0);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let field = map.draw_path(&mut rng).expect("valid");
        assert!((0..100).all(|i| field.snr(0.01 * f64::from(i)) > 0.0));
        let plane = map.draw_plane(&mut rng).expect("valid");
        assert!(plane.snr([0.0, 0.0]) > 0.0);
    }

    #[test]
    fn the_sum_of_sinusoids_is_rayleigh() {
        let map = RadioMap::fading(Fading::SumOfSinusoids, 2.0, 0.0, 0.125);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        assert!(map.draw_path(&mut rng).is_err());
        let map = RadioMap::fading(Fading::SumOfSinusoids, 1.0, 0.0, 0.125);
        assert!(map.draw_plane(&mut rng).is_ok());
    }
}
