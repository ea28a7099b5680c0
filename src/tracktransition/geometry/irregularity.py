"""Random vertical track irregularity (longitudinal level) from a power spectral density.

A profile eta(x) is drawn by the spectral representation method (Shinozuka & Deodatis
1991): a sum of cosines on an even wavenumber grid, each with the power of the spectrum
over its grid cell and a random phase,

    eta(x) = sum_k sqrt(2 P_k) cos(Omega_k x + phi_k),   P_k = int_cell_k S(Omega) dOmega,

restricted to the wavelength band [wavelength_min, wavelength_max] and evaluated with one
inverse real FFT. S is the one-sided PSD: the integral of S over Omega >= 0 is the
variance. The phases come from ``numpy.random.default_rng(seed)``, so the same seed
gives the same profile bit for bit.

Symbols and units: Omega wavenumber [rad/m] (= 2 pi / wavelength), S [m^2/(rad/m)],
A_v roughness coefficient [m^2 rad/m], Omega_c, Omega_r, cut-off wavenumbers [rad/m],
eta irregularity [m], downwards positive (the tool's convention; the sign is
statistically irrelevant).

Spectra (registry ``SPECTRA``)
------------------------------
``"german-low"``, ``"german-high"``: the German high-speed track spectra for the vertical
profile, low and high interference (geringe / hohe Stoerung),

    S(Omega) = A_v Omega_c^2 / ((Omega^2 + Omega_r^2) (Omega^2 + Omega_c^2)),

Omega_c = 0.8246 rad/m, Omega_r = 0.0206 rad/m, A_v = 4.032e-7 (low) and 1.080e-6 m rad
(high). Usually given for wavelengths of about 1 to 80 m.

``"fra-1"`` ... ``"fra-6"``: the US FRA vertical profile spectra of track classes 1
(worst) to 6 (best),

    S(Omega) = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)),   k = 0.25,

Omega_c = 0.8245 rad/m, A_v = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339 cm^2 rad/m
(stored in m^2 rad/m). Given for wavelengths of about 1.5 to 300 m. Some authors drop k or
use a different prefactor; k = 0.25 follows Lei & Noda (2002).

Whether the published spectra are one- or two-sided is not always stated; this module
reads them as one-sided (variance = integral over Omega >= 0). Read as two-sided, the
standard deviation would be sqrt(2) times larger.

References
----------
German spectra: ORE/ERRI Committee B 176 (1989); as tabulated in W. Zhai, *Vehicle-Track
Coupled Dynamics: Theory and Applications*, Springer 2020, ch. 3, and in X. Lei, *High
Speed Railway Track Dynamics*, Springer 2017, ch. 5 "Track irregularity power spectrum and
numerical simulation". FRA spectra: A. Hamid, K. Rasmussen, M. Baluja, T.-L. Yang,
*Analytical descriptions of track geometry variations*, FRA/ORD-83/03, 1983; X. Lei,
N.-A. Noda, "Analyses of dynamic response of vehicle and track coupling system with random
irregularity of track vertical profile", J. Sound Vib. 258 (2002) 147-165.
Method: M. Shinozuka, G. Deodatis, "Simulation of stochastic processes by spectral
representation", Appl. Mech. Rev. 44 (1991) 191-204.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ..errors import InputError

__all__ = [
    "GermanSpectrum",
    "FRASpectrum",
    "SPECTRA",
    "PROFILE_MARGIN",
    "MAX_SCALE",
    "track_profile",
    "psd",
    "band_variance",
    "generate",
    "periodogram",
]

log = logging.getLogger(__name__)

SpectrumLike = str | Callable[[np.ndarray], np.ndarray]

#: Cut-off wavenumbers of the German spectra [rad/m].
GERMAN_OMEGA_C, GERMAN_OMEGA_R = 0.8246, 0.0206
#: Cut-off wavenumber [rad/m] and prefactor [-] of the FRA spectra.
FRA_OMEGA_C, FRA_K = 0.8245, 0.25

#: Nodes and weights of the Gauss-Legendre rule on [-1, 1] for the cell powers P_k.
_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(4)
#: The wavenumber grid spacing is at most 1/_MIN_PERIODS of the band's lowest wavenumber,
#: so that the longest waves are resolved even on profiles shorter than wavelength_max.
_MIN_PERIODS = 8


@dataclass(frozen=True)
class GermanSpectrum:
    """German track spectrum of the vertical profile, one-sided.

    Parameters
    ----------
    a_v : roughness coefficient A_v [m^2 rad/m]
    omega_c : cut-off wavenumber Omega_c [rad/m]
    omega_r : cut-off wavenumber Omega_r [rad/m]
    """

    a_v: float
    omega_c: float = GERMAN_OMEGA_C
    omega_r: float = GERMAN_OMEGA_R

    def __post_init__(self):
        if not (self.a_v > 0 and self.omega_c > 0 and self.omega_r > 0):
            raise InputError("GermanSpectrum: a_v, omega_c and omega_r must be > 0")

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        """S(Omega) [m^2/(rad/m)] at wavenumbers Omega [rad/m]."""
        w2 = np.square(np.asarray(omega, float))
        return self.a_v * self.omega_c**2 / ((w2 + self.omega_r**2) * (w2 + self.omega_c**2))


@dataclass(frozen=True)
class FRASpectrum:
    """FRA track spectrum of the vertical profile, one-sided; infinite at Omega = 0.

    Parameters
    ----------
    a_v : roughness coefficient A_v [m^2 rad/m] (the FRA tables give cm^2 rad/m)
    omega_c : cut-off wavenumber Omega_c [rad/m]
    k : prefactor [-]
    """

    a_v: float
    omega_c: float = FRA_OMEGA_C
    k: float = FRA_K

    def __post_init__(self):
        if not (self.a_v > 0 and self.omega_c > 0 and self.k > 0):
            raise InputError("FRASpectrum: a_v, omega_c and k must be > 0")

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        """S(Omega) [m^2/(rad/m)] at wavenumbers Omega [rad/m]."""
        w2 = np.square(np.asarray(omega, float))
        with np.errstate(divide="ignore"):
            return self.k * self.a_v * self.omega_c**2 / (w2 * (w2 + self.omega_c**2))


#: FRA A_v of track classes 1..6 [cm^2 rad/m].
_FRA_AV_CM2 = (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339)

#: Named spectra (read-only): name -> one-sided S(Omega) [m^2/(rad/m)].
SPECTRA: MappingProxyType[str, GermanSpectrum | FRASpectrum] = MappingProxyType(
    {
        "german-low": GermanSpectrum(a_v=4.032e-7),
        "german-high": GermanSpectrum(a_v=1.080e-6),
        **{f"fra-{c}": FRASpectrum(a_v=a * 1e-4) for c, a in enumerate(_FRA_AV_CM2, start=1)},
    }
)


def _spectrum(spec: SpectrumLike, arg: str) -> Callable[[np.ndarray], np.ndarray]:
    if isinstance(spec, str):
        try:
            return SPECTRA[spec]
        except KeyError:
            raise InputError(
                f"{arg}: unknown spectrum {spec!r}; known: {', '.join(sorted(SPECTRA))}"
            ) from None
    if callable(spec):
        return spec
    raise InputError(
        f"{arg}: expected a spectrum name or a callable S(omega), got {type(spec).__name__}"
    )


def _evaluate(s: Callable[[np.ndarray], np.ndarray], omega: np.ndarray, arg: str) -> np.ndarray:
    out = np.asarray(s(omega), float)
    if out.shape != omega.shape or not np.all(np.isfinite(out)) or np.any(out < 0):
        raise InputError(
            f"{arg}: the spectrum must return finite values >= 0 of the shape of omega"
        )
    return out


def _number(value, arg: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{arg} must be a real number, got {value!r}") from None
    if not math.isfinite(v):
        raise InputError(f"{arg} must be finite, got {v}")
    return v


def _band(wavelength_min, wavelength_max) -> tuple[float, float]:
    """(Omega_lo, Omega_hi) [rad/m] of a validated wavelength band [m]."""
    lmin = _number(wavelength_min, "wavelength_min")
    lmax = _number(wavelength_max, "wavelength_max")
    if lmin <= 0:
        raise InputError(f"wavelength_min must be > 0 [m], got {lmin}")
    if not lmin < lmax:
        raise InputError(f"wavelength_min must be < wavelength_max, got {lmin} >= {lmax} [m]")
    return 2 * np.pi / lmax, 2 * np.pi / lmin


def psd(name: SpectrumLike, omega) -> np.ndarray:
    """One-sided PSD S(Omega) of a named spectrum.

    Parameters
    ----------
    name : key of ``SPECTRA`` (or a callable S(Omega))
    omega : wavenumbers Omega >= 0 [rad/m]

    Returns
    -------
    S [m^2/(rad/m)], shape of ``omega``; the integral over Omega is the variance [m^2].
    """
    s = _spectrum(name, "name")
    w = np.asarray(omega, float)
    if not np.all(np.isfinite(w)) or np.any(w < 0):
        raise InputError("omega must be finite and >= 0 [rad/m]")
    return np.asarray(s(w), float)


def band_variance(
    name_or_callable: SpectrumLike, wavelength_min: float = 1.0, wavelength_max: float = 80.0
) -> float:
    """Variance [m^2] of the irregularity in a wavelength band: int S(Omega) dOmega.

    Parameters
    ----------
    name_or_callable : key of ``SPECTRA`` or a callable S(Omega) [m^2/(rad/m)]
    wavelength_min, wavelength_max : wavelength band [m]
    """
    s = _spectrum(name_or_callable, "spectrum")
    lo, hi = _band(wavelength_min, wavelength_max)
    # In log Omega the integrand S * Omega is smooth over the decades of the band.
    from scipy import integrate  # imported where used: scipy.signal imports slowly

    val, _ = integrate.quad(
        lambda u: float(s(np.asarray(np.exp(u))) * np.exp(u)),
        math.log(lo),
        math.log(hi),
        epsabs=0.0,
        epsrel=1e-10,
        limit=200,
    )
    return val


def _cell_powers(s, k: np.ndarray, d_omega: float, lo: float, hi: float) -> np.ndarray:
    """P_k = integral of S over [Omega_k -+ d_omega/2] clipped to [lo, hi] [m^2]."""
    a = np.clip((k - 0.5) * d_omega, lo, hi)
    b = np.clip((k + 0.5) * d_omega, lo, hi)
    half = 0.5 * (b - a)
    nodes = 0.5 * (a + b)[:, None] + half[:, None] * _GAUSS_NODES[None, :]
    return half * (_evaluate(s, nodes, "spectrum") @ _GAUSS_WEIGHTS)


def generate(
    name_or_callable: SpectrumLike,
    length: float,
    dx: float,
    seed,
    wavelength_min: float = 1.0,
    wavelength_max: float = 80.0,
    amplitude_scale: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Random vertical irregularity profile by the spectral representation method.

    Parameters
    ----------
    name_or_callable : key of ``SPECTRA`` or a callable one-sided S(Omega) [m^2/(rad/m)]
    length : profile length [m]; x runs from 0 to ``length`` (the last point is the
        largest multiple of ``dx`` not beyond it)
    dx : spacing [m], 0 < dx < wavelength_min / 2 (below the Nyquist limit)
    seed : seed of ``numpy.random.default_rng``: an int gives a reproducible profile
        (same seed, same array), None a fresh one
    wavelength_min, wavelength_max : wavelength band kept [m]
    amplitude_scale : factor on eta [-], for studies of the irregularity amplitude

    Returns
    -------
    x : positions along the track [m], shape (n,)
    eta : irregularity [m], downwards positive, shape (n,); its ensemble variance is
        ``amplitude_scale**2 * band_variance(name_or_callable, wavelength_min,
        wavelength_max)`` at every x.

    Notes
    -----
    The wavenumber grid is Omega_k = k dOmega with dOmega = 2 pi / (M dx), M >= n samples,
    so the profile does not repeat within ``length``; M also keeps dOmega below 1/8 of the
    band's lowest wavenumber. Each component carries the exact power of its grid cell
    within the band (4-point Gauss-Legendre), so the band variance has no quadrature
    error from the grid (a cell straddling the Nyquist wavenumber pi/dx, possible only
    when dx is within a cell of wavelength_min/2, is dropped). Amplitudes are
    deterministic and phases uniform on [0, 2 pi): a profile's own variance then scatters
    far less around the target than that of a Gaussian process would.
    """
    s = _spectrum(name_or_callable, "spectrum")
    length = _number(length, "length")
    dx = _number(dx, "dx")
    lo, hi = _band(wavelength_min, wavelength_max)
    scale = _number(amplitude_scale, "amplitude_scale")
    if length <= 0:
        raise InputError(f"length must be > 0 [m], got {length}")
    if not 0 < dx < 0.5 * float(wavelength_min):
        raise InputError(
            f"dx must satisfy 0 < dx < wavelength_min/2 = "
            f"{0.5 * float(wavelength_min)} [m], got {dx}"
        )
    if dx > length:
        raise InputError(f"dx must not exceed length ({length} m), got {dx}")
    if scale < 0:
        raise InputError(f"amplitude_scale must be >= 0, got {scale}")

    from scipy import fft

    n = int(math.floor(length / dx * (1 + 1e-12))) + 1
    m = fft.next_fast_len(max(n, math.ceil(_MIN_PERIODS * 2 * np.pi / (lo * dx))), real=True)
    m += m % 2
    d_omega = 2 * np.pi / (m * dx)
    # The Nyquist term (k = m/2) is real and would lose half of its power: stop below it.
    k = np.arange(
        max(1, math.ceil(lo / d_omega - 0.5)), min(m // 2 - 1, math.floor(hi / d_omega + 0.5)) + 1
    )
    amp = np.sqrt(2 * _cell_powers(s, k, d_omega, lo, hi))
    phase = np.random.default_rng(seed).uniform(0.0, 2 * np.pi, k.size)
    half = np.zeros(m // 2 + 1, complex)
    half[k] = amp * np.exp(1j * phase)
    # irfft(Y) = (1/m) (2 Re sum_k Y_k exp(i 2 pi k j / m)) for Y_0 = Y_{m/2} = 0
    eta = fft.irfft(half, n=m)[:n] * (0.5 * m)
    log.debug("irregularity: %d components, dOmega = %.3g rad/m, %d samples", k.size, d_omega, n)
    return dx * np.arange(n), scale * eta


#: The largest factor on an irregularity's amplitude [-]: a thousandfold a measured or
#: drawn profile (millimetres) is already a metre; beyond it the contact overflows.
MAX_SCALE = 1e3


#: A profile drawn for a run reaches this far beyond the outer seats [m]: the wheels of
#: a train start and end a vehicle's length outside the track model.
PROFILE_MARGIN = 60.0


def track_profile(
    x_first: float, x_last: float, spectrum: SpectrumLike, seed, scale: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """A profile drawn from ``spectrum`` over a track's seats and :data:`PROFILE_MARGIN`.

    Parameters
    ----------
    x_first, x_last : positions of the first and last rail seat (boundary seats
        included) [m]
    spectrum : key of ``SPECTRA`` or a callable S(Omega)
    seed : seed of the random phases
    scale : factor on the amplitude [-]

    Returns
    -------
    x, eta : positions [m] (every 0.05 m) and irregularity [m], downwards positive
    """
    x0 = x_first - PROFILE_MARGIN
    x, eta = generate(spectrum, x_last + PROFILE_MARGIN - x0, 0.05, seed, amplitude_scale=scale)
    return x + x0, eta


def periodogram(x, eta, segment_length: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD estimate of a profile (Welch, Hann window, 50 % overlap).

    Parameters
    ----------
    x : equally spaced positions [m], shape (n,)
    eta : the profile [m], shape (n,)
    segment_length : Welch segment length [m]; None takes the whole profile (a single
        Hann-windowed periodogram). Shorter segments average more and resolve less
        (resolution 2 pi / segment_length [rad/m]).

    Returns
    -------
    omega : wavenumbers [rad/m], from 0 to pi / dx
    S_est : one-sided PSD [m^2/(rad/m)], normalised so that the integral over omega
        (sum of S_est times the omega spacing) equals the variance of ``eta`` (mean removed,
        up to the window's weighting), the same normalisation as ``psd``.
    """
    x = np.asarray(x, float)
    eta = np.asarray(eta, float)
    if x.ndim != 1 or x.size < 4:
        raise InputError("x must be 1-D with at least 4 points")
    if eta.shape != x.shape:
        raise InputError(f"eta must have the shape of x {x.shape}, got {eta.shape}")
    steps = np.diff(x)
    dx = steps.mean()
    if not dx > 0 or np.abs(steps - dx).max() > 1e-6 * dx:
        raise InputError("x must increase with a constant spacing")
    if segment_length is None:
        nperseg = x.size
    else:
        nperseg = int(round(_number(segment_length, "segment_length") / dx))
        if not 4 <= nperseg <= x.size:
            raise InputError(
                f"segment_length must lie between 4 dx and the profile length "
                f"({x[-1] - x[0] + dx} m), got {segment_length}"
            )
    from scipy import signal

    # welch works in cycles/m: omega = 2 pi f and S_omega = S_f / (2 pi) keep the integral.
    f, s_f = signal.welch(
        eta,
        fs=1.0 / dx,
        window="hann",
        nperseg=nperseg,
        noverlap=nperseg // 2,
        detrend="constant",
        scaling="density",
    )
    return 2 * np.pi * f, s_f / (2 * np.pi)
