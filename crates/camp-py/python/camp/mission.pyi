"""Type stubs of camp.mission."""

import os
from collections.abc import Sequence
from typing import Any, Literal

def run(
    scenario: str | os.PathLike[str] | None = None,
    *,
    controllers: Sequence[Literal["channel", "time", "state"]] | None = None,
    seed: int | None = None,
    plan_seed: int = 1,
    time_limit: float = 300.0,
) -> dict[str, Any]: ...
