"""The catalogue commands: designs, show."""


def test_show_prints_an_editable_design(cli, tmp_path):
    r = cli("show", "L123_U2")
    assert r.returncode == 0
    f = tmp_path / "mine.toml"
    f.write_text(r.stdout, encoding="utf-8")
    r2 = cli("static", str(f), "--out", str(tmp_path), "--no-plots")
    assert r2.returncode == 0, r2.stderr


def test_designs_lists_the_catalogue(cli):
    r = cli("designs")
    assert r.returncode == 0 and "gaps-25-27" in r.stdout and "L123_U2" in r.stdout
