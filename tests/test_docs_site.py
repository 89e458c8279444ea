"""The documentation site: it builds offline with warnings as errors, its gallery runs, its
tutorial runs as written, and nothing on it is fetched from the network.

- every gallery script under ``examples/gallery/`` runs on its own and draws at least one figure;
- the tutorial's (and getting started's) Python blocks run in order in an empty folder, and what
  they print is the ``# ...`` lines that close each block; its console commands run through the CLI;
- ``python -m sphinx -W -b html docs OUT`` builds (slow: it runs the gallery too), every page and
  gallery figure is there, the CLI page holds every command of the parser, the API pages every
  public module, and no page loads a script, style sheet or font from an http(s) URL;
- the README names the build command; CITATION.cff cites the software and the paper.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import runpy
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
GALLERY = ROOT / "examples" / "gallery"
EXAMPLES = sorted(GALLERY.glob("plot_*.py"))
BUILD_COMMAND = "python -m sphinx -W -b html docs docs/_build/html"


# ---------------------------------------------------------------------- the gallery
def test_the_gallery_has_the_examples_the_issue_asks_for():
    names = {p.stem for p in EXAMPLES}
    for topic in (
        "reference_castor",
        "proof_of_concept_chair",
        "four_wheel_conversion",
        "trolley_and_rollator",
        "robot_castor_flip",
        "rig_dataset",
    ):
        assert any(topic in n for n in names), topic
    assert (GALLERY / "GALLERY_HEADER.rst").exists()


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_gallery_example_runs_and_draws(script, tmp_path, monkeypatch):
    plt = pytest.importorskip("matplotlib.pyplot")
    plt.switch_backend("Agg")
    plt.close("all")
    monkeypatch.chdir(tmp_path)  # a script must not depend on where it is run from
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        runpy.run_path(str(script), run_name="__main__")
    try:
        assert plt.get_fignums(), f"{script.name} drew no figure"
        for number in plt.get_fignums():
            figure = plt.figure(number)
            assert any(ax.has_data() for ax in figure.axes), f"{script.name}: figure {number} is empty"
    finally:
        plt.close("all")
    assert list(tmp_path.iterdir()) == [], f"{script.name} wrote files into the working folder"
    # the opening docstring is the example's title in the gallery: a title line underlined with '='
    doc = script.read_text().split('"""')[1]
    lines = [line for line in doc.strip().splitlines()]
    assert len(lines) > 2 and set(lines[1]) == {"="} and len(lines[1]) >= len(lines[0]), script.name


# ---------------------------------------------------------------------- the tutorial
def _blocks(page: Path, language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", page.read_text(), flags=re.S)


def _expected_output(block: str) -> str:
    """What a block prints: the ``# ...`` lines right after a line with ``print(``, in order."""
    expected, after_print = [], False
    for line in block.splitlines():
        if after_print and line.startswith("# "):
            expected.append(line[2:])
        else:
            after_print = "print(" in line or (after_print and "print(" in line)
    return "\n".join(expected)


def _run_page(page: Path, tmp_path, monkeypatch) -> dict:
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    blocks = _blocks(page, "python")
    assert blocks, page.name
    for i, block in enumerate(blocks):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(block, f"{page.name} block {i + 1}", "exec"), namespace)
        expected = _expected_output(block)
        assert out.getvalue().rstrip("\n") == expected, f"{page.name} block {i + 1} prints otherwise"
    return namespace


def test_tutorial_code_runs_as_written(tmp_path, monkeypatch):
    namespace = _run_page(DOCS / "tutorial.md", tmp_path, monkeypatch)
    assert (tmp_path / "my-chair.toml").exists()
    # the design is the one the tutorial states, and it zeroes the free moment it claims to
    from castorlab import steady_state

    assert float(steady_state(namespace["canted"], handle="side-bar").free_moment) == pytest.approx(0.0, abs=1e-9)
    assert len(re.findall(r"^\| \d \|", (DOCS / "tutorial.md").read_text(), flags=re.M)) == 6  # six numbers


def test_getting_started_code_runs_as_written(tmp_path, monkeypatch):
    _run_page(DOCS / "getting-started.md", tmp_path, monkeypatch)


@pytest.mark.slow
def test_tutorial_commands_run(tmp_path, monkeypatch):
    from castorlab.cli import main

    _run_page(DOCS / "tutorial.md", tmp_path, monkeypatch)
    commands = [
        line[2:]
        for block in _blocks(DOCS / "tutorial.md", "console")
        for line in block.splitlines()
        if line.startswith("$ ")
    ]
    assert any("wedge" in c for c in commands) and any("design" in c for c in commands)
    for command in commands:
        argv = shlex.split(command)
        assert argv[0] == "castorlab"
        if argv[1] == "wedge":
            pytest.importorskip("build123d")
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(argv[1:]) in (0, None), command
    assert (tmp_path / "wedge.stl").stat().st_size > 0


# ---------------------------------------------------------------------- the site
@pytest.fixture(scope="module")
def site(tmp_path_factory):
    pytest.importorskip("sphinx")
    out = tmp_path_factory.mktemp("site")
    env = {
        **os.environ,
        "MPLBACKEND": "Agg",
        "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), *filter(None, [os.environ.get("PYTHONPATH")])]),
    }
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "sphinx",
            "-W",
            "--keep-going",
            "-q",
            "-b",
            "html",
            str(DOCS),
            str(out / "html"),
            "-d",
            str(out / "doctrees"),
        ],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=540,
    )
    assert result.returncode == 0, f"the site does not build:\n{result.stderr[-6000:]}"
    return out / "html"


