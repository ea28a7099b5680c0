"""Track receptance: the rail's frequency response to a harmonic force (10 Hz to 3 kHz).

The track is linearised about its self-weight equilibrium (Module I): the sleeper
contacts closed there act as their springs and dampers, open ones (hanging sleepers)
not at all, auxiliary-rail fastenings as the slope of their curves at that state. The
receptance H(f) = u / F of a rail point under a harmonic force there (point) or at a
neighbouring point (transfer) solves (K - w^2 M + i w C) u = F at each frequency.

Resonances are the local maxima of the point receptance's magnitude: the lowest is the
whole track bouncing on its support ("track on ballast"), the next, below the
pinned-pinned frequency, the rail bouncing on its pads ("rail on pads"); the
pinned-pinned resonance (the rail's bending wave with nodes at the seats) is the peak
(at mid-span) or the dip (over a seat) nearest its closed form
f_pp = (pi / L)^2 sqrt(EI / m) / (2 pi) for the seat spacing L.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import InputError
from ..static.equilibrium import self_weight_equilibrium
from ..track.assembly import ModelOptions, TrackSystem, build_track
from .system import linearised

__all__ = ["Receptance", "receptance", "pinned_pinned_frequency", "POINTS", "ELEMENTS_PER_BAY"]

POINTS = ("seat", "midspan")
#: Default rail elements per bay by beam theory: the receptance near the pinned-pinned
#: frequency within 0.1 % of the converged (fine-mesh) one. The cubic Euler-Bernoulli
#: element converges as h^4 (4 per bay suffice; 1 puts the pinned-pinned frequency 11 %
#: high); the Timoshenko element with its linear shear converges as h^2 and needs 16
#: (tests/dynamics/test_receptance_mesh.py measures both).
ELEMENTS_PER_BAY = {"euler-bernoulli": 4, "timoshenko": 16}


@dataclass(frozen=True)
class Receptance:
    """Point and transfer receptance of the rail, and the resonances picked out."""

    frequency: np.ndarray  #: [Hz]
    point: np.ndarray  #: complex receptance at the loaded point [m/N]
    transfer: np.ndarray  #: complex receptance one seat spacing further [m/N]
    seat: int  #: seat number the point is at (or after, for mid-span)
    at: str  #: "seat" or "midspan"
    x_load: float  #: [m]
    x_transfer: float  #: [m]
    pinned_pinned_hz: float  #: closed form for the seat spacing
    resonances: tuple  #: ((name, frequency [Hz], |H| [m/N]), ...)
    rail_beam: str = "euler-bernoulli"  #: the main rail's beam theory


def pinned_pinned_frequency(
    spacing: float, ei: float, mass: float, shear: float = 0.0, rho_i: float = 0.0
) -> float:
    """First bending frequency of a rail span L between pinned supports [Hz].

    Euler-Bernoulli: f_pp = (pi / L)^2 sqrt(EI / m) / (2 pi). Timoshenko (shear
    flexibility s = EI / (kappa G A) > 0 or rotary inertia rho I > 0): the lower root of
    EI k^4 - w^2 (m + rho I k^2 + m s k^2) + w^4 rho I m s / EI = 0 with k = pi / L.

    Parameters
    ----------
    spacing : seat spacing L [m]
    ei : bending stiffness [N m^2]
    mass : mass per length [kg/m]
    shear : shear flexibility EI / (kappa G A) [m^2]; 0: no shear deformation
    rho_i : rotary inertia per length [kg m]; 0: none
    """
    k = math.pi / spacing
    if shear == 0.0 and rho_i == 0.0:
        return k**2 * math.sqrt(ei / mass) / (2 * math.pi)
    b = mass + rho_i * k**2 + mass * shear * k**2
    a = rho_i * mass * shear / ei
    c = ei * k**4
    w2 = c / b if a == 0.0 else (b - math.sqrt(b * b - 4 * a * c)) / (2 * a)
    return math.sqrt(w2) / (2 * math.pi)


def _rail_node(track: TrackSystem, x: float) -> int:
    j = int(np.argmin(np.abs(track.rail_x - x)))
    if abs(track.rail_x[j] - x) > 1e-6:
        raise InputError(f"no rail node at x = {x:.3f} m (mid-span needs elements_per_bay >= 2)")
    return j


def _resonances(f, h, f_pp, at):
    mag = np.abs(h)
    peaks = [i for i in range(1, len(f) - 1) if mag[i] > mag[i - 1] and mag[i] >= mag[i + 1]]
    dips = [i for i in range(1, len(f) - 1) if mag[i] < mag[i - 1] and mag[i] <= mag[i + 1]]
    out = []
    cand = peaks if at == "midspan" else dips
    pp = min(cand, key=lambda i: abs(f[i] - f_pp), default=None)
    if pp is not None and abs(f[pp] - f_pp) > 0.3 * f_pp:
        pp = None
    below = [i for i in peaks if pp is None or f[i] < 0.8 * f[pp]]
    for name, i in zip(("track on ballast", "rail on pads"), below):
        out.append((name, float(f[i]), float(mag[i])))
    if pp is not None:
        out.append(("pinned-pinned", float(f[pp]), float(mag[pp])))
    return tuple(out)


def receptance(
    design,
    seat: int,
    at: str = "seat",
    frequencies: np.ndarray | None = None,
    elements_per_bay: int | None = None,
    rail_beam: str = "euler-bernoulli",
) -> Receptance:
    """The rail's point and transfer receptance at a seat or at the mid-span after it.

    Parameters
    ----------
    design : the design (a :class:`~tracktransition.model.design.Design`)
    seat : design seat number (1..N)
    at : "seat" (over the seat) or "midspan" (between it and the next)
    frequencies : [Hz]; None: 400 points from 10 Hz to 3 kHz, evenly on a log scale
    elements_per_bay : rail elements per bay; None: :data:`ELEMENTS_PER_BAY` of the
        rail beam (4 Euler-Bernoulli, 16 Timoshenko: the receptance near the
        pinned-pinned frequency within 0.1 % of a fine mesh's)
    rail_beam : the main rail's beam theory,
        :data:`~tracktransition.track.assembly.RAIL_BEAMS`

    Raises
    ------
    InputError
        For an unknown point or rail beam, a seat outside the design, or a
        frequency <= 0.
    """
    if at not in POINTS:
        raise InputError(f"at: 'seat' or 'midspan', not {at!r}")
    f = np.geomspace(10.0, 3000.0, 400) if frequencies is None else np.asarray(frequencies, float)
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise InputError("frequencies: positive, finite values [Hz]")
    try:
        options = ModelOptions(elements_per_bay or ELEMENTS_PER_BAY.get(rail_beam, 4), False,
                               rail_beam)  # fmt: skip
    except ValueError as exc:
        raise InputError(str(exc)) from None
    track = build_track(design, options)
    lay = track.layout
    design_seats = lay.number[lay.in_design]
    if seat not in design_seats or seat == design_seats[-1]:
        raise InputError(f"seat: {seat} is not a design seat with a next one "
                         f"({design_seats[0]}..{design_seats[-2]})")  # fmt: skip
    i = lay.seat_index(seat)
    spacing = float(lay.x[i + 1] - lay.x[i])
    x0 = lay.x[i] + (0.5 * spacing if at == "midspan" else 0.0)
    a, b = 2 * _rail_node(track, x0), 2 * _rail_node(track, x0 + spacing)
    K, C, M = linearised(track, self_weight_equilibrium(track))
    load = np.zeros(track.n_dof, complex)
    load[a] = 1.0
    hp, ht = np.empty(f.size, complex), np.empty(f.size, complex)
    for k, fk in enumerate(f):
        w = 2 * math.pi * fk
        u = spla.spsolve(sp.csc_matrix(K - w * w * M + 1j * w * C), load)
        hp[k], ht[k] = u[a], u[b]
    rail = design.rail
    timo = (rail.shear_flexibility, rail.rotary_inertia) if rail_beam == "timoshenko" else ()
    f_pp = pinned_pinned_frequency(spacing, rail.bending_stiffness, rail.mass_per_length, *timo)
    return Receptance(f, hp, ht, int(seat), at, float(x0), float(x0 + spacing), f_pp,
                      _resonances(f, hp, f_pp, at), rail_beam)  # fmt: skip
