"""Closed forms for a wheel at a kink of the rail's top (P1 and P2, Jenkins et al. 1974).

A wheel at speed V over a kink of angle alpha changes its vertical velocity by
dv = alpha V, and the wheel-rail force rises by dF = Z dv. Z = sqrt(k_H M_e m / (M_e + m))
for a wheel of mass m on the Hertz spring k_H (eq. 38, linearised at the static wheel
load) against the rail's effective mass M_e, here the rail over 1/beta with beta from
the track's static stiffness k = 8 EI beta^3 (a beam on an elastic bed); against a rigid
rail Z = sqrt(k_H m).

P2 is the later, lower-frequency force of the wheel and the track moving together on the
track's stiffness (Jenkins et al. 1974):

    P2 = Q + 2a V sqrt(m / (m + M_t)) (1 - pi C_t / (4 sqrt(K_t (m + M_t)))) sqrt(K_t m)

with 2a the total angle of the dip (our kink angle), K_t the track's static stiffness at
the seat, and the track's effective mass and damping from the beam on an elastic bed:
a point load's equivalent mass is M_t = 2 m' / beta (m' the mass per length of rail,
half sleepers and ballast masses, which move together at the P2 frequency, a few tens
of Hz), and C_t = 2 c' / beta (c' the seats' dashpots in series per length).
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
    track_mass: float = 0.0  #: effective track mass M_t of P2 [kg]
    track_damping: float = 0.0  #: effective track damping C_t of P2 [N s/m]

    @property
    def p1(self) -> float:
        """Z against the rail's effective mass [N s/m]."""
        me, m = self.rail_mass, self.wheel_mass
        return float(np.sqrt(self.hertz_stiffness * me * m / (me + m)))

    @property
    def p2(self) -> float:
        """(P2 - Q) / (angle x speed) of Jenkins' formula [N s/m]."""
        m, mt, kt, ct = self.wheel_mass, self.track_mass, self.track_stiffness, self.track_damping
        damped = 1.0 - np.pi * ct / (4.0 * np.sqrt(kt * (m + mt)))
        return float(np.sqrt(m / (m + mt)) * damped * np.sqrt(kt * m))

    def p2_force(self, angle: float, speed: float) -> float:
        """Jenkins' P2 force [N] for a dip of total angle ``angle`` [rad] at ``speed`` [m/s].

        Parameters
        ----------
        angle : total angle of the dip (2 alpha of Jenkins; the kink angle) [rad]
        speed : [m/s]
        """
        return self.wheel_load + self.p2 * angle * speed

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
    k = float(track_stiffness(system, q, seats=np.array([seat])).stiffness[0])
    rail = design.rail
    beta = (k / (8 * rail.youngs_modulus * rail.second_moment)) ** (1 / 3)
    spacing = float(np.mean(np.diff(lay.x[max(seat - 1, 0) : seat + 2])))
    m_len = rail.mass_per_length + (lay.sleeper_mass[seat] + lay.ballast_mass[seat]) / spacing
    dashpots = [c for c in (lay.pad_c[seat], lay.contact_c[seat], lay.subgrade_c[seat]) if c > 0]
    c_len = (1.0 / sum(1.0 / c for c in dashpots)) / spacing if dashpots else 0.0
    return KinkImpedance(
        wheel_load=q,
        wheel_mass=vehicle.wheelset_mass / 2,
        hertz_stiffness=1.5 * q ** (1 / 3) / hertz_constant(vehicle.wheel_radius),
        track_stiffness=k,
        beta=beta,
        rail_mass=rail.mass_per_length / beta,
        track_mass=2.0 * m_len / beta,
        track_damping=2.0 * c_len / beta,
    )
