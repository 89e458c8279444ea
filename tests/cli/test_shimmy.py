"""``castorlab shimmy`` through the installed command."""

import csv
import io

from castorlab import Castor
from castorlab.castor.shimmy import towed_castor_stability
from castorlab.castor.tire import Tire

from .helpers import csv_rows, csv_units  # noqa: F401


def test_table_matches_the_api_and_says_the_verdict(run):
    out = run("shimmy", "--preset", "reference-treadmill-vertical", "--relaxation-length", "80mm",
              "--swivel-damping", "0.02", "--speeds", "1,2", "--format", "csv", check=0).stdout
    rows = csv_rows(out)
    api = towed_castor_stability(Castor.preset("reference-treadmill-vertical"), [1.0, 2.0], normal_force=60.0,
                                 tire=Tire.preset("solid-castor").replace(relaxation_length=0.08),
                                 swivel_inertia=0.0025, swivel_damping=0.02, rolling_resistance=0.025)
    assert [float(r["max_real_part"]) for r in rows] == api.max_real.tolist()
    assert [r["stable"] for r in rows] == ["yes" if s else "NO" for s in api.stable] == ["yes", "NO"]
    table = run("shimmy", "--preset", "reference-treadmill-vertical", "--relaxation-length", "80mm",
                "--swivel-damping", "0.02", "--speeds", "1,2", check=0).stdout
    assert "# verdict: shimmies from 2 m/s" in table and "# required_damping: 0.04" in table


def test_chart_and_run_pictures(run, tmp_path):
    out = run("shimmy", "--relaxation-length", "60mm", "--speeds", "1:2:1", "--chart", str(tmp_path / "c.png"),
              "--trails", "20:80:20mm", "--run", str(tmp_path / "r.svg"), check=0).stdout
    assert (tmp_path / "c.png").stat().st_size > 10_000 and (tmp_path / "r.svg").stat().st_size > 10_000
    assert "wrote" in out


def test_bad_input_is_one_line(run):
    for args, message in ((("--swivel-damping=-1",), "--swivel-damping=-1 is not allowed; must be a finite damping"),
                          (("--tire", "soft"), "unknown tire preset 'soft'"),
                          (("--relaxation-length", "0"), "--relaxation-length 0: must be > 0"),
                          (("--chart", "c.pdf"), "--chart = 'c.pdf': the picture is written as .png or .svg")):
        result = run("shimmy", *args, check=2)
        assert message in result.stderr and len(result.stderr.strip().splitlines()) == 1
