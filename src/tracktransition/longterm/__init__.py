"""The long-term loop of Modules I-IV (§6.2.1): settlement, gaps and track quality
under traffic.

The loop's names are imported on first use (:func:`~tracktransition._lazy.lazy_names`):
a module that needs only the traffic mix or the maintenance policy (a train run's
fields) does not import the loop.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names as _lazy_names

if TYPE_CHECKING:
    from .loop import (
        Checkpoint,
        CheckpointError,
        CheckpointStore,
        LongTermOptions,
        LongTermResult,
        run_longterm,
    )

_MODULES = {
    "loop": (
        "Checkpoint",
        "CheckpointError",
        "CheckpointStore",
        "LongTermOptions",
        "LongTermResult",
        "run_longterm",
    ),
}

__all__ = [
    "Checkpoint",
    "CheckpointError",
    "CheckpointStore",
    "LongTermOptions",
    "LongTermResult",
    "run_longterm",
]

__getattr__, __dir__ = _lazy_names(globals(), _MODULES)
