//! The channel flags shared by every command that evaluates a utility: the fading, the
//! utility, and the throughput's packet parameters; and the translation of the libraries'
//! parameter names into the flags that set them.

use anyhow::Result;
use camp_radio::utility::{Capacity, LinkUtility, Throughput};
use camp_radio::{Nakagami, RadioError, units};
use clap::{Args, ValueEnum};
use serde::Serialize;

use crate::{BadInput, MAX_DB, flags};

/// The longest packet the flags take, bytes.
pub const MAX_PACKET_BYTES: usize = 65_535;

/// The highest packet rate the flags take, packets/s.
pub const MAX_PACKET_RATE: f64 = 1e6;

/// The largest BER scale kappa the flags take (the thesis' numbers need 1 to 4).
pub const MAX_BER_SCALE: f64 = 100.0;

/// Which link utility to maximise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum UtilityKind {
    /// Shannon capacity, normalised to 1 bit/s when driving at constant speed (L742).
    Capacity,
    /// QPSK packet throughput, packets/s (2.3).
    Throughput,
}

/// The channel a command evaluates.
#[derive(Debug, Clone, Args)]
pub struct ChannelArgs {
    /// Mean SNR Omega, dB (within +-300) [default: 0].
    #[arg(
        long,
        allow_negative_numbers = true,
        value_parser = flags::real(-MAX_DB, MAX_DB)
    )]
    pub omega_db: Option<f64>,
    /// Nakagami m of the fading (1 is Rayleigh), from 0.5 to 100: Nakagami fading has
    /// m >= 1/2, and at 100 it has all but gone.
    #[arg(
        long,
        default_value_t = 1.0,
        value_parser = flags::real(Nakagami::MIN_M, Nakagami::MAX_M)
    )]
    pub m: f64,
    /// The utility to maximise.
    #[arg(long, value_enum, default_value_t = UtilityKind::Capacity)]
    pub utility: UtilityKind,
    /// Packet length Np, bytes, 1 to 65535 (throughput only) [default: 65].
    #[arg(long, value_parser = flags::count(1..=MAX_PACKET_BYTES))]
    pub packet_bytes: Option<usize>,
    /// Packet rate R0, packets/s, up to 1e6 (throughput only; 1 normalises as in the thesis'
    /// figures, its experiments used 64) [default: 1].
    #[arg(long, value_parser = flags::above(0.0, MAX_PACKET_RATE))]
    pub packet_rate: Option<f64>,
    /// kappa in the bit error rate Pb = Q(sqrt(kappa SNR)), up to 100 (throughput only): 1 is
    /// what the thesis states (2.9), 2 is what its chapter 3 throughput numbers follow (see
    /// docs/stopping.md) [default: 1].
    #[arg(long, value_parser = flags::above(0.0, MAX_BER_SCALE))]
    pub ber_scale: Option<f64>,
}

impl ChannelArgs {
    /// The mean SNR, dB.
    pub fn omega_db(&self) -> f64 {
        self.omega_db.unwrap_or(0.0)
    }

    /// This channel at mean SNR `omega_db` (one point of a sweep).
    pub fn at(&self, omega_db: f64) -> ChannelArgs {
        ChannelArgs {
            omega_db: Some(omega_db),
            ..self.clone()
        }
    }

    /// The nominal fading.
    pub fn fading(&self) -> Result<Nakagami> {
        Nakagami::new(self.m, units::from_db(self.omega_db()))
            .map_err(|e| in_flags(e.into(), &[("m", "--m"), ("omega", "--omega-db")]))
    }

    /// The packet rate, packet length and BER scale, or the flag given for capacity.
    fn packet(&self) -> Result<(f64, u32, f64), BadInput> {
        if self.utility == UtilityKind::Capacity {
            let given = [
                ("--packet-bytes", self.packet_bytes.is_some()),
                ("--packet-rate", self.packet_rate.is_some()),
                ("--ber-scale", self.ber_scale.is_some()),
            ];
            if let Some((flag, _)) = given.iter().find(|(_, set)| *set) {
                return Err(BadInput(format!(
                    "{flag} sets the throughput utility's packets; it has no effect with --utility capacity (add --utility throughput)"
                )));
            }
        }
        // The flag holds at most MAX_PACKET_BYTES, which fits a u32.
        Ok((
            self.packet_rate.unwrap_or(1.0),
            self.packet_bytes.unwrap_or(65) as u32,
            self.ber_scale.unwrap_or(1.0),
        ))
    }

