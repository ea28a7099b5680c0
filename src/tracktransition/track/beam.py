"""Rail beam elements: Euler-Bernoulli, eqs. (24)-(27) of the dissertation, and
Timoshenko (shear deformation and rotary inertia) as an option.

The Timoshenko element is the interdependent interpolation element: its deflection
is cubic and its rotation quadratic in x, tied by the homogeneous Timoshenko
equations, so that it is exact for end loads (Friedman & Kosmatka 1993). Its shape
functions and matrices carry the shear parameter Phi = 12 EI / (kappa G A l^2) of an
element of length l; with Phi = 0 they are the Euler-Bernoulli ones. Here the shear
flexibility enters as ``s = EI / (kappa G A)`` [m^2], so that Phi = 12 s / l^2 and
s = 0 is the Euler-Bernoulli rail.
"""

from __future__ import annotations

import numpy as np

from .._jit import njit

__all__ = [
    "element_stiffness",
    "element_mass",
    "hermite",
    "hermite_slope",
    "mesh_between",
    "assemble_beam",
    "local_flexibility",
    "rail_shape_into",
    "timoshenko_shapes",
    "timoshenko_stiffness",
    "timoshenko_mass",
]


def element_stiffness(ei: float, l: np.ndarray) -> np.ndarray:
    """Stiffness matrices of beam elements, eq. (25), DoFs (w1, phi1, w2, phi2).

    Parameters
    ----------
    ei : bending stiffness [N m^2]
    l : element lengths [m], shape (ne,)

    Returns
    -------
    (ne, 4, 4) array [N/m, N, N m]

    Notes
    -----
    Eq. (25) of the dissertation, DoFs as in eq. (24).
    """
    l = np.asarray(l, float)[:, None, None]
    base = np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]], float)
    powers = np.array([[0, 1, 0, 1], [1, 2, 1, 2], [0, 1, 0, 1], [1, 2, 1, 2]])
    return ei / l**3 * base * l**powers


def element_mass(m: float, l: np.ndarray, lumped: bool = False) -> np.ndarray:
    """Consistent mass matrices, eq. (26), or lumped (m l / 2 on each deflection).

    The dissertation prints eq. (26) with the sign convention of a slope measured the
    other way; we use the standard matrix for w' = d w / d x, which matches eq. (25).

    Parameters
    ----------
    m : mass per length rho*A [kg/m]
    l : element lengths [m], shape (ne,)
    lumped : diagonal (HRZ) mass: m l / 2 on each deflection, m l^3 / 78 on each slope

    Notes
    -----
    Eq. (26) of the dissertation with the slope sign of eq. (25); the lumped matrix
    is HRZ lumping of it.
    """
    l = np.asarray(l, float)[:, None, None]
    if lumped:
        # HRZ lumping: the diagonal of eq. (26) scaled to the element mass, which keeps
        # a small rotary inertia m l^3 / 78 so that explicit integration needs no solve.
        lv = l[:, 0, 0]
        diag = (
            m
            * lv[:, None]
            * np.stack(
                [np.full_like(lv, 0.5), lv**2 / 78.0, np.full_like(lv, 0.5), lv**2 / 78.0], axis=1
            )
        )
        return diag[:, :, None] * np.eye(4)[None]
    base = np.array(
        [[156, 22, 54, -13], [22, 4, 13, -3], [54, 13, 156, -22], [-13, -3, -22, 4]], float
    )
    powers = np.array([[0, 1, 0, 1], [1, 2, 1, 2], [0, 1, 0, 1], [1, 2, 1, 2]])
    return m * l / 420.0 * base * l**powers


def hermite(xi: float, l: float) -> np.ndarray:
    """Cubic Hermite shape functions at xi in [0, 1] of an element of length l.

    Parameters
    ----------
    xi : local coordinate, 0 at the first node and 1 at the second [-]
    l : element length [m]

    Returns
    -------
    n : the four shape functions for the DoFs (w1, phi1, w2, phi2) of eq. (24)
        [-, m, -, m]
    """
    return np.array(
        [
            1 - 3 * xi**2 + 2 * xi**3,
            l * (xi - 2 * xi**2 + xi**3),
            3 * xi**2 - 2 * xi**3,
            l * (-(xi**2) + xi**3),
        ]
    )


def hermite_slope(xi: float, l: float) -> np.ndarray:
    """d/dx of the Hermite shape functions [1/m].

    Parameters
    ----------
    xi : local coordinate, 0 at the first node and 1 at the second [-]
    l : element length [m]

    Returns
    -------
    dn : the slopes of the four shape functions of :func:`hermite` [1/m, -, 1/m, -]
    """
    return np.array(
        [
            (-6 * xi + 6 * xi**2) / l,
            1 - 4 * xi + 3 * xi**2,
            (6 * xi - 6 * xi**2) / l,
            -2 * xi + 3 * xi**2,
        ]
    )


