"""Traffic-mix files: the traffic a line carries, as TOML.

Either members with their shares of the axle passages::

    name = "mixed line"
    line = "ICE"                 # optional: the member at the line speed (default: fastest)

    [[member]]
    name = "ICE"                 # optional
    vehicle = "P"                # a catalogue vehicle or a vehicle TOML file
    speed = "300 km/h"
    direction = "S"
    share = 0.7

    [[member]]
    vehicle = "G"
    speed = "120 km/h"
    direction = "B"
    share = 0.3

or trains per day with their make-up (every vehicle of a train one member, its share
that of its axles in the daily axles, :meth:`~tracktransition.longterm.traffic.
TrafficMix.from_trains`)::

    [[train]]
    name = "IC"
    trains_per_day = 40
    speed = "200 km/h"
    direction = "B"
    vehicles = ["P", { vehicle = "SIMPACK-coach", count = 6 }, "P"]

Quantities carry their units (a bare speed is refused, as in design files); a vehicle
file's path is taken relative to the mix file. Every problem is an
:class:`~tracktransition.errors.InputError` naming the field.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import Field, PlainValidator
from pydantic.dataclasses import dataclass

from ..errors import InputError
from ..inputs import load_vehicle, read_source, validate_or_refuse, vehicle_from_dict
from ..model.design import CONFIG
from ..units import no_unit_message, speed_from, split_quantity
from .traffic import MAX_MEMBERS, Member, TrafficMix, Train

__all__ = ["read_mix", "mix_from_dict"]


def _speed(value: Any) -> float:
    """A member's or a train's speed [m/s] with its unit, read by the rule of every
    speed (:func:`~tracktransition.units.speed_from`: "300 km/h" is exactly what
    ``--speed 300`` is, 300 / 3.6); a bare number is refused."""
    unit = ""
    if isinstance(value, str):
        try:
            unit = split_quantity(value)[1]
        except ValueError:
            unit = "?"  # not a number alone: speed_from says what is wrong
    if not unit and not isinstance(value, bool) and isinstance(value, (int, float, str)):
        raise ValueError(no_unit_message(value, "m/s"))
    return speed_from(value)


if TYPE_CHECKING:  # a type checker reads no call as a type: to it, a speed is a float
    _Speed = float
else:
    _Speed = Annotated[float, PlainValidator(_speed)]
_Name = Annotated[str, Field(max_length=200)]


@dataclass(frozen=True, config=CONFIG)
class MemberEntry:
    """A ``[[member]]`` of a mix file: vehicle (a name, a file or its table), speed,
    start side, share of the axles."""

    vehicle: _Name | dict[str, Any]
    speed: _Speed
    direction: Literal["B", "S"]
    share: Annotated[float, Field(gt=0)]
    name: _Name = ""


@dataclass(frozen=True, config=CONFIG)
class VehicleCount:
    """A vehicle of a train's make-up with its number."""

    vehicle: _Name
    count: Annotated[int, Field(ge=1, le=100)] = 1


@dataclass(frozen=True, config=CONFIG)
class TrainEntry:
    """A ``[[train]]`` of a mix file: its make-up, speed, start side, trains per day."""

    vehicles: Annotated[list[_Name | VehicleCount], Field(min_length=1)]
    speed: _Speed
    direction: Literal["B", "S"]
    trains_per_day: Annotated[float, Field(gt=0)]
    name: _Name = ""


@dataclass(frozen=True, config=CONFIG)
class MixFile:
    """A traffic-mix file: ``[[member]]`` tables or ``[[train]]`` tables, not both."""

    member: list[MemberEntry] | None = None
    train: list[TrainEntry] | None = None
    name: _Name = "mix"
    line: _Name | None = None


def _vehicle(name: str | dict, field: str, folder: Path | None, cache: dict):
    if isinstance(name, dict):  # the vehicle's table, as a run's spec records it
        return vehicle_from_dict(name, field)
    p = Path(name)
    if folder is not None and p.suffix == ".toml" and not p.is_absolute():
        p = folder / p
    key = str(p) if p.suffix == ".toml" else name
    if key not in cache:
        try:
            cache[key] = load_vehicle(p if p.suffix == ".toml" else name)
        except InputError as exc:
            raise InputError(f"{field}: {exc}") from None
    return cache[key]


def mix_from_dict(data: dict, origin: str = "traffic mix", folder: Path | None = None):
    """A traffic mix from plain data as read from a file.

    Parameters
    ----------
    data : the file's tables
    origin : where it came from, for the messages
    folder : the folder vehicle files are relative to; None: the working folder

    Returns
    -------
    mix : the :class:`~tracktransition.longterm.traffic.TrafficMix`

    Raises
    ------
    InputError
        Naming the field, for an invalid mix.
    """
    if not isinstance(data, dict):
        raise InputError(f"{origin}: expected a table with [[member]] or [[train]] tables")
    f = validate_or_refuse(MixFile, data, origin)
    if (f.member is None) == (f.train is None):
        raise InputError(
            f"{origin}: give either [[member]] tables or [[train]] tables (one kind, at least one)"
        )
    try:
        mix = _mix(f, origin, folder)
    except InputError:
        raise
    except ValueError as exc:  # an empty list of members or trains
        raise InputError(f"{origin}: {exc}") from None
    n = len(mix.merged().members)
    if n > MAX_MEMBERS:
        raise InputError(
            f"{origin}: {n} distinct members (vehicle, speed, side); at most "
            f"{MAX_MEMBERS}, each a train run at every state"
        )
    return _with_line(mix, f.line, origin)


def _mix(f: MixFile, origin: str, folder: Path | None) -> TrafficMix:
    """The mix of a validated file: its members, or its trains' vehicles."""
    cache: dict = {}
    if f.member is not None:
        members = tuple(
            Member(
                _vehicle(m.vehicle, f"{origin}: member[{i}].vehicle", folder, cache),
                m.speed,
                m.direction,
                m.share,
                m.name,
            )
            for i, m in enumerate(f.member)
        )
        mix = TrafficMix(members, f.name)
    else:
        assert f.train is not None  # one kind of table, checked by mix_from_dict
        trains = []
        for i, t in enumerate(f.train):
            vehicles = []
            for j, v in enumerate(t.vehicles):
                entry = v if isinstance(v, VehicleCount) else VehicleCount(v)
                field = f"{origin}: train[{i}].vehicles[{j}]"
                vehicles += [_vehicle(entry.vehicle, field, folder, cache)] * entry.count
            trains.append(Train(tuple(vehicles), t.speed, t.direction, t.trains_per_day, t.name))
        mix = TrafficMix.from_trains(trains, f.name)
    return mix


def _with_line(mix: TrafficMix, line: str | None, origin: str) -> TrafficMix:
    if line is None:
        return mix
    labels = [m.label for m in mix.members]
    if line not in labels:
        raise InputError(f"{origin}: line: no member '{line}' (the members: {', '.join(labels)})")
    return TrafficMix(mix.members, mix.name, labels.index(line))


def read_mix(source: str | Path) -> TrafficMix:
    """A traffic mix from the catalogue by name (``mixed-line``) or from a TOML file
    (see the module text).

    Parameters
    ----------
    source : a catalogue mix's name, or a path to a TOML file

    Raises
    ------
    InputError
        For a missing or malformed file, or an invalid mix (the field named).
    """
    data, origin = read_source("traffic", source)
    p = Path(source)
    return mix_from_dict(data, origin, p.parent if p.exists() else None)
