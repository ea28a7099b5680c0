"""The error every input check raises: its message names the field and the problem."""

from __future__ import annotations

__all__ = ["InputError"]


class InputError(ValueError):
    """Invalid input; the message names each offending field."""
