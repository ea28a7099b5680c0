"""Bad input files as a user meets them on the command line: exit code 2, no traceback,
the field named, and the problem in engineers' words (docs/model.md, "Numbers and units
in input files") rather than pydantic's or pint's."""

import pytest

#: Texts of the libraries and of the code that no message may show.
FORBIDDEN = ("[mass]", "[length]", "[time]", "name_or_callable", "Input should be", "pydantic",
             "Traceback", "function-after", "function-before", "tagged-union", "Field required",
             "Extra inputs", "Unexpected keyword", "discriminator", "instance of", "Value error",
             "_CFG", "Pad", "BallastedSection", "Vehicle(")  # fmt: skip

SECTION = '[[sections]]\ntype = "ballasted"\nlength = "6 m"\n'
PAD = 'pad = { stiffness = "65 kN/mm" }\n'
USP = '[[components]]\ntype = "under_sleeper_pad"\nstart = "0 m"\nend = "6 m"\n'

DESIGNS = [
    (SECTION + "pad = { stiffness = 65 }\n", "sections[0].pad.stiffness: 65 has no unit; write a "
     "stiffness with its unit, such as '65 kN/mm' (as SI, 65 would be 65 N/m)"),
    (SECTION + 'pad = { stiffness = "65" }\n', "sections[0].pad.stiffness: 65 has no unit"),
    (SECTION + 'pad = { damping = "75 kN*s/m" }\n',
     "sections[0].pad.stiffness: missing; expected a stiffness such as '65 kN/mm'"),
    (SECTION + 'pad = { stiffness = "65 kN/mm", stifness = "1 kN/mm" }\n',
     "sections[0].pad.stifness: is not a field of the pad (check the spelling); the fields "
     "are: stiffness, damping"),
    (SECTION + "pad = { stiffness = true }\n",
     "sections[0].pad.stiffness: expected a stiffness such as '65 kN/mm', not true or false"),
    (SECTION + 'pad = { stiffness = "65 kg" }\n',
     "sections[0].pad.stiffness: '65 kg' is not a stiffness: expected one such as '65 kN/mm'"),
    (SECTION + 'pad = "soft"\n',
     "sections[0].pad: expected a table of pad fields (stiffness, damping), not 'soft'"),
    (SECTION.replace("ballasted", "balasted") + PAD,
     "sections[0].type: 'balasted' is not a section type; the known ones are: 'ballasted', "
     "'ballastless', 'spring'"),
    (SECTION.replace('type = "ballasted"\n', "") + PAD,
     "sections[0].type: missing; expected the section type, one of 'ballasted'"),
    ('name = "no sections"\n', "sections: missing; expected [[sections]] tables"),
    ('boundary_seats = "many"\n' + SECTION + PAD,
     "boundary_seats: expected a whole number, not 'many'"),
    (SECTION.replace('"6 m"', '"-6 m"') + PAD, "sections[0].length: must be positive, not '-6 m'"),
    (SECTION + PAD + USP, "components[0].bedding_modulus: missing; expected a bedding modulus "
     "such as '0.1 N/mm^3'"),
    (SECTION + PAD + USP.replace("under_sleeper_pad", "usp"),
     "components[0].type: 'usp' is not a component type"),
    ("rail = { youngs_modulus = 2.1e11 }\n" + SECTION + PAD,
     "rail.youngs_modulus: 210000000000 has no unit; write a modulus or a pressure with its "
     "unit, such as '210000 N/mm^2'"),
    ("rail = 60\n" + SECTION + PAD, "rail: expected a table of rail fields (name, youngs_modulus,"),
    (SECTION + PAD + '[settlement]\nlaw = "varandas"\ngamma_normal = 0.01\n',
     "settlement.gamma_normal: 0.01 has no unit; write a length with its unit, such as '0.6 m'"),
    (SECTION + PAD + '[settlement]\nlaw = "varandos"\n',
     "settlement.law: 'varandos' is not a settlement law; the known ones are: 'varandas'"),
    (SECTION + PAD + '[settlement]\nlaw = "varandas"\ngamma_rule = "cubic"\n',
     "settlement.gamma_rule: expected one of 'classes', 'log-linear', not 'cubic'"),
]  # fmt: skip


def _said(r) -> str:
    """The message as one line (rich wraps it); no forbidden text in it."""
    text = " ".join(r.stderr.split())
    assert r.returncode == 2, r.stderr
    assert [f for f in FORBIDDEN if f in text + r.stdout] == [], text
    return text


@pytest.mark.parametrize("body, words", DESIGNS, ids=[w.split(":")[0] for _, w in DESIGNS])
def test_a_bad_design_file_is_named_in_engineers_words(cli, tmp_path, body, words):
    f = tmp_path / "d.toml"
    f.write_text(body, encoding="utf-8")
    assert words in _said(cli("static", f, "--out", tmp_path / "out"))
    assert not (tmp_path / "out").exists()


def test_zero_is_zero_in_every_unit(cli, tmp_path):
    f = tmp_path / "d.toml"
    f.write_text("rail = { rayleigh_alpha = 0, rayleigh_beta = 0.0 }\n" + SECTION + PAD, "utf-8")
    r = cli("static", f, "--out", tmp_path / "out", "--no-plots")
    assert r.returncode == 0, r.stderr


def test_a_bad_vehicle_file_and_a_bare_number_in_a_study(cli, tmp_path):
    v = tmp_path / "v.toml"
    v.write_text('name = "v"\nkind = "bogie"\nbogie_mass = 1500\n', encoding="utf-8")
    said = _said(cli("pass", "standard", "--vehicle", v, "--out", tmp_path / "p"))
    assert "bogie_mass: 1500 has no unit; write a mass with its unit, such as '140 kg'" in said
    assert "wheelset_mass: missing; expected a mass such as '140 kg'" in said
    s = tmp_path / "s.toml"
    s.write_text('kind = "static"\ndesigns = ["standard"]\n[parameters]\n'
                 '"design.sections.0.pad.stiffness" = [65]\n', encoding="utf-8")  # fmt: skip
    said = _said(cli("study", s, "--out", tmp_path / "s"))
    assert "sections['ballasted track'].pad.stiffness: 65 has no unit" in said


@pytest.mark.parametrize(
    "args, words",
    [
        (("static", "standard", "--load", "65"), "--load: 65 has no unit; write a force with its "
         "unit, such as '95.6 kN' (as SI, 65 would be 65 N)"),
        (("static", "standard", "--load", "65 kg"), "--load: '65 kg' is not a force"),
        (("pass", "standard", "--speed", "fast"), "--speed: cannot read 'fast' as a speed: a bare "
         "number is km/h (300); else write its unit ('83.3 m/s')"),
        (("pass", "standard", "--speed", "65 kg"), "a bare number is km/h (300)"),
        (("pass", "standard", "--speed", "-300"), "--speed: must be positive, not -300 km/h"),
    ],
)  # fmt: skip
def test_options_say_the_rule(cli, tmp_path, args, words):
    assert words in _said(cli(*args, "--out", tmp_path / "out"))
