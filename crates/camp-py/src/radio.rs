//! `camp.radio`: the radio layer of chapter 2. Nakagami statistics over numpy arrays, the
//! spatial correlation, static fading fields sampled at numpy points, simulated traces (as
//! `camp radio field`), trace fitting from arrays (as `camp radio fit --json`) and link budgets.

use numpy::ndarray::{ArrayD, Zip};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat};

use camp_motion::limits::MAX_SPEED;
use camp_radio::field::{DEFAULT_SCATTERERS, Fading, Field, RadioMap};
use camp_radio::limits::{
    MAX_LENGTH_M, MAX_ROWS, MAX_SPREAD_DB, MAX_WAVE_EVALUATIONS, MIN_DISTANCE_M, MIN_SPEED,
};
use camp_radio::link::{LinkBudget, Transceiver};
use camp_radio::trace::{FitOptions, RssSample, RssTrace, Simulation, TraceError};
use camp_radio::units::Length;
use camp_radio::{SnrDistribution, correlation, stats, units};

use crate::args::{self, LengthArg, above, count, metres, real};
use crate::errors;

/// `values` mapped by `f` with the GIL released, as an array of their shape (a float for a
/// scalar).
pub(crate) fn map_array(
    py: Python<'_>,
    values: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    f: impl Fn(f64) -> f64 + Send + Sync,
) -> Py<PyAny> {
    let scalar = values.ndim() == 0;
    let input: ArrayD<f64> = values.as_array().to_owned();
    let out = py.detach(|| input.mapv(&f));
    if scalar {
        let v = out.iter().next().copied().unwrap_or(f64::NAN);
        PyFloat::new(py, v).into_any().unbind()
    } else {
        out.into_pyarray(py).into_any().unbind()
    }
}

/// Nakagami-m fading of the SNR (thesis (2.5)-(2.7)): a Gamma distribution with shape `m` and
/// mean `Omega`. Rayleigh fading is `m = 1`. SNRs are linear; the mean is given in dB.
///
/// Nakagami(m=1.0, omega_db=0.0): m in [0.5, 100], omega_db (mean SNR, dB) within +-300.
#[pyclass(module = "camp.radio", frozen)]
pub struct Nakagami {
    inner: camp_radio::Nakagami,
}

#[pymethods]
impl Nakagami {
    #[new]
    #[pyo3(signature = (m = 1.0, omega_db = 0.0))]
    fn new(m: f64, omega_db: f64) -> PyResult<Self> {
        let channel = args::Channel::new(m, "capacity", None, None, None)?;
        Ok(Nakagami {
            inner: channel.fading(omega_db)?,
        })
    }

