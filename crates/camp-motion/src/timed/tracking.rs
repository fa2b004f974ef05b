use num_complex::Complex64;
use serde::Serialize;

use crate::MotionError;

/// The tracking loop of time-triggered stopping (L1045-1196): a PI controller adds an offset
/// `u` (dB) to the channel estimate, so the threshold policy's threshold becomes
/// `gamma_th = 10^(u/10) Omega_hat ln alpha`, and the robot stops less when it lags.
///
/// The loop is designed at the working point by pole placement, `G_Omega_Delta(z) = k0 (z-1) /
/// (z-a)^2`, with `d[k]` the change of `Delta` over a cycle, `Delta[k+1] = Delta[k] + d[k]` and
/// `u[k] = -(Kp Delta[k] + Ki sum_{j<k} Delta[j])`, `Kp = 2(1-a)/k0`, `Ki = (1-a)^2/k0`
/// (the sign convention: positive `u` makes the robot catch up).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrackingLoop {
    /// Drive time per cycle `tau_d`, s.
    pub drive_s: f64,
    /// Reference speed, m/s.
    pub v_ref: f64,
    /// Driving speed `v_d`, m/s.
    pub v_drive: f64,
    /// The threshold policy's `alpha = sigma^2 / tau_d^2 + 1`.
    pub alpha: f64,
    /// The closed loop's double pole `a`, in (0, 1).
    pub pole: f64,
}

/// The circle criterion (4.8) evaluated on a frequency grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CircleCheck {
    /// `min over theta of Re G~(e^j theta)`.
    pub min_real: f64,
    /// Where the minimum is, rad.
    pub worst_theta: f64,
    /// The bound `-1 / (k_max - k0/4)` it must stay above.
    pub bound: f64,
    /// Whether finite gain is guaranteed (`min_real > bound`).
    pub holds: bool,
}

impl TrackingLoop {
    /// A loop for the given cycle, speeds, policy and pole.
    pub fn new(
        drive_s: f64,
        v_ref: f64,
        v_drive: f64,
        alpha: f64,
        pole: f64,
    ) -> Result<Self, MotionError> {
        let positive = |v: f64| v > 0.0 && v.is_finite();
        MotionError::check(
            positive(drive_s),
            "tau_d",
            drive_s,
            "a finite drive time > 0 s",
        )?;
        MotionError::check(positive(v_ref), "v_ref", v_ref, "a finite speed > 0 m/s")?;
        MotionError::check(
            v_drive.is_finite() && v_drive > v_ref,
            "v_d",
            v_drive,
            format!("a driving speed above v_ref = {v_ref} m/s"),
        )?;
        MotionError::check(
            alpha.is_finite() && alpha > 1.0,
            "alpha",
            alpha,
            "a finite stop factor > 1",
        )?;
        MotionError::check(
            pole > 0.0 && pole < 1.0,
            "a",
            pole,
            "a closed-loop pole in (0, 1)",
        )?;
        Ok(TrackingLoop {
            drive_s,
            v_ref,
            v_drive,
            alpha,
            pole,
        })
    }

    /// The static nonlinearity `f` (L1068-1074): the expected change of `Delta` over a cycle when
    /// the threshold is computed from an estimate `offset_db` above the true mean SNR (estimate
    /// error plus `u`), `tau_d (v_d - v_ref - v_ref alpha^(1 - 10^(offset/10)))`.
    pub fn expected_step(&self, offset_db: f64) -> f64 {
        let y = 10f64.powf(offset_db / 10.0);
        self.drive_s * (self.v_drive - self.v_ref - self.v_ref * self.alpha.powf(1.0 - y))
    }

    /// The slope of `f` at the working point, `k0 = tau_d v_ref ln(10) ln(alpha) / 10`.
    pub fn k0(&self) -> f64 {
        self.drive_s * self.v_ref * std::f64::consts::LN_10 * self.alpha.ln() / 10.0
    }

    /// The largest slope of `f`, `k_max = tau_d v_ref (ln 10 / 10) alpha^(1 - 1/ln alpha)`.
    pub fn k_max(&self) -> f64 {
        self.drive_s * self.v_ref * std::f64::consts::LN_10 / 10.0
            * self.alpha.powf(1.0 - 1.0 / self.alpha.ln())
    }

    /// The PI gains `(Kp, Ki)` of (4.6).
    pub fn gains(&self) -> (f64, f64) {
        let k0 = self.k0();
        (2.0 * (1.0 - self.pole) / k0, (1.0 - self.pole).powi(2) / k0)
    }

    /// The largest estimation error for which the analysis guarantees stability,
    /// `Omega_bar = tau_d (v_d - v_ref) / (k0 / 4)`, dB (12 dB in the thesis' design, L1186).
    pub fn omega_bar_db(&self) -> f64 {
        self.drive_s * (self.v_drive - self.v_ref) / (self.k0() / 4.0)
    }

