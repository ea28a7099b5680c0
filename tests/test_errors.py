"""One base exception: every error class of the package derives from
TrackTransitionError (every warning from TrackTransitionWarning) and keeps the built-in
base it had, so that code catching ValueError or KeyError goes on working."""

import importlib
import inspect
import pkgutil

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.errors import TrackTransitionError, TrackTransitionWarning


def _classes():
    seen = {}
    for info in pkgutil.walk_packages(tt.__path__, "tracktransition."):
        if info.name.endswith("__main__"):  # runs the command line
            continue
        module = importlib.import_module(info.name)
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, BaseException) and cls.__module__.startswith("tracktransition"):
                seen[f"{cls.__module__}.{cls.__qualname__}"] = cls
    return seen


CLASSES = _classes()


def test_the_walk_finds_the_errors():
    names = {c.__name__ for c in CLASSES.values()}
    expected = {"InputError", "StudyError", "PassInputError", "CheckpointError",
                "CalibrationError", "RegistryError", "DynamicsError", "BoundsWarning"}  # fmt: skip
    assert expected <= names


@pytest.mark.parametrize("name", sorted(CLASSES))
def test_every_error_derives_from_the_base(name):
    cls = CLASSES[name]
    base = TrackTransitionWarning if issubclass(cls, Warning) else TrackTransitionError
    assert issubclass(cls, base), f"{name} does not derive from {base.__name__}"


@pytest.mark.parametrize(
    "name, builtin",
    [
        ("errors.InputError", ValueError),
        ("studies.spec.StudyError", ValueError),
        ("dynamics.setup.PassInputError", ValueError),
        ("longterm.loop.CheckpointError", ValueError),
        ("longterm.maintenance.MaintenanceError", ValueError),
        ("track.layout.LayoutError", ValueError),
        ("calibration.identify.CalibrationError", ValueError),
        ("registry.RegistryError", KeyError),
        ("static.newton.StaticConvergenceError", RuntimeError),
        ("dynamics.setup.DynamicsError", RuntimeError),
        ("plausibility.ImplausibleResult", RuntimeError),
        ("model.bounds.BoundsWarning", UserWarning),
    ],
)
def test_the_builtin_bases_stay(name, builtin):
    assert issubclass(CLASSES[f"tracktransition.{name}"], builtin)


def test_api_users_catch_the_tools_errors_with_the_base():
    assert tt.TrackTransitionError is TrackTransitionError
    with pytest.raises(tt.TrackTransitionError, match="scale"):
        tt.rail_irregularity("benchmark", spectrum="german-low", seed=1, scale=-1.0)
    with pytest.raises(tt.TrackTransitionError, match="unknown settlement law"):
        tt.SETTLEMENT_LAWS.get("exponential")
    with pytest.raises(tt.TrackTransitionError, match="measured"):
        tt.calibrate("benchmark", np.array([], int), np.array([]))
