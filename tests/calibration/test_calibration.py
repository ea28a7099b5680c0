"""Calibration of the subgrade bedding modulus from measured rail deflections (§3.4).

Synthetic measurements: the deflection with the wheel over each seat in turn
(s_F - s_0 of eq. 15) of a design with a known modulus profile, plus Gaussian noise
of 0.02 mm, fed back to the design the profile is unknown to. The superstructure is
that of the §3.4.1 measurement (Table 3-4: 60E1, pads 200 kN/mm, 150 kg half
sleepers at 0.6 m, ballast E = 150 N/mm^2, 0.3 m) under the 95 kN wheel of §3.4.

How exactly a modulus can be recovered is set by the noise: a deflection error
sigma gives about sigma / (s S_i) in ln E_f for a change shared by the neighbours
(S_i ~ 0.45 the row sum of the sensitivity, s ~ 1.3-1.8 mm here: ~3 %) and more for
changes from seat to seat. The neighbour term of the defaults trades that for
smoothing; on the soft-patch case below the largest error over the seeds 0-9 lies
between 2 % and 6 % (least squares) and 3.5 % and 7 % (fixed point); seed 0 gives
3.0 % and 3.6 %. "Sensitive" seats: calibrated, with S_ii = -d ln s_i / d ln E_f,i
>= 0.1 (the result's ``sensitivity``); slab seats and hanging sleepers are not.
"""

import tomllib

import numpy as np
import pytest

from tracktransition.calibration import (
    calibrate,
    calibrated_design,
    hanging_suspected,
    moving_load_deflection,
)
from tracktransition.inputs import design_from_dict
from tracktransition.io.files import design_to_toml
from tracktransition.static import track_stiffness
from tracktransition.track.assembly import assemble, build_track
from tracktransition.track.layout import resolve_layout, with_subgrade_bedding

WHEEL = 95e3
NOISE = 0.02e-3
SENSITIVE = 0.1
T34 = {
    "pad": {"stiffness": "200 kN/mm"},
    "sleeper": {"mass": "150 kg"},
    "ballast": {"youngs_modulus": "150 N/mm^2", "thickness": "0.3 m"},
}


def ballasted(name, length, bedding):
    return {
        "type": "ballasted",
        "name": name,
        "length": length,
        "subgrade": {"bedding_modulus": bedding},
        **T34,
    }


def earthwork_and_slab(components=()):
    """42 m of soft earthwork (0.02 N/mm^3, seats 1-71), then 6.5 m of slab track."""
    return design_from_dict(
        {
            "name": "earthwork",
            "boundary_seats": 10,
            "sections": [
                ballasted("earthwork", "42 m", "0.02 N/mm^3"),
                {"type": "ballastless", "length": "6.5 m", "pad": {"stiffness": "22.5 kN/mm"}},
            ],
            "components": list(components),
        }
    )


def bridge(components=()):
    """§3.4.1: 3.6 m (6 seats) before seat 1, earthwork up to seat 41, the abutment
    at seat 42 and the 12 m bridge deck after it: 68 seats to the end of the deck."""
    return design_from_dict(
        {
            "name": "bridge-3.4.1",
            "boundary_seats": 6,
            "sections": [
                ballasted("earthwork", "24.0 m", "0.03 N/mm^3"),
                ballasted("bridge", "12.6 m", "0.5 N/mm^3"),
            ],
            "components": list(components),
        }
    )


def with_profile(make, factor):
    """The design with E_f of every ballasted design seat scaled by factor(x)."""
    lay = resolve_layout(make())
    comps = []
    for i in np.flatnonzero(lay.in_design & lay.has_ballast):
        x = float(lay.x[i])
        comps.append(
            {
                "type": "subgrade",
                "start": f"{max(0.0, x - 0.3)!r} m",  # plain data as in a file: with units
                "end": f"{x + 0.3!r} m",
                "bedding_modulus": f"{float(lay.support_bedding[i] * factor(x))!r} N/m^3",
            }
        )
    return make(comps)


def soft_patch(x):
    """Half the modulus over 16-26 m, with 10 m cosine ramps from 6 m and to 36 m."""
    r = np.clip(np.minimum(x - 6.0, 36.0 - x) / 10.0, 0.0, 1.0)
    return 1.0 - 0.5 * np.sin(0.5 * np.pi * r) ** 2


