"""Sweeps: one camp function over a grid or list of parameter sets, on this machine or a cluster.

>>> import camp
>>> scenario = camp.Scenario.load("scenarios/fig6_7.toml")
>>> table = camp.sweep(camp.plan, {"scenario": [scenario], "variant": ["thesis",
...     "bidirectional"]}, trials=100, scheduler="local", workers=2)

Every task (a parameter set and a trial) gets a deterministic seed, ``seed + its row number``,
passed as the function's ``seed`` argument unless the parameter set fixes one, so a table does
not depend on where or in which order its tasks ran. Results come back in task order as a
pandas DataFrame: the parameters (objects by their ``name``), ``trial``, ``seed``, and the
result's fields (a dict, anything with ``to_dict()``, or one ``result`` column; nested dicts
flattened as ``stats.nodes``).

Schedulers: ``"serial"`` (this process), ``"processes"`` (a process pool, no Dask needed),
``"local"`` (a Dask ``LocalCluster``, the default), a scheduler address such as
``"tcp://10.0.0.5:8786"``, or a ``distributed.Client``. Slurm, PBS or Kubernetes clusters work
through dask-jobqueue or dask-kubernetes: make their cluster, pass ``Client(cluster)``.
"""

from __future__ import annotations

import inspect
import itertools
import math
import os
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

__all__ = ["run", "tasks"]

PRIMITIVE = (bool, int, float, str, type(None))


def tasks(
    grid: Mapping[str, Sequence[Any]] | None = None,
    *,
    sets: Iterable[Mapping[str, Any]] | None = None,
    trials: int = 1,
    seed: int = 0,
    seeded: bool = True,
) -> list[dict[str, Any]]:
    """The tasks of a sweep, in order: each parameter set (the grid's Cartesian product, the
    last key varying fastest, or ``sets`` as given) ``trials`` times, with ``trial`` and, when
    ``seeded``, ``seed`` = ``seed`` + the task's number unless the set fixes one."""
    if (grid is None) == (sets is None):
        raise ValueError("give a grid or a list of parameter sets, not both or neither")
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ValueError(f"trials: expected a whole number of at least 1, got {trials!r}")
    if grid is not None:
        keys = list(grid)
        for key in keys:
            if isinstance(grid[key], (str, bytes)) or not isinstance(grid[key], Iterable):
                raise ValueError(f"grid[{key!r}]: expected a list of values, got {grid[key]!r}")
        sets = [dict(zip(keys, values)) for values in itertools.product(*grid.values())]
    out = []
    for parameters in sets:
        for trial in range(trials):
            task = dict(parameters)
            task["trial"] = trial
            if seeded:
                task.setdefault("seed", seed + len(out))
            out.append(task)
    return out


def run(
    function: Callable[..., Any],
    grid: Mapping[str, Sequence[Any]] | None = None,
    *,
    sets: Iterable[Mapping[str, Any]] | None = None,
    trials: int = 1,
    seed: int = 0,
    scheduler: Any = "local",
    workers: int | None = None,
    batch: int | None = None,
    progress: bool = True,
    parquet: str | None = None,
):
    """Runs ``function(**task)`` for every task of :func:`tasks` and tabulates the results
    (a pandas DataFrame, also written to ``parquet`` when given).

    ``workers`` is the LocalCluster's or process pool's size (default: one per core);
    ``batch`` how many tasks travel to a worker at once (default: about 32 batches per worker,
    enough to share uneven tasks out evenly, few enough that the scheduler's overhead stays
    small against short tasks). ``progress`` writes the
    tasks done to stderr."""
    import pandas as pd

    accepts_seed = _accepts(function, "seed")
    todo = tasks(grid, sets=sets, trials=trials, seed=seed, seeded=accepts_seed)
    calls = [{k: v for k, v in t.items() if k != "trial"} for t in todo]
    size = batch or max(1, math.ceil(len(calls) / (32 * (workers or _cores()))))
    batches = [calls[i : i + size] for i in range(0, len(calls), size)]
    shown = _Progress(len(calls), progress)
    rows = _execute(function, batches, scheduler, workers, shown)
    shown.close()
    table = pd.json_normalize(rows)
    labels = pd.DataFrame([{k: _label(v) for k, v in t.items()} for t in todo])
    result = pd.concat([labels, table.set_axis(labels.index)], axis=1)
    if parquet is not None:
        result.to_parquet(parquet)
    return result


def _execute(function, batches, scheduler, workers, shown) -> list[dict[str, Any]]:
    """Every batch's rows, in order, on the scheduler named."""
    done: list[list[dict[str, Any]] | None] = [None] * len(batches)
    if scheduler == "serial":
        for i, b in enumerate(batches):
            done[i] = _run_batch(function, b)
            shown.add(len(b))
    elif scheduler == "processes":
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(_run_batch, function, b): i for i, b in enumerate(batches)}
            for future in as_completed(futures):
                i = futures[future]
                done[i] = future.result()
                shown.add(len(batches[i]))
    else:
        _on_dask(function, batches, scheduler, workers, shown, done)
    return [row for rows in done for row in rows]


def _on_dask(function, batches, scheduler, workers, shown, done) -> None:
    from distributed import Client, LocalCluster, as_completed as dask_completed

    owned = []
    if isinstance(scheduler, Client):
        client = scheduler
    elif scheduler == "local":
        cluster = LocalCluster(
            n_workers=workers or _cores(), threads_per_worker=1, processes=True,
            dashboard_address=None,
        )
        client = Client(cluster)
        owned = [client, cluster]
    elif isinstance(scheduler, str):
        client = Client(scheduler)
        owned = [client]
    else:
        raise ValueError(
            "scheduler: expected \"serial\", \"processes\", \"local\", an address or a "
            f"distributed.Client, got {scheduler!r}"
        )
    try:
        futures = client.map(_run_batch, [function] * len(batches), batches, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for future in dask_completed(futures):
            i = index[future.key]
            done[i] = future.result()
            shown.add(len(batches[i]))
    finally:
        for thing in owned:
            thing.close()


def _run_batch(function, calls) -> list[dict[str, Any]]:
    """Runs a batch of calls where it lands, returning plain rows (pickled cheaply back)."""
    return [_row(function(**call)) for call in calls]


def _row(result) -> dict[str, Any]:
    if hasattr(result, "to_dict"):
        result = result.to_dict()
    return result if isinstance(result, dict) else {"result": result}


def _label(value):
    """A parameter as the table shows it: primitives as they are, objects by their name."""
    if isinstance(value, PRIMITIVE):
        return value
    return getattr(value, "name", None) or repr(value)


def _accepts(function, name: str) -> bool:
    try:
        return name in inspect.signature(function).parameters
    except (TypeError, ValueError):
        return False


def _cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


class _Progress:
    """Tasks done, on stderr."""

    def __init__(self, total: int, shown: bool):
        self.total, self.done, self.shown = total, 0, shown

    def add(self, n: int) -> None:
        self.done += n
        if self.shown:
            print(f"\r{self.done}/{self.total} tasks", end="", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.shown:
            print(file=sys.stderr)
