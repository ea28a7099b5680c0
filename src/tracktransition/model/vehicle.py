"""Vehicles as input data (Appendix 3, Table 3-3): whole-vehicle values, SI units.

The tables give masses and inertias of the whole vehicle. The track model carries
one rail, so the dynamics module works on a half vehicle (half masses and inertias,
one primary spring per wheel, one secondary spring per bogie); the static wheel load
of a full vehicle is its total mass times g over 8 wheels.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import ConfigDict, Field, model_validator
from pydantic.dataclasses import dataclass

from ..errors import InputError
from ..units import Quantity
from .bounds import check_fields

__all__ = ["Vehicle"]

if TYPE_CHECKING:  # a type checker reads no call as a type: to it, these are floats
    _Mass = float
    _Inertia = float
    _Stiff = float
    _Damp = float
    _Len = float
else:
    _Mass = Annotated[Quantity("kg"), Field(gt=0)]
    _Inertia = Annotated[Quantity("kg*m^2"), Field(gt=0)]
    _Stiff = Annotated[Quantity("N/m", "kN/mm"), Field(gt=0)]
    _Damp = Annotated[Quantity("N*s/m", "kN*s/m"), Field(ge=0)]
    _Len = Annotated[Quantity("m"), Field(gt=0)]


@dataclass(frozen=True, config=ConfigDict(extra="forbid", allow_inf_nan=False))
class Vehicle:
    """Rail vehicle parameters.

    ``kind``: ``"passenger"`` (10-DoF model, wheelsets on primary springs),
    ``"freight"`` (wheels follow the bogie rigidly, eq. 23), ``"bogie"`` (the 4-DoF
    bogie model of §3.3, loaded by ``static_wheel_load``).
    """

    name: str
    kind: Literal["passenger", "freight", "bogie"]
    bogie_mass: _Mass
    wheelset_mass: _Mass
    bogie_pitch_inertia: _Inertia
    primary_stiffness: _Stiff
    primary_damping: _Damp
    secondary_stiffness: _Stiff
    secondary_damping: _Damp
    wheelset_semi_spacing: _Len
    description: str = ""
    car_body_mass: _Mass | None = None
    car_body_pitch_inertia: _Inertia | None = None
    bogie_semi_spacing: _Len | None = None
    wheel_radius: _Len = 0.46
    #: Given wheel load [N]; by default total mass * g / 8.
    static_wheel_load: Annotated[Quantity("N", "kN"), Field(gt=0)] | None = None

    @model_validator(mode="after")
    def _complete(self):
        if self.kind != "bogie":
            for f in ("car_body_mass", "car_body_pitch_inertia", "bogie_semi_spacing"):
                if getattr(self, f) is None:
                    raise ValueError(
                        f"vehicle '{self.name}': '{f}' is required for kind '{self.kind}'"
                    )
        elif self.static_wheel_load is None:
            raise ValueError(f"vehicle '{self.name}': a bogie model needs 'static_wheel_load'")
        return self

    @model_validator(mode="after")
    def _bounds(self):
        check_fields(self)  # the hard ranges of model.bounds
        return self

    @property
    def total_mass(self) -> float:
        """Mass of the whole vehicle [kg] (bogie model: bogie and its two wheelsets)."""
        if self.kind == "bogie":
            return self.bogie_mass + 2 * self.wheelset_mass
        return self.car_body()[0] + 2 * self.bogie_mass + 4 * self.wheelset_mass

    def car_body(self) -> tuple[float, float, float]:
        """The car body of a passenger or freight vehicle: (mass [kg], pitch inertia
        [kg m^2], bogie semi-spacing [m]).

        Raises
        ------
        InputError
            For the bogie model, which has none.
        """
        mc, jc, l2 = self.car_body_mass, self.car_body_pitch_inertia, self.bogie_semi_spacing
        if mc is None or jc is None or l2 is None:  # the validator requires them otherwise
            raise InputError(f"vehicle '{self.name}': the {self.kind} model has no car body")
        return mc, jc, l2

    def wheel_load(self, gravity: float = 9.81) -> float:
        """Static wheel load [N]: given, or total mass * g / 8 for a full vehicle.

        Parameters
        ----------
        gravity : gravitational acceleration g [m/s^2]
        """
        if self.static_wheel_load is not None:
            return self.static_wheel_load
        return self.total_mass * gravity / 8.0
