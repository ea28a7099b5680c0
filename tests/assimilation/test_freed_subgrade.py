"""The subgrade modulus by section as a freed parameter (``free=("subgrade",)``): the
parameter vector's layout, the member's design with the scaled modulus (and its gamma
unchanged), the records, bad input refused; with the closed form, where stiffness has no
effect, it is reported not identified. The twin with the long-term loop is slow."""

from dataclasses import replace

import numpy as np
import pytest
import xarray as xr

from tracktransition import api
from tracktransition.assimilation import Prior, Problem, Settings, assimilate
from tracktransition.assimilation.data import AssimilationError
from tracktransition.assimilation.forward import member_design, member_inputs, subgrade_sections
from tracktransition.assimilation.reference import closed_form
from tracktransition.assimilation.run import DEFAULT_SUBGRADE_SD, _key, prior_ensemble
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.errors import InputError
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.assimilation_files import (
    assimilation_summary,
    read_calibration,
    write_assimilation_results,
)
from tracktransition.track.layout import resolve_layout

MGT = 1e6 / 19.5
DATA = __import__("pathlib").Path(__file__).parents[1] / "data"


@pytest.fixture(scope="module")
def plain():
    d = load_design(DATA / "short-transition.toml")
    return Problem(d, load_vehicle("P"), 300 / 3.6, "S", free=("n0",))


@pytest.fixture(scope="module")
def freed(plain):
    return replace(plain, subgrade=subgrade_sections(plain.design))


def test_the_ballasted_sections_have_a_subgrade_the_slab_none(plain):
    assert subgrade_sections(plain.design) == (0, 1)
    assert subgrade_sections(load_design(DATA / "two-sections.toml")) == (0, 1)


def test_the_subgrade_parameters_come_last_and_leave_the_rest_as_drawn(plain, freed):
    n = plain.n_sleepers
    a = prior_ensemble(plain, Prior(), 2000, seed=4)
    b = prior_ensemble(freed, Prior(), 2000, seed=4)
    assert a.shape == (2000, n + 1) and b.shape == (2000, n + 3)
    np.testing.assert_array_equal(b[:, : n + 1], a)
    np.testing.assert_allclose(b[:, n + 1 :].std(axis=0), DEFAULT_SUBGRADE_SD, rtol=0.06)
    z, theta, s = freed.split(b[0])
    assert (z.size, theta.size, s.size) == (n, 1, 2)


def test_the_members_design_has_the_scaled_modulus_and_its_own_gamma(freed):
    n = freed.n_sleepers
    z = np.linspace(-0.3, 0.3, n)
    s = np.array([np.log(0.5), np.log(3.0)])
    d = member_design(freed, z, s)
    k0 = [sec.subgrade.bedding_modulus for sec in freed.design.sections[:2]]
    assert d.sections[0].subgrade.bedding_modulus == pytest.approx(0.5 * k0[0], rel=1e-12)
    assert d.sections[1].subgrade.bedding_modulus == pytest.approx(3.0 * k0[1], rel=1e-12)
    assert d.sections[2] == freed.design.sections[2]  # the slab has none
    lay, base = resolve_layout(d), freed.layout
    st = freed.settles
    # the track is softer where the modulus is: the subgrade springs scale with it
    assert lay.subgrade_k[st][0] < base.subgrade_k[st][0]
    # gamma stays the design's law's times exp(z), though 0.5 x 1e8 N/m^3 is Table 4-3's
    # soft class and 3 x 1e8 its stiff one
    law = freed.law
    g0 = law.gamma(base.support_bedding[st], base.settlement_factor[st])
    got = law.gamma(lay.support_bedding[st], lay.settlement_factor[st])
    np.testing.assert_allclose(got, g0 * np.exp(z), rtol=1e-12)
    # the law parameters are the middle of the vector
    _, law = member_inputs(freed, np.concatenate([z, [np.log(2.0)], s]))
    assert law.n0 == pytest.approx(2 * freed.law.n0)


def test_without_the_subgrade_the_members_design_is_as_before(plain):
    z = np.full(plain.n_sleepers, 0.1)
    assert member_design(plain, z) == member_design(plain, z, np.zeros(0))


def test_bad_subgrade_input_is_refused(plain):
    with pytest.raises(AssimilationError, match="subgrade: section 2 of the design"):
        replace(plain, subgrade=(2,))  # the slab track
    with pytest.raises(AssimilationError, match="or is given twice"):
        replace(plain, subgrade=(0, 0))
    slab = replace(plain.design, sections=[plain.design.sections[2]])
    with pytest.raises(InputError, match="free: subgrade: the design 'short' has no section"):
        api._free_subgrade(slab, ("n0", "subgrade"))
    assert api._free_subgrade(plain.design, ("n0", "subgrade")) == (("n0",), (0, 1))


