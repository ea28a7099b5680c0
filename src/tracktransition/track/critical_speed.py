"""Critical speed of the track on its foundation: the moving-load critical velocity.

A constant load moving along an Euler-Bernoulli beam (bending stiffness EI, mass m per
length) on a Winkler foundation (modulus k per length) meets the beam's smallest phase
velocity at

    v_cr = (4 k EI / m^2)^(1/4),

where the steady deflection grows without bound (undamped). For a rail seat this is a
single-layer estimate: the pad, the sleeper support and the ballast-subgrade spring in
series, smeared over the seat spacing, and every mass of the seat (half sleeper,
ballast) moving with the rail. It is the track structure's critical speed; the ground
itself is not modelled, and on soft soil its Rayleigh-wave speed is lower and governs.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["critical_speed", "beam_critical_speed", "CRITICAL_FRACTION"]

#: A run faster than this share of the critical speed gets a warning: the dynamic
#: amplification of the moving-load deflection grows steeply beyond about 70 % of it.
CRITICAL_FRACTION = 0.7


def beam_critical_speed(k: float, ei: float, m: float) -> float:
    """v_cr = (4 k EI / m^2)^(1/4) of a beam on a Winkler foundation [m/s].

    Parameters
    ----------
    k : foundation modulus per length [N/m^2]
    ei : bending stiffness [N m^2]
    m : mass per length [kg/m]
    """
    return (4.0 * k * ei / (m * m)) ** 0.25


def critical_speed(layout, seat: int, rail_ei: float, rail_mass: float) -> float:
    """Critical speed of the track at a rail seat (single-layer estimate) [m/s].

    Parameters
    ----------
    layout : the track's :class:`~tracktransition.track.layout.SeatLayout`
    seat : seat index
    rail_ei : bending stiffness of the rail [N m^2]
    rail_mass : mass of the rail per length [kg/m]
    """
    i = int(seat)
    springs = [layout.pad_k[i], layout.contact_k[i]]
    if layout.has_ballast[i]:
        springs.append(layout.subgrade_k[i])
    springs = [s for s in springs if s > 0 and math.isfinite(s)]
    k_seat = 1.0 / sum(1.0 / s for s in springs)
    x = layout.x
    spacing = float(np.mean(np.diff(x[max(i - 1, 0) : i + 2])))
    m = rail_mass + (layout.sleeper_mass[i] + layout.ballast_mass[i]) / spacing
    return beam_critical_speed(k_seat / spacing, rail_ei, m)
