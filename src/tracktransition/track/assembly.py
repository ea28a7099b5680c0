"""Assemble the half-track model (Appendix 1, §3.1, §5.2) into sparse matrices.

Degrees of freedom, z positive downwards: main-rail nodes (deflection, slope), then
auxiliary-rail nodes, then one vertical DoF per sleeper (rail-seat mass) and one per
ballast mass, then the nodes of the beams under the track (bridge decks, approach
slabs: deflection, slope), which only designs with such a beam have. The linear part
(rail and deck beams, rail pads, ballast-subgrade springs, ballast shear springs,
bearings and deck foundations) is assembled into ``K``, ``C`` and ``M``; the
non-linear elements are kept as element tables: the sleeper-support contact of eq. (2)
and the auxiliary-rail fastenings (:mod:`.elements`). Over a deck, the track's support
(the ballast-subgrade spring, or the contact of a slab or lumped spring) rests on the
deck node under the seat instead of the ground.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..model.design import Design
from .beam import (
    assemble_beam,
    hermite,
    local_flexibility,
    mesh_between,
    timoshenko_shapes,
)
from .elements import NonlinearElements, spring_triplets
from .layout import SeatLayout, resolve_layout

__all__ = [
    "ModelOptions",
    "RAIL_BEAMS",
    "TrackSystem",
    "assemble",
    "build_track",
    "camber_load",
]

#: Beam theories of the main rail: the dissertation's Euler-Bernoulli beam (eqs. 24-27),
#: or a Timoshenko beam with shear deformation and rotary inertia, which matters above
#: about 500 Hz (the pinned-pinned resonance of 60E1 on 0.6 m bays: about 1 070 Hz
#: against 1 420 Hz).
RAIL_BEAMS = ("euler-bernoulli", "timoshenko")
#: Most rail beam elements between two rail seats, for every model (static, dynamic,
#: receptance); the degrees-of-freedom limit bounds a large model before it does.
MAX_ELEMENTS_PER_BAY = 64
#: How ``elements_per_bay`` is refused, for every model alike.
ELEMENTS_PER_BAY_RULE = f"must be a whole number from 1 to {MAX_ELEMENTS_PER_BAY}"


def valid_elements_per_bay(value) -> bool:
    """Whether ``value`` is a whole number of rail elements per bay within the limit."""
    return (
        not isinstance(value, bool)
        and isinstance(value, (int, np.integer))
        and bool(1 <= value <= MAX_ELEMENTS_PER_BAY)
    )


@dataclass(frozen=True)
class ModelOptions:
    """Discretisation choices.

    Parameters
    ----------
    elements_per_bay : rail beam elements between two rail seats [-]; one is exact for
        static loads at the seats, and the dynamics adds the element's local flexibility
        under a wheel between nodes
    lumped_mass : diagonal rail mass (for explicit integration) instead of eq. (26)
    rail_beam : one of :data:`RAIL_BEAMS`; the main rail's beam theory (auxiliary rails
        stay Euler-Bernoulli beams)

    Raises
    ------
    ValueError
        For ``elements_per_bay`` that is not an integer from 1 to
        :data:`MAX_ELEMENTS_PER_BAY`, an unknown
        ``rail_beam``, or a lumped Timoshenko rail.
    """

    elements_per_bay: int = 1
    lumped_mass: bool = False
    rail_beam: str = "euler-bernoulli"

    def __post_init__(self):
        if not valid_elements_per_bay(self.elements_per_bay):
            raise ValueError(f"elements_per_bay: {ELEMENTS_PER_BAY_RULE}")
        if self.rail_beam not in RAIL_BEAMS:
            raise ValueError(f"rail_beam: {self.rail_beam!r} is not one of {', '.join(RAIL_BEAMS)}")
        if self.rail_beam == "timoshenko" and self.lumped_mass:
            raise ValueError(
                "rail_beam: the Timoshenko rail has a consistent mass only (not with "
                "lumped mass or Zhai's explicit method); use the Newmark method"
            )


@dataclass(frozen=True)
class TrackSystem:
    """Assembled track: linear matrices plus the table of non-linear elements (SI units)."""

    layout: SeatLayout
    n_dof: int
    K: sp.csr_matrix  #: linear stiffness [N/m]
    C: sp.csr_matrix  #: linear damping [N s/m]
    M: sp.csr_matrix  #: mass [kg]
    f_gravity: np.ndarray  #: self-weight load [N]
    rail_x: np.ndarray  #: main-rail node positions [m]
    rail_ei: float  #: main-rail bending stiffness [N m^2]
    seat_rail_node: np.ndarray  #: main-rail node at each seat
    sleeper_dof: np.ndarray  #: per seat
    ballast_dof: np.ndarray  #: per seat, -1 where none
    elements: NonlinearElements  #: contacts (one per seat) and fastenings, no gaps
    aux_x: tuple[np.ndarray, ...]  #: node positions of each auxiliary rail [m]
    aux_dof0: tuple[int, ...]  #: first DoF of each auxiliary rail
    #: main-rail shear flexibility EI / (kappa G A) [m^2]; 0: Euler-Bernoulli rail
    rail_shear: float = 0.0
    deck_x: tuple[np.ndarray, ...] = ()  #: node positions of each deck or slab [m]
    deck_dof0: tuple[int, ...] = ()  #: first DoF of each deck or slab

    def deck_deflection(self, u: np.ndarray) -> tuple[np.ndarray, ...]:
        """Deflection of each deck or slab at its nodes [m] (``deck_x``).

        Parameters
        ----------
        u : displacement of all DoFs [m, rad]
        """
        return tuple(u[d0 : d0 + 2 * len(x) : 2] for d0, x in zip(self.deck_dof0, self.deck_x))

    @property
    def seat_rail_dof(self) -> np.ndarray:
        """Main-rail deflection DoF above each seat."""
        return 2 * self.seat_rail_node

    @property
    def contact_k(self) -> np.ndarray:
        """Sleeper-support contact stiffness per seat [N/m]."""
        return self.elements.c_k

    @property
    def contact_c(self) -> np.ndarray:
        """Sleeper-support contact damping per seat [N s/m]."""
        return self.elements.c_c

    def with_gap(self, gap: np.ndarray) -> NonlinearElements:
        """The element table with support offsets ``gap`` per seat [m].

        Parameters
        ----------
        gap : support offset delta_sb of eq. (2) per seat [m]
        """
        return self.elements._replace(c_gap=np.asarray(gap, float))

    def rail_element(self, x: float) -> tuple[int, float, float]:
        """Element index, local coordinate xi in [0, 1] and length at position x.

        Parameters
        ----------
        x : position along the track [m]

        Returns
        -------
        e, xi, l : main-rail element index [-], local coordinate [-] and element length [m]

        Raises
        ------
        ValueError
            For a position outside the modelled rail.
        """
        if x < self.rail_x[0] - 1e-9 or x > self.rail_x[-1] + 1e-9:
            raise ValueError(
                f"position {x:g} m lies outside the modelled rail "
                f"[{self.rail_x[0]:g}, {self.rail_x[-1]:g}] m"
            )
        e = int(np.searchsorted(self.rail_x, x, side="right")) - 1
        e = min(max(e, 0), len(self.rail_x) - 2)  # builtins: np.clip is slow on scalars
        l = float(self.rail_x[e + 1] - self.rail_x[e])
        xi = (float(x) - float(self.rail_x[e])) / l
        # np.clip's choices: 0.0 for -0.0, NaN kept
        return e, 0.0 if xi <= 0.0 else (1.0 if xi >= 1.0 else xi), l

    def rail_load(self, x: float, force: float) -> np.ndarray:
        """Consistent load vector of a vertical force on the main rail at x [N].

        Parameters
        ----------
        x : position of the force [m]
        force : the force, downwards positive [N]
        """
        e, xi, l = self.rail_element(x)
        f = np.zeros(self.n_dof)
        f[2 * e : 2 * e + 4] += force * self.rail_shape(xi, l)
        return f

    def rail_shape(self, xi: float, l: float) -> np.ndarray:
        """Deflection shape functions of a main-rail element (Euler-Bernoulli or
        Timoshenko).

        Parameters
        ----------
        xi : local coordinate in the element [-]
        l : element length [m]
        """
        if self.rail_shear == 0.0:
            return hermite(xi, l)
        return timoshenko_shapes(xi, l, self.rail_shear)[0]

    def rail_deflection(self, u: np.ndarray, x: float, load: float = 0.0) -> float:
        """Main-rail deflection at x [m]: the beam shape functions between the nodes, and
        under a point load there the element's own bending (:meth:`local_flexibility`).

        Parameters
        ----------
        u : displacement of all DoFs [m, rad]
        x : position along the track [m]
        load : a point load at x that ``u`` carries [N]; its node-equivalent loads give
            the nodes right but not the bending of the element between them
        """
        e, xi, l = self.rail_element(x)
        nodal = float(self.rail_shape(xi, l) @ u[2 * e : 2 * e + 4])
        return nodal + load * self.local_flexibility(x)

    def local_flexibility(self, x: float) -> float:
        """Deflection of the rail element under a unit load at x beyond the cubic
        interpolation of its nodes [m/N]: the clamped element, a^3 b^3 / (3 EI l^3) for
        the Euler-Bernoulli rail (:func:`~tracktransition.track.beam.local_flexibility`).

        Parameters
        ----------
        x : position along the track [m]
        """
        _, xi, l = self.rail_element(x)
        # the Python function: a float power here as before, not numba's product
        flex = getattr(local_flexibility, "py_func", local_flexibility)
        return float(flex(l, xi, self.rail_ei, self.rail_shear))


def _add(target: tuple[list, list, list], triplets: tuple[list, list, list]) -> None:
    for t, add in zip(target, triplets):
        t += add


def _aux_meshes(layout: SeatLayout, ne: int, dof: int):
    """Node positions and first DoF of each auxiliary rail: its ends and its seats,
    each bay split like the main rail's."""
    aux_x, aux_dof0 = [], []
    for a in layout.aux_rails:
        pts = np.unique(np.concatenate([[a.start, a.end], layout.x[a.seats]]))
        bay = np.diff(pts)
        per = np.maximum(1, np.ceil(ne * bay / np.min(np.diff(layout.x)) - 1e-9)).astype(int)
        aux_x.append(mesh_between(pts, per))
        aux_dof0.append(dof)
        dof += 2 * len(aux_x[-1])
    return aux_x, aux_dof0, dof


