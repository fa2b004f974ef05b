//! Link utilities (thesis L332-358): capacity and packet throughput as functions of the SNR.
//!
//! Both are strictly increasing, so each has an inverse; the stopping rules of chapter 3 need
//! it to turn an expected utility into an SNR threshold.

use crate::distribution::{SnrDistribution, expectation};
use crate::error::RadioError;
use crate::special::{q_function, q_inverse};

/// A strictly increasing function of the SNR that a robot wants to be high.
pub trait Utility {
    /// The utility at `snr` (linear).
    fn value(&self, snr: f64) -> f64;
    /// The SNR at which the utility equals `u`: `0` at or below `value(0)`, `inf` at or above
    /// the supremum.
    fn inverse(&self, u: f64) -> f64;
}

impl<U: Utility + ?Sized> Utility for &U {
    fn value(&self, snr: f64) -> f64 {
        (**self).value(snr)
    }
    fn inverse(&self, u: f64) -> f64 {
        (**self).inverse(u)
    }
}

/// Either of the thesis' utilities, chosen at run time (a command-line flag, a sweep's
/// column).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinkUtility {
    /// Capacity.
    Capacity(Capacity),
    /// Packet throughput.
    Throughput(Throughput),
}

impl Utility for LinkUtility {
    fn value(&self, snr: f64) -> f64 {
        match self {
            LinkUtility::Capacity(u) => u.value(snr),
            LinkUtility::Throughput(u) => u.value(snr),
        }
    }
    fn inverse(&self, u: f64) -> f64 {
        match self {
            LinkUtility::Capacity(c) => c.inverse(u),
            LinkUtility::Throughput(t) => t.inverse(u),
        }
    }
}

/// Shannon capacity of an AWGN channel, `U_C = B log2(1 + gamma)` bits/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capacity {
    bandwidth_hz: f64,
}

impl Capacity {
    /// Capacity with bandwidth `bandwidth_hz`.
    pub fn new(bandwidth_hz: f64) -> Result<Self, RadioError> {
        RadioError::check(
            bandwidth_hz > 0.0 && bandwidth_hz.is_finite(),
            "bandwidth_hz",
            bandwidth_hz,
            "a finite bandwidth > 0",
        )?;
        Ok(Capacity { bandwidth_hz })
    }

    /// The thesis' normalisation (L742): `B` chosen so that the expected capacity under
    /// `nominal` (the SNR when driving at constant speed) is 1 bit/s. For Rayleigh fading at
    /// 0 dB that is `B = ln 2 / (e E1(1)) = 1.1623 Hz`, where the thesis says 1.15.
    pub fn normalized(nominal: &impl SnrDistribution) -> Self {
        let bits_per_hz = expectation(nominal, |g| g.ln_1p()).value / std::f64::consts::LN_2;
        Capacity {
            bandwidth_hz: 1.0 / bits_per_hz,
        }
    }

    /// The bandwidth `B`, Hz.
    pub fn bandwidth_hz(&self) -> f64 {
        self.bandwidth_hz
    }
}

impl Utility for Capacity {
    fn value(&self, snr: f64) -> f64 {
        self.bandwidth_hz * snr.ln_1p() / std::f64::consts::LN_2
    }

    fn inverse(&self, u: f64) -> f64 {
        if u <= 0.0 {
            0.0
        } else {
            (u / self.bandwidth_hz * std::f64::consts::LN_2).exp_m1()
        }
    }
}

/// Packet throughput `U_T = R0 (1 - Pb(gamma))^(8 Np)` packets/s (2.3) with the QPSK bit error
/// rate `Pb = Q(sqrt(kappa gamma))` (2.9).
///
/// The text states `kappa = 1`, but the thesis' own throughput numbers fit `kappa = 2`
/// (chapter 3) and about `kappa = 4` (Table 4.1); `ber_scale` is `kappa`, default 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Throughput {
    packet_rate: f64,
    packet_bytes: u32,
    ber_scale: f64,
}

impl Default for Throughput {
    /// The thesis' normalised throughput: `R0 = 1`, `Np = 65`, `kappa = 1`.
    fn default() -> Self {
        Throughput {
            packet_rate: 1.0,
            packet_bytes: 65,
            ber_scale: 1.0,
        }
    }
}

impl Throughput {
    /// Throughput with the given packet rate, packet length and BER scale.
    pub fn new(packet_rate: f64, packet_bytes: u32, ber_scale: f64) -> Result<Self, RadioError> {
        RadioError::check(
            packet_rate > 0.0 && packet_rate.is_finite(),
            "packet_rate",
            packet_rate,
            "a finite rate > 0 packets/s",
        )?;
        RadioError::check(
            packet_bytes > 0,
            "packet_bytes",
            f64::from(packet_bytes),
            "at least 1 byte",
        )?;
        RadioError::check(
            ber_scale > 0.0 && ber_scale.is_finite(),
            "ber_scale",
            ber_scale,
            "a finite scale > 0",
        )?;
        Ok(Throughput {
            packet_rate,
            packet_bytes,
            ber_scale,
        })
    }

