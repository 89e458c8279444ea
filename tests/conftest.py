import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from hypothesis import HealthCheck, settings

settings.register_profile("ci", max_examples=150, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=60, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def _command():
    # the installed console script next to this interpreter, else on PATH
    candidate = Path(sys.executable).with_name("castorlab")
    return str(candidate) if candidate.exists() else shutil.which("castorlab")


@pytest.fixture(scope="session")
def castorlab_cmd():
    command = _command()
    if command is None:
        pytest.fail("the castorlab command is not installed (pip install -e '.[test]')")
    return command


@pytest.fixture
def run(castorlab_cmd, tmp_path):
    def _run(*args, check=None):
        env = dict(os.environ, MPLBACKEND="Agg")
        result = subprocess.run([castorlab_cmd, *args], capture_output=True, text=True, cwd=tmp_path,
                                env=env, timeout=120)
        if check is not None:
            assert result.returncode == check, result.stderr
        return result
    return _run
