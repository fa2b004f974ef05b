"""Typed signatures of :mod:`camp.radio` (see the module and each function's docstring)."""

from typing import Any, overload

import numpy as np
import numpy.typing as npt

_Array = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike
_Length = float | str

class Nakagami:
    """Nakagami-m fading of the SNR: Gamma with shape m and mean Omega (linear SNRs)."""

    def __init__(self, m: float = 1.0, omega_db: float = 0.0) -> None: ...
    @staticmethod
    def fit(samples: _ArrayLike) -> Nakagami: ...
    @property
    def m(self) -> float: ...
    @property
    def omega(self) -> float: ...
    @property
    def omega_db(self) -> float: ...
    @property
    def variance(self) -> float: ...
    @overload
    def pdf(self, snr: float) -> float: ...
    @overload
    def pdf(self, snr: _ArrayLike) -> _Array: ...
    @overload
    def cdf(self, snr: float) -> float: ...
    @overload
    def cdf(self, snr: _ArrayLike) -> _Array: ...
    @overload
    def sf(self, snr: float) -> float: ...
    @overload
    def sf(self, snr: _ArrayLike) -> _Array: ...
    @overload
    def quantile(self, p: float) -> float: ...
    @overload
    def quantile(self, p: _ArrayLike) -> _Array: ...
    @overload
    def upper_quantile(self, q: float) -> float: ...
    @overload
    def upper_quantile(self, q: _ArrayLike) -> _Array: ...
    def sample(self, n: int, seed: int = 1) -> _Array: ...

def moment_m(samples: _ArrayLike) -> float: ...
@overload
def power_correlation(
    delta: float, *, frequency_hz: float | None = None, wavelength: float | None = None
) -> float: ...
@overload
def power_correlation(
    delta: _ArrayLike, *, frequency_hz: float | None = None, wavelength: float | None = None
) -> _Array: ...
@overload
def exponential_correlation(rho: float, lag: float) -> float: ...
@overload
def exponential_correlation(rho: float, lag: _ArrayLike) -> _Array: ...
def field(
    xs: _ArrayLike,
    ys: _ArrayLike | None = None,
    *,
    kind: str = "nakagami",
    m: float = 1.0,
    omega_db: float = 10.0,
    spacing: _Length = "lambda/12",
    seed: int = 1,
    path_loss: bool = False,
    path_loss_exponent: float | None = None,
    start_distance: _Length | None = None,
    shadowing_db: float = 0.0,
    shadowing_decorrelation: _Length | None = None,
    noise_floor_dbm: float = -96.0,
    scatterers: int | None = None,
    frequency_hz: float | None = None,
    wavelength: float | None = None,
) -> _Array: ...
def simulate(
    *,
    kind: str = "nakagami",
    m: float = 1.0,
    omega_db: float = 10.0,
    length: _Length = 100.0,
    spacing: _Length = "lambda/12",
    seed: int = 1,
    path_loss: bool = False,
    path_loss_exponent: float | None = None,
    start_distance: _Length | None = None,
    shadowing_db: float = 0.0,
    shadowing_decorrelation: _Length | None = None,
    stops: int = 0,
    stop_samples: int | None = None,
    measurement_noise_db: float = 0.0,
    speed: float = 0.125,
    noise_floor_dbm: float = -96.0,
    detection_threshold_dbm: float | None = None,
    scatterers: int | None = None,
    frequency_hz: float | None = None,
    wavelength: float | None = None,
) -> dict[str, npt.NDArray[Any]]: ...
def fit(
    rss_dbm: _ArrayLike,
    position_m: _ArrayLike | None = None,
    time_s: _ArrayLike | None = None,
    moving: _ArrayLike | None = None,
    *,
    window: _Length = 1.0,
    speed: float | None = None,
    frequency_hz: float | None = None,
    wavelength: float | None = None,
) -> dict[str, Any]: ...
def link_budget(
    distance_m: _ArrayLike,
    *,
    path_loss_exponent: float = 3.0,
    tx_power_dbm: float = 0.0,
    noise_floor_dbm: float = -96.0,
    antenna_gains_db: float = 0.0,
    min_distance_m: float = 1.0,
    frequency_hz: float | None = None,
    wavelength: float | None = None,
) -> dict[str, _Array]: ...

__all__: list[str]