    /// The moment estimate (2.6) from linear SNR samples: Omega the sample mean and
    /// m = Omega^2 / variance, clamped to [0.5, 100].
    #[staticmethod]
    fn fit(samples: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<Self> {
        let samples: Vec<f64> = samples.as_array().iter().copied().collect();
        camp_radio::Nakagami::fit(&samples)
            .map(|inner| Nakagami { inner })
            .map_err(|e| args::radio_error(&e, &[("sample", "samples")]))
    }

    /// Nakagami m.
    #[getter]
    fn m(&self) -> f64 {
        self.inner.m()
    }

    /// The mean SNR Omega, linear.
    #[getter]
    fn omega(&self) -> f64 {
        self.inner.omega()
    }

    /// The mean SNR Omega, dB.
    #[getter]
    fn omega_db(&self) -> f64 {
        units::to_db(self.inner.omega())
    }

    /// The variance, Omega^2 / m.
    #[getter]
    fn variance(&self) -> f64 {
        self.inner.variance()
    }

    /// The density at linear SNR `snr` (a number or an array of any shape).
    fn pdf(&self, py: Python<'_>, snr: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> Py<PyAny> {
        let d = self.inner;
        map_array(py, snr, move |g| d.pdf(g))
    }

    /// The distribution function P(SNR <= snr).
    fn cdf(&self, py: Python<'_>, snr: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> Py<PyAny> {
        let d = self.inner;
        map_array(py, snr, move |g| d.cdf(g))
    }

    /// The survival function P(SNR > snr), precise in the far tail.
    fn sf(&self, py: Python<'_>, snr: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> Py<PyAny> {
        let d = self.inner;
        map_array(py, snr, move |g| d.sf(g))
    }

    /// The p-quantile: the SNR below which the probability is p (p in [0, 1]; NaN outside).
    fn quantile(&self, py: Python<'_>, p: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> Py<PyAny> {
        let d = self.inner;
        map_array(py, p, move |p| {
            if (0.0..=1.0).contains(&p) {
                d.quantile(p)
            } else {
                f64::NAN
            }
        })
    }

    /// The upper quantile: the SNR above which the probability is q (precise for tiny q).
    fn upper_quantile(
        &self,
        py: Python<'_>,
        q: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    ) -> Py<PyAny> {
        let d = self.inner;
        map_array(py, q, move |q| {
            if (0.0..=1.0).contains(&q) {
                d.upper_quantile(q)
            } else {
                f64::NAN
            }
        })
    }

    /// `n` SNR samples from ChaCha8 seeded with `seed` (the generator of camp's commands: the
    /// same seed gives the same samples everywhere). n up to 1e8.
    #[pyo3(signature = (n, seed = 1))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        n: i64,
        seed: u64,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let n = count("n", n, 0..=100_000_000)?;
        let d = self.inner;
        Ok(py.detach(|| d.samples(n, seed)).into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "Nakagami(m={}, omega_db={})",
            self.inner.m(),
            units::to_db(self.inner.omega())
        )
    }
}

/// The raw moment estimate of Nakagami m (2.6) from linear SNR samples, Omega^2 / variance,
/// not clamped to the model's range (NaN below two samples, inf without spread).
#[pyfunction]
fn moment_m(samples: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> f64 {
    let samples: Vec<f64> = samples.as_array().iter().copied().collect();
    stats::moment_m(&samples)
}

/// The power correlation of two SNR samples `delta` metres apart under isotropic scattering,
/// J0(2 pi delta / lambda)^2 (2.8): 0.87 at lambda/12, zero first at 0.3827 lambda.
///
/// delta: a number or an array, m. The carrier: `frequency_hz` (1e6 to 1e11) or `wavelength`
/// (m); default 2.4 GHz.
#[pyfunction]
#[pyo3(signature = (delta, *, frequency_hz = None, wavelength = None))]
fn power_correlation(
    py: Python<'_>,
    delta: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let lambda = args::wavelength(frequency_hz, wavelength)?;
    Ok(map_array(py, delta, move |d| {
        correlation::power_correlation(d, lambda)
    }))
}

/// The exponential correlation model: samples `lag` steps apart along a chain whose
/// neighbours correlate with `rho` correlate with rho^lag.
#[pyfunction]
fn exponential_correlation(
    py: Python<'_>,
    rho: f64,
    lag: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
) -> Py<PyAny> {
    map_array(py, lag, move |k| rho.powf(k))
}

/// The radio field flags of `camp radio field` and `camp.radio.field`.
struct MapArgs<'a> {
    kind: &'a str,
    m: f64,
    omega_db: f64,
    spacing: Length,
    path_loss: bool,
    path_loss_exponent: Option<f64>,
    start_distance: Option<Length>,
    shadowing_db: f64,
    shadowing_decorrelation: Option<Length>,
    noise_floor_dbm: f64,
    scatterers: Option<i64>,
    lambda: f64,
}

