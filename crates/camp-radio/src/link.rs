//! Link budgets (thesis L360-372): from transmit power to the mean SNR at a distance.

use std::f64::consts::PI;

use crate::error::RadioError;
use crate::quadrature::{self, Tolerance};
use crate::special;
use crate::units;
use crate::utility::Throughput;

/// A radio transceiver's data sheet, as far as the channel model needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transceiver {
    /// Carrier frequency, Hz.
    pub frequency_hz: f64,
    /// Transmit power, dBm.
    pub tx_power_dbm: f64,
    /// Raw bit rate, bit/s.
    pub bit_rate_bps: f64,
    /// Noise floor of the receiver, dBm.
    pub noise_floor_dbm: f64,
    /// Packets sent per second by the thesis' base station, `R0`.
    pub packet_rate: f64,
    /// Packet length `Np`, bytes.
    pub packet_bytes: u32,
}

impl Transceiver {
    /// The Tmote Sky with its CC2420 radio as used in the thesis' experiments (L438-442,
    /// L783-789): 2.4 GHz, 0 dBm, 250 kbit/s, noise floor -96 dBm, 64 packets/s of 65 bytes.
    pub const TMOTE_SKY: Transceiver = Transceiver {
        frequency_hz: 2.4e9,
        tx_power_dbm: 0.0,
        bit_rate_bps: 250e3,
        noise_floor_dbm: -96.0,
        packet_rate: 64.0,
        packet_bytes: 65,
    };

    /// The carrier wavelength, m.
    pub fn wavelength(&self) -> f64 {
        units::wavelength(self.frequency_hz)
    }

    /// The throughput utility of this radio's packet stream with BER scale `ber_scale`.
    pub fn throughput(&self, ber_scale: f64) -> Result<Throughput, RadioError> {
        Throughput::new(self.packet_rate, self.packet_bytes, ber_scale)
    }
}

/// Mean received power and SNR under log-distance path loss:
/// `P_RX = P_TX + G_TX + G_RX + 20 log10(lambda / 4 pi) - 10 n log10(d)` (d in metres), and
/// `SNR = P_RX - noise floor` (all in dB). Shadowing and fading come on top (see
/// [`crate::field::Composite`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkBudget {
    /// Transmit power, dBm.
    pub tx_power_dbm: f64,
    /// Sum of the transmit and receive antenna gains, dB.
    pub antenna_gains_db: f64,
    /// Carrier wavelength, m.
    pub wavelength_m: f64,
    /// Path-loss exponent `n` (1.5 < n < 5.5 is reported in the literature, L366).
    pub path_loss_exponent: f64,
    /// Receiver noise floor, dBm.
    pub noise_floor_dbm: f64,
    /// Distances below this are treated as this: the far-field model means nothing closer.
    pub min_distance_m: f64,
}

impl LinkBudget {
    /// A link between two `radio`s with isotropic antennas and path-loss exponent `n`.
    pub fn new(radio: &Transceiver, path_loss_exponent: f64) -> Result<Self, RadioError> {
        RadioError::check(
            path_loss_exponent >= 0.0 && path_loss_exponent.is_finite(),
            "path_loss_exponent",
            path_loss_exponent,
            "a finite exponent >= 0 (0: no path loss)",
        )?;
        Ok(LinkBudget {
            tx_power_dbm: radio.tx_power_dbm,
            antenna_gains_db: 0.0,
            wavelength_m: radio.wavelength(),
            path_loss_exponent,
            noise_floor_dbm: radio.noise_floor_dbm,
            min_distance_m: 1.0,
        })
    }

    /// The path loss at distance `d` metres, dB.
    pub fn path_loss_db(&self, d: f64) -> f64 {
        -20.0 * (self.wavelength_m / (4.0 * PI)).log10()
            + 10.0
                * self.path_loss_exponent
                * (if d < self.min_distance_m {
                    self.min_distance_m
                } else {
                    d
                })
                .log10()
    }

    /// The mean received power at distance `d`, dBm.
    pub fn rss_dbm(&self, d: f64) -> f64 {
        self.tx_power_dbm + self.antenna_gains_db - self.path_loss_db(d)
    }

    /// The mean SNR at distance `d`, dB.
    pub fn snr_db(&self, d: f64) -> f64 {
        self.rss_dbm(d) - self.noise_floor_dbm
    }
}

