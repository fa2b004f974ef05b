//! Lengths on the command line: metres, or multiples of the carrier wavelength, since chapter
//! 3 quotes distances along a path in wavelengths (`2lambda`, `lambda/12`, `3lambda/2`); and
//! the carrier flags that set the wavelength.

use std::str::FromStr;

use camp_radio::units;
use clap::Args;
use thiserror::Error;

use crate::flags;

/// The lowest carrier frequency the flags take, Hz (a wavelength of 300 m).
pub const MIN_FREQUENCY_HZ: f64 = 1e6;

/// The highest carrier frequency the flags take, Hz (a wavelength of 3 mm).
pub const MAX_FREQUENCY_HZ: f64 = 1e11;

/// A length argument that is not a length, or one outside its flag's range.
#[derive(Debug, Error, PartialEq)]
#[error("{0}")]
pub struct LengthError(String);

/// A length as typed: metres, or a multiple of the wavelength that the carrier resolves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Length {
    /// Metres.
    Metres(f64),
    /// Wavelengths.
    Wavelengths(f64),
}

impl FromStr for Length {
    type Err = LengthError;

    /// `0.25`, `0.25m`, `2lambda`, `lambda/12`, `3lambda/2`, `1.5 λ`, `2*lambda`.
    fn from_str(text: &str) -> Result<Self, LengthError> {
        let bad = || {
            LengthError(format!(
                "`{text}` is not a length: write metres (`0.25`, `0.25m`) or wavelengths (`2lambda`, `lambda/12`, `3lambda/2`)"
            ))
        };
        let number = |t: &str| t.trim().parse::<f64>().map_err(|_| bad());
        let t = text.trim();
        let length = match t.find("lambda").or_else(|| t.find('λ')) {
            Some(at) => {
                let marker = if t[at..].starts_with("lambda") {
                    "lambda".len()
                } else {
                    'λ'.len_utf8()
                };
                let (before, after) = (t[..at].trim(), t[at + marker..].trim());
                let factor = if before.is_empty() {
                    1.0
                } else {
                    number(before.trim_end_matches('*'))?
                };
                let divisor = match after.strip_prefix('/') {
                    Some(d) => number(d)?,
                    None if after.is_empty() => 1.0,
                    None => return Err(bad()),
                };
                Length::Wavelengths(factor / divisor)
            }
            None => Length::Metres(number(t.strip_suffix('m').unwrap_or(t))?),
        };
        match length {
            Length::Metres(v) | Length::Wavelengths(v) if v.is_finite() => Ok(length),
            _ => Err(bad()),
        }
    }
}

impl Length {
    /// The length in metres, for carrier wavelength `wavelength` (m).
    pub fn metres(self, wavelength: f64) -> f64 {
        match self {
            Length::Metres(m) => m,
            Length::Wavelengths(w) => w * wavelength,
        }
    }

    /// The length in metres, refused unless it lies in `(lo, hi]`, naming the flag `--flag`.
    pub fn within(self, flag: &str, wavelength: f64, lo: f64, hi: f64) -> Result<f64, LengthError> {
        let m = self.metres(wavelength);
        if m > lo && m <= hi {
            Ok(m)
        } else {
            Err(LengthError(format!(
                "--{flag} must be a length in ({lo}, {hi}] m, got {m} m"
            )))
        }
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

    fn metres(text: &str) -> Result<f64, LengthError> {
        text.parse::<Length>().map(|l| l.metres(0.125))
    }

    #[test]
    fn metres_and_wavelengths() {
        assert_eq!(metres("0.25"), Ok(0.25));
        assert_eq!(metres("0.25m"), Ok(0.25));
        assert_eq!(metres("2lambda"), Ok(0.25));
        assert_eq!(metres("lambda/12"), Ok(0.125 / 12.0));
        assert_eq!(metres("3lambda/2"), Ok(0.1875));
        assert_eq!(metres("1.5 λ"), Ok(0.1875));
        assert_eq!(metres("2*lambda"), Ok(0.25));
        for bad in [
            "",
            "lambda/",
            "two lambda",
            "1e400",
            "3lambdas",
            "5 km",
            "nan",
            "lambda/0",
            "inf lambda",
        ] {
            assert!(metres(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn ranges_name_the_flag() {
        let l: Length = "-1".parse().unwrap();
        let err = l.within("spacing", 0.125, 0.0, 1e3).unwrap_err();
        assert_eq!(
            err.to_string(),
            "--spacing must be a length in (0, 1000] m, got -1 m"
        );
        let two: Length = "2lambda".parse().unwrap();
        assert_eq!(two.within("window", 0.5, 0.0, 1e3), Ok(1.0));
        assert!(two.within("window", 1e300, 0.0, 1e3).is_err());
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
