"""Chapter 5 from Python: relaxed DP and closed loops identical to `camp hybrid solve` and
`simulate` (the same controller file, the same numbers), the CLI's messages for bad input, and
solving that lets other threads run."""

import csv
import threading
import time

import numpy as np
import pytest

import camp
from camp import hybrid

SOLVE = dict(iterations=30, check_states=50)


@pytest.fixture(scope="module")
def solved():
    return hybrid.solve(**SOLVE)


@pytest.fixture(scope="module")
def controller_file(cli, tmp_path_factory):
    path = tmp_path_factory.mktemp("hybrid") / "controller.json"
    cli.run("hybrid", "solve", "--iterations", "30", "--check-states", "50", "-o", path)
    return path


def test_solve_is_the_clis(cli, solved, controller_file):
    want = cli.json("hybrid", "solve", "--iterations", "30", "--check-states", "50")
    got = {k: v for k, v in solved.items() if k != "controller"}
    assert {k: v for k, v in got.items() if k != "elapsed_s"} == {
        k: v for k, v in want.items() if k != "elapsed_s"
    }
    assert got["health"]["healthy"] and len(got["sizes"]) == 30
    controller = solved["controller"]
    assert controller.to_json() == controller_file.read_text()
    assert controller.iterations == got["shipped_iteration"] and controller.rule == "lookahead"
    other = hybrid.solve(rule="thesis", alpha=3.0, **SOLVE)
    want = cli.json("hybrid", "solve", "--rule", "thesis", "--alpha", "3", "--iterations", "30",
                    "--check-states", "50")
    assert other["relaxation_check"] == want["relaxation_check"] and other["sizes"] == want["sizes"]


@pytest.mark.parametrize(
    "args, kwargs",
    [
        ([], {}),
        (["--impulse", "40:5"], dict(impulse=[(40, 5)])),
        (["--impulse", "30:2", "--impulse", "50:-1"], dict(impulse=["30:2", (50.0, -1.0)])),
        (["--stand-noise-std", "2", "--duration", "30", "--seed", "3"],
         dict(stand_noise_std=2.0, duration=30.0, seed=3)),
        (["--rule", "sequence", "--x0", "1,0,0,2", "--substeps", "5"],
         dict(rule="sequence", x0=[1, 0, 0, 2], substeps=5)),
    ],
)
def test_simulations_are_the_clis(cli, solved, controller_file, args, kwargs):
    want = cli.json("hybrid", "simulate", "--controller", controller_file, *args)
    assert hybrid.simulate(solved["controller"], **kwargs) == want
    assert hybrid.simulate(str(controller_file), **kwargs) == want


def test_controllers_load_decide_and_sample(solved, controller_file, tmp_path):
    loaded = hybrid.Controller.load(controller_file)
    assert loaded.to_json() == solved["controller"].to_json()
    mode, u = loaded.decide(-5.0, buffer=0.0)
    assert mode == "drive" and u > 0, "far behind with an empty buffer: catch up"
    assert loaded.decide(0.0, buffer=8.0)[0] == "stand", "a full buffer: stand and send"
    assert loaded.value(1.0) > 0
    path = tmp_path / "c.json"
    loaded.with_rule("thesis").save(path)
    assert hybrid.Controller.load(path).rule == "thesis"
    run = hybrid.simulate(loaded, duration=10.0, substeps=2, samples=True)
    s = run["samples"]
    assert len(s["time_s"]) == 10 * 10 * 2 + 1 and s["stand"].dtype == bool
    assert np.max(np.abs(s["delta_m"])) == pytest.approx(run["max_abs_delta_m"])


def test_spreads_are_the_clis(cli, tmp_path):
    out = tmp_path / "spread.csv"
    args = ["--from", "28", "--to", "30", "--tolerances", "1e-9,1e-6", "--alpha", "3"]
    want = cli.json("hybrid", "spread", *args)
    cli.run("hybrid", "spread", *args, "-o", out)
    got = hybrid.spread(from_=28, to=30, tolerances=[1e-9, 1e-6], alpha=3.0)
    assert got["summary"] == want
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert len(got["rows"]) == len(rows) == 2 * 3 * 3
    for mine, theirs in zip(got["rows"], rows):
        assert mine["rule"] == theirs["rule"] and mine["iteration"] == int(theirs["iteration"])
        assert mine["healthy"] == (theirs["healthy"] == "true")
        assert mine["discounted_cost"] == float(theirs["discounted_cost"])
    with pytest.raises(camp.InputError, match="from_ must not exceed to, got 31 and 30"):
        hybrid.spread(from_=31, to=30)


def test_bad_input_is_refused_with_the_clis_messages(cli, tmp_path):
    with pytest.raises(camp.InputError) as e:
        hybrid.solve(inflow=5.0)
    assert str(e.value) == (
        "inflow must lie strictly between drive_throughput and stand_throughput "
        "(U_bar < R_in < U_hat), got 1 < 5 < 3"
    )
    assert "(U_bar < R_in < U_hat), got 1 < 5 < 3" in cli.run("hybrid", "solve", "--inflow", "5", check=False).stderr
    with pytest.raises(camp.InputError, match=r"eta: expected a number in \(0, 1\), got 1"):
        hybrid.solve(eta=1.0)
    with pytest.raises(camp.InputError, match=r"q needs 5 weights \(Delta, v, Delta_I, z, 1\), got 4"):
        hybrid.solve(q=[1, 0, 1, 5])
    with pytest.raises(camp.CampError, match="no iteration gave a controller"):
        hybrid.solve(iterations=2)
    with pytest.raises(camp.InputError, match="impulse: expected TIME:DATA, got '40'"):
        hybrid.simulate(tmp_path / "missing.json", impulse=["40"])
    with pytest.raises(camp.InputError, match="missing.json: cannot read"):
        hybrid.simulate(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    with pytest.raises(camp.InputError, match="bad.json: not a camp controller"):
        hybrid.Controller.load(bad)


def test_solving_lets_other_threads_run():
    done = threading.Event()
    counted = []

    def count():
        n = 0
        while not done.is_set():
            n += 1
            time.sleep(0.001)
        counted.append(n)

    counter = threading.Thread(target=count)
    counter.start()
    started = time.perf_counter()
    hybrid.solve(iterations=40, check_states=10)
    spent = time.perf_counter() - started
    done.set()
    counter.join()
    # The counter sleeps 1 ms a turn: it ran through most of the solve.
    assert counted[0] > 0.3 * spent / 0.001, (counted, spent)


def test_the_module_examples_run():
    import doctest

    from camp import hybrid as module

    assert doctest.testmod(module).failed == 0
