//! Lengths on the command line ([`Length`]: metres, or multiples of the carrier wavelength, as
//! chapter 3 quotes distances along a path), checked against their flags' ranges; and the
//! carrier flags that set the wavelength.

use camp_radio::units::{self, Length};
use clap::Args;
use thiserror::Error;

use crate::flags;

/// The lowest carrier frequency the flags take, Hz (a wavelength of 300 m).
pub const MIN_FREQUENCY_HZ: f64 = 1e6;

/// The highest carrier frequency the flags take, Hz (a wavelength of 3 mm).
pub const MAX_FREQUENCY_HZ: f64 = 1e11;

/// A length outside its flag's range.
#[derive(Debug, Error, PartialEq)]
#[error("{0}")]
pub struct LengthError(String);

/// The length in metres of `length`, refused unless it lies in `(lo, hi]`, naming the flag
/// `--flag`.
pub fn within(
    length: Length,
    flag: &str,
    wavelength: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, LengthError> {
    let m = length.metres(wavelength);
    if m > lo && m <= hi {
        Ok(m)
    } else {
        Err(LengthError(format!(
            "--{flag} must be a length in ({lo}, {hi}] m, got {m} m"
        )))
    }
}

/// The carrier, which sets the wavelength lambda of every length in wavelengths, of the
/// fading's spatial correlation and of the sample spacings derived from it.
#[derive(Debug, Clone, Copy, Args)]
pub struct CarrierArgs {
    /// Carrier frequency, Hz (1e6 to 1e11): the wavelength is lambda = c / f
    /// [default: 2.4e9, lambda = 0.1249 m].
    #[arg(
        long,
        value_name = "HZ",
        conflicts_with = "wavelength",
        value_parser = flags::real(MIN_FREQUENCY_HZ, MAX_FREQUENCY_HZ)
    )]
    pub frequency_hz: Option<f64>,
    /// Carrier wavelength lambda, m, instead of --frequency-hz (0.003 to 300).
    #[arg(
        long,
        value_name = "M",
        value_parser = flags::real(
            units::wavelength(MAX_FREQUENCY_HZ),
            units::wavelength(MIN_FREQUENCY_HZ)
        )
    )]
    pub wavelength: Option<f64>,
}

impl CarrierArgs {
    /// The wavelength lambda, m.
    pub fn wavelength(&self) -> f64 {
        match (self.wavelength, self.frequency_hz) {
            (Some(lambda), _) => lambda,
            (None, Some(f)) => units::wavelength(f),
            (None, None) => units::default_wavelength(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_name_the_flag() {
        let l: Length = "-1".parse().unwrap();
        let err = within(l, "spacing", 0.125, 0.0, 1e3).unwrap_err();
        assert_eq!(
            err.to_string(),
            "--spacing must be a length in (0, 1000] m, got -1 m"
        );
        let two: Length = "2lambda".parse().unwrap();
        assert_eq!(within(two, "window", 0.5, 0.0, 1e3), Ok(1.0));
        assert!(within(two, "window", 1e300, 0.0, 1e3).is_err());
    }

    #[test]
    fn the_carrier_sets_the_wavelength() {
        let carrier = |f, w| CarrierArgs {
            frequency_hz: f,
            wavelength: w,
        };
        assert_eq!(
            carrier(None, None).wavelength(),
            units::default_wavelength()
        );
        assert!((carrier(Some(5e9), None).wavelength() - 0.05996).abs() < 1e-5);
        assert_eq!(carrier(None, Some(0.3)).wavelength(), 0.3);
    }
}
