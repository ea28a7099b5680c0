"""The built-in component types: what each one is and how it changes the rail seats.

A component is placed by its own ``start`` and ``end`` [m] and changes the seats in
(start, end] (:meth:`apply`, working on a
:class:`~tracktransition.track.layout.SeatEditor`). A new component type is one class
like these, deriving from :class:`~tracktransition.model.design.Component`, decorated
with ``@COMPONENTS.register``; a design file then names it by its ``type``.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator
from pydantic.dataclasses import dataclass

from ..model.design import (
    COMPONENTS,
    CONFIG,
    Component,
    Damping,
    Fastening,
    Length,
    PositiveBedding,
    PositiveLength,
    PositiveModulus,
    PositiveStiffness,
    Rail,
)
from ..units import Quantity
from .layout import AuxRailLayout

__all__ = [
    "AuxiliaryRail",
    "BoundLayer",
    "UnderSleeperPad",
    "GluedBallast",
    "UnderBallastMat",
    "SubgradeSupport",
    "PrescribedGap",
    "GradedSubgrade",
    "GradedPads",
    "SeatScatter",
    "hbl_bedding_modulus",
    "graded",
]


def graded(x: np.ndarray, start: float, end: float, a: float, b: float, shape: str) -> np.ndarray:
    """A value graded from ``a`` at ``start`` to ``b`` at ``end``, seat by seat.

    Parameters
    ----------
    x : seat positions [m]
    start, end : the range [m]
    a, b : the values at its ends
    shape : "linear", or "cosine" (a half cosine: no kink at either end)
    """
    xi = np.clip((x - start) / (end - start), 0.0, 1.0)
    if shape == "cosine":
        xi = 0.5 * (1.0 - np.cos(np.pi * xi))
    return a + (b - a) * xi


def hbl_bedding_modulus(e1: float, e2: float, h1: float) -> float:
    """Equivalent bedding modulus of a bound layer on the subgrade [N/m^3], eq. (14).

    Parameters
    ----------
    e1 : modulus of the bound layer (HBL) [Pa]
    e2 : modulus of the frost-protection layer and subgrade [Pa]
    h1 : thickness of the bound layer [m]

    Notes
    -----
    Eq. (14): k = E2 / (0.9 h1 (E1/E2)^(1/3)), multi-layer theory (Freudenstein 2020a);
    10000 / 100 N/mm^2 and 150 mm give 0.16 N/mm^3.
    """
    return e2 / (0.9 * h1 * (e1 / e2) ** (1.0 / 3.0))


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class AuxiliaryRail(Component):
    """Auxiliary (guard) rail as a second beam, tied to the sleepers in its range.

    Adds a non-linear element per seat: the fastening's piecewise-linear curve
    between the auxiliary rail and the sleeper.
    """

    type: Literal["auxiliary_rail"] = "auxiliary_rail"
    name: str = "auxiliary rail"
    rail: Rail = Rail()
    fastening: Fastening = Fastening()

    requires_seats = False

    def apply(self, seats, mask) -> None:
        """Add the auxiliary rail, fastened to the seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)

        Notes
        -----
        Fails (:class:`~tracktransition.track.layout.LayoutError`) when fewer than two
        rail seats lie in the range.
        """
        idx = np.flatnonzero(mask)
        if idx.size < 2:
            seats.fail("an auxiliary rail must span at least two rail seats")
        r, f = self.rail, self.fastening
        seats.add_aux_rail(
            AuxRailLayout(
                name=self.name,
                start=self.start,
                end=self.end,
                seats=idx,
                youngs_modulus=r.youngs_modulus,
                second_moment=r.second_moment,
                mass_per_length=r.mass_per_length,
                rayleigh_alpha=r.rayleigh_alpha,
                rayleigh_beta=r.rayleigh_beta,
                curve_deflection=np.asarray(f.deflection, float),
                curve_force=np.asarray(f.force, float),
            )
        )


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class BoundLayer(Component):
    """Hydraulically bonded layer (HBL) or other bound layer under the ballast.

    Replaces the subgrade bedding modulus at the ballasted seats in its range. If
    ``bedding_modulus`` is not given it follows eq. (14) from the layer modulus E1,
    the subgrade modulus E2 and the thickness h1.
    """

    type: Literal["bound_layer"] = "bound_layer"
    name: str = "HBL extension"
    bedding_modulus: PositiveBedding | None = None
    layer_modulus: PositiveModulus = 1.0e10
    subgrade_modulus: PositiveModulus = 1.0e8
    thickness: PositiveLength = 0.15

    @property
    def equivalent_bedding_modulus(self) -> float:
        """Bedding modulus used [N/m^3]: given, or eq. (14).

        Notes
        -----
        Eq. (14), see :func:`hbl_bedding_modulus`.
        """
        if self.bedding_modulus is not None:
            return self.bedding_modulus
        return hbl_bedding_modulus(self.layer_modulus, self.subgrade_modulus, self.thickness)

    def apply(self, seats, mask) -> None:
        """Set the bedding modulus of the ballasted seats ``mask`` (given, or eq. 14).

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)
        """
        seats.support_bedding[mask & seats.has_ballast] = self.equivalent_bedding_modulus


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class UnderSleeperPad(Component):
    """USP: spring (bedding modulus x sleeper contact area) between sleeper and ballast."""

    bedding_modulus: PositiveBedding
    type: Literal["under_sleeper_pad"] = "under_sleeper_pad"
    name: str = "USP"
    #: Factor on the ballast load for settlement (Loy 2008: -25 %).
    settlement_load_factor: Annotated[float, Field(gt=0, le=1)] = 0.75

    def apply(self, seats, mask) -> None:
        """Put the pad in series with the sleeper contact of the seats ``mask``.

        The settlement load factor of those seats is multiplied by
        ``settlement_load_factor``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)

        Notes
        -----
        Fails (:class:`~tracktransition.track.layout.LayoutError`) when the range covers
        seats without sleepers.
        """
        if (mask & ~seats.has_sleeper).any():
            seats.fail("under-sleeper pads need sleepers, but the range covers ballastless track")
        seats.contact_k[mask] = seats.series(
            seats.contact_k[mask], self.bedding_modulus * seats.sleeper_area[mask]
        )
        seats.settlement_load_factor[mask] *= self.settlement_load_factor


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class GluedBallast(Component):
    """Glued (polyurethane-bonded) ballast: stiffness unchanged (§5.2), settlement scaled."""

    type: Literal["glued_ballast"] = "glued_ballast"
    name: str = "glued ballast"
    settlement_factor: Annotated[float, Field(ge=0)] = 0.0

    def apply(self, seats, mask) -> None:
        """Scale the settlement factor of the ballasted seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)
        """
        seats.settlement_factor[mask & seats.has_ballast] *= self.settlement_factor


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class UnderBallastMat(Component):
    """Under-ballast mat: spring in series with the subgrade (§3.4.2).

    Its stiffness per seat is the bedding modulus times the pyramid base area of
    eq. (34), l_s (l_e + 2 h_b tan(alpha)), the area over which the subgrade works; on
    slab track, the slab area under the seat, in series with the slab layer.
    """

    bedding_modulus: PositiveBedding
    type: Literal["under_ballast_mat"] = "under_ballast_mat"
    name: str = "UBM"

    def apply(self, seats, mask) -> None:
        """Put the mat in series with the subgrade (ballast) or slab layer of the seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)

        Notes
        -----
        Fails (:class:`~tracktransition.track.layout.LayoutError`) when the range covers
        a lumped spring support.
        """
        ballast = mask & seats.has_ballast
        slab = mask & ~seats.has_ballast & (seats.slab_area > 0)
        if (mask & ~ballast & ~slab).any():
            seats.fail("an under-ballast mat needs ballast or a slab, not a lumped spring support")
        seats.mat_compliance[ballast] += 1.0 / (self.bedding_modulus * seats.subgrade_area[ballast])
        seats.contact_k[slab] = seats.series(
            seats.contact_k[slab], self.bedding_modulus * seats.slab_area[slab]
        )


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class SubgradeSupport(Component):
    """Subgrade bedding modulus over a range, replacing the section's (§3.4).

    Sets the bedding modulus E_f of eq. (34) (and, if given, the subgrade damping) at
    the ballasted seats in (start, end]; other seats are left as they are. This is
    what the calibration of §3.4 identifies per rail seat, so
    :func:`tracktransition.calibration.calibrated_design` writes one such component
    per run of equal moduli. Where several bedding components (``bound_layer``,
    ``subgrade``) cover a seat, the last in the list wins; an under-ballast mat stays
    in series with the result whatever the order.
    """

    bedding_modulus: PositiveBedding
    type: Literal["subgrade"] = "subgrade"
    name: str = "subgrade"
    damping: Damping | None = None

    def apply(self, seats, mask) -> None:
        """Set the bedding modulus (and damping, if given) of the ballasted seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)
        """
        m = mask & seats.has_ballast
        seats.support_bedding[m] = self.bedding_modulus
        if self.damping is not None:
            seats.subgrade_c[m] = self.damping


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class PrescribedGap(Component):
    """Prescribed under-sleeper gap at the seats in range.

    The opening between sleeper and support in the self-weight equilibrium (delta_sb
    of eq. 2), as in §3.3.
    """

    size: Annotated[Quantity("m", "mm"), Field(ge=0)]
    type: Literal["gap"] = "gap"
    name: str = "gap"

    def apply(self, seats, mask) -> None:
        """Add the gap to the prescribed gap of the seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)
        """
        seats.initial_gap[mask] += self.size


_Shape = Literal["linear", "cosine"]


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class GradedSubgrade(Component):
    """Subgrade whose bedding modulus changes seat by seat over a range (§6.8).

    The "subgrade with gradually increasing stiffness" that §6.8 suggests (after
    Freudenstein et al. 2015): the bedding modulus below the ballast goes from
    ``bedding_start`` at ``start`` to ``bedding_end`` at ``end``, linearly or as a
    half cosine, and replaces the section's at the ballasted seats in range. The
    settlement law then sees each seat's own modulus (with the log-linear gamma rule
    of :class:`~tracktransition.settlement.VarandasLaw` it settles accordingly).
    """

    bedding_start: PositiveBedding
    bedding_end: PositiveBedding
    type: Literal["graded_subgrade"] = "graded_subgrade"
    name: str = "graded subgrade"
    shape: _Shape = "linear"

    def apply(self, seats, mask) -> None:
        """Set the graded bedding modulus at the ballasted seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)
        """
        m = mask & seats.has_ballast
        k = graded(seats.x[m], self.start, self.end, self.bedding_start, self.bedding_end,
                   self.shape)  # fmt: skip
        seats.support_bedding[m] = k


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class GradedPads(Component):
    """Rail pads whose stiffness changes seat by seat over a range.

    The continuous counterpart of the three pad steps of the standard transition:
    the static pad stiffness goes from ``stiffness_start`` at ``start`` to
    ``stiffness_end`` at ``end`` (linearly or as a half cosine) at every seat in range;
    the pad damping stays the section's.
    """

    stiffness_start: PositiveStiffness
    stiffness_end: PositiveStiffness
    type: Literal["graded_pads"] = "graded_pads"
    name: str = "graded rail pads"
    shape: _Shape = "linear"

    def apply(self, seats, mask) -> None:
        """Set the graded pad stiffness at the seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)
        """
        k = graded(seats.x[mask], self.start, self.end, self.stiffness_start,
                   self.stiffness_end, self.shape)  # fmt: skip
        seats.pad_k[mask] = k


@COMPONENTS.register
@dataclass(frozen=True, config=CONFIG)
class SeatScatter(Component):
    """Seat-by-seat factors on the subgrade bedding modulus and on the settlement.

    What the uncertainty analysis draws for one sample: a random field of the bedding
    modulus along the track (``bedding_factor`` at positions ``x``) and the scatter of
    Varandas's gamma from sleeper to sleeper (``settlement_factor``, which multiplies
    gamma as glued ballast does). Each factor is interpolated linearly to the
    ballasted seats in range and multiplies what the sections and the components
    before this one set. An empty list leaves that quantity alone.
    """

    x: tuple[Length, ...]
    bedding_factor: tuple[Annotated[float, Field(gt=0, lt=1e3)], ...] = ()
    settlement_factor: tuple[Annotated[float, Field(ge=0, lt=1e3)], ...] = ()
    type: Literal["seat_scatter"] = "seat_scatter"
    name: str = "seat scatter"

    @model_validator(mode="after")
    def _lengths(self):
        n = len(self.x)
        if n < 2 or np.any(np.diff(self.x) <= 0):
            raise ValueError("x: at least two positions, increasing")
        for k in ("bedding_factor", "settlement_factor"):
            if getattr(self, k) and len(getattr(self, k)) != n:
                raise ValueError(f"{k}: one value per position in x ({n}), or none")
        return self

    def apply(self, seats, mask) -> None:
        """Multiply the bedding modulus and the settlement factor of the ballasted seats.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)
        """
        m = mask & seats.has_ballast
        x = np.asarray(self.x, float)
        if self.bedding_factor:
            seats.support_bedding[m] *= np.interp(seats.x[m], x, self.bedding_factor)
        if self.settlement_factor:
            seats.settlement_factor[m] *= np.interp(seats.x[m], x, self.settlement_factor)
