"""Wheel-rail contact: the Hertz law of eqs. (37)-(38) with loss of contact."""

from __future__ import annotations

import numpy as np

from ..errors import InputError

__all__ = ["hertz_constant", "hertz_force", "hertz_deflection"]


def hertz_constant(wheel_radius: float) -> float:
    """Hertz contact constant G [m/N^(2/3)], eq. (38): G = 4.57 R^-0.149 1e-8.

    Parameters
    ----------
    wheel_radius : wheel radius R [m]

    Notes
    -----
    Eq. (38) of the dissertation.

    References
    ----------
    Zhai, W. (2020). Vehicle-Track Coupled Dynamics. Springer (conical tread).
    """
    if not wheel_radius > 0:
        raise InputError("wheel_radius: must be positive")
    return 4.57 * wheel_radius ** (-0.149) * 1e-8


def hertz_force(compression: np.ndarray | float, g: float):
    """Contact force [N] for a compression delta = u_w - u_r - eta [m], eq. (37).

    Parameters
    ----------
    compression : compression delta of the contact, scalar or array [m]
    g : Hertz contact constant G [m/N^(2/3)]

    Notes
    -----
    Eq. (37) is garbled in print (docs/model.md, reading the dissertation):
    P = (delta / G)^(3/2) for delta > 0, zero otherwise (the wheel loses contact).
    """
    d = np.maximum(np.asarray(compression, float), 0.0)
    return (d / g) ** 1.5


def hertz_deflection(force: float, g: float) -> float:
    """Compression delta = G P^(2/3) [m] under a contact force P [N].

    Parameters
    ----------
    force : contact force P; a negative force counts as 0 [N]
    g : Hertz contact constant G [m/N^(2/3)]

    Notes
    -----
    The inverse of eq. (37), see :func:`hertz_force`.
    """
    return g * max(force, 0.0) ** (2.0 / 3.0)
