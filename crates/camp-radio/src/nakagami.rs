use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Gamma};
use statrs::function::gamma::ln_gamma;

use crate::distribution::SnrDistribution;
use crate::error::RadioError;
use crate::special::{gamma_p, gamma_q, inverse_gamma_regularized};

/// The SNR under Nakagami-m fading (thesis (2.5)-(2.7)): a Gamma distribution with shape `m`
/// and mean `omega`. Rayleigh fading, the exponential distribution (2.4), is `m = 1`.
///
/// `m` must lie in [`Nakagami::MIN_M`, `Nakagami::MAX_M`], the range the model is defined and
/// tested on; a moment fit to measured data outside it is clamped ([`Nakagami::fit`]), and
/// [`crate::trace`] reports the raw estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nakagami {
    m: f64,
    omega: f64,
    sampler: Gamma<f64>,
}

impl Nakagami {
    /// The smallest `m`: Nakagami's distribution is derived for `m >= 1/2` (one-sided Gaussian
    /// fading); below it thresholds become `-inf` and the correlated kernel's Bessel order
    /// leaves its domain.
    pub const MIN_M: f64 = 0.5;

    /// The largest `m` the quadratures and quantiles are tested at: at `m = 100` the SNR's
    /// standard deviation is a tenth of its mean, so fading has all but gone, while far larger
    /// `m` slow the incomplete gamma function to a crawl (`m = 1e15` took minutes).
    pub const MAX_M: f64 = 100.0;

    /// Nakagami-m fading with mean SNR `omega` (linear) and `m` in [`Self::MIN_M`,
    /// [`Self::MAX_M`]].
    pub fn new(m: f64, omega: f64) -> Result<Self, RadioError> {
        RadioError::check(
            (Self::MIN_M..=Self::MAX_M).contains(&m),
            "m",
            m,
            "a Nakagami m in [0.5, 100]",
        )?;
        RadioError::check(
            omega > 0.0 && omega.is_finite(),
            "omega",
            omega,
            "a finite SNR > 0",
        )?;
        let sampler = Gamma::new(m, omega / m).map_err(|_| RadioError::InvalidParameter {
            name: "m",
            value: m,
            expected: "a shape the Gamma sampler accepts",
        })?;
        Ok(Nakagami { m, omega, sampler })
    }

    /// Rayleigh fading (`m = 1`): an exponentially distributed SNR with mean `omega`.
    pub fn rayleigh(omega: f64) -> Result<Self, RadioError> {
        Nakagami::new(1.0, omega)
    }

    /// The moment estimate of (2.6): `omega` the sample mean and `m = omega^2 / variance`,
    /// clamped to [`Self::MIN_M`, `Self::MAX_M`] (the nearest fading the model has).
    pub fn fit(samples: &[f64]) -> Result<Self, RadioError> {
        if let Some(&bad) = samples.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
            return Err(RadioError::InvalidParameter {
                name: "sample",
                value: bad,
                expected: "a finite SNR >= 0",
            });
        }
        let m = crate::stats::moment_m(samples);
        if !(m.is_finite() && m > 0.0) {
            return Err(RadioError::TooFewSamples {
                needed: 2,
                found: samples.len(),
            });
        }
        Nakagami::new(
            m.clamp(Self::MIN_M, Self::MAX_M),
            samples.iter().sum::<f64>() / samples.len() as f64,
        )
    }

    /// The Nakagami parameter `m`.
    pub fn m(&self) -> f64 {
        self.m
    }

    /// The mean SNR `omega`.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The mean, `omega`.
    pub fn mean(&self) -> f64 {
        self.omega
    }

    /// The variance, `omega^2 / m`.
    pub fn variance(&self) -> f64 {
        self.omega * self.omega / self.m
    }

    /// The natural logarithm of the density.
    pub fn ln_pdf(&self, snr: f64) -> f64 {
        if snr < 0.0 {
            return f64::NEG_INFINITY;
        }
        if snr == 0.0 {
            // The density at 0 is 0 for m > 1, 1/omega for m = 1 and unbounded for m < 1.
            return match self.m.partial_cmp(&1.0) {
                Some(std::cmp::Ordering::Less) => f64::INFINITY,
                Some(std::cmp::Ordering::Equal) => -self.omega.ln(),
                _ => f64::NEG_INFINITY,
            };
        }
        let x = self.m * snr / self.omega;
        (self.m / self.omega).ln() - ln_gamma(self.m) + (self.m - 1.0) * x.ln() - x
    }

    /// `n` samples drawn from ChaCha8 seeded with `seed`, the generator camp's commands draw
    /// with: the same seed gives the same samples on every machine.
    pub fn samples(&self, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n).map(|_| self.sampler.sample(&mut rng)).collect()
    }

    /// The `p`-quantile: the SNR below which the probability is `p`.
    pub fn quantile(&self, p: f64) -> f64 {
        self.quantile_from(p, 1.0 - p)
    }

    /// The upper quantile: the SNR above which the probability is `q` (precise for tiny `q`).
    pub fn upper_quantile(&self, q: f64) -> f64 {
        self.quantile_from(1.0 - q, q)
    }

    /// The quantile given both tail probabilities, `p` below and `q = 1 - p` above, for
    /// callers that know both more precisely than `1 - p` (e.g. from `exp` and `expm1`).
    pub fn quantile_from(&self, p: f64, q: f64) -> f64 {
        if self.m == 1.0 {
            // Rayleigh: the exponential quantile in closed form, from the more precise tail.
            return self.omega * if p < 0.5 { -(-p).ln_1p() } else { -q.ln() };
        }
        self.omega / self.m * inverse_gamma_regularized(self.m, p, q)
    }
}

