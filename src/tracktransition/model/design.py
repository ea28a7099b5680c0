"""Track designs: frozen, self-validating input dataclasses (SI units, no numerics).

A design is a sequence of sections along the track (open ballasted track, transition
subsections, ballastless track, or a sleeper on one lumped supporting layer as in
§3.3 of the dissertation) plus components placed by their own start and end
positions, independent of the section boundaries: auxiliary rail, bound layer (HBL)
extension, under-sleeper pads, glued ballast, under-ballast mat, subgrade bedding
modulus (as identified by the calibration of §3.4) and prescribed under-sleeper gaps.
Defaults are the dissertation's Appendix 3-3 values.

Section and component *types* are open: each is a class registered in
:data:`SECTIONS` or :data:`COMPONENTS` under the default of its ``type`` field, and
says itself how it changes the rail seats (its ``apply`` method, called while the
track layer resolves a design). The built-in types live in
:mod:`tracktransition.track.sections` and :mod:`tracktransition.track.components`;
a design file names a type by its ``type`` tag. Likewise an optional settlement law
(``[settlement]``, tag ``law``) is one of :data:`SETTLEMENT_LAWS`.

Positions are in metres from the first rail seat of the design (x = 0). A rail seat
at position x belongs to the section or component whose interval (start, end]
contains it; the first seat of the track (x = start of the first section) belongs to
the first section and to any component starting there.
"""

from __future__ import annotations

import json
import math
from dataclasses import field
from itertools import pairwise
from typing import TYPE_CHECKING, Annotated, Any

from pydantic import ConfigDict, Field, TypeAdapter, model_validator
from pydantic.dataclasses import dataclass, rebuild_dataclass
from pydantic_core import core_schema

from ..registry import Registry
from ..units import Quantity
from .limits import check_limit

__all__ = [
    "Rail",
    "Pad",
    "Sleeper",
    "Ballast",
    "Subgrade",
    "SlabSupport",
    "SpringSupport",
    "Fastening",
    "Section",
    "Component",
    "Design",
    "SECTIONS",
    "COMPONENTS",
    "SETTLEMENT_LAWS",
    "POSITION_TOL",
    "CONFIG",
    "fingerprint",
]

#: Configuration of every input dataclass: unknown fields are errors.
#: Every input dataclass: no unknown field, no NaN or infinity in a plain number (a
#: factor, an exponent, a count: ``n0 = inf`` would settle nothing without a word).
CONFIG = ConfigDict(extra="forbid", allow_inf_nan=False)
_CFG = CONFIG
#: Tolerance for comparing positions along the track [m].
POSITION_TOL = 1e-6
#: Longest name of a design, section or component [characters].
MAX_NAME = 200

if TYPE_CHECKING:  # a type checker reads no call as a type: to it, these are floats
    Length = float
    PositiveLength = float
    PositiveStiffness = float
    Damping = float
    PositiveMass = float
    PositiveModulus = float
    PositiveDensity = float
    PositiveBedding = float
else:
    Length = Quantity("m")
    PositiveLength = Annotated[Quantity("m"), Field(gt=0)]
    PositiveStiffness = Annotated[Quantity("N/m", "kN/mm"), Field(gt=0)]
    Damping = Annotated[Quantity("N*s/m", "kN*s/m"), Field(ge=0)]
    PositiveMass = Annotated[Quantity("kg"), Field(gt=0)]
    PositiveModulus = Annotated[Quantity("Pa", "N/mm^2"), Field(gt=0)]
    PositiveDensity = Annotated[Quantity("kg/m^3"), Field(gt=0)]
    PositiveBedding = Annotated[Quantity("N/m^3", "N/mm^3"), Field(gt=0)]


