"""What a progress display estimates and says besides the count: the time left, from
the share of the work done, and a note while numba compiles the kernels.

The long-term loop's steps grow about geometrically (one train run per step, each
step more traffic than the last), so the share of its work is that of the logarithm
of the traffic, not of the traffic: a linear estimate starts at hours for a run of
minutes. The time numba spends compiling (the first run only; the kernels are cached)
is no part of the work either, so it is left out of the estimate.
"""

from __future__ import annotations

import math
import time
import weakref
from collections.abc import Callable

from rich.progress import ProgressColumn
from rich.table import Column
from rich.text import Text

__all__ = ["Estimate", "CompileWatch", "TimeLeftColumn", "clock", "GROWTH"]

#: How the work grows with the count: "linear" (cases of a study) or "geometric"
#: (the steps of the long-term loop).
GROWTH = ("linear", "geometric")
#: The note said once while numba compiles with nothing else to show.
COMPILING = "compiling the kernels (first run only)"


class Estimate:
    """The share of the work done and the time left.

    Parameters
    ----------
    total : the count at the end (None: unknown, no estimate)
    growth : "linear", or "geometric": the share is log(1 + done / first) over
        log(1 + total / first), ``first`` the first count above 0 (one step)
    """

    def __init__(self, total: float | None, growth: str = "linear"):
        if growth not in GROWTH:
            raise ValueError(f"growth: must be one of {', '.join(GROWTH)}")
        self.total, self.growth = total, growth
        self.first: float | None = None  # the first count above 0
        self.done, self.worked = 0.0, 0.0  # count and working time [s] at the last update

    def share(self, done: float) -> float:
        """The share of the work at a count, 0 to 1 (0 without a total)."""
        if not self.total:
            return 0.0
        done = min(max(done, 0.0), self.total)
        if self.growth == "linear" or self.first is None:
            return done / self.total if self.growth == "linear" else 0.0
        return math.log1p(done / self.first) / math.log1p(self.total / self.first)

    def update(self, done: float, worked: float) -> None:
        """Record a count (clamped to the total) and the working time so far [s]."""
        self.done = done if not self.total else min(done, self.total)
        if self.first is None and self.done > 0:
            self.first = self.done
        self.worked = worked

    def left(self, worked: float | None = None) -> float | None:
        """Time left [s] (>= 0) at ``worked`` seconds of work (default: at the last
        update); None before any share is done."""
        f = self.share(self.done)
        if f <= 0:
            return None
        now = self.worked if worked is None else worked
        return max(0.0, self.worked / f - now)


class _Relay:
    """numba's compile events (one listener for the process) to the compile watch of
    the display now shown, held weakly: a display that has ended says nothing."""

    def __init__(self):
        self.current: Callable[[], CompileWatch | None] = lambda: None
        self.listening = False

    def listen(self, watch: CompileWatch) -> None:
        self.current = weakref.ref(watch)
        if self.listening:
            return
        from numba.core import event  # the kernels' compiler: imported with them anyway

        relay = self

        class Listener(event.Listener):
            def on_start(self, ev):
                w = relay.current()
                if w is not None:
                    w.started()

            def on_end(self, ev):
                w = relay.current()
                if w is not None:
                    w.ended()

        event.register("numba:compile", Listener())
        self.listening = True


_RELAY = _Relay()


class CompileWatch:
    """Says :data:`COMPILING` once when numba starts compiling, and times the
    compilation (outermost compile only) so that the estimate can leave it out.

    Parameters
    ----------
    say : called with the note, once
    """

    def __init__(self, say: Callable[[str], None]):
        self.say, self.said, self.seconds = say, False, 0.0
        self._depth, self._t0 = 0, 0.0
        _RELAY.listen(self)

    def started(self) -> None:
        if self._depth == 0:
            self._t0 = clock()
        self._depth += 1
        if not self.said:
            self.said = True
            self.say(COMPILING)

    def ended(self) -> None:
        self._depth = max(0, self._depth - 1)
        if self._depth == 0:
            self.seconds += clock() - self._t0


def clock() -> float:
    """Monotonic seconds."""
    return time.monotonic()


def hms(seconds: float | None) -> str:
    """Seconds as h:mm:ss ("-:--:--" for none)."""
    if seconds is None:
        return "-:--:--"
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


class TimeLeftColumn(ProgressColumn):
    """The bar's time left, from :class:`Estimate` (the compilation left out); it
    notes a new count when it sees one, so the display needs no other hook.

    Parameters
    ----------
    estimate : the estimate of the task shown
    watch : the compile watch, whose time is no work
    """

    def __init__(self, estimate: Estimate, watch: CompileWatch):
        super().__init__(table_column=Column(no_wrap=True, min_width=12))
        self.estimate, self.watch = estimate, watch

    def render(self, task) -> Text:
        worked = (task.elapsed or 0.0) - self.watch.seconds
        if task.completed != self.estimate.done:
            self.estimate.update(task.completed, worked)
        return Text(f"{hms(self.estimate.left(worked))} left", no_wrap=True)
