"""Life-cycle cost (LCC): a long-term run through its maintenance over a service life.

The cost model (:mod:`.costs`) is imported with the package; the life's run
(:mod:`.run`, which needs the long-term loop) on first use
(:func:`~tracktransition._lazy.lazy_names`), so that a train run's fields, which name
the cost model, do not import the loop.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names as _lazy_names
from .costs import CostBreakdown, CostModel, construction_cost, life_cost, load_costs, read_costs

if TYPE_CHECKING:
    from .run import LifecycleOptions, LifecycleResult, run_lifecycle

__all__ = [
    "CostModel",
    "CostBreakdown",
    "load_costs",
    "read_costs",
    "construction_cost",
    "life_cost",
    "LifecycleOptions",
    "LifecycleResult",
    "run_lifecycle",
]

__getattr__, __dir__ = _lazy_names(
    globals(), {"run": ("LifecycleOptions", "LifecycleResult", "run_lifecycle")}
)
