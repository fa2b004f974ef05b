"""The office patrol from Python: the summary `camp demo --json` prints, for the same seeds."""

import pytest

import camp
import camp.mission

TIMINGS = {"planning_s", "run_s", "outputs"}


def without_timings(value):
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def test_the_patrol_reports_what_camp_demo_does(cli, tmp_path):
    ours = camp.mission.run(controllers=["channel"], seed=3, plan_seed=2)
    theirs = cli.json(
        "demo", "--controller", "channel", "--seed", "3", "--plan-seed", "2", "--out", tmp_path
    )
    assert without_timings(ours) == without_timings(theirs)
    assert [r["controller"] for r in ours["runs"]] == ["constant", "channel-triggered"]
    assert ours["connected_fraction"] == 1.0
    assert ours["max_tracking_error_m"] <= ours["tracking_bound_m"] + 1e-9


def test_bad_missions_raise_with_the_file_named(tmp_path):
    broken = tmp_path / "mission.toml"
    broken.write_text("name = 'no robots'\n")
    with pytest.raises(camp.InputError, match=str(broken)):
        camp.mission.run(broken)
    with pytest.raises(camp.InputError, match="controllers"):
        camp.mission.run(controllers=["psychic"])