impl MapArgs<'_> {
    /// The radio map, checked as the CLI checks its flags.
    fn map(&self) -> PyResult<RadioMap> {
        let fading = match self.kind {
            "iid" => Fading::Iid,
            "sos" => Fading::SumOfSinusoids,
            "nakagami" => Fading::Nakagami,
            other => {
                return Err(errors::input(format!(
                    "kind: expected 'iid', 'sos' or 'nakagami', got {other:?}"
                )));
            }
        };
        real(
            "m",
            self.m,
            camp_radio::Nakagami::MIN_M,
            camp_radio::Nakagami::MAX_M,
        )?;
        real("omega_db", self.omega_db, -args::MAX_DB, args::MAX_DB)?;
        if let Some(n) = self.path_loss_exponent {
            real("path_loss_exponent", n, 0.0, 10.0)?;
        }
        real("shadowing_db", self.shadowing_db, 0.0, MAX_SPREAD_DB)?;
        real(
            "noise_floor_dbm",
            self.noise_floor_dbm,
            -args::MAX_DB,
            args::MAX_DB,
        )?;
        let given = [
            (
                "path_loss_exponent",
                self.path_loss_exponent.is_some(),
                self.path_loss,
            ),
            (
                "start_distance",
                self.start_distance.is_some(),
                self.path_loss,
            ),
            (
                "shadowing_decorrelation",
                self.shadowing_decorrelation.is_some(),
                self.shadowing_db != 0.0,
            ),
        ];
        if let Some((name, _, _)) = given.iter().find(|(_, set, used)| *set && !used) {
            let needs = if *name == "shadowing_decorrelation" {
                "shadowing_db"
            } else {
                "path_loss=True"
            };
            return Err(errors::input(format!("{name} needs {needs}")));
        }
        if fading == Fading::SumOfSinusoids && self.m != 1.0 {
            return Err(errors::input(format!(
                "kind='sos' is Rayleigh fading (m = 1), got m = {}; use kind='nakagami' for \
                 Nakagami-m",
                self.m
            )));
        }
        if fading == Fading::Iid && self.scatterers.is_some() {
            return Err(errors::input(
                "scatterers sets the sum of sinusoids; kind='iid' draws independent samples \
                 without one",
            ));
        }
        let scatterers = match self.scatterers {
            Some(n) => count("scatterers", n, 1..=100_000)?,
            None => DEFAULT_SCATTERERS,
        };
        let distance = |name: &str, length: Option<Length>, default: f64| {
            metres(
                name,
                length.unwrap_or(Length::Metres(default)),
                self.lambda,
                MIN_DISTANCE_M,
                MAX_LENGTH_M,
            )
        };
        Ok(RadioMap {
            fading,
            m: self.m,
            omega_db: self.omega_db,
            wavelength_m: self.lambda,
            spacing_m: metres("spacing", self.spacing, self.lambda, 0.0, MAX_LENGTH_M)?,
            scatterers,
            path_loss_exponent: self
                .path_loss
                .then(|| self.path_loss_exponent.unwrap_or(3.0)),
            start_distance_m: distance("start_distance", self.start_distance, 5.0)?,
            shadowing_db: self.shadowing_db,
            shadowing_decorrelation_m: distance(
                "shadowing_decorrelation",
                self.shadowing_decorrelation,
                2.0,
            )?,
            noise_floor_dbm: self.noise_floor_dbm,
        })
    }
}

/// The library's names of the field's parameters and the arguments that set them.
const MAP_NAMES: [(&str, &str); 4] = [
    ("omega", "omega_db"),
    ("shadowing_sigma_db", "shadowing_db"),
    ("shadowing_decorrelation_m", "shadowing_decorrelation"),
    ("spacing_m", "spacing"),
];