def measure(design, seed=None):
    """Seat numbers, deflection with the wheel over each design seat (+ noise) [m]."""
    system = build_track(design)
    res = track_stiffness(system, WHEEL)
    w = res.deflection
    if seed is not None:
        w = w + np.random.default_rng(seed).normal(0.0, NOISE, w.size)
    return system.layout.number[res.seats], w


def true_modulus(design, seats):
    lay = resolve_layout(design)
    return lay.support_bedding[lay.seat_indices(seats)]


@pytest.fixture(scope="module")
def patch_case():
    truth = with_profile(earthwork_and_slab, soft_patch)
    seats, clean = measure(truth)
    _, noisy = measure(truth, seed=0)
    return truth, seats, clean, noisy, true_modulus(truth, seats)


@pytest.fixture(scope="module")
def patch_results(patch_case):
    _, seats, _, noisy, _ = patch_case
    return {
        m: calibrate(earthwork_and_slab(), seats, noisy, WHEEL, m)
        for m in ("fixed-point", "least-squares")
    }


# --- the measurement model --------------------------------------------------------------


def test_forward_model_is_eq_15_and_its_jacobian_is_exact():
    system = build_track(bridge())
    lay = system.layout
    idx = np.flatnonzero(lay.in_design)
    fw = moving_load_deflection(system, idx, WHEEL, idx)
    assert np.allclose(fw.deflection, track_stiffness(system, WHEEL).deflection, rtol=1e-10)
    j, h = 30, 1e-6
    e = lay.support_bedding[idx].copy()
    e[j] *= np.exp(h)
    rail = bridge().rail
    moved = assemble(
        with_subgrade_bedding(lay, idx, e),
        rail.bending_stiffness,
        rail.mass_per_length,
        (0.0, 0.0),
        9.81,
    )
    fd = (moving_load_deflection(moved, idx, WHEEL).deflection - fw.deflection) / h
    assert np.allclose(fw.jacobian[:, j], fd, rtol=1e-4, atol=1e-4 * np.abs(fd).max())
    # the row sums (share of the energy in the subgrade springs) lie in (0, 1)
    s = fw.sensitivity.sum(axis=1)
    assert (s > 0).all() and (s < 1).all()


# --- recovery of a profile ----------------------------------------------------------------


@pytest.mark.parametrize(
    "method, most", [("fixed-point", 8), ("least-squares", 10), ("fixed-point-row-sum", 40)]
)
def test_noise_free_profile_is_recovered_exactly(patch_case, method, most):
    _, seats, clean, _, true = patch_case
    r = calibrate(earthwork_and_slab(), seats, clean, WHEEL, method, regularization=0.0)
    assert r.converged and r.iterations <= most
    c = r.calibrated
    assert c.sum() == 71 and not c[71:].any()  # seats 72-81 are on the slab
    assert np.abs(r.bedding_modulus[c] / true[c] - 1).max() < 2e-3
    assert r.residual_rms < 1e-7  # tol 1e-4 on ln s, s ~ 1.5 mm
    assert not r.hanging_suspected.any()


@pytest.mark.parametrize("method", ["fixed-point", "least-squares"])
def test_noisy_profile_is_recovered_within_5_percent_where_sensitive(
    patch_case, patch_results, method
):
    *_, true = patch_case
    r = patch_results[method]
    assert r.converged and r.iterations <= 10
    sensitive = r.calibrated & (r.sensitivity >= SENSITIVE)
    assert sensitive.sum() == 71
    assert np.isnan(r.sensitivity[~r.calibrated]).all()
    assert np.abs(r.bedding_modulus[sensitive] / true[sensitive] - 1).max() < 0.05
    # the fit is at the noise level, the soft patch is found, nothing is hanging
    assert 0.5 * NOISE < r.residual_rms < 1.5 * NOISE
    k = dict(zip(r.seats, r.bedding_modulus))
    assert k[36] < 0.55 * k[2] and k[36] < 0.55 * k[70]
    assert not r.hanging_suspected.any()


