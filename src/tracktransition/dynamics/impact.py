"""Closed forms for a wheel at a kink of the rail's top (P1 force, Jenkins et al. 1974).

A wheel at speed V over a kink of angle alpha changes its vertical velocity by
dv = alpha V, and the wheel-rail force rises by dF = Z dv. Z = sqrt(k_H M_e m / (M_e + m))
for a wheel of mass m on the Hertz spring k_H (eq. 38, linearised at the static wheel
load) against the rail's effective mass M_e, here the rail over 1/beta with beta from
the track's static stiffness k = 8 EI beta^3 (a beam on an elastic bed); against a rigid
rail Z = sqrt(k_H m).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..static.stiffness import track_stiffness
from ..track.assembly import build_track
from ..vehicle.contact import hertz_constant

__all__ = ["KinkImpedance", "kink_impedance"]


@dataclass(frozen=True)
class KinkImpedance:
    wheel_load: float  #: static wheel load Q [N]
    wheel_mass: float  #: unsprung mass per wheel m [kg]
    hertz_stiffness: float  #: k_H at Q [N/m]
    track_stiffness: float  #: static track stiffness k at the seat [N/m]
    beta: float  #: characteristic wavenumber [1/m]
    rail_mass: float  #: effective rail mass M_e [kg]

    @property
    def p1(self) -> float:
        """Z against the rail's effective mass [N s/m]."""
        me, m = self.rail_mass, self.wheel_mass
        return float(np.sqrt(self.hertz_stiffness * me * m / (me + m)))

    @property
    def rigid_rail(self) -> float:
        """Z against a rigid rail [N s/m]."""
        return float(np.sqrt(self.hertz_stiffness * self.wheel_mass))


def kink_impedance(design, vehicle, seat: int | None = None) -> KinkImpedance:
    """The impedances at seat index ``seat``.

    Parameters
    ----------
    design : the design
    vehicle : the vehicle (its wheel load, unsprung mass and wheel radius)
    seat : seat index; None: the middle ballasted design seat, or the middle design seat
        of a design without ballast

    Raises
    ------
    InputError
        For a seat index outside the track.
    """
    q = vehicle.wheel_load(design.gravity)
    system = build_track(design)
    lay = system.layout
    if seat is None:
        idx = np.flatnonzero(lay.in_design & lay.has_ballast)
        if idx.size == 0:  # no ballast: the middle of the design track
            idx = np.flatnonzero(lay.in_design)
        seat = int(idx[len(idx) // 2])
    elif not 0 <= seat < lay.n:
        raise InputError(f"seat: index {seat} outside the track's seats 0..{lay.n - 1}")
    k = float(track_stiffness(system, q, seats=[seat]).stiffness[0])
    rail = design.rail
    beta = (k / (8 * rail.youngs_modulus * rail.second_moment)) ** (1 / 3)
    return KinkImpedance(
        wheel_load=q,
        wheel_mass=vehicle.wheelset_mass / 2,
        hertz_stiffness=1.5 * q ** (1 / 3) / hertz_constant(vehicle.wheel_radius),
        track_stiffness=k,
        beta=beta,
        rail_mass=rail.mass_per_length / beta,
    )
