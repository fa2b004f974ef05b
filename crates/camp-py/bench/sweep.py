"""The sweep benchmark: 1000 planning tasks (the RRT on Fig 6.7's seven robots, both variants,
500 seeds each) serially and on a 2-worker Dask LocalCluster, in pairs run back to back (the
machine's speed drifts, so each pair's ratio is compared under like conditions); prints each
pair's wall times and ratio, the median ratio, and whether the tables agree (all but the
planner's wall time).

    python crates/camp-py/bench/sweep.py [--trials 500] [--workers 2] [--pairs 3]
"""

import statistics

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
    parser.add_argument("--pairs", type=int, default=3)
    args = parser.parse_args()
    grid = {
        "scenario": [camp.Scenario.load(ROOT / "scenarios" / "fig6_7.toml")],
        "variant": ["thesis", "bidirectional"],
    }
    ratios = []
    for pair in range(args.pairs):
        tables, seconds = {}, {}
        for scheduler in ("serial", "local"):
            started = time.perf_counter()
            tables[scheduler] = camp.sweep(
                camp.plan, grid, trials=args.trials, scheduler=scheduler,
                workers=args.workers, progress=False,
            )
            seconds[scheduler] = time.perf_counter() - started
        same = tables["serial"].drop(columns="stats.seconds").equals(
            tables["local"].drop(columns="stats.seconds")
        )
        ratios.append(seconds["serial"] / seconds["local"])
        tasks = len(tables["serial"])
        solved = int((tables["serial"]["status"] == "solved").sum())
        print(f"pair {pair + 1}: {tasks} tasks ({solved} solved): serial {seconds['serial']:.1f} s, "
              f"LocalCluster({args.workers} workers) {seconds['local']:.1f} s (its start "
              f"included), {ratios[-1]:.2f}x; identical tables: {same}", flush=True)
    print(f"median {statistics.median(ratios):.2f}x (range {min(ratios):.2f}-{max(ratios):.2f}x)")


if __name__ == "__main__":
    main()
