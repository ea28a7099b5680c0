"""tracktransition: design and assess railway track transitions.

``import tracktransition as tt`` gives the entry points of :mod:`tracktransition.api`
(``tt.static_analysis``, ``tt.train_run``, ``tt.long_term``, ``tt.study``,
``tt.calibrate``, ...) and the input types a notebook needs; they are imported on
first use, so that importing the package stays quick.
"""

# first: a Ctrl-C while the command line imports is held for cli.main to answer
from . import _startup  # noqa: F401
from ._lazy import lazy_names as _lazy_names
from ._version import __version__
from .registry import held_changes, load_plugins

# the built-in section, component and settlement-law types register themselves; the
# design schema that lists them is built once, after the last
with held_changes():
    from .settlement import li_selig as _li_selig  # noqa: F401
    from .settlement import varandas as _varandas  # noqa: F401
    from .track import bridge as _bridge  # noqa: F401
    from .track import components as _components  # noqa: F401
    from .track import sections as _sections  # noqa: F401

# then the plug-ins of installed packages (their entry points, tracktransition.*)
load_plugins()

#: The modules of the public names.
_MODULES = {
    "api": (
        "designs", "vehicles", "load_design", "load_vehicle", "static_analysis", "train_run",
        "long_term", "lifecycle", "maintenance_policy", "settlement_curves", "study",
        "reproduce", "calibrate", "design_pads",
        "pad_deflection_curves", "rail_irregularity", "StaticAnalysis", "TrainRun", "LongTerm",
        "Study", "Calibration", "Lifecycle", "optimise", "sensitivity", "uncertainty",
        "Optimisation", "Sensitivity", "Uncertainty", "fit_law", "SettlementFit",
        "assimilate", "read_surveys", "AssimilationRun", "line", "LineRun",
    ),
    "assimilation": ("Prior", "Settings"),
    "studies.search": ("OUTPUTS",),
    "longterm.maintenance": ("MaintenancePolicy",),
    "model.design": (
        "Design", "Rail", "Pad", "Sleeper", "Ballast", "Subgrade", "SlabSupport",
        "SpringSupport", "Fastening", "Section", "Component", "SECTIONS", "COMPONENTS",
        "SETTLEMENT_LAWS",
    ),
    "model.vehicle": ("Vehicle",),
    "registry": ("scoped_registrations",),
    "track.sections": ("BallastedSection", "BallastlessSection", "SpringSection"),
    "track.components": (
        "AuxiliaryRail", "BoundLayer", "UnderSleeperPad", "GluedBallast", "UnderBallastMat",
        "SubgradeSupport", "PrescribedGap", "GradedSubgrade", "GradedPads", "SeatScatter",
    ),
    "settlement": ("SettlementLaw", "VarandasLaw"),
    "dynamics.setup": ("PassOptions",),
    "geometry.defects": ("RailDip", "WheelFlat"),
    "longterm.loop": ("LongTermOptions",),
    "errors": ("TrackTransitionError", "InputError", "NumericalError", "TrackTransitionWarning"),
    "evaluation.summaries": (
        "PassSummary", "StaticSummary", "LongTermSummary", "MinimumLengthSummary",
        "CalibrationSummary",
    ),
}  # fmt: skip

__all__ = ["__version__", *(n for names in _MODULES.values() for n in names)]  # noqa: PLE0604

__getattr__, __dir__ = _lazy_names(globals(), _MODULES)
