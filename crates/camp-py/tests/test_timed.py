"""Chapter 4 from Python: policies, Table 4.1 and step responses identical to the CLI's for the
same seeds, the threshold policy in closed form, and the CLI's messages for bad input."""

import csv
import math

import numpy as np
import pytest

import camp
from camp import timed


def without_times(result):
    """A policy result without its wall-clock solve times."""
    if "rows" in result:
        return {"rows": [without_times(r) for r in result["rows"]]}
    return {k: v for k, v in result.items() if k != "qcqp_solve_s"}


def test_policies_are_the_clis(cli):
    want = cli.json("timed", "policy", "--omega-db", "10", "--utility", "throughput")
    got = timed.policy(omega_db=10.0, utility="throughput")
    assert without_times(got) == without_times(want)
    assert got["optimal"] >= got["threshold"] * (1 - 1e-4) and got["threshold"] > got["driving"]
    # The threshold policy stands alpha tau_d where the SNR beats Omega ln(alpha), alpha = 4.
    assert got["threshold_snr_db"] == pytest.approx(10 + 10 * math.log10(math.log(4.0)))
    want = cli.json("timed", "policy", "--omegas-db", "0,6", "--tau-d", "3", "--sigma2", "27")
    got = timed.policy(omegas_db=[0.0, 6.0], tau_d=3.0, sigma2=27.0)
    assert without_times(got) == without_times(want) and len(got["rows"]) == 2


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (["--distance", "200"], dict(distance=200.0)),
        (
            ["--distance", "300", "--omegas-db", "0,5", "--poles", "0.9,0.5", "--detection-db", "2",
             "--seed", "3", "--estimator-window", "20"],
            dict(distance=300.0, omegas_db=[0.0, 5.0], poles=[0.9, 0.5], detection_db=2.0, seed=3,
                 estimator_window=20),
        ),
    ],
)
def test_table_4_1_is_the_clis(cli, args, kwargs):
    want = cli.json("timed", "table", *args)
    got = timed.table(**kwargs)
    assert got == want
    assert set(got["open_loop_improvement_percent"]) == {f"{o:g}" for o in kwargs.get("omegas_db", [0, 3, 6, 10])}


def test_step_responses_are_the_clis(cli):
    out = cli.run("timed", "step", "--distance", "60", "--a", "0.5", "--initial-offset-db", "3").stdout
    rows = list(csv.DictReader(out.splitlines()))
    got = timed.step(distance=60.0, a=0.5, initial_offset_db=3.0)
    for k in rows[0]:
        np.testing.assert_array_equal(got[k], [float(r[k]) for r in rows], err_msg=k)
    assert got["delta_m"][0] == -30.0


def test_bad_input_is_refused_with_the_clis_messages(cli):
    with pytest.raises(camp.InputError) as e:
        timed.table(poles=[1.0])
    assert str(e.value) == "poles: expected a number in (0, 1), got 1"
    assert "expected a number in (0, 1), got 1" in cli.run("timed", "table", "--poles", "1", check=False).stderr
    with pytest.raises(camp.InputError) as e:
        timed.table(v_ref=0.3, distance=100.0)
    said = cli.run("timed", "table", "--v-ref", "0.3", "--distance", "100", check=False).stderr
    assert str(e.value) == "v_d = 0.2 is invalid: a driving speed above v_ref = 0.3 m/s"
    assert "--v-d 0.2 is invalid: a driving speed above --v-ref = 0.3 m/s" in said
    with pytest.raises(camp.InputError, match="more than 5e6"):
        timed.table(distance=1e5)
    with pytest.raises(camp.InputError, match=r"tau_d: expected a number in \(0, 10000\], got 0"):
        timed.policy(tau_d=0.0)
    with pytest.raises(camp.InputError, match="omegas_db sweeps the mean SNR instead of omega_db"):
        timed.policy(omega_db=1.0, omegas_db=[2.0])


def test_the_module_examples_run():
    import doctest

    from camp import timed as module

    assert doctest.testmod(module).failed == 0
