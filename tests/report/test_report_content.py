"""The reports on content, as a reviewer reads them: the assumptions and the key figures
before any figure, a study of 32 cases ranked with short keys and a key, life-cycle
costs in the run's currency by year from year 0, a search's variables with units and
its references, a sensitivity analysis warning where it cannot be trusted."""

import csv
import json
import tomllib

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.dynamics.setup import PassOptions
from tracktransition.evaluation.limits import sr_thresholds
from tracktransition.evaluation.summaries import LongTermSummary, StaticSummary, label
from tracktransition.inputs import load_vehicle
from tracktransition.io.files import vehicle_to_toml
from tracktransition.io.provenance import run_provenance
from tracktransition.io.results import write_summary_json
from tracktransition.io.search_files import write_optimisation, write_sensitivity
from tracktransition.longterm.loop import LongTermOptions
from tracktransition.report import write_report
from tracktransition.report.search import SMALL_SAMPLES
from tracktransition.settlement import default_law
from tracktransition.studies.optimise import Trial, pareto, read_optimisation
from tracktransition.studies.sensitivity import Indices, read_sensitivity

SPEED = 300 / 3.6


def _long_term_folder(folder, irregularity=None):
    thr = sr_thresholds(SPEED)
    s = LongTermSummary(
        case="P-300-S-benchmark",
        axle_loads=5.128e5,
        mgt=10.0,
        max_settlement_mm=5.8,
        max_gap_mm=0.88,
        unsupported_sleepers=10,
        dynamic_factor_percent=7.2,
        cv_percent=1.6,
        max_sr_mm=2.6,
        reevaluations=10,
        completed=True,
        SR_A_exceeded_at_axle_loads=None,
        SR_A_exceeded_at_mgt=None,
        SR_100_exceeded_at_axle_loads=None,
        SR_100_exceeded_at_mgt=None,
        SR_lim_exceeded_at_axle_loads=None,
        SR_lim_exceeded_at_mgt=None,
        SR_A_mm=thr["SR_A"] * 1e3,
        SR_100_mm=thr["SR_100"] * 1e3,
        SR_lim_mm=thr["SR_lim"] * 1e3,
    )
    v = load_vehicle("P")
    prov = run_provenance(
        "longterm",
        design="benchmark",
        design_sha1="0" * 40,
        vehicle="P",
        vehicle_toml=vehicle_to_toml(v),
        speed_m_s=SPEED,
        speed_kmh=SPEED * 3.6,
        direction="S",
        longterm_options=LongTermOptions(traffic_axles=5.128e5),
        pass_options=PassOptions(),
        settlement_law=default_law(),
        resumed=False,
        irregularity_source=irregularity or {"none": True},
    )
    write_summary_json(folder / "summary.json", s, prov)
    return prov


def _assumptions(page) -> dict:
    t = page.table_with("Assumption")
    return dict(zip([c for c, _ in t.column("Assumption")], [c for c, _ in t.column("Value")]))


def test_a_long_term_report_opens_with_its_assumptions_and_key_figures(tmp_path, read_page):
    prov = _long_term_folder(tmp_path)
    page = read_page(write_report(tmp_path))
    first = page.order[:4]
    assert first[0] == ("h2", "Assumptions") and first[1] == ("table", 0)
    assert ("h2", "Key figures") in first
    assert ("h3", "Against the limits") in page.before("table", 2)
    assert all(kind != "figure" for kind, _ in page.before("table", 2))
    a = _assumptions(page)
    assert a["Speed"] == "300 km/h (83.33 m/s)"
    assert a["Start side"] == "from the ballastless side (S)"
    assert a["Rail irregularity"] == "none: a smooth rail (no rail irregularity)"
    assert a["Vehicle"].startswith("P: Passenger power car")
    assert a["Traffic"].startswith("10 MGT (512,800 axle loads")
    law = a["Settlement law"]
    law_si = prov["settlement_law"]
    assert law.startswith("varandas: ")
    assert f"gamma_normal = {law_si['gamma_normal'] * 1e3:g} mm" in law
    assert f"f0 = {law_si['f0'] / 1e3:g} kN" in law
    assert f"stiff_bedding = {law_si['stiff_bedding'] / 1e9:g} N/mm^3" in law
    assert "tolerance = 0.02 mm" in a["Long-term options"]
    assert "stop at: none" in a["Long-term options"]
    assert "algorithm = newmark" in a["Train-run options"]


