import itertools
import math

import numpy as np
import pytest
from scipy import integrate

from tracktransition.geometry.irregularity import (
    SPECTRA,
    FRASpectrum,
    GermanSpectrum,
    band_variance,
    generate,
    periodogram,
    psd,
)

# Published constants (see the module docstring for the sources):
# name -> (A_v [m^2 rad/m], Omega_c [rad/m], Omega_r [rad/m]).
GERMAN_VERTICAL = {
    "german-low": (4.032e-7, 0.8246, 0.0206),
    "german-high": (1.080e-6, 0.8246, 0.0206),
}
# FRA class -> A_v [cm^2 rad/m]; Omega_c = 0.8245 rad/m, k = 0.25.
FRA_VERTICAL = {1: 1.2107, 2: 1.0181, 3: 0.6816, 4: 0.5376, 5: 0.2095, 6: 0.0339}

BAND = (1.0, 80.0)  # default wavelength band [m]


def german_closed_form_variance(a_v, omega_c, omega_r, lmin, lmax):
    """int S dOmega; partial fractions: S = A_v Oc^2/(Oc^2-Or^2) (1/(W^2+Or^2) - 1/(W^2+Oc^2))."""

    def prim(w):
        return (
            a_v
            * omega_c**2
            / (omega_c**2 - omega_r**2)
            * (math.atan(w / omega_r) / omega_r - math.atan(w / omega_c) / omega_c)
        )

    return prim(2 * math.pi / lmin) - prim(2 * math.pi / lmax)


def gaussian_rel_se_of_variance(name, length, lmin=BAND[0], lmax=BAND[1]):
    """Relative standard error of the sample variance of one Gaussian profile of ``length``:
    Var(s^2) ~ (2/L) int R(tau)^2 dtau = (2 pi / L) int S^2 dOmega (one-sided S). The
    random-phase generator (fixed amplitudes) scatters less than a Gaussian process, so
    this is a conservative yardstick."""
    s2, _ = integrate.quad(
        lambda w: psd(name, w) ** 2, 2 * math.pi / lmax, 2 * math.pi / lmin, limit=200
    )
    return math.sqrt(2 * math.pi * s2 / length) / band_variance(name, lmin, lmax)


# --- spectra --------------------------------------------------------------------------------


def test_registry_holds_the_published_constants():
    for name, (a_v, oc, orr) in GERMAN_VERTICAL.items():
        assert SPECTRA[name] == GermanSpectrum(a_v=a_v, omega_c=oc, omega_r=orr)
    for c, a_cm2 in FRA_VERTICAL.items():
        s = SPECTRA[f"fra-{c}"]
        assert isinstance(s, FRASpectrum)
        assert s.a_v == pytest.approx(a_cm2 * 1e-4, rel=1e-12)
        assert (s.omega_c, s.k) == (0.8245, 0.25)
    with pytest.raises(TypeError):
        SPECTRA["mine"] = SPECTRA["german-low"]  # read-only registry


def test_psd_formulas():
    w = np.array([0.0, 0.0206, 0.8246, 2 * np.pi])
    a_v, oc, orr = GERMAN_VERTICAL["german-low"]
    expected = a_v * oc**2 / ((w**2 + orr**2) * (w**2 + oc**2))
    np.testing.assert_allclose(psd("german-low", w), expected, rtol=1e-14)
    # at Omega = Omega_c: S = A_v / (2 (Oc^2 + Or^2))
    assert psd("german-high", 0.8246) == pytest.approx(1.080e-6 / (2 * (0.8246**2 + 0.0206**2)))
    # FRA: S = k A_v Oc^2 / (W^2 (W^2 + Oc^2)); at W = Oc it is k A_v / (2 Oc^2)
    assert psd("fra-6", 0.8245) == pytest.approx(0.25 * 0.0339e-4 / (2 * 0.8245**2))
    assert np.isinf(psd("fra-1", 0.0))
    # classes are ordered: class 1 is the roughest
    s = [float(psd(f"fra-{c}", 1.0)) for c in range(1, 7)]
    assert s == sorted(s, reverse=True)


@pytest.mark.parametrize("name", sorted(GERMAN_VERTICAL))
def test_band_variance_against_closed_form(name):
    a_v, oc, orr = GERMAN_VERTICAL[name]
    for lmin, lmax in ((1.0, 80.0), (3.0, 25.0), (0.5, 300.0)):
        assert band_variance(name, lmin, lmax) == pytest.approx(
            german_closed_form_variance(a_v, oc, orr, lmin, lmax), rel=1e-9
        )