/// A static SNR field drawn from `seed`, sampled at points: along a path (`xs`, arc length in
/// m) or, with `ys`, in the plane (`xs`, `ys` in m, broadcast together). Returns the linear SNR
/// at each point, an array of the points' shape.
///
/// The field is what `camp radio field` records a trace over, with the same flags: along a
/// path the same seed gives the same field as `camp radio field --seed` (its `rss_dbm` is
/// `noise_floor_dbm + 10 log10(snr)` plus measurement noise).
///
/// - kind: 'nakagami' (default; the sum of sinusoids mapped to Nakagami-m), 'sos' (correlated
///   Rayleigh: Zheng-Xiao along a path, plane waves in the plane; m must be 1) or 'iid'
///   (independent Nakagami samples, one per cell of side `spacing`).
/// - m: Nakagami m, 0.5 to 100 [1]. omega_db: mean SNR at the start, dB [10].
/// - spacing: the iid cells, m or text in wavelengths ['lambda/12'].
/// - seed [1]. scatterers: of the sum of sinusoids, 1 to 100 000 [100].
/// - path_loss [False], path_loss_exponent (0 to 10) [3], start_distance (m from the base
///   station at the start, 1 mm to 1e6 m) [5]: log-distance path loss from a base station
///   behind the start (at (-start_distance, 0) in the plane).
/// - shadowing_db: lognormal shadowing's spread, 0 to 50 dB [0]; shadowing_decorrelation
///   [2 m].
/// - noise_floor_dbm [-96]; frequency_hz or wavelength: the carrier [2.4 GHz].
#[pyfunction]
#[pyo3(signature = (
    xs, ys = None, *, kind = "nakagami", m = 1.0, omega_db = 10.0,
    spacing = LengthArg(Length::Wavelengths(1.0 / 12.0)), seed = 1, path_loss = false,
    path_loss_exponent = None, start_distance = None, shadowing_db = 0.0,
    shadowing_decorrelation = None, noise_floor_dbm = -96.0, scatterers = None,
    frequency_hz = None, wavelength = None
))]
#[allow(clippy::too_many_arguments)]
#[pyo3(
    text_signature = "(xs, ys=None, *, kind='nakagami', m=1.0, omega_db=10.0, spacing='lambda/12', \
    seed=1, path_loss=False, path_loss_exponent=None, start_distance=None, \
    shadowing_db=0.0, shadowing_decorrelation=None, noise_floor_dbm=-96.0, \
    scatterers=None, frequency_hz=None, wavelength=None)"
)]
fn field(
    py: Python<'_>,
    xs: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    ys: Option<PyArrayLikeDyn<'_, f64, AllowTypeChange>>,
    kind: &str,
    m: f64,
    omega_db: f64,
    spacing: LengthArg,
    seed: u64,
    path_loss: bool,
    path_loss_exponent: Option<f64>,
    start_distance: Option<LengthArg>,
    shadowing_db: f64,
    shadowing_decorrelation: Option<LengthArg>,
    noise_floor_dbm: f64,
    scatterers: Option<i64>,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let map = MapArgs {
        kind,
        m,
        omega_db,
        spacing: spacing.0,
        path_loss,
        path_loss_exponent,
        start_distance: start_distance.map(|l| l.0),
        shadowing_db,
        shadowing_decorrelation: shadowing_decorrelation.map(|l| l.0),
        noise_floor_dbm,
        scatterers,
        lambda: args::wavelength(frequency_hz, wavelength)?,
    }
    .map()?;
    let Some(ys) = ys else {
        let f = map
            .path_from_seed(seed)
            .map_err(|e| args::radio_error(&e, &MAP_NAMES))?;
        return Ok(map_array(py, xs, move |x| f.snr(x)));
    };
    let (x, y) = (xs.as_array().to_owned(), ys.as_array().to_owned());
    let shape = broadcast_shape(x.shape(), y.shape())?;
    let (x, y) = match (x.broadcast(shape.clone()), y.broadcast(shape.clone())) {
        (Some(x), Some(y)) => (x.to_owned(), y.to_owned()),
        _ => return Err(errors::input("xs and ys do not broadcast together")),
    };
    let f = map
        .plane_from_seed(seed)
        .map_err(|e| args::radio_error(&e, &MAP_NAMES))?;
    let out = py.detach(|| Zip::from(&x).and(&y).map_collect(|&a, &b| f.snr([a, b])));
    Ok(out.into_pyarray(py).into_any().unbind())
}