    /// The packet transmission rate `R0`, packets/s (the thesis normalises to 1; its
    /// experiments used 64): the throughput's supremum.
    pub fn packet_rate(&self) -> f64 {
        self.packet_rate
    }

    /// The packet length `Np`, bytes (65 in the thesis).
    pub fn packet_bytes(&self) -> u32 {
        self.packet_bytes
    }

    /// `kappa` in `Pb = Q(sqrt(kappa gamma))`.
    pub fn ber_scale(&self) -> f64 {
        self.ber_scale
    }

    /// The bit error rate `Q(sqrt(kappa gamma))`.
    pub fn bit_error_rate(&self, snr: f64) -> f64 {
        // Negative SNRs are clamped to 0; NaN stays NaN.
        q_function((self.ber_scale * if snr < 0.0 { 0.0 } else { snr }).sqrt())
    }

    fn bits(&self) -> f64 {
        8.0 * f64::from(self.packet_bytes)
    }
}

impl Utility for Throughput {
    fn value(&self, snr: f64) -> f64 {
        self.packet_rate * (self.bits() * (-self.bit_error_rate(snr)).ln_1p()).exp()
    }

    fn inverse(&self, u: f64) -> f64 {
        if u <= self.value(0.0) {
            return 0.0;
        }
        if u >= self.packet_rate {
            return f64::INFINITY;
        }
        let ber = -((u / self.packet_rate).ln() / self.bits()).exp_m1();
        let x = q_inverse(ber);
        x * x / self.ber_scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Nakagami;
    use statrs::function::exponential::integral;

    #[test]
    fn rayleigh_capacity_has_its_closed_form() {
        // E[log2(1 + gamma)] = e^(1/omega) E1(1/omega) / ln 2 for exponential gamma.
        for omega_db in [-10.0, 0.0, 3.0, 10.0, 20.0] {
            let omega = crate::units::from_db(omega_db);
            let d = Nakagami::rayleigh(omega).unwrap();
            let numeric = expectation(&d, |g| Capacity::new(1.0).unwrap().value(g)).value;
            let exact =
                (1.0 / omega).exp() * integral(1.0 / omega, 1).unwrap() / std::f64::consts::LN_2;
            assert!(
                (numeric / exact - 1.0).abs() < 1e-11,
                "omega = {omega_db} dB: {numeric} vs {exact}"
            );
        }
    }

    #[test]
    fn normalized_bandwidth_is_about_1_15_hz() {
        let b = Capacity::normalized(&Nakagami::rayleigh(1.0).unwrap()).bandwidth_hz();
        let exact = std::f64::consts::LN_2 / (1f64.exp() * integral(1.0, 1).unwrap());
        // The thesis' 1.15 Hz (L742) is this value, 1.1623, rounded down.
        assert!(
            (b - exact).abs() < 1e-10 && (b - 1.1623).abs() < 1e-4,
            "B = {b}"
        );
    }

    #[test]
    fn inverses_invert() {
        let c = Capacity::new(1.15).unwrap();
        let t = Throughput::new(64.0, 65, 2.0).unwrap();
        for snr in [1e-3, 0.5, 1.0, 4.0, 20.0, 60.0] {
            assert!((c.inverse(c.value(snr)) / snr - 1.0).abs() < 1e-12);
            let u = t.value(snr);
            if u > t.value(0.0) && u < t.packet_rate() {
                assert!((t.inverse(u) / snr - 1.0).abs() < 1e-9, "snr = {snr}");
            }
        }
        assert_eq!(t.inverse(0.0), 0.0);
        assert_eq!(t.inverse(64.0), f64::INFINITY);
    }

    #[test]
    fn throughput_is_a_steep_increasing_curve() {
        let t = Throughput::default();
        let values: Vec<f64> = (0..60)
            .map(|db| t.value(crate::units::from_db(f64::from(db) * 0.5 - 5.0)))
            .collect();
        assert!(values.windows(2).all(|w| w[1] >= w[0]));
        // Half of the 520-bit packets get through at 9.54 dB (kappa = 1), where
        // Q(sqrt(9.0)) = 1.35e-3 and (1 - 1.35e-3)^520 = 0.496.
        assert!((t.value(9.0) - 0.496).abs() < 1e-3, "{}", t.value(9.0));
        assert!((crate::units::to_db(t.inverse(0.5)) - 9.55).abs() < 0.02);
        assert!(Throughput::new(1.0, 0, 1.0).is_err());
    }
}
