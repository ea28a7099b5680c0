"""The API reference reads the docstrings as written: ``name : text`` is a description
(the type from the signature), Sphinx roles become code, ``::`` a colon
(scripts/griffe_numpydoc_prose.py, the griffe extension mkdocs.yml loads)."""

from pathlib import Path

import pytest

from scripts_loader import load_script

griffe = pytest.importorskip("griffe")
ROOT = Path(__file__).resolve().parents[1]
prose = load_script("griffe_numpydoc_prose")


def test_the_extension_is_the_one_mkdocs_loads():
    assert "scripts/griffe_numpydoc_prose.py:NumpydocProse" in (ROOT / "mkdocs.yml").read_text()
    assert "example.invalid" not in (ROOT / "mkdocs.yml").read_text()


def test_parameters_get_their_description_and_the_signature_type():
    loader = griffe.GriffeLoader(
        extensions=griffe.load_extensions(prose.NumpydocProse), search_paths=[str(ROOT / "src")]
    )
    mod = loader.load("tracktransition.report")
    func = mod["write_report"]
    sections = func.docstring.parse("numpy")
    params = next(s for s in sections if s.kind.value == "parameters").value
    folder = next(p for p in params if p.name == "folder")
    assert folder.description.startswith("a result folder")
    assert str(folder.annotation) == "Path"
    returns = next(s for s in sections if s.kind.value == "returns").value
    assert returns[0].name == "path" and returns[0].description.strip() == "the file written"


def test_roles_and_literal_markers_become_markdown():
    text = prose.rewrite(
        "See :func:`~tracktransition.report.write_report` and :mod:`.provenance`. For example::\n"
        "\n    x = 1\n\nParameters\n----------\nx : a number [m], see :class:`Cell`\n"
    )
    assert ":func:" not in text and "`write_report`" in text and "`provenance`" in text
    assert "For example:\n" in text and "::" not in text
    assert "x\n    a number [m], see `Cell`" in text
