"""Loads on the track's components in a train run, against their limits.

From the sleeper-support force F of each ballasted seat (the largest under any wheel,
``PassResult.peak_contact_force``): the pressure on the ballast under the sleeper,
F / (l_e l_b), and the stress on the subgrade, F spread from the bearing area at a
stated angle through the ballast and the sub-ballast
(:mod:`tracktransition.track.load_spread`, the 2:1 method by default, or the spread of
the design's subgrade settlement law). The rail's bending moment over the monitored
seats comes from the beam model (``PassResult.rail_moment``), the rail-seat force of
each seat, the force through its rail pad k (u_r - u_s) + c (u_r' - u_s'), from the
kernels' peak under any wheel (``PassResult.peak_seat_force``).

Each load is reported against a limit of the catalogue's reference table
``component-limits`` (its source beside it), or without one where no source could be
cited there: the rail bending stress needs the rail's section modulus, which the rail
profile table does not have, so the moment is reported and not the stress; the
rail-seat force is reported without a limit (the table says why).

Under a static wheel load Q on a uniformly supported track the rail-seat forces sum to
Q, and the largest is that of an infinite rail on discrete springs
(:func:`discrete_support_seat_force`), which tends to Zimmermann's Q a / (2 L),
L = (4 EI a / k)^(1/4), for a bay short against L (:func:`zimmermann_seat_force`;
tests/dynamics/test_rail_seat_force.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import catalog
from ..track.layout import resolve_layout
from ..track.load_spread import TWO_TO_ONE, bedding_column
from ..units import to_si
from .summaries import Summary, figure

__all__ = [
    "ComponentLimit",
    "COMPONENT_LIMITS",
    "ComponentLoads",
    "component_loads",
    "characteristic_length",
    "zimmermann_seat_force",
    "discrete_support_seat_force",
]


@dataclass(frozen=True)
class ComponentLimit:
    """One row of the reference table ``component-limits``.

    Attributes
    ----------
    name : the load it limits
    label : what the load is
    value : the limit [Pa; N m for the moment, N for the rail-seat force]; None where
        it is the soil's strength or none was cited
    source : where it comes from (or why there is none)
    """

    name: str
    label: str
    value: float | None
    source: str


#: The unit of each limit whose load is not a stress.
_LIMIT_UNITS = {"rail_moment": "N*m", "rail_seat_force": "N"}


def _read_limits() -> dict[str, ComponentLimit]:
    rows = catalog.read("reference", "component-limits")["limits"]
    out = {}
    for r in rows:
        v = r.get("value")
        unit = _LIMIT_UNITS.get(r["name"], "Pa")
        value = None if v is None or v == "compressive_strength" else to_si(v, unit)
        out[r["name"]] = ComponentLimit(r["name"], r["label"], value, r["source"])
    return out


#: The limits by load name, from the catalogue's ``component-limits`` table.
COMPONENT_LIMITS: dict[str, ComponentLimit] = _read_limits()


@dataclass(frozen=True)
class ComponentLoads(Summary):
    """The largest component loads of one train run, where they are, their limits and
    the load over the limit (None without a limit)."""

    ballast_pressure_kPa: float = figure(
        "kPa",
        "largest pressure on the ballast under a sleeper (force over the bearing area)",
        label="largest ballast pressure under the sleeper",
    )
    ballast_pressure_at_m: float = figure("m", "x of its seat", label="largest ballast pressure at")
    ballast_pressure_limit_kPa: float | None = figure(
        "kPa", "its limit (reference table component-limits)", label="ballast pressure limit"
    )
    ballast_pressure_utilisation: float | None = figure(
        "", "the pressure over its limit", label="ballast pressure over its limit"
    )
    subgrade_stress_kPa: float = figure(
        "kPa",
        "largest stress on the subgrade (the sleeper force spread through the ballast "
        "and sub-ballast)",
        label="largest stress on the subgrade",
    )
    subgrade_stress_at_m: float = figure("m", "x of its seat", label="largest subgrade stress at")
    subgrade_stress_limit_kPa: float | None = figure(
        "kPa",
        "its limit: the soil's compressive strength (the design's subgrade law)",
        label="subgrade stress limit",
    )
    subgrade_stress_utilisation: float | None = figure(
        "", "the stress over its limit", label="subgrade stress over its limit"
    )
    max_rail_moment_kN_m: float = figure(
        "kN*m",
        "largest rail bending moment over the monitored seats (no limit cited)",
        label="largest rail bending moment",
    )
    spread_angle_degree: float = figure(
        "degree", "angle of the load spread from the vertical", label="load spread angle"
    )
    subballast_thickness_m: float = figure(
        "m", "sub-ballast the load spread through below the ballast", label="sub-ballast"
    )
    rail_seat_force_kN: float = figure(
        "kN",
        "largest rail-seat force: the force through a seat's rail pad, its spring and "
        "damper (no limit cited; NaN with a modal rail, which records none)",
        label="largest rail-seat force",
    )
    rail_seat_force_at_m: float = figure("m", "x of its seat", label="largest rail-seat force at")


def _ratio(value: float, limit: float | None) -> float | None:
    return None if limit is None else value / limit


def _subgrade_law(design):
    law = design.settlement
    return getattr(law, "subgrade", law) if law is not None else None


def component_loads(r, design) -> ComponentLoads:
    """The largest component loads of train run ``r`` over ``design``.

    The spread to the subgrade is that of the design's subgrade settlement law
    (its ``spread_angle`` and ``subballast_thickness``) where it has one, else the
    2:1 method straight below the ballast.

    Parameters
    ----------
    r : the train run (:class:`~tracktransition.dynamics.run.PassResult`)
    design : the design it ran over (the one the run's seats were resolved from)

    Returns
    -------
    loads : the largest loads, where they are and their limits
    """
    layout = resolve_layout(design)
    design_rows = np.flatnonzero(layout.in_design)
    ballasted = layout.has_ballast[design_rows] & layout.has_sleeper[design_rows]
    peak = np.asarray(r.peak_contact_force, float).max(axis=1)  # per design seat [N]
    sub = _subgrade_law(design)
    angle = getattr(sub, "spread_angle", TWO_TO_ONE)
    h_sb = getattr(sub, "subballast_thickness", 0.0)
    x = layout.x[design_rows]
    area = np.where(ballasted, layout.sleeper_area[design_rows], 1.0)
    pressure = np.where(ballasted, peak / area, -np.inf)
    i = int(np.argmax(pressure))
    stress, j = np.nan, 0
    if ballasted.any():
        rows = design_rows[ballasted]
        col = bedding_column(design, layout, rows)
        s = col.pressure(peak[ballasted], col.ballast_thickness + h_sb, angle)
        s = np.where(np.isnan(s), -np.inf, s)  # a plug-in section without a sleeper on ballast
        k = int(np.argmax(s))
        stress, j = float(s[k]), int(np.flatnonzero(ballasted)[k])
    p_lim = COMPONENT_LIMITS["ballast_pressure"].value
    s_lim = getattr(sub, "compressive_strength", None)
    p_max = float(pressure[i]) if ballasted.any() else np.nan
    seat, seat_at = _rail_seat_force(r, x)
    return ComponentLoads(
        ballast_pressure_kPa=p_max / 1e3,
        ballast_pressure_at_m=float(x[i]),
        ballast_pressure_limit_kPa=None if p_lim is None else p_lim / 1e3,
        ballast_pressure_utilisation=_ratio(p_max, p_lim),
        subgrade_stress_kPa=stress / 1e3,
        subgrade_stress_at_m=float(x[j]),
        subgrade_stress_limit_kPa=None if s_lim is None else s_lim / 1e3,
        subgrade_stress_utilisation=_ratio(stress, s_lim),
        max_rail_moment_kN_m=float(np.abs(r.rail_moment).max(initial=0.0)) / 1e3,
        spread_angle_degree=math.degrees(angle),
        subballast_thickness_m=float(h_sb),
        rail_seat_force_kN=seat / 1e3,
        rail_seat_force_at_m=seat_at,
    )


def _rail_seat_force(r, x: np.ndarray) -> tuple[float, float]:
    """The largest rail-seat force of run ``r`` [N] and x of its seat [m] (NaN where
    the run recorded none: a modal rail)."""
    f = np.asarray(r.peak_seat_force, float)
    if f.size == 0 or np.isnan(f).all():
        return math.nan, math.nan
    per_seat = np.nanmax(f, axis=1)
    k = int(np.nanargmax(per_seat))
    return float(per_seat[k]), float(x[k])


def characteristic_length(spacing: float, stiffness: float, ei: float) -> float:
    """The characteristic length L = (4 EI a / k)^(1/4) of a rail on seats [m].

    Parameters
    ----------
    spacing : seat spacing a [m]
    stiffness : vertical stiffness k of one seat (pad and support in series) [N/m]
    ei : the rail's bending stiffness [N m^2]
    """
    return (4.0 * ei * spacing / stiffness) ** 0.25


def zimmermann_seat_force(load: float, spacing: float, stiffness: float, ei: float) -> float:
    """Zimmermann's largest rail-seat force Q a / (2 L) under a static load Q [N].

    The seats smeared into a continuous (Winkler) foundation k / a: the beam on an
    elastic foundation's deflection under the load, Q / (2 (k / a) L), times k.

    Parameters
    ----------
    load : wheel load Q [N]
    spacing, stiffness, ei : as :func:`characteristic_length`

    References
    ----------
    Zimmermann, H. (1888). Die Berechnung des Eisenbahnoberbaues. Berlin: Ernst & Sohn.
    """
    return load * spacing / (2.0 * characteristic_length(spacing, stiffness, ei))


def discrete_support_seat_force(load: float, spacing: float, stiffness: float, ei: float) -> float:
    """The largest rail-seat force under a static load Q over a seat of an infinite
    Euler-Bernoulli rail on springs k at spacing a [N].

    Notes
    -----
    The rail's receptance sampled at the seats, in the wavenumber theta of the seat
    index, is S(theta) = (a^3 / EI) sum_m (theta + 2 pi m)^-4 = (a^3 / EI) (1 + 2
    cos^2(theta/2)) / (48 sin^4(theta/2)); the seat forces are F(theta) = Q k S / (1 +
    k S), with k S = (a / L)^4 (1 + 2 cos^2(theta/2)) / (12 sin^4(theta/2)). They sum
    to F(0) = Q; the one under the load is

        F_0 = (Q / 2 pi) int_{-pi}^{pi} k S / (1 + k S) dtheta.

    Its limit for a / L -> 0 is :func:`zimmermann_seat_force`; the theta^2 terms of
    k S cancel, so the two differ by a term of order (a / L)^4.

    Parameters
    ----------
    load : wheel load Q [N]
    spacing, stiffness, ei : as :func:`characteristic_length`
    """
    r = (spacing / characteristic_length(spacing, stiffness, ei)) ** 4

    def share(theta: float) -> float:
        s4 = math.sin(theta / 2) ** 4
        if s4 == 0.0:
            return 1.0
        ks = r * (1 + 2 * math.cos(theta / 2) ** 2) / (12 * s4)
        return ks / (1 + ks)

    from scipy.integrate import quad  # here: scipy.integrate imports slowly

    value, _ = quad(share, -math.pi, math.pi, points=[0.0], epsabs=1e-14, epsrel=1e-13)
    return load * value / (2 * math.pi)
