"""YADE's own unit tests and checks, run on the project's build (plugin included)."""
import os
import subprocess

import pytest

from conftest import YADE_EXECUTABLE


@pytest.mark.parametrize("suite", ["--test", "--check"])
def test_yade_suite_passes_on_the_project_build(suite, tmp_path):
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTEST")}
    r = subprocess.run([str(YADE_EXECUTABLE), suite], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900)
    tail = (r.stdout + r.stderr)[-3000:]
    assert r.returncode == 0, tail
