"""Chapter 6 from Python: the same plans, verdicts and timings as the CLI's, data instead of
sentences for the proofs, clear errors, and planning that lets other threads run."""

import json
import threading
import time

import numpy as np
import pytest

import camp

# Two robots on parallel paths and a wall between them that their line of sight can never
# pass: no plan exists, so the RRT searches until its time limit.
WALLED = dict(
    paths=[[[0, 0], [9, 0]], [[0, 2], [9, 2]]],
    obstacles=[[[4, 0.5], [5, 0.5], [5, 1.5], [4, 1.5]]],
    name="walled",
)


def test_scenarios_load_from_files_text_and_arrays(scenarios):
    path = scenarios / "fig6_4.toml"
    loaded = camp.Scenario.load(path)
    again = camp.Scenario(
        paths=[np.asarray(p) for p in loaded.paths],
        obstacles=[o.tolist() for o in loaded.obstacles],
        name=loaded.name,
    )
    parsed = camp.Scenario.parse(loaded.to_toml())
    for other in (again, parsed):
        assert other.to_toml() == loaded.to_toml()
    assert len(loaded) == 3
    lengths = [np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in loaded.paths]
    assert np.allclose(loaded.lengths, lengths)
    assert loaded.positions(np.zeros(3)).tolist() == [p[0].tolist() for p in loaded.paths]
    assert loaded.connected(np.zeros(3))
    # The open lines of sight at the start join every robot to robot 0.
    reached = {0}
    for _ in range(3):
        reached |= {j for i, j in loaded.links(np.zeros(3)) if i in reached}
        reached |= {i for i, j in loaded.links(np.zeros(3)) if j in reached}
    assert reached == {0, 1, 2}
    dash = camp.Scenario(**WALLED)
    assert dash.links([4.5, 4.5]) == [] and not dash.connected([4.5, 4.5])
    assert dash.links([0, 0]) == [(0, 1)]


@pytest.mark.parametrize(
    "name, args, kwargs",
    [
        ("fig6_4.toml", ["--seed", "3"], dict(seed=3)),
        ("fig6_7.toml", ["--variant", "thesis", "--seed", "2"], dict(variant="thesis", seed=2)),
        ("fig6_14.toml", ["--method", "exact"], dict(method="exact")),
        ("fig6_15.toml", ["--method", "exact"], dict(method="exact")),
    ],
)
def test_plans_equal_the_cli_plan_files(cli, scenarios, name, args, kwargs):
    path = scenarios / name
    ours = camp.plan(camp.Scenario.load(path), **kwargs)
    theirs = cli.run("plan", path, *args, "--no-timing", "--quiet", check=False).stdout
    assert ours.to_json(timing=False) == theirs
    file = json.loads(theirs)
    assert ours.status == file["status"]
    assert ours.waypoints.tolist() == file["waypoints"]


def test_an_infeasible_instance_comes_with_its_proof_as_data(scenarios):
    plan = camp.plan(camp.Scenario(**WALLED), "exact")
    assert plan.status == "infeasible"
    assert plan.proof["kind"] == "impassable"
    assert plan.proof["blocks"] == [{"robots": [0, 1], "obstacle": 0, "relays": []}]
    assert plan.reason.startswith("robots 0 and 1 can never get past obstacle 0")
    assert plan.waypoints.shape[0] == 0
    with pytest.raises(camp.InputError, match="no waypoints to follow"):
        plan.timed()


def test_an_end_out_of_connection_is_infeasible_and_a_grazing_one_is_not(scenarios):
    # Robot 0 sees only robot 3 at the start: connected, not locally, whatever the method.
    cut = camp.Scenario(
        paths=[[[0, 0], [10, 0]], [[0, 1], [10, 1]], [[0, 2], [10, 2]], [[3, 3], [13, 3]]],
        obstacles=[[[-1, 0.3], [0.2, 0.3], [0.2, 0.7], [-1, 0.7]]],
    )
    for method in ["rrt", "exact"]:
        plan = camp.plan(cut, method, connectivity="local")
        assert plan.status == "infeasible"
        assert plan.proof["kind"] == "end" and plan.proof["which"] == "start"
        assert plan.proof["connectivity"] == "local" and "obstacle 0" in plan.proof["lacks"]
    # A relay that grazes a vertex at the start is open: robots 0 and 2 wait there.
    plan = camp.plan(camp.Scenario.load(scenarios / "grazing_relay.toml"), "exact")
    assert plan.status == "solved"
    assert plan.waypoints[1, [0, 2]].tolist() == [0.0, 0.0]