PAGES = [
    "index",
    "getting-started",
    "tutorial",
    "theory",
    "data-format",
    "cli",
    "api/index",
    "api/castor",
    "api/vehicle",
    "api/trials",
    "api/report",
    "api/cad",
    "api/core",
    "checking",
    "changelog",
    "development",
    "vehicle",
    "startup",
    "shimmy",
    "wedge",
    "report",
    "limits",
    "auto_examples/index",
]


@pytest.mark.slow
def test_every_page_is_built(site):
    for page in PAGES:
        assert (site / f"{page}.html").exists(), page
    for script in EXAMPLES:
        assert (site / "auto_examples" / f"{script.stem}.html").exists(), script.name
        figures = list((site / "_images").glob(f"sphx_glr_{script.stem}_0*.png"))
        assert figures, f"{script.name}: no figure on the site"


@pytest.mark.slow
def test_nothing_is_fetched_from_the_network(site):
    """No script, style sheet, font or image from an http(s) URL; math by the vendored MathJax."""
    remote = re.compile(
        r"""<(?:script|img|iframe|source)\b[^>]*\bsrc\s*=\s*["']?(?:https?:)?//|"""
        r"""<link\b[^>]*\bhref\s*=\s*["']?(?:https?:)?//""",
        re.I,
    )
    for page in site.rglob("*.html"):
        text = page.read_text(errors="replace")
        for match in remote.finditer(text):
            tag = text[match.start() : text.find(">", match.start()) + 1]
            # a plain hyperlink in <link rel="canonical"> would be fine; none of these is allowed
            assert re.search(r'rel="(canonical|alternate)"', tag), f"{page.relative_to(site)} loads {tag}"
    css_remote = re.compile(r"""(?:url\(\s*["']?|@import\s+["']?)(?:https?:)?//""", re.I)
    for sheet in site.rglob("*.css"):
        assert not css_remote.search(sheet.read_text(errors="replace")), f"{sheet.relative_to(site)} loads a URL"
    theory = (site / "theory.html").read_text()
    assert re.search(r'<script[^>]*src="_static/mathjax/tex-svg\.js', theory), "MathJax is not the vendored one"
    assert (site / "_static" / "mathjax" / "tex-svg.js").stat().st_size > 1_000_000
    assert "\\varphi_x" in theory or "varphi" in theory  # the equations are there, as TeX for MathJax


@pytest.mark.slow
def test_cli_reference_is_the_parser(site):
    from castorlab.cli import COMMANDS, build_parser

    page = (site / "cli.html").read_text()
    for name in COMMANDS:
        assert f'id="cli-{name}"' in page, name
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    for name, command in sub.choices.items():
        for action in command._actions:
            for option in action.option_strings:
                assert option in page, f"castorlab {name} {option} is not on the CLI page"


@pytest.mark.slow
def test_api_reference_documents_every_public_module(site):
    import importlib
    import pkgutil

    import castorlab

    text = "".join(p.read_text() for p in (site / "api").glob("*.html"))
    for module in pkgutil.walk_packages(castorlab.__path__, "castorlab."):
        name = module.name
        if any(part.startswith("_") for part in name.split(".")) or name.startswith("castorlab.cli."):
            continue
        assert f'id="module-{name}"' in text, f"{name} is not in the API reference"
        for public in getattr(importlib.import_module(name), "__all__", []):
            obj = getattr(importlib.import_module(name), public)
            if getattr(obj, "__module__", name) == name and callable(obj):
                assert f'id="{name}.{public}"' in text, f"{name}.{public} is not in the API reference"


# ---------------------------------------------------------------------- the rest
def test_readme_names_the_build_command_and_the_docs_extra():
    readme = (ROOT / "README.md").read_text()
    assert BUILD_COMMAND in readme
    pyproject = (ROOT / "pyproject.toml").read_text()
    docs_extra = re.search(r"^docs = \[(.*?)\]", pyproject, flags=re.M | re.S).group(1)
    test_extra = re.search(r"^test = \[(.*?)\]", pyproject, flags=re.M | re.S).group(1)
    for package in ("sphinx", "myst-parser", "numpydoc", "sphinx-gallery", "pydata-sphinx-theme"):
        assert f'"{package}' in docs_extra, package
        assert f'"{package}' in test_extra, f"{package} must be in the test extra so that CI builds the site"


def test_citation_cites_the_software_and_the_paper():
    text = (ROOT / "CITATION.cff").read_text()
    assert text.startswith("cff-version: 1.2.0")
    assert re.search(r"^title: .*castorlab", text, flags=re.M)
    assert text.count("type: software") == 1 and re.search(r"^  - type: article", text, flags=re.M)
    assert 'doi: "10.1371/journal.pone.0307759"' in text and "slanted castor wheel" in text
    assert re.search(r"^version: \"?0\.1\.0", text, flags=re.M)
    import castorlab

    assert castorlab.__version__ in text


def test_development_page_says_how_to_add_an_example():
    page = (DOCS / "development.md").read_text()
    assert "examples/gallery/" in page and "plot_" in page and BUILD_COMMAND in page
