"""Open a report in headless Chromium: every image loaded, no table wider than the page
unless it scrolls inside its wrapper, and a full-page screenshot to look at.

Run: python scripts/check_report_browser.py RESULT_DIR_OR_REPORT_HTML [--screenshot PNG]
[--width 1280] [--chromium /usr/bin/chromium]

A result folder gets its report written first (``tracktransition report``); an index
page (a folder of runs) is checked with each report it links to, each screenshot named
after its folder. Needs
playwright (``pip install playwright``) and a Chromium on the machine (Debian:
``apt-get install chromium``); no browser is downloaded. Prints one line per problem and
exits 1 when there is one, 0 otherwise.
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
from pathlib import Path

#: Each image that did not load, and each table that runs past the page's right edge
#: with no ancestor that scrolls it (overflow-x auto or scroll), whether the page
#: itself scrolls sideways, and the headings on the first screen (the viewport's
#: height from the top).
_CHECKS = """() => {
  const width = document.documentElement.clientWidth;
  const broken = [...document.images]
    .filter(i => !(i.complete && i.naturalWidth > 0))
    .map(i => i.alt || i.src.slice(0, 40));
  const scrolls = el => {
    for (let p = el.parentElement; p; p = p.parentElement) {
      const o = getComputedStyle(p).overflowX;
      if ((o === "auto" || o === "scroll") && p.getBoundingClientRect().right <= width + 1)
        return true;
    }
    return false;
  };
  const tables = [...document.querySelectorAll("table")];
  const overflowing = tables
    .filter(t => t.getBoundingClientRect().right > width + 1 && !scrolls(t))
    .map(t => (t.querySelector("th") || t).textContent.slice(0, 40));
  const first_screen = [...document.querySelectorAll("h2, h3")]
    .filter(h => h.getBoundingClientRect().top < window.innerHeight)
    .map(h => h.textContent);
  return {images: document.images.length, broken, tables: tables.length, overflowing,
          page_scrolls_sideways: document.documentElement.scrollWidth > width + 1,
          first_screen};
}"""


def find_chromium(path: str | None = None) -> str | None:
    """The Chromium executable: ``path``, else the first of chromium,
    chromium-browser on the PATH.

    Parameters
    ----------
    path : an explicit executable, or None
    """
    if path:
        return path
    return next((p for p in map(shutil.which, ("chromium", "chromium-browser")) if p), None)


def check_report(page_path: Path, screenshot: Path, width: int = 1280,
                 chromium: str | None = None) -> dict:  # fmt: skip
    """Render ``page_path`` in headless Chromium, check it and write a full-page PNG.

    Parameters
    ----------
    page_path : the HTML file
    screenshot : the PNG to write
    width : viewport width [px]
    chromium : the Chromium executable; None: found on the PATH

    Returns
    -------
    checks : counts of images and tables, the broken images, the tables that overflow
        without a scrolling wrapper, whether the page scrolls sideways, and the
        headings on the first screen
    """
    from playwright.sync_api import sync_playwright

    exe = find_chromium(chromium)
    if exe is None:
        raise FileNotFoundError("no chromium on the PATH; give --chromium")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=exe, headless=True)
        try:
            page = browser.new_page(viewport={"width": width, "height": 900})
            page.goto(Path(page_path).resolve().as_uri(), wait_until="load")
            checks = page.evaluate(_CHECKS)
            page.screenshot(path=str(screenshot), full_page=True)
        finally:
            browser.close()
    return checks


def problems(checks: dict) -> list[str]:
    """The checks' failures in words (empty: none).

    Parameters
    ----------
    checks : as :func:`check_report` returns them
    """
    out = [f"image not loaded: {b}" for b in checks["broken"]]
    out += [f"table wider than the page, not in a scrolling wrapper: {t}"
            for t in checks["overflowing"]]  # fmt: skip
    if checks["page_scrolls_sideways"]:
        out.append("the page scrolls sideways")
    return out


def _pages(page: Path) -> list[Path]:
    """The page, and for an index page the reports it links to."""
    links = re.findall(r'href="([^"]+report\.html)"', page.read_text(encoding="utf-8"))
    return [page] + [page.parent / h for h in links]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("target", type=Path, help="a result folder or a report's HTML file")
    ap.add_argument("--screenshot", type=Path, help="PNG to write (default: beside the page)")
    ap.add_argument("--width", type=int, default=1280, help="viewport width [px]")
    ap.add_argument("--chromium", help="Chromium executable (default: on the PATH)")
    a = ap.parse_args(argv)
    page = a.target
    if page.is_dir():
        from tracktransition.report import write_report

        page = write_report(page)
    shot = a.screenshot or page.with_suffix(".png")
    n_bad = 0
    for k, p in enumerate(_pages(page)):
        name = shot if k == 0 else shot.with_name(f"{shot.stem}-{p.parent.name}{shot.suffix}")
        checks = check_report(p, name, a.width, a.chromium)
        bad = problems(checks)
        n_bad += len(bad)
        for line in bad:
            print(f"{p}: {line}")
        print(f"{p}: {checks['images']} images, {checks['tables']} tables, "
              f"{len(bad)} problems; screenshot {name}")  # fmt: skip
        print(f"{p}: on the first screen: {'; '.join(checks['first_screen'])}")
    return 1 if n_bad else 0


if __name__ == "__main__":
    sys.exit(main())
