"""camp: communication-aware motion planning for mobile robots.

Robots that patrol, search or relay data must keep their radio links while they move. This
package is the Python face of the camp toolkit (written in Rust):

- chapter 6, coordination: :class:`Scenario`, :func:`plan` (an RRT with an exact outage
  detector, or the exact cell decomposition that proves infeasibility), :func:`least_outage`
  (the plan with the shortest outages when none is connected), :func:`verify` and
  :class:`TimedPlan`, here at the top level;
- :mod:`camp.radio`, :mod:`camp.stopping`, :mod:`camp.timed` and :mod:`camp.hybrid`: the radio
  channel and chapters 3-5, where a robot stops where the signal is strong;
- :mod:`camp.mission`: the layered stack end to end (the office patrol of ``camp demo``);
- :func:`sweep` (:mod:`camp.sweeps`): grids of parameter sets run in processes or on a Dask
  cluster.

Results carry the field names and units of the CLI's ``--json``; arrays are numpy arrays.
Bad input raises :class:`InputError` with the CLI's message.

>>> import camp
>>> scenario = camp.Scenario(paths=[[[0, 0], [9, 0]], [[0, 2], [9, 2]]])
>>> plan = camp.plan(scenario, seed=1)
>>> plan.status
'solved'
"""

import sys as _sys

from camp import _camp
from camp._camp import CampError, InputError, __version__
from camp._camp import coord as _coord

# The native submodules under their full names, where pickle finds their functions.
for _name in ("coord", "radio", "stopping", "timed", "hybrid", "mission"):
    if hasattr(_camp, _name):
        _sys.modules[f"camp._camp.{_name}"] = getattr(_camp, _name)

Scenario = _coord.Scenario
Plan = _coord.Plan
TimedPlan = _coord.TimedPlan
plan = _coord.plan
least_outage = _coord.least_outage
verify = _coord.verify

from camp.sweeps import run as sweep  # noqa: E402

__all__ = [
    "CampError",
    "InputError",
    "Plan",
    "Scenario",
    "TimedPlan",
    "__version__",
    "least_outage",
    "plan",
    "sweep",
    "verify",
]
