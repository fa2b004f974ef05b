//! Decibels, wavelengths and the constants of the thesis' radio.
//!
//! camp keeps SNR and power linear inside its APIs; these helpers are the one place where
//! decibels are converted, so that the CLI, file formats and plots all agree.

/// The speed of light in vacuum, m/s.
pub const SPEED_OF_LIGHT: f64 = 299_792_458.0;

/// The carrier frequency of the thesis' experiments (IEEE 802.15.4 at 2.4 GHz), Hz.
pub const DEFAULT_FREQUENCY_HZ: f64 = 2.4e9;

/// The wavelength of a carrier, `lambda = c / f`, in metres.
pub fn wavelength(frequency_hz: f64) -> f64 {
    SPEED_OF_LIGHT / frequency_hz
}

/// The wavelength at [`DEFAULT_FREQUENCY_HZ`], about 0.125 m.
pub fn default_wavelength() -> f64 {
    wavelength(DEFAULT_FREQUENCY_HZ)
}

/// A power ratio from decibels: `10^(db / 10)`.
pub fn from_db(db: f64) -> f64 {
    10f64.powf(db / 10.0)
}

/// A power ratio in decibels: `10 log10(ratio)`; `-inf` for a ratio of zero.
pub fn to_db(ratio: f64) -> f64 {
    10.0 * ratio.log10()
}

/// A length as chapter 3 writes distances along a path: metres, or a multiple of the carrier
/// wavelength (`2lambda`, `lambda/12`, `3lambda/2`), which the carrier resolves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Length {
    /// Metres.
    Metres(f64),
    /// Wavelengths.
    Wavelengths(f64),
}

/// Text that is not a [`Length`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "`{0}` is not a length: write metres (`0.25`, `0.25m`) or wavelengths (`2lambda`, \
     `lambda/12`, `3lambda/2`)"
)]
pub struct NotALength(pub String);

impl std::str::FromStr for Length {
    type Err = NotALength;

    /// `0.25`, `0.25m`, `2lambda`, `lambda/12`, `3lambda/2`, `1.5 λ`, `2*lambda`.
    fn from_str(text: &str) -> Result<Self, NotALength> {
        let bad = || NotALength(text.to_string());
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decibels_round_trip() {
        for db in [-30.0, -3.0, 0.0, 3.0, 10.0, 47.5] {
            assert!((to_db(from_db(db)) - db).abs() < 1e-12);
        }
        assert!((from_db(3.0) - 1.995_262_314_968_879_5).abs() < 1e-15);
    }

    #[test]
    fn wavelength_at_2_4_ghz_is_12_5_cm() {
        assert!((default_wavelength() - 0.124_913_524_166_666_7).abs() < 1e-12);
    }

    #[test]
    fn lengths_in_metres_and_wavelengths() {
        let metres = |text: &str| text.parse::<Length>().map(|l| l.metres(0.125));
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
            assert_eq!(metres(bad), Err(NotALength(bad.to_string())), "{bad}");
        }
    }
}
