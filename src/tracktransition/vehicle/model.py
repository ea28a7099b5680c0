"""Vehicle models on one rail (Appendix 1, eqs. 18-23; §3.3 bogie model).

z positive downwards, x positive in the travel direction, pitch angles positive when
the front goes down, so that a point at offset a ahead of a body's centre moves by
u + a phi. The passenger car and the freight wagon are half vehicles: half the
whole-vehicle masses and inertias of Appendix 3, one primary spring per wheel and one
secondary spring per bogie (docs/model.md, reading the dissertation).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.vehicle import Vehicle
from .contact import hertz_constant

__all__ = ["VehicleModel", "build_vehicle", "vehicle_static_state"]


@dataclass(frozen=True)
class VehicleModel:
    """A vehicle as matrices for the integrators (SI units).

    The wheel displacements are ``B @ u``; a wheel-rail force P (compression +) acts
    on the vehicle as ``-B.T @ P``.
    """

    name: str
    dof_names: tuple[str, ...]
    M: np.ndarray  #: mass (n_v, n_v) [kg, kg m^2]
    C: np.ndarray  #: damping [N s/m]
    K: np.ndarray  #: stiffness [N/m]
    f: np.ndarray  #: constant load: gravity and, for the bogie model, the car body [N]
    B: np.ndarray  #: wheel map (n_w, n_v)
    wheel_offset: np.ndarray  #: distance of each wheel behind the leading wheel [m]
    hertz_g: float  #: G of eq. (38) [m/N^(2/3)]
    static_wheel_load: float  #: [N]
    wheel_mass: float  #: unsprung mass per wheel [kg]

    @property
    def n_wheels(self) -> int:
        """Number of wheels of the half vehicle [-]."""
        return self.B.shape[0]

    @property
    def length(self) -> float:
        """Distance from the leading to the trailing wheel [m]."""
        return float(self.wheel_offset.max())


def _spring(K, i, j, k, ai=0.0, aj=0.0, pi=None, pj=None):
    """Spring k between point (u_i + ai phi_pi) and point (u_j + aj phi_pj)."""
    v = np.zeros(K.shape[0])
    v[i] += 1.0
    if pi is not None:
        v[pi] += ai
    v[j] -= 1.0
    if pj is not None:
        v[pj] -= aj
    K += k * np.outer(v, v)


def _two_stage(v: Vehicle, g: float):
    """10 DoF: car body, two bogies (bounce, pitch), four wheels (eqs. 18-22)."""
    names = ("u_c", "phi_c", "u_t1", "phi_t1", "u_t2", "phi_t2", "u_w1", "u_w2", "u_w3", "u_w4")
    car_mass, car_inertia, l2 = v.car_body()
    mc, jc, mb, jb, mw = (
        car_mass / 2,
        car_inertia / 2,
        v.bogie_mass / 2,
        v.bogie_pitch_inertia / 2,
        v.wheelset_mass / 2,
    )
    M = np.diag([mc, jc, mb, jb, mb, jb, mw, mw, mw, mw])
    K, C = np.zeros((10, 10)), np.zeros((10, 10))
    l1 = v.wheelset_semi_spacing
    for bogie, a in ((2, l2), (4, -l2)):  # bogie 1 ahead of the car body centre
        _spring(K, bogie, 0, v.secondary_stiffness, aj=a, pj=1)
        _spring(C, bogie, 0, v.secondary_damping, aj=a, pj=1)
    for wheel, bogie, a in ((6, 2, l1), (7, 2, -l1), (8, 4, l1), (9, 4, -l1)):
        _spring(K, wheel, bogie, v.primary_stiffness, aj=a, pj=bogie + 1)
        _spring(C, wheel, bogie, v.primary_damping, aj=a, pj=bogie + 1)
    f = np.diag(M).copy() * g
    f[[1, 3, 5]] = 0.0
    B = np.zeros((4, 10))
    B[np.arange(4), np.arange(6, 10)] = 1.0
    offsets = np.array([0.0, 2 * l1, 2 * l2, 2 * l2 + 2 * l1])
    return names, M, C, K, f, B, offsets, mw


def _freight(v: Vehicle, g: float):
    """6 DoF: car body and two bogies carrying their wheelsets rigidly (eq. 23).

    With the wheels following the bogie, the stiff primary stage is rigid and the
    secondary (central) suspension carries the car body.
    """
    names = ("u_c", "phi_c", "u_t1", "phi_t1", "u_t2", "phi_t2")
    car_mass, car_inertia, l2 = v.car_body()
    l1 = v.wheelset_semi_spacing
    mw = v.wheelset_mass / 2
    mc, jc = car_mass / 2, car_inertia / 2
    mb = v.bogie_mass / 2 + 2 * mw
    jb = v.bogie_pitch_inertia / 2 + 2 * mw * l1**2
    M = np.diag([mc, jc, mb, jb, mb, jb])
    K, C = np.zeros((6, 6)), np.zeros((6, 6))
    for bogie, a in ((2, l2), (4, -l2)):
        _spring(K, bogie, 0, v.secondary_stiffness, aj=a, pj=1)
        _spring(C, bogie, 0, v.secondary_damping, aj=a, pj=1)
    f = np.array([mc, 0.0, mb, 0.0, mb, 0.0]) * g
    B = np.zeros((4, 6))
    for w, (bogie, a) in enumerate(((2, l1), (2, -l1), (4, l1), (4, -l1))):
        B[w, bogie], B[w, bogie + 1] = 1.0, a  # eq. (23)
    offsets = np.array([0.0, 2 * l1, 2 * l2, 2 * l2 + 2 * l1])
    return names, M, C, K, f, B, offsets, mw


def _bogie(v: Vehicle, g: float):
    """4 DoF bogie model of §3.3: bogie bounce and pitch, two wheels.

    The car body's share of the static wheel load acts as a constant force on the
    bogie centre (the soft secondary stage decouples the car body's motion). The
    masses of Table 3-3 are taken as they stand, not halved: this model is not a half
    of a whole vehicle (its 95 kN wheel load is given, not total mass g / 8, which
    would be 26.8 kN), and §3.3 loads one rail with it (see docs/validation.md for
    the half-mass variant).
    """
    names = ("u_t", "phi_t", "u_w1", "u_w2")
    mb, jb, mw = v.bogie_mass, v.bogie_pitch_inertia, v.wheelset_mass
    l1 = v.wheelset_semi_spacing
    M = np.diag([mb, jb, mw, mw])
    K, C = np.zeros((4, 4)), np.zeros((4, 4))
    for wheel, a in ((2, l1), (3, -l1)):
        _spring(K, wheel, 0, v.primary_stiffness, aj=a, pj=1)
        _spring(C, wheel, 0, v.primary_damping, aj=a, pj=1)
    w = v.wheel_load(g)
    f = np.array([2 * w - (mb + 2 * mw) * g + mb * g, 0.0, mw * g, mw * g])
    B = np.zeros((2, 4))
    B[0, 2] = B[1, 3] = 1.0
    return names, M, C, K, f, B, np.array([0.0, 2 * l1]), mw


_BUILDERS = {"passenger": _two_stage, "freight": _freight, "bogie": _bogie}


def build_vehicle(vehicle: Vehicle, gravity: float = 9.81) -> VehicleModel:
    """Matrices of the half vehicle.

    Parameters
    ----------
    vehicle : the vehicle's parameters (whole-vehicle values)
    gravity : gravitational acceleration g [m/s^2]

    Notes
    -----
    Passenger vehicles: the 10-DoF model of eqs. (18)-(22); freight wagons: the wheels
    follow the bogie rigidly (eq. 23); the bogie model of §3.3. The static wheel load
    is the vehicle's weight shared equally by its wheels; the Hertz constant is that
    of eq. (38).
    """
    names, M, C, K, f, B, offsets, mw = _BUILDERS[vehicle.kind](vehicle, gravity)
    # statically determinate: every wheel carries an equal share of the weight
    w = float(f.sum() / B.shape[0])
    return VehicleModel(
        name=vehicle.name,
        dof_names=names,
        M=M,
        C=C,
        K=K,
        f=f,
        B=B,
        wheel_offset=offsets,
        hertz_g=hertz_constant(vehicle.wheel_radius),
        static_wheel_load=w,
        wheel_mass=mw,
    )


def vehicle_static_state(
    model: VehicleModel, wheel_disp: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Vehicle displacements and wheel loads with the wheels at ``wheel_disp`` [m].

    Solves ``[K B^T; B 0] [u; P] = [f; u_w]``, i.e. K u = f - B^T P with B u = u_w: the
    equilibrium of the vehicle with its wheels held at the given positions; P are the
    wheel-rail forces that hold them.

    Parameters
    ----------
    model : the vehicle's matrices
    wheel_disp : displacement u_w of each wheel, downwards positive [m]

    Returns
    -------
    u, P : vehicle displacements [m, rad] and wheel-rail forces [N]
    """
    n, nw = model.K.shape[0], model.n_wheels
    A = np.zeros((n + nw, n + nw))
    A[:n, :n] = model.K
    A[:n, n:] = model.B.T
    A[n:, :n] = model.B
    rhs = np.concatenate([model.f, wheel_disp])
    x = np.linalg.solve(A, rhs)
    return x[:n], x[n:]