/// The shape `a` and `b` broadcast to, by numpy's rules.
fn broadcast_shape(a: &[usize], b: &[usize]) -> PyResult<Vec<usize>> {
    let n = a.len().max(b.len());
    let at = |s: &[usize], i: usize| {
        let pad = n - s.len();
        if i < pad { 1 } else { s[i - pad] }
    };
    (0..n)
        .map(|i| match (at(a, i), at(b, i)) {
            (x, y) if x == y || y == 1 => Ok(x),
            (1, y) => Ok(y),
            _ => Err(errors::input(format!(
                "xs of shape {a:?} and ys of shape {b:?} do not broadcast together"
            ))),
        })
        .collect()
}

/// A simulated RSS trace along a straight path over a static fading field, as
/// `camp radio field` writes it (same arguments, defaults and seed: the same rows).
///
/// Returns a dict of arrays `position_m`, `time_s`, `moving` (bool) and `rss_dbm` (NaN for a
/// lost packet, as the CSV's empty cell), ready for `camp.radio.fit`.
///
/// The field's arguments are `camp.radio.field`'s (kind, m, omega_db [10 dB], spacing
/// ['lambda/12'], seed, path_loss, path_loss_exponent, start_distance, shadowing_db,
/// shadowing_decorrelation, noise_floor_dbm [-96 dBm], scatterers, frequency_hz, wavelength);
/// the recording's:
///
/// - length: path length, m or wavelengths, up to 1e6 m [100]; spacing is the distance between
///   samples. At most 1e6 rows in all, and 1e8 rows times scatterers.
/// - stops: standing-still segments spread along the path [0]; stop_samples: samples of each
///   [500].
/// - measurement_noise_db: Gaussian noise on each reading, 0 to 50 dB [0].
/// - speed: driving speed, 1e-6 to 100 m/s [0.125] (sets time_s).
/// - detection_threshold_dbm: readings below it are lost packets [none].
#[pyfunction]
#[pyo3(signature = (
    *, kind = "nakagami", m = 1.0, omega_db = 10.0, length = LengthArg(Length::Metres(100.0)),
    spacing = LengthArg(Length::Wavelengths(1.0 / 12.0)), seed = 1, path_loss = false,
    path_loss_exponent = None, start_distance = None, shadowing_db = 0.0,
    shadowing_decorrelation = None, stops = 0, stop_samples = None, measurement_noise_db = 0.0,
    speed = 0.125, noise_floor_dbm = -96.0, detection_threshold_dbm = None, scatterers = None,
    frequency_hz = None, wavelength = None
))]
#[allow(clippy::too_many_arguments)]
#[pyo3(
    text_signature = "(*, kind='nakagami', m=1.0, omega_db=10.0, length=100.0, spacing='lambda/12', \
    seed=1, path_loss=False, path_loss_exponent=None, start_distance=None, \
    shadowing_db=0.0, shadowing_decorrelation=None, stops=0, stop_samples=None, \
    measurement_noise_db=0.0, speed=0.125, noise_floor_dbm=-96.0, \
    detection_threshold_dbm=None, scatterers=None, frequency_hz=None, \
    wavelength=None)"
)]
fn simulate<'py>(
    py: Python<'py>,
    kind: &str,
    m: f64,
    omega_db: f64,
    length: LengthArg,
    spacing: LengthArg,
    seed: u64,
    path_loss: bool,
    path_loss_exponent: Option<f64>,
    start_distance: Option<LengthArg>,
    shadowing_db: f64,
    shadowing_decorrelation: Option<LengthArg>,
    stops: i64,
    stop_samples: Option<i64>,
    measurement_noise_db: f64,
    speed: f64,
    noise_floor_dbm: f64,
    detection_threshold_dbm: Option<f64>,
    scatterers: Option<i64>,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let lambda = args::wavelength(frequency_hz, wavelength)?;
    let map = MapArgs {
        kind,
        m,
        omega_db,
        spacing: spacing.0,
        path_loss,
        path_loss_exponent,
        start_distance: start_distance.map(|l| l.0),
        shadowing_db,
        shadowing_decorrelation: shadowing_decorrelation.map(|l| l.0),
        noise_floor_dbm,
        scatterers,
        lambda,
    }
    .map()?;
    let sim = Simulation {
        length_m: metres("length", length.0, lambda, 0.0, MAX_LENGTH_M)?,
        spacing_m: map.spacing_m,
        speed_m_s: real("speed", speed, MIN_SPEED, MAX_SPEED)?,
        noise_floor_dbm,
        measurement_noise_db: real(
            "measurement_noise_db",
            measurement_noise_db,
            0.0,
            MAX_SPREAD_DB,
        )?,
        stops: count("stops", stops, 0..=1_000_000)?,
        stop_samples: match stop_samples {
            Some(n) => count("stop_samples", n, 1..=10_000_000)?,
            None => 500,
        },
        detection_threshold_dbm: args::level("detection_threshold_dbm", detection_threshold_dbm)?,
    };
    let rows = sim.length_m / sim.spacing_m + sim.stops as f64 * sim.stop_samples as f64;
    if rows > MAX_ROWS {
        return Err(errors::input(format!(
            "length {} m at spacing {} m with {} stops of {} samples makes {rows:.3e} rows, more \
             than {MAX_ROWS:e}",
            sim.length_m, sim.spacing_m, sim.stops, sim.stop_samples
        )));
    }
    let waves = rows * map.scatterers as f64;
    if map.fading != Fading::Iid && waves > MAX_WAVE_EVALUATIONS {
        return Err(errors::input(format!(
            "{rows:.3e} rows of scatterers {} make {waves:.3e} wave evaluations, more than \
             {MAX_WAVE_EVALUATIONS:e}",
            map.scatterers
        )));
    }
    let trace = py
        .detach(|| RssTrace::record(&map, &sim, seed))
        .map_err(|e| args::radio_error(&e, &MAP_NAMES))?;
    let column =
        |f: &dyn Fn(&RssSample) -> f64| -> Vec<f64> { trace.samples.iter().map(f).collect() };
    let out = PyDict::new(py);
    out.set_item("position_m", column(&|s| s.position_m).into_pyarray(py))?;
    out.set_item(
        "time_s",
        column(&|s| s.time_s.unwrap_or(f64::NAN)).into_pyarray(py),
    )?;
    let moving: Vec<bool> = trace.samples.iter().map(|s| s.moving).collect();
    out.set_item("moving", moving.into_pyarray(py))?;
    out.set_item(
        "rss_dbm",
        column(&|s| s.rss_dbm.unwrap_or(f64::NAN)).into_pyarray(py),
    )?;
    Ok(out)
}

