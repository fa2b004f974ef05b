//! What every area's bindings share: the CLI's value ranges with its messages (named by the
//! Python argument), lengths, the carrier, the channel, and library errors renamed.

use std::ops::RangeInclusive;

use camp_motion::MotionError;
use camp_radio::utility::{Capacity, LinkUtility, Throughput};
use camp_radio::{Nakagami, RadioError, units};
use pyo3::prelude::*;

use crate::errors;

pub use camp_radio::limits::MAX_DB;

/// `v` as the CLI writes a bound: `1e308`, not three hundred digits.
pub fn shown(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn range(name: &str, v: f64, lo: f64, hi: f64, ends: (char, char)) -> PyResult<f64> {
    let inside = match ends {
        ('[', ']') => lo <= v && v <= hi,
        ('(', ']') => lo < v && v <= hi,
        _ => lo < v && v < hi,
    };
    if v.is_nan() {
        return Err(errors::input(format!("{name}: expected a number, got NaN")));
    }
    if inside {
        Ok(v)
    } else {
        Err(errors::input(format!(
            "{name}: expected a number in {}{}, {}{}, got {}",
            ends.0,
            shown(lo),
            shown(hi),
            ends.1,
            shown(v)
        )))
    }
}

/// `v` in `[lo, hi]`, as the CLI's `flags::real`.
pub fn real(name: &str, v: f64, lo: f64, hi: f64) -> PyResult<f64> {
    range(name, v, lo, hi, ('[', ']'))
}

/// `v` in `(lo, hi]`, as the CLI's `flags::above`.
pub fn above(name: &str, v: f64, lo: f64, hi: f64) -> PyResult<f64> {
    range(name, v, lo, hi, ('(', ']'))
}

/// `v` in `(lo, hi)`, as the CLI's `flags::open`.
pub fn open(name: &str, v: f64, lo: f64, hi: f64) -> PyResult<f64> {
    range(name, v, lo, hi, ('(', ')'))
}

/// A whole number in `range`, as the CLI's `flags::count`.
pub fn count(name: &str, v: i64, range: RangeInclusive<usize>) -> PyResult<usize> {
    match usize::try_from(v) {
        Ok(n) if range.contains(&n) => Ok(n),
        _ => Err(errors::input(format!(
            "{name}: expected a whole number in {range:?}, got {v}"
        ))),
    }
}

/// A time limit in `(0, 1e6]` s, as the CLI's `--time-limit`; `None` for none.
pub fn time_limit(seconds: Option<f64>) -> PyResult<Option<std::time::Duration>> {
    seconds
        .map(|s| {
            above("time_limit", s, 0.0, camp_coord::planner::MAX_TIME_LIMIT_S)
                .map(std::time::Duration::from_secs_f64)
        })
        .transpose()
}

/// A level in dB within +-300, optional.
pub fn level(name: &str, v: Option<f64>) -> PyResult<Option<f64>> {
    v.map(|v| real(name, v, -MAX_DB, MAX_DB)).transpose()
}

/// A length: metres as a number, or text in metres or wavelengths (`"2lambda"`,
/// `"lambda/12"`).
#[derive(Debug, Clone, Copy)]
pub struct LengthArg(pub camp_radio::units::Length);

impl<'a, 'py> FromPyObject<'a, 'py> for LengthArg {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if let Ok(m) = obj.extract::<f64>() {
            return Ok(LengthArg(camp_radio::units::Length::Metres(m)));
        }
        let text: String = obj.extract().map_err(|_| {
            let shown = obj.repr().map(|r| r.to_string()).unwrap_or_default();
            errors::input(format!(
                "expected a length in metres (a number) or text such as '2lambda', got \
                 {shown}"
            ))
        })?;
        text.parse().map(LengthArg).map_err(errors::input)
    }
}

/// The length `length` in metres, refused unless in `(lo, hi]`, as the CLI's
/// `length::within`.
pub fn metres(
    name: &str,
    length: camp_radio::units::Length,
    wavelength: f64,
    lo: f64,
    hi: f64,
) -> PyResult<f64> {
    let m = length.metres(wavelength);
    if m > lo && m <= hi {
        Ok(m)
    } else {
        Err(errors::input(format!(
            "{name} must be a length in ({lo}, {hi}] m, got {m} m"
        )))
    }
}

/// The carrier wavelength: `wavelength` (m), or `c / frequency_hz`, or 2.4 GHz's.
pub fn wavelength(frequency_hz: Option<f64>, wavelength: Option<f64>) -> PyResult<f64> {
    let (lo, hi) = (1e6, 1e11);
    match (frequency_hz, wavelength) {
        (Some(_), Some(_)) => Err(errors::input(
            "frequency_hz and wavelength both set the carrier: give one",
        )),
        (_, Some(w)) => real(
            "wavelength",
            w,
            units::wavelength(hi),
            units::wavelength(lo),
        ),
        (Some(f), None) => Ok(units::wavelength(real("frequency_hz", f, lo, hi)?)),
        (None, None) => Ok(units::default_wavelength()),
    }
}

