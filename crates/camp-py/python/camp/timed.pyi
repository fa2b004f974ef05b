"""Typed signatures of :mod:`camp.timed` (see each function's docstring)."""

from typing import Any, Sequence

import numpy as np
import numpy.typing as npt

def policy(
    *,
    omega_db: float | None = None,
    omegas_db: Sequence[float] | None = None,
    m: float = 1.0,
    utility: str = "capacity",
    packet_bytes: int | None = None,
    packet_rate: float | None = None,
    ber_scale: float | None = None,
    tau_d: float = 5.0,
    sigma2: float = 75.0,
) -> dict[str, Any]: ...
def table(
    *,
    poles: Sequence[float] = (0.99, 0.95, 0.9, 0.8, 0.5),
    omegas_db: Sequence[float] | None = None,
    distance: float = 5000.0,
    omega_db: float | None = None,
    m: float = 1.0,
    utility: str = "capacity",
    packet_bytes: int | None = None,
    packet_rate: float | None = None,
    ber_scale: float | None = None,
    v_ref: float = 0.1,
    v_d: float = 0.2,
    estimator_window: int = 100,
    detection_db: float | None = None,
    initial_offset_db: float = 0.0,
    seed: int = 1,
    frequency_hz: float | None = None,
    wavelength: float | None = None,
    tau_d: float = 5.0,
    sigma2: float = 75.0,
) -> dict[str, Any]: ...
def step(
    *,
    a: float = 0.9,
    start: float = -30.0,
    distance: float = 300.0,
    tau_d: float = 3.0,
    sigma2: float = 27.0,
    omega_db: float | None = None,
    m: float = 1.0,
    utility: str = "capacity",
    packet_bytes: int | None = None,
    packet_rate: float | None = None,
    ber_scale: float | None = None,
    v_ref: float = 0.1,
    v_d: float = 0.2,
    estimator_window: int = 100,
    detection_db: float | None = None,
    initial_offset_db: float = 0.0,
    seed: int = 1,
    frequency_hz: float | None = None,
    wavelength: float | None = None,
) -> dict[str, npt.NDArray[np.float64]]: ...

__all__: list[str]
