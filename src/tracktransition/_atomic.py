"""Files written so that they are either complete or absent."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

__all__ = ["atomic_write_text"]


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write a text file atomically: either complete or absent.

    ``text`` goes to a temporary file beside ``path`` that is then renamed onto
    ``path``, with the permissions of the umask (not the 0600 of a temporary file).

    Parameters
    ----------
    path : file to write; missing parent folders are created
    text : the content, written as UTF-8
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    os.replace(tmp, path)