def _deck_meshes(layout: SeatLayout, dof: int):
    """Node positions and first DoF of each deck, the support DoF under each seat
    (-1: the ground) and the next free DoF."""
    deck_x, deck_dof0 = [], []
    support = np.full(layout.n, -1)
    for d in layout.decks:
        deck_x.append(d.x)
        deck_dof0.append(dof)
        support[d.seats] = dof + 2 * d.seat_node
        dof += 2 * len(d.x)
    return deck_x, deck_dof0, support, dof


def _deck_triplets(layout: SeatLayout, deck_dof0, k_t, c_t) -> None:
    """Add the supports (bearings, hinges) and Winkler foundations of the decks; a
    foundation's element matrix is the consistent one, k_f times the integral of
    N^T N (the element mass matrix of eq. 26 with k_f for the mass per length)."""
    for d, d0 in zip(layout.decks, deck_dof0):
        w = d0 + 2 * d.support_node
        ground = np.full(len(w), -1)
        _add(k_t, spring_triplets(w, ground, d.support_k))
        _add(c_t, spring_triplets(w, ground, d.support_c))
        for target, modulus in ((k_t, d.foundation_k), (c_t, d.foundation_c)):
            if modulus > 0:
                r, c, _, m_e, _ = assemble_beam(d.x, d0, 1.0, modulus, False, 0.0)
                _add(target, ([r], [c], [m_e]))