/// The channel flags of `camp stopping` and `camp timed` (the CLI's `ChannelArgs`).
#[derive(Debug, Clone, Copy)]
pub struct Channel {
    /// Nakagami m.
    pub m: f64,
    /// Whether the utility is throughput (else capacity).
    pub throughput: bool,
    /// Packet length, bytes.
    pub packet_bytes: Option<i64>,
    /// Packet rate, packets/s.
    pub packet_rate: Option<f64>,
    /// The BER scale kappa.
    pub ber_scale: Option<f64>,
}

impl Channel {
    /// The channel, checked as the CLI's flags are.
    pub fn new(
        m: f64,
        utility: &str,
        packet_bytes: Option<i64>,
        packet_rate: Option<f64>,
        ber_scale: Option<f64>,
    ) -> PyResult<Self> {
        real("m", m, Nakagami::MIN_M, Nakagami::MAX_M)?;
        let throughput = match utility {
            "capacity" => false,
            "throughput" => true,
            other => {
                return Err(errors::input(format!(
                    "utility: expected 'capacity' or 'throughput', got {other:?}"
                )));
            }
        };
        if let Some(b) = packet_bytes {
            count("packet_bytes", b, 1..=65_535)?;
        }
        if let Some(r) = packet_rate {
            above("packet_rate", r, 0.0, 1e6)?;
        }
        if let Some(k) = ber_scale {
            above("ber_scale", k, 0.0, 100.0)?;
        }
        if !throughput {
            let given = [
                ("packet_bytes", packet_bytes.is_some()),
                ("packet_rate", packet_rate.is_some()),
                ("ber_scale", ber_scale.is_some()),
            ];
            if let Some((name, _)) = given.iter().find(|(_, set)| *set) {
                return Err(errors::input(format!(
                    "{name} sets the throughput utility's packets; it has no effect with \
                     utility='capacity' (add utility='throughput')"
                )));
            }
        }
        Ok(Channel {
            m,
            throughput,
            packet_bytes,
            packet_rate,
            ber_scale,
        })
    }

    /// The name of the utility, as the CLI's JSON writes it.
    pub fn utility_name(&self) -> &'static str {
        if self.throughput {
            "throughput"
        } else {
            "capacity"
        }
    }

    /// The fading at mean SNR `omega_db`.
    pub fn fading(&self, omega_db: f64) -> PyResult<Nakagami> {
        real("omega_db", omega_db, -MAX_DB, MAX_DB)?;
        Nakagami::new(self.m, units::from_db(omega_db))
            .map_err(|e| radio_error(&e, &[("omega", "omega_db")]))
    }

    /// The utility, normalised against `fading` for capacity.
    pub fn utility(&self, fading: &Nakagami) -> PyResult<LinkUtility> {
        if !self.throughput {
            return Ok(LinkUtility::Capacity(Capacity::normalized(fading)));
        }
        // At most 65 535 bytes, checked above.
        let bytes = self.packet_bytes.unwrap_or(65) as u32;
        Throughput::new(
            self.packet_rate.unwrap_or(1.0),
            bytes,
            self.ber_scale.unwrap_or(1.0),
        )
        .map(LinkUtility::Throughput)
        .map_err(|e| radio_error(&e, &[]))
    }
}

/// A channel-model error as bad input, its parameter named as the Python argument.
pub fn radio_error(error: &RadioError, names: &[(&str, &str)]) -> PyErr {
    match error {
        RadioError::InvalidParameter {
            name,
            value,
            expected,
        } => invalid(name, *value, expected, names),
        other => errors::input(other),
    }
}

/// A motion-layer error as bad input, its parameters named as the Python arguments.
pub fn motion_error(error: &MotionError, names: &[(&str, &str)]) -> PyErr {
    match error {
        MotionError::InvalidParameter {
            name,
            value,
            expected,
        } => invalid(name, *value, expected, names),
        MotionError::Radio(e) => radio_error(e, names),
    }
}

/// `name = value is invalid: expected`, with the library's names of `names` replaced by
/// the Python arguments that set them, as the CLI says them with its flags.
fn invalid(name: &str, value: f64, expected: &str, names: &[(&str, &str)]) -> PyErr {
    let (argument, expected) = camp_radio::renamed(name, expected, names);
    errors::input(format!("{argument} = {value} is invalid: {expected}"))
}
