//! Special functions the channel model needs beyond what the vetted crates provide directly:
//! the Gaussian tail `Q` and its inverse, the exponentially scaled modified Bessel function
//! `e^-x I_nu(x)` for any real order (the bivariate Nakagami density overflows without it), and
//! the inverse of the regularized incomplete gamma function (the Nakagami quantile).

use std::f64::consts::{FRAC_1_SQRT_2, PI, SQRT_2};

use statrs::function::gamma::{gamma_lr, gamma_ur, ln_gamma};

/// The regularized lower incomplete gamma function `P(a, x)`, total on `x` (statrs' panics
/// outside `0 < x < inf`).
pub fn gamma_p(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else if x == f64::INFINITY {
        1.0
    } else {
        gamma_lr(a, x)
    }
}

/// The regularized upper incomplete gamma function `Q(a, x) = 1 - P(a, x)`, accurate in the
/// upper tail, total on `x`.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        1.0
    } else if x == f64::INFINITY {
        0.0
    } else {
        gamma_ur(a, x)
    }
}

/// The Gaussian tail probability `Q(x) = P(N(0,1) > x) = erfc(x / sqrt 2) / 2`.
pub fn q_function(x: f64) -> f64 {
    0.5 * libm::erfc(x * FRAC_1_SQRT_2)
}

/// The inverse of [`q_function`]: the `x` with `Q(x) = p`, for `p` in `[0, 1]`.
///
/// A starting value from statrs' inverse erfc is polished by Newton steps on libm's erfc,
/// which is accurate to ~1e-16 relative also deep in the tail.
pub fn q_inverse(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::INFINITY;
    }
    if p >= 1.0 {
        return f64::NEG_INFINITY;
    }
    let mut x = SQRT_2 * statrs::function::erf::erfc_inv(2.0 * p);
    for _ in 0..3 {
        let density = (-0.5 * x * x).exp() / (2.0 * PI).sqrt();
        if density == 0.0 {
            break;
        }
        let step = (q_function(x) - p) / density;
        x += step;
        if step.abs() <= 1e-15 * x.abs().max(1.0) {
            break;
        }
    }
    x
}

/// The exponentially scaled modified Bessel function of the first kind, `e^-x I_nu(x)`, for
/// `x >= 0` and real `nu > -1`; `NaN` outside that domain (it never panics).
///
/// Below `x = 2` it sums the power series for every order but 0 and 1 (puruspe's general
/// routine loses digits there for non-integer orders, and its continued fraction does not
/// converge at all for tiny `x`); below `x = 700` it scales puruspe's `I_0`, `I_1` or `I_nu`
/// (with `I_-nu = I_nu + (2/pi) sin(nu pi) K_nu` for negative orders); above, where `I_nu`
/// overflows, it sums Hankel's asymptotic series until its terms stop shrinking, which there
/// is accurate to machine precision for `|nu| < 20`.
pub fn bessel_i_scaled(nu: f64, x: f64) -> f64 {
    if !(x >= 0.0 && nu > -1.0 && x.is_finite() && nu.is_finite()) {
        return f64::NAN;
    }
    if x == 0.0 {
        return if nu == 0.0 {
            1.0
        } else if nu > 0.0 {
            0.0
        } else {
            f64::INFINITY
        };
    }
    let integer_fast = nu == 0.0 || nu == 1.0;
    if x < 2.0 && !integer_fast {
        // I_nu(x) = sum_k (x/2)^(2k+nu) / (k! Gamma(k+nu+1)), all terms positive.
        let half = 0.5 * x;
        let mut term = (nu * half.ln() - ln_gamma(nu + 1.0)).exp();
        let mut sum = term;
        for k in 1..60 {
            term *= half * half / (k as f64 * (k as f64 + nu));
            sum += term;
            if term < 1e-17 * sum {
                break;
            }
        }
        return sum * (-x).exp();
    }
    if x < 700.0 && integer_fast {
        // Orders 0 and 1 (m = 1 and 2): puruspe's rational approximations, several times
        // faster than the general-order continued fractions and as accurate (higher integer
        // orders go through a recurrence that loses digits).
        return puruspe::In(nu as u32, x) * (-x).exp();
    }
    if x < 700.0 {
        let (i, k) = puruspe::Inu_Knu(nu.abs(), x);
        let i = if nu < 0.0 {
            i + 2.0 / PI * (-nu * PI).sin() * k
        } else {
            i
        };
        return i * (-x).exp();
    }
    let mu = 4.0 * nu * nu;
    let mut term = 1.0;
    let mut sum = 1.0;
    for k in 1..60 {
        let odd = (2 * k - 1) as f64;
        let next = -term * (mu - odd * odd) / (8.0 * k as f64 * x);
        if next.abs() >= term.abs() {
            break;
        }
        term = next;
        sum += term;
        if term.abs() < 1e-17 * sum.abs() {
            break;
        }
    }
    sum / (2.0 * PI * x).sqrt()
}