def camber_load(deck, seat_weight: np.ndarray, gravity: float) -> np.ndarray:
    """The load that stands for a deck's precamber, on the deck's DoFs [N, N m].

    Parameters
    ----------
    deck : the deck (:class:`~tracktransition.track.layout.DeckLayout`)
    seat_weight : dead load of the track at each seat on the deck [N]
    gravity : gravitational acceleration [m/s^2]

    Returns
    -------
    f : load on the deck's DoFs (deflection, slope at each node) [N, N m]

    Notes
    -----
    A precamber as a load-balancing prestress: the deck's dead load D (its own weight
    as the consistent load of its elements, the track's weight at the seat nodes)
    upwards, and the reactions T of the deck on rigid supports under D downwards at its
    support nodes, over the bearings. Under self-weight and this load together the deck
    carries only T, straight into its bearings: it does not bend, and the bearings
    carry the whole dead load as before.
    """
    n = 2 * len(deck.x)
    r, c, k, _, (fd, fv) = assemble_beam(
        deck.x, 0, deck.bending_stiffness, deck.mass_per_length, False, gravity
    )
    kb = sp.csr_matrix((k, (r, c)), shape=(n, n)).toarray()
    dead = np.zeros(n)
    np.add.at(dead, fd, fv)
    np.add.at(dead, 2 * deck.seat_node, seat_weight)
    fixed = 2 * np.unique(deck.support_node)
    free = np.setdiff1d(np.arange(n), fixed)
    u = np.linalg.solve(kb[np.ix_(free, free)], dead[free])
    out = -dead
    out[fixed] += dead[fixed] - kb[np.ix_(fixed, free)] @ u
    return out


