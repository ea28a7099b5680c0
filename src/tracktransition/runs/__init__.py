"""The built-in run kinds, one module each, loaded into
:data:`~tracktransition.runkind.RUN_KINDS` through their entry points as plug-ins are
(:data:`~tracktransition.runkind.BUILT_IN_RUN_KINDS`; the contract is
:mod:`tracktransition.runkind`). A new built-in kind is a module here and a line in that
table and in ``pyproject.toml``.

The names below are imported on first use (``tracktransition.runs.Static``), so that a
command imports its own kind and not the others.
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_names as _lazy_names

if TYPE_CHECKING:
    from .lifecycle import Lifecycle, LifecycleKind, LifecycleSpec
    from .longterm import LongTerm, LongTermKind, LongTermSpec
    from .minimum_length import MinimumLengthKind, MinimumLengthRun, MinimumLengthSpec
    from .optimise import Optimisation, OptimisationFile, OptimiseKind
    from .receptance import RailReceptance, ReceptanceKind, ReceptanceSpec
    from .sensitivity import Sensitivity, SensitivityFile, SensitivityKind
    from .static import Static, StaticAnalysis, StaticSpec
    from .train_run import TrainRun, TrainRunKind, TrainRunSpec
    from .uncertainty import Uncertainty, UncertaintyFile, UncertaintyKind

#: The module of each public name.
_MODULES = {
    "lifecycle": ("Lifecycle", "LifecycleKind", "LifecycleSpec"),
    "longterm": ("LongTerm", "LongTermKind", "LongTermSpec"),
    "minimum_length": ("MinimumLengthKind", "MinimumLengthRun", "MinimumLengthSpec"),
    "optimise": ("Optimisation", "OptimisationFile", "OptimiseKind"),
    "receptance": ("RailReceptance", "ReceptanceKind", "ReceptanceSpec"),
    "sensitivity": ("Sensitivity", "SensitivityFile", "SensitivityKind"),
    "static": ("Static", "StaticAnalysis", "StaticSpec"),
    "train_run": ("TrainRun", "TrainRunKind", "TrainRunSpec"),
    "uncertainty": ("Uncertainty", "UncertaintyFile", "UncertaintyKind"),
}

__all__ = [
    "Static",
    "StaticSpec",
    "StaticAnalysis",
    "TrainRunKind",
    "TrainRunSpec",
    "TrainRun",
    "ReceptanceKind",
    "ReceptanceSpec",
    "RailReceptance",
    "LongTermKind",
    "LongTermSpec",
    "LongTerm",
    "LifecycleKind",
    "LifecycleSpec",
    "Lifecycle",
    "MinimumLengthKind",
    "MinimumLengthSpec",
    "MinimumLengthRun",
    "OptimiseKind",
    "OptimisationFile",
    "Optimisation",
    "SensitivityKind",
    "SensitivityFile",
    "Sensitivity",
    "UncertaintyKind",
    "UncertaintyFile",
    "Uncertainty",
]


__getattr__, __dir__ = _lazy_names(globals(), _MODULES)
