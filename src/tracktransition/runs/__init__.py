"""The built-in run kinds, one module each, loaded into
:data:`~tracktransition.runkind.RUN_KINDS` through their entry points as plug-ins are
(:data:`~tracktransition.runkind.BUILT_IN_RUN_KINDS`; the contract is
:mod:`tracktransition.runkind`). A new built-in kind is a module here and a line in that
table and in ``pyproject.toml``.

The names below are imported on first use (``tracktransition.runs.Static``), so that a
command imports its own kind and not the others.
"""

from importlib import import_module
from typing import TYPE_CHECKING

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
_PUBLIC = {name: module for module, names in _MODULES.items() for name in names}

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


def __getattr__(name: str):
    if name in _PUBLIC:
        value = getattr(import_module(f".{_PUBLIC[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_PUBLIC))
