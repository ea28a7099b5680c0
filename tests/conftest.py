"""Fixtures shared by the tests: the standard design, and the command line run in
this process as a user would run it (exit code, stdout, stderr); a handful of real
subprocesses (cli/test_cli_smoke.py) check the installed entry point."""

import os
import sys
from dataclasses import dataclass

import pytest
from typer.testing import CliRunner

from tracktransition.cli import main
from tracktransition.inputs import load_design
from tracktransition.registry import scoped_registrations
from tracktransition.track.assembly import build_track


@pytest.fixture(scope="session")
def standard_design():
    return load_design("standard")


@pytest.fixture(scope="session")
def standard_system(standard_design):
    return build_track(standard_design)


@pytest.fixture
def registries():
    """What the test registers (a toy law, component, integrator, output) is
    unregistered after it."""
    with scoped_registrations():
        yield


@dataclass
class Result:
    returncode: int
    stdout: str
    stderr: str

    def assert_input_error(self, words: str) -> None:
        """Exit code 2, the words in the message (rich may wrap it), no traceback."""
        assert self.returncode == 2, self.stderr
        assert words in " ".join(self.stderr.split()), self.stderr
        assert "Traceback" not in self.stderr


def run_cli(*args, cwd=None) -> Result:
    """``tracktransition ARGS`` in-process, its streams captured."""
    old = os.getcwd()
    with CliRunner().isolation() as (out, err, _):
        try:
            if cwd is not None:
                os.chdir(cwd)
            main([str(a) for a in args])
            code = 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        finally:
            os.chdir(old)
            sys.stdout.flush()
            sys.stderr.flush()
        return Result(code, out.getvalue().decode(), err.getvalue().decode())


@pytest.fixture
def cli():
    return run_cli
