"""Sweeps: deterministic seeds, and the same table whichever scheduler ran the tasks."""

import pickle

import pandas as pd
import pytest

import camp
from camp.sweeps import tasks


@pytest.fixture(scope="module")
def grid(scenarios):
    return {
        "scenario": [camp.Scenario.load(scenarios / n) for n in ("fig6_4.toml", "fig6_14.toml")],
        "variant": ["thesis", "bidirectional"],
    }


def without_timing(table: pd.DataFrame) -> pd.DataFrame:
    return table.drop(columns=["stats.seconds"])


def test_tasks_are_the_grid_in_order_with_one_seed_each():
    todo = tasks({"a": [1, 2], "b": ["x", "y", "z"]}, trials=2, seed=10)
    assert [(t["a"], t["b"], t["trial"]) for t in todo[:4]] == [
        (1, "x", 0), (1, "x", 1), (1, "y", 0), (1, "y", 1)
    ]
    assert [t["seed"] for t in todo] == list(range(10, 22))
    assert tasks(sets=[{"a": 1, "seed": 7}], trials=2)[1]["seed"] == 7
    with pytest.raises(ValueError, match="trials"):
        tasks({"a": [1]}, trials=0)
    with pytest.raises(ValueError, match="grid\\['a'\\]"):
        tasks({"a": "text"})
    with pytest.raises(ValueError, match="not both"):
        tasks({"a": [1]}, sets=[{"a": 1}])


def test_scenarios_pickle_to_themselves(scenarios):
    scenario = camp.Scenario.load(scenarios / "fig6_7.toml")
    again = pickle.loads(pickle.dumps(scenario))
    assert again.to_toml() == scenario.to_toml()
    assert pickle.loads(pickle.dumps(camp.plan)) is camp.plan


def test_a_sweep_on_a_two_worker_cluster_gives_the_serial_table(grid, tmp_path):
    serial = camp.sweep(camp.plan, grid, trials=5, scheduler="serial", progress=False)
    assert len(serial) == 20 and (serial["status"] == "solved").all()
    assert serial["seed"].tolist() == list(range(20))
    assert serial["scenario"].iloc[0] == grid["scenario"][0].name
    for scheduler in ("local", "processes"):
        other = camp.sweep(
            camp.plan, grid, trials=5, scheduler=scheduler, workers=2, batch=3,
            parquet=tmp_path / f"{scheduler}.parquet", progress=False,
        )
        pd.testing.assert_frame_equal(without_timing(other), without_timing(serial))
        # A row is the plan camp plan writes for its parameters and seed.
        row = other.iloc[7]
        plan = camp.plan(grid["scenario"][0], variant=row["variant"], seed=int(row["seed"]))
        assert row["waypoints"] == plan.to_dict()["waypoints"]
    stored = pd.read_parquet(tmp_path / "local.parquet")
    assert stored["waypoints"].map(len).tolist() == serial["waypoints"].map(len).tolist()


def test_a_bad_scheduler_is_refused(grid):
    with pytest.raises(ValueError, match="scheduler"):
        camp.sweep(camp.plan, grid, scheduler=42, progress=False)