def mesh_between(points: np.ndarray, per_interval: int | np.ndarray) -> np.ndarray:
    """Node positions: the given points, each interval split into equal elements.

    Parameters
    ----------
    points : positions that become nodes, increasing [m]
    per_interval : elements in each interval, one number for all or one per interval [-]

    Returns
    -------
    x : node positions [m]
    """
    points = np.asarray(points, float)
    per = np.broadcast_to(np.asarray(per_interval, int), (len(points) - 1,))
    # node j of k in the interval [a, b]: a + (b - a) * j / k, all intervals at once
    a = np.repeat(points[:-1], per)
    span = np.repeat(points[1:] - points[:-1], per)
    k = np.repeat(per, per)
    j = np.arange(1, len(k) + 1) - np.repeat(np.cumsum(per) - per, per)
    return np.concatenate([points[:1], a + span * j / k])


def assemble_beam(
    node_x: np.ndarray,
    dof0: int,
    ei: float,
    m: float,
    lumped: bool,
    gravity: float,
    timoshenko: tuple[float, float] | None = None,
):
    """COO triplets of one beam on nodes ``node_x`` with DoFs dof0 + (2i, 2i+1).

    Parameters
    ----------
    node_x : node positions [m]
    dof0 : DoF of the first node's deflection [-]
    ei : bending stiffness [N m^2]
    m : mass per length [kg/m]
    lumped : diagonal (HRZ) instead of consistent mass
    gravity : gravitational acceleration [m/s^2]
    timoshenko : (shear flexibility EI / (kappa G A) [m^2], rotary inertia rho I
        [kg m]) for Timoshenko elements (:func:`timoshenko_stiffness`,
        :func:`timoshenko_mass`, consistent mass only); None: Euler-Bernoulli

    Returns
    -------
    rows, cols, k_vals, m_vals, f_gravity : the triplets of the stiffness (eq. 25) and
        mass (eq. 26) matrices, and the consistent self-weight load as (dof, value)
        pairs [N, N m]

    Notes
    -----
    Element matrices of eqs. (25)-(26) (:func:`element_stiffness`,
    :func:`element_mass`); the self-weight m g is the consistent load of a uniform
    line load.
    """
    l = np.diff(node_x)
    ne = len(l)
    dofs = dof0 + np.stack(
        [2 * np.arange(ne), 2 * np.arange(ne) + 1, 2 * np.arange(ne) + 2, 2 * np.arange(ne) + 3],
        axis=1,
    )
    if timoshenko is None:
        ke, me = element_stiffness(ei, l), element_mass(m, l, lumped)
    else:
        ke = timoshenko_stiffness(ei, timoshenko[0], l)
        me = timoshenko_mass(m, timoshenko[1], timoshenko[0], l)
    rows = np.repeat(dofs, 4, axis=1).ravel()
    cols = np.tile(dofs, (1, 4)).ravel()
    q = m * gravity  # the consistent load of a uniform q is the same for Timoshenko
    fe = np.stack([q * l / 2, q * l**2 / 12, q * l / 2, -q * l**2 / 12], axis=1)
    return rows, cols, ke.ravel(), me.ravel(), (dofs.ravel(), fe.ravel())


@njit(cache=True)
def local_flexibility(l: float, xi: float, ei: float, s: float = 0.0) -> float:
    """Deflection of a clamped element under a unit load at a = xi l, b = l - a.

    What the cubic interpolation of the nodal values misses under a point load inside
    an element [m/N]; the static rail deflection and both time integrators add it.
    Euler-Bernoulli: a^3 b^3 / (3 EI l^3). Timoshenko (shear flexibility s > 0):
    a b (a^2 b^2 + 3 s (a^2 + 3 a b + b^2) + 36 s^2) / (3 EI l (l^2 + 12 s)), the
    exact clamped-clamped deflection, which tends to the former as s -> 0.

    Parameters
    ----------
    l : element length [m]
    xi : position of the load in the element, 0..1 [-]
    ei : bending stiffness [N m^2]
    s : shear flexibility EI / (kappa G A) [m^2]; 0: Euler-Bernoulli
    """
    if s == 0.0:
        return l**3 * xi**3 * (1.0 - xi) ** 3 / (3.0 * ei)
    a = xi * l
    b = l - a
    return (
        a
        * b
        * (a * a * b * b + 3.0 * s * (a * a + 3.0 * a * b + b * b) + 36.0 * s * s)
        / (3.0 * ei * l * (l * l + 12.0 * s))
    )


