"""Module II: dynamic vehicle-track interaction.

:func:`run_pass` runs one train over a design with an integrator chosen by name from
:data:`INTEGRATORS` (the contract: :mod:`.contract`).
"""

from .contract import INTEGRATORS, Histories, Integrator
from .run import PassResult, run_pass
from .setup import DynamicsError, PassInputError, PassOptions, PassScenario, case_name

__all__ = [
    "INTEGRATORS",
    "Histories",
    "Integrator",
    "PassResult",
    "run_pass",
    "DynamicsError",
    "PassInputError",
    "PassOptions",
    "PassScenario",
    "case_name",
]
