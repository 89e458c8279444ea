import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile("ci", max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
# the same 150 examples at every run: a landing does not hang on what Hypothesis happens to try that
# day (the random "ci" profile, the default, keeps exploring and has found bugs; .ci/run uses this one)
settings.register_profile(
    "ci-fixed", max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", max_examples=60, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def pytest_collection_modifyitems(config, items):
    """Group the tests that share a module-scoped fixture, and start the long ones first.

    With pytest-xdist (``-n auto --dist loadgroup``, pyproject.toml) a group runs on one worker: a
    module's expensive fixture (a report, the built documentation site, a solid) is then made once,
    and the site's gallery, which sphinx-gallery writes into ``docs/auto_examples``, is never built by
    two workers at once. The groups (each kept whole, in order) and the tests marked slow go first,
    so that the last minutes of a run are not one worker's alone. Without xdist the marks do nothing.
    """
    for item in items:
        definitions = getattr(getattr(item, "_fixtureinfo", None), "name2fixturedefs", {})
        shares = any(defs and defs[-1].scope == "module" for defs in definitions.values())
        if shares and item.get_closest_marker("xdist_group") is None:
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))
    first = [item for item in items if item.get_closest_marker("xdist_group") or item.get_closest_marker("slow")]
    chosen = set(map(id, first))
    items[:] = first + [item for item in items if id(item) not in chosen]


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
        result = subprocess.run(
            [castorlab_cmd, *args], capture_output=True, text=True, cwd=tmp_path, env=env, timeout=120
        )
        if check is not None:
            assert result.returncode == check, result.stderr
        return result

    return _run


@pytest.fixture
def cli(capsys, tmp_path, monkeypatch):
    """Run ``castorlab.cli.main(argv)`` in-process in ``tmp_path``: (exit status, stdout, stderr)."""
    from castorlab.cli import main

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")

    def _cli(*args, check=None):
        capsys.readouterr()
        try:
            status = main(list(args))
        except SystemExit as exit_:  # argparse
            status = exit_.code
        out, err = capsys.readouterr()
        if check is not None:
            assert status == check, err
        return status, out, err

    return _cli