@dataclass(frozen=True, config=_CFG)
class Rail:
    """Rail profile (Appendix 3-3 for 60E1): an Euler-Bernoulli beam, or a Timoshenko
    beam with the model option ``rail_beam = "timoshenko"``."""

    name: str = "60E1"
    youngs_modulus: PositiveModulus = 2.1e11
    density: PositiveDensity = 7850.0
    area: Annotated[Quantity("m^2"), Field(gt=0)] = 7.67e-3
    second_moment: Annotated[Quantity("m^4"), Field(gt=0)] = 3.04e-5
    #: Rayleigh damping coefficients of eq. (27); not given in the dissertation.
    rayleigh_alpha: Annotated[Quantity("1/s"), Field(ge=0)] = 0.0
    rayleigh_beta: Annotated[Quantity("s"), Field(ge=0)] = 0.0
    #: Shear coefficient kappa of the Timoshenko rail option (vertical bending of a
    #: flat-bottom rail: 0.4, as Grassie et al. 1982 take for the rail); not used by the
    #: Euler-Bernoulli rail of the dissertation.
    shear_coefficient: Annotated[float, Field(gt=0, le=1)] = 0.4
    #: Poisson's ratio of the rail steel, for its shear modulus G = E / (2 (1 + nu)).
    poissons_ratio: Annotated[float, Field(ge=0, lt=0.5)] = 0.3

    @property
    def shear_flexibility(self) -> float:
        """EI / (kappa G A) [m^2], the Timoshenko rail's shear parameter (Phi = 12 s / l^2)."""
        g = self.youngs_modulus / (2.0 * (1.0 + self.poissons_ratio))
        return self.bending_stiffness / (self.shear_coefficient * g * self.area)

    @property
    def rotary_inertia(self) -> float:
        """Rotary inertia per length rho I [kg m] of the Timoshenko rail."""
        return self.density * self.second_moment

    @property
    def mass_per_length(self) -> float:
        """Rail mass per unit length rho*A [kg/m]."""
        return self.density * self.area

    @property
    def bending_stiffness(self) -> float:
        """EI [N m^2]."""
        return self.youngs_modulus * self.second_moment


@dataclass(frozen=True, config=_CFG)
class Pad:
    """Main-rail fastening: linear spring-damper (rail pad stiffness, §5.2)."""

    stiffness: PositiveStiffness
    damping: Damping = 7.5e4


@dataclass(frozen=True, config=_CFG)
class Sleeper:
    """Half sleeper as a rigid mass (Appendix 3-3)."""

    mass: PositiveMass = 140.0
    effective_length: PositiveLength = 1.04
    width: PositiveLength = 0.285

    @property
    def contact_area(self) -> float:
        """Bottom area of the half sleeper l_e * l_b [m^2]."""
        return self.effective_length * self.width


@dataclass(frozen=True, config=_CFG)
class Ballast:
    """Ballast layer of the pyramid model, eqs. (29)-(33) (Appendix 3-3)."""

    density: PositiveDensity = 1800.0
    youngs_modulus: PositiveModulus = 1.2e8
    damping: Damping = 5.88e4
    shear_stiffness: Annotated[Quantity("N/m", "kN/mm"), Field(ge=0)] = 7.84e7
    shear_damping: Damping = 8.0e4
    angle: Annotated[Quantity("radian", "degree"), Field(gt=0, lt=math.pi / 2)] = math.radians(35.0)
    thickness: PositiveLength = 0.35


@dataclass(frozen=True, config=_CFG)
class Subgrade:
    """Layers below the ballast as one Winkler layer, eq. (34) (Table 3-1)."""

    bedding_modulus: PositiveBedding = 1.0e8
    damping: Damping = 3.115e4


@dataclass(frozen=True, config=_CFG)
class SlabSupport:
    """Ballastless track: the rail seat on a stiff layer of given bedding modulus.

    The dissertation (§5.2) lets the rail seats "lie directly on a stiff supporting
    layer" of 0.30 N/mm^3 without saying over which area. Our choice: each rail seat
    carries the layer over its seat spacing times an effective width, by default half
    the 3.2 m width of a Rheda 2000 / Zublin concrete slab (1.6 m), and the mass of
    that half slab (0.24 m thick, 2400 kg/m^3: 922 kg/m) moves with the rail seat.
    The layer damping is the subgrade damping of Appendix 3-3.
    """

    bedding_modulus: PositiveBedding = 3.0e8
    width: PositiveLength = 1.6
    mass_per_length: Annotated[Quantity("kg/m"), Field(gt=0)] = 921.6
    damping: Damping = 3.115e4


@dataclass(frozen=True, config=_CFG)
class SpringSupport:
    """Sleeper on one supporting layer (ballast and subgrade together), §3.3."""

    stiffness: PositiveStiffness
    damping: Damping = 3.115e4


