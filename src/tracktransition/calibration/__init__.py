"""Calibration from measured rail deflections (§3.4): subgrade bedding modulus per seat.

Pipeline: design + measured deflection per seat --calibrate--> CalibrationResult
--calibrated_design--> design with ``subgrade`` components, which every other stage
accepts.
"""

from .apply import calibrated_design
from .forward import MovingLoadDeflection, moving_load_deflection
from .identify import (
    DEFAULT_BOUNDS,
    DEFAULT_REGULARIZATION,
    CalibrationError,
    CalibrationResult,
    calibrate,
    hanging_suspected,
)
from .schemes import METHODS

__all__ = [
    "calibrate",
    "calibrated_design",
    "CalibrationResult",
    "CalibrationError",
    "hanging_suspected",
    "moving_load_deflection",
    "MovingLoadDeflection",
    "METHODS",
    "DEFAULT_BOUNDS",
    "DEFAULT_REGULARIZATION",
]
