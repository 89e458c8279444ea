"""Sphinx configuration of the castorlab site.

Build it, offline, from the repository root:

    python -m sphinx -W -b html docs docs/_build/html

Why Sphinx and not MkDocs: the API reference comes from NumPy-style docstrings (numpydoc reads
them as written, with their Parameters/Returns sections and units), the gallery is
sphinx-gallery (each example a plain script that runs at build time and in the tests), and
MyST-parser reads the existing Markdown pages unchanged. The theme is pydata-sphinx-theme, the one
NumPy, SciPy and Matplotlib use. Nothing is loaded from the network: MathJax is vendored in
``_static/mathjax`` (the self-contained SVG build, fonts included) and the theme ships its own
fonts and icons; ``tests/test_docs_site.py`` checks the built pages.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(HERE / "_ext"))

import castorlab  # noqa: E402

project = "castorlab"
author = "castorlab developers"
copyright = "castorlab developers"
release = version = castorlab.__version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "castorlab_docs",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
# "--option" stays two hyphens (no typographic dashes or quotes in a technical reference)
smartquotes = False
exclude_patterns = [
    "_build",
    "README.md",
    "sg_execution_times.rst",
    "auto_examples/*.ipynb",
    "auto_examples/*.py",
    "auto_examples/*.zip",
    "auto_examples/*.json",
    "auto_examples/*.md5",
    "auto_examples/*.codeobj.json",
]
# the spec is a copy of the shared model specification; the older pages link each other as files
suppress_warnings = ["myst.header"]

# ---------------------------------------------------------------- Markdown (MyST)
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# ---------------------------------------------------------------- math, offline
# the self-contained SVG build of MathJax 3 (npm package mathjax 3.2.2, Apache-2.0): one file,
# glyphs inside, no web fonts; the accessibility explorer (which would fetch its speech rules from
# a CDN) is switched off
mathjax_path = "mathjax/tex-svg.js"
mathjax3_config = {
    "options": {"enableMenu": False, "enableAssistiveMml": False},
    "svg": {"fontCache": "global"},
}

# ---------------------------------------------------------------- API reference (numpydoc)
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "none"
autodoc_class_signature = "separated"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set = set()

# ---------------------------------------------------------------- gallery (sphinx-gallery)
os.environ.setdefault("MPLBACKEND", "Agg")
sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples" / "gallery"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r".*\.py$",  # every script runs (and makes its figures)
    "ignore_pattern": r"(__init__|_helpers)\.py$",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,
    "run_stale_examples": True,  # figures always from the current code
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    "show_memory": False,
    "show_signature": False,
    "plot_gallery": "True",
    "min_reported_time": 1e9,
    # its execution-times page would load Bootstrap from a CDN: not written
    "write_computation_times": False,
}

# ---------------------------------------------------------------- HTML
html_theme = "pydata_sphinx_theme"
html_title = f"castorlab {release}"
html_static_path = ["_static"]
html_show_sourcelink = False
html_copy_source = False
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "navbar_end": ["theme-switcher", "navbar-icon-links"],
    "icon_links": [],
    "footer_start": ["copyright"],
    "footer_end": [],
    "secondary_sidebar_items": ["page-toc"],
}
html_context = {"default_mode": "light"}

# pages without subpages get no (empty) section navigation on the left, so their text has the room
html_sidebars = {
    page: []
    for page in (
        "index",
        "getting-started",
        "tutorial",
        "theory",
        "checking",
        "vehicle",
        "shimmy",
        "wedge",
        "cli",
        "data-format",
        "report",
        "limits",
        "changelog",
        "development",
    )
}

# ---------------------------------------------------------------- docstrings as reStructuredText
_LITERAL = re.compile(r"(``.*?``|`[^`]*`)")


def _escape_bars(app, what, name, obj, options, lines):
    """Docstrings write absolute values as ``|x|``, which reStructuredText reads as a substitution:
    escape the bars outside literals (grid-table rows and line blocks stay)."""
    for i, line in enumerate(lines):
        text = line.strip()
        if (
            "|" not in line
            or text.startswith(("+", "| "))
            or (text.startswith("|") and text.endswith("|") and text.count("|") >= 3)
        ):
            continue
        lines[i] = "".join(
            part if _LITERAL.fullmatch(part) else part.replace("|", "\\|") for part in _LITERAL.split(line)
        )


def setup(app):
    app.connect("autodoc-process-docstring", _escape_bars, priority=900)