impl SnrDistribution for Nakagami {
    fn pdf(&self, snr: f64) -> f64 {
        self.ln_pdf(snr).exp()
    }

    fn cdf(&self, snr: f64) -> f64 {
        gamma_p(self.m, self.m * snr / self.omega)
    }

    fn sf(&self, snr: f64) -> f64 {
        gamma_q(self.m, self.m * snr / self.omega)
    }

    fn support(&self) -> (f64, f64) {
        (
            self.quantile(1e-16).max(f64::MIN_POSITIVE),
            self.upper_quantile(1e-16),
        )
    }
}

impl Distribution<f64> for Nakagami {
    /// Draws an SNR sample (Gamma with shape `m`, scale `omega / m`).
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        self.sampler.sample(rng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expectation;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn rayleigh_cdf_is_the_exponential_cdf() {
        for omega in [0.5, 1.0, 2.0] {
            let d = Nakagami::rayleigh(omega).unwrap();
            for z in [1e-6, 0.01, 0.3, 1.0, 2.5, 10.0] {
                let exact = -(-z / omega).exp_m1();
                assert!((d.cdf(z) - exact).abs() < 1e-12, "omega = {omega}, z = {z}");
                assert!((d.sf(z) - (-z / omega).exp()).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn quantile_inverts_the_cdf() {
        for m in [Nakagami::MIN_M, 1.0, 1.53, 3.0, 90.0, Nakagami::MAX_M] {
            let d = Nakagami::new(m, 2.0).unwrap();
            for z in [1e-4, 0.1, 1.0, 2.0, 5.0, 9.0] {
                let p = d.cdf(z);
                if p > 1e-300 && p < 1.0 {
                    let back = d.quantile(p);
                    assert!(
                        (back - z).abs() < 1e-9 * z.max(1.0),
                        "m = {m}, z = {z}: {back}"
                    );
                }
                let q = d.sf(z);
                if q > 1e-300 && q < 0.5 {
                    assert!(
                        (d.upper_quantile(q) - z).abs() < 1e-9 * z.max(1.0),
                        "m = {m}, z = {z}"
                    );
                }
            }
        }
    }

    #[test]
    fn density_integrates_to_one_with_the_stated_moments() {
        for m in [Nakagami::MIN_M, 0.6, 1.0, 1.5, 4.0, 30.0, Nakagami::MAX_M] {
            let d = Nakagami::new(m, 1.7).unwrap();
            let mass = expectation(&d, |_| 1.0).value;
            let mean = expectation(&d, |g| g).value;
            let second = expectation(&d, |g| g * g).value;
            assert!((mass - 1.0).abs() < 1e-10, "m = {m}: mass {mass}");
            assert!((mean - d.mean()).abs() < 1e-10);
            assert!((second - mean * mean - d.variance()).abs() < 1e-9);
        }
    }

    #[test]
    fn moment_fit_recovers_the_parameters() {
        let truth = Nakagami::new(1.5, 0.8).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let samples: Vec<f64> = (0..200_000).map(|_| truth.sample(&mut rng)).collect();
        let fit = Nakagami::fit(&samples).unwrap();
        // Standard errors for n = 2e5: omega ~ 0.8/sqrt(1.5 n) = 0.0015, m ~ 0.006; 4 sigma.
        assert!((fit.omega() - 0.8).abs() < 0.006, "{fit:?}");
        assert!((fit.m() - 1.5).abs() < 0.025, "{fit:?}");
    }

    #[test]
    fn fits_outside_the_model_clamp_to_its_range() {
        // Two-point samples with a large spread (m ~ 0.2) and a tiny one (m ~ 1e6).
        let wild: Vec<f64> = (0..100)
            .map(|i| if i % 10 == 0 { 20.0 } else { 0.01 })
            .collect();
        assert!(crate::stats::moment_m(&wild) < Nakagami::MIN_M);
        assert_eq!(Nakagami::fit(&wild).unwrap().m(), Nakagami::MIN_M);
        let calm: Vec<f64> = (0..100).map(|i| 1.0 + 1e-3 * f64::from(i % 2)).collect();
        assert_eq!(Nakagami::fit(&calm).unwrap().m(), Nakagami::MAX_M);
    }

    #[test]
    fn invalid_parameters_are_named() {
        let err = Nakagami::new(-1.0, 1.0).unwrap_err();
        assert!(err.to_string().contains("m = -1"), "{err}");
        // Below 1/2 (thresholds of -inf) and beyond the tested range (minutes per quadrature).
        for m in [0.3, 1e-300, 1e-308, 100.5, 1e15, f64::INFINITY, f64::NAN] {
            assert!(Nakagami::new(m, 1.0).is_err(), "m = {m}");
        }
        assert!(Nakagami::new(1.0, f64::NAN).is_err());
        assert!(Nakagami::fit(&[1.0]).is_err());
        assert!(Nakagami::fit(&[1.0, 1.0, 1.0]).is_err());
        assert!(Nakagami::fit(&[1.0, -2.0, 3.0]).is_err());
        assert_eq!(Nakagami::rayleigh(2.0).unwrap().pdf(0.0), 0.5);
        assert_eq!(Nakagami::new(2.0, 2.0).unwrap().pdf(0.0), 0.0);
    }
}