    /// The utility, normalised against `fading` for capacity.
    pub fn utility(&self, fading: &Nakagami) -> Result<LinkUtility> {
        let (rate, bytes, kappa) = self.packet()?;
        Ok(match self.utility {
            UtilityKind::Capacity => LinkUtility::Capacity(Capacity::normalized(fading)),
            UtilityKind::Throughput => {
                LinkUtility::Throughput(Throughput::new(rate, bytes, kappa).map_err(|e| {
                    in_flags(
                        e.into(),
                        &[
                            ("packet_rate", "--packet-rate"),
                            ("packet_bytes", "--packet-bytes"),
                            ("ber_scale", "--ber-scale"),
                        ],
                    )
                })?)
            }
        })
    }
}

/// A sweep over the mean SNR (Figs 3.20, 4.3).
#[derive(Debug, Clone, Args)]
pub struct OmegaSweep {
    /// Sweep the mean SNR: Omega values in dB (within +-300), comma-separated, instead of
    /// --omega-db.
    #[arg(
        long,
        value_delimiter = ',',
        allow_negative_numbers = true,
        value_name = "DB",
        conflicts_with = "omega_db",
        value_parser = flags::real(-MAX_DB, MAX_DB)
    )]
    pub omegas_db: Vec<f64>,
}

impl OmegaSweep {
    /// The swept values, or the channel's single `--omega-db` without a sweep.
    pub fn values(&self, channel: &ChannelArgs) -> Vec<f64> {
        omega_values(&self.omegas_db, channel, &[0.0])
    }
}

/// The mean SNRs of a command: the sweep `sweep` if given, else `--omega-db` if given, else
/// `default`.
pub fn omega_values(sweep: &[f64], channel: &ChannelArgs, default: &[f64]) -> Vec<f64> {
    match (sweep, channel.omega_db) {
        ([], Some(db)) => vec![db],
        ([], None) => default.to_vec(),
        (values, _) => values.to_vec(),
    }
}

/// A library's complaint about a parameter, said with the flags that set it: `names` maps the
/// library's parameter names (`delta_max`) to flags (`--delta-max`), for the parameter and
/// wherever a name of two or more letters appears in what the library expected. Other errors
/// pass unchanged.
pub fn in_flags(error: anyhow::Error, names: &[(&str, &str)]) -> anyhow::Error {
    let Some((name, value, expected)) = invalid_parameter(&error) else {
        return error;
    };
    let (flag, expected) = camp_radio::renamed(name, &expected, names);
    BadInput(format!("{flag} {value} is invalid: {expected}")).into()
}

/// The name, value and expectation of an invalid-parameter error of camp's libraries.
fn invalid_parameter(error: &anyhow::Error) -> Option<(&'static str, f64, String)> {
    use camp_motion::MotionError;
    let radio = |e: &RadioError| match e {
        RadioError::InvalidParameter {
            name,
            value,
            expected,
        } => Some((*name, *value, expected.to_string())),
        RadioError::TooFewSamples { .. } => None,
    };
    if let Some(e) = error.downcast_ref::<RadioError>() {
        return radio(e);
    }
    match error.downcast_ref::<MotionError>()? {
        MotionError::InvalidParameter {
            name,
            value,
            expected,
        } => Some((*name, *value, expected.clone())),
        MotionError::Radio(e) => radio(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn library_names_become_flags() {
        let error = camp_motion::MotionError::InvalidParameter {
            name: "v_ref",
            value: 2.0,
            expected: "a speed > 0 and below v_max = 1 m/s (not v_max_2)".into(),
        };
        let said = in_flags(error.into(), &[("v_ref", "--v-ref"), ("v_max", "--v-max")]);
        assert_eq!(
            said.to_string(),
            "--v-ref 2 is invalid: a speed > 0 and below --v-max = 1 m/s (not v_max_2)"
        );
        assert!(said.downcast_ref::<BadInput>().is_some());
        let other = in_flags(anyhow::anyhow!("disk full"), &[("a", "--a")]);
        assert_eq!(other.to_string(), "disk full");
    }
}
