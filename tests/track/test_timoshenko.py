"""The Timoshenko rail option: its element against closed forms (the pinned-pinned
frequency with shear and rotary inertia, the Euler-Bernoulli limit for long
wavelengths, the clamped element under a point load) and its use in the model."""

import numpy as np
import pytest
import scipy.linalg as sl
import scipy.sparse as sp

import tracktransition as tt
from tracktransition.dynamics.receptance import pinned_pinned_frequency, receptance
from tracktransition.dynamics.setup import PassInputError, PassOptions
from tracktransition.model.design import Rail
from tracktransition.static.equilibrium import loaded_equilibrium, self_weight_equilibrium
from tracktransition.track.assembly import ModelOptions, build_track
from tracktransition.track.beam import (
    assemble_beam,
    element_mass,
    element_stiffness,
    local_flexibility,
    timoshenko_mass,
    timoshenko_shapes,
    timoshenko_stiffness,
)

#: the plain Python function (numba's py_func; itself under NUMBA_DISABLE_JIT=1)
FLEX = getattr(local_flexibility, "py_func", local_flexibility)
RAIL = Rail()  # 60E1, kappa 0.4, nu 0.3
EI, M = RAIL.bending_stiffness, RAIL.mass_per_length
S, RHO_I = RAIL.shear_flexibility, RAIL.rotary_inertia


def simply_supported_frequency(span, n_el, timoshenko):
    """First frequency of a beam of n_el elements pinned at both ends [Hz]."""
    x = np.linspace(0.0, span, n_el + 1)
    r, c, kv, mv, _ = assemble_beam(x, 0, EI, M, False, 0.0, (S, RHO_I) if timoshenko else None)
    n = 2 * len(x)
    K = sp.csr_matrix((kv, (r, c)), shape=(n, n)).toarray()
    Mm = sp.csr_matrix((mv, (r, c)), shape=(n, n)).toarray()
    keep = [i for i in range(n) if i not in (0, n - 2)]  # deflection held at both ends
    w2 = sl.eigh(K[np.ix_(keep, keep)], Mm[np.ix_(keep, keep)], eigvals_only=True)[0]
    return np.sqrt(w2) / (2 * np.pi)


def test_zero_shear_gives_the_euler_bernoulli_element():
    l = np.array([0.6, 0.15])
    k_t, k_eb = timoshenko_stiffness(EI, 0.0, l), element_stiffness(EI, l)
    np.testing.assert_allclose(k_t, k_eb, rtol=1e-14)
    np.testing.assert_allclose(timoshenko_mass(M, 0.0, 0.0, l), element_mass(M, l), atol=1e-12)
    nw, _ = timoshenko_shapes(0.3, 0.6, 0.0)
    assert FLEX(0.6, 0.3, EI, 1e-15) == pytest.approx(FLEX(0.6, 0.3, EI), rel=1e-9)
    np.testing.assert_allclose(nw, [0.784, 0.6 * 0.147, 0.216, -0.6 * 0.063], atol=1e-12)


def test_stiffness_is_the_strain_energy_of_the_shape_functions():
    """K = int EI Nt'^T Nt' + kappa G A (Nw' - Nt)^T (Nw' - Nt) dx, by quadrature."""
    le, h = 0.6, 1e-6
    xg, wg = np.polynomial.legendre.leggauss(6)
    k = np.zeros((4, 4))
    for xi, wt in zip((xg + 1) / 2, wg / 2):
        _, nt = timoshenko_shapes(xi, le, S)
        (w2, t2), (w1, t1) = timoshenko_shapes(xi + h, le, S), timoshenko_shapes(xi - h, le, S)
        dw, dt = (w2 - w1) / (2 * h * le), (t2 - t1) / (2 * h * le)
        k += wt * le * (EI * np.outer(dt, dt) + EI / S * np.outer(dw - nt, dw - nt))
    np.testing.assert_allclose(timoshenko_stiffness(EI, S, np.array([le]))[0], k, rtol=1e-6, atol=1)