def _element_table(
    layout: SeatLayout, aux_x, aux_dof0, sleeper_dof, contact_k, contact_c, support_dof
) -> NonlinearElements:
    """The element table: a contact under every sleeper (on its ballast mass, deck node or
    the ground), a curve at every fastening."""
    fr, fs, fcurve, curves = [], [], [], []
    for ia, (a, xa, d0) in enumerate(zip(layout.aux_rails, aux_x, aux_dof0)):
        node = np.searchsorted(xa, layout.x[a.seats] - 1e-9)
        fr.append(d0 + 2 * node)
        fs.append(sleeper_dof[a.seats])
        fcurve.append(np.full(len(a.seats), ia))
        curves.append((a.curve_deflection, a.curve_force))

    def cat(v):
        return np.concatenate(v).astype(np.int64) if v else np.zeros(0, np.int64)

    cid = cat(fcurve)
    offs = np.cumsum([0] + [len(c[0]) for c in curves]).astype(np.int64)
    f = np.zeros(len(cid))
    return NonlinearElements(
        c_s=sleeper_dof.astype(np.int64),
        c_b=support_dof.astype(np.int64),
        c_k=contact_k.astype(float),
        c_c=contact_c.astype(float),
        c_gap=np.zeros(layout.n),
        f_r=cat(fr),
        f_s=cat(fs),
        f_ref=f,
        f_c0=offs[cid],
        f_c1=offs[cid + 1],
        cd=np.concatenate([c[0] for c in curves]) if curves else np.zeros(0),
        cf=np.concatenate([c[1] for c in curves]) if curves else np.zeros(0),
    )


def _beam_triplets(beams, lumped: bool, gravity: float, k_t, m_t, c_t, f) -> None:
    """Add the beams (dof0, node x, EI, m, Rayleigh (a, b), Timoshenko data or None) to
    the triplets and loads."""
    for d0, xb, ei, m, (ra, rb), timo in beams:
        r, c, k_e, m_e, (fd, fv) = assemble_beam(xb, d0, ei, m, lumped, gravity, timo)
        _add(k_t, ([r], [c], [k_e]))
        _add(m_t, ([r], [c], [m_e]))
        _add(c_t, ([r], [c], [ra * m_e + rb * k_e]))
        np.add.at(f, fd, fv)


def _seat_triplets(
    layout: SeatLayout,
    rail_dof,
    sleeper_dof,
    ballast_dof,
    deck_dof,
    gravity: float,
    k_t,
    m_t,
    c_t,
    f,
) -> None:
    """Add the rail pads, subgrade and ballast shear springs and the seat masses; the
    subgrade springs go to ``deck_dof`` (-1: the ground)."""
    b = layout.has_ballast
    ground = deck_dof[b]
    _add(k_t, spring_triplets(rail_dof, sleeper_dof, layout.pad_k))
    _add(c_t, spring_triplets(rail_dof, sleeper_dof, layout.pad_c))
    _add(k_t, spring_triplets(ballast_dof[b], ground, layout.subgrade_k[b]))
    _add(c_t, spring_triplets(ballast_dof[b], ground, layout.subgrade_c[b]))
    pair = np.flatnonzero(layout.shear_k > 0)
    _add(k_t, spring_triplets(ballast_dof[pair], ballast_dof[pair + 1], layout.shear_k[pair]))
    pair_c = np.flatnonzero(layout.shear_c > 0)
    _add(c_t, spring_triplets(ballast_dof[pair_c], ballast_dof[pair_c + 1], layout.shear_c[pair_c]))
    masses = [sleeper_dof, ballast_dof[b]]
    _add(m_t, (masses, masses, [layout.sleeper_mass, layout.ballast_mass[b]]))
    f[sleeper_dof] += layout.sleeper_mass * gravity
    f[ballast_dof[b]] += layout.ballast_mass[b] * gravity


