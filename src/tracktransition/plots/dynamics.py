"""Figures of a train run, like Figs. 5-5 to 5-10 and 3-13."""

from __future__ import annotations

from pathlib import Path

from ..dynamics.run import PassResult
from ..io.names import PASS_FORCE_PNG, PASS_SLEEPERS_PNG, PASS_WHEEL_LEVEL_PNG
from ..track.layout import SeatLayout
from .along import along_track
from .figure import pyplot as _plt
from .figure import save

__all__ = ["plot_pass"]


def _travel(result: PassResult) -> int:
    """+1 when the run goes towards +x, -1 towards -x."""
    w = result.wheel_x[:, 0]
    return 1 if w[-1] >= w[0] else -1


def _pass_profiles(plt, result: PassResult, layout, out: Path) -> list[Path]:
    """Wheel-rail force and wheel level of every wheelset against its position x."""
    files = []
    w = result.static_wheel_load / 1e3
    sign = _travel(result)
    for name, values, label in (
        (PASS_FORCE_PNG, result.force / 1e3, "wheel-rail contact force [kN]"),
        (
            PASS_WHEEL_LEVEL_PNG,
            result.wheel_displacement * 1e3,
            "vertical wheel position [mm] (down +)",
        ),
    ):
        fig, ax = plt.subplots(figsize=(9, 4.6), layout="constrained")
        for j in range(values.shape[1]):
            m = result.evaluated[:, j]
            ax.plot(result.wheel_x[m, j], values[m, j], lw=0.9, label=f"wheelset {j + 1}")
        if name == PASS_FORCE_PNG:
            ax.axhline(w, color="k", lw=0.8, ls="--", label="static wheel load")
        else:
            ax.invert_yaxis()
        ax.set_xlim(result.seat_x[0], result.seat_x[-1])
        ax.set_ylabel(label)
        ax.set_title(f"{result.case} ({result.algorithm}, dt = {result.time_step * 1e3:.3g} ms)",
                     pad=30 if layout is not None else 6)  # fmt: skip
        # below the axes, off the curves (constrained layout makes room)
        fig.legend(loc="outside lower center", fontsize=8, ncol=5, frameon=False)
        ax.grid(alpha=0.3)
        along_track(ax, layout, sign)
        files.append(save(fig, out / name))
    return files


def plot_pass(result: PassResult, out: Path, layout: SeatLayout | None = None) -> list[Path]:
    """Figures of a train run: wheel-rail force, wheel level and sleeper deflections.

    Wheel-rail force and wheel level of every wheelset against its position x, and
    the monitored sleeper deflections against the leading wheelset's position, with
    the sections and the direction of travel.

    Parameters
    ----------
    result : the histories of the train run
    out : output folder
    layout : the laid-out design, for the sections; None: the profiles without them

    Returns
    -------
    files : the paths of the PNG files written
    """
    plt = _plt()
    out = Path(out)
    files = _pass_profiles(plt, result, layout, out)
    fig, ax = plt.subplots(figsize=(9, 4.6), layout="constrained")
    lead = result.wheel_x[:, 0]
    at = dict(zip(result.seat_number.tolist(), result.seat_x.tolist()))
    for k, seat in enumerate(result.monitor_seats):
        (line,) = ax.plot(lead, result.sleeper_displacement[:, k] * 1e3, lw=0.9,
                          label=f"seat {seat}")  # fmt: skip
        if int(seat) in at:
            ax.axvline(at[int(seat)], color=line.get_color(), lw=0.6, ls=":")
    ax.invert_yaxis()
    ax.set_xlim(result.seat_x[0], result.seat_x[-1])
    ax.set_ylabel("sleeper deflection [mm]")
    ax.set_title(f"{result.case}: sleeper deflection from the self-weight state",
                 pad=30 if layout is not None else 6)  # fmt: skip
    fig.legend(loc="outside lower center", fontsize=8, ncol=6, frameon=False)
    ax.grid(alpha=0.3)
    along_track(ax, layout, _travel(result))
    ax.set_xlabel("x of the leading wheelset [m]")
    files.append(save(fig, out / PASS_SLEEPERS_PNG))
    return files


def plot_receptance(rec, path: Path) -> Path:
    """receptance.png: |H| of the point and transfer receptance against frequency
    (log-log), the resonances marked.

    Parameters
    ----------
    rec : a :class:`~tracktransition.dynamics.receptance.Receptance`
    path : the image file
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    ax.loglog(rec.frequency, abs(rec.point), label=f"point, at {rec.at} (x = {rec.x_load:.2f} m)")
    ax.loglog(rec.frequency, abs(rec.transfer), "--",
              label=f"transfer, one spacing on (x = {rec.x_transfer:.2f} m)")  # fmt: skip
    for name, f, h in rec.resonances:
        ax.plot(f, h, "o", color="C3")
        ax.annotate(f"{name}\n{f:.0f} Hz", (f, h), textcoords="offset points", xytext=(4, 6),
                    fontsize=7)  # fmt: skip
    ax.axvline(rec.pinned_pinned_hz, color="0.6", ls=":", lw=0.8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("receptance |u / F| [m/N]")
    ax.set_title(f"Rail receptance at seat {rec.seat} ({rec.at})\n"
                 "dotted: pinned-pinned, closed form", fontsize=10)  # fmt: skip
    ax.legend(fontsize=8)
    return save(fig, path)
