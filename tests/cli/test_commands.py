"""``castorlab`` start-up, ``presets`` and ``draw`` through the installed command."""

import subprocess
import sys

from castorlab import Castor


def test_help_is_fast_and_imports_no_numpy():
    code = (
        "import sys, castorlab.cli as cli\n"
        "try:\n    cli.main(['--help'])\nexcept SystemExit:\n    pass\n"
        "print('numpy' in sys.modules, 'matplotlib' in sys.modules, 'scipy' in sys.modules)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip().splitlines()[-1] == "False False False"


def test_help_and_version(run):
    assert "forces" in run("--help", check=0).stdout
    assert run("--version", check=0).stdout.startswith("castorlab ")
    assert "--wheel-radius" in run("forces", "--help", check=0).stdout
    assert run(check=2).stdout.startswith("usage:")


def test_presets_list_and_show_round_trip(run, tmp_path):
    listing = run("presets", check=0).stdout
    assert "reference-treadmill" in listing and "standard-wheelchair" in listing
    shown = run("presets", "show", "reference-treadmill", check=0).stdout
    (tmp_path / "p.toml").write_text(shown)
    assert Castor.from_toml(tmp_path / "p.toml") == Castor.preset("reference-treadmill")
    assert "unknown castor or vehicle preset 'x'" in run("presets", "show", "x", check=2).stderr


def test_draw_png_and_svg(run, tmp_path):
    assert "wrote c.png" in run("draw", "--cant", "0.3", "--swivel", "40deg", "-o", "c.png", check=0).stdout
    assert (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    run("draw", "-o", "c.svg", check=0)
    assert "<svg" in (tmp_path / "c.svg").read_text()[:500]
    assert "written as .png or .svg" in run("draw", "-o", "c.pdf", check=2).stderr
    assert "--swivel: cannot read" in run("draw", "--swivel", "abc", check=2).stderr


def test_python_dash_m_runs_the_command(tmp_path):
    # the module form must behave as the installed script: same output and exit status
    version = subprocess.run(
        [sys.executable, "-m", "castorlab", "--version"], capture_output=True, text=True, cwd=tmp_path
    )
    assert version.returncode == 0 and version.stdout.startswith("castorlab ")
    shown = subprocess.run(
        [sys.executable, "-m", "castorlab", "presets", "show", "reference-treadmill"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert shown.returncode == 0 and "[castor]" in shown.stdout
    wrong = subprocess.run(
        [sys.executable, "-m", "castorlab", "presets", "show", "x"], capture_output=True, text=True, cwd=tmp_path
    )
    assert wrong.returncode == 2 and "unknown castor or vehicle preset 'x'" in wrong.stderr