def assemble(
    layout: SeatLayout,
    rail_ei: float,
    rail_m: float,
    rayleigh: tuple[float, float],
    gravity: float,
    options: ModelOptions = ModelOptions(),
    rail_timoshenko: tuple[float, float] | None = None,
) -> TrackSystem:
    """Assemble the track model of a resolved layout.

    Parameters
    ----------
    layout : per-seat properties
    rail_ei : main-rail bending stiffness EI [N m^2]
    rail_m : main-rail mass per length [kg/m]
    rayleigh : Rayleigh coefficients (alpha [1/s], beta [s]) of the main rail, eq. (27)
    gravity : gravitational acceleration [m/s^2]
    options : discretisation choices
    rail_timoshenko : (EI / (kappa G A) [m^2], rho I [kg m]) of the main rail; used
        when ``options.rail_beam`` is "timoshenko"

    Notes
    -----
    The half-track model of Appendix 1 (§3.1, §5.2): the rails as Euler-Bernoulli beam
    elements (eqs. 25-26, lumped mass on request), Rayleigh damping of eq. (27).
    """
    ne = options.elements_per_bay
    n = layout.n
    rail_x = mesh_between(layout.x, ne)
    seat_rail_node = np.arange(n) * ne
    aux_x, aux_dof0, dof = _aux_meshes(layout, ne, 2 * len(rail_x))
    sleeper_dof = dof + np.arange(n)
    dof += n
    ballast_dof = np.full(n, -1)
    nbal = int(layout.has_ballast.sum())
    ballast_dof[layout.has_ballast] = dof + np.arange(nbal)
    deck_x, deck_dof0, deck_dof, n_dof = _deck_meshes(layout, dof + nbal)

    k_t: tuple[list, list, list] = ([], [], [])
    m_t: tuple[list, list, list] = ([], [], [])
    c_t: tuple[list, list, list] = ([], [], [])
    f = np.zeros(n_dof)
    timo = rail_timoshenko if options.rail_beam == "timoshenko" else None
    if options.rail_beam == "timoshenko" and timo is None:
        raise ValueError("rail_beam: the Timoshenko rail needs its shear and rotary data")
    beams = [(0, rail_x, rail_ei, rail_m, rayleigh, timo)] + [
        (d0, xa, a.youngs_modulus * a.second_moment, a.mass_per_length,
         (a.rayleigh_alpha, a.rayleigh_beta), None)
        for d0, xa, a in zip(aux_dof0, aux_x, layout.aux_rails)
    ] + [
        (d0, d.x, d.bending_stiffness, d.mass_per_length, (d.rayleigh_alpha, d.rayleigh_beta),
         None)
        for d0, d in zip(deck_dof0, layout.decks)
    ]  # fmt: skip
    _beam_triplets(beams, options.lumped_mass, gravity, k_t, m_t, c_t, f)
    seat_dofs = (2 * seat_rail_node, sleeper_dof, ballast_dof, deck_dof)
    _seat_triplets(layout, *seat_dofs, gravity, k_t, m_t, c_t, f)
    _deck_triplets(layout, deck_dof0, k_t, c_t)
    for d, d0 in zip(layout.decks, deck_dof0):
        if d.camber:
            bay = np.gradient(layout.x)[d.seats]  # the rail's share of each seat
            weight = layout.sleeper_mass[d.seats] + layout.ballast_mass[d.seats] + rail_m * bay
            f[d0 : d0 + 2 * len(d.x)] += camber_load(d, weight * gravity, gravity)

    def mat(t):
        r, c, v = t
        return sp.csr_matrix(
            (np.concatenate(v), (np.concatenate(r), np.concatenate(c))), shape=(n_dof, n_dof)
        )

    support_dof = np.where(ballast_dof >= 0, ballast_dof, deck_dof)
    elements = _element_table(
        layout, aux_x, aux_dof0, sleeper_dof, layout.contact_k, layout.contact_c, support_dof
    )
    return TrackSystem(
        layout=layout, n_dof=n_dof, K=mat(k_t), C=mat(c_t), M=mat(m_t), f_gravity=f,
        rail_x=rail_x, rail_ei=rail_ei, seat_rail_node=seat_rail_node, sleeper_dof=sleeper_dof,
        ballast_dof=ballast_dof, elements=elements, aux_x=tuple(aux_x), aux_dof0=tuple(aux_dof0),
        rail_shear=timo[0] if timo else 0.0, deck_x=tuple(deck_x), deck_dof0=tuple(deck_dof0),
    )  # fmt: skip


def build_track(design: Design, options: ModelOptions = ModelOptions()) -> TrackSystem:
    """Resolve and assemble a design.

    Parameters
    ----------
    design : the design
    options : discretisation choices

    Raises
    ------
    LayoutError
        For a design that cannot be laid out (see
        :func:`~tracktransition.track.layout.resolve_layout`).
    """
    r = design.rail
    return assemble(
        resolve_layout(design),
        r.bending_stiffness,
        r.mass_per_length,
        (r.rayleigh_alpha, r.rayleigh_beta),
        design.gravity,
        options,
        (r.shear_flexibility, r.rotary_inertia),
    )
