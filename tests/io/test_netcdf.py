"""NetCDF contents written with h5netcdf read back as xarray's own writer's files do."""

import numpy as np
import pytest
import xarray as xr

from tracktransition.dynamics.run import run_pass
from tracktransition.dynamics.setup import PassScenario
from tracktransition.evaluation.wheel_rail import pass_summary
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.netcdf import Contents, netcdf_bytes, to_xarray
from tracktransition.io.pass_files import pass_contents
from tracktransition.io.results import write_netcdf


def _both(tmp_path, contents: Contents):
    """The file of write_netcdf (h5netcdf alone) and the file of xarray's to_netcdf, both
    read back."""
    ours, theirs = tmp_path / "ours.nc", tmp_path / "theirs.nc"
    write_netcdf(contents, ours)
    to_xarray(contents).to_netcdf(theirs, engine="h5netcdf")
    return (xr.load_dataset(ours, engine="h5netcdf"), xr.load_dataset(theirs, engine="h5netcdf"))


def test_small_contents_read_back_identically(tmp_path):
    c = Contents(
        {
            "force": (("time", "wheel"), np.arange(6.0).reshape(3, 2), {"units": "N"}),
            "flag": (("time",), np.array([True, False, True])),
            "x": ("wheel", np.array([0.5, 2.5]), {"units": "m", "long_name": "position"}),
        },
        coords={"time": ("time", np.array([0.0, 0.1, 0.2]), {"units": "s"}), "wheel": [1, 2]},
        attrs={"case": "P-300-B-S", "time_step_s": 0.1},
    )
    ours, theirs = _both(tmp_path, c)
    xr.testing.assert_identical(ours, theirs.assign(flag=theirs.flag.astype(np.int8)))


def test_a_pass_file_reads_back_as_xarray_writes_it(tmp_path):
    r = run_pass(PassScenario(load_design("standard"), load_vehicle("P"), 300 / 3.6, "B"))
    ours, theirs = _both(tmp_path, pass_contents(r, load_design("standard"), pass_summary(r)))
    xr.testing.assert_identical(ours, theirs)
    assert np.array_equal(ours.wrc_force.values, r.force)


def test_inconsistent_dimensions_are_refused(tmp_path):
    c = Contents({"a": (("n",), np.zeros(3)), "b": (("n",), np.zeros(4))})
    with pytest.raises(ValueError, match="dimension n"):
        netcdf_bytes(c)