def test_exact_fit_of_noisy_data_is_noise(patch_case):
    """Without the neighbour term (eq. 8 as in §3.4) the noise shows seat by seat."""
    _, seats, _, noisy, true = patch_case
    r = calibrate(earthwork_and_slab(), seats, noisy, WHEEL, "least-squares", regularization=0.0)
    c = r.calibrated
    assert r.converged and np.sqrt(np.mean(r.residual[c] ** 2)) < 0.2 * NOISE
    assert np.abs(r.bedding_modulus[r.calibrated] / true[r.calibrated] - 1).max() > 0.3


# --- hanging sleepers ----------------------------------------------------------------


@pytest.mark.parametrize("method", ["fixed-point", "least-squares"])
def test_gap_at_the_bridge_entrance_is_flagged(method):
    """§3.4.1: a 1 mm gap under seats 40 and 41 before the abutment at seat 42."""
    lay = resolve_layout(bridge())
    gap = {
        "type": "gap",
        "start": f"{float(lay.x[lay.seat_index(39)])!r} m",
        "end": f"{float(lay.x[lay.seat_index(41)])!r} m",
        "size": "1 mm",
    }
    seats, w = measure(bridge([gap]), seed=1)
    r = calibrate(bridge(), seats, w, WHEEL, method)
    assert r.converged and r.iterations <= 30
    assert list(r.seats[r.hanging_suspected]) == [40, 41]
    assert (r.sensitivity[r.hanging_suspected] < SENSITIVE).all()
    k = dict(zip(r.seats, r.bedding_modulus))
    assert k[40] < 0.01 * k[38] and k[42] > 3 * k[38]  # the abutment is stiff


@pytest.mark.parametrize("method", ["fixed-point", "least-squares"])
def test_very_low_modulus_is_flagged(method):
    truth = with_profile(earthwork_and_slab, lambda x: 0.03 if 11.5 < x < 12.7 else 1.0)
    seats, w = measure(truth, seed=2)
    r = calibrate(earthwork_and_slab(), seats, w, WHEEL, method)
    assert r.converged
    assert list(r.seats[r.hanging_suspected]) == [21, 22]
    k = dict(zip(r.seats, r.bedding_modulus))
    assert k[21] < 0.15 * k[18] and k[22] < 0.15 * k[25]


def test_hanging_rule():
    seats = np.arange(1, 13)
    k = np.full(12, 1.0e8)
    k[3] = 0.2e8  # a single low seat
    k[7:] = 1.0e9  # a step to a bridge: its foot is not hanging
    flags = hanging_suspected(seats, k, np.ones(12, bool))
    assert list(seats[flags]) == [4]
    k2 = np.full(12, 1.0e8)
    k2[5:7] = 0.1e8  # two seats: both flagged
    assert list(seats[hanging_suspected(seats, k2, np.ones(12, bool))]) == [6, 7]
    assert not hanging_suspected(seats, k2, np.ones(12, bool), ratio=0.05).any()


# --- under-ballast mat (§3.4.2) -------------------------------------------------------


def ubm(components=(), mat=True):
    """Earthwork with an under-ballast mat (0.1 N/mm^3) up to seat 40 (§3.4.2)."""
    d = earthwork_and_slab()
    comps = (
        [
            {
                "type": "under_ballast_mat",
                "start": "0 m",
                "end": "23.7 m",
                "bedding_modulus": "0.1 N/mm^3",
            }
        ]
        if mat
        else []
    )
    return design_from_dict(
        tomllib.loads(design_to_toml(d)) | {"name": "ubm", "components": comps + list(components)}
    )


def test_under_ballast_mat_in_series_is_calibrated_through():
    truth = with_profile(ubm, lambda x: 1.0 - 0.4 * np.exp(-(((x - 30.0) / 4.0) ** 2)))
    seats, w = measure(truth)
    true = true_modulus(truth, seats)
    for method in ("fixed-point", "least-squares"):
        r = calibrate(ubm(), seats, w, WHEEL, method, regularization=0.0)
        assert r.converged and r.iterations <= 10
        assert np.abs(r.bedding_modulus[r.calibrated] / true[r.calibrated] - 1).max() < 2e-3
    # the mat stays in series in the calibrated design
    again = track_stiffness(build_track(calibrated_design(ubm(), r)), WHEEL)
    assert np.allclose(again.deflection, r.computed, rtol=1e-9)
    assert np.abs(r.computed - w).max() < 1e-7
    # modelled without the mat, the mat shows as a softer subgrade (§3.4.2): there
    # the identified modulus is that of subgrade and mat in series
    r0 = calibrate(ubm(mat=False), seats, w, WHEEL, "least-squares", regularization=0.0)
    under = (r0.seats >= 5) & (r0.seats <= 35)
    assert np.allclose(r0.bedding_modulus[under], 1 / (1 / true[under] + 1 / 0.1e9), rtol=0.02)
    assert r0.bedding_modulus[under].max() < 0.85 * r0.bedding_modulus[r0.seats >= 65].min()


