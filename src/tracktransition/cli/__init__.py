"""Command line: ``tracktransition``. Only this package prints.

The commands parse their options, call the library (:mod:`tracktransition.api`) and
print; one module per command group. :func:`main` turns known errors into a message
and an exit code (2: bad input, 1: a solver that failed), without a traceback.
"""

from __future__ import annotations

import logging
import sys
import warnings

import typer

from .._version import __version__
from ..dynamics.setup import DynamicsError, PassInputError
from ..errors import InputError
from ..model.bounds import BoundsWarning
from ..static.newton import StaticConvergenceError
from . import calibrate, catalogue, dynamics, lifecycle, longterm, static, studies  # noqa: F401
from .app import EXIT_INPUT, EXIT_SOLVER, Fail, app, err_console, out_console

__all__ = ["app", "main"]


@app.command()
def version() -> None:
    """Print the version."""
    out_console.print(__version__)


def _exit(message: str, code: int):
    err_console.print(f"error: {message}", markup=False, highlight=False)
    sys.exit(code)


def _warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning of the model as one line on stderr (no source location); numpy's
    floating-point warnings (RuntimeWarning) go to the log, not the terminal."""
    if issubclass(category, RuntimeWarning):
        logging.getLogger("tracktransition").debug("%s:%s: %s", filename, lineno, message)
        return
    err_console.print(f"warning: {message}", markup=False, highlight=False)


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the app on ``argv`` (default: the command line), turning known
    errors into messages and exit codes."""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        with warnings.catch_warnings():  # --strict and the one-line form last one command
            warnings.showwarning = _warning
            app(args=argv, standalone_mode=False)
    except Fail as exc:
        _exit(str(exc), exc.code)
    except (InputError, PassInputError) as exc:
        _exit(str(exc), EXIT_INPUT)
    except BoundsWarning as exc:  # --strict
        _exit(f"{exc}; --strict makes an unusual value an error", EXIT_INPUT)
    except (StaticConvergenceError, DynamicsError) as exc:
        _exit(f"numerical failure: {exc}", EXIT_SOLVER)
    except (typer.Exit, SystemExit) as exc:
        sys.exit(getattr(exc, "exit_code", getattr(exc, "code", 0)))
    except typer.Abort:
        err_console.print("aborted")
        sys.exit(130)
    except Exception as exc:
        # Usage errors of the (vendored) click inside typer: show them without a traceback.
        if hasattr(exc, "show") and isinstance(getattr(exc, "exit_code", None), int):
            exc.show()
            sys.exit(exc.exit_code)
        raise
