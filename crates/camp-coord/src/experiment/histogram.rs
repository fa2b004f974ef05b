//! A compact, mergeable histogram of positive values (query times) in logarithmic bins.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Bins per octave (per doubling of the value).
pub const BINS_PER_OCTAVE: i32 = 64;

/// The smallest and largest values told apart; values beyond them (and NaN, counted as the
/// smallest) fall in the end bins.
const RANGE: (f64, f64) = (1e-9, 1e15);

/// Positive values counted in logarithmic bins, [`BINS_PER_OCTAVE`] per octave: bin `b` holds
/// the values in `[2^(b/64), 2^((b+1)/64))`, so each bin is 1.09 % wide. Only bins that hold
/// values are kept, and two histograms merge by adding their counts, so a whole experiment's
/// histogram is the sum of its trials' (or its shards') whatever the order.
///
/// A quantile taken from it ([`LogHistogram::quantile`]) stands each value for its bin's
/// geometric centre, so it is within 2^(1/128) - 1 = 0.54 % of the exact quantile of the
/// values counted.
///
/// Files hold it as `{"per_octave": 64, "bins": [[b, count], ...]}`, bins in increasing order.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "HistogramFields", into = "HistogramFields")]
pub struct LogHistogram {
    bins: BTreeMap<i32, u64>,
}

/// A [`LogHistogram`] as files hold it, checked when read.
#[derive(Serialize, Deserialize)]
struct HistogramFields {
    per_octave: i32,
    bins: Vec<(i32, u64)>,
}

/// Why a histogram could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HistogramError {
    /// Another resolution than [`BINS_PER_OCTAVE`].
    #[error("per_octave must be {BINS_PER_OCTAVE}, got {0}")]
    Resolution(i32),
    /// Bins out of order, repeated or empty.
    #[error("bins must be in increasing order, each once with a count above 0 (bin {0})")]
    Bins(i32),
}

impl TryFrom<HistogramFields> for LogHistogram {
    type Error = HistogramError;
    fn try_from(f: HistogramFields) -> Result<Self, HistogramError> {
        if f.per_octave != BINS_PER_OCTAVE {
            return Err(HistogramError::Resolution(f.per_octave));
        }
        let mut bins = BTreeMap::new();
        for (bin, count) in f.bins {
            if count == 0 || bins.last_key_value().is_some_and(|(&last, _)| last >= bin) {
                return Err(HistogramError::Bins(bin));
            }
            bins.insert(bin, count);
        }
        Ok(LogHistogram { bins })
    }
}

impl From<LogHistogram> for HistogramFields {
    fn from(h: LogHistogram) -> Self {
        HistogramFields {
            per_octave: BINS_PER_OCTAVE,
            bins: h.bins.into_iter().collect(),
        }
    }
}

impl LogHistogram {
    /// Counts `value` once.
    pub fn record(&mut self, value: f64) {
        let v = if value.is_nan() {
            RANGE.0
        } else {
            value.clamp(RANGE.0, RANGE.1)
        };
        let bin = (v.log2() * f64::from(BINS_PER_OCTAVE)).floor() as i32;
        *self.bins.entry(bin).or_insert(0) += 1;
    }

    /// Adds `other`'s counts to these.
    pub fn add(&mut self, other: &LogHistogram) {
        for (&bin, &count) in &other.bins {
            *self.bins.entry(bin).or_insert(0) += count;
        }
    }

    /// Values counted.
    pub fn count(&self) -> u64 {
        self.bins.values().sum()
    }

    /// The `q`-quantile (`q` in `[0, 1]`), interpolated linearly between order statistics as
    /// for exact values, each order statistic standing at its bin's geometric centre; NaN when
    /// empty.
    pub fn quantile(&self, q: f64) -> f64 {
        let n = self.count();
        if n == 0 {
            return f64::NAN;
        }
        let h = q.clamp(0.0, 1.0) * (n - 1) as f64;
        let (lo, hi) = (h.floor() as u64, h.ceil() as u64);
        let (a, b) = (self.order_statistic(lo), self.order_statistic(hi));
        a + (h - lo as f64) * (b - a)
    }

    /// The centre of the bin of the `rank`-th smallest value (from 0, below the count).
    fn order_statistic(&self, rank: u64) -> f64 {
        let mut below = 0;
        for (&bin, &count) in &self.bins {
            below += count;
            if rank < below {
                return ((f64::from(bin) + 0.5) / f64::from(BINS_PER_OCTAVE)).exp2();
            }
        }
        f64::NAN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_are_within_half_a_bin_of_the_exact_ones() {
        let values: Vec<f64> = (1..=1001).map(|i| 0.37 * f64::from(i).powf(1.7)).collect();
        let mut h = LogHistogram::default();
        values.iter().for_each(|&v| h.record(v));
        assert_eq!(h.count(), 1001);
        for q in [0.0, 0.1, 0.5, 0.95, 1.0] {
            let exact = super::super::quantile(&values, q);
            let err = (h.quantile(q) / exact - 1.0).abs();
            assert!(err <= 2f64.powf(1.0 / 128.0) - 1.0, "q {q}: {err}");
        }
        assert!(LogHistogram::default().quantile(0.5).is_nan());
    }

    #[test]
    fn histograms_merge_by_adding_counts_and_survive_files() {
        let (mut a, mut b, mut both) = Default::default();
        for (i, v) in [3.0, 3.01, 7.5, 1e-20, f64::NAN, 250.0, 3.0]
            .into_iter()
            .enumerate()
        {
            let part: &mut LogHistogram = if i % 2 == 0 { &mut a } else { &mut b };
            part.record(v);
            LogHistogram::record(&mut both, v);
        }
        let mut merged = b.clone();
        merged.add(&a);
        assert_eq!(merged, both);
        let text = serde_json::to_string(&both).expect("serializes");
        assert!(text.starts_with(r#"{"per_octave":64,"bins":[["#), "{text}");
        assert_eq!(
            serde_json::from_str::<LogHistogram>(&text).expect("reads"),
            both
        );
        for bad in [
            r#"{"per_octave":32,"bins":[]}"#,
            r#"{"per_octave":64,"bins":[[3,1],[2,1]]}"#,
            r#"{"per_octave":64,"bins":[[3,0]]}"#,
        ] {
            assert!(serde_json::from_str::<LogHistogram>(bad).is_err(), "{bad}");
        }
    }
}
