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

With a viscous foundation (c per length) the steady deflection in the moving frame
xi = x - v t solves EI w'''' + m v^2 w'' - c v w' + k w = P delta(xi) (Fryba 1999,
ch. 1); it is a sum of exp(s xi) over the roots s of EI s^4 + m v^2 s^2 - c v s + k = 0,
and falls off over the decay length 1 / min |Re s|. Below the critical speed that is
about 1/beta, beta = (k / 4 EI)^(1/4); above it, lightly damped waves trail the load
far behind, and without damping they do not decay at all.

References
----------
Fryba, L. (1999). Vibration of Solids and Structures under Moving Loads, 3rd ed.
Thomas Telford, London.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "critical_speed",
    "beam_critical_speed",
    "beam_decay_length",
    "seat_beam",
    "seat_beams",
    "critical_speeds",
    "decay_length",
    "CRITICAL_FRACTION",
]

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


def beam_decay_length(k: float, ei: float, m: float, c: float, v: float) -> float:
    """Decay length of the steady deflection under a load moving at ``v`` along a beam
    on a viscous Winkler foundation [m]: 1 / min |Re s| over the roots of
    EI s^4 + m v^2 s^2 - c v s + k = 0 (inf where a wave does not decay).

    Parameters
    ----------
    k : foundation modulus per length [N/m^2]
    ei : bending stiffness [N m^2]
    m : mass per length [kg/m]
    c : foundation damping per length [N s/m^2]
    v : speed of the load [m/s]
    """
    s = np.roots([ei, 0.0, m * v * v, -c * v, k])
    slowest = float(np.min(np.abs(s.real)))
    # a real part at the roundoff of the roots is an undamped wave
    return 1.0 / slowest if slowest > 1e-9 * float(np.max(np.abs(s))) else math.inf


def _libm_power(a: np.ndarray, p: float) -> np.ndarray:
    """``a ** p`` elementwise as a Python float computes it (the C library's ``pow``).

    numpy's power does not give the same bits: it squares by multiplying, and has
    pow loops of its own; the scalar is taken once per distinct value.
    """
    values, where = np.unique(a, return_inverse=True)
    return np.array([v**p for v in values.tolist()], float)[where].reshape(a.shape)


def seat_beams(layout, rail_mass: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The beam on a foundation that each rail seat smears over its spacing (single
    layer), for every seat of ``layout`` at once.

    The pad, the sleeper support and the ballast-subgrade spring act in series (a
    spring that is not positive and finite is left out); their dampers are carried
    with them (Kelvin elements in series: c = k^2 sum c_i / k_i^2 at low frequency),
    and every mass of the seat moves with the rail. The spacing of a seat is the mean
    of its distances to its neighbours (the one distance at either end).

    Parameters
    ----------
    layout : the track's :class:`~tracktransition.track.layout.SeatLayout`
    rail_mass : mass of the rail per length [kg/m]

    Returns
    -------
    k, m, c : foundation modulus [N/m^2], mass [kg/m] and damping [N s/m^2] per
        length, arrays (n,) over the seats

    Notes
    -----
    Sums run over the pad, the support and the subgrade in that order and every
    square is the C library's, so that each value is the same float as a seat's
    scalar sum gives.
    """
    every = np.ones(len(layout.x), bool)
    springs = [
        (np.asarray(layout.pad_k, float), np.asarray(layout.pad_c, float), every),
        (np.asarray(layout.contact_k, float), np.asarray(layout.contact_c, float), every),
        (np.asarray(layout.subgrade_k, float), np.asarray(layout.subgrade_c, float),
         np.asarray(layout.has_ballast, bool)),
    ]  # fmt: skip
    compliance = np.zeros(len(layout.x))
    used = []
    for k, c, present in springs:
        ok = present & (k > 0) & np.isfinite(k)
        used.append((k, c, ok))
        compliance = compliance + np.divide(1.0, k, out=np.zeros_like(k), where=ok)
    with np.errstate(divide="ignore"):
        k_seat = 1.0 / compliance
    damping = np.zeros(len(layout.x))
    for k, c, ok in used:
        k2 = _libm_power(np.where(ok, k, 1.0), 2)
        damping = damping + np.divide(c, k2, out=np.zeros_like(k), where=ok)
    c_seat = _libm_power(k_seat, 2) * damping
    d = np.diff(np.asarray(layout.x, float))
    spacing = np.full(len(layout.x), np.nan)
    if d.size:
        spacing[1:-1] = (d[:-1] + d[1:]) / 2.0
        spacing[0], spacing[-1] = d[0], d[-1]
    m = rail_mass + (layout.sleeper_mass + layout.ballast_mass) / spacing
    return k_seat / spacing, m, c_seat / spacing


def seat_beam(layout, seat: int, rail_mass: float) -> tuple[float, float, float]:
    """The beam on a foundation that one rail seat smears over its spacing (single
    layer): :func:`seat_beams` at ``seat``.

    Parameters
    ----------
    layout : the track's :class:`~tracktransition.track.layout.SeatLayout`
    seat : seat index
    rail_mass : mass of the rail per length [kg/m]

    Returns
    -------
    k, m, c : foundation modulus [N/m^2], mass [kg/m] and damping [N s/m^2] per length
    """
    k, m, c = seat_beams(layout, rail_mass)
    i = int(seat)
    return float(k[i]), float(m[i]), float(c[i])


def critical_speeds(layout, rail_ei: float, rail_mass: float) -> np.ndarray:
    """Critical speed of the track at every rail seat (single-layer estimate,
    :func:`seat_beams`) [m/s], the same floats as :func:`beam_critical_speed` gives.

    Parameters
    ----------
    layout : the track's :class:`~tracktransition.track.layout.SeatLayout`
    rail_ei : bending stiffness of the rail [N m^2]
    rail_mass : mass of the rail per length [kg/m]
    """
    k, m, _ = seat_beams(layout, rail_mass)
    return _libm_power(4.0 * k * rail_ei / (m * m), 0.25)


def critical_speed(layout, seat: int, rail_ei: float, rail_mass: float) -> float:
    """Critical speed of the track at a rail seat (single-layer estimate) [m/s].

    Parameters
    ----------
    layout : the track's :class:`~tracktransition.track.layout.SeatLayout`
    seat : seat index
    rail_ei : bending stiffness of the rail [N m^2]
    rail_mass : mass of the rail per length [kg/m]
    """
    k, m, _ = seat_beam(layout, seat, rail_mass)
    return beam_critical_speed(k, rail_ei, m)


def decay_length(layout, seats, rail_ei: float, rail_mass: float, speed: float) -> float:
    """The longest decay length of the moving-load response over ``seats`` [m].

    Parameters
    ----------
    layout : the track's :class:`~tracktransition.track.layout.SeatLayout`
    seats : seat indices
    rail_ei : bending stiffness of the rail [N m^2]
    rail_mass : mass of the rail per length [kg/m]
    speed : speed of the train [m/s]
    """
    k, m, c = seat_beams(layout, rail_mass)
    i = np.asarray(seats, int)
    beams = np.array(sorted(set(zip(k[i].tolist(), m[i].tolist(), c[i].tolist()))))
    if not (rail_ei != 0 and np.all(beams[:, 0] != 0)):  # np.roots would strip a zero
        return max(beam_decay_length(kb, rail_ei, mb, cb, speed) for kb, mb, cb in beams)
    return max(_decay_lengths(beams[:, 0], rail_ei, beams[:, 1], beams[:, 2], speed))


def _decay_lengths(k, ei, m, c, v) -> list[float]:
    """:func:`beam_decay_length` of many beams at once, the same floats: the roots by
    the eigenvalues of np.roots' companion matrices, all in one call."""
    p = np.stack([np.full_like(k, ei), np.zeros_like(k), m * v * v, -c * v, k], axis=1)
    companion = np.zeros((len(k), 4, 4))
    companion[:, 1:, :-1] = np.eye(3)
    companion[:, 0, :] = -p[:, 1:] / p[:, :1]
    s = np.linalg.eigvals(companion)
    slowest = np.min(np.abs(s.real), axis=1)
    largest = np.max(np.abs(s), axis=1)
    return [
        1.0 / a if a > 1e-9 * b else math.inf for a, b in zip(slowest.tolist(), largest.tolist())
    ]
