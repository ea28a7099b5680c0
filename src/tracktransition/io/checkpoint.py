"""The long-term run's checkpoint as a file (``checkpoint.npz``).

:class:`NpzCheckpoint` is the :class:`~tracktransition.longterm.CheckpointStore` the
command line and the Python API hand to the long-term loop. The file is replaced
atomically, so that it is always either the previous or the new checkpoint.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from ..longterm.loop import HISTORY, Checkpoint, CheckpointError

__all__ = ["NpzCheckpoint"]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class NpzCheckpoint:
    """A checkpoint kept in one ``.npz`` file (no pickles).

    Parameters
    ----------
    path : the ``.npz`` file (missing parent folders are created on saving)
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)

    def __str__(self) -> str:
        return str(self.path)

    def exists(self) -> bool:
        """Whether the checkpoint file exists."""
        return self.path.exists()

    def save(self, cp: Checkpoint) -> None:
        """Write a checkpoint, replacing the file atomically.

        Parameters
        ----------
        cp : the state of the long-term run after a re-evaluation
        """
        self.path.parent.mkdir(parents=True, exist_ok=True)
        arrays: dict[str, Any] = {f"law_{k}": np.asarray(v) for k, v in cp.law_state.items()}
        arrays |= {f"history_{k}": np.asarray(cp.history[k], float) for k in HISTORY}
        arrays |= {f"rule_{k}": np.asarray(v) for k, v in cp.rule_state.items()}
        arrays |= {f"event_{k}": np.asarray(v, float) for k, v in cp.events.items()}
        for stale in self.path.parent.glob(".checkpoint.*.npz"):  # left by a killed write
            stale.unlink(missing_ok=True)
        fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=".checkpoint.", suffix=".npz")
        os.close(fd)
        np.savez(
            tmp,
            key=np.array(cp.key),
            law=np.array(cp.law),
            settlement=cp.settlement,
            passes_done=np.array(cp.passes_done),
            step=np.array(cp.step),
            next_stop=np.array(cp.next_stop),
            cycle_start=np.array(cp.cycle_start),
            completed=np.array(cp.completed),
            **arrays,
        )
        os.chmod(tmp, 0o666 & ~_umask())  # as the other results (mkstemp makes it 0600)
        os.replace(tmp, self.path)

    def load(self) -> Checkpoint | None:
        """The stored checkpoint, or None when there is no file.

        Raises
        ------
        CheckpointError
            For a truncated or foreign file.
        """
        if not self.path.exists():
            return None
        try:
            with np.load(self.path, allow_pickle=False) as z:
                return Checkpoint(
                    key=str(z["key"]),
                    law=str(z["law"]),
                    settlement=z["settlement"].copy(),
                    law_state={k[4:]: z[k].copy() for k in z.files if k.startswith("law_")},
                    passes_done=int(z["passes_done"]),
                    step=float(z["step"]),
                    history={k: z[f"history_{k}"].copy() for k in HISTORY},
                    next_stop=float(z["next_stop"]),
                    rule_state={k[5:]: z[k].copy() for k in z.files if k.startswith("rule_")},
                    events={k[6:]: z[k].copy() for k in z.files if k.startswith("event_")},
                    cycle_start=float(z["cycle_start"]) if "cycle_start" in z.files else 0.0,
                    completed=bool(z["completed"]) if "completed" in z.files else False,
                )
        except Exception as exc:  # a truncated or foreign file
            raise CheckpointError(
                f"{self.path}: cannot read the checkpoint "
                f"({exc.__class__.__name__}: {exc}); delete it to start "
                "afresh"
            ) from None
