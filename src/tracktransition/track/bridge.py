"""Bridge and culvert transitions: a bridge deck, an abutment and an approach slab.

A bridge deck and an approach slab are beams under the track: the track's support at
each rail seat over them (the ballast-subgrade spring of eq. 34 for ballasted track,
the slab layer or the lumped spring otherwise) rests on a beam node under the seat
instead of the ground (:class:`~tracktransition.track.layout.DeckLayout`), and the
beam rests on bearings, a hinge or a foundation. Both are components, not sections:
the track on a bridge is ordinary ballasted or ballastless track (any section type,
with its pads, sleepers, ballast and under-ballast mats), and the beam is what lies
under it, placed by its own start and end as the auxiliary rail is.

All beam properties are given per track (both rails), as a bridge engineer states
them; the half-track model carries half of the bending stiffness, the mass, the
bearing and foundation stiffnesses. The defaults are typical values of practice, not
values of the dissertation (see docs/model.md, "Bridges and culverts").
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator
from pydantic.dataclasses import dataclass

from ..model.design import (
    COMPONENTS,
    CONFIG,
    POSITION_TOL,
    Component,
    Damping,
    PositiveBedding,
    PositiveLength,
    PositiveStiffness,
)
from ..units import Quantity
from .layout import DeckLayout

__all__ = [
    "BridgeDeck",
    "ApproachSlab",
    "Abutment",
    "simply_supported_frequency",
    "DECK_SURFACE_BEDDING",
]

#: Bedding modulus under the ballast on a concrete deck, slab or abutment [N/m^3]: the
#: concrete is all but rigid next to the ballast (a 0.3 m slab of E = 30 kN/mm^2 in
#: compression gives 1e11 N/m^3); 10 N/mm^3 keeps the spring a hundred times stiffer
#: than the ballast pyramid of eqs. (31)-(33) and the matrices well conditioned.
DECK_SURFACE_BEDDING = 1.0e10

BendingStiffness = Annotated[Quantity("N*m^2", "MN*m^2"), Field(gt=0)]
MassPerLength = Annotated[Quantity("kg/m", "t/m"), Field(gt=0)]
DampingRatio = Annotated[float, Field(ge=0, le=0.2)]


def simply_supported_frequency(span: float, bending_stiffness: float, mass: float) -> float:
    """First natural frequency of a simply supported Euler-Bernoulli beam [Hz].

    Parameters
    ----------
    span : span length L [m]
    bending_stiffness : EI [N m^2]
    mass : mass per length m [kg/m]

    Notes
    -----
    f1 = pi / (2 L^2) sqrt(EI / m) (Fryba 1999, eq. 1.29 with j = 1).

    References
    ----------
    L. Fryba, Vibration of solids and structures under moving loads, 3rd ed., Thomas
    Telford, 1999.
    """
    return math.pi / (2.0 * span**2) * math.sqrt(bending_stiffness / mass)


def _beam_nodes(seat_x: np.ndarray, a: float, b: float) -> np.ndarray:
    """Nodes of a beam over [a, b]: its ends and the seats on it, a seat within
    ``POSITION_TOL`` of an end sharing its node [m]."""
    inner = seat_x[(seat_x > a + POSITION_TOL) & (seat_x < b - POSITION_TOL)]
    return np.concatenate([[a], inner, [b]])


def _nodes_at(x: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Index of the node of ``x`` nearest each position ``at`` [-]."""
    return np.abs(np.asarray(at, float)[:, None] - x[None, :]).argmin(axis=1)


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class BridgeDeck(Component):
    """Bridge deck under the track: simply supported spans (or one continuous beam) on
    bearings, an Euler-Bernoulli beam with a node under every rail seat on it.

    ``spans`` are the span lengths from ``start`` (empty: one span from ``start`` to
    ``end``); each span is simply supported on a bearing line at each end, or, with
    ``continuous``, one beam runs over every bearing line. Each bearing line is a
    vertical spring-damper to the ground (the abutments and piers are rigid). At the
    ballasted seats on the deck the bedding modulus below the ballast becomes
    ``bedding_modulus`` (the deck's concrete surface; a ``subgrade`` or
    ``under_ballast_mat`` component after this one changes it as on earthworks), and
    the ballast-subgrade spring of eq. (34) then joins the ballast to the deck. A
    ballastless or spring section on the deck keeps its own support layer, which then
    rests on the deck.
    """

    bending_stiffness: BendingStiffness
    mass_per_length: MassPerLength
    type: Literal["bridge_deck"] = "bridge_deck"
    name: str = "bridge deck"
    spans: tuple[PositiveLength, ...] = ()
    continuous: bool = False
    #: vertical stiffness of one bearing line (all bearings under the track): two
    #: laminated elastomeric bearings of about 2 500 kN/mm each [N/m]
    bearing_stiffness: PositiveStiffness = 5.0e9
    bearing_damping: Damping = 0.0
    #: damping ratio of the first bending mode: EN 1991-2, Table 6.6, prestressed
    #: concrete of 20 m span or more (1.0 %); as mass-proportional damping [-]
    damping_ratio: DampingRatio = 0.01
    bedding_modulus: PositiveBedding = DECK_SURFACE_BEDDING
    #: built with a precamber that the dead load (deck and track) takes out, so that
    #: the deck is level under self-weight; False: built straight, it sags under it
    camber: bool = True

    requires_seats = False

    @model_validator(mode="after")
    def _spans(self):
        if self.spans and abs(sum(self.spans) - (self.end - self.start)) > 1e3 * POSITION_TOL:
            raise ValueError(
                f"spans: they add up to {sum(self.spans):g} m, but the deck from {self.start:g} "
                f"to {self.end:g} m is {self.end - self.start:g} m long"
            )
        return self

    @property
    def span_bounds(self) -> list[tuple[float, float]]:
        """(start, end) of every span [m]."""
        lengths = self.spans or (self.end - self.start,)
        ends = self.start + np.cumsum(lengths)
        ends[-1] = self.end
        starts = np.concatenate([[self.start], ends[:-1]])
        return list(zip(starts.tolist(), ends.tolist()))

    def first_frequency(self) -> float:
        """First bending frequency of the longest span, simply supported, bare deck [Hz].

        Notes
        -----
        :func:`simply_supported_frequency`; the track's mass and the bearings' give
        lower values in the assembled model.
        """
        span = max(b - a for a, b in self.span_bounds)
        return simply_supported_frequency(span, self.bending_stiffness, self.mass_per_length)

    def apply(self, seats, mask) -> None:
        """Lay the deck's spans under the seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)

        Notes
        -----
        Fails (:class:`~tracktransition.track.layout.LayoutError`) when a span carries
        fewer than two rail seats.
        """
        seats.support_bedding[mask & seats.has_ballast] = self.bedding_modulus
        spans = self.span_bounds
        beams = [(spans[0][0], spans[-1][1])] if self.continuous else spans
        for a, b in beams:
            idx = np.flatnonzero(
                mask & (seats.x > a + POSITION_TOL) & (seats.x <= b + POSITION_TOL)
            )
            if idx.size < 2:
                seats.fail(f"the span from {a:g} to {b:g} m carries fewer than two rail seats")
            name = self.name if len(beams) == 1 else f"{self.name} ({a:g}-{b:g} m)"
            seats.add_deck(self._beam(name, seats.x, idx, a, b))

    def _beam(self, name: str, seat_x: np.ndarray, idx: np.ndarray, a: float, b: float):
        """The half track's share of one beam over [a, b] carrying the seats ``idx``."""
        x = _beam_nodes(seat_x[idx], a, b)
        lines = [
            e
            for span in self.span_bounds
            for e in span
            if a - POSITION_TOL <= e <= b + POSITION_TOL
        ]
        node = np.unique(_nodes_at(x, np.asarray(lines)))
        # mass-proportional: zeta at f1, less above, and no limit on an explicit step
        # (stiffness-proportional damping of the deck's stiff high modes would bind it)
        alpha = 4.0 * math.pi * self.damping_ratio * self.first_frequency()
        return DeckLayout(
            name=name,
            x=x,
            seats=idx,
            seat_node=_nodes_at(x, seat_x[idx]),
            bending_stiffness=0.5 * self.bending_stiffness,
            mass_per_length=0.5 * self.mass_per_length,
            rayleigh_alpha=alpha,
            rayleigh_beta=0.0,
            support_node=node,
            support_k=np.full(node.size, 0.5 * self.bearing_stiffness),
            support_c=np.full(node.size, 0.5 * self.bearing_damping),
            foundation_k=0.0,
            foundation_c=0.0,
            camber=self.camber,
        )


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class ApproachSlab(Component):
    """Approach slab: a concrete slab on the backfill, hinged at the abutment.

    An Euler-Bernoulli beam under the track from ``start`` to ``end`` with a node under
    every rail seat on it; at the abutment end (``hinge``: "end" or "start") it rests
    on the abutment's corbel, a stiff vertical spring with the rotation free; along its
    length on the backfill, a Winkler foundation of the backfill's bedding modulus over
    the slab's width. At the ballasted seats on it the bedding below the ballast becomes the
    slab's concrete surface (``bedding_modulus``), as on a bridge deck.

    Defaults: a 0.30 m thick, 4.0 m wide C30/37 slab (E = 33 kN/mm^2: EI = 330 MN m^2,
    3.0 t/m per track), a backfill of 0.10 N/mm^3; typical values, not from the
    dissertation.
    """

    type: Literal["approach_slab"] = "approach_slab"
    name: str = "approach slab"
    hinge: Literal["start", "end"] = "end"
    bending_stiffness: BendingStiffness = 3.3e8
    mass_per_length: MassPerLength = 3000.0
    width: PositiveLength = 4.0
    backfill_bedding: PositiveBedding = 1.0e8
    #: damping of the backfill per slab area [N s/m^3]: the subgrade damping of
    #: Appendix 3-3 (31.15 kN s/m per seat on about 0.9 m^2)
    backfill_damping: Annotated[Quantity("N*s/m^3", "kN*s/m^3"), Field(ge=0)] = 3.5e4
    hinge_stiffness: PositiveStiffness = 5.0e9
    bedding_modulus: PositiveBedding = DECK_SURFACE_BEDDING

    requires_seats = False

    def apply(self, seats, mask) -> None:
        """Lay the slab under the seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)

        Notes
        -----
        Fails (:class:`~tracktransition.track.layout.LayoutError`) when fewer than two
        rail seats lie on the slab.
        """
        idx = np.flatnonzero(mask)
        if idx.size < 2:
            seats.fail("an approach slab must carry at least two rail seats")
        seats.support_bedding[mask & seats.has_ballast] = self.bedding_modulus
        x = _beam_nodes(seats.x[idx], self.start, self.end)
        half_width = 0.5 * self.width
        hinge = np.array([x.size - 1 if self.hinge == "end" else 0])
        seats.add_deck(
            DeckLayout(
                name=self.name,
                x=x,
                seats=idx,
                seat_node=_nodes_at(x, seats.x[idx]),
                bending_stiffness=0.5 * self.bending_stiffness,
                mass_per_length=0.5 * self.mass_per_length,
                rayleigh_alpha=0.0,
                rayleigh_beta=0.0,
                support_node=hinge,
                support_k=np.array([0.5 * self.hinge_stiffness]),
                support_c=np.zeros(1),
                foundation_k=self.backfill_bedding * half_width,
                foundation_c=self.backfill_damping * half_width,
            )
        )


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class Abutment(Component):
    """Abutment: the stiff end of the earthworks, where the track lies on concrete.

    At the ballasted seats in range the bedding modulus below the ballast becomes that
    of the abutment's concrete (``bedding_modulus``); the ballast on it still settles.
    """

    type: Literal["abutment"] = "abutment"
    name: str = "abutment"
    bedding_modulus: PositiveBedding = DECK_SURFACE_BEDDING

    def apply(self, seats, mask) -> None:
        """Set the abutment's bedding modulus at the ballasted seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)
        """
        seats.support_bedding[mask & seats.has_ballast] = self.bedding_modulus