@dataclass(frozen=True, config=_CFG)
class Fastening:
    """Non-linear fastening as a piecewise-linear force-deflection curve.

    ``deflection`` is the rail displacement relative to the sleeper, positive
    downwards (compression of the pad); ``force`` the force on the rail pad,
    positive in compression. Beyond the first and last points the end segments are
    extended. The default is the auxiliary-rail fastening of §5.2 / §6.4: rail pad
    687 (400 kN/mm) in compression; two SKL 24 clamps in tension, 1.644 kN/mm for the
    first 2 mm (the air gap to the middle ring), then 51.4 kN/mm.
    """

    name: str = "SKL24-2mm-gap"
    deflection: list[Quantity("m", "mm")] = field(
        default_factory=lambda: [-0.012, -0.002, 0.0, 0.001]
    )
    force: list[Quantity("N", "kN")] = field(
        default_factory=lambda: [-517288.0, -3288.0, 0.0, 400000.0]
    )

    @model_validator(mode="after")
    def _curve(self):
        d, f = list(self.deflection), list(self.force)
        check_limit("curve_points", len(d), "fastening curve: deflection")
        if len(d) != len(f) or len(d) < 2:
            raise ValueError(
                "fastening curve: 'deflection' and 'force' need the same length (>= 2)"
            )
        if any(b <= a for a, b in pairwise(d)):
            raise ValueError("fastening curve: 'deflection' must increase strictly")
        if any(b < a for a, b in pairwise(f)):
            raise ValueError("fastening curve: 'force' must not decrease with deflection")
        if not any(abs(x) < 1e-12 for x in d):
            raise ValueError("fastening curve: needs a point at zero deflection")
        i0 = min(range(len(d)), key=lambda i: abs(d[i]))
        if abs(f[i0]) > 1e-9:
            raise ValueError("fastening curve: force at zero deflection must be zero")
        return self


# --- open types: sections, components, settlement laws ----------------------------------


def _tag(field_name: str):
    def key(cls) -> str:
        f = getattr(cls, "__dataclass_fields__", {}).get(field_name)
        if f is None or not isinstance(f.default, str):
            raise TypeError(
                f"{cls.__name__}: needs a '{field_name}' field with a string "
                "default, the tag files name it by"
            )
        return f.default

    return key


#: Section types by their ``type`` tag (built-ins: :mod:`tracktransition.track.sections`).
SECTIONS: Registry[type] = Registry("section type", key=_tag("type"))
#: Component types by their ``type`` tag (built-ins: :mod:`tracktransition.track.components`).
COMPONENTS: Registry[type] = Registry("component type", key=_tag("type"))
#: Settlement laws by their ``law`` tag (built-ins: :mod:`tracktransition.settlement`).
SETTLEMENT_LAWS: Registry[type] = Registry("settlement law", key=_tag("law"))


class _OneOf:
    """Pydantic schema of 'one of the types in a registry', chosen by a tag field.

    The schema is generated from the registry's entries when the enclosing dataclass
    is (re)built, so that a type registered later (a plug-in, a test's toy type) is
    accepted from then on.
    """

    def __init__(self, registry: Registry, tag: str):
        self.registry, self.tag = registry, tag

    def __get_pydantic_core_schema__(self, source, handler):
        choices = {name: handler.generate_schema(cls) for name, cls in self.registry.items()}
        if not choices:  # before the built-ins are registered
            return core_schema.any_schema()
        return core_schema.tagged_union_schema(choices, discriminator=self.tag)


@dataclass(frozen=True, config=_CFG)
class Section:
    """Base of all section types: a stretch of track with a whole number of seat bays.

    A section type defines its fields (with at least ``type``, ``name``, ``length``,
    ``seat_spacing``, ``start`` and ``pad``) and :meth:`apply`, which sets the
    properties of its rail seats.
    """

    @model_validator(mode="after")
    def _whole_bays(self):
        n = self.length / self.seat_spacing
        if not math.isfinite(n):  # a subnormal spacing: round() would overflow
            raise ValueError(
                f"seat_spacing: {self.seat_spacing:g} m makes infinitely many seat bays of the "
                f"{self.length:g} m (it must be at least 0.01 m)"
            )
        if abs(n - round(n)) > 1e-6 * max(1.0, n) or round(n) < 1:
            raise ValueError(
                f"section '{self.name}': length {self.length:g} m is not a whole number (>= 1) "
                f"of seat spacings {self.seat_spacing:g} m"
            )
        return self

    @property
    def n_seats(self) -> int:
        """Rail seats of the section, its first one excepted [-]."""
        n = self.length / self.seat_spacing  # type: ignore[attr-defined]  # of every section type
        return int(round(n))

    def apply(self, seats, mask) -> None:
        """Set the properties of the seats ``mask`` of a SeatEditor.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the rail seats of this section (boolean, one per seat)
        """
        raise NotImplementedError(f"{type(self).__name__}: a section type defines apply()")


