"""Time-triggered stopping with a tracking loop (chapter 4).

For robots with slow channel sensors: drive for ``tau_d``, stop, measure the SNR and stand for
a time that depends on it; a PI loop biases the channel estimate to keep the robot near its
reference.

- :func:`policy`: the stop-length policies against driving (Figs 4.2, 4.3), as ``camp timed
  policy --json``.
- :func:`table`: Table 4.1, the loop's trade-off between position error and throughput, as
  ``camp timed table --json``.
- :func:`step`: a step response (Figs 4.11, 4.13), the columns of ``camp timed step``.

Arguments are the CLI's flags in snake_case, with its defaults and units.

>>> from camp import timed
>>> p = timed.policy(omega_db=10.0, utility="throughput")
>>> p["optimal"] >= p["threshold"] > p["driving"]
True
"""

from camp._camp import timed as _native

policy = _native.policy
table = _native.table
step = _native.step

__all__ = ["policy", "step", "table"]
