"""Ballast pyramid model of Zhai, Wang & Lin (2004): eqs. (29)-(34) of the dissertation."""

from __future__ import annotations

import math

__all__ = [
    "zhai_overlap_height",
    "zhai_ballast_mass",
    "zhai_ballast_mass_as_printed",
    "zhai_pyramid_base_width",
    "zhai_ballast_stiffness",
    "zhai_subgrade_stiffness",
    "series",
]


def series(*k: float) -> float:
    """Stiffness of springs in series [N/m].

    Parameters
    ----------
    *k
        Stiffnesses of the springs [N/m].
    """
    return 1.0 / sum(1.0 / x for x in k)


def zhai_overlap_height(l_s: float, l_b: float, h_b: float, alpha: float) -> float:
    """Height of the overlap of neighbouring load pyramids h_0 [m], eq. (29).

    Parameters
    ----------
    l_s : sleeper spacing [m]
    l_b : sleeper width [m]
    h_b : ballast thickness [m]
    alpha : stress distribution angle [rad]

    Notes
    -----
    Eq. (29): h_0 = h_b - (l_s - l_b) / (2 tan alpha); no overlap when h_0 <= 0.
    """
    return h_b - (l_s - l_b) / (2.0 * math.tan(alpha))


def zhai_ballast_mass(
    l_s: float, l_e: float, l_b: float, h_b: float, alpha: float, rho_b: float
) -> float:
    """Vibrating ballast mass under one rail seat M_b' [kg] (Zhai et al. 2004).

    Parameters
    ----------
    l_s, l_e, l_b : sleeper spacing, effective half-sleeper length, sleeper width [m]
    h_b : ballast thickness [m]
    alpha : stress distribution angle [rad]
    rho_b : ballast density [kg/m^3]

    Notes
    -----
    The load pyramid under the half sleeper (top l_e x l_b, sides spreading at
    alpha) cut by the planes midway to the neighbouring seats, so that each
    overlapping region is shared equally, as the model of Zhai et al. (2004)
    intends. Without overlap (h_0 <= 0) this is the full frustum
    rho_b h_b (l_e l_b + (l_e + l_b) h_b tan a + 4/3 h_b^2 tan^2 a).

    Eq. (30) as printed in the dissertation gives 1030 kg for the Appendix 3-3
    track, more than the whole ballast prism under one bay
    (l_s (l_e + 2 h_b tan a) h_b rho_b = 578 kg), so it cannot be read literally;
    see :func:`zhai_ballast_mass_as_printed`. This function gives 413 kg.

    References
    ----------
    Zhai, W., Wang, K., Lin, J. (2004). Modelling and experiment of railway ballast
    vibrations. Journal of Sound and Vibration 270, 673-683.
    """
    t = math.tan(alpha)
    # depth at which the pyramid reaches the mid-planes to the neighbouring seats
    z = min(h_b, (l_s - l_b) / (2.0 * t))
    frustum = l_e * l_b * z + (l_e + l_b) * t * z**2 + 4.0 / 3.0 * t**2 * z**3
    below = l_s * (l_e * (h_b - z) + t * (h_b**2 - z**2))
    return rho_b * (frustum + below)


def zhai_ballast_mass_as_printed(
    l_s: float, l_e: float, l_b: float, h_b: float, alpha: float, rho_b: float
) -> float:
    """Eq. (30) exactly as printed [kg]; kept for the validation document only.

    Parameters
    ----------
    l_s, l_e, l_b : sleeper spacing, effective half-sleeper length, sleeper width [m]
    h_b : ballast thickness [m]
    alpha : stress distribution angle [rad]
    rho_b : ballast density [kg/m^3]

    Notes
    -----
    Eq. (30) as printed cannot be read literally (it gives more than the whole
    ballast prism under one bay); see :func:`zhai_ballast_mass`.
    """
    t = math.tan(alpha)
    h0 = zhai_overlap_height(l_s, l_b, h_b, alpha)
    return rho_b * (
        l_e * h_b * (l_e + h_b * t)
        + l_e * (h_b**2 - h0**2) * t
        + 4.0 / 3.0 * (h_b**3 - h0**3) * t**2
    )


def zhai_ballast_stiffness(
    l_s: float, l_e: float, l_b: float, h_b: float, alpha: float, e_b: float
) -> float:
    """Ballast stiffness under one rail seat K_b' [N/m], eqs. (31)-(33).

    Parameters
    ----------
    l_s, l_e, l_b : sleeper spacing, effective half-sleeper length, sleeper width [m]
    h_b : ballast thickness [m]
    alpha : stress distribution angle [rad]
    e_b : Young's modulus of ballast [Pa]

    Notes
    -----
    Overlapping pyramids: K_b1 (eq. 32, the part above the overlap) in series with
    K_b2 (eq. 33, the overlapping part). Without overlap: the frustum stiffness of
    Zhai et al. (2004), 2 (l_e - l_b) tan a E_b / ln[(l_e (l_b + 2 h_b tan a)) /
    (l_b (l_e + 2 h_b tan a))].
    """
    t = math.tan(alpha)
    h0 = zhai_overlap_height(l_s, l_b, h_b, alpha)
    if h0 <= 0.0:
        return (
            2.0
            * (l_e - l_b)
            * t
            * e_b
            / math.log(l_e * (l_b + 2 * h_b * t) / (l_b * (l_e + 2 * h_b * t)))
        )
    k1 = 2.0 * t * (l_e - l_b) / math.log(l_e * l_s / (l_b * (l_e + l_s - l_b))) * e_b
    k2 = t * l_s * (l_s - l_b + 2 * l_e + 2 * h_b * t) / (l_b - l_s + 2 * h_b * t) * e_b
    return series(k1, k2)


def zhai_subgrade_stiffness(
    l_s: float, l_e: float, h_b: float, alpha: float, bedding_modulus: float
) -> float:
    """Subgrade stiffness under one rail seat E_f' [N/m], eq. (34).

    Parameters
    ----------
    l_s, l_e : sleeper spacing, effective half-sleeper length [m]
    h_b : ballast thickness [m]
    alpha : stress distribution angle [rad]
    bedding_modulus : subgrade bedding (K30) modulus E_f [N/m^3]

    Notes
    -----
    Eq. (34): E_f' = l_s (l_e + 2 h_b tan a) E_f: the bedding modulus over the base
    of the load pyramid, cut at the seat spacing.
    """
    return l_s * zhai_pyramid_base_width(l_e, h_b, alpha) * bedding_modulus


def zhai_pyramid_base_width(l_e: float, h_b: float, alpha: float) -> float:
    """Width of the pyramid base across the track l_e + 2 h_b tan(alpha) [m].

    Parameters
    ----------
    l_e : effective half-sleeper length [m]
    h_b : ballast thickness [m]
    alpha : stress distribution angle [rad]

    Notes
    -----
    The base of the load pyramid in eq. (34).
    """
    return l_e + 2.0 * h_b * math.tan(alpha)
