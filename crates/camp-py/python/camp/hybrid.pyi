"""Typed signatures of :mod:`camp.hybrid` (see each function's docstring)."""

import os
from typing import Any, Sequence

class Controller:
    """The lookup table relaxed DP leaves, and the rule that reads it."""

    @staticmethod
    def load(path: str | os.PathLike[str]) -> Controller: ...
    @staticmethod
    def from_json(text: str) -> Controller: ...
    def to_json(self) -> str: ...
    def save(self, path: str | os.PathLike[str]) -> None: ...
    @property
    def iterations(self) -> int: ...
    @property
    def candidates(self) -> int: ...
    @property
    def rule(self) -> str: ...
    def with_rule(self, rule: str) -> Controller: ...
    def decide(
        self, delta: float, v: float = 0.0, delta_integral: float = 0.0, buffer: float = 0.0
    ) -> tuple[str, float]: ...
    def value(
        self, delta: float, v: float = 0.0, delta_integral: float = 0.0, buffer: float = 0.0
    ) -> float: ...

def solve(
    *,
    k_v: float = 100.0,
    v_ref: float = 1.0,
    inflow: float = 2.0,
    stand_throughput: float = 3.0,
    drive_throughput: float = 1.0,
    tau: float = 0.1,
    q: Sequence[float] = (1.0, 0.0, 1.0, 5.0, 0.0),
    r: float = 1.0,
    eta: float = 0.9,
    alpha: float = 2.0,
    alpha_lo: float | None = None,
    iterations: int = 100,
    tolerance: float = 1e-9,
    method: str = "cutting_planes",
    rule: str = "lookahead",
    check_states: int = 2000,
    seed: int = 1,
) -> dict[str, Any]: ...
def simulate(
    controller: Controller | str | os.PathLike[str] | None = None,
    *,
    rule: str | None = None,
    duration: float = 60.0,
    substeps: int = 20,
    x0: Sequence[float] = (0.0, 0.0, 0.0, 0.0),
    settle: float = 20.0,
    impulse: Sequence[tuple[float, float] | str] = (),
    stand_noise_std: float = 0.0,
    seed: int = 1,
    samples: bool = False,
) -> dict[str, Any]: ...

def spread(
    *,
    k_v: float = 100.0,
    v_ref: float = 1.0,
    inflow: float = 2.0,
    stand_throughput: float = 3.0,
    drive_throughput: float = 1.0,
    tau: float = 0.1,
    q: Sequence[float] = (1.0, 0.0, 1.0, 5.0, 0.0),
    r: float = 1.0,
    eta: float = 0.9,
    alpha: float = 2.0,
    from_: int = 60,
    to: int = 100,
    tolerances: Sequence[float] = (1e-6, 1e-9, 1e-12),
) -> dict[str, list[dict[str, Any]]]: ...

__all__: list[str]