# --- generator ------------------------------------------------------------------------------


def test_grid_seed_and_scale():
    x, a = generate("german-low", 1000.0, 0.25, seed=7)
    assert x.shape == a.shape == (4001,)
    assert x[0] == 0.0 and x[-1] == pytest.approx(1000.0) and np.allclose(np.diff(x), 0.25)
    _, b = generate("german-low", 1000.0, 0.25, seed=7)
    np.testing.assert_array_equal(a, b)  # same seed: identical
    _, c = generate("german-low", 1000.0, 0.25, seed=8)
    assert np.abs(a - c).max() > 0.5 * a.std()  # another seed: another profile
    assert abs(np.corrcoef(a, c)[0, 1]) < 0.2
    _, d = generate("german-low", 1000.0, 0.25, seed=7, amplitude_scale=2.5)
    np.testing.assert_allclose(d, 2.5 * a, rtol=1e-15)
    # the last point is the largest multiple of dx not beyond length
    x, _ = generate("german-low", 10.3, 0.25, seed=1)
    assert x[-1] == pytest.approx(10.25) and x.size == 42


def test_high_spectrum_is_rougher_than_low_by_sqrt_av_ratio():
    ratio = math.sqrt(1.080e-6 / 4.032e-7)
    # same seed: same phases, amplitudes scale with sqrt(A_v), so the ratio is exact
    _, lo = generate("german-low", 1000.0, 0.25, seed=3)
    _, hi = generate("german-high", 1000.0, 0.25, seed=3)
    assert hi.std() / lo.std() == pytest.approx(ratio, rel=1e-12)
    # independent seeds: the ratio of means of 8 std's each; each std has a relative error
    # of at most half the Gaussian relative error of the variance, so 4 standard errors
    # of the difference of two such means bound the ratio.
    s_lo = np.mean([generate("german-low", 2000.0, 0.25, seed=s)[1].std() for s in range(8)])
    s_hi = np.mean(
        [generate("german-high", 2000.0, 0.25, seed=s)[1].std() for s in range(100, 108)]
    )
    se = 0.5 * gaussian_rel_se_of_variance("german-low", 2000.0) / math.sqrt(8)
    assert s_hi / s_lo == pytest.approx(ratio, rel=4 * math.sqrt(2) * se)


@pytest.mark.parametrize("name", ["german-low", "german-high", "fra-6"])
def test_variance_equals_band_integral_of_psd(name):
    n_seeds, length = 16, 4000.0
    target = band_variance(name, *BAND)
    var = np.array([np.var(generate(name, length, 0.25, seed=s)[1]) for s in range(n_seeds)])
    # Tolerance: 4 standard errors of the mean of n_seeds sample variances, the standard
    # error from Gaussian theory (gaussian_rel_se_of_variance: ~9 % per 4 km profile, so
    # ~2.3 % on the mean of 16 and a ~9 % tolerance). The random-phase profiles scatter
    # about ten times less (~0.7-1 % per profile), so this holds for any seeds, and it
    # still rejects a factor 2 (a one- vs two-sided reading of the spectrum).
    tol = 4 * gaussian_rel_se_of_variance(name, length) / math.sqrt(n_seeds)
    assert var.mean() == pytest.approx(target, rel=tol)
    # and the relative spread between seeds stays within the Gaussian yardstick
    assert var.std(ddof=1) / target < gaussian_rel_se_of_variance(name, length)


def test_white_spectrum_from_a_callable():
    s0 = 2e-7  # [m^2/(rad/m)]
    lmin, lmax = 2.0, 20.0
    target = s0 * (2 * np.pi / lmin - 2 * np.pi / lmax)
    assert band_variance(lambda w: np.full_like(w, s0), lmin, lmax) == pytest.approx(target)
    var = [
        np.var(
            generate(
                lambda w: np.full_like(w, s0),
                2000.0,
                0.2,
                seed=s,
                wavelength_min=lmin,
                wavelength_max=lmax,
            )[1]
        )
        for s in range(8)
    ]
    # Gaussian theory for a white band of width B: rel. SE of s^2 = sqrt(2 pi / (L B)),
    # here 0.033 per profile; 4 standard errors of the mean of 8 (~4.7 %).
    rel_se = math.sqrt(2 * np.pi / (2000.0 * (2 * np.pi / lmin - 2 * np.pi / lmax)))
    assert np.mean(var) == pytest.approx(target, rel=4 * rel_se / math.sqrt(8))


# --- periodogram ----------------------------------------------------------------------------


