"""The package's type check and the lint and format checks, as CI runs them (configured in pyproject.toml).

Each runs the tool in a subprocess from the repository root, so that it reads ``[tool.mypy]`` and
``[tool.ruff]`` there. A missing tool is a failure, not a skip: CI installs them with the test extra,
and a check that silently does not run would let the tree drift.
"""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# what ruff checks and formats: the package, its tests, the benchmarks, the examples, the docs' scripts
RUFF_PATHS = ["src", "tests", "benchmarks", "examples", "docs"]

# one worker runs the three: each tool already uses what it needs of a core, and mypy's cache is shared
pytestmark = pytest.mark.xdist_group("lint")


def _tool(module):
    """The command that runs ``module`` with this interpreter; fail if the tool is not installed."""
    if importlib.util.find_spec(module) is None:
        pytest.fail(f"{module} is not installed in {sys.executable}: install the test extra (pip install -e '.[test]')")
    return [sys.executable, "-m", module]


def _run(command):
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=900)
    output = (result.stdout + result.stderr).strip()
    assert result.returncode == 0, f"{' '.join(command[2:])} exited with {result.returncode}:\n{output}"
    return output


@pytest.mark.slow
def test_the_package_type_checks():
    # the files, the Python version and the per-module settings come from [tool.mypy]
    output = _run(_tool("mypy"))
    assert "Success" in output, output


def test_ruff_finds_nothing():
    _run([*_tool("ruff"), "check", "--no-fix", "--output-format", "concise", *RUFF_PATHS])


def test_the_code_is_formatted():
    _run([*_tool("ruff"), "format", "--check", *RUFF_PATHS])
