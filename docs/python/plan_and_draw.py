"""Plan for Fig 6.4's three robots, check the plan, and draw it with matplotlib: the paths and
obstacles, each robot's timed trajectory, and the group at a few instants with its lines of
sight.

    python docs/python/plan_and_draw.py [OUTPUT.png]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import camp  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main(output: str) -> None:
    scenario = camp.Scenario.load(ROOT / "scenarios" / "fig6_4.toml")
    plan = camp.plan(scenario, seed=1)  # the RRT with the exact outage detector, verified
    verdict = camp.verify(scenario, plan)  # and once more, by the independent verifier
    timed = plan.timed(speeds=1.0)  # as fast as 1 m/s allows, along the same curve
    t = np.linspace(0.0, timed.duration, 400)
    arc, xy, speed = timed.sample(t)

    fig, (ax, ax_arc) = plt.subplots(1, 2, figsize=(11, 4.5))
    for polygon in scenario.obstacles:
        ax.fill(polygon[:, 0], polygon[:, 1], color="0.75")
    for i, path in enumerate(scenario.paths):
        ax.plot(path[:, 0], path[:, 1], ":", color=f"C{i}")
        ax.plot(xy[:, i, 0], xy[:, i, 1], color=f"C{i}", label=f"robot {i}")
        ax_arc.plot(t, arc[:, i], color=f"C{i}")
    for k in np.linspace(0, len(t) - 1, 5).astype(int):
        group = xy[k]
        for a, b in scenario.links(arc[k]):  # the open lines of sight
            ax.plot(*zip(group[a], group[b]), color="0.4", lw=0.6, alpha=0.6)
        ax.scatter(group[:, 0], group[:, 1], c=[f"C{i}" for i in range(len(group))], zorder=3)
    ax.set(aspect="equal", xlabel="x (m)", ylabel="y (m)",
           title=f"{scenario.name}: {plan.status}, connected: {verdict['connected']}")
    ax.legend(loc="upper left")
    ax_arc.set(xlabel="time (s)", ylabel="distance along path (m)",
               title=f"{len(plan.waypoints)} waypoints, {timed.duration:.1f} s")
    fig.tight_layout()
    fig.savefig(output, dpi=100)
    print(f"{output}: {plan.status} in {plan.stats['nodes']} nodes, {timed.duration:.1f} s of motion")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "plan.png")
