"""Fixtures of the sbrm module's tests: the module from the build tree (PYTHONPATH, set by ctest),
the sbrm program (SBRM_EXE) and the source tree's data."""
import os
import subprocess
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def data():
    return SOURCE / "data"


@pytest.fixture(scope="session")
def sbrm_exe():
    exe = os.environ.get("SBRM_EXE")
    if not exe or not Path(exe).exists():
        pytest.fail("SBRM_EXE must name the sbrm program (ctest sets it)")
    return exe


@pytest.fixture(scope="session")
def run_cli(sbrm_exe):
    def run(*args, expect=0):
        p = subprocess.run([sbrm_exe, *map(str, args)], capture_output=True, text=True)
        assert p.returncode == expect, f"sbrm {args}: exit {p.returncode}\n{p.stdout}\n{p.stderr}"
        return p

    return run