/// The name a trace given as arrays has in messages.
const ARRAYS: &str = "the trace";

/// A column of a trace given as an array, flattened, of the RSS's length.
fn column(
    name: &str,
    values: Option<PyArrayLikeDyn<'_, f64, AllowTypeChange>>,
    len: usize,
) -> PyResult<Option<Vec<f64>>> {
    let Some(values) = values else {
        return Ok(None);
    };
    let v: Vec<f64> = values.as_array().iter().copied().collect();
    if v.len() != len {
        return Err(errors::input(format!(
            "{name} has {} values and rss_dbm {len}: give one per reading",
            v.len()
        )));
    }
    Ok(Some(v))
}

/// The samples of a trace given as arrays, checked as the CSV reader checks cells.
fn samples_of(
    rss: &[f64],
    position: Option<Vec<f64>>,
    time: Option<Vec<f64>>,
    moving: Option<Vec<f64>>,
    speed: Option<f64>,
) -> PyResult<Vec<RssSample>> {
    let bad = |name: &str, i: usize, v: f64, what: &str| {
        errors::input(format!("{name}[{i}] = {v}: expected {what}"))
    };
    let position = match (position, speed) {
        (Some(_), Some(_)) => {
            return Err(errors::input(
                "speed gives the positions from time_s: give position_m or speed, not both",
            ));
        }
        (Some(p), None) => p,
        (None, Some(v)) => {
            let v = above("speed", v, 0.0, MAX_SPEED)?;
            let time = time.as_ref().ok_or_else(|| {
                errors::input("speed needs time_s: the positions are speed x time")
            })?;
            time.iter().map(|t| v * t).collect()
        }
        (None, None) => {
            return Err(errors::input(
                "position_m is needed (or time_s with a constant speed)",
            ));
        }
    };
    let mut samples = Vec::with_capacity(rss.len());
    for (i, &r) in rss.iter().enumerate() {
        if !position[i].is_finite() {
            let what = if speed.is_some() {
                "a time in seconds (time_s x speed)"
            } else {
                "a finite position in metres"
            };
            return Err(bad(
                if speed.is_some() {
                    "time_s"
                } else {
                    "position_m"
                },
                i,
                position[i],
                what,
            ));
        }
        if r.is_infinite() {
            return Err(bad(
                "rss_dbm",
                i,
                r,
                "a finite number, or NaN for a lost packet",
            ));
        }
        let time_s = match time.as_ref().map(|t| t[i]) {
            Some(t) if t.is_infinite() => return Err(bad("time_s", i, t, "a finite time, s")),
            t => t.filter(|t| !t.is_nan()),
        };
        let moving = match moving.as_ref().map(|m| m[i]) {
            None => true,
            Some(1.0) => true,
            Some(0.0) => false,
            Some(m) => return Err(bad("moving", i, m, "1 (driving) or 0 (standing)")),
        };
        samples.push(RssSample {
            position_m: position[i],
            time_s,
            moving,
            rss_dbm: (!r.is_nan()).then_some(r),
        });
    }
    Ok(samples)
}

