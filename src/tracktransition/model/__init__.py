"""Input dataclasses: track designs and vehicles (SI units, no numerics)."""

from .design import *  # noqa: F403
from .vehicle import Vehicle  # noqa: F401
