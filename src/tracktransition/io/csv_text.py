"""The CSV files users write (measurements, surveys, settlement tests, line tables): UTF-8
text (a byte-order mark allowed), blank lines and lines starting with ``#`` skipped, the
header the first line left, cells stripped of the spaces around them."""

from __future__ import annotations

import csv
from pathlib import Path

from ..errors import InputError

__all__ = ["csv_lines", "csv_file_lines"]


def csv_lines(text: str) -> list[tuple[int, list[str]]]:
    """The rows of a CSV text with the numbers of their lines, header first.

    Parameters
    ----------
    text : the file's text

    Returns
    -------
    rows : (line number from 1, cells stripped) of each non-empty line that is not a
        comment
    """
    kept = [
        (n, ln)
        for n, ln in enumerate(text.splitlines(), 1)
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    reader = csv.reader([ln for _, ln in kept], skipinitialspace=True)
    return [(n, [c.strip() for c in row]) for (n, _), row in zip(kept, reader)]


def csv_file_lines(path: Path, error: type[InputError] = InputError) -> list[tuple[int, list[str]]]:
    """:func:`csv_lines` of a file.

    Parameters
    ----------
    path : the CSV file (it exists)
    error : the error to raise

    Raises
    ------
    InputError
        (``error``) The file is not UTF-8 text.
    """
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise error(f"{path}: not a UTF-8 text file ({exc})") from None
    return csv_lines(text)
