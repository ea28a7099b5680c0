"""The vehicle on a rigid rail: a test model, not the dissertation's.

The half vehicle of Module II (the same matrices, the same Hertz law, eq. 38) runs
over a rail top that does not move: the wheel-rail force is
P = ((w - eta(x)) / G)^1.5 for a compression w - eta > 0, with w the wheel's
displacement and eta the rail top's irregularity under it (both downwards positive).
It is the limit of a track infinitely stiff and heavy under the contact, the classical
reading of the P1 force of a wheel striking a rigid rail. The minimum-length study uses
it as its ``"rigid"`` ramp, to test whether Table 6-10 behaves as if the wheel struck a
rigid rail; the plain model keeps the track.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..vehicle.model import VehicleModel, vehicle_static_state

__all__ = ["RigidRailRun", "rigid_rail_run"]


@dataclass(frozen=True)
class RigidRailRun:
    """Histories of a run on a rigid rail (SI units, arrays (n_steps, n_wheels))."""

    time: np.ndarray  #: [s]
    wheel_x: np.ndarray  #: wheel positions [m]
    force: np.ndarray  #: wheel-rail force [N]
    static_wheel_load: float  #: [N]

    @property
    def dynamic_factor_percent(self) -> float:
        """Largest force above the static wheel load [%]."""
        return float(100.0 * (self.force.max() / self.static_wheel_load - 1.0))


def _static(model: VehicleModel) -> tuple[np.ndarray, np.ndarray]:
    """The vehicle at rest on a level rigid rail: the wheels sink by G P^(2/3)."""
    p = np.full(model.n_wheels, model.static_wheel_load)
    for _ in range(50):
        u, p_new = vehicle_static_state(model, model.hertz_g * np.maximum(p, 0.0) ** (2 / 3))
        if np.max(np.abs(p_new - p)) < 1e-9 * model.static_wheel_load:
            return u, p_new
        p = p_new
    return u, p


def rigid_rail_run(
    model: VehicleModel,
    speed: float,
    profile: tuple[np.ndarray, np.ndarray],
    x_lead0: float,
    distance: float,
    sign: float = 1.0,
    time_step: float = 5e-5,
) -> RigidRailRun:
    """One run of the vehicle over a rigid rail with the irregularity ``profile``.

    Parameters
    ----------
    model : the half vehicle (:func:`~tracktransition.vehicle.model.build_vehicle`)
    speed : [m/s]
    profile : (x [m], eta [m]) of the rail top, downwards positive, level (0) at the
        start; linear between samples
    x_lead0 : leading wheel's position at the start [m]
    distance : distance run [m]
    sign : +1 travelling towards larger x, -1 towards smaller
    time_step : largest step of the integrator and the spacing of the histories [s]

    Returns
    -------
    the run's histories

    Notes
    -----
    M u'' + C u' + K u = f - B^T P(B u, x(t)), integrated by scipy's explicit
    Runge-Kutta 4(5) with steps no longer than ``time_step`` (the kinks of a linear
    ramp make the contact velocity jump; 50 us resolves the wheel-on-Hertz-spring
    period of about 5 ms with a hundred steps).
    """
    px, pe = (np.asarray(a, float) for a in profile)
    minv = np.linalg.inv(model.M)
    B, K, C, f, g = model.B, model.K, model.C, model.f, model.hertz_g
    n = K.shape[0]
    offsets = model.wheel_offset

    def wheel_x(t):
        return x_lead0 + sign * (speed * np.asarray(t)[..., None] - offsets)

    def force(u, t):
        d = B @ u - np.interp(wheel_x(t), px, pe)
        return np.where(d > 0.0, (np.maximum(d, 0.0) / g) ** 1.5, 0.0)

    def rhs(t, y):
        u, v = y[:n], y[n:]
        return np.concatenate([v, minv @ (f - K @ u - C @ v - B.T @ force(u, t))])

    u0, _ = _static(model)
    t_end = distance / speed
    t = np.arange(0.0, t_end, time_step)
    from scipy.integrate import solve_ivp  # here: scipy.integrate imports slowly

    sol = solve_ivp(rhs, (0.0, t_end), np.concatenate([u0, np.zeros(n)]), method="RK45",
                    t_eval=t, max_step=time_step, rtol=1e-8, atol=1e-12)  # fmt: skip
    p = np.stack([force(sol.y[:n, k], tk) for k, tk in enumerate(sol.t)])
    return RigidRailRun(sol.t, wheel_x(sol.t), p, model.static_wheel_load)