def test_periodogram_normalisation_with_a_sinusoid():
    dx, a, wl = 0.25, 3e-3, 12.5  # 12.5 m fits 80 times into 1000 m
    x = dx * np.arange(4000)
    eta = a * np.sin(2 * np.pi * x / wl)
    for seg in (None, 100.0):
        w, s = periodogram(x, eta, seg)
        assert w[0] == 0.0 and w[-1] == pytest.approx(np.pi / dx)
        assert np.sum(s) * (w[1] - w[0]) == pytest.approx(a**2 / 2, rel=1e-6)
        assert w[np.argmax(s)] == pytest.approx(2 * np.pi / wl)


@pytest.mark.parametrize("name", ["german-low", "fra-6"])
def test_welch_estimate_matches_psd_in_bands(name):
    length, dx, seg = 8000.0, 0.25, 400.0
    x, eta = generate(name, length, dx, seed=2024)
    w, s_est = periodogram(x, eta, segment_length=seg)
    s_true = psd(name, w)
    n_seg = int(round(seg / dx))
    k = (x.size - n_seg) // (n_seg // 2) + 1  # Welch segments (50 % overlap)
    # octave bands from 40 m to 1.25 m: inside the 1-80 m band and clear of its edges by
    # more than the Hann main lobe (2 bins of 2 pi / 400 m)
    edges = 2 * np.pi / np.geomspace(40.0, 1.25, 6)
    for lo, hi in itertools.pairwise(edges):
        m = (w >= lo) & (w < hi)
        t = s_true[m]
        ratio = s_est[m].sum() / t.sum()
        # Gaussian chi^2 theory: a Welch bin has relative variance 1.056 / k (Hann, 50 %
        # overlap); neighbouring Hann bins correlate in power by 4/9 and 1/36, so the
        # S-weighted band sum has a relative variance below 1.056 (1 + 8/9 + 1/18) / k *
        # sum(t^2) / sum(t)^2 (~8 % in the lowest octave, ~2 % in the highest). 4 standard
        # errors; leakage and curvature bias measured at about 1 % at most (lowest octave,
        # mean over 300 seeds). The random-phase profiles scatter about three times less
        # than a Gaussian process (2.4 % in the lowest octave, 0.6 % in the highest).
        se = math.sqrt(1.056 * (1 + 8 / 9 + 1 / 18) / k * np.sum(t**2) / np.sum(t) ** 2)
        assert ratio == pytest.approx(1.0, abs=4 * se), (2 * np.pi / hi, 2 * np.pi / lo)


# --- validation -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, arg",
    [
        (dict(length=0.0), "length"),
        (dict(length=-5.0), "length"),
        (dict(length=float("nan")), "length"),
        (dict(dx=0.0), "dx"),
        (dict(dx=0.5), "dx"),  # = wavelength_min / 2
        (dict(dx=0.6), "dx"),
        (dict(length=0.1, dx=0.2), "dx"),
        (dict(wavelength_min=80.0), "wavelength_min"),
        (dict(wavelength_min=100.0), "wavelength_min"),
        (dict(wavelength_min=-1.0), "wavelength_min"),
        (dict(wavelength_max="long"), "wavelength_max"),
        (dict(amplitude_scale=-1.0), "amplitude_scale"),
        (dict(amplitude_scale=float("inf")), "amplitude_scale"),
        (dict(name_or_callable="german-medium"), "spectrum"),
        (dict(name_or_callable=42), "spectrum"),
        (dict(name_or_callable=lambda w: -np.ones_like(w)), "spectrum"),
    ],
)
def test_bad_inputs_name_the_argument(kwargs, arg):
    args = dict(name_or_callable="german-low", length=100.0, dx=0.25, seed=0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=arg):
        generate(**args)


def test_unknown_name_lists_the_known_spectra():
    with pytest.raises(ValueError, match="german-high, german-low"):
        generate("german", 100.0, 0.25, seed=0)
    with pytest.raises(ValueError, match=r"name.*fra-6"):
        psd("ore-b176", 1.0)
    with pytest.raises(ValueError, match="omega"):
        psd("german-low", [-1.0, 1.0])


def test_periodogram_bad_inputs():
    x = 0.25 * np.arange(100)
    with pytest.raises(ValueError, match="eta"):
        periodogram(x, np.zeros(99))
    with pytest.raises(ValueError, match="x"):
        periodogram(x**2, np.zeros(100))
    with pytest.raises(ValueError, match="segment_length"):
        periodogram(x, np.zeros(100), segment_length=100.0)