/// Fits an RSS trace given as arrays as in Table 3.3: the same dict as `camp radio fit --json`
/// on the CSV of the same columns (Nakagami m of the driving fading and its Kolmogorov-Smirnov
/// distance, Omega, the stops' m and m_total, warnings).
///
/// - rss_dbm: the readings, dBm; NaN is a lost packet (the CSV's empty cell).
/// - position_m: positions along the path, m; or give time_s and `speed` (m/s, up to 100)
///   for a time-stamped log driven at constant speed.
/// - time_s: times, s (NaN: none recorded). moving: 1/True driving, 0/False standing still
///   [all driving].
/// - window: the moving average removing path loss and shadowing, m or wavelengths ('8lambda'),
///   holding at least 10 driving samples on average [1 m].
/// - frequency_hz or wavelength: the carrier the spacing is judged against [2.4 GHz].
///
/// Each warning of the fit is also issued as a UserWarning.
#[pyfunction]
#[pyo3(signature = (
    rss_dbm, position_m = None, time_s = None, moving = None, *,
    window = LengthArg(Length::Metres(1.0)), speed = None, frequency_hz = None, wavelength = None
))]
#[allow(clippy::too_many_arguments)]
#[pyo3(
    text_signature = "(rss_dbm, position_m=None, time_s=None, moving=None, *, window=1.0, speed=None, \
    frequency_hz=None, wavelength=None)"
)]
fn fit(
    py: Python<'_>,
    rss_dbm: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    position_m: Option<PyArrayLikeDyn<'_, f64, AllowTypeChange>>,
    time_s: Option<PyArrayLikeDyn<'_, f64, AllowTypeChange>>,
    moving: Option<PyArrayLikeDyn<'_, f64, AllowTypeChange>>,
    window: LengthArg,
    speed: Option<f64>,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let wavelength_m = args::wavelength(frequency_hz, wavelength)?;
    let window_m = metres("window", window.0, wavelength_m, 0.0, MAX_LENGTH_M)?;
    let rss: Vec<f64> = rss_dbm.as_array().iter().copied().collect();
    let n = rss.len();
    let samples = samples_of(
        &rss,
        column("position_m", position_m, n)?,
        column("time_s", time_s, n)?,
        column("moving", moving, n)?,
        speed,
    )?;
    let trace = RssTrace {
        source: ARRAYS.to_string(),
        samples,
    };
    let options = FitOptions {
        window_m,
        wavelength_m,
    };
    let fit = py.detach(|| trace.fit(&options)).map_err(|e| match e {
        TraceError::WindowTooNarrow { .. } => errors::input(format!("window: {e}")),
        other => errors::input(other),
    })?;
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    for warning in &fit.warnings {
        let text =
            std::ffi::CString::new(format!("{ARRAYS}: {warning}")).map_err(errors::failure)?;
        PyErr::warn(py, category.as_any(), &text, 1)?;
    }
    errors::to_python(py, &fit)
}