@pytest.fixture(scope="module")
def closed(freed):
    """A closed-form assimilation with the moduli freed: (problem, surveys, result)."""
    p = replace(freed, free=())
    truth = twin_truth(p, Prior(), seed=8)
    sv = twin_surveys(p, truth, np.array([1, 10, 20, 40]) * MGT, noise=0.3e-3,
                      forward=closed_form)  # fmt: skip
    a = assimilate(p, sv, Prior(), Settings(members=64, seed=1), forward=closed_form)
    return p, sv, a


def test_the_closed_form_sees_no_stiffness_the_subgrade_is_not_identified(closed, tmp_path):
    """The closed form's load does not depend on the track: the data say nothing of the
    moduli, whose spread stays near the prior's, and the report says so; the records
    (summary.json, assimilation.nc, the calibration) carry them, a run without keeps
    its key."""
    p, sv, a = closed
    n = a.n_sleepers
    assert a.params.shape[-1] == n + 2
    ratio = a.spread_ratio[n:]
    assert (ratio > 0.75).all(), ratio
    s = assimilation_summary(a)
    rows = s["subgrade_modulus"]
    # the short design's sections share their type's name: the index tells them apart
    assert list(rows) == p.subgrade_names == ["ballasted track [0]", "ballasted track [1]"]
    for j, row in enumerate(rows.values()):
        assert row["spread_ratio"] == pytest.approx(ratio[j])
        k0 = p.design.sections[j].subgrade.bedding_modulus / 1e9
        assert row["design_N_per_mm3"] == pytest.approx(k0)
        assert row["low_N_per_mm3"] < row["P50_N_per_mm3"] < row["high_N_per_mm3"]
    lines = [ln for ln in s["not_identified"] if "subgrade modulus of section" in ln]
    assert len(lines) == sum(not r["identified"] for r in rows.values())
    assert s["free"] == ["gamma", "subgrade"]
    write_assimilation_results(tmp_path, a)
    ds = xr.open_dataset(tmp_path / "assimilation.nc")
    assert ds.attrs["free_subgrade_sections"] == "0,1"
    np.testing.assert_allclose(ds["subgrade_posterior"].values, a.subgrade_modulus(-1))
    cal = read_calibration(tmp_path)
    assert cal.subgrade == (0, 1)
    q = cal.problem(p.design, p.vehicle, p.speed, p.direction)
    assert q.subgrade == (0, 1) and q.split(cal.params[0])[2].size == 2
    plain_p = replace(p, subgrade=(), stops=tuple(sv.traffic))
    assert _key(plain_p, sv, Prior(), Settings()) != _key(
        replace(plain_p, subgrade=(0, 1)), sv, Prior(), Settings()
    )


@pytest.mark.parametrize("sample", [None, 0, 5])
def test_a_study_sample_carries_the_members_moduli_and_gamma(closed, tmp_path, sample):
    """A sample of a study on the calibration (uncertainty, optimise) is the member's own
    track: its sections' moduli the member's, its gamma the law's times exp(z) (the
    Table 4-3 class of the new modulus made up for), as the assimilation's runs had it."""
    from tracktransition.studies.posterior import posterior_inputs
    from tracktransition.studies.spec import single_case

    p, _, a = closed
    write_assimilation_results(tmp_path, a)
    cal = read_calibration(tmp_path)
    q = cal.problem(p.design, p.vehicle, p.speed, p.direction)
    base = {"kind": "longterm", "designs": [str(DATA / "short-transition.toml")],
            "vehicles": ["P"], "speeds": [300], "directions": ["S"],
            "traffic": "50 MGT"}  # fmt: skip
    plain_design = single_case(base, {}, ()).design
    comps, values = posterior_inputs(cal, sample, plain_design)
    got = single_case(base, values, comps).design
    params = cal.mean_params if sample is None else cal.params[cal.draw(sample + 1)[sample]]
    z, _, s = q.split(params)
    assert np.ptp(s) > 0.01  # the two sections' moduli differ: a real check of which is which
    want = member_design(q, z, s)
    for i in (0, 1):
        assert got.sections[i].subgrade.bedding_modulus == pytest.approx(
            want.sections[i].subgrade.bedding_modulus, rel=1e-12
        )
    lg, lw, st = resolve_layout(got), resolve_layout(want), q.settles
    np.testing.assert_allclose(lg.subgrade_k, lw.subgrade_k, rtol=1e-12)
    np.testing.assert_allclose(
        q.law.gamma(lg.support_bedding[st], lg.settlement_factor[st]),
        q.law.gamma(q.layout.support_bedding[st], q.layout.settlement_factor[st]) * np.exp(z),
        rtol=1e-9,
    )
