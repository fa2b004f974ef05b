"""The radio layer of chapter 2: what a robot's radio sees.

Everything the motion planners of chapters 3-5 optimise is an expectation over the radio
channel; this module is that channel, on numpy arrays:

- :class:`Nakagami`: the SNR under Nakagami-m fading (2.5)-(2.7), Rayleigh being ``m = 1``:
  ``pdf``, ``cdf``, ``sf``, ``quantile``, seeded ``sample`` and the moment ``fit``;
  :func:`moment_m`, the raw estimate of ``m``.
- :func:`power_correlation` (2.8) and :func:`exponential_correlation`.
- :func:`field`: a static fading field drawn from a seed, sampled along a path or in the plane.
- :func:`simulate`: a simulated RSS trace, as ``camp radio field`` writes it.
- :func:`fit`: a trace fitted as in Table 3.3, the dict of ``camp radio fit --json``.
- :func:`link_budget`: mean path loss, RSS and SNR at distances.

SNR is linear everywhere; decibels appear in names (``omega_db``, ``rss_dbm``). Lengths are
metres, or text in wavelengths of the carrier (``"2lambda"``, ``"lambda/12"``), as on the CLI.

>>> import numpy as np
>>> from camp.radio import Nakagami
>>> rayleigh = Nakagami(m=1.0, omega_db=0.0)
>>> bool(np.isclose(rayleigh.cdf(1.0), 1 - np.exp(-1.0)))
True
"""

from camp._camp import radio as _native

Nakagami = _native.Nakagami
moment_m = _native.moment_m
power_correlation = _native.power_correlation
exponential_correlation = _native.exponential_correlation
field = _native.field
simulate = _native.simulate
fit = _native.fit
link_budget = _native.link_budget

__all__ = [
    "Nakagami",
    "exponential_correlation",
    "field",
    "fit",
    "link_budget",
    "moment_m",
    "power_correlation",
    "simulate",
]