def test_least_outage_plans_equal_the_cli_plan_files(cli, scenarios, tmp_path):
    # Behind the wall at 1 and 2 m/s the least outage is 0.8 s; the exact method proves it.
    scenario = camp.Scenario(**WALLED)
    path = tmp_path / "walled.toml"
    path.write_text(scenario.to_toml())
    for method, kwargs, flags in [
        ("exact", {}, []),
        ("rrt", dict(max_nodes=800, time_limit=None), ["--max-nodes", "800"]),
    ]:
        ours = camp.least_outage(scenario, method, speeds=[1.0, 2.0], **kwargs)
        theirs = cli.run(
            "plan", path, "--method", method, "--objective", "least-outage", "--speeds", "1,2",
            *flags, "--no-timing", "--quiet",
        ).stdout
        assert ours.to_json(timing=False) == theirs
        assert (ours.status, ours.objective) == ("least_outage", "least-outage")
        [outage] = ours.outages
        assert outage["duration_s"] >= 0.8 - 1e-7
        assert camp.verify(scenario, ours, speeds=[1.0, 2.0])["outages"] == ours.outages
        assert ours.timed([1.0, 2.0]).duration > 0
    exact = camp.least_outage(scenario, "exact", speeds=[1.0, 2.0])
    assert exact.lower_bound_s == pytest.approx(0.8, abs=1e-7)
    assert exact.outages[0]["duration_s"] == pytest.approx(0.8, abs=1e-7)
    with pytest.raises(camp.InputError, match="not an instance of the exact method"):
        camp.least_outage(camp.Scenario.load(scenarios / "two_robots.toml"), "exact")


def test_verify_agrees_with_the_cli(cli, scenarios, tmp_path):
    path = scenarios / "fig6_4.toml"
    scenario = camp.Scenario.load(path)
    plan = camp.plan(scenario, seed=5)
    file = tmp_path / "plan.json"
    file.write_text(plan.to_json())
    assert camp.verify(scenario, plan) == cli.json("verify", path, file)
    # A straight dash from the start to the goal loses sight behind the obstacles.
    dash = np.array([np.zeros(3), scenario.lengths])
    verdict = camp.verify(scenario, dash)
    assert verdict["connected"] is False and "outage" in verdict
    file.write_text(json.dumps({"status": "solved", "method": "line", "waypoints": dash.tolist()}))
    assert verdict == json.loads(cli.run("verify", path, file, "--json", check=False).stdout)


def test_links_by_radio_plan_and_verify_as_the_cli_does(cli, scenarios, tmp_path):
    path = scenarios / "radio_relay.toml"
    scenario = camp.Scenario.load(path)
    # Abreast at x = 7: robots 0 and 1 talk through the 5 dB wall (3 m, within its 4.3 m
    # range); robots 0 and 2 are 6 m apart through it, too far.
    assert scenario.links([7, 7, 7]) == [(0, 1), (1, 2)]
    plan = camp.plan(scenario, seed=1)
    assert plan.status == "solved"
    theirs = cli.run("plan", path, "--seed", "1", "--no-timing", "--quiet").stdout
    assert plan.to_json(timing=False) == theirs
    file = tmp_path / "plan.json"
    file.write_text(plan.to_json())
    assert camp.verify(scenario, plan) == cli.json("verify", path, file)
    # Robot 1 far ahead of the others: out of range.
    dash = np.array([np.zeros(3), [0.0, 10.0, 0.0], scenario.lengths])
    verdict = camp.verify(scenario, dash)
    assert verdict["connected"] is False
    assert all(o["by_radio"] for o in verdict["outages"])


def test_verify_measures_the_outages_as_the_cli_does(cli, tmp_path):
    # The line from (t, 0) to (t, 2) crosses the wall for 4 < t < 5 at 1 m/s, 2 < t < 2.5 at
    # 2 m/s; with robot 1 at twice robot 0's speed on a path twice as long, for 16/7 < t < 4.
    path = tmp_path / "walled.toml"
    file = tmp_path / "dash.json"
    for top, speeds, start, duration in [
        (9, 1.0, 4.0, 1.0),
        (9, [2.0, 2.0], 2.0, 0.5),
        (18, [1.0, 2.0], 16 / 7, 12 / 7),
    ]:
        walled = dict(WALLED, paths=[[[0, 0], [9, 0]], [[0, 2], [top, 2]]])
        scenario = camp.Scenario(**walled)
        path.write_text(scenario.to_toml())
        dash = [[0, 0], [9, top]]
        file.write_text(json.dumps({"status": "solved", "method": "line", "waypoints": dash}))
        verdict = camp.verify(scenario, dash, speeds=speeds)
        flags = ["--speeds", ",".join(map(str, speeds))] if isinstance(speeds, list) else []
        out = cli.run("verify", path, file, "--json", *flags, check=False)
        assert out.returncode == 3
        assert verdict == json.loads(out.stdout)
        [outage] = verdict["outages"]
        assert outage["start_s"] == pytest.approx(start, abs=1e-9)
        assert outage["duration_s"] == pytest.approx(duration, abs=1e-9)
        assert (outage["cut_off"], outage["down"], outage["obstacles"]) == ([1], [[0, 1]], [0])
    with pytest.raises(camp.InputError, match="speeds has 1 values"):
        camp.verify(scenario, dash, speeds=[1.0])


