"""The README's Python examples run as written, and its printed figures are the real ones."""

import re
from pathlib import Path

import numpy as np

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()


def test_python_blocks_run():
    blocks = re.findall(r"```python\n(.*?)```", README, flags=re.S)
    assert len(blocks) >= 2
    namespace = {}
    for block in blocks:
        exec(compile(block, "README.md", "exec"), namespace)
    # spot checks of the values the README shows in its comments
    assert f"{float(namespace['loads'].lateral_force[0]):.3f}" == "5.734"
    assert np.round(namespace["d"].max_difference, 5).tolist() == [0.00455, 0.00887]
    assert f"{float(namespace['design'].cant):.4f}" == "0.0898"
    chair, steady_state, Maneuver = namespace["chair"], namespace["steady_state"], namespace["Maneuver"]
    assert f"{float(steady_state(chair, Maneuver(speed=0.0)).normal_force[2]):.1f}" == "48.9"
    assert f"{float(steady_state(chair).normal_force[2]):.1f}" == "58.3"


def test_main_job_and_test_commands_are_stated():
    assert "pip install . && castorlab report" in README
    assert 'pip install -e ".[test]" && python -m pytest' in README
    ci = (Path(__file__).resolve().parents[1] / ".ci" / "run").read_text()
    assert 'pip install -e ".[test]" && python -m pytest' in ci
