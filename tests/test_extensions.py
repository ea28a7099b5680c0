"""A new settlement law and a new component type, each one class and its registration,
written here as a user would write them, and used by a long-term and a static case, a
design file, a study and the command line. They are registered for this module only
(``scoped_registrations``), so that no other test sees them."""

import json
from dataclasses import replace
from typing import Literal

import numpy as np
import pytest
from pydantic.dataclasses import dataclass

import tracktransition as tt
from tracktransition.inputs import design_from_dict, design_to_dict, load_design, load_vehicle
from tracktransition.longterm import LongTermOptions, run_longterm
from tracktransition.model.design import (
    COMPONENTS,
    CONFIG,
    SETTLEMENT_LAWS,
    Component,
    PositiveStiffness,
)  # fmt: skip
from tracktransition.registry import scoped_registrations
from tracktransition.settlement import SettlementLaw
from tracktransition.settlement.fit import fit_parameters
from tracktransition.static import track_stiffness
from tracktransition.studies.spec import expand
from tracktransition.track.assembly import build_track
from tracktransition.units import Quantity


class _Linear:
    """Increments linear in the repetitions: k times the settlement of one block."""

    def __init__(self, per_block):
        self.per_block = per_block

    def increments(self, k):
        return k * self.per_block


@dataclass(frozen=True, config=CONFIG)
class LinearLaw(SettlementLaw):
    """Settlement linear in the cycles, proportional to the load: ``rate`` per cycle of
    amplitude ``f0`` [m]."""

    law: Literal["linear"] = "linear"
    rate: Quantity("m", "mm") = 1e-8
    f0: Quantity("N", "kN") = 50e3

    def start(self, bedding, factor):
        return {"settlement": np.zeros(len(bedding)), "factor": np.asarray(factor, float)}

    def _per_block(self, state, loads):
        return self.rate * state["factor"] * np.array([np.sum(ld) / self.f0 for ld in loads])

    def block(self, state, loads):
        return _Linear(self._per_block(state, loads))

    def add(self, state, loads, k):
        state["settlement"] += k * self._per_block(state, loads)

    def to_arrays(self, state):
        return dict(state)

    def from_arrays(self, arrays, bedding, factor):
        return {"settlement": np.array(arrays["settlement"]), "factor": np.asarray(factor, float)}


@dataclass(frozen=True, config=CONFIG)
class ExtraSeatSpring(Component):
    """A uniform extra spring in parallel with the rail pads over a range."""

    stiffness: PositiveStiffness
    type: Literal["extra_seat_spring"] = "extra_seat_spring"
    name: str = "extra rail-seat spring"

    def apply(self, seats, mask):
        seats.pad_k[mask] += self.stiffness


@pytest.fixture(scope="module", autouse=True)
def _registered():
    """The registration a user writes as ``@SETTLEMENT_LAWS.register`` above the class,
    undone after this module."""
    with scoped_registrations():
        SETTLEMENT_LAWS.register(LinearLaw)
        COMPONENTS.register(ExtraSeatSpring)
        yield


def _with_spring(design, k):
    data = design_to_dict(design)
    data["components"] = data.get("components", []) + [
        {"type": "extra_seat_spring", "start": "10 m", "end": "20 m", "stiffness": k}
    ]
    return design_from_dict(data, "with an extra spring")


