"""Files written so that they are either complete or absent, and strict JSON.

Every result file goes to a temporary file beside its target, named after this
process (``.NAME.PID.RANDOM.tmp``, so that two processes never share one), is flushed
to the disk and then renamed onto the target. A file system that refuses the write (a
full disk, a read-only folder, a file-size limit) raises :class:`WriteError`, which
names the file and the cause, and leaves neither the temporary file nor a truncated
target behind; the target keeps its previous content.

JSON results are strict JSON (RFC 8259): a value that does not exist (NaN, an
infinity) is written ``null`` and the document says what each such null stands for
(:func:`strict_json`).
"""

from __future__ import annotations

import errno
import json
import math
import os
import secrets
from pathlib import Path

from .errors import TrackTransitionError

__all__ = [
    "WriteError",
    "atomic_write_text",
    "atomic_write_bytes",
    "temporary_name",
    "pid_alive",
    "remove_stale_temporaries",
    "strict_json",
    "NULL_MEANS",
]


class WriteError(TrackTransitionError, OSError):
    """A result file the file system refused to write (the message names it and why)."""

    def __init__(self, path: str | Path, cause: OSError):
        reason = cause.strerror or str(cause)
        code = errno.errorcode.get(cause.errno or 0, "")
        super().__init__(cause.errno, f"{reason}{f' ({code})' if code else ''}", str(path))
        self.path, self.cause = Path(path), cause

    def __str__(self) -> str:
        return f"cannot write {self.path}: {self.strerror}"


def temporary_name(path: str | Path, suffix: str = ".tmp") -> Path:
    """A temporary file's name beside ``path``, unique to this process and call.

    Parameters
    ----------
    path : the file the temporary one will replace
    suffix : how the name ends
    """
    path = Path(path)
    return path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}{suffix}")


def pid_alive(pid: int) -> bool:
    """Whether a process of this id runs on this host.

    Parameters
    ----------
    pid : the process id
    """
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    except OSError:
        return False
    return True


def remove_stale_temporaries(folder: str | Path, name: str = "*") -> list[Path]:
    """Remove the temporary files of writes that a killed process left in ``folder``.

    Only files named as :func:`temporary_name` names them are touched, and only those
    of processes that no longer run on this host.

    Parameters
    ----------
    folder : the folder
    name : the target file's name whose temporaries are looked for ("*": any)

    Returns
    -------
    removed : the files removed
    """
    removed = []
    for p in Path(folder).glob(f".{name}.*.*.tmp"):
        pid = p.name.rsplit(".", 3)[-3]
        if pid.isdigit() and int(pid) != os.getpid() and not pid_alive(int(pid)):
            p.unlink(missing_ok=True)
            removed.append(p)
    return removed


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | Path, data: bytes | memoryview) -> None:
    """Write a file atomically: either complete or absent (the old content stays).

    Parameters
    ----------
    path : file to write; missing parent folders are created
    data : the content

    Raises
    ------
    WriteError
        When the file system refuses (no space, read-only, no permission, a size
        limit); nothing of the new file is left behind.
    """
    path = Path(path)
    tmp = temporary_name(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666 & ~_umask())
        try:
            view = memoryview(data).cast("B")
            while view:  # os.write may write less than asked
                view = view[os.write(fd, view) :]
            os.fsync(fd)  # a full disk shows here at the latest, not after the rename
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except OSError as exc:
        try:
            tmp.unlink(missing_ok=True)
        except OSError:  # never made (no folder)
            pass
        raise WriteError(path, exc) from None


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write a text file (UTF-8) atomically: either complete or absent.

    Parameters
    ----------
    path : file to write; missing parent folders are created
    text : the content

    Raises
    ------
    WriteError
        As :func:`atomic_write_bytes`.
    """
    atomic_write_bytes(path, text.encode("utf-8"))


#: What a null stands for where the value computed was not a finite number.
NULL_MEANS = {
    "inf": "infinite: no bound, or not reached in this run",
    "-inf": "minus infinity: no lower bound",
    "nan": "not a number: undefined here (nothing to compute it from)",
}


def _nulled(value, path: str, notes: dict):
    """``value`` with every non-finite float replaced by None, noted by its path."""
    if isinstance(value, dict):
        return {k: _nulled(v, f"{path}.{k}" if path else str(k), notes) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_nulled(v, f"{path}[{i}]", notes) for i, v in enumerate(value)]
    if isinstance(value, float) and not math.isfinite(value):
        notes[path] = NULL_MEANS["nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")]
        return None
    return value


def strict_json(data, indent: int | None = None, **kw) -> str:
    """``data`` as strict JSON: NaN and infinities become null.

    Where a dict's values (at any depth) held such a number, the dict written gains a
    ``null_means`` entry at the top: the path of each null (``"provenance.costs.
    rail_pads[1][0]"``) and what it stands for (:data:`NULL_MEANS`). Nulls that were
    None already keep the meaning their field documents.

    Parameters
    ----------
    data : what to write (dicts, lists, str, numbers, bool, None)
    indent : as :func:`json.dumps`
    **kw : passed to :func:`json.dumps` (``sort_keys``, ``default``)

    Returns
    -------
    text : the JSON text, which :func:`json.loads` reads without NaN or Infinity
    """
    notes: dict = {}
    clean = _nulled(data, "", notes)
    if notes and isinstance(clean, dict):
        clean = clean | {"null_means": notes | (clean.get("null_means") or {})}
    return json.dumps(clean, indent=indent, allow_nan=False, **kw)