# --- back into a design -----------------------------------------------------------------


def test_calibrated_design_reproduces_the_computed_deflection(patch_results):
    r = patch_results["least-squares"]
    d = calibrated_design(earthwork_and_slab(), r)
    subs = [c for c in d.components if c.type == "subgrade"]
    # each reaches half way to the next seat, within its section
    assert len(subs) == 71 and subs[0].start == 0.0 and np.isclose(subs[0].end, 0.3)
    assert np.isclose(subs[-1].start, 41.7) and np.isclose(subs[-1].end, 42.0)
    again = track_stiffness(build_track(d), WHEEL)
    assert np.allclose(again.deflection, r.computed, rtol=1e-9)
    back = design_from_dict(tomllib.loads(design_to_toml(d)))
    assert design_to_toml(back) == design_to_toml(d)
    lay = resolve_layout(back)
    assert np.allclose(
        lay.support_bedding[lay.seat_indices(r.seats[r.calibrated])],
        r.bedding_modulus[r.calibrated],
        rtol=1e-10,
    )
    # recalibrating replaces the earlier subgrade components; rounding merges runs
    assert len(calibrated_design(d, r).components) == 71
    merged = calibrated_design(earthwork_and_slab(), r, significant_digits=1)
    assert 1 < len(merged.components) < 71


# --- input ---------------------------------------------------------------------------


def test_positions_are_matched_to_seats(patch_case):
    _, seats, clean, _, _ = patch_case
    lay = resolve_layout(earthwork_and_slab())
    xs = lay.x[lay.seat_indices(seats)] + 0.004  # within x_tol = 1 cm of the seats
    a = calibrate(earthwork_and_slab(), seats[::-1], clean[::-1], WHEEL, regularization=0.0)
    b = calibrate(earthwork_and_slab(), xs, clean, WHEEL, regularization=0.0)
    assert np.array_equal(a.seats, seats) and np.array_equal(b.seats, seats)
    assert np.allclose(a.bedding_modulus, b.bedding_modulus, rtol=1e-12)


@pytest.mark.parametrize(
    "measured, deflection, load, words",
    [
        ([1, 2, 999], [1e-3] * 3, WHEEL, "rail seat 999"),
        ([0, 1, 2], [1e-3] * 3, WHEEL, "rail seat 0"),
        ([0.0, 0.6, 60.0], [1e-3] * 3, WHEEL, "x = 60 m"),
        ([0.0, 0.31], [1e-3] * 2, WHEEL, "x = 0.31 m"),
        ([1, 2], [1e-3] * 2, 0.0, "wheel_load"),
        ([1, 2], [1e-3] * 2, -95e3, "wheel_load"),
        ([], [], WHEEL, "empty"),
        ([1, 2, 2], [1e-3] * 3, WHEEL, "rail seat 2 is given more than once"),
        ([1, 2], [1e-3, -1e-4], WHEEL, "rail seat 2"),
        ([1, 2], [1e-3], WHEEL, "expected 2 values"),
        ([75, 76], [1e-3] * 2, WHEEL, "no measured seat is on ballasted track"),
    ],
)
def test_bad_measurements_are_refused_naming_the_seat(measured, deflection, load, words):
    m = np.array(measured, dtype=float if any(isinstance(v, float) for v in measured) else int)
    with pytest.raises(ValueError, match=words):
        calibrate(earthwork_and_slab(), m, deflection, load)


def test_unknown_method_is_refused():
    with pytest.raises(ValueError, match="method"):
        calibrate(earthwork_and_slab(), [1, 2], [1e-3, 1e-3], WHEEL, "simplex")
