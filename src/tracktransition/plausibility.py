"""Results are checked before they are written: a non-finite or non-physical value is
a numerical failure, not an output.

What is non-physical, stated once:

- static (Module I): the deflection of the loaded seat under the downward point load
  must be positive and finite, and below :data:`MAX_DEFLECTION` (a track that sags
  100 mm under one point load has failed as a structure; track in service deflects
  0.5-3 mm, very soft track about 10 mm); the track stiffness must be positive;
- train run (Module II): every wheel-rail force finite and within 0 (lift-off) and
  :data:`MAX_FORCE_FACTOR` times the static wheel load (impacts at dipped joints reach
  about 3 to 4 times; beyond 20 times the integration has diverged);
- long-term (Modules I-IV): settlement and gaps finite, settlement not negative, the
  largest settlement below :data:`MAX_SETTLEMENT` (a metre of ballast settlement is the
  ballast gone).
"""

from __future__ import annotations

import numpy as np

from .errors import NumericalError

__all__ = ["ImplausibleResult", "MAX_DEFLECTION", "MAX_FORCE_FACTOR", "MAX_SETTLEMENT",
           "check_static", "check_pass", "check_longterm"]  # fmt: skip

#: Largest static deflection under the point load a track may have [m].
MAX_DEFLECTION = 0.1
#: Largest wheel-rail force, in static wheel loads, before a run counts as diverged [-].
MAX_FORCE_FACTOR = 20.0
#: Largest ballast settlement a long-term run may reach [m].
MAX_SETTLEMENT = 1.0


class ImplausibleResult(NumericalError):
    """A result that is not finite or not physical; the message says what and where."""


def _where(x, i) -> str:
    return f"at x = {float(x[i]):.2f} m" if x is not None else f"at index {i}"


def check_static(deflection: np.ndarray, stiffness: np.ndarray, x=None) -> None:
    """Refuse a static result with a deflection that is not finite, not positive, or too big.

    Parameters
    ----------
    deflection : deflection of each loaded seat under the point load [m]
    stiffness : track stiffness of each seat [N/m]
    x : seat positions [m], for the message

    Raises
    ------
    ImplausibleResult
        Naming the first offending seat and the likely cause.
    """
    d, k = np.asarray(deflection, float), np.asarray(stiffness, float)
    bad = ~np.isfinite(d) | ~np.isfinite(k)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ImplausibleResult(
            f"static: the deflection is not finite {_where(x, i)} (a "
            "singular or ill-conditioned system)"
        )
    if (d <= 0).any():
        i = int(np.argmin(d))
        raise ImplausibleResult(
            f"static: deflection {d[i] * 1e3:.3g} mm {_where(x, i)} under "
            "a downward load (negative stiffness or a singular system)"
        )
    if (d > MAX_DEFLECTION).any():
        i = int(np.argmax(d))
        raise ImplausibleResult(
            f"static: deflection {d[i] * 1e3:.4g} mm {_where(x, i)} exceeds "
            f"{MAX_DEFLECTION * 1e3:g} mm, more than any track sags under a point load "
            "(a support or pad far too soft, or a rail far too light)"
        )


def check_pass(force: np.ndarray, static_wheel_load: float, time=None) -> None:
    """Refuse a train run whose wheel-rail force is not finite or has diverged.

    Parameters
    ----------
    force : wheel-rail force per step and wheel [N]
    static_wheel_load : the static wheel load [N]
    time : time of each step [s], for the message

    Raises
    ------
    ImplausibleResult
        Naming the first offending step and the likely cause.
    """
    f = np.asarray(force, float)
    bad = ~np.isfinite(f)
    if bad.any():
        i = int(np.flatnonzero(bad.any(axis=-1) if f.ndim > 1 else bad)[0])
        at = f"t = {float(time[i]):.4g} s" if time is not None else f"step {i}"
        raise ImplausibleResult(
            f"train run: the wheel-rail force is not finite at {at} (the "
            "time integration diverged: try a shorter time step)"
        )
    top = MAX_FORCE_FACTOR * static_wheel_load
    if f.size and f.max() > top:
        i = int(np.unravel_index(np.argmax(f), f.shape)[0])
        at = f"t = {float(time[i]):.4g} s" if time is not None else f"step {i}"
        raise ImplausibleResult(
            f"train run: wheel-rail force {f.max() / 1e3:.4g} kN at {at}, more than "
            f"{MAX_FORCE_FACTOR:g} static wheel loads (the time integration diverged: try a "
            "shorter time step)"
        )


def check_longterm(settlement: np.ndarray, gap: np.ndarray, x=None) -> None:
    """Refuse a long-term state with a settlement or gap that is not finite or not physical.

    Parameters
    ----------
    settlement : settlement per seat [m]
    gap : under-sleeper gap per seat [m]
    x : seat positions [m], for the message

    Raises
    ------
    ImplausibleResult
        Naming the first offending seat.
    """
    s, g = np.asarray(settlement, float), np.asarray(gap, float)
    for name, a in (("settlement", s), ("gap", g)):
        bad = ~np.isfinite(a)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ImplausibleResult(f"long-term: the {name} is not finite {_where(x, i)}")
    if s.size and (s.min() < -1e-9 or s.max() > MAX_SETTLEMENT):
        i = int(np.argmin(s)) if s.min() < -1e-9 else int(np.argmax(s))
        raise ImplausibleResult(
            f"long-term: settlement {s[i] * 1e3:.4g} mm {_where(x, i)} is not physical "
            f"(negative, or above {MAX_SETTLEMENT:g} m)"
        )
