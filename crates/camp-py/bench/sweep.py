"""The sweep benchmark: 1000 planning tasks (the RRT on Fig 6.7's seven robots, both variants,
500 seeds each) serially and on a 2-worker Dask LocalCluster; prints both wall times, their
ratio, and whether the tables agree (all but the planner's wall time).

    python crates/camp-py/bench/sweep.py [--trials 500] [--workers 2]
"""

import argparse
import pathlib
import time

import pandas as pd

import camp

ROOT = pathlib.Path(__file__).resolve().parents[3]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=500)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    grid = {
        "scenario": [camp.Scenario.load(ROOT / "scenarios" / "fig6_7.toml")],
        "variant": ["thesis", "bidirectional"],
    }
    tables, seconds = {}, {}
    for scheduler in ("serial", "local"):
        started = time.perf_counter()
        tables[scheduler] = camp.sweep(
            camp.plan, grid, trials=args.trials, scheduler=scheduler, workers=args.workers,
            progress=False,
        )
        seconds[scheduler] = time.perf_counter() - started
    same = tables["serial"].drop(columns="stats.seconds").equals(
        tables["local"].drop(columns="stats.seconds")
    )
    tasks = len(tables["serial"])
    solved = int((tables["serial"]["status"] == "solved").sum())
    print(f"{tasks} tasks ({solved} solved): serial {seconds['serial']:.1f} s, "
          f"LocalCluster({args.workers} workers) {seconds['local']:.1f} s "
          f"(cluster start included), {seconds['serial'] / seconds['local']:.2f}x; "
          f"identical tables: {same}")


if __name__ == "__main__":
    main()
