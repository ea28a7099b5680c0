"""The console's table of key figures names them as the report does: each field's
label with its unit, never the raw key."""

from dataclasses import fields

from rich.console import Console

from tracktransition.cli.app import summary_table
from tracktransition.evaluation.summaries import PassSummary, label


def test_key_figures_are_printed_by_their_labels_with_units():
    s = PassSummary(
        case="P-300-B-standard",
        algorithm="newmark",
        time_step_s=4e-4,
        static_wheel_load_kN=95.6,
        max_wrc_force_kN=98.4,
        min_wrc_force_kN=92.6,
        dynamic_factor_percent=2.9,
        dynamic_loss_factor_percent=3.1,
        cv_percent=0.55,
        mean_wrc_force_kN=95.6,
        max_wrc_force_at_m=83.2,
        max_wheelset=1,
        min_wrc_force_at_m=81.9,
        min_wheelset=1,
    )
    con = Console(record=True, width=200)
    con.print(summary_table(s, s.case))
    text = con.export_text()
    for f in fields(PassSummary):
        if f.name != "case":
            assert label(PassSummary, f.name) in text, f.name
            assert f.name not in text.split(), f.name
    assert "Dynamic loss factor (smallest force below the static wheel load) [%]" in text
    assert "dynamic_loss_factor_percent" not in text
