"""The README and the documentation cite no repository file that is not in the checkout.

Scanned: README.md and every docs/**/*.md. Checked:

- relative Markdown links and images, ``[text](target)``, from the file's own folder
  (``mkdocs build --strict`` checks the links between pages too, but not the README's,
  and not links to files outside docs/);
- paths anywhere in the text, inline code and code blocks included, that start with a
  top-level folder of the repository (``src/``, ``scripts/``, ``docs/``,
  ``benchmarks/``, ``tests/``), ``.ci/run`` or ``catalog/`` (the package's catalogue,
  relative to src/tracktransition), e.g. ``scripts/run_chapter6.py``, from the
  repository root.

Paths under the output prefixes of OUTPUTS are what the commands write
(``--out results/...``, a study's ``OUT/cases/``), not repository files, and are not
checked.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "tracktransition"

# the outputs of the commands and of the documentation build: never repository files
OUTPUTS = ("results/", "OUT/", "site/", ".ci-venv/")
# prefixes of repository paths: (prefix, the folder it is relative to)
REPOSITORY = (
    ("src/", ROOT),
    ("scripts/", ROOT),
    ("docs/", ROOT),
    ("benchmarks/", ROOT),
    ("tests/", ROOT),
    (".ci/", ROOT),
    ("catalog/", PACKAGE),
)

_LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
_PREFIXES = "|".join(re.escape(p) for p, _ in REPOSITORY) + "|" + "|".join(map(re.escape, OUTPUTS))
# a path starts at a word boundary that is not part of a longer path or a URL
_PATH = re.compile(rf"(?<![\w./:-])(?:{_PREFIXES})[\w./*\-]*")


def _pages() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def links(text: str) -> list[str]:
    """Relative link targets of a Markdown text, without their #fragment."""
    out = []
    for target in _LINK.findall(text):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I) or target.startswith("#"):
            continue  # a URL (http:, mailto:) or an anchor on the same page
        out.append(target.split("#", 1)[0])
    return out


def paths(text: str) -> list[str]:
    """Repository-looking paths in a text, trailing punctuation removed."""
    text = _LINK.sub(lambda m: m.group(0).replace(m.group(1), ""), text)  # links apart
    out = []
    for p in _PATH.findall(text):
        p = p.rstrip(".,;:")
        if not p.startswith(OUTPUTS) and p not in {q for q, _ in REPOSITORY}:
            out.append(p)
    return out


def _exists(path: str, base: Path) -> bool:
    if any(c in path for c in "*?["):
        return any(base.glob(path))
    return (base / path).exists()


def _references() -> list[tuple[str, str, Path]]:
    """(page, cited path, folder it is relative to) of every page."""
    refs = []
    for page in _pages():
        text = page.read_text(encoding="utf-8")
        name = str(page.relative_to(ROOT))
        refs += [(name, t, page.parent) for t in links(text)]
        for p in paths(text):
            base = next(b for prefix, b in REPOSITORY if p.startswith(prefix))
            refs.append((name, p, base))
    return refs


def test_the_extraction_finds_what_it_should():
    text = (
        "See [the model](model.md#pipeline), ![f](figures/a.png), [site](https://x.org/a.md),\n"
        "[here](#top); `scripts/run_chapter6.py`, `catalog/costs/example.toml`,\n"
        "`--out results/mine`, `OUT/cases/`, python benchmarks/bench_pass.py, and\n"
        "`src/tracktransition/api.py`: `.ci/run`. Not a path: N/mm^3, https://h/docs/x.md"
    )
    assert links(text) == ["model.md", "figures/a.png"]
    assert paths(text) == [
        "scripts/run_chapter6.py",
        "catalog/costs/example.toml",
        "benchmarks/bench_pass.py",
        "src/tracktransition/api.py",
        ".ci/run",
    ]


def test_output_prefixes_are_not_repository_prefixes():
    # an output prefix must never hide a file of the repository
    for out in OUTPUTS:
        assert not any(out.startswith(r) or r.startswith(out) for r, _ in REPOSITORY), out


def test_the_pages_cite_many_files():
    # the scan is not empty by accident: the README links its pages, the pages cite scripts
    refs = _references()
    assert sum(page == "README.md" for page, _, _ in refs) >= 8
    assert len(refs) >= 60


@pytest.mark.parametrize("page", [str(p.relative_to(ROOT)) for p in _pages()])
def test_every_cited_file_exists(page):
    missing = [
        cited for name, cited, base in _references() if name == page and not _exists(cited, base)
    ]
    assert not missing, f"{page} cites files not in the repository: {missing}"
