"""Command line: ``tracktransition``. Only this package prints.

The commands parse their options, call the library (:mod:`tracktransition.api`) and
print; one module per command group. :func:`main` runs a command in its results folder
(:mod:`.outfolder`) and turns known errors into a message and an exit code, without a
traceback: 2 bad input, 3 a numerical failure of the model (or failed cases of a
study), 4 a file system that refused a write, 1 a ``rerun`` whose key figures differ,
130 an interrupted command; any other error is a bug and shows its traceback (exit 1).
"""

from __future__ import annotations

import errno
import logging
import shlex
import sys
import warnings
from contextlib import nullcontext

import numpy as np
import typer

from .._atomic import WriteError
from .._startup import ignore_interrupts, release_interrupts
from .._version import __version__
from ..dynamics.setup import DynamicsError, PassInputError
from ..errors import InputError
from ..io.provenance import recording_command_line
from ..model.bounds import BoundsWarning
from ..plausibility import ImplausibleResult
from ..static.newton import StaticConvergenceError
from . import (  # noqa: F401
    assimilate,
    calibrate,
    catalogue,
    compare,
    dynamics,
    explore,
    fit,
    kinds,
    lifecycle,
    longterm,
    rerun,
    static,
    studies,
)
from . import line as line_command  # noqa: F401  (the line command; `line` is a name below)
from .app import (
    EXIT_INPUT,
    EXIT_SOLVER,
    EXIT_WRITE,
    Fail,
    app,
    for_command,
    out_console,
    plain,
)
from .outfolder import resolve, results_folder

__all__ = ["app", "main"]


@app.command()
def version() -> None:
    """Print the version."""
    out_console.print(__version__)


# `run`, the main job, first in `tracktransition --help`; the others as registered
app.registered_commands.sort(key=lambda c: (c.name or getattr(c.callback, "__name__", "")) != "run")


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
    # one line, not wrapped by rich: a path in it stays whole, to be copied
    plain(f"error: {message}", err=True, soft_wrap=True)
    sys.exit(code)


def _warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning of the model as one line on stderr (no source location); numpy's
    floating-point warnings (RuntimeWarning) go to the log, not the terminal."""
    if issubclass(category, RuntimeWarning):
        logging.getLogger("tracktransition").debug("%s:%s: %s", filename, lineno, message)
        return
    plain(f"warning: {message}", err=True)


#: Exit code of a command interrupted by Ctrl-C (128 + SIGINT, as shells report it).
EXIT_INTERRUPTED = 130
#: What continues an interrupted command: the same command with --resume, or again.
_RESUME = {"longterm": "--resume", "lifecycle": "--resume", "run": "--resume"}


def _interrupted(argv: list[str]) -> None:
    """Say what an interrupted command kept and how to continue it; exit 130."""
    args = [str(a) for a in argv]
    command = next((a for a in args if not a.startswith("-")), "")
    again = shlex.join(["tracktransition", *args])
    if command in _RESUME and "--resume" not in args:
        hint = f"continue with: {again} --resume"
    elif command in ("study", "reproduce", "optimise", "sensitivity", "uncertainty",
                     "assimilate"):  # fmt: skip
        hint = f"finished cases are kept; run again to continue: {again}"
    elif command == "line":
        hint = f"finished transitions are kept; run again to continue: {again}"
    else:
        hint = "nothing was written"
    plain(f"interrupted (Ctrl-C); {hint}", err=True, soft_wrap=True)
    sys.exit(EXIT_INTERRUPTED)


def _overwrite(args: list[str]) -> tuple[list[str], bool]:
    """``args`` without ``--overwrite`` (an option of every command that writes a
    results folder, handled here), and whether it was given."""
    rest = [a for a in args if a != "--overwrite"]
    return rest, len(rest) != len(args)


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the app on ``argv`` (default: the command line), turning known
    errors into messages and exit codes; the command done, a Ctrl-C is ignored while
    the process ends (:func:`~tracktransition._startup.ignore_interrupts`)."""
    try:
        _main(argv)
    finally:
        ignore_interrupts()


def _main(argv: list[str] | None) -> None:
    """The command line's run (see :func:`main`)."""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    if release_interrupts():  # Ctrl-C while the command line was starting
        _interrupted(sys.argv[1:] if argv is None else argv)
    args, overwrite = _overwrite(sys.argv[1:] if argv is None else [str(a) for a in argv])
    try:
        found = resolve(args)
        folder = results_folder(*found, args, overwrite) if found else nullcontext()
        with warnings.catch_warnings(), recording_command_line(args), folder:  # one command
            warnings.showwarning = _warning  # --strict and the one-line form
            rc = for_command(args)(args=args, standalone_mode=False)
            if rc == EXIT_INTERRUPTED:  # typer's answer to Ctrl-C
                raise KeyboardInterrupt
    except KeyboardInterrupt:
        _interrupted(args)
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
        _interrupted(args)
    except OSError as exc:
        _exit(_refused(exc), EXIT_WRITE)
    except Exception as exc:
        if _is_interrupt(exc):
            _interrupted(sys.argv[1:] if argv is None else argv)
        # Usage errors of the (vendored) click inside typer: show them without a traceback.
        code = getattr(exc, "exit_code", None)
        if hasattr(exc, "show") and isinstance(code, int):
            exc.show()
            sys.exit(code)
        raise


def _refused(exc: OSError) -> str:
    """A file system's refusal in words: the file and the cause."""
    if isinstance(exc, WriteError):
        return f"{exc}; nothing half-written was left"
    if exc.errno is None and not exc.filename:  # not of a file: a timeout, a connection
        what = {TimeoutError: "timed out", ConnectionError: "could not connect"}
        said = next((w for t, w in what.items() if isinstance(exc, t)), "a system error")
        return f"{said}: {str(exc) or type(exc).__name__}"
    cause = exc.strerror or str(exc)
    code = errno.errorcode.get(exc.errno or 0, "")
    where = f"{exc.filename}: " if exc.filename else ""
    return f"the file system refused: {where}{cause}{f' ({code})' if code else ''}"
