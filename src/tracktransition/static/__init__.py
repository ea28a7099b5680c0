"""Module I: static equilibrium, under-sleeper gaps and track stiffness."""

from .equilibrium import StaticState, loaded_equilibrium, self_weight_equilibrium  # noqa: F401
from .newton import StaticConvergenceError, solve_static  # noqa: F401
from .stiffness import StiffnessResult, track_stiffness  # noqa: F401
