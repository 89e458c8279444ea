"""docs/export.md: its code runs as written, its commands work, and what it names is in the files."""

from __future__ import annotations

import re
from pathlib import Path

import mujoco

DOCS = Path(__file__).resolve().parents[2] / "docs" / "export.md"


def test_the_python_blocks_run_in_order(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    blocks = re.findall(r"```python\n(.*?)```", DOCS.read_text(), flags=re.S)
    assert len(blocks) == 2
    for i, block in enumerate(blocks):
        exec(compile(block, f"export.md block {i + 1}", "exec"), namespace)
    assert (tmp_path / "chair.xml").exists() and (tmp_path / "chair.urdf").exists()
    # from rest the loop's push moved the chair forward, by less than 0.1 m in 0.1 s
    data = namespace["data"]
    assert data.time > 0.099 and 0.0 < data.xpos[namespace["chassis"]][0] < 0.1


def test_the_commands_run(cli, tmp_path):
    for line in re.findall(r"^castorlab export .*$", DOCS.read_text(), flags=re.M):
        command = line.split("#")[0].split(">")[0].split()[1:]
        status, out, err = cli(*command)
        assert status == 0, (line, err)
        if ">" in line:
            assert out.startswith("<?xml") and "<robot" in out


def test_every_name_in_the_names_table_is_in_the_model():
    import castorlab

    text = castorlab.export_mjcf(castorlab.Vehicle.preset("proof-of-concept-3-wheel"))
    model = mujoco.MjModel.from_xml_string(text)
    table = DOCS.read_text().split("## Names", 1)[1].split("\n\n", 2)[1]
    for pattern in re.findall(r"`([a-z-]+)-<(castor|wheel|handle)>`", table):
        prefix, kind = pattern
        example = {"castor": "front", "wheel": "front", "handle": "side-bar"}[kind]
        assert f'"{prefix}-{example}"' in text or f'"{prefix}-{example}"' in castorlab.export_urdf(
            castorlab.Vehicle.preset("proof-of-concept-3-wheel")
        ), prefix
    assert model.body("chassis") and model.geom("floor")