@njit(cache=True)
def rail_shape_into(xi: float, l: float, out: np.ndarray, s: float = 0.0) -> None:
    """The deflection shape functions of a rail element at xi, written into ``out``:
    cubic Hermite (s = 0, as :func:`hermite`) or the Timoshenko element's; what the
    kernels evaluate under each wheel, without allocating.

    Parameters
    ----------
    xi : local coordinate, 0 at the first node and 1 at the second [-]
    l : element length [m]
    out : array of four, overwritten [-, m, -, m]
    s : shear flexibility EI / (kappa G A) [m^2]; 0: Euler-Bernoulli
    """
    if s == 0.0:
        out[0] = 1 - 3 * xi**2 + 2 * xi**3
        out[1] = l * (xi - 2 * xi**2 + xi**3)
        out[2] = 3 * xi**2 - 2 * xi**3
        out[3] = l * (-(xi**2) + xi**3)
        return
    p = 12.0 * s / (l * l)
    d = 1.0 + p
    out[0] = (1 - xi) * (1 + p + xi - 2 * xi**2) / d
    out[1] = l * xi * (1 - xi) * (2 + p - 2 * xi) / (2 * d)
    out[2] = xi * (p + 3 * xi - 2 * xi**2) / d
    out[3] = -l * xi * (1 - xi) * (p + 2 * xi) / (2 * d)


def timoshenko_shapes(xi: float, l: float, s: float) -> tuple[np.ndarray, np.ndarray]:
    """Deflection and rotation shape functions of the Timoshenko element at xi.

    Parameters
    ----------
    xi : local coordinate, 0 at the first node and 1 at the second [-]
    l : element length [m]
    s : shear flexibility EI / (kappa G A) [m^2]; 0 gives :func:`hermite`

    Returns
    -------
    nw, nt : the deflection [-, m, -, m] and rotation [1/m, -, 1/m, -] shape functions
        for the DoFs (w1, phi1, w2, phi2)
    """
    nw = np.empty(4)
    getattr(rail_shape_into, "py_func", rail_shape_into)(xi, l, nw, s)
    p = 12.0 * s / l**2
    d = 1.0 + p
    nt = np.array(
        [
            6 * xi * (xi - 1) / (l * d),
            (1 - xi) * (1 + p - 3 * xi) / d,
            -6 * xi * (xi - 1) / (l * d),
            xi * (p + 3 * xi - 2) / d,
        ]
    )
    return nw, nt


def timoshenko_stiffness(ei: float, s: float, l: np.ndarray) -> np.ndarray:
    """Stiffness matrices of Timoshenko elements, DoFs (w1, phi1, w2, phi2).

    Parameters
    ----------
    ei : bending stiffness [N m^2]
    s : shear flexibility EI / (kappa G A) [m^2]; 0 gives :func:`element_stiffness`
    l : element lengths [m], shape (ne,)

    Returns
    -------
    (ne, 4, 4) array [N/m, N, N m]
    """
    l = np.asarray(l, float)[:, None, None]
    p = 12.0 * s / l**2
    one = np.ones_like(l)
    k = np.concatenate(
        [
            np.concatenate([12 * one, 6 * l, -12 * one, 6 * l], axis=2),
            np.concatenate([6 * l, (4 + p) * l**2, -6 * l, (2 - p) * l**2], axis=2),
            np.concatenate([-12 * one, -6 * l, 12 * one, -6 * l], axis=2),
            np.concatenate([6 * l, (2 - p) * l**2, -6 * l, (4 + p) * l**2], axis=2),
        ],
        axis=1,
    )
    return ei / (l**3 * (1.0 + p)) * k


#: Gauss-Legendre points and weights on [0, 1]: exact for the element's polynomials of
#: degree up to 7 (products of two cubics).
_GAUSS_XI, _GAUSS_W = (
    (np.polynomial.legendre.leggauss(4)[0] + 1.0) / 2.0,
    np.polynomial.legendre.leggauss(4)[1] / 2.0,
)


def timoshenko_mass(m: float, rho_i: float, s: float, l: np.ndarray) -> np.ndarray:
    """Consistent mass matrices of Timoshenko elements: translation and rotary inertia.

    Parameters
    ----------
    m : mass per length rho A [kg/m]
    rho_i : rotary inertia per length rho I [kg m]
    s : shear flexibility EI / (kappa G A) [m^2]
    l : element lengths [m], shape (ne,)

    Returns
    -------
    (ne, 4, 4) array [kg, kg m, kg m^2]

    Notes
    -----
    M = int (m Nw Nw^T + rho I Nt Nt^T) dx with the shape functions of
    :func:`timoshenko_shapes`, integrated exactly by four-point Gauss quadrature; with
    s = 0 and rho I = 0 it is eq. (26).
    """
    l = np.asarray(l, float)
    out = np.zeros((len(l), 4, 4))
    for e, le in enumerate(l):
        for xi, wt in zip(_GAUSS_XI, _GAUSS_W):
            nw, nt = timoshenko_shapes(xi, le, s)
            out[e] += wt * le * (m * np.outer(nw, nw) + rho_i * np.outer(nt, nt))
    return out
