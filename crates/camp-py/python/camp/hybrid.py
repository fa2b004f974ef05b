"""State-triggered stopping by hybrid optimal control and relaxed dynamic programming
(chapter 5).

A robot with a data buffer chooses from its state ``(Delta, v, Delta_I, z)`` whether to stand
and transmit or to drive and catch up. Relaxed DP (Algorithm 5.1) leaves a lookup table of
matrices, the :class:`Controller`.

- :func:`solve`: relaxed DP to a shipped, checked controller, as ``camp hybrid solve --json``
  (plus the controller itself).
- :func:`simulate`: a controller's closed loop with impulses and noise (Figs 5.4-5.6), as
  ``camp hybrid simulate --json``.
- :func:`spread`: how the closed loop varies with the iteration and the pruning tolerance, as
  ``camp hybrid spread --json`` (and its ``-o`` rows).

Arguments are the CLI's flags in snake_case, with its defaults and units (``--from`` is
``from_``: ``from`` is Python's).

>>> from camp import hybrid
>>> solved = hybrid.solve(iterations=30, check_states=50)
>>> run = hybrid.simulate(solved["controller"], impulse=[(40, 5)])
>>> run["cycles"] > 0
True
"""

from camp._camp import hybrid as _native

Controller = _native.Controller
solve = _native.solve
simulate = _native.simulate
spread = _native.spread

__all__ = ["Controller", "simulate", "solve", "spread"]