def test_pinned_pinned_frequency_closed_form():
    """60E1 on 0.6 m bays: about 1 070 Hz with shear and rotary inertia, 1 420 Hz
    without (the issue's numbers); the element converges to the closed form."""
    f_t = pinned_pinned_frequency(0.6, EI, M, S, RHO_I)
    f_eb = pinned_pinned_frequency(0.6, EI, M)
    assert f_t == pytest.approx(1070, rel=0.01) and f_eb == pytest.approx(1420, rel=0.01)
    assert simply_supported_frequency(0.6, 16, True) == pytest.approx(f_t, rel=1e-3)
    assert simply_supported_frequency(0.6, 16, False) == pytest.approx(f_eb, rel=1e-4)


def test_euler_bernoulli_limit_for_long_wavelengths():
    """A 20 m span (wavelength 40 m): shear and rotary inertia change the first
    frequency by less than 0.05 %."""
    f_t = simply_supported_frequency(20.0, 16, True)
    assert f_t == pytest.approx(pinned_pinned_frequency(20.0, EI, M), rel=5e-4)
    assert f_t < simply_supported_frequency(20.0, 16, False)


def test_local_flexibility_is_the_clamped_element_under_a_point_load():
    """Two Timoshenko elements (a, b) with both outer ends clamped: the condensed
    flexibility of the joint is the closed form used under a wheel."""
    for xi in (0.1, 0.3, 0.5):
        a, b = 0.6 * xi, 0.6 * (1 - xi)
        ka, kb = timoshenko_stiffness(EI, S, np.array([a, b]))
        kc = ka[2:, 2:] + kb[:2, :2]
        assert FLEX(0.6, xi, EI, S) == pytest.approx(np.linalg.inv(kc)[0, 0], rel=1e-9)


@pytest.mark.parametrize("rail_beam", ["euler-bernoulli", "timoshenko"])
def test_static_deflection_between_seats_matches_a_node_there(rail_beam):
    """A load 0.3 m after a seat: one element per bay with the local flexibility
    gives the deflection of a mesh with a node under the load."""
    d = tt.load_design("benchmark")
    out = []
    for ne in (1, 2):
        t = build_track(d, ModelOptions(ne, False, rail_beam))
        base = self_weight_equilibrium(t)
        x = t.layout.x[t.layout.seat_index(50)] + 0.3
        st = loaded_equilibrium(t, base, [(x, 100e3)])
        out.append(t.rail_deflection(st.u, x, 100e3) - t.rail_deflection(base.u, x))
    assert out[0] == pytest.approx(out[1], rel=1e-6)


def test_receptance_pinned_pinned_peak_with_timoshenko():
    d = tt.load_design("benchmark")
    r = receptance(d, 40, "midspan", np.linspace(900, 1250, 71), rail_beam="timoshenko")
    pp = {n: f for n, f, _ in r.resonances}["pinned-pinned"]
    assert r.pinned_pinned_hz == pytest.approx(pinned_pinned_frequency(0.6, EI, M, S, RHO_I))
    assert pp == pytest.approx(r.pinned_pinned_hz, rel=0.02)


def test_static_track_is_softer_with_shear():
    d = tt.load_design("benchmark")
    eb = tt.static_analysis(d).summary.sections
    ti = tt.static_analysis(d, rail_beam="timoshenko").summary.sections
    for a, b in zip(eb, ti):
        assert 1.0 < b.deflection_mm / a.deflection_mm < 1.1


def test_timoshenko_needs_newmark_and_consistent_mass():
    with pytest.raises(PassInputError, match="rail_beam"):
        PassOptions(rail_beam="timoshenko", algorithm="zhai")
    with pytest.raises(PassInputError, match="rail_beam"):
        PassOptions(rail_beam="timoshenko", lumped_mass=True)
    with pytest.raises(PassInputError, match="rail_beam: must be one of"):
        PassOptions(rail_beam="rayleigh")
    with pytest.raises(ValueError, match="rail_beam"):
        ModelOptions(rail_beam="timoshenko", lumped_mass=True)


def test_cli_rail_beam(cli, tmp_path):
    bad = cli("static", "benchmark", "--rail-beam", "shear", "--out", str(tmp_path / "s"))
    bad.assert_input_error("rail_beam")
    ok = cli("receptance", "benchmark", "--seat", "40", "--at", "midspan", "--rail-beam",
             "timoshenko", "--out", str(tmp_path / "r"), "--no-plots")  # fmt: skip
    assert ok.returncode == 0, ok.stderr
    assert "closed form (timoshenko): 1067 Hz" in ok.stdout