/// The fade margin, dB, that the received power falls below with probability `outage`:
/// `P(10 log10(G S) < -margin) = outage`, where the multipath gain `G` is Nakagami-`m` power
/// of mean 1 (a Gamma variable of shape `m`) and the shadowing `S` lognormal with
/// `shadowing_db` standard deviation in dB, independent (the composite model of Section 2.1).
/// A link budgeted with this margin is open at least `1 - outage` of the time.
pub fn fade_margin_db(m: f64, shadowing_db: f64, outage: f64) -> Result<f64, RadioError> {
    RadioError::check(m >= 0.5 && m.is_finite(), "nakagami_m", m, "finite, >= 0.5")?;
    RadioError::check(
        (0.0..=30.0).contains(&shadowing_db),
        "shadowing_db",
        shadowing_db,
        "within [0, 30] dB",
    )?;
    RadioError::check(
        outage > 0.0 && outage < 1.0,
        "outage_probability",
        outage,
        "within (0, 1)",
    )?;
    // Without shadowing, the margin is the fading's own quantile.
    let quantile = special::inverse_gamma_regularized(m, outage, 1.0 - outage) / m;
    let fading_margin = -10.0 * quantile.log10();
    if shadowing_db == 0.0 {
        return Ok(fading_margin);
    }
    // P(gain < -margin dB), averaging the fading's distribution over the shadowing's standard
    // normal z: it falls as the margin grows, so bisection finds the margin that gives `outage`.
    let below = |margin: f64| {
        let density = |z: f64| {
            let u = 10f64.powf((-margin - shadowing_db * z) / 10.0);
            (-0.5 * z * z).exp() / (2.0 * PI).sqrt() * special::gamma_p(m, m * u)
        };
        quadrature::integrate(density, &[-9.0, -3.0, 0.0, 3.0, 9.0], Tolerance::default()).value
    };
    let step = 10.0 * shadowing_db;
    let (mut lo, mut hi) = (fading_margin - step, fading_margin + step);
    while below(lo) < outage {
        lo -= step;
    }
    while below(hi) > outage {
        hi += step;
    }
    while hi - lo > 1e-9 {
        let mid = 0.5 * (lo + hi);
        if below(mid) > outage {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fade_margin_is_the_outage_quantile_of_the_composite_gain() {
        // Rayleigh alone: P(G < u) = 1 - exp(-u), so the 1 % margin is -10 log10(-ln 0.99).
        let rayleigh = fade_margin_db(1.0, 0.0, 0.01).unwrap();
        assert!(
            (rayleigh + 10.0 * (-(0.99f64).ln()).log10()).abs() < 1e-9,
            "{rayleigh}"
        );
        // Lognormal shadowing alone, the limit of a nearly constant fading (m large): the
        // margin tends to sigma Q^-1(outage) = 4 * 2.326 dB, less what the fading keeps.
        let shadowed = fade_margin_db(1e4, 4.0, 0.01).unwrap();
        assert!((shadowed - 4.0 * 2.326_347_874).abs() < 0.05, "{shadowed}");
        // Both: more than either, less than their sum; a rarer outage needs more.
        let both = fade_margin_db(1.0, 4.0, 0.01).unwrap();
        assert!(
            both > rayleigh && both > shadowed && both < rayleigh + shadowed,
            "{both}"
        );
        assert!(fade_margin_db(1.0, 4.0, 0.001).unwrap() > both);
        // Monte Carlo: the composite gain falls below -margin in about 1 % of 200 000 draws.
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let draws = 200_000;
        let below = (0..draws)
            .filter(|_| {
                let fading_db = 10.0 * (-(1.0 - rng.random::<f64>()).ln()).log10();
                let (u1, u2): (f64, f64) = (rng.random(), rng.random());
                let z = (-2.0 * (1.0 - u1).ln()).sqrt() * (2.0 * PI * u2).cos();
                fading_db + 4.0 * z < -both
            })
            .count();
        // Binomial sd sqrt(0.01 * 0.99 / 2e5) = 2.2e-4: four of them.
        let share = below as f64 / draws as f64;
        assert!((share - 0.01).abs() < 9e-4, "{share}");
        assert!(fade_margin_db(1.0, 4.0, 1.0).is_err() && fade_margin_db(0.2, 0.0, 0.1).is_err());
    }

    #[test]
    fn free_space_loss_at_2_4_ghz() {
        let link = LinkBudget::new(&Transceiver::TMOTE_SKY, 2.0).unwrap();
        // 20 log10(4 pi / lambda) = 40.05 dB at 1 m, +20 dB per decade.
        let at_one_metre = 20.0 * (4.0 * PI / link.wavelength_m).log10();
        assert!((link.path_loss_db(1.0) - at_one_metre).abs() < 1e-12);
        assert!((at_one_metre - 40.05).abs() < 0.01);
        assert!((link.path_loss_db(10.0) - link.path_loss_db(1.0) - 20.0).abs() < 1e-12);
        assert!((link.snr_db(1.0) - (96.0 - at_one_metre)).abs() < 1e-12);
        assert_eq!(link.path_loss_db(0.01), link.path_loss_db(1.0));
    }
}
