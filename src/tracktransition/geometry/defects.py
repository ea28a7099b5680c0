"""Discrete defects of the rail's top: a dipped joint or a dipped weld.

A dip of total angle 2a at ``position`` (Jenkins et al. 1974's dipped joint) is a V in
the rail's level: over ``half_length`` on either side the rail falls towards the joint
at the angle a, so that its depth at the joint is a * half_length and the slope changes
by 2a there. Written downwards positive, as every rail irregularity of the tool:

    eta(x) = a * max(0, half_length - |x - position|)

A wheel rolling over it meets three kinks: -a where the dip begins, +2a at the joint
and -a where it ends; the joint's kink gives the P1 and P2 forces of
:mod:`tracktransition.dynamics.impact`. A welded joint that has dipped is the same shape
with its own angle and, usually, a shorter length. The profile is sampled with the dip's
three kinks as nodes, so that a linear interpolation between samples (what the time
integration does) is exact.

References
----------
Jenkins, H.H., Stephenson, J.E., Clayton, G.A., Morland, G.W. and Lyon, D. (1974). The
effect of track and vehicle parameters on wheel/rail vertical dynamic forces. Railway
Engineering Journal 3(1), 2-16.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .irregularity import PROFILE_MARGIN

__all__ = ["RailDip", "DEFAULT_HALF_LENGTH", "dip_profile", "with_dips"]

#: Length of each of the dip's two ramps [m] when none is given: a dipped joint's rail
#: ends are bent down over about a metre on either side (a modelling choice; the dip's
#: P2 depends on its angle alone while the ramps are longer than the wheel travels in a
#: quarter period of P2, some 0.2-0.4 m at 100-300 km/h).
DEFAULT_HALF_LENGTH = 1.0

#: Spacing of the samples of a profile made for dips alone [m] (that of the drawn ones).
_SPACING = 0.05


@dataclass(frozen=True)
class RailDip:
    """A dipped joint or weld.

    Parameters
    ----------
    position : x of the joint [m]
    angle : total angle 2a of the dip, the change of slope at the joint [rad]
    half_length : length of each ramp [m]
    name : what it is called in a run's name and provenance ("dipped joint", "weld")

    Raises
    ------
    InputError
        For a non-finite position, an angle not in (0, 0.1] rad, or a ramp length not in
        (0, 20] m.
    """

    position: float
    angle: float
    half_length: float = DEFAULT_HALF_LENGTH
    name: str = "dipped joint"

    def __post_init__(self):
        if not math.isfinite(self.position):
            raise InputError("dip position: must be a finite length")
        if not (math.isfinite(self.angle) and 0.0 < self.angle <= 0.1):
            raise InputError(
                f"dip angle: {self.angle:g} rad is not in (0, 0.1] rad (give e.g. '10 mrad')"
            )
        if not (math.isfinite(self.half_length) and 0.0 < self.half_length <= 20.0):
            raise InputError(f"dip ramp length: {self.half_length:g} m is not in (0, 20] m")

    @property
    def depth(self) -> float:
        """Depth of the rail's top at the joint [m]."""
        return 0.5 * self.angle * self.half_length

    @property
    def kinks(self) -> np.ndarray:
        """The positions of its three kinks [m]."""
        return self.position + np.array([-self.half_length, 0.0, self.half_length])

    def profile(self, x: np.ndarray) -> np.ndarray:
        """Its irregularity at ``x`` [m], downwards positive [m]."""
        distance = np.abs(np.asarray(x, float) - self.position)
        return 0.5 * self.angle * np.clip(self.half_length - distance, 0.0, None)


def dip_profile(dips: Sequence[RailDip], x: np.ndarray) -> np.ndarray:
    """The irregularity of several dips at ``x`` (they add) [m].

    Parameters
    ----------
    dips : the dips
    x : positions [m]
    """
    x = np.asarray(x, float)
    return sum((d.profile(x) for d in dips), np.zeros_like(x))


def with_dips(
    irregularity: tuple[np.ndarray, np.ndarray] | None,
    dips: Sequence[RailDip],
    x_first: float,
    x_last: float,
) -> tuple[np.ndarray, np.ndarray] | None:
    """A rail irregularity with dips added to it.

    Parameters
    ----------
    irregularity : (x [m], eta [m]) of a measured or drawn profile, or None for a
        smooth rail
    dips : the dips to add
    x_first, x_last : positions of the first and last rail seat of the track [m]; a
        profile made for dips alone covers them and :data:`PROFILE_MARGIN` beyond

    Returns
    -------
    x, eta : the samples of the base profile and the dips' kinks [m]; the base profile
        unchanged (None) when there are no dips

    Raises
    ------
    InputError
        For a dip whose ramps reach beyond the profile.
    """
    if not dips:
        return irregularity
    if irregularity is None:
        x0, x1 = x_first - PROFILE_MARGIN, x_last + PROFILE_MARGIN
        base_x = x0 + _SPACING * np.arange(int(np.floor((x1 - x0) / _SPACING)) + 1)
        base_eta = np.zeros_like(base_x)
    else:
        base_x, base_eta = (np.asarray(a, float) for a in irregularity)
    for d in dips:
        if d.kinks[0] < base_x[0] or d.kinks[-1] > base_x[-1]:
            raise InputError(
                f"dip at {d.position:g} m: its ramps ({d.kinks[0]:g} to {d.kinks[-1]:g} m) "
                f"reach beyond the rail profile ({base_x[0]:g} to {base_x[-1]:g} m)"
            )
    x = np.union1d(base_x, np.concatenate([d.kinks for d in dips]))
    return x, np.interp(x, base_x, base_eta) + dip_profile(dips, x)
