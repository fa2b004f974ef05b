"""Chapter 3 from Python: thresholds, curves (simulated with the same seed), trajectories and
densities identical to the CLI's, and its messages for bad input."""

import csv
import math

import numpy as np
import pytest

import camp
from camp import stopping


def read_csv(text):
    rows = list(csv.DictReader(text.splitlines()))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def cli_args(**flags):
    args = []
    for k, v in flags.items():
        v = ",".join(map(str, v)) if isinstance(v, (list, tuple)) else str(v)
        args += [f"--{k.replace('_', '-')}", v]
    return args


@pytest.mark.parametrize(
    "flags",
    [
        dict(case="1A"),
        dict(case="1B", m=2.0, omega_db=3.0),
        dict(case="1A", utility="throughput", ber_scale=2.0, omega_db=3.0, delta_max="4lambda"),
        dict(case="1A", delta="lambda/4", v_ref=0.5, delta_max=0.4, frequency_hz=5e9),
    ],
)
def test_thresholds_are_the_clis(cli, flags):
    want = cli.json("stopping", "thresholds", *cli_args(**flags))
    case = flags.pop("case")
    got = stopping.thresholds(case, **flags)
    assert got == want
    assert got["thresholds_db"][-1] is None  # gamma_bar(N_max) is infinite
    finite = got["thresholds_db"][:-1]
    assert finite == sorted(finite), "the more samples left, the pickier"


@pytest.mark.parametrize(
    "flags",
    [
        dict(trials=4, samples=800, warmup=50),
        dict(
            trials=3, samples=700, warmup=20, cases=["1A", "2B"], bounds=["lambda", 0.2],
            omegas_db=[0.0, 5.0], m=1.5, seed=9,
        ),
        dict(trials=0, cases="0,1B", dense_analysis="exact", dense_field="markov", delta_max="2lambda"),
        dict(trials=2, samples=600, warmup=10, cases="1A,2A", utility="throughput", packet_rate=64,
             packet_bytes=21, omega_db=10.0, delta="lambda/3"),
    ],
)
def test_curves_are_the_clis_simulations_included(cli, flags):
    want = cli.json("stopping", "curve", *cli_args(**flags))
    got = stopping.curve(**flags)
    assert got == want
    uninformed = [r for r in got["rows"] if r["case"] == "0"]
    for r in uninformed:
        if got["utility"] == "capacity" and len(set(r["omega_db"] for r in got["rows"])) == 1:
            assert r["analytic"] == pytest.approx(1.0)  # normalised to driving


def test_trajectories_and_densities_are_the_clis(cli):
    want = read_csv(cli.run("stopping", "simulate", "--case", "2B", "--duration", "2", "--seed", "4").stdout)
    got = stopping.simulate("2B", duration=2.0, seed=4)
    assert got["stand"].dtype == bool
    for k in want:
        np.testing.assert_array_equal(got[k], want[k], err_msg=k)
    assert (np.abs(got["delta_m"]) <= 299_792_458.0 / 2.4e9 + 1e-12).all()
    table = read_csv(cli.run("stopping", "pdf", "--points", "7", "--cases", "0,1A,2A").stdout)
    for case in ("0", "1A", "2A"):
        np.testing.assert_array_equal(stopping.pdf(table["snr"], case=case), table[f"pdf_case_{case}"])
    rayleigh = stopping.pdf(np.array([0.5, 2.0]), case="0")
    np.testing.assert_allclose(rayleigh, np.exp(-np.array([0.5, 2.0])), rtol=1e-12)
    assert isinstance(stopping.pdf(1.0, case="1A"), float)


def tail(message):
    """What a library message says after naming the flag or argument."""
    return message.split(" is invalid: ")[1].strip()


def test_bad_input_is_refused_with_the_clis_messages(cli):
    with pytest.raises(camp.InputError) as e:
        stopping.thresholds(v_ref=200)
    assert str(e.value) == "v_ref: expected a number in (0, 100], got 200"
    assert "expected a number in (0, 100], got 200" in cli.run(
        "stopping", "thresholds", "--v-ref", "200", check=False).stderr
    with pytest.raises(camp.InputError) as e:
        stopping.thresholds("1B", delta_max="40lambda")
    said = cli.run("stopping", "thresholds", "--case", "1B", "--delta-max", "40lambda", check=False).stderr
    assert str(e.value).startswith("delta_max = 4.99") and tail(str(e.value)) == tail(said)
    with pytest.raises(camp.InputError) as e:
        stopping.curve(trials=4, samples=100)
    said = cli.run("stopping", "curve", "--trials", "4", "--samples", "100", check=False).stderr
    assert str(e.value).startswith("samples = 100 is invalid") and tail(str(e.value)) == tail(said)
    with pytest.raises(camp.InputError, match="trials = 1 is invalid: at least 2 paths"):
        stopping.curve(trials=1, samples=900)
    with pytest.raises(camp.InputError, match=r"3\.010e11 samples' work, more than 6e8"):
        stopping.curve(trials=100_000, samples=10_000)
    with pytest.raises(camp.InputError, match="case 2A has no thresholds; use 1A or 1B"):
        stopping.thresholds("2A")
    with pytest.raises(camp.InputError, match="`3C` is not a case"):
        stopping.curve(cases="0,3C")
    with pytest.raises(camp.InputError, match="packet_bytes sets the throughput utility's packets"):
        stopping.thresholds(packet_bytes=30)
    with pytest.raises(camp.InputError, match="bounds and delta_max both"):
        stopping.curve(bounds=[0.1], delta_max=0.2, trials=0)
    with pytest.raises(camp.InputError, match="needs 2.000e8 samples, more than 2e6"):
        stopping.simulate(duration=1e4, delta=1e-5, delta_max=1e-3)
    with pytest.raises(camp.InputError, match=r"delta_max must be a length in \(0, 1000\] m, got -1 m"):
        stopping.thresholds(delta_max=-1)


def test_the_module_examples_run():
    import doctest

    from camp import stopping as module

    assert doctest.testmod(module).failed == 0
