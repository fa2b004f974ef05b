use crate::MotionError;

/// A planar sinusoidal path `y = amplitude sin(2 pi x / wavelength)` walked by arc length, for
/// showing a run in the plane as in Fig 5.4.
#[derive(Debug, Clone, PartialEq)]
pub struct SinePath {
    points: Vec<[f64; 2]>,
    lengths: Vec<f64>,
}

impl SinePath {
    /// The path over `0 <= x <= extent`, resolved into fine chords (the arc length error is
    /// below 1e-6 of the length for any sensible shape).
    pub fn new(amplitude: f64, wavelength: f64, extent: f64) -> Result<Self, MotionError> {
        MotionError::check(
            amplitude.is_finite(),
            "amplitude",
            amplitude,
            "a finite length",
        )?;
        for (name, v) in [("wavelength", wavelength), ("extent", extent)] {
            MotionError::check(v > 0.0 && v < 1e7, name, v, "a length in (0, 1e7) m")?;
        }
        MotionError::check(
            extent / wavelength <= 1e4,
            "extent",
            extent,
            "at most 1e4 wavelengths",
        )?;
        let chords = ((extent / wavelength).ceil().max(1.0) as usize) * 2000;
        let points: Vec<[f64; 2]> = (0..=chords)
            .map(|i| {
                let x = extent * i as f64 / chords as f64;
                [
                    x,
                    amplitude * (std::f64::consts::TAU * x / wavelength).sin(),
                ]
            })
            .collect();
        let mut lengths = Vec::with_capacity(points.len());
        let mut total = 0.0;
        lengths.push(0.0);
        for w in points.windows(2) {
            total += ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
            lengths.push(total);
        }
        Ok(SinePath { points, lengths })
    }

    /// The path's length.
    pub fn length(&self) -> f64 {
        self.lengths.last().copied().unwrap_or(0.0)
    }

    /// The point at arc length `s`, clamped to the path.
    pub fn at(&self, s: f64) -> [f64; 2] {
        let s = s.clamp(0.0, self.length());
        let i = self
            .lengths
            .partition_point(|&l| l < s)
            .clamp(1, self.points.len() - 1);
        let (l0, l1) = (self.lengths[i - 1], self.lengths[i]);
        let f = if l1 > l0 { (s - l0) / (l1 - l0) } else { 0.0 };
        let (a, b) = (self.points[i - 1], self.points[i]);
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_path_is_walked_at_unit_speed_and_a_wave_is_longer() {
        let flat = SinePath::new(0.0, 10.0, 30.0).unwrap();
        assert!((flat.length() - 30.0).abs() < 1e-9);
        assert!((flat.at(12.5)[0] - 12.5).abs() < 1e-9);
        // Three periods of the wave: L = 3 int_0^10 sqrt(1 + (A k cos kx)^2) dx, by Simpson.
        let wave = SinePath::new(2.0, 10.0, 30.0).unwrap();
        let k = std::f64::consts::TAU / 10.0;
        let f = |x: f64| (1.0 + (2.0 * k * (k * x).cos()).powi(2)).sqrt();
        let n = 10_000;
        let h = 10.0 / n as f64;
        let simpson: f64 = (0..n)
            .map(|i| {
                let x = i as f64 * h;
                h / 6.0 * (f(x) + 4.0 * f(x + h / 2.0) + f(x + h))
            })
            .sum();
        assert!((wave.length() - 3.0 * simpson).abs() < 1e-6 * wave.length());
        assert!(SinePath::new(1.0, 0.0, 30.0).is_err());
        let end = wave.at(wave.length());
        assert!((end[0] - 30.0).abs() < 1e-9 && end[1].abs() < 1e-9);
    }
}