/// The inverse of the regularized incomplete gamma function: the `x >= 0` with
/// `P(a, x) = p` and `Q(a, x) = q`, where the caller passes both `p` and `q = 1 - p` so that
/// upper-tail quantiles keep their precision.
///
/// Newton's method on the logarithm of whichever of `P` and `Q` is smaller, as a function of
/// `ln x` (near-linear in the tails, so it converges fast there too), from the starting values
/// of Numerical Recipes (3rd ed., 6.2.1), kept inside a bracket so it cannot run away.
pub fn inverse_gamma_regularized(a: f64, p: f64, q: f64) -> f64 {
    debug_assert!(a > 0.0, "inverse_gamma_regularized needs a > 0, got {a}");
    if p.is_nan() || q.is_nan() || a.is_nan() {
        return f64::NAN;
    }
    if p <= 0.0 {
        return 0.0;
    }
    if q <= 0.0 {
        return f64::INFINITY;
    }
    let upper = q < p;
    let ln_target = if upper { q } else { p }.ln();
    let ln_gamma_a = ln_gamma(a);
    let mut x = if a > 1.0 {
        let t = (-2.0 * ln_target).sqrt();
        let mut z = (2.30753 + t * 0.27061) / (1.0 + t * (0.99229 + t * 0.04481)) - t;
        if !upper {
            z = -z;
        }
        (a * (1.0 - 1.0 / (9.0 * a) - z / (3.0 * a.sqrt())).powi(3)).max(1e-3)
    } else {
        let t = 1.0 - a * (0.253 + a * 0.12);
        if p < t {
            (p / t).powf(1.0 / a)
        } else {
            1.0 - (q / (1.0 - t)).ln()
        }
    };
    // Bracket [lo, hi] of the root; P(a, x) increases with x.
    let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
    for _ in 0..200 {
        if x == 0.0 {
            return 0.0; // the quantile is below the smallest positive double
        }
        let tail = if upper { gamma_q(a, x) } else { gamma_p(a, x) };
        // Positive when x is too large.
        let excess = if upper {
            ln_target - tail.ln()
        } else {
            tail.ln() - ln_target
        };
        if excess < 0.0 {
            lo = lo.max(x);
        } else {
            hi = hi.min(x);
        }
        // Newton in ln x, where ln P is near-linear in the lower tail and ln Q in the upper.
        let slope = x * ((a - 1.0) * x.ln() - x - ln_gamma_a).exp() / tail;
        let step = excess / slope;
        let next = x * (-step).exp();
        if excess == 0.0 || step.abs() <= 1e-9 {
            // Newton converges quadratically: after a step this small, the error of `next`
            // is of the order of its square, below f64 precision.
            return if next > lo && next < hi { next } else { x };
        }
        x = if next > lo && next < hi {
            next
        } else {
            match (lo > 0.0, hi.is_finite()) {
                (true, true) => lo.sqrt() * hi.sqrt(), // lo * hi may underflow
                (true, false) => 2.0 * lo,
                (false, true) => 0.5 * hi,
                (false, false) => next,
            }
        };
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use statrs::function::gamma::{gamma_lr, gamma_ur};

    #[test]
    fn q_function_known_values() {
        assert!((q_function(0.0) - 0.5).abs() < 1e-16);
        assert!((q_function(1.0) - 0.158_655_253_931_457_05).abs() < 1e-16);
        assert!((q_function(5.0) / 2.866_515_718_791_939e-7 - 1.0).abs() < 1e-13);
    }

    #[test]
    fn q_inverse_inverts_q_down_to_the_deep_tail() {
        for x in [-3.0, -0.5, 0.0, 0.7, 2.0, 6.0, 12.0, 30.0] {
            let back = q_inverse(q_function(x));
            assert!(
                (back - x).abs() < 1e-12 * x.abs().max(1.0),
                "x = {x}, back = {back}"
            );
        }
    }

    #[test]
    fn scaled_bessel_matches_closed_forms() {
        // I_0(1), and the half-integer orders I_{1/2}(x) = sqrt(2/(pi x)) sinh x,
        // I_{-1/2}(x) = sqrt(2/(pi x)) cosh x.
        assert!((bessel_i_scaled(0.0, 1.0) * 1f64.exp() - 1.266_065_877_752_008_4).abs() < 1e-14);
        for x in [1e-12, 1e-6, 0.3, 1.999, 2.0, 40.0, 650.0, 800.0, 5000.0] {
            let pre = (2.0 / (PI * x)).sqrt();
            let half = -pre * 0.5 * (-2.0 * x).exp_m1();
            let minus_half = pre * 0.5 * (1.0 + (-2.0 * x).exp());
            assert!(
                (bessel_i_scaled(0.5, x) / half - 1.0).abs() < 1e-12,
                "x = {x}"
            );
            assert!(
                (bessel_i_scaled(-0.5, x) / minus_half - 1.0).abs() < 1e-12,
                "x = {x}"
            );
        }
    }

    #[test]
    fn scaled_bessel_is_total() {
        // Orders at the edge of the domain and tiny arguments, where puruspe's continued
        // fraction never converges (m = 1e-308 made nu = -1 and panicked).
        for (nu, x) in [
            (-1.0, 1e-300),
            (-1.0 + 1e-15, 1e-300),
            (2.0, 1e-300),
            (19.0, 1e-30),
        ] {
            let v = bessel_i_scaled(nu, x);
            assert!(v.is_nan() || (v >= 0.0), "nu = {nu}, x = {x}: {v}");
        }
        assert!(bessel_i_scaled(-1.0, 1.0).is_nan());
        assert!(bessel_i_scaled(0.5, -1.0).is_nan());
        assert!(bessel_i_scaled(f64::NAN, 1.0).is_nan());
        // The series agrees with the integer-order routine at x = 2 (I_2 by recurrence).
        let i2 = puruspe::In(0, 1.9) - 2.0 / 1.9 * puruspe::In(1, 1.9);
        assert!((bessel_i_scaled(2.0, 1.9) * 1.9f64.exp() / i2 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn integer_and_general_order_paths_agree() {
        for n in [0u32, 1] {
            for x in [1e-3, 0.5, 3.0, 14.9, 15.1, 80.0, 650.0] {
                let (general, _) = puruspe::Inu_Knu(f64::from(n), x);
                let fast = bessel_i_scaled(f64::from(n), x) * x.exp();
                assert!(
                    (fast / general - 1.0).abs() < 1e-13,
                    "n = {n}, x = {x}: {fast} vs {general}"
                );
            }
        }
    }

    #[test]
    fn scaled_bessel_is_continuous_where_the_method_switches() {
        for nu in [0.0, 0.5, 1.0, 1.7, 5.0] {
            let below = bessel_i_scaled(nu, 700.0 - 1e-9);
            let above = bessel_i_scaled(nu, 700.0);
            assert!((below / above - 1.0).abs() < 1e-11, "nu = {nu}");
        }
    }

    #[test]
    fn inverse_gamma_reaches_quantiles_near_the_bottom_of_the_range() {
        // P(a, x) ~ x^a / Gamma(a + 1) near 0: for a = 0.001 the median is ~5.2e-302.
        let x = inverse_gamma_regularized(0.001, 0.5, 0.5);
        let expected = (0.5 * statrs::function::gamma::gamma(1.001)).powf(1000.0);
        assert!(
            x > 0.0 && (x / expected - 1.0).abs() < 1e-6,
            "{x} vs {expected}"
        );
        assert!(inverse_gamma_regularized(2.0, f64::NAN, f64::NAN).is_nan());
    }

    #[test]
    fn inverse_gamma_inverts_both_tails() {
        for a in [0.3, 0.5, 1.0, 1.5, 4.0, 30.0, 200.0] {
            for p in [1e-300, 1e-12, 1e-3, 0.2, 0.5, 0.9] {
                let x = inverse_gamma_regularized(a, p, 1.0 - p);
                // Near zero P(a, x) ~ x^a / Gamma(a + 1): the root may lie below f64's range.
                if x == 0.0 && (p.ln() + ln_gamma(a + 1.0)) / a < f64::MIN_POSITIVE.ln() {
                    continue;
                }
                assert!((gamma_lr(a, x) / p - 1.0).abs() < 1e-9, "a = {a}, p = {p}");
            }
            for q in [1e-300, 1e-15, 1e-6, 0.05] {
                let x = inverse_gamma_regularized(a, 1.0 - q, q);
                assert!((gamma_ur(a, x) / q - 1.0).abs() < 1e-9, "a = {a}, q = {q}");
            }
        }
    }
}