def test_the_provenance_is_folded_with_units_and_the_vehicle_preformatted(tmp_path, read_page):
    prov = _long_term_folder(tmp_path)
    page = read_page(write_report(tmp_path))
    assert page.details >= 1
    t = page.table_with("Entry")
    entries = dict(zip([c for c, _ in t.column("Entry")], [c for c, _ in t.column("Value")]))
    assert entries["Speed [m/s]"] == "83.33" and entries["Speed [km/h]"] == "300"
    assert "speed m [s]" not in {e.lower() for e in entries}
    assert entries["longterm options.delta s"] == "0.2 mm"
    assert not any("\n" in v for v in entries.values())  # the vehicle file is not a cell
    assert prov["vehicle_toml"] in page.pre


def test_a_spectrum_is_named_and_the_static_load_has_its_unit(tmp_path, read_page):
    _long_term_folder(tmp_path, {"spectrum": "german-high", "seed": 4, "scale": 1.0})
    a = _assumptions(read_page(write_report(tmp_path)))
    assert "german-high" in a["Rail irregularity"] and "seed 4" in a["Rail irregularity"]
    out = tmp_path / "static"
    tt.static_analysis("standard").save(out, plots=False)
    page = read_page(write_report(out))
    assert _assumptions(page)["Point load"] == "95.6 kN over each rail seat in turn"
    entries = [c for c, _ in page.table_with("Entry").column("Entry")]
    assert "Load [kN]" in entries and "load N" not in entries


def test_a_study_of_32_cases_is_ranked_with_keys_and_a_key(study_folder, read_page):
    page = read_page(write_report(study_folder))
    rows = list(csv.DictReader((study_folder / "summary.csv").open()))
    assert page.order[0] == ("h2", "Ranking") and page.order[1] == ("table", 0)
    ranking, key = page.tables[:2]
    assert ranking.head[:3] == ["Rank", "Key", "Case"] and key.head[:2] == ["Key", "Case"]
    keys = [f"C{i + 1}" for i in range(len(rows))]
    assert [c for c, _ in key.column("Key")] == keys
    assert [c for c, _ in key.column("Case")] == [r["case"] for r in rows]
    sr = [float(r["max_sr_mm"]) if r["max_sr_mm"] else None for r in rows]
    order = sorted(range(len(rows)), key=lambda i: (sr[i] is None, sr[i] or 0.0))
    assert [c for c, _ in ranking.column("Key")] == [keys[i] for i in order]
    assert ranking.column("Rank")[-1][0] == "-"  # the failed case, last, unranked
    assert "Error" in key.head
    # the bars before the key, then the histories of a few cases
    caps = [f["caption"] for f in page.figures]
    assert caps[0].startswith("Key figures per case (ranked by Largest SR value [mm]")
    assert "of the 32 cases" in caps[1]
    assert page.before("figure", 0)[-1] == ("h2", "Key figures per case")


def test_a_life_cycle_report_gives_its_costs_in_its_currency_by_year(tmp_path, read_page):
    by_year = [22276.0, 29281.07, 28428.22, 27600.21]
    s = {
        "case": "P-300-S-benchmark",
        "years": 4.0,
        "traffic_rate_mgt_per_year": 25.0,
        "interventions": 3,
        "mean_interval_years": 1.0,
        "mean_interval_mgt": 25.0,
        "first_intervention_years": 1.0,
        "currency": "EUR",
        "construction_cost": 22276.0,
        "maintenance_cost_discounted": sum(by_year[1:]),
        "npv": sum(by_year),
        "construction_items": {"rail pads": 1776.0, "auxiliary rail": 20500.0},
        "cost_by_year_discounted": by_year,
    }
    (tmp_path / "summary.json").write_text(json.dumps(s))
    page = read_page(write_report(tmp_path))
    names = [c for c, _ in page.table_with("Quantity").column("Quantity")]
    assert "Net present value of the life-cycle cost [EUR]" in names
    cells = [c for t in page.tables for c in t.head + [c for r in t.rows for c, _ in r]]
    assert not any("[currency]" in c for c in cells)
    years = page.table_with("Year")
    assert [c for c, _ in years.column("Year")] == ["0", "1", "2", "3"]
    assert years.rows[0][1][0] == "22,276"  # the construction, at year 0
    assert years.rows[-1][2][0] == f"{sum(by_year):,.0f}"
    items = page.table_with("Cost [EUR]")
    assert [c for c, _ in items.column("Cost [EUR]")] == ["1,776", "20,500", "22,276"]