    /// `G~(z) = F G / (1 + (k0/4) F G)` with `G = 1/(z-1)` and `F = Kp + Ki/(z-1)`.
    fn transformed(&self, z: Complex64) -> Complex64 {
        let (kp, ki) = self.gains();
        let w = z - 1.0;
        // F G = (Kp w + Ki) / w^2; multiplied out so that z = 1 is no singularity.
        let num = w * kp + ki;
        num / (w * w + num * (self.k0() / 4.0))
    }

    /// Proposition 4.3.1: evaluates (4.8) on `points` frequencies in `(0, pi]` (the real part is
    /// even in theta) and whether it holds.
    pub fn circle_criterion(&self, points: usize) -> CircleCheck {
        let bound = -1.0 / (self.k_max() - self.k0() / 4.0);
        let (mut min_real, mut worst_theta) = (f64::INFINITY, 0.0);
        for i in 1..=points.max(1) {
            let theta = std::f64::consts::PI * i as f64 / points.max(1) as f64;
            let re = self.transformed(Complex64::from_polar(1.0, theta)).re;
            if re < min_real {
                min_real = re;
                worst_theta = theta;
            }
        }
        CircleCheck {
            min_real,
            worst_theta,
            bound,
            holds: min_real > bound,
        }
    }

    /// The squared magnitude of the poles of `G~`, `(a^2 + 3) / 4` (the pole polynomial is
    /// `z^2 - (3+a)/2 z + (a^2+3)/4`; the thesis prints `3-a`).
    pub fn transformed_pole_magnitude_squared(&self) -> f64 {
        (self.pole * self.pole + 3.0) / 4.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parameters of Table 4.1 (L1186): tau_d = 5 s, alpha = 4, v_ref = 0.1, v_d = 0.2 m/s.
    fn thesis(a: f64) -> TrackingLoop {
        TrackingLoop::new(5.0, 0.1, 0.2, 4.0, a).unwrap()
    }

    #[test]
    fn slopes_match_the_nonlinearity() {
        let l = thesis(0.9);
        let h = 1e-6;
        let slope = (l.expected_step(h) - l.expected_step(-h)) / (2.0 * h);
        assert!((slope / l.k0() - 1.0).abs() < 1e-8);
        // The steepest point is where 10^(x/10) = 1 / ln(alpha).
        let x = 10.0 * (1.0 / 4f64.ln()).log10();
        let steepest = (l.expected_step(x + h) - l.expected_step(x - h)) / (2.0 * h);
        assert!((steepest / l.k_max() - 1.0).abs() < 1e-8);
        assert!(
            l.expected_step(0.0).abs() < 1e-15,
            "no drift at the working point"
        );
    }

    #[test]
    fn the_design_places_a_double_pole_at_a() {
        for a in [0.5, 0.9, 0.99] {
            let l = thesis(a);
            let (kp, ki) = l.gains();
            // Closed loop (z-1)^2 + k0 Kp (z-1) + k0 Ki = (z - a)^2: compare at two points.
            for z in [0.3, 2.0] {
                let w: f64 = z - 1.0;
                let poly = w * w + l.k0() * kp * w + l.k0() * ki;
                assert!((poly - (z - a) * (z - a)).abs() < 1e-12);
            }
            // The loop-transformed poles: roots of z^2 - (3+a)/2 z + (a^2+3)/4.
            let (b, c) = (-(3.0 + a) / 2.0, (a * a + 3.0) / 4.0);
            let disc = b * b - 4.0 * c;
            let magnitude2 = if disc < 0.0 {
                c
            } else {
                ((-b + disc.sqrt()) / 2.0).powi(2)
            };
            assert!(
                (magnitude2 - l.transformed_pole_magnitude_squared()).abs() < 1e-12
                    && magnitude2 < 1.0
            );
        }
    }

    #[test]
    fn the_circle_criterion_holds_for_a_from_one_half_and_omega_bar_is_12_db() {
        for a in [0.5, 0.6, 0.8, 0.9, 0.95, 0.99] {
            let check = thesis(a).circle_criterion(20_000);
            assert!(check.holds, "a = {a}: {check:?}");
        }
        let omega_bar = thesis(0.9).omega_bar_db();
        assert!(
            (omega_bar - 12.53).abs() < 0.01,
            "Omega_bar = {omega_bar} dB (thesis: 12 dB)"
        );
    }

    #[test]
    fn bad_loops_are_refused() {
        assert!(TrackingLoop::new(5.0, 0.1, 0.1, 4.0, 0.9).is_err());
        assert!(TrackingLoop::new(5.0, 0.1, 0.2, 4.0, 1.0).is_err());
        assert!(TrackingLoop::new(5.0, 0.1, 0.2, 4.0, 0.0).is_err());
        assert!(TrackingLoop::new(5.0, 0.1, 0.2, 1.0, 0.5).is_err());
    }
}
