"""pytest set-up: import the project's YADE build (with the CohPowder plugin) in-process.

YADE holds one scene per process; each test starts from O.reset().  The build is
found under .yade/install of this clone (custom-law-cpp/build-yade.sh), or
wherever COHPOWDER_YADE_PREFIX points.
"""
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PREFIX = Path(os.environ.get("COHPOWDER_YADE_PREFIX", ROOT / ".yade" / "install"))
_py = sorted(PREFIX.glob("lib/*/yade/py"))
if not _py:
    raise RuntimeError(f"no YADE build under {PREFIX}: run `make yade` first")
sys.path[:0] = [str(_py[0]), str(ROOT / "yade-scripts"), str(ROOT / "tests"), str(ROOT / "analysis")]

# one OpenMP thread, as `yade -j1` (the study's default): deterministic, and two threads
# are slower at these sizes (they spin while another process holds the second core)
os.environ["OMP_NUM_THREADS"] = "1"

import yade  # noqa: E402  (the import starts YADE's Omega)
from yade import O  # noqa: E402

YADE_EXECUTABLE = PREFIX / "bin" / "yade"


@pytest.fixture(autouse=True)
def fresh_scene():
    O.reset()
    yield
    O.reset()