SEARCH = """
search = "optimise"
name = "report"
trials = 6
references = ["L123_U2"]
[base]
kind = "static"
design = "benchmark"
[variables]
"design.sections.subsection 3.pad.stiffness" = { low = "20 kN/mm", high = "80 kN/mm" }
"design.components.auxiliary rail.start" = { low = "51 m", high = "81 m" }
[[objectives]]
output = "max_adjacent_deflection_difference_mm"
[[objectives]]
output = "max_gap_mm"
"""


def test_an_optimisation_report_has_units_labels_and_its_references(tmp_path, read_page):
    spec = read_optimisation(tomllib.loads(SEARCH))
    trials = [
        Trial(
            i,
            {spec.variables[0].label: 20.0 + 10 * i, spec.variables[1].label: 60.0},
            {"max_adjacent_deflection_difference_mm": 0.5 - 0.05 * i, "max_gap_mm": 0.01 * i},
            0.0,
            "COMPLETE",
            f"c{i}",
        )
        for i in range(4)
    ]
    refs = {"L123_U2": {"max_adjacent_deflection_difference_mm": 0.4, "max_gap_mm": 0.0}}
    write_optimisation(tmp_path, spec, trials, pareto(trials, spec.objectives), {}, refs)
    page = read_page(write_report(tmp_path))
    names = [c for c, _ in page.table_with("Quantity").column("Quantity")]
    assert "Best trial: subsection 3 pad stiffness [kN/mm]" in names
    assert "Best trial: auxiliary rail start [m]" in names
    values = dict(zip(names, [c for c, _ in page.table_with("Quantity").column("Value")]))
    objective = "minimize Largest deflection difference of adjacent sections [mm]"
    assert objective in values["Objectives"]
    ref = page.table_with("Name")
    assert [c for c, _ in ref.column("Name")] == ["L123_U2"]
    assert ref.column(label(StaticSummary, "max_adjacent_deflection_difference_mm"))[0][0] == "0.4"
    trials_table = page.table_with("Trial")
    assert "subsection 3 pad stiffness [kN/mm]" in trials_table.head


SENS = """
search = "sensitivity"
name = "report"
samples = 4
outputs = ["max_adjacent_deflection_difference_mm", "max_gap_mm"]
[base]
kind = "static"
design = "benchmark"
[inputs."subsection 1 pads"]
paths = ["design.sections.subsection 1.pad.stiffness"]
low = "20 kN/mm"
high = "60 kN/mm"
[inputs."subsection 2 pads"]
paths = ["design.sections.subsection 2.pad.stiffness"]
low = "20 kN/mm"
high = "60 kN/mm"
"""


@pytest.mark.parametrize("wide", [True, False])
def test_a_sensitivity_report_warns_first_where_it_cannot_be_trusted(tmp_path, read_page, wide):
    spec = read_sensitivity(tomllib.loads(SENS))
    assert spec.samples < SMALL_SAMPLES
    pts = np.zeros((16, 2))
    conf = np.array([0.9, 0.8]) if wide else np.array([0.02, 0.01])
    nan = np.full(2, np.nan)
    ix = [
        Indices(
            spec.outputs[0],
            ("subsection 1 pads", "subsection 2 pads"),
            np.array([0.25, 0.2]),
            conf,
            np.array([0.45, 0.3]),
            conf,
        ),
        Indices(spec.outputs[1], ("subsection 1 pads", "subsection 2 pads"), nan, nan, nan, nan),
    ]
    values = {spec.outputs[0]: np.linspace(0.2, 0.4, 16), spec.outputs[1]: np.zeros(16)}
    write_sensitivity(tmp_path, spec, pts, values, ix)
    text = (write_report(tmp_path)).read_text(encoding="utf-8")
    warn = text[text.index('<div class="warn">') : text.index("</div>", text.index('class="warn"'))]
    assert text.index('class="warn"') < text.index("<table")  # before the key figures
    assert f"N = {spec.samples} samples is far too few" in warn
    assert "Largest under-sleeper gap [mm]: no indices, it is the same at every point" in warn
    assert ("confidence half-widths" in warn) == wide
    page = read_page(tmp_path / "report.html")
    idx = page.table_with("S1")
    assert [c for c, _ in idx.column("Output")][2] == "Largest under-sleeper gap [mm]"
    assert [c for c, _ in idx.column("ST")][2:] == ["-", "-"]
