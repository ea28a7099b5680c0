"""A report page read back as a reader's browser would structure it: its tables (header,
cells with their CSS class, whether inside a scrolling wrapper), its figures (images and
captions) and its preformatted blocks."""

from dataclasses import dataclass, field
from html.parser import HTMLParser

import pytest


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
            self.page.tables.append(Table(scroll=scroll))
        elif tag == "figure":
            self.page.figures.append({"imgs": 0, "caption": None})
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
        if tag in ("th", "td", "figcaption", "pre", "h2", "h3"):
            self.text = None


@pytest.fixture
def read_page():
    def read(path) -> Page:
        r = _Reader()
        r.feed(path.read_text(encoding="utf-8"))
        return r.page

    return read


DESIGNS = ("benchmark", "SS", "SL", "FS", "L12", "L123", "L1234", "L123_U", "L123_U2")


def study_records(n: int, seed: int = 1) -> list[dict]:
    """``n`` long-term cases of a made-up study (P at 300 km/h, both directions, with a
    parameter in the names), as the study runner returns their records: histories of
    the largest SR value growing with the logarithm of the traffic, some past SR_lim,
    one case failed."""
    import numpy as np

    from tracktransition.evaluation.limits import SR_THRESHOLD_NAMES, sr_thresholds

    rng = np.random.default_rng(seed)
    thr = {k: v * 1e3 for k, v in sr_thresholds(300 / 3.6).items()}
    axles = np.geomspace(1e4, 4.1e6, 16)
    out = []
    for i in range(n):
        design, side = DESIGNS[(i // 2) % len(DESIGNS)], "SB"[i % 2]
        name = f"P-300-{side}-{design}-pad_stiffness={20 + 5 * (i // 18)}kN_per_mm"
        rec = {"name": name, "kind": "longterm", "design": design, "vehicle": "P",
               "speed_kmh": 300.0, "direction": side, "error": None}  # fmt: skip
        if i == n - 2:
            out.append({**rec, "error": "solver: no convergence", "summary": None})
            continue
        sr = (0.4 + 2.2 * rng.random()) * np.log1p(axles / 2e4)
        hist = {"axle_loads": axles, "max_sr_mm": sr, "max_settlement_mm": 0.9 * sr + 2,
                "max_gap_mm": 0.3 * sr, "dynamic_factor_percent": 2 + 3 * sr}  # fmt: skip
        s = {k: float(v[-1]) for k, v in hist.items()} | {"unsupported_sleepers": i % 7,
             "reevaluations": 15, "cv_percent": 1.0 + 0.1 * i}  # fmt: skip
        for k in SR_THRESHOLD_NAMES:
            past = np.nonzero(sr > thr[k])[0]
            s[f"{k}_exceeded_at_axle_loads"] = float(axles[past[0]]) if past.size else None
        out.append({**rec, "summary": s, "history": hist})
    return out


@pytest.fixture(scope="session")
def study_folder(tmp_path_factory):
    """A made-up 32-case long-term study, gathered as ``study`` writes it."""
    from tracktransition.io.study_files import gather

    out = tmp_path_factory.mktemp("study32")
    gather(study_records(32), out)
    return out