@dataclass(frozen=True, config=_CFG)
class Component:
    """Base of all component types: something placed over (start, end] of the track.

    A component type defines its fields (at least ``type`` and ``name``) and
    :meth:`apply`, which changes the rail seats in its range (and may add a beam with
    non-linear fastenings, as the auxiliary rail does).
    """

    start: Length
    end: Length

    #: False when the component checks its own seats (an empty range is then allowed)
    requires_seats = True

    def apply(self, seats, mask) -> None:
        """Change the seats ``mask`` of a :class:`~tracktransition.track.layout.SeatEditor`.

        Parameters
        ----------
        seats : the per-seat arrays of the design being resolved
            (:class:`~tracktransition.track.layout.SeatEditor`)
        mask : True at the design's rail seats in (start, end] (boolean, one per seat)
        """
        raise NotImplementedError(f"{type(self).__name__}: a component type defines apply()")


@dataclass(frozen=True, config=_CFG)
class Design:
    """A track design: rail, sections in order along the track, components.

    ``settlement`` optionally names the settlement law of the ballast and its
    parameters (a table with ``law = "varandas"`` and the law's fields); without it
    the long-term loop uses the default law.
    """

    sections: Annotated[list[Annotated[Any, _OneOf(SECTIONS, "type")]], Field(min_length=1)]
    name: str = "design"
    description: str = ""
    rail: Rail = Rail()
    components: list[Annotated[Any, _OneOf(COMPONENTS, "type")]] = field(default_factory=list)
    #: Rail seats added beyond each end, continuing the end sections, to keep the
    #: free rail ends away from the results [-].
    boundary_seats: Annotated[int, Field(ge=0, le=1000)] = 20
    gravity: Annotated[Quantity("m/s^2"), Field(gt=0)] = 9.81
    settlement: Annotated[Any, _OneOf(SETTLEMENT_LAWS, "law")] | None = None

    @model_validator(mode="after")
    def _names(self):
        for where, name in [("name", self.name)] + [
            (f"{kind}[{i}].name", e.name)
            for kind in ("sections", "components")
            for i, e in enumerate(getattr(self, kind))
        ]:
            if len(name) > MAX_NAME:
                raise ValueError(f"{where}: a name of {len(name)} characters; at most {MAX_NAME}")
        return self

    @model_validator(mode="after")
    def _bounds(self):
        from .bounds import check_bounds  # the table of what exists in track engineering

        check_bounds(self)
        return self

    @model_validator(mode="after")
    def _layout(self):
        x = 0.0
        for i, s in enumerate(self.sections):
            if s.start is not None:
                if s.start < x - POSITION_TOL:
                    raise ValueError(
                        f"sections[{i}] '{s.name}': starts at {s.start:g} m, overlapping the "
                        f"previous section, which ends at {x:g} m"
                    )
                if s.start > x + POSITION_TOL:
                    raise ValueError(
                        f"sections[{i}] '{s.name}': starts at {s.start:g} m, leaving a gap after "
                        f"the previous section, which ends at {x:g} m"
                    )
            x += s.length
        for i, c in enumerate(self.components):
            if c.end <= c.start + POSITION_TOL:
                raise ValueError(
                    f"components[{i}] '{c.name}': end ({c.end:g} m) must lie after start "
                    f"({c.start:g} m)"
                )
            if c.start < -POSITION_TOL or c.end > x + POSITION_TOL:
                raise ValueError(
                    f"components[{i}] '{c.name}': [{c.start:g}, {c.end:g}] m lies outside the "
                    f"track [0, {x:g}] m"
                )
        return self

    @property
    def length(self) -> float:
        """Length of the design track [m]."""
        return sum(s.length for s in self.sections)

    @property
    def section_bounds(self) -> list[tuple[float, float]]:
        """(start, end) of every section [m]."""
        out, x = [], 0.0
        for s in self.sections:
            out.append((x, x + s.length))
            x += s.length
        return out


def _rebuild() -> None:
    rebuild_dataclass(Design, force=True)  # type: ignore[arg-type]  # a pydantic dataclass


for _registry in (SECTIONS, COMPONENTS, SETTLEMENT_LAWS):
    _registry.on_change(_rebuild)


def fingerprint(obj) -> str:
    """Canonical JSON of an input object (a design, a vehicle, options).

    The text that cache keys and checkpoint keys hash. Two equal inputs give the same
    text.

    Parameters
    ----------
    obj : the input object (a dataclass pydantic can dump)

    Returns
    -------
    text : JSON with sorted keys
    """
    return json.dumps(
        TypeAdapter(type(obj)).dump_python(obj, mode="json"), sort_keys=True, default=str
    )
