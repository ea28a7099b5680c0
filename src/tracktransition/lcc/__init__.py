"""Life-cycle cost (LCC): a long-term run through its maintenance over a service life."""

from .costs import CostBreakdown, CostModel, construction_cost, life_cost, load_costs, read_costs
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
