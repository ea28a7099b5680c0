"""Design rules: eq. (1) transition length, eq. (14) HBL bedding modulus, eq. (17) pads."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .errors import InputError
from .evaluation.limits import din_minimum_transition_length
from .model.design import Design, Pad
from .model.limits import check_limit
from .static.equilibrium import loaded_equilibrium, self_weight_equilibrium
from .track.assembly import ModelOptions, build_track
from .track.components import hbl_bedding_modulus
from .track.sections import BallastedSection

__all__ = [
    "din_minimum_transition_length",
    "hbl_bedding_modulus",
    "eq17_target_deflections",
    "uniform_track",
    "point_load_deflection",
    "pad_stiffness_for_deflection",
    "PadDesign",
    "design_pads",
    "pad_deflection_curves",
    "DISSERTATION_END_DEFLECTIONS",
]


# --- rail-seat stiffness design, §6.5.2 -------------------------------------------------


#: Static deflections of the ballasted (open) and ballastless track of §5.3 [m].
DISSERTATION_END_DEFLECTIONS = (1.02e-3, 1.57e-3)


def eq17_target_deflections(n: int, s_ballasted: float, s_ballastless: float) -> np.ndarray:
    """Target static deflection of each transition subsection [m], eq. (17).

    Parameters
    ----------
    n : number of subsections [-]
    s_ballasted, s_ballastless : static deflections of the two track forms [m]

    Returns
    -------
    s_i for i = 1..n, counted from the ballasted side (i = 1 is next to the
    ballasted track, the dissertation's 'subsection n'; chapter 6 numbers the
    subsections the other way, from the ballastless track).

    Notes
    -----
    Eq. (17): s_i = s_b + (s_bl - s_b) i / (n + 1), the total deflection difference
    shared equally among the n + 1 steps.
    """
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise InputError("subsections: must be a whole number >= 1")
    if not (s_ballasted > 0 and s_ballastless > 0):
        raise InputError("end deflections: must be positive")
    i = np.arange(1, n + 1)
    return s_ballasted + (s_ballastless - s_ballasted) * i / (n + 1)


def uniform_track(
    pad_stiffness: float,
    bedding_modulus: float,
    template: BallastedSection | None = None,
    n_bays: int = 60,
) -> Design:
    """A long uniform ballasted track for the point-load model of §5.3 / §6.5.2.

    Parameters
    ----------
    pad_stiffness : rail pad stiffness [N/m]
    bedding_modulus : subgrade bedding modulus [N/m^3]
    template : ballasted section giving every property but the pad stiffness and the
        bedding modulus; None: the defaults of :class:`BallastedSection`, 65 kN/mm pads
    n_bays : length of the track in seat spacings [-]
    """
    t = template or BallastedSection(pad=Pad(65e6), length=36.0)
    sec = replace(
        t,
        pad=replace(t.pad, stiffness=pad_stiffness),
        subgrade=replace(t.subgrade, bedding_modulus=bedding_modulus),
        length=n_bays * t.seat_spacing,
        start=None,
        name="uniform track",
    )
    return Design(sections=[sec], name="uniform track")


def point_load_deflection(
    pad_stiffness: float,
    bedding_modulus: float,
    load: float = 95.6e3,
    template: BallastedSection | None = None,
) -> float:
    """Elastic rail deflection under a point load over the middle seat [m] (§6.5.2).

    Self-weight first, then the point load over the seat in the middle of the track;
    the deflection is the difference (eq. 15).

    Parameters
    ----------
    pad_stiffness : rail pad stiffness [N/m]
    bedding_modulus : subgrade bedding modulus [N/m^3]
    load : point load [N]
    template : ballasted section giving every property but the pad stiffness and the
        bedding modulus; None: the defaults of :class:`BallastedSection`, 65 kN/mm pads

    Notes
    -----
    The track stiffness of eq. (15) is the load over this deflection.
    """
    system = build_track(
        uniform_track(pad_stiffness, bedding_modulus, template), ModelOptions(elements_per_bay=1)
    )
    lay = system.layout
    mid = int(np.flatnonzero(lay.in_design)[lay.in_design.sum() // 2])
    base = self_weight_equilibrium(system)
    st = loaded_equilibrium(system, base, [(lay.x[mid], load)])
    return float(st.rail[mid] - base.rail[mid])


def pad_stiffness_for_deflection(
    target: float,
    bedding_modulus: float,
    load: float = 95.6e3,
    template: BallastedSection | None = None,
    bracket: tuple[float, float] = (1e6, 1e10),
) -> float:
    """Rail pad stiffness [N/m] giving a target static deflection [m] (§6.5.2, step 3).

    A root search (Brent) on the point-load model replaces reading Fig. 6-23.

    Parameters
    ----------
    target : target static deflection [m]
    bedding_modulus : subgrade bedding modulus [N/m^3]
    load : point load [N]
    template : ballasted section giving every property but the pad stiffness and the
        bedding modulus; None: the defaults of :class:`BallastedSection`, 65 kN/mm pads
    bracket : lowest and highest pad stiffness searched [N/m]

    Raises
    ------
    InputError
        When no pad stiffness in ``bracket`` reaches the target.
    """

    def f(k):
        return point_load_deflection(k, bedding_modulus, load, template) - target

    lo, hi = bracket
    f_lo, f_hi = f(lo), f(hi)
    if f_lo < 0 or f_hi > 0:
        raise InputError(
            f"target deflection {target * 1e3:.3f} mm: not reachable with pads between "
            f"{lo / 1e6:g} and {hi / 1e6:g} kN/mm on {bedding_modulus / 1e9:g} N/mm^3 "
            f"(deflections {(f_hi + target) * 1e3:.3f} to {(f_lo + target) * 1e3:.3f} mm)"
        )
    from scipy.optimize import brentq  # here: scipy.optimize imports slowly

    return brentq(f, lo, hi, xtol=1.0, rtol=1e-8)


@dataclass(frozen=True)
class PadDesign:
    """Result of the rail-seat stiffness design, counted from the ballasted side."""

    target_deflection: np.ndarray  #: eq. (17) [m]
    bedding_modulus: np.ndarray  #: [N/m^3]
    pad_stiffness: np.ndarray  #: [N/m]
    load: float  #: [N]


def design_pads(
    n: int,
    bedding_modulus: list[float] | np.ndarray,
    s_ballasted: float = DISSERTATION_END_DEFLECTIONS[0],
    s_ballastless: float = DISSERTATION_END_DEFLECTIONS[1],
    load: float = 95.6e3,
    template: BallastedSection | None = None,
) -> PadDesign:
    """Pad stiffness of each of n subsections for a uniform deflection change (§6.5.2).

    Parameters
    ----------
    n : number of subsections [-]
    bedding_modulus : subgrade bedding modulus of each subsection from the ballasted
        side, one value for all or n values [N/m^3]
    s_ballasted, s_ballastless : static deflections of the two track forms [m]
    load : point load [N]
    template : ballasted section giving every property but the pad stiffness and the
        bedding modulus; None: the defaults of :class:`BallastedSection`, 65 kN/mm pads

    Notes
    -----
    The target deflections are those of eq. (17), see :func:`eq17_target_deflections`;
    each pad stiffness comes from :func:`pad_stiffness_for_deflection`.
    """
    check_limit("subsections", n, "subsections", "one root search per subsection")
    k = np.broadcast_to(np.asarray(bedding_modulus, float), (n,)).copy()
    if np.any(k <= 0):
        raise InputError("bedding modulus: must be positive")
    s = eq17_target_deflections(n, s_ballasted, s_ballastless)
    pads = np.array([pad_stiffness_for_deflection(si, ki, load, template) for si, ki in zip(s, k)])
    return PadDesign(target_deflection=s, bedding_modulus=k, pad_stiffness=pads, load=load)


def pad_deflection_curves(
    pads: np.ndarray,
    bedding_moduli: list[float],
    load: float = 95.6e3,
    template: BallastedSection | None = None,
) -> np.ndarray:
    """Static deflection for each bedding modulus (rows) and pad stiffness (cols).

    The curves of Fig. 6-23.

    Parameters
    ----------
    pads : rail pad stiffnesses [N/m]
    bedding_moduli : subgrade bedding moduli [N/m^3]
    load : point load [N]
    template : ballasted section giving every property but the pad stiffness and the
        bedding modulus; None: the defaults of :class:`BallastedSection`, 65 kN/mm pads

    Returns
    -------
    deflection : static deflection, shape (len(bedding_moduli), len(pads)) [m]
    """
    return np.array(
        [[point_load_deflection(p, b, load, template) for p in pads] for b in bedding_moduli]
    )
