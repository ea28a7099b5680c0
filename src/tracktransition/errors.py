"""The library's errors and warnings, under one base each.

Every error the library raises on purpose derives from :class:`TrackTransitionError`,
so that ``except TrackTransitionError`` catches the tool's errors and nothing else:

- :class:`InputError`: invalid input; the message names the field and the problem
  (study files, train-run options, layouts, maintenance policies, measurements and
  calibrations have their own subclasses);
- :class:`NumericalError`: a computation that failed (no static equilibrium, a
  diverged train run, a result that is not physical);
- the checkpoint and registry errors (:class:`~tracktransition.longterm.CheckpointError`,
  :class:`~tracktransition.registry.RegistryError`).

Each keeps the built-in base it had (``ValueError``, ``RuntimeError``, ``KeyError``),
so that code catching those goes on working. Warnings derive from
:class:`TrackTransitionWarning`.
"""

from __future__ import annotations

__all__ = ["TrackTransitionError", "InputError", "NumericalError", "TrackTransitionWarning"]


class TrackTransitionError(Exception):
    """Base of every error the library raises on purpose."""


class InputError(TrackTransitionError, ValueError):
    """Invalid input; the message names each offending field."""


class NumericalError(TrackTransitionError, RuntimeError):
    """A computation that failed; the message says why and where."""


class TrackTransitionWarning(UserWarning):
    """Base of the library's warnings (an unusual value, a coarse resolution, ...)."""
