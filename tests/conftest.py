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


@pytest.fixture(params=["flat", "yade"])
def each_engine(request, monkeypatch):
    """Run a test on each set of engines (scene.ENGINES): CohPowderEngine2D and the plugin's engines on YADE's
    containers, as the scenes it builds take scene.DEFAULT_ENGINE; mark a module with
    `pytestmark = pytest.mark.usefixtures("each_engine")`."""
    import scene

    monkeypatch.setattr(scene, "DEFAULT_ENGINE", request.param)
    return request.param


@pytest.fixture
def yade_engines(monkeypatch):
    """Scenes built without naming an engine get the plugin's engines on YADE's containers (the modules that test those
    engines against YADE's stock ones: `pytestmark = pytest.mark.usefixtures("yade_engines")`)."""
    import scene

    monkeypatch.setattr(scene, "DEFAULT_ENGINE", "yade")


@pytest.fixture(autouse=True)
def fresh_scene():
    O.reset()
    yield
    O.reset()