def test_a_toy_component_is_a_spring_in_parallel_with_the_pads():
    base = load_design("no-intervention")
    stiff = _with_spring(base, "35 kN/mm")
    seats = np.arange(20, 30)  # x = 11.4 .. 16.8 m, in the range
    a = build_track(stiff)
    idx = a.layout.seat_indices(seats)
    assert np.allclose(a.layout.pad_k[idx], base.sections[0].pad.stiffness + 35e6)
    # the same track with the pads of those seats stiffer by 35 kN/mm, written as a
    # second section type: identical deflections
    sec = base.sections[0]
    split = [tt.BallastedSection(pad=sec.pad, length=9.6, name="a"),
             tt.BallastedSection(pad=tt.Pad(sec.pad.stiffness + 35e6, sec.pad.damping),
                                 length=10.2, name="b"),
             tt.BallastedSection(pad=sec.pad, length=sec.length - 19.8, name="c"),
             *base.sections[1:]]  # fmt: skip
    twin = replace(base, sections=split)
    d1 = track_stiffness(a, seats=idx).deflection
    b = build_track(twin)
    d2 = track_stiffness(b, seats=b.layout.seat_indices(seats)).deflection
    np.testing.assert_allclose(d1, d2, rtol=1e-12)
    k0 = track_stiffness(build_track(base), seats=idx).stiffness
    assert np.all(track_stiffness(a, seats=idx).stiffness > k0)


def test_a_toy_law_runs_a_long_term_case_and_is_checkpointed(tmp_path):
    law = LinearLaw(rate=1e-9)
    lt = tt.long_term("scenario-2", traffic=400, law=law, checkpoint=tmp_path / "ck.npz")
    r = lt.result
    assert r.completed and r.traffic[-1] == pytest.approx(400, abs=4)
    assert '"law": "linear"' in r.law
    # linear in the cycles: each seat took about 400 cycles of a few tens of kN
    s = r.settlement[-1][r.settlement[-1] > 0]
    assert np.all(s < 400 * law.rate * 100e3 / law.f0)
    assert np.all(s > 400 * law.rate * 5e3 / law.f0)


def test_a_toy_law_is_chosen_from_a_design_file_a_study_and_the_command_line(tmp_path, cli):
    data = design_to_dict(load_design("scenario-2"))
    data["settlement"] = {"law": "linear", "rate": "1e-6 mm"}
    design = design_from_dict(data, "a design with its law")
    assert isinstance(design.settlement, LinearLaw) and design.settlement.rate == 1e-9
    r = run_longterm(design, load_vehicle("P"), 300 / 3.6, "S", LongTermOptions(traffic_axles=40))
    assert '"law": "linear"' in r.law
    case = expand(
        {
            "kind": "longterm",
            "designs": ["scenario-2"],
            "traffic": 40,
            "parameters": {"settlement.law": ["linear"], "settlement.rate": ["2e-6 mm"]},
        }
    )[0]
    assert isinstance(case.law, LinearLaw) and case.law.rate == pytest.approx(2e-9)
    out = cli("longterm", "scenario-2", "--law", "linear", "--traffic", "40", "--no-plots",
              "--out", str(tmp_path))  # fmt: skip
    assert out.returncode == 0, out.stderr
    bad = cli("longterm", "scenario-2", "--law", "exponential", "--out", str(tmp_path / "b"))
    bad.assert_input_error("unknown settlement law 'exponential'")


def test_a_toy_law_is_fitted_to_a_settlement_test(tmp_path, cli):
    """fit-law takes any registered law: its float fields are what a fit may free."""
    assert set(fit_parameters(LinearLaw)) == {"rate", "f0"}
    n = np.array([0.0, 1e3, 1e4, 1e5])
    (tmp_path / "t.csv").write_text(
        "cycles,s [mm]\n" + "".join(f"{k:.0f},{3e-9 * k * 2 * 1e3:.9g}\n" for k in n)
    )
    out = tmp_path / "out"
    res = cli(
        "fit-law",
        tmp_path / "t.csv",
        "--law",
        "linear",
        "--free",
        "rate",
        "--phase",
        "100000:100 kN",
        "--no-plots",
        "--out",
        out,
    )
    assert res.returncode == 0, res.stderr
    rate = json.loads((out / "summary.json").read_text())["curves"][0]["parameters"]["rate"]
    assert rate["unit"] == "mm" and rate["value"] == pytest.approx(3e-6, rel=1e-6)
