"""Type stubs of the top level of camp: chapter 6's planning facade."""

import os
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str

class CampError(Exception):
    """A failure that is not bad input (a solver failed, a check caught a bug)."""

class InputError(ValueError):
    """Bad input: the message names the file, argument or value, as the CLI's does."""

Connectivity = Literal["general", "local"]

class Scenario:
    """Robots on paths among obstacles, checked (paths clear, start and goal connected)."""

    def __init__(
        self,
        paths: Sequence[ArrayLike],
        obstacles: Sequence[ArrayLike] = ...,
        name: str = "",
    ) -> None: ...
    @staticmethod
    def load(path: str | os.PathLike[str]) -> Scenario: ...
    @staticmethod
    def parse(
        text: str, format: Literal["toml", "json"] = "toml", source: str | None = None
    ) -> Scenario: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def paths(self) -> list[NDArray[np.float64]]: ...
    @property
    def obstacles(self) -> list[NDArray[np.float64]]: ...
    @property
    def lengths(self) -> NDArray[np.float64]: ...
    def positions(self, x: ArrayLike) -> NDArray[np.float64]: ...
    def links(self, x: ArrayLike) -> list[tuple[int, int]]: ...
    def connected(self, x: ArrayLike, connectivity: Connectivity = "general") -> bool: ...
    def __len__(self) -> int: ...

class Plan:
    """A planner's answer: solved (verified), a least-outage plan, infeasible (with its
    proof) or gave up."""

    @property
    def status(self) -> Literal["solved", "least_outage", "infeasible", "gave_up"]: ...
    @property
    def objective(self) -> Literal["connected", "least-outage"]: ...
    @property
    def outages(self) -> list[dict[str, Any]]: ...
    @property
    def lower_bound_s(self) -> float | None: ...
    @property
    def method(self) -> str: ...
    @property
    def waypoints(self) -> NDArray[np.float64]: ...
    @property
    def stats(self) -> dict[str, Any]: ...
    @property
    def proof(self) -> dict[str, Any] | None: ...
    @property
    def reason(self) -> str | None: ...
    @property
    def budget(self) -> Literal["node", "cell", "time"] | None: ...
    @property
    def switches(self) -> list[dict[str, Any]]: ...
    @property
    def scenario(self) -> Scenario: ...
    def to_json(self, timing: bool = True) -> str: ...
    def to_dict(self, timing: bool = True) -> dict[str, Any]: ...
    def timed(self, speeds: float | Sequence[float] | None = None) -> TimedPlan: ...

class TimedPlan:
    """A plan timed at the robots' top speeds."""

    def __init__(
        self,
        scenario: Scenario,
        waypoints: Plan | ArrayLike,
        speeds: float | Sequence[float] = 1.0,
    ) -> None: ...
    @property
    def duration(self) -> float: ...
    @property
    def times(self) -> NDArray[np.float64]: ...
    @property
    def waypoints(self) -> NDArray[np.float64]: ...
    def sample(
        self, t: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
    def trajectories(self) -> list[dict[str, NDArray[np.float64]]]: ...
    def page(self, title: str = "") -> str: ...

def plan(
    scenario: Scenario,
    method: Literal["rrt", "exact"] = "rrt",
    *,
    variant: Literal["bidirectional", "thesis"] = "bidirectional",
    seed: int = 0,
    max_nodes: int = 50_000,
    time_limit: float | None = 300.0,
    connectivity: Connectivity | None = None,
    shortcut: bool | None = None,
    partial: float | None = None,
    max_cells: int | None = None,
) -> Plan: ...
def least_outage(
    scenario: Scenario,
    method: Literal["rrt", "exact"] = "rrt",
    *,
    speeds: float | Sequence[float] = 1.0,
    seed: int = 0,
    max_nodes: int = 50_000,
    time_limit: float | None = 10.0,
    connectivity: Connectivity | None = None,
    max_cells: int | None = None,
) -> Plan: ...
def verify(
    scenario: Scenario,
    plan: Plan | ArrayLike,
    connectivity: Connectivity = "general",
    speeds: float | Sequence[float] = 1.0,
) -> dict[str, Any]: ...

from camp.sweeps import run as sweep
