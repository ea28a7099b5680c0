"""Command line: ``tracktransition``. Only this package prints.

The commands parse their options, call the library (:mod:`tracktransition.api`) and
print; one module per command group. :func:`main` turns known errors into a message
and an exit code, without a traceback: 2 bad input, 3 a numerical failure of the model
(or failed cases of a study), 1 a ``rerun`` whose key figures differ, 130 an
interrupted command; any other error is a bug and shows its traceback (exit 1).
"""

from __future__ import annotations

import logging
import sys
import warnings

import numpy as np
import typer

from .._startup import release_interrupts
from .._version import __version__
from ..dynamics.setup import DynamicsError, PassInputError
from ..errors import InputError
from ..io.provenance import recording_command_line
from ..model.bounds import BoundsWarning
from ..plausibility import ImplausibleResult
from ..static.newton import StaticConvergenceError
from . import (  # noqa: F401
    calibrate,
    catalogue,
    compare,
    dynamics,
    explore,
    fit,
    lifecycle,
    longterm,
    rerun,
    static,
    studies,
)
from .app import EXIT_INPUT, EXIT_SOLVER, Fail, app, err_console, out_console

__all__ = ["app", "main"]


@app.command()
def version() -> None:
    """Print the version."""
    out_console.print(__version__)


def _is_interrupt(exc: BaseException | None) -> bool:
    """A Ctrl-C that a library turned into another error: pydantic-core reports a
    KeyboardInterrupt raised inside a serializer (a quantity written with its unit) as
    "PydanticSerializationError: Error calling function ...: KeyboardInterrupt"."""
    while exc is not None:
        if isinstance(exc, KeyboardInterrupt):
            return True
        text = str(exc)
        if "Error calling function" in text and "KeyboardInterrupt" in text:
            return True
        exc = exc.__cause__ or exc.__context__
    return False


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


#: Exit code of a command interrupted by Ctrl-C (128 + SIGINT, as shells report it).
EXIT_INTERRUPTED = 130
#: What continues an interrupted command: the same command with --resume, or again.
_RESUME = {"longterm": "--resume", "lifecycle": "--resume", "run": "--resume"}


def _interrupted(argv: list[str]) -> None:
    """Say what an interrupted command kept and how to continue it; exit 130."""
    args = [str(a) for a in argv]
    command = next((a for a in args if not a.startswith("-")), "")
    again = " ".join(["tracktransition", *args])
    if command in _RESUME and "--resume" not in args:
        hint = f"continue with: {again} --resume"
    elif command in ("study", "reproduce", "optimise", "sensitivity", "uncertainty"):
        hint = f"finished cases are kept; run again to continue: {again}"
    else:
        hint = "nothing was written"
    err_console.print(f"interrupted (Ctrl-C); {hint}", markup=False, highlight=False)
    sys.exit(EXIT_INTERRUPTED)


def _check_out(argv) -> None:
    """Refuse an --out that names a file before anything is computed."""
    from pathlib import Path

    args = [str(a) for a in argv]
    for i, a in enumerate(args):
        value = args[i + 1] if a == "--out" and i + 1 < len(args) else None
        if a.startswith("--out="):
            value = a.split("=", 1)[1]
        if value is not None and Path(value).exists() and not Path(value).is_dir():
            raise Fail(f"--out: '{value}' is a file; give a folder (it is created if missing)")
        if value is not None and Path(value).is_dir():
            _say_what_happens(Path(value), next((a for a in args if not a.startswith("-")), ""))


#: Commands whose --out keeps finished cases for the next run.
_CACHING = ("study", "reproduce", "optimise", "sensitivity", "uncertainty")


def _say_what_happens(out, command: str) -> None:
    """A note when --out already holds results: what this run will do with them."""
    names = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    if not names:
        return
    if command in _CACHING:
        cases = out / "cases"
        n = len(list(cases.glob("*.json"))) if cases.is_dir() else 0
        msg = f"{out} holds {n} finished case(s): those of this run are reused, not recomputed"
    elif command in ("longterm", "lifecycle", "run"):
        msg = (f"{out} already holds results ({', '.join(names[:4])}"
               f"{', ...' if len(names) > 4 else ''}): a finished or unfinished checkpoint "
               "is kept unless --resume or --restart says otherwise; files of this run "
               "replace those of the same name, others stay")  # fmt: skip
    else:
        msg = (f"{out} already holds {len(names)} file(s): those of the same name are "
               "replaced, others stay")  # fmt: skip
    err_console.print(f"note: {msg}", markup=False, highlight=False)


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the app on ``argv`` (default: the command line), turning known
    errors into messages and exit codes."""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    if release_interrupts():  # Ctrl-C while the command line was starting
        _interrupted(sys.argv[1:] if argv is None else argv)
    try:
        _check_out(sys.argv[1:] if argv is None else argv)
        args = sys.argv[1:] if argv is None else list(argv)
        with warnings.catch_warnings(), recording_command_line(args):  # for one command
            warnings.showwarning = _warning  # --strict and the one-line form
            rc = app(args=argv, standalone_mode=False)
        if rc == EXIT_INTERRUPTED:  # typer's answer to Ctrl-C
            _interrupted(sys.argv[1:] if argv is None else argv)
    except KeyboardInterrupt:
        _interrupted(sys.argv[1:] if argv is None else argv)
    except Fail as exc:
        if _is_interrupt(exc):  # a Ctrl-C inside pydantic, turned into a message
            _interrupted(sys.argv[1:] if argv is None else argv)
        _exit(str(exc), exc.code)
    except (InputError, PassInputError) as exc:
        if _is_interrupt(exc):
            _interrupted(sys.argv[1:] if argv is None else argv)
        _exit(str(exc), EXIT_INPUT)
    except BoundsWarning as exc:  # --strict
        _exit(f"{exc}; --strict makes an unusual value an error", EXIT_INPUT)
    except (StaticConvergenceError, DynamicsError, ImplausibleResult) as exc:
        _exit(f"numerical failure: {exc}", EXIT_SOLVER)
    except np.linalg.LinAlgError as exc:  # scipy.linalg's is the same class
        _exit(f"numerical failure: the track's equations are singular ({exc}): a support, "
              "pad or rail far too soft or too stiff against the others", EXIT_SOLVER)  # fmt: skip
    except (typer.Exit, SystemExit) as exc:
        sys.exit(getattr(exc, "exit_code", getattr(exc, "code", 0)))
    except typer.Abort:
        _interrupted(sys.argv[1:] if argv is None else argv)
    except Exception as exc:
        if _is_interrupt(exc):
            _interrupted(sys.argv[1:] if argv is None else argv)
        # Usage errors of the (vendored) click inside typer: show them without a traceback.
        code = getattr(exc, "exit_code", None)
        if hasattr(exc, "show") and isinstance(code, int):
            exc.show()
            sys.exit(code)
        raise
