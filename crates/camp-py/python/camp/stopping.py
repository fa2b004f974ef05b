"""Channel-triggered stopping under a hard tracking bound (chapter 3).

A robot samples the SNR every ``delta`` metres and may lag or lead its reference by at most
``Delta_max``; it stops where the SNR beats the threshold for the samples it has left. The
five cases of Table 3.1 (``'0'``, ``'1A'``, ``'1B'``, ``'2A'``, ``'2B'``) differ in what the
robot knows of the channel.

- :func:`thresholds`: the stop thresholds of cases 1A and 1B, as ``camp stopping thresholds
  --json``.
- :func:`curve`: each case's expected utility against the bound or the mean SNR, analysed and
  simulated, as ``camp stopping curve --json``.
- :func:`simulate`: one trajectory (Fig 3.9), the columns of ``camp stopping simulate``.
- :func:`pdf`: the density of the SNR a case experiences (Figs 3.7, 3.8).

Arguments are the CLI's flags in snake_case, with its defaults and units; lengths are metres or
text in wavelengths (``delta_max="4lambda"``).

>>> from camp import stopping
>>> t = stopping.thresholds("1A", delta_max="lambda")
>>> t["n_max"], len(t["thresholds_db"])
(5, 5)
"""

from camp._camp import stopping as _native

thresholds = _native.thresholds
curve = _native.curve
simulate = _native.simulate
pdf = _native.pdf

__all__ = ["curve", "pdf", "simulate", "thresholds"]
