//! Numeric flags checked where clap parses them: a value outside a flag's range exits 2 with
//! clap's message naming the flag, the value and the range, before anything runs.
//!
//! Use as `#[arg(long, value_parser = flags::real(0.5, 1e4))]`.

use std::ops::RangeInclusive;

/// A parser of real numbers in `[lo, hi]`; NaN is always refused, infinities unless a bound
/// is infinite.
pub fn real(lo: f64, hi: f64) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync {
    range(lo, hi, Ends::Closed)
}

/// A parser of real numbers in `(lo, hi]`: `lo` itself is refused (e.g. a duration of 0 s).
pub fn above(lo: f64, hi: f64) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync {
    range(lo, hi, Ends::LowOpen)
}

/// A parser of real numbers in the open interval `(lo, hi)` (e.g. a discount factor).
pub fn open(lo: f64, hi: f64) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync {
    range(lo, hi, Ends::Open)
}

/// Which ends of a range belong to it.
#[derive(Debug, Clone, Copy)]
enum Ends {
    Closed,
    LowOpen,
    Open,
}

fn range(
    lo: f64,
    hi: f64,
    ends: Ends,
) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync {
    move |text| {
        let v = number(text)?;
        let (inside, left, right) = match ends {
            Ends::Closed => (lo <= v && v <= hi, '[', ']'),
            Ends::LowOpen => (lo < v && v <= hi, '(', ']'),
            Ends::Open => (lo < v && v < hi, '(', ')'),
        };
        if inside {
            Ok(v)
        } else {
            Err(format!(
                "expected a number in {left}{}, {}{right}, got {}",
                shown(lo),
                shown(hi),
                shown(v)
            ))
        }
    }
}

/// A parser of whole numbers in `range`; a count too large for the machine is refused by name.
pub fn count(
    range: RangeInclusive<usize>,
) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync {
    move |text| {
        let v: usize = text
            .trim()
            .parse()
            .map_err(|_| format!("expected a whole number in {range:?}, got '{text}'"))?;
        if range.contains(&v) {
            Ok(v)
        } else {
            Err(format!("expected a whole number in {range:?}, got {v}"))
        }
    }
}

/// A parser of intervals `LOW,HIGH` with `lo <= LOW < HIGH <= hi`.
pub fn interval(
    lo: f64,
    hi: f64,
) -> impl Fn(&str) -> Result<(f64, f64), String> + Clone + Send + Sync {
    move |text| {
        let (a, b) = text
            .split_once(',')
            .ok_or_else(|| format!("expected LOW,HIGH, got '{text}'"))?;
        let (a, b) = (number(a)?, number(b)?);
        if lo <= a && a < b && b <= hi {
            Ok((a, b))
        } else {
            Err(format!(
                "expected LOW,HIGH with {} <= LOW < HIGH <= {}, got {},{}",
                shown(lo),
                shown(hi),
                shown(a),
                shown(b)
            ))
        }
    }
}

/// `v` as a person would write it: `1e308`, not three hundred digits.
fn shown(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn number(text: &str) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if v.is_nan() {
        return Err("expected a number, got NaN".into());
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_outside_their_range_and_nan_are_refused() {
        let m = real(0.5, 1e4);
        assert_eq!(m("0.5"), Ok(0.5));
        assert_eq!(m(" 3 "), Ok(3.0));
        for bad in ["0.3", "nan", "inf", "-inf", "1e308", "x", ""] {
            assert!(m(bad).is_err(), "{bad} accepted");
        }
        assert!(real(0.0, f64::INFINITY)("inf").is_ok());
        assert!(m("1e308").unwrap_err().ends_with("got 1e308"));
        let d = above(0.0, 1e6);
        assert!(d("0").is_err() && d("1e-300").is_ok() && d("1e6").is_ok() && d("2e6").is_err());
        let eta = open(0.0, 1.0);
        assert!(eta("0").is_err() && eta("1").is_err() && eta("0.9").is_ok());
    }

    #[test]
    fn intervals_need_two_ordered_values_within_range() {
        let z = interval(0.0, 1e6);
        assert_eq!(z("0,10"), Ok((0.0, 10.0)));
        for bad in ["0.5", "10,0", "1,1", "-1,2", "0,inf", "nan,1", "0,1,2"] {
            assert!(z(bad).is_err(), "{bad} accepted");
        }
    }

    #[test]
    fn counts_refuse_what_overflows_or_exceeds_the_range() {
        let n = count(1..=1000);
        assert_eq!(n("7"), Ok(7));
        for bad in [
            "0",
            "1001",
            "18446744073709551615",
            "99999999999999999999999",
            "-1",
            "2.5",
        ] {
            assert!(n(bad).is_err(), "{bad} accepted");
        }
    }
}
