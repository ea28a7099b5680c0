"""A Ctrl-C in the first seconds of the command line (the imports) gives the usual
message and exit code 130, never a KeyboardInterrupt traceback or an ImportError."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

SRC = str(Path(__file__).resolve().parents[2] / "src")
#: A Ctrl-C the moment the package is imported, as the command line imports it.
HELD = (
    "import os, signal, sys\n"
    "sys.argv[0] = 'tracktransition'\n"
    "import tracktransition\n"
    "os.kill(os.getpid(), signal.SIGINT)\n"
    "from tracktransition.cli import main\n"
    "main(['static', 'benchmark', '--out', sys.argv[1]])\n"
)


def _default_sigint(args: list) -> list:
    """``args`` run with SIGINT at its default disposition: a child of a shell's
    background job inherits it ignored, and Python then keeps it ignored (a terminal's
    process has the default, which Python turns into KeyboardInterrupt)."""
    reset = ("import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
             "os.execv(sys.argv[1], sys.argv[1:])")  # fmt: skip
    return [sys.executable, "-c", reset, *map(str, args)]


def _env():
    return dict(os.environ, PYTHONPATH=SRC + os.pathsep + os.environ.get("PYTHONPATH", ""))


def test_a_ctrl_c_during_the_imports_is_answered_when_the_command_line_starts(tmp_path):
    args = [sys.executable, "-c", HELD, str(tmp_path / "out")]
    r = subprocess.run(_default_sigint(args), check=False, env=_env(), capture_output=True,
                       text=True, timeout=300)  # fmt: skip
    assert r.returncode == 130, r.stderr
    assert "interrupted (Ctrl-C)" in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


def test_a_finished_command_ignores_a_ctrl_c_while_the_process_ends():
    """Pressed as the process ends, a Ctrl-C would land in the interpreter's teardown
    (llvmlite's finalizers: "Exception ignored ... KeyboardInterrupt", or exit -2 after
    a command that finished); the command line ignores it once its command is done."""
    code = ("import signal, sys\n"
            "sys.argv[0] = 'tracktransition'\n"
            "from tracktransition.cli import main\n"
            "try:\n"
            "    main(['version'])\n"
            "except SystemExit:\n"
            "    pass\n"
            "print(signal.getsignal(signal.SIGINT) is signal.SIG_IGN)\n")  # fmt: skip
    r = subprocess.run(_default_sigint([sys.executable, "-c", code]), check=False, env=_env(),
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[-1] == "True", r.stdout


def test_a_python_session_keeps_its_ctrl_c():
    code = ("import signal, tracktransition\n"
            "assert signal.getsignal(signal.SIGINT) is signal.default_int_handler\n")  # fmt: skip
    args = [sys.executable, "-c", code]
    r = subprocess.run(_default_sigint(args), check=False, env=_env(), capture_output=True,
                       text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr


@pytest.mark.slow
@pytest.mark.parametrize("delay", [0.3, 1.0, 2.0])
def test_a_real_ctrl_c_early_in_the_command_is_clean(tmp_path, delay):
    exe = Path(sys.executable).with_name("tracktransition")
    if not exe.exists():
        pytest.skip("the entry point is not installed")
    p = subprocess.Popen(_default_sigint([exe, "static", "benchmark", "--out", tmp_path / "o"]),
                         env=_env(), stderr=subprocess.PIPE, text=True)  # fmt: skip
    time.sleep(delay)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=300)
    assert p.returncode in (0, 130), err
    assert "Traceback" not in err and "ImportError" not in err, err


def test_a_ctrl_c_inside_a_pydantic_serializer_is_an_interruption(cli, tmp_path, monkeypatch):
    # pydantic-core turns a KeyboardInterrupt in a serializer into a
    # PydanticSerializationError (a ValueError): optimise ended in its traceback
    from tracktransition import units

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(units, "format_quantity", interrupted)
    r = cli("static", "benchmark", "--out", tmp_path / "out", "--no-plots")
    assert r.returncode == 130, r.stderr
    assert "interrupted (Ctrl-C)" in r.stderr and "Traceback" not in r.stderr, r.stderr
