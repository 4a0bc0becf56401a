"""Old names of the timing modules, kept for call sites that still import them from here.

``plan`` is :func:`facs_engine.plan.plan_timeline` (it now returns a :class:`~facs_engine.plan.Plan`,
frame 0 the start state), ``Scheduler`` is :class:`facs_engine.posing.FramePoser`.
"""

from .plan import Plan, State
from .plan import plan_timeline as plan
from .posing import ClampReport, canonical
from .posing import FramePoser as Scheduler

__all__ = ["ClampReport", "Plan", "Scheduler", "State", "canonical", "plan"]
