"""``castorlab design --startup``: the start-up-aware design from the command line."""

from __future__ import annotations

import json

import pytest


@pytest.mark.slow
def test_design_startup_json(cli):
    status, out, err = cli("design", "--startup", "--format", "json")
    assert status == 0, err
    data = json.loads(out)
    meta = data["meta"]
    assert "move the rest position from -90 deg to" in meta["answer"]
    assert meta["binding"] == "max_height_change"
    assert "simulated start-ups" in meta["design_time"]
    # the straight free moment is designed to zero: its 1e-15 N m of rounding shows as 0, as in design
    assert meta["straight_free_moment"] == "0 N m"
    states = data["states"]
    assert states[0]["case"] == "straight" and states[0]["designed"] == 0.0 and states[0]["cant_only"] == 0.0
    swing = states[-1]
    assert swing["quantity"] == "heading_excursion" and swing["unit"] == "rad"
    assert swing["designed"] < 0.6 * swing["cant_only"]
    assert "done in" in err


def test_design_startup_errors(cli, tmp_path):
    status, _out, err = cli("design", "--startup", "--rake")
    assert status == 2 and "--rake does not go with --startup" in err
    # 'all' (the default) is castor 0 of a one-castor chair; a four-wheel chair needs an index
    status, _out, err = cli("design", "--startup", "--vehicle", "conventional-4-wheel")
    assert status == 2 and "designs one castor" in err and "--castor 0 to 1" in err
    status, _out, err = cli("design", "--startup", "--max-height-change", "4mm")
    assert status == 2 and "no design within the bounds keeps the limits" in err
    status, _out, err = cli("design", "--startup", "--variables", "cant")
    assert status == 2 and "variables" in err
    (tmp_path / "p.toml").write_text("[[startup]]\nmetric = 'swing'\n")
    status, _out, err = cli("design", "--startup", "--profile", "p.toml")
    assert status == 2 and "metric = 'swing'" in err
    status, _out, err = cli("design", "--profile", "p.toml")
    assert status == 2 and "belong to a start-up profile" in err
