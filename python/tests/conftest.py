import os
import shutil
import subprocess

import pytest

SHARED = os.environ.get("ITMNAV_SHARED_DATA", os.path.join(os.path.dirname(__file__), "../../../shared/data"))
CLI = os.environ.get("ITMNAV_CLI", shutil.which("itmnav") or "itmnav")


def shared(relative):
    """A file of ../shared/data, or the test is skipped saying which file is missing."""
    path = os.path.join(SHARED, relative)
    if not os.path.exists(path):
        pytest.skip(f"real data not here: {path}")
    return path


def cli(*args, check=True):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, check=check)


@pytest.fixture(scope="session")
def world(tmp_path_factory):
    """The emulated terrain (MET preset, seed 1), as `itmnav terrain` writes it."""
    out = tmp_path_factory.mktemp("world") / "met"
    cli("terrain", "--out", out)
    return str(out)
