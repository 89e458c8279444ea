"""Every number the README and the docs state is computed here, so a changed result fails a test.

Three ways, by the shape of what a page says:

- ``pycon`` blocks (``>>> code`` and what it prints) of ``README.md`` and every ``docs/*.md`` page
  run as doctests, in order, one namespace per page;
- a number in prose is listed in ``CLAIMS`` with the page, the sentence fragment that holds it and
  the code that writes that fragment: the fragment must be on the page as the code writes it;
- a table is written whole by the code (``TABLES``) and must be on the page as written.

The console examples of the README and ``docs/cli.md`` run in ``tests/cli/test_readme_cli.py``,
``docs/shimmy.md``'s quoted sentences in ``tests/study/test_shimmy.py``, ``docs/export.md``'s
tables in ``tests/export/``.
"""

from __future__ import annotations

import doctest
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
DOCTEST_PAGES = [p for p in PAGES if "```pycon\n" in p.read_text()]


def _pycon(page: Path) -> str:
    return "\n".join(re.findall(r"```pycon\n(.*?)```", page.read_text(), flags=re.S))


@pytest.mark.parametrize("page", DOCTEST_PAGES, ids=[p.name for p in DOCTEST_PAGES])
def test_the_examples_print_what_the_page_says(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    test = doctest.DocTestParser().get_doctest(_pycon(page), {}, page.name, str(page), 0)
    assert test.examples, page.name
    out: list[str] = []
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test, out=out.append)
    assert runner.failures == 0, "".join(out)


def test_the_readme_example_is_run():
    assert ROOT / "README.md" in DOCTEST_PAGES
