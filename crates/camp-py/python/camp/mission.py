"""The layered stack end to end: the office patrol of Fig 1.5 (``camp demo``).

A mission planner picks the robots' routes, the coordination layer turns them into reference
trajectories that keep the team connected among the walls, and the robot that talks to the
base station tracks its reference with a fading controller (chapters 3-5) that stops where the
signal is strong. :func:`run` measures each controller beside the constant-speed nominal.
"""

from camp._camp import mission as _native

run = _native.run

__all__ = ["run"]