def test_timed_plans_match_camp_trajectory(cli, scenarios, tmp_path):
    path = scenarios / "fig6_4.toml"
    scenario = camp.Scenario.load(path)
    plan = camp.plan(scenario, seed=5)
    file = tmp_path / "plan.json"
    file.write_text(plan.to_json())
    speeds = [0.5, 1.0, 2.0]
    timed = plan.timed(speeds)
    cli_timing = cli.json("trajectory", path, file, "--speeds", "0.5,1,2")
    assert timed.times.tolist() == cli_timing["waypoint_times_s"]
    assert timed.duration == cli_timing["duration_s"]
    cli.run("trajectory", path, file, "--speeds", "0.5,1,2", "-o", tmp_path / "tr")
    for i, trajectory in enumerate(timed.trajectories()):
        rows = np.genfromtxt(tmp_path / "tr" / f"robot_{i}.csv", delimiter=",", names=True)
        for column in rows.dtype.names:
            assert np.allclose(trajectory[column], rows[column], rtol=1e-12), column
    # Sampled: at the waypoint times the robots are at the waypoints, on their paths.
    arc, xy, speed = timed.sample(timed.times)
    assert np.allclose(arc, plan.waypoints)
    assert xy.shape == (len(timed.times), 3, 2) and speed.shape == arc.shape
    assert np.all(np.abs(speed) <= np.array(speeds) + 1e-12)
    assert np.allclose(xy[0], scenario.positions(np.zeros(3)))
    # The same from waypoints alone, and a viewer page.
    again = camp.TimedPlan(scenario, plan.waypoints, speeds)
    assert again.times.tolist() == timed.times.tolist()
    assert "<html" in timed.page("fig 6.4").lower()


def test_bad_input_raises_with_the_cli_message(cli, scenarios, tmp_path):
    broken = tmp_path / "broken.toml"
    broken.write_text('[[robots]]\npath = [[0.0, 0.0]]\n')
    with pytest.raises(camp.InputError) as raised:
        camp.Scenario.load(broken)
    done = cli.run("plan", broken, check=False)
    assert done.returncode == 2
    assert done.stderr.strip() == f"error: {raised.value}"
    with pytest.raises(camp.InputError, match="cannot read"):
        camp.Scenario.load(tmp_path / "missing.toml")
    scenario = camp.Scenario.load(scenarios / "fig6_4.toml")
    with pytest.raises(camp.InputError, match="method"):
        camp.plan(scenario, "dijkstra")
    with pytest.raises(camp.InputError, match="max_nodes"):
        camp.plan(scenario, max_nodes=1)
    with pytest.raises(camp.InputError, match="not an instance of the exact method's problem"):
        camp.plan(scenario, "exact")
    with pytest.raises(camp.InputError, match="speeds"):
        camp.TimedPlan(scenario, [[0, 0, 0]], [1.0, 0.0, 1.0])
    with pytest.raises(camp.InputError, match="waypoint 0 has 2 entries"):
        camp.verify(scenario, [[0, 0]])
    with pytest.raises(camp.InputError, match="obstacles"):
        camp.Scenario(paths=[[[0, 0], [1, 0]]], obstacles=[[[0, 0], [1, 1]]])
    with pytest.raises(TypeError):
        camp.Scenario(paths="not a path")


def test_planning_releases_the_gil():
    scenario = camp.Scenario(**WALLED)
    searching, done = threading.Event(), threading.Event()
    answers = []

    def search():
        searching.set()
        answers.append(camp.plan(scenario, time_limit=1.0, max_nodes=100_000_000))
        done.set()

    worker = threading.Thread(target=search)
    worker.start()
    searching.wait()
    started = time.perf_counter()
    spins = 0
    while not done.is_set():
        spins += 1
    elapsed = time.perf_counter() - started
    worker.join()
    # This thread ran Python all through the search's second. Had the search held the GIL, it
    # could not have run a bytecode from the search's start to its end: `done` would already
    # be set when it got the GIL back, after a handful of spins at most.
    assert answers[0].status == "gave_up" and answers[0].budget == "time"
    assert elapsed >= 0.9
    assert spins > 100_000


def test_threads_plan_at_once_and_get_the_serial_plans(scenarios):
    scenario = camp.Scenario.load(scenarios / "fig6_7.toml")
    serial = [camp.plan(scenario, seed=s).to_json(timing=False) for s in range(4)]
    results = [None] * 4

    def run(s):
        results[s] = camp.plan(scenario, seed=s).to_json(timing=False)

    threads = [threading.Thread(target=run, args=(s,)) for s in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == serial
