"""A Ctrl-C while the command line starts is held until it can be answered.

The first seconds of ``tracktransition`` import numpy, numba, pydantic and the model:
a KeyboardInterrupt raised inside them ends in a raw traceback (or, inside numpy's
C extensions, in an ImportError). When this process is the command line, the package
holds SIGINT from its first line (:func:`hold_interrupts`) and the command line
releases it when it starts (:func:`release_interrupts`), answering a Ctrl-C pressed in
between with its usual message and exit code 130; once the command is done it ignores
SIGINT (:func:`ignore_interrupts`), so that a Ctrl-C pressed as the process ends does
not break its teardown. A Python session that imports the package is left alone.
"""

from __future__ import annotations

import os
import signal
import sys

__all__ = ["hold_interrupts", "release_interrupts", "ignore_interrupts", "is_command_line"]

_pressed: list[int] = []


def _remember(signum, frame) -> None:
    _pressed.append(signum)


def is_command_line() -> bool:
    """Whether this process is the ``tracktransition`` command (or ``python -m``)."""
    name = os.path.basename(sys.argv[0]) if sys.argv else ""
    argv = getattr(sys, "orig_argv", [])
    return name in ("tracktransition", "tracktransition.exe") or argv[1:3] == [
        "-m",
        "tracktransition",
    ]


def hold_interrupts() -> None:
    """Hold SIGINT until :func:`release_interrupts`, in the command-line process only."""
    if is_command_line() and signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        try:
            signal.signal(signal.SIGINT, _remember)
        except ValueError:  # not the main thread
            pass


def release_interrupts() -> bool:
    """Answer SIGINT with KeyboardInterrupt again; whether it came while held."""
    if signal.getsignal(signal.SIGINT) is _remember:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    return bool(_pressed)


def ignore_interrupts() -> None:
    """Ignore SIGINT from here on, in the command-line process only: called as the
    command line ends, its work done (results written, or a refusal said). A Ctrl-C
    then would only interrupt the interpreter's teardown: a KeyboardInterrupt inside
    llvmlite's finalizers prints "Exception ignored ... KeyboardInterrupt", or one
    raised after the command's return ends the process by the signal (exit -2), after
    a command that finished."""
    if is_command_line():
        try:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        except ValueError:  # not the main thread
            pass


hold_interrupts()
