"""Track receptance: the two-layer closed form of a continuously supported rail, and
the pinned-pinned frequency."""

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.dynamics.receptance import pinned_pinned_frequency, receptance
from tracktransition.errors import InputError
from tracktransition.inputs import design_from_dict
from tracktransition.track.layout import resolve_layout

#: Rail on pads on sleepers on one spring each: the discrete form of the two-layer model.
TWO_LAYER = {
    "name": "two-layer", "rail": "60E1", "boundary_seats": 20,
    "sections": [{"type": "spring", "name": "sleepers on springs", "length": "120 m",
                  "seat_spacing": "0.6 m",
                  "pad": {"stiffness": "65 kN/mm", "damping": "75 kN*s/m"},
                  "support": {"stiffness": "60 kN/mm", "damping": "30 kN*s/m"}}],
}  # fmt: skip


def two_layer_closed_form(f, design, seat):
    """Infinite Euler-Bernoulli rail on a continuous two-layer support (pad, sleeper
    mass, support spring, each smeared over the spacing): u(0) / F = 1 / (8 EI b^3),
    b^4 = (k_f(w) - m w^2) / (4 EI), k_f the support's dynamic stiffness per length."""
    lay = resolve_layout(design)
    i = lay.seat_index(seat)
    s = 0.6
    ei = design.rail.youngs_modulus * design.rail.second_moment
    w = 2 * np.pi * np.asarray(f)
    kp = (lay.pad_k[i] + 1j * w * lay.pad_c[i]) / s
    kb = (lay.contact_k[i] + 1j * w * lay.contact_c[i]) / s
    ms = lay.sleeper_mass[i] / s
    kf = kp * (kb - w**2 * ms) / (kp + kb - w**2 * ms)
    b = ((kf - design.rail.mass_per_length * w**2) / (4 * ei) + 0j) ** 0.25
    return 1 / (8 * ei * b**3)


@pytest.mark.parametrize("at", ["seat", "midspan"])
def test_two_layer_closed_form(at):
    d = design_from_dict(TWO_LAYER, "test")
    f = np.array([20.0, 50.0, 80.0, 120.0, 200.0, 300.0, 400.0])
    r = receptance(d, 100, at, f)
    h = two_layer_closed_form(f, d, 100)
    np.testing.assert_allclose(np.abs(r.point), np.abs(h), rtol=0.02)
    np.testing.assert_allclose(np.angle(r.point), np.angle(h), atol=0.05)
    assert r.resonances[0][0] == "track on ballast"


def test_pinned_pinned_frequency_of_60E1_on_0_6_m():
    d = tt.load_design("benchmark")
    rail = d.rail
    f_pp = pinned_pinned_frequency(0.6, rail.youngs_modulus * rail.second_moment,
                                   rail.mass_per_length)  # fmt: skip
    assert f_pp == pytest.approx(1420, rel=0.01)  # Euler-Bernoulli (the number)
    r = receptance(d, 40, "midspan", np.linspace(1200, 1700, 101))
    pp = {n: f for n, f, _ in r.resonances}["pinned-pinned"]
    assert pp == pytest.approx(f_pp, rel=0.02)


def test_bad_input():
    d = tt.load_design("benchmark")
    with pytest.raises(InputError, match="at: 'seat' or 'midspan'"):
        receptance(d, 40, "rail head")
    with pytest.raises(InputError, match="seat: 9999"):
        receptance(d, 9999)
    with pytest.raises(InputError, match="frequencies"):
        receptance(d, 40, frequencies=[-5.0])


def test_cli_writes_table_netcdf_and_figure(cli, tmp_path):
    r = cli("receptance", "benchmark", "--seat", "40", "--at", "midspan", "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert "pinned-pinned" in r.stdout and "frequency [Hz]" in r.stdout
    for f in ("receptance.csv", "receptance.nc", "receptance.png"):
        assert (tmp_path / f).exists()
    cli("receptance", "benchmark", "--seat", "0", "--out", tmp_path / "x").assert_input_error(
        "seat: 0 is not a design seat"
    )


def test_receptance_is_the_fourier_transform_of_the_impulse_response():
    """The time-domain model: Newmark (eqs. 4-5) on the same linearised track, a short
    half-sine force pulse on the rail over seat 25; the ratio of the Fourier transforms
    of the rail's deflection and of the force is the point receptance."""
    from tracktransition.dynamics.linear import newmark_linear
    from tracktransition.dynamics.system import linearised
    from tracktransition.static.equilibrium import self_weight_equilibrium
    from tracktransition.track.assembly import ModelOptions, build_track

    table = {**TWO_LAYER, "sections": [{**TWO_LAYER["sections"][0], "length": "30 m"}]}
    d = design_from_dict(table, "test")
    track = build_track(d, ModelOptions(4, False))
    K, C, M = linearised(track, self_weight_equilibrium(track))
    a = 2 * int(np.argmin(np.abs(track.rail_x - track.layout.x[track.layout.seat_index(25)])))
    dt, n, tau = 4e-5, 6000, 2e-4  # 0.24 s: every mode below 1 kHz has died out by then

    def pulse(t):
        f = np.zeros(track.n_dof)
        f[a] = np.sin(np.pi * t / tau) if t < tau else 0.0
        return f

    u = newmark_linear(M, C, K, pulse, np.zeros(track.n_dof), np.zeros(track.n_dof), dt, n)[:, a]
    force = np.array([pulse(k * dt)[a] for k in range(n + 1)])
    freq = np.fft.rfftfreq(n + 1, dt)
    h_time = np.fft.rfft(u) / np.fft.rfft(force)
    f = np.array([20.0, 60.0, 100.0, 170.0, 300.0, 500.0, 800.0])
    h = receptance(d, 25, "seat", f).point
    h_t = np.interp(f, freq, h_time.real) + 1j * np.interp(f, freq, h_time.imag)
    np.testing.assert_allclose(np.abs(h_t), np.abs(h), rtol=0.01)
    np.testing.assert_allclose(np.angle(h_t), np.angle(h), atol=0.01)
