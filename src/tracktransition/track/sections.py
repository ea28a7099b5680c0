"""The built-in section types: ballasted track, ballastless (slab) track, a sleeper on
one lumped spring (§3.3). Each sets the properties of its rail seats.

A new section type is one class like these, deriving from
:class:`~tracktransition.model.design.Section`, decorated with
``@SECTIONS.register``; a design file then names it by its ``type``.
"""

from __future__ import annotations

from typing import Literal

from pydantic.dataclasses import dataclass

from ..model.design import (
    CONFIG,
    SECTIONS,
    Ballast,
    Length,
    Pad,
    PositiveLength,
    Section,
    SlabSupport,
    Sleeper,
    SpringSupport,
    Subgrade,
)
from .ballast import zhai_ballast_mass, zhai_ballast_stiffness, zhai_pyramid_base_width

__all__ = ["BallastedSection", "BallastlessSection", "SpringSection"]


@SECTIONS.register
@dataclass(frozen=True, config=CONFIG)
class BallastedSection(Section):
    """Ballasted track: pad, half sleeper, ballast pyramid, subgrade.

    Per seat: the sleeper-ballast contact of eq. (2) with the pyramid stiffness of
    eqs. (31)-(33), the vibrating ballast mass (eq. 30, see
    :func:`~tracktransition.track.ballast.zhai_ballast_mass`), the subgrade spring of
    eq. (34) on the pyramid base and the ballast shear springs between neighbours.
    """

    pad: Pad
    length: PositiveLength
    type: Literal["ballasted"] = "ballasted"
    name: str = "ballasted track"
    seat_spacing: PositiveLength = 0.6
    start: Length | None = None
    sleeper: Sleeper = Sleeper()
    ballast: Ballast = Ballast()
    subgrade: Subgrade = Subgrade()

    def apply(self, seats, mask) -> None:
        """Set pad, sleeper, ballast pyramid and subgrade of the seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the rail seats of this section (boolean, one per seat)
        """
        sl, b, ls = self.sleeper, self.ballast, self.seat_spacing
        seats.set(
            mask,
            pad_k=self.pad.stiffness,
            pad_c=self.pad.damping,
            sleeper_mass=sl.mass,
            contact_k=zhai_ballast_stiffness(
                ls, sl.effective_length, sl.width, b.thickness, b.angle, b.youngs_modulus
            ),
            contact_c=b.damping,
            has_ballast=True,
            has_sleeper=True,
            ballast_mass=zhai_ballast_mass(
                ls, sl.effective_length, sl.width, b.thickness, b.angle, b.density
            ),
            subgrade_area=ls * zhai_pyramid_base_width(sl.effective_length, b.thickness, b.angle),
            subgrade_c=self.subgrade.damping,
            support_bedding=self.subgrade.bedding_modulus,
            sleeper_area=sl.contact_area,
            shear_k=b.shear_stiffness,
            shear_c=b.shear_damping,
        )


@SECTIONS.register
@dataclass(frozen=True, config=CONFIG)
class BallastlessSection(Section):
    """Ballastless (slab) track: pad and rail seat on a stiff layer.

    The rail seat carries the layer over its seat spacing times the slab width and
    moves with that part of the slab (:class:`~tracktransition.model.design.SlabSupport`).
    """

    pad: Pad
    length: PositiveLength
    type: Literal["ballastless"] = "ballastless"
    name: str = "ballastless track"
    seat_spacing: PositiveLength = 0.65
    start: Length | None = None
    support: SlabSupport = SlabSupport()

    def apply(self, seats, mask) -> None:
        """Set pad and slab support of the seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the rail seats of this section (boolean, one per seat)
        """
        sup, ls = self.support, self.seat_spacing
        area = ls * sup.width
        seats.set(
            mask,
            pad_k=self.pad.stiffness,
            pad_c=self.pad.damping,
            sleeper_mass=sup.mass_per_length * ls,
            contact_k=sup.bedding_modulus * sup.width * ls,
            contact_c=sup.damping,
            support_bedding=sup.bedding_modulus,
            slab_area=area,
        )


@SECTIONS.register
@dataclass(frozen=True, config=CONFIG)
class SpringSection(Section):
    """Pad and half sleeper on one lumped support spring-damper (§3.3, Table 3-2)."""

    pad: Pad
    length: PositiveLength
    support: SpringSupport
    type: Literal["spring"] = "spring"
    name: str = "sleeper on spring"
    seat_spacing: PositiveLength = 0.6
    start: Length | None = None
    sleeper: Sleeper = Sleeper()

    def apply(self, seats, mask) -> None:
        """Set pad, sleeper and lumped support spring of the seats ``mask``.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the rail seats of this section (boolean, one per seat)
        """
        seats.set(
            mask,
            pad_k=self.pad.stiffness,
            pad_c=self.pad.damping,
            sleeper_mass=self.sleeper.mass,
            contact_k=self.support.stiffness,
            contact_c=self.support.damping,
            has_sleeper=True,
            sleeper_area=self.sleeper.contact_area,
        )
