"""The long-term loop of Modules I-IV (§6.2.1): settlement, gaps and track quality
under traffic."""

from .loop import (  # noqa: F401
    Checkpoint,
    CheckpointError,
    CheckpointStore,
    LongTermOptions,
    LongTermResult,
    run_longterm,
)
