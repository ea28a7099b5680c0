"""Resolve a design into per-rail-seat properties (plain float arrays, SI units).

Each section sets the properties of its seats (:meth:`Section.apply`), then each
component changes the seats in its range, in list order (:meth:`Component.apply`);
both work on a :class:`SeatEditor`. Order of the support: the bedding modulus below
the ballast comes from the section, then from the ``bound_layer`` and ``subgrade``
components in list order (the last one covering a seat wins); the subgrade spring of
eq. (34) follows from it once every component has been applied, and under-ballast
mats are then put in series with that spring, so a mat is never lost whatever its
place in the list.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..model.design import POSITION_TOL, Design

__all__ = [
    "SeatLayout",
    "AuxRailLayout",
    "DeckLayout",
    "SeatEditor",
    "resolve_layout",
    "travel_sign",
    "with_subgrade_bedding",
    "continue_into_boundary",
    "subgrade_spring",
    "in_range",
    "LayoutError",
]


class LayoutError(InputError):
    """A design that validates field by field but cannot be laid out."""


@dataclass(frozen=True)
class AuxRailLayout:
    """An auxiliary rail: its extent, the seats it is fastened to, beam and curve."""

    name: str
    start: float  #: [m]
    end: float  #: [m]
    seats: np.ndarray  #: indices into the seat arrays
    youngs_modulus: float  #: [Pa]
    second_moment: float  #: [m^4]
    mass_per_length: float  #: [kg/m]
    rayleigh_alpha: float  #: [1/s]
    rayleigh_beta: float  #: [s]
    curve_deflection: np.ndarray  #: fastening curve, rail relative to sleeper, down + [m]
    curve_force: np.ndarray  #: fastening force, compression + [N]


@dataclass(frozen=True)
class DeckLayout:
    """A beam under the track (a bridge deck span, an approach slab), half-track values.

    The track's support at the seats ``seats`` (the ballast-subgrade spring, or the
    contact of a slab or a lumped spring) rests on the beam's node ``seat_node`` instead
    of the ground; the beam rests on its supports (bearings, a hinge) and on its
    Winkler foundation, both to the ground.
    """

    name: str
    x: np.ndarray  #: node positions, increasing [m]
    seats: np.ndarray  #: indices into the seat arrays of the seats resting on it
    seat_node: np.ndarray  #: node under each of ``seats`` [-]
    bending_stiffness: float  #: EI of the half track's share [N m^2]
    mass_per_length: float  #: of the half track's share [kg/m]
    rayleigh_alpha: float  #: [1/s]
    rayleigh_beta: float  #: [s]
    support_node: np.ndarray  #: nodes on a support (bearing, hinge) [-]
    support_k: np.ndarray  #: stiffness of each support, half track [N/m]
    support_c: np.ndarray  #: damping of each support, half track [N s/m]
    foundation_k: float  #: Winkler foundation along the beam, half track [N/m^2]
    foundation_c: float  #: its damping, half track [N s/m^2]
    #: built with the camber that the dead load takes out: level under self-weight
    camber: bool = False


@dataclass(frozen=True)
class SeatLayout:
    """Per-rail-seat properties, boundary seats included (arrays of length n).

    ``number`` follows the dissertation: 1..N on the design track, 0, -1, ... before
    it and N+1, ... after it.
    """

    number: np.ndarray  #: seat number [-]
    x: np.ndarray  #: position [m]
    in_design: np.ndarray  #: False for boundary seats
    section: np.ndarray  #: section index [-]
    section_names: tuple[str, ...]
    pad_k: np.ndarray  #: rail pad stiffness [N/m]
    pad_c: np.ndarray  #: rail pad damping [N s/m]
    sleeper_mass: np.ndarray  #: half sleeper / rail-seat mass [kg]
    contact_k: np.ndarray  #: sleeper-support contact stiffness, USP in series [N/m]
    contact_c: np.ndarray  #: its damping [N s/m]
    has_ballast: np.ndarray  #: True where a ballast mass on a subgrade sits below the sleeper
    has_sleeper: np.ndarray  #: True where a sleeper (not a slab) carries the rail seat
    ballast_mass: np.ndarray  #: [kg] (0 without ballast)
    subgrade_k: np.ndarray  #: ballast-subgrade stiffness, UBM in series [N/m]
    subgrade_c: np.ndarray  #: [N s/m]
    support_bedding: np.ndarray  #: bedding modulus below the ballast or slab [N/m^3]
    subgrade_area: np.ndarray  #: area the bedding acts on, eq. (34) (0 without ballast) [m^2]
    sleeper_area: np.ndarray  #: bottom area of the half sleeper (0 without sleeper) [m^2]
    slab_area: np.ndarray  #: area of the slab layer under the seat (0 without slab) [m^2]
    mat_compliance: np.ndarray  #: under-ballast mats in series with the subgrade [m/N]
    shear_k: np.ndarray  #: ballast shear spring to the next seat (n-1) [N/m]
    shear_c: np.ndarray  #: [N s/m] (n-1)
    initial_gap: np.ndarray  #: prescribed under-sleeper gap, open under self-weight [m]
    settlement_factor: np.ndarray  #: glued ballast factor on settlement [-]
    settlement_load_factor: np.ndarray  #: USP factor on the settling load [-]
    aux_rails: tuple[AuxRailLayout, ...]
    #: beams under the track (bridge decks, approach slabs); none on plain earthworks
    decks: tuple[DeckLayout, ...] = ()

    @property
    def n(self) -> int:
        """Number of rail seats, boundary seats included [-]."""
        return len(self.x)

    def seat_indices(self, numbers) -> np.ndarray:
        """Array indices of design seats ``numbers``.

        Parameters
        ----------
        numbers : seat numbers on the design track (1..N), any shape [-]

        Returns
        -------
        index : array indices, flattened [-]

        Raises
        ------
        KeyError
            Naming the first number that is not a design seat.
        """
        numbers = np.asarray(numbers).ravel()
        first = int(self.number[self.in_design][0])
        idx = numbers.astype(int) - int(self.number[0])
        ok = (numbers == np.round(numbers)) & (idx >= 0) & (idx < self.n)
        ok[ok] &= self.in_design[idx[ok]]
        if not ok.all():
            bad = numbers[~ok][0]
            raise KeyError(
                f"rail seat {bad:g} is not on the design track (seats {first}.."
                f"{int(self.number[self.in_design][-1])})"
            )
        return idx

    def seat_index(self, number: int) -> int:
        """Array index of seat ``number``.

        Parameters
        ----------
        number : seat number, boundary seats included [-]

        Raises
        ------
        KeyError
            When there is no seat of that number.
        """
        idx = np.flatnonzero(self.number == number)
        if idx.size == 0:
            raise KeyError(f"no rail seat number {number}")
        return int(idx[0])


#: Per-seat arrays a section sets and components change, with their initial values
#: (before any section); the boolean ones are flags.
_SEAT_ARRAYS = {
    "pad_k": 0.0,
    "pad_c": 0.0,
    "sleeper_mass": 0.0,
    "contact_k": 0.0,
    "contact_c": 0.0,
    "has_ballast": False,
    "has_sleeper": False,
    "ballast_mass": 0.0,
    "subgrade_c": 0.0,
    "support_bedding": np.nan,
    "subgrade_area": 0.0,
    "sleeper_area": 0.0,
    "slab_area": 0.0,
    "shear_k": 0.0,
    "shear_c": 0.0,
    "mat_compliance": 0.0,
    "initial_gap": 0.0,
    "settlement_factor": 1.0,
    "settlement_load_factor": 1.0,
}


class SeatEditor:
    """The per-seat arrays of a design being resolved, for sections and components.

    Sections set the properties of their seats with :meth:`set`; components change
    the arrays (attributes named as the fields of :class:`SeatLayout`, e.g.
    ``seats.pad_k``) in place, with masks such as ``mask & seats.has_ballast``, and may
    add an auxiliary rail with :meth:`add_aux_rail`. ``label`` names the component
    being applied, for messages; raise :class:`LayoutError` for a placement that
    cannot work.

    Parameters
    ----------
    x : seat positions, boundary seats included [m]
    in_design : False for boundary seats
    """

    def __init__(self, x: np.ndarray, in_design: np.ndarray):
        self.x = x
        self.in_design = in_design
        self.label = ""
        self.aux_rails: list[AuxRailLayout] = []
        self.decks: list[DeckLayout] = []
        n = len(x)
        for name, init in _SEAT_ARRAYS.items():
            setattr(self, name, np.full(n, init, dtype=bool if isinstance(init, bool) else float))

    if TYPE_CHECKING:  # the per-seat arrays are set by name, from _SEAT_ARRAYS

        def __getattr__(self, name: str) -> np.ndarray: ...

    def set(self, mask: np.ndarray, **values) -> None:
        """Set per-seat properties (scalars) at the seats ``mask``.

        Parameters
        ----------
        mask : True at the seats to set (boolean, one per seat)
        **values
            Property names (fields of :class:`SeatLayout`) and their values, in SI units.

        Raises
        ------
        AttributeError
            For a name that is not a seat property.
        """
        for name, value in values.items():
            if name not in _SEAT_ARRAYS:
                raise AttributeError(f"no seat property '{name}'; known: {', '.join(_SEAT_ARRAYS)}")
            getattr(self, name)[mask] = value

    def fail(self, message: str) -> None:
        """Raise :class:`LayoutError` for the component being applied.

        Parameters
        ----------
        message : what cannot work; prefixed with ``label`` when one is set
        """
        raise LayoutError(f"{self.label}: {message}" if self.label else message)

    def add_aux_rail(self, rail: AuxRailLayout) -> None:
        """Add a beam fastened to the seats ``rail.seats`` by its fastening curve.

        Parameters
        ----------
        rail : the auxiliary rail's extent, seats, beam properties and curve
        """
        self.aux_rails.append(rail)

    def add_deck(self, deck: DeckLayout) -> None:
        """Add a beam under the track that the seats ``deck.seats`` rest on.

        Parameters
        ----------
        deck : the beam's nodes, seats, properties, supports and foundation

        Raises
        ------
        LayoutError
            When one of its seats already rests on another beam.
        """
        taken = np.isin(deck.seats, np.concatenate([d.seats for d in self.decks] + [[]]))
        if taken.any():
            self.fail(
                f"the rail seat at {self.x[deck.seats[taken][0]]:g} m already rests on "
                "another deck or slab"
            )
        self.decks.append(deck)

    @staticmethod
    def series(a, b):
        """Two springs in series [N/m] (elementwise).

        Parameters
        ----------
        a, b : the two spring stiffnesses [N/m]
        """
        return 1.0 / (1.0 / np.asarray(a, float) + 1.0 / np.asarray(b, float))


def in_range(x: np.ndarray, start: float, end: float) -> np.ndarray:
    """Seats in (start, end]; a range starting at the track start includes x = 0.

    Parameters
    ----------
    x : seat positions [m]
    start, end : the range [m]

    Returns
    -------
    mask : True at the seats in the range (within ``POSITION_TOL``)
    """
    lo = start + POSITION_TOL if start > POSITION_TOL else -POSITION_TOL
    return (x > lo) & (x <= end + POSITION_TOL)


def _seat_positions(design: Design) -> tuple[np.ndarray, np.ndarray]:
    """Positions and section index of the design seats (no boundary)."""
    xs, sec = [np.zeros(1)], [np.zeros(1, int)]
    for i, ((x0, _x1), s) in enumerate(zip(design.section_bounds, design.sections)):
        xs.append(x0 + np.arange(1, s.n_seats + 1) * s.seat_spacing)
        sec.append(np.full(s.n_seats, i))
    return np.concatenate(xs), np.concatenate(sec)


def resolve_layout(design: Design) -> SeatLayout:
    """Per-seat properties of a design: sections first, then components by position.

    Parameters
    ----------
    design : the design

    Raises
    ------
    LayoutError
        For a component that cannot be placed (no seat in its range, or one its
        ``apply`` refuses).
    """
    x_d, sec_d = _seat_positions(design)
    nb = design.boundary_seats
    s_first = design.sections[0].seat_spacing
    s_last = design.sections[-1].seat_spacing
    x = np.concatenate(
        [x_d[0] - s_first * np.arange(nb, 0, -1), x_d, x_d[-1] + s_last * np.arange(1, nb + 1)]
    )
    sec = np.concatenate([np.zeros(nb, int), sec_d, np.full(nb, len(design.sections) - 1)])
    in_design = np.zeros(len(x), bool)
    in_design[nb : nb + len(x_d)] = True

    seats = SeatEditor(x, in_design)
    for i, s in enumerate(design.sections):
        s.apply(seats, sec == i)
    for ci, c in enumerate(design.components):
        m = in_range(x, c.start, c.end) & in_design
        seats.label = f"components[{ci}] '{c.name}'"
        if c.requires_seats and not m.any():
            seats.fail(f"no rail seat lies in ({c.start:g}, {c.end:g}] m")
        c.apply(seats, m)
    return _finished(design, seats, x, sec, in_design, nb, len(x_d))


def travel_sign(layout: SeatLayout, direction: str) -> int:
    """+1 when a run from the start side ``direction`` goes towards +x, else -1.

    Parameters
    ----------
    layout : the laid-out design
    direction : the start side, "B" (ballasted) or "S" (ballastless)

    Notes
    -----
    'B' starts at the end with ballasted track: at the end of larger x when only that
    end is ballasted, else at x = 0; 'S' from the other end.
    """
    b = layout.has_ballast[layout.in_design]
    first, last = bool(b[0]), bool(b[-1])
    if direction == "B":
        return -1 if (last and not first) else 1
    return 1 if (last and not first) else -1


def _finished(design, seats: SeatEditor, x, sec, in_design, nb: int, n_design: int):
    """The layout once every section and component is applied: subgrade springs of
    eq. (34) with mats in series, ballast shear springs between ballasted neighbours."""
    b = seats.has_ballast
    subgrade_k = np.where(
        b, subgrade_spring(seats.subgrade_area, seats.support_bedding, seats.mat_compliance), 0.0
    )
    both = b[:-1] & b[1:]
    shear_k = np.where(both, 0.5 * (seats.shear_k[:-1] + seats.shear_k[1:]), 0.0)
    shear_c = np.where(both, 0.5 * (seats.shear_c[:-1] + seats.shear_c[1:]), 0.0)
    arrays = {f.name: getattr(seats, f.name) for f in fields(SeatLayout) if f.name in _SEAT_ARRAYS}
    arrays.update(subgrade_k=subgrade_k, shear_k=shear_k, shear_c=shear_c)
    return SeatLayout(
        number=np.arange(1 - nb, n_design + nb + 1),
        x=x,
        in_design=in_design,
        section=sec,
        section_names=tuple(s.name for s in design.sections),
        aux_rails=tuple(seats.aux_rails),
        decks=tuple(seats.decks),
        **arrays,
    )


def subgrade_spring(area, bedding, mat_compliance):
    """Ballast-subgrade spring per seat [N/m]: eq. (34) in series with mats.

    Parameters
    ----------
    area : area the bedding acts on, l_s (l_e + 2 h_b tan a) [m^2]
    bedding : subgrade bedding modulus E_f [N/m^3]
    mat_compliance : compliance of under-ballast mats in series, 0 without [m/N]

    Notes
    -----
    Eq. (34), E_f' = l_s (l_e + 2 h_b tan a) E_f; an under-ballast mat is a spring in
    series with it (§3.4.2).
    """
    k = np.asarray(area, float) * np.asarray(bedding, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(k > 0, 1.0 / (1.0 / np.where(k > 0, k, 1.0) + mat_compliance), 0.0)


def with_subgrade_bedding(layout: SeatLayout, index: np.ndarray, bedding: np.ndarray) -> SeatLayout:
    """The layout with the subgrade bedding modulus of ballasted seats ``index`` replaced.

    The same change as a ``subgrade`` component of the design over those seats
    (mats stay in series), without resolving the design again.

    Parameters
    ----------
    layout : resolved layout
    index : array indices of ballasted seats
    bedding : new bedding modulus per seat in ``index`` [N/m^3]
    """
    index = np.asarray(index, int)
    if not layout.has_ballast[index].all():
        raise LayoutError("with_subgrade_bedding: only ballasted seats have a subgrade")
    sb = layout.support_bedding.copy()
    sb[index] = bedding
    k = layout.subgrade_k.copy()
    k[index] = subgrade_spring(layout.subgrade_area[index], sb[index], layout.mat_compliance[index])
    return replace(layout, support_bedding=sb, subgrade_k=k)


def continue_into_boundary(settlement: np.ndarray, layout: SeatLayout, given=None) -> None:
    """The boundary track continues the end sections: it settles as the end seat.

    Boundary seats carry no load cycles of their own (their loads are edge effects of
    the finite model); without this the design's end seats would stand on a settlement
    step to an unsettled boundary track that a real line does not have. The one rule of
    the long-term loop and of a settlement read from a file.

    Parameters
    ----------
    settlement : per seat, boundary seats included [m]; changed in place
    layout : the seats
    given : True at seats whose settlement was given and stays (None: none)
    """
    d = np.flatnonzero(layout.in_design)
    keep = np.zeros(layout.n, bool) if given is None else np.asarray(given, bool)
    head, tail = np.arange(d[0]), np.arange(d[-1] + 1, layout.n)
    settlement[head[~keep[head]]] = settlement[d[0]]
    settlement[tail[~keep[tail]]] = settlement[d[-1]]
