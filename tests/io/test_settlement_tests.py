"""Settlement tests read from TOML and CSV: units in the header, errors naming line and column."""

import numpy as np
import pytest

from tracktransition.errors import InputError
from tracktransition.io.settlement_tests import (
    phase_from_text,
    phases_from_table,
    read_curves,
    read_settlement_test,
)

PHASES = [{"cycles": 500000, "pressure": "0.2 N/mm^2"}, {"cycles": 300000, "force": "84.78 kN"}]


def test_wide_csv_with_units_in_brackets_and_suffixes():
    text = "# a comment\ncycles, rep 1 [mm], rep 2_mm, rep 3 [m]\n0, 0, 0, 0\n10, 1.5, , 0.002\n"
    a, b, c = read_curves(text, "t.csv")
    assert (a.name, b.name, c.name) == ("rep 1", "rep 2", "rep 3")
    assert a.settlement == pytest.approx([0, 1.5e-3])
    assert list(b.cycles) == [0]  # an empty cell is a point not measured
    assert c.settlement == pytest.approx([0, 2e-3])
    assert a.source == "t.csv, column 'rep 1 [mm]'"


def test_long_csv_with_a_test_column():
    text = "test,cycles,settlement [mm]\nA,0,0\nA,100,1\nB,0,0\nB,50,2\nB,500,3\n"
    a, b = read_curves(text, "t.csv")
    assert (a.name, list(a.cycles), list(b.settlement * 1e3)) == ("A", [0, 100], [0, 2, 3])


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("cycles,s [mm]\n0,0\n100,1\n50,2\n", "line 4: column 'cycles': 50 after 100"),
        ("cycles,s [mm]\n0,0\n100,nan\n", "line 3: column 's [mm]': 'nan' is not a number"),
        ("cycles,s [mm]\n0,0\n-5,1\n", "line 3: column 'cycles': -5 is negative"),
        (
            "cycles,settlement\n0,0\n",
            "column 'settlement' has no unit; write it as 'settlement [mm]'",
        ),
        ("cycles,s [kN]\n0,0\n", "'kN' is not a unit of length"),
        ("n,s [mm]\n0,0\n", "no column 'cycles'"),
        ("cycles,s [mm]\n0,0,1\n", "line 2: expected 2 fields, got 3"),
        ("cycles,s [mm]\n0,0\n9e5,3\n", "line 3: column 'cycles': 900,000 cycles, beyond"),
        ("test,cycles,s [mm]\nA,0,\n", "line 2: column 's [mm]': '' is not a number"),
        ("test,cycles,a [mm],b [mm]\n", "give one settlement column, not 2"),
        ("", "empty file"),
        ("cycles,s [mm]\n", "no measurements below the header"),
    ],
)
def test_bad_csv_names_line_and_column(text, words):
    with pytest.raises(InputError, match=words.replace("[", r"\[").replace("]", r"\]")):
        read_curves(text, "t.csv", total=8e5)


def test_phases_from_pressure_and_area_or_from_force():
    a, b = phases_from_table(PHASES, 0.2826)
    assert (a.cycles, a.force, b.force) == (5e5, pytest.approx(56.52e3), pytest.approx(84.78e3))


@pytest.mark.parametrize(
    ("rows", "area", "words"),
    [
        (
            [{"cycles": 5, "pressure": "-0.2 N/mm^2"}],
            1.0,
            r"phases\[0\].pressure: must be positive",
        ),
        ([{"cycles": 5, "pressure": "0.2 N/mm^2"}], None, "give the contact_area"),
        ([{"cycles": 5, "force": "1 kN", "pressure": "1 Pa"}], 1.0, "give one of force"),
        ([{"cycles": -5, "force": "1 kN"}], None, r"phases\[0\].cycles: a positive number"),
        ([{"cycles": 5, "force": 1000}], None, "has no unit"),
        ([{"cycles": 5, "force": "1 kN", "load": 1}], None, "unknown key"),
        ([], None, "give the load sequence"),
    ],
)
def test_bad_phases_name_the_field(rows, area, words):
    with pytest.raises(InputError, match=words):
        phases_from_table(rows, area)


def test_a_phase_on_the_command_line():
    assert phase_from_text("5e5:0.2 N/mm^2") == {"cycles": 5e5, "pressure": "0.2 N/mm^2"}
    assert phase_from_text("300000: 84.8 kN") == {"cycles": 3e5, "force": "84.8 kN"}
    with pytest.raises(InputError, match="CYCLES:LOAD"):
        phase_from_text("0.2 N/mm^2")
    with pytest.raises(InputError, match="a force"):
        phase_from_text("10:3 mm")


def test_a_toml_test_file_and_its_csv(tmp_path):
    (tmp_path / "t.csv").write_text("cycles,rep [mm]\n0,0\n1000,2\n600000,8\n")
    (tmp_path / "t.toml").write_text(
        'name = "t"\ndata = "t.csv"\ncontact_area = "2826 cm^2"\nbedding = "0.2 N/mm^3"\n'
        '[[phases]]\ncycles = 500000\npressure = "0.2 N/mm^2"\n'
        '[[phases]]\ncycles = 300000\nforce = "84.8 kN"\n[law]\nn0 = 100000\n'
    )
    tf = read_settlement_test(tmp_path / "t.toml")
    assert tf.test.total_cycles == 8e5 and tf.test.bedding == pytest.approx(0.2e9)
    assert tf.law == {"n0": 100000} and len(tf.files) == 2
    assert tf.test.curves[0].settlement[-1] == pytest.approx(8e-3)


@pytest.mark.parametrize(
    ("toml", "words"),
    [
        ('data = "t.csv"\nfoo = 1\n[[phases]]\ncycles = 1\nforce = "1 kN"\n', "unknown key"),
        ('[[phases]]\ncycles = 1\nforce = "1 kN"\n', "data: name the CSV"),
        ('data = "t.csv"\n[[phases]]\ncycles = 1\npressure = "1 Pa"\n', r"t.toml: phases\[0\]"),
        ('data = "gone.csv"\n[[phases]]\ncycles = 1\nforce = "1 kN"\n', "gone.csv: no such file"),
    ],
)
def test_bad_toml_test_files(tmp_path, toml, words):
    (tmp_path / "t.csv").write_text("cycles,rep [mm]\n0,0\n")
    (tmp_path / "t.toml").write_text(toml)
    with pytest.raises(InputError, match=words):
        read_settlement_test(tmp_path / "t.toml")


def test_a_csv_alone_needs_its_phases(tmp_path):
    (tmp_path / "t.csv").write_text("cycles,rep [mm]\n0,0\n10,1\n")
    with pytest.raises(InputError, match="needs its load sequence"):
        read_settlement_test(tmp_path / "t.csv")
    tf = read_settlement_test(tmp_path / "t.csv", [{"cycles": 100, "force": "60 kN"}])
    assert tf.test.phases[0].force == 60e3 and tf.law == {}


def test_the_catalogue_example_is_demharters_load_sequence():
    tf = read_settlement_test("demharter-synthetic")
    assert [p.cycles for p in tf.test.phases] == [5e5, 3e5]
    assert [p.force for p in tf.test.phases] == pytest.approx([56.52e3, 84.78e3])
    assert len(tf.test.curves) == 6 and all(np.all(np.diff(c.cycles) > 0) for c in tf.test.curves)
    with pytest.raises(InputError, match="unknown settlement test"):
        read_settlement_test("no-such-test")
