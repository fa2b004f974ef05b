"""Typed signatures of :mod:`camp.stopping` (see each function's docstring)."""

from typing import Any, Sequence, overload

import numpy as np
import numpy.typing as npt

_Length = float | str

def thresholds(
    case: str = "1A",
    *,
    delta_max: _Length | None = None,
    delta: _Length | None = None,
    v_ref: float = 0.2,
    v_max: float = 1.0,
    frequency_hz: float | None = None,
    wavelength: float | None = None,
    omega_db: float | None = None,
    m: float = 1.0,
    utility: str = "capacity",
    packet_bytes: int | None = None,
    packet_rate: float | None = None,
    ber_scale: float | None = None,
) -> dict[str, Any]: ...
def curve(
    cases: str | Sequence[str] | None = None,
    *,
    bounds: Sequence[_Length] | None = None,
    delta_max: _Length | None = None,
    delta: _Length | None = None,
    v_ref: float = 0.2,
    v_max: float = 1.0,
    frequency_hz: float | None = None,
    wavelength: float | None = None,
    omega_db: float | None = None,
    omegas_db: Sequence[float] | None = None,
    m: float = 1.0,
    utility: str = "capacity",
    packet_bytes: int | None = None,
    packet_rate: float | None = None,
    ber_scale: float | None = None,
    trials: int = 200,
    samples: int = 3000,
    warmup: int = 400,
    seed: int = 1,
    dense_field: str = "sos",
    dense_analysis: str = "thesis",
) -> dict[str, Any]: ...
def simulate(
    case: str = "1A",
    *,
    duration: float = 8.0,
    seed: int = 1,
    delta_max: _Length | None = None,
    delta: _Length | None = None,
    v_ref: float = 0.2,
    v_max: float = 1.0,
    frequency_hz: float | None = None,
    wavelength: float | None = None,
    omega_db: float | None = None,
    m: float = 1.0,
    utility: str = "capacity",
    packet_bytes: int | None = None,
    packet_rate: float | None = None,
    ber_scale: float | None = None,
) -> dict[str, npt.NDArray[Any]]: ...
@overload
def pdf(snr: float, **kwargs: Any) -> float: ...
@overload
def pdf(snr: npt.ArrayLike, **kwargs: Any) -> npt.NDArray[np.float64]: ...

__all__: list[str]
