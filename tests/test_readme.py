"""The README states the two commands CI runs, and its Python example is an executed one.

Its ``pycon`` block runs as a doctest, with those of ``docs/*.md``, in ``tests/test_docs_numbers.py``
(so every number it prints is the code's); its console block runs in ``tests/cli/test_readme_cli.py``.
"""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_main_job_and_test_commands_are_stated():
    assert "pip install . && castorlab report" in README
    assert 'pip install -e ".[test]" && python -m pytest' in README
    ci = (ROOT / ".ci" / "run").read_text()
    assert 'pip install -e ".[test]" && python -m pytest' in ci


def test_the_readme_is_short_and_shows_one_python_and_one_command_example():
    assert len(README.splitlines()) <= 150
    assert len(re.findall(r"^```pycon$", README, flags=re.M)) == 1
    assert len(re.findall(r"^```console$", README, flags=re.M)) == 1
    assert "```python" not in README  # an unexecuted example could drift


def test_every_page_the_readme_links_exists():
    for target in re.findall(r"\]\(([^)#]+)\)", README):
        if not target.startswith("http"):
            assert (ROOT / target).exists(), target
