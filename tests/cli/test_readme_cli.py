"""The command-line examples of the README and the CLI page print what the commands print (stdout,
line by line), so a changed result fails here instead of leaving a stale page."""

import re
import shlex
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", ROOT / "docs" / "cli.md"]
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


def examples():
    """(command, expected stdout lines) of every console block command that shows its output."""
    found = []
    blocks = [b for page in PAGES for b in re.findall(r"```console\n(.*?)```", page.read_text(), flags=re.S)]
    for block in blocks:
        command, lines = None, []
        for line in block.splitlines():
            if line.startswith("$ "):
                if command is not None and lines:
                    found.append((command, lines))
                command, lines = line[2:], []
            else:
                lines.append(line)
        if command is not None and lines:
            found.append((command, lines))
    return found


def same(expected: str, got: str) -> bool:
    """Equal lines, numbers to 4 significant digits (a simulation may differ in its last digits)."""
    a, b = expected.split(), got.split()
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        if _NUMBER.match(x) and _NUMBER.match(y):
            if abs(float(x) - float(y)) > 1e-4 * max(abs(float(x)), abs(float(y))) + 1e-12:
                return False
        elif x != y:
            return False
    return True


def test_the_pages_show_the_design_forces_and_simulate_examples():
    commands = [command.split()[1] for command, _lines in examples()]
    assert {"design", "forces", "simulate"} <= set(commands)


@pytest.mark.parametrize("command, lines", examples(), ids=[c.split(" --")[0] for c, _ in examples()])
def test_readme_example_prints_what_the_command_prints(run, command, lines):
    argv = shlex.split(command)
    assert argv[0] == "castorlab" and not {">", "|", "<"} & set(argv)
    out = run(*argv[1:], check=0).stdout.splitlines()
    assert len(out) == len(lines), "\n".join(out)
    for expected, got in zip(lines, out):
        assert same(expected, got), f"page: {expected!r}\ncommand: {got!r}"
