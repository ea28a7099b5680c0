"""The packages' lazy names (_lazy.lazy_names): listed by dir(), given by import *,
imported on first use and then kept, an unknown name refused as Python would."""

import subprocess
import sys

import pytest

import tracktransition as tt
import tracktransition.runs as runs


@pytest.mark.parametrize("package", [tt, runs])
def test_every_public_name_is_listed_and_given_by_import_star(package):
    assert set(package.__all__) <= set(dir(package))
    namespace: dict = {}
    exec(f"from {package.__name__} import *", namespace)
    assert set(namespace) - {"__builtins__"} == set(package.__all__)
    assert dir(package) == sorted(dir(package))


@pytest.mark.parametrize("package", [tt, runs])
def test_an_unknown_name_is_an_attribute_error(package):
    message = f"^module '{package.__name__}' has no attribute 'nope'$"
    with pytest.raises(AttributeError, match=message):
        package.nope  # noqa: B018


def test_a_name_imports_its_module_on_first_use_only():
    code = (
        "import sys, tracktransition.runs as r\n"
        "assert 'tracktransition.runs.static' not in sys.modules\n"
        "assert 'Static' not in vars(r)\n"
        "s = r.Static\n"
        "assert 'tracktransition.runs.static' in sys.modules and vars(r)['Static'] is s\n"
        "assert 'tracktransition.runs.train_run' not in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
