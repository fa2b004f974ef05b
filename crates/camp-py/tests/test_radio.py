"""Chapter 2 from Python: Nakagami statistics in closed form, fields and traces identical to
`camp radio field`'s for the same seed, fits identical to `camp radio fit --json`, and the CLI's
messages for bad input."""

import csv
import math

import numpy as np
import pytest

import camp
from camp import radio

LAMBDA = 299_792_458.0 / 2.4e9


def read_trace(path):
    """A trace CSV as float arrays, an empty cell as NaN (parsed exactly, as Rust parses)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {
        k: np.array([float(r[k]) if r[k] != "" else math.nan for r in rows])
        for k in rows[0]
    }


def test_rayleigh_is_the_exponential_distribution():
    d = radio.Nakagami(m=1.0, omega_db=3.0)
    omega = 10 ** 0.3
    assert d.omega == pytest.approx(omega) and d.omega_db == pytest.approx(3.0)
    z = np.array([1e-6, 0.01, 0.3, 1.0, 2.5, 10.0])
    np.testing.assert_allclose(d.cdf(z), -np.expm1(-z / omega), rtol=1e-12)
    np.testing.assert_allclose(d.sf(z), np.exp(-z / omega), rtol=1e-12)
    np.testing.assert_allclose(d.pdf(z), np.exp(-z / omega) / omega, rtol=1e-12)
    assert isinstance(d.cdf(1.0), float)
    assert d.cdf(np.ones((2, 3))).shape == (2, 3)


@pytest.mark.parametrize("m", [0.5, 1.0, 1.53, 3.0, 100.0])
def test_quantiles_invert_the_cdf(m):
    d = radio.Nakagami(m=m, omega_db=-2.0)
    p = np.array([1e-9, 1e-3, 0.1, 0.5, 0.9, 0.999])
    np.testing.assert_allclose(d.cdf(d.quantile(p)), p, rtol=1e-9)
    q = np.array([1e-12, 1e-6, 0.01])
    np.testing.assert_allclose(d.sf(d.upper_quantile(q)), q, rtol=1e-9)
    assert math.isnan(d.quantile(1.5))


def test_samples_are_seeded_and_fit_back():
    d = radio.Nakagami(m=1.5, omega_db=-1.0)
    a, b = d.sample(50_000, seed=7), d.sample(50_000, seed=7)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, d.sample(50_000, seed=8))
    fitted = radio.Nakagami.fit(a)
    assert fitted.m == pytest.approx(1.5, rel=0.05)
    assert fitted.omega == pytest.approx(d.omega, rel=0.02)
    assert radio.moment_m(a) == pytest.approx(fitted.m)
    with pytest.raises(camp.InputError, match="samples = -1 is invalid"):
        radio.Nakagami.fit([1.0, -1.0, 2.0])


def test_bad_fading_is_refused_with_the_clis_range(cli):
    with pytest.raises(camp.InputError) as e:
        radio.Nakagami(m=0.3)
    assert str(e.value) == "m: expected a number in [0.5, 100], got 0.3"
    said = cli.run("radio", "field", "--m", "0.3", check=False).stderr
    assert "expected a number in [0.5, 100], got 0.3" in said
    with pytest.raises(camp.InputError, match=r"omega_db: expected a number in \[-300, 300\]"):
        radio.Nakagami(omega_db=400)
    assert issubclass(camp.InputError, ValueError)


def test_power_correlation_of_the_thesis_spacings():
    rho = radio.power_correlation(np.array([LAMBDA / 12, LAMBDA / 4, 0.3827 * LAMBDA]))
    assert rho[0] == pytest.approx(0.87, abs=0.005)
    assert rho[1] == pytest.approx(0.22, abs=0.005)
    assert rho[2] < 1e-7
    assert radio.power_correlation(1.0 / 12, wavelength=1.0) == pytest.approx(rho[0])
    assert radio.exponential_correlation(0.5, 3) == pytest.approx(0.125)
    with pytest.raises(camp.InputError, match="give one"):
        radio.power_correlation(0.1, frequency_hz=2.4e9, wavelength=0.125)


def test_the_field_along_a_path_is_the_one_camp_radio_field_records(cli, tmp_path):
    flags = ["--kind", "nakagami", "--m", "2", "--seed", "5", "--length", "3"]
    out = tmp_path / "t.csv"
    cli.run("radio", "field", *flags, "-o", out)
    trace = read_trace(out)
    # The CSV rounds positions to a micrometre: sample where the CLI did.
    positions = np.arange(len(trace["position_m"])) * ((1.0 / 12.0) * LAMBDA)
    np.testing.assert_allclose(positions, trace["position_m"], rtol=0, atol=6e-7)
    snr = radio.field(positions, kind="nakagami", m=2.0, seed=5)
    np.testing.assert_allclose(-96 + 10 * np.log10(snr), trace["rss_dbm"], rtol=0, atol=6e-7)
    again = radio.field(positions.reshape(1, -1), kind="nakagami", m=2.0, seed=5)
    assert again.shape == (1, len(snr))
    np.testing.assert_array_equal(again[0], snr)


def test_a_simulated_trace_is_camp_radio_fields(cli, tmp_path):
    flags = dict(
        kind="iid", m=1.5, omega_db=12.0, length=4.0, spacing="lambda/12", seed=3,
        path_loss=True, path_loss_exponent=2.5, shadowing_db=3.0, stops=2, stop_samples=30,
        measurement_noise_db=0.5, detection_threshold_dbm=-85.0,
    )
    args = []
    for k, v in flags.items():
        args += [f"--{k.replace('_', '-')}"] + ([] if v is True else [str(v)])
    out = tmp_path / "t.csv"
    cli.run("radio", "field", *args, "-o", out)
    want = read_trace(out)
    got = radio.simulate(**flags)
    assert got["moving"].dtype == bool and not got["moving"].all()
    assert np.isnan(got["rss_dbm"]).any(), "some packets are lost"
    for k in ("position_m", "time_s", "moving", "rss_dbm"):
        np.testing.assert_allclose(got[k], want[k], rtol=0, atol=6e-7, err_msg=k)


def test_fits_from_arrays_are_camp_radio_fits(cli, tmp_path):
    out = tmp_path / "t.csv"
    cli.run(
        "radio", "field", "--kind", "iid", "--m", "1.5", "--path-loss", "--stops", "2",
        "--stop-samples", "300", "--measurement-noise-db", "0.5", "--length", "30",
        "--detection-threshold-dbm", "-105", "-o", out,
    )
    want = cli.json("radio", "fit", out, "--window", "2lambda")
    t = read_trace(out)
    with pytest.warns(UserWarning, match="the trace: the moving-average window holds"):
        got = radio.fit(t["rss_dbm"], t["position_m"], t["time_s"], t["moving"], window="2lambda")
    assert got == want
    assert got["lost_packets"] > 0 and len(got["stops"]) == 2
    # A time-stamped log without positions, driven at the trace's 0.125 m/s.
    want = cli.json("radio", "fit", out, "--speed", "0.125", "--window", "4")
    by_time = radio.fit(t["rss_dbm"], time_s=t["time_s"], moving=t["moving"], speed=0.125, window=4.0)
    assert by_time == want


def test_bad_traces_are_refused_with_the_clis_messages(cli, tmp_path):
    out = tmp_path / "t.csv"
    cli.run("radio", "field", "--length", "2", "-o", out)
    t = read_trace(out)
    said = cli.run("radio", "fit", out, "--window", "0.01", check=False).stderr
    with pytest.raises(camp.InputError) as e:
        radio.fit(t["rss_dbm"], t["position_m"], window=0.01)
    assert str(e.value).startswith("window: the trace: a moving-average window of 0.01 m")
    assert str(e.value).split("the trace: ")[1] in said
    with pytest.raises(camp.InputError, match="5 driving samples with an RSS, a fit needs at least 10"):
        radio.fit([-70.0] * 5, [0.0, 1, 2, 3, 4])
    with pytest.raises(camp.InputError, match=r"position_m\[1\] = NaN: expected a finite position"):
        radio.fit([-70.0, -71.0], [0.0, math.nan])
    with pytest.raises(camp.InputError, match=r"moving\[0\] = 2"):
        radio.fit([-70.0], [0.0], moving=[2])
    with pytest.raises(camp.InputError, match="position_m is needed"):
        radio.fit([-70.0])
    with pytest.raises(camp.InputError, match=r"window must be a length in \(0, 1000000\] m, got -1 m"):
        radio.fit([-70.0], [0.0], window=-1)
    assert "--window must be a length in (0, 1000000] m, got -1 m" in cli.run(
        "radio", "fit", out, "--window=-1", check=False
    ).stderr
    with pytest.raises(camp.InputError, match="is not a length"):
        radio.fit([-70.0], [0.0], window="two lambda")


def test_fields_in_the_plane_are_seeded_and_broadcast():
    xs, ys = np.meshgrid(np.linspace(0, 2, 40), np.linspace(0, 1, 30))
    a = radio.field(xs, ys, seed=2, omega_db=0.0)
    assert a.shape == (30, 40) and (a > 0).all()
    np.testing.assert_array_equal(a, radio.field(xs, ys, seed=2, omega_db=0.0))
    assert not np.array_equal(a, radio.field(xs, ys, seed=3, omega_db=0.0))
    row = radio.field(np.linspace(0, 2, 40), 0.5, seed=2)
    assert row.shape == (40,)
    big = radio.field(np.random.default_rng(0).uniform(0, 50, (2, 20_000)), 0.0, kind="sos", omega_db=0.0)
    assert big.mean() == pytest.approx(1.0, rel=0.1)
    with pytest.raises(camp.InputError, match="kind='sos' is Rayleigh fading"):
        radio.field([0.0], kind="sos", m=2.0)
    with pytest.raises(camp.InputError, match="do not broadcast"):
        radio.field(np.zeros(3), np.zeros(4))


def test_link_budget_in_free_space():
    b = radio.link_budget(np.array([0.5, 1.0, 10.0]), path_loss_exponent=2.0)
    assert b["path_loss_db"][1] == pytest.approx(40.05, abs=0.01)
    assert b["path_loss_db"][0] == b["path_loss_db"][1]
    assert b["path_loss_db"][2] - b["path_loss_db"][1] == pytest.approx(20.0)
    np.testing.assert_allclose(b["snr_db"], b["rss_dbm"] + 96.0)


def test_the_module_examples_run():
    import doctest

    from camp import radio as module

    assert doctest.testmod(module).failed == 0