/// The mean link budget at distances `distance_m` (a number or an array, m) under
/// log-distance path loss (L360-372): a dict of arrays `path_loss_db`, `rss_dbm` and `snr_db`
/// (the mean received power over the noise floor; fading and shadowing come on top).
///
/// Defaults are the thesis' Tmote Sky with isotropic antennas: path_loss_exponent 3 (0 to 10),
/// tx_power_dbm 0, noise_floor_dbm -96, antenna_gains_db 0 (all within +-300), distances
/// below min_distance_m (1 m, the far field's start) count as it; the carrier by frequency_hz
/// or wavelength [2.4 GHz].
#[pyfunction]
#[pyo3(signature = (
    distance_m, *, path_loss_exponent = 3.0, tx_power_dbm = 0.0, noise_floor_dbm = -96.0,
    antenna_gains_db = 0.0, min_distance_m = 1.0, frequency_hz = None, wavelength = None
))]
#[allow(clippy::too_many_arguments)]
#[pyo3(
    text_signature = "(distance_m, *, path_loss_exponent=3.0, tx_power_dbm=0.0, noise_floor_dbm=-96.0, \
    antenna_gains_db=0.0, min_distance_m=1.0, frequency_hz=None, wavelength=None)"
)]
fn link_budget<'py>(
    py: Python<'py>,
    distance_m: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    path_loss_exponent: f64,
    tx_power_dbm: f64,
    noise_floor_dbm: f64,
    antenna_gains_db: f64,
    min_distance_m: f64,
    frequency_hz: Option<f64>,
    wavelength: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut budget = LinkBudget::new(
        &Transceiver::TMOTE_SKY,
        real("path_loss_exponent", path_loss_exponent, 0.0, 10.0)?,
    )
    .map_err(|e| args::radio_error(&e, &[]))?;
    budget.tx_power_dbm = real("tx_power_dbm", tx_power_dbm, -args::MAX_DB, args::MAX_DB)?;
    budget.noise_floor_dbm = real(
        "noise_floor_dbm",
        noise_floor_dbm,
        -args::MAX_DB,
        args::MAX_DB,
    )?;
    budget.antenna_gains_db = real(
        "antenna_gains_db",
        antenna_gains_db,
        -args::MAX_DB,
        args::MAX_DB,
    )?;
    budget.min_distance_m = above("min_distance_m", min_distance_m, 0.0, MAX_LENGTH_M)?;
    budget.wavelength_m = args::wavelength(frequency_hz, wavelength)?;
    let d: ArrayD<f64> = distance_m.as_array().to_owned();
    let out = PyDict::new(py);
    out.set_item(
        "path_loss_db",
        d.mapv(|d| budget.path_loss_db(d)).into_pyarray(py),
    )?;
    out.set_item("rss_dbm", d.mapv(|d| budget.rss_dbm(d)).into_pyarray(py))?;
    out.set_item("snr_db", d.mapv(|d| budget.snr_db(d)).into_pyarray(py))?;
    Ok(out)
}

/// Adds `camp.radio`'s functions and classes to `m`.
pub fn fill(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Nakagami>()?;
    m.add_function(wrap_pyfunction!(moment_m, m)?)?;
    m.add_function(wrap_pyfunction!(power_correlation, m)?)?;
    m.add_function(wrap_pyfunction!(exponential_correlation, m)?)?;
    m.add_function(wrap_pyfunction!(field, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(link_budget, m)?)?;
    Ok(())
}
