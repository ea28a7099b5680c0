"""A report page read back as a reader's browser would structure it: its tables (header,
cells with their CSS class, whether inside a scrolling wrapper), its figures (images and
captions) and its preformatted blocks."""

import importlib.util
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path

import pytest

from tracktransition.io.study_files import gather


@dataclass
class Table:
    head: list = field(default_factory=list)
    rows: list = field(default_factory=list)  # [(text, css class)] per row
    scroll: bool = False

    def column(self, name: str) -> list:
        j = self.head.index(name)
        return [r[j] for r in self.rows]


@dataclass
class Page:
    tables: list = field(default_factory=list)
    figures: list = field(default_factory=list)  # {"imgs": n, "caption": text}
    loose_images: int = 0
    pre: list = field(default_factory=list)
    headings: list = field(default_factory=list)
    #: the page in reading order: ("h2" or "h3", text), ("table", its index), ("figure", ...)
    order: list = field(default_factory=list)
    details: int = 0  # folded blocks

    def before(self, kind: str, index: int = 0) -> list:
        """What the page shows before its ``index``-th element of a kind."""
        k = [i for i, (what, _) in enumerate(self.order) if what == kind]
        return self.order[: k[index]] if len(k) > index else list(self.order)

    def table_with(self, header: str) -> Table:
        return next(t for t in self.tables if header in t.head)


class _Reader(HTMLParser):
    def __init__(self):
        super().__init__()
        self.page, self.stack, self.text = Page(), [], None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag in ("img", "meta"):
            if tag == "img":
                if any(t == "figure" for t, _ in self.stack):
                    self.page.figures[-1]["imgs"] += 1
                else:
                    self.page.loose_images += 1
            return
        self.stack.append((tag, a))
        if tag == "table":
            scroll = any(t == "div" and "scroll" in (b.get("class") or "") for t, b in self.stack)
            self.page.order.append(("table", len(self.page.tables)))
            self.page.tables.append(Table(scroll=scroll))
        elif tag == "figure":
            self.page.order.append(("figure", len(self.page.figures)))
            self.page.figures.append({"imgs": 0, "caption": None})
        elif tag == "details":
            self.page.details += 1
        elif tag == "tr":
            if any(t == "tbody" for t, _ in self.stack):
                self.page.tables[-1].rows.append([])
        if tag in ("th", "td", "figcaption", "pre", "h2", "h3"):
            self.text = ""

    def handle_data(self, data):
        if self.text is not None:
            self.text += data

    def handle_endtag(self, tag):
        while self.stack and self.stack[-1][0] != tag:
            self.stack.pop()
        if not self.stack:
            return
        _, a = self.stack.pop()
        if tag == "th":
            self.page.tables[-1].head.append(self.text)
        elif tag == "td":
            self.page.tables[-1].rows[-1].append((self.text, a.get("class") or ""))
        elif tag == "figcaption":
            self.page.figures[-1]["caption"] = self.text
        elif tag == "pre":
            self.page.pre.append(self.text)
        elif tag in ("h2", "h3"):
            self.page.headings.append(self.text)
            self.page.order.append((tag, self.text))
        if tag in ("th", "td", "figcaption", "pre", "h2", "h3"):
            self.text = None


@pytest.fixture
def read_page():
    def read(path) -> Page:
        r = _Reader()
        r.feed(path.read_text(encoding="utf-8"))
        return r.page

    return read


def _synthetic():
    """tests/plots/synthetic_study.py, the made-up study the figures are tested on."""
    path = Path(__file__).resolve().parents[1] / "plots" / "synthetic_study.py"
    spec = importlib.util.spec_from_file_location("synthetic_study", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="session")
def study_folder(tmp_path_factory):
    """A made-up 32-case long-term study, gathered as ``study`` writes it."""
    out = tmp_path_factory.mktemp("study32")
    gather(_synthetic().study_records(32), out)
    return out
