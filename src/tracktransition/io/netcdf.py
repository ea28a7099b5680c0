"""NetCDF contents as plain data, written with h5netcdf or turned into an xarray Dataset.

A result's file is described once, as a :class:`Contents`: variables and coordinates in
the form ``xarray.Dataset`` takes them (``name: (dims, values[, attrs])``) and the
global attributes. :func:`netcdf_bytes` makes the file with h5netcdf alone and
:func:`to_xarray` builds the Dataset, so that a command that only writes its results
does not import xarray (which pulls in dask and dask.distributed, about a second of a
short command's start); ``xarray.open_dataset`` reads the file as it reads one written
by ``Dataset.to_netcdf``.
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Contents", "netcdf_bytes", "to_xarray"]


@dataclass
class Contents:
    """What a NetCDF file holds.

    Parameters
    ----------
    data_vars : name -> (dims, values) or (dims, values, attrs)
    coords : name -> values (a dimension coordinate) or (dims, values[, attrs])
    attrs : global attributes (strings and numbers)
    """

    data_vars: dict
    coords: dict = field(default_factory=dict)
    attrs: dict = field(default_factory=dict)


def _variable(name: str, spec) -> tuple[tuple[str, ...], np.ndarray, dict]:
    if not isinstance(spec, tuple):
        return (name,), np.asarray(spec), {}
    dims, values, *rest = spec
    dims = (dims,) if isinstance(dims, str) else tuple(dims)
    return dims, np.asarray(values), dict(rest[0]) if rest else {}


def _variables(contents: Contents) -> dict[str, tuple]:
    out = {k: _variable(k, v) for k, v in contents.coords.items()}
    out |= {k: _variable(k, v) for k, v in contents.data_vars.items()}
    return out


def netcdf_bytes(contents: Contents) -> bytes:
    """``contents`` as the bytes of a NetCDF-4 file (h5netcdf), made in memory so that
    the file can be written whole or not at all (:func:`~.results.write_netcdf`).

    Parameters
    ----------
    contents : the variables, coordinates and attributes

    Raises
    ------
    ValueError
        A variable whose dimensions disagree with another's or with its values.
    """
    import h5netcdf

    variables = _variables(contents)
    sizes: dict[str, int] = {}
    for name, (dims, values, _) in variables.items():
        if len(dims) != values.ndim:
            raise ValueError(f"{name}: {len(dims)} dimensions for values of shape {values.shape}")
        for d, n in zip(dims, values.shape):
            if sizes.setdefault(d, n) != n:
                raise ValueError(f"{name}: dimension {d} has length {n}, elsewhere {sizes[d]}")
    buffer = io.BytesIO()
    with h5netcdf.File(buffer, "w") as f:
        f.dimensions = sizes
        for name, (dims, values, attrs) in variables.items():
            if values.dtype == bool:
                values = values.astype(np.int8)
            v = f.create_variable(name, dims, data=values)
            for k, a in attrs.items():
                v.attrs[k] = a
        for k, a in contents.attrs.items():
            f.attrs[k] = a
    return buffer.getvalue()


def to_xarray(contents: Contents):
    """The contents as an xarray Dataset.

    Parameters
    ----------
    contents : the variables, coordinates and attributes
    """
    import xarray as xr

    return xr.Dataset(contents.data_vars, coords=contents.coords, attrs=dict(contents.attrs))
