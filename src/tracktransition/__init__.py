"""tracktransition: design and assess railway track transitions.

``import tracktransition as tt`` gives the entry points of :mod:`tracktransition.api`
(``tt.static_analysis``, ``tt.train_run``, ``tt.long_term``, ``tt.study``,
``tt.calibrate``, ...) and the input types a notebook needs; they are imported on
first use, so that importing the package stays quick.
"""

from ._version import __version__

# the built-in section, component and settlement-law types register themselves
from .track import components as _components, sections as _sections  # noqa: F401,E402
from .settlement import varandas as _varandas  # noqa: F401,E402

#: Public names and the module each comes from.
_PUBLIC = {
    **{n: "api" for n in (
        "designs", "vehicles", "load_design", "load_vehicle", "static_analysis", "train_run",
        "long_term", "settlement_curves", "study", "calibrate", "design_pads",
        "pad_deflection_curves", "StaticAnalysis", "TrainRun", "LongTerm", "Study",
        "Calibration")},
    **{n: "model.design" for n in ("Design", "Rail", "Pad", "Sleeper", "Ballast", "Subgrade",
                                   "SlabSupport", "SpringSupport", "Fastening", "SECTIONS",
                                   "COMPONENTS", "SETTLEMENT_LAWS", "Section", "Component")},
    "Vehicle": "model.vehicle",
    **{n: "track.sections" for n in ("BallastedSection", "BallastlessSection", "SpringSection")},
    **{n: "track.components" for n in ("AuxiliaryRail", "BoundLayer", "UnderSleeperPad",
                                       "GluedBallast", "UnderBallastMat", "SubgradeSupport",
                                       "PrescribedGap")},
    **{n: "settlement" for n in ("SettlementLaw", "VarandasLaw")},
    "PassOptions": "dynamics.setup",
    "LongTermOptions": "longterm.loop",
    "InputError": "errors",
    **{n: "evaluation.summaries" for n in ("PassSummary", "StaticSummary", "LongTermSummary",
                                           "MinimumLengthSummary", "CalibrationSummary")},
}

__all__ = ["__version__", *_PUBLIC]


def __getattr__(name: str):
    if name in _PUBLIC:
        from importlib import import_module

        value = getattr(import_module(f".{_PUBLIC[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'tracktransition' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_PUBLIC))
