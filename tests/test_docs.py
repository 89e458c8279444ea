"""Docstrings: every module's ``__all__`` documented the NumPy way, with units; doctests pass.

For every module under ``castorlab`` (subpackages and CLI helpers included) and every name in its
``__all__`` defined there:

- a function or method needs a docstring; a ``Parameters`` section naming each argument when it
  takes any, and a ``Returns`` (or ``Yields``) section when it returns something;
- a class needs a docstring with ``Parameters`` or ``Attributes``; a dataclass lists every field
  there; its public methods follow the function rules, its properties need a docstring;
- each float or array entry of those sections says its unit (``float, m``, ``ndarray, N m``) or
  that it has none (a coefficient, a fraction, a count, ...);
- a constant needs a ``#:`` comment above its assignment.

The vehicle modules are being rewritten on the branch ``vehicle``; their objects with missing
sections are listed here as expected failures (they pass once they are documented).
"""

from __future__ import annotations

import ast
import dataclasses
import doctest
import importlib
import inspect
import pkgutil
import re
import textwrap

import pytest

import castorlab

MODULES = sorted(m.name for m in pkgutil.walk_packages(castorlab.__path__, "castorlab."))

#: unit symbols that may close an entry's type line or open its description
UNITS = (
    "rad",
    "deg",
    "m",
    "mm",
    "N",
    "N m",
    "m/s",
    "s",
    "Hz",
    "1/s",
    "kg",
    "kg m^2",
    "rad/s",
    "m/s^2",
    "N s/m",
    "N m/rad",
    "N m s/rad",
    "1/rad",
    "1/m",
    "W",
    "1",
    "SI",
    "m^2",
    "m^3",
    "N/m",
    "J",
)
#: words that say an entry has no unit (or speak of its unit)
UNITLESS = re.compile(
    r"\b(dimensionless|coefficients?|fractions?|shares?|ratios?|counts?|number of|index|statistic|"
    r"p-value|bool|units?|rotation)\b"
)
_NUMERIC = re.compile(r"\b(float|array_like|ndarray)\b")
_UNIT = re.compile(
    r"(?:^|[\s,(\[])(" + "|".join(re.escape(u) for u in sorted(UNITS, key=len, reverse=True)) + r")(?=$|[\s,.;:)\]])"
)


def sections(doc: str) -> dict[str, list[str]]:
    """NumPy-doc sections of a docstring: header -> its lines."""
    lines = doc.splitlines()
    found, current = {}, None
    for i, line in enumerate(lines):
        if i + 1 < len(lines) and re.fullmatch(r"-{3,}", lines[i + 1].strip()) and line.strip():
            current = line.strip()
            found[current] = []
        elif current is not None and not re.fullmatch(r"-{3,}", line.strip()):
            found[current].append(line)
    return found


def entries(lines: list[str]) -> list[tuple[list[str], str, str]]:
    """Entries of a Parameters/Returns/Attributes section: (names, type text, description)."""
    out = []
    for line in lines:
        if line and not line[0].isspace():
            head, _, kind = line.partition(" : ")
            names = [n.strip() for n in head.split(",")]
            out.append((names, kind if " : " in line else line, ""))  # a Returns entry may be a bare type
        elif out and line.strip():
            names, kind, description = out[-1]
            out[-1] = (names, kind, f"{description} {line.strip()}".strip())
    return out


def _unit_problems(owner: str, section: str, lines: list[str]) -> list[str]:
    problems = []
    for names, kind, description in entries(lines):
        if not _NUMERIC.search(kind) or re.search(r"(ndarray|array_like|tuple|list) of (bool|str)", kind):
            continue
        text = f"{kind} {description}".lower()
        if _UNIT.search(kind) or _UNIT.search(description) or UNITLESS.search(text):
            continue
        label = ", ".join(names)
        problems.append(f"{owner}: {section} entry {label!r} ({kind.strip()}) has no unit")
    return problems


def _returns_something(function) -> bool:
    annotation = inspect.signature(function).return_annotation
    if annotation in (None, "None"):
        return False
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(function)))
    except (OSError, TypeError, SyntaxError):
        return True
    body = tree.body[0]

    def walk(node):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
                continue
            if isinstance(child, (ast.Yield, ast.YieldFrom)):
                return True
            if (
                isinstance(child, ast.Return)
                and child.value is not None
                and not (isinstance(child.value, ast.Constant) and child.value.value is None)
            ):
                return True
            if walk(child):
                return True
        return False

    return walk(body)


def function_problems(name: str, function, skip=("self", "cls")) -> list[str]:
    doc = inspect.getdoc(function)
    if not doc:
        return [f"{name}: no docstring"]
    problems = []
    found = sections(doc)
    params = [p for p in inspect.signature(function).parameters.values() if p.name not in skip]
    if params:
        if "Parameters" not in found:
            problems.append(f"{name}: no Parameters section (takes {', '.join(p.name for p in params)})")
        else:
            listed = {n.lstrip("*") for names, _k, _d in entries(found["Parameters"]) for n in names}
            for p in params:
                if p.name not in listed:
                    problems.append(f"{name}: parameter {p.name!r} not in Parameters")
            problems += _unit_problems(name, "Parameters", found["Parameters"])
    if _returns_something(function):
        if "Returns" not in found and "Yields" not in found:
            problems.append(f"{name}: no Returns section")
        else:
            problems += _unit_problems(name, "Returns", found.get("Returns", found.get("Yields", [])))
    return problems


def class_problems(name: str, cls) -> list[str]:
    doc = inspect.getdoc(cls)
    if not doc or cls.__doc__ is None:
        return [f"{name}: no docstring"]
    found = sections(doc)
    own_init = "__init__" in vars(cls) and not dataclasses.is_dataclass(cls)
    if issubclass(cls, Exception) and not own_init:
        return []  # raised with a message only; the docstring says when
    if "Parameters" not in found and "Attributes" not in found:
        return [f"{name}: no Parameters or Attributes section"]
    # a field may be documented by the class that introduces it
    listed = {
        n
        for klass in cls.__mro__
        if klass.__doc__
        for s in ("Parameters", "Attributes")
        for names, _k, _d in entries(sections(inspect.cleandoc(klass.__doc__)).get(s, []))
        for n in names
    }
    problems = []
    if dataclasses.is_dataclass(cls):
        for field in dataclasses.fields(cls):
            if field.name not in listed:
                problems.append(f"{name}: field {field.name!r} not in Parameters or Attributes")
    if own_init:
        for p in list(inspect.signature(cls.__init__).parameters)[1:]:
            if p.lstrip("*") not in {n.lstrip("*") for n in listed}:
                problems.append(f"{name}: __init__ parameter {p!r} not in Parameters")
    for s in ("Parameters", "Attributes"):
        problems += _unit_problems(name, s, found.get(s, []))
    fields = {f.name for f in dataclasses.fields(cls)} if dataclasses.is_dataclass(cls) else set()
    for attribute, value in vars(cls).items():
        if attribute.startswith("_") or attribute in fields:
            continue
        if isinstance(value, property) or type(value).__name__ == "cached_property":
            getter = value.fget if isinstance(value, property) else value.func
            if not inspect.getdoc(getter):
                problems.append(f"{name}.{attribute}: property without a docstring")
        elif isinstance(value, (classmethod, staticmethod)):
            problems += function_problems(f"{name}.{attribute}", value.__func__)
        elif inspect.isfunction(value):
            problems += function_problems(f"{name}.{attribute}", value)
    return problems


def _constant_comments(module) -> set[str]:
    """Names assigned at module level right below a ``#:`` comment (or with one on the same line)."""
    source = inspect.getsource(module).splitlines()
    documented = set()
    for node in ast.parse("\n".join(source)).body:
        targets = (
            node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) else []
        )
        line = node.lineno - 1
        above = source[line - 1].strip() if line > 0 else ""
        if above.startswith("#:") or "#:" in source[line]:
            documented.update(t.id for t in targets if isinstance(t, ast.Name))
    return documented


def object_problems(module_name: str, name: str) -> list[str]:
    module = importlib.import_module(module_name)
    obj = getattr(module, name)
    label = f"{module_name}.{name}"
    if inspect.isclass(obj):
        return class_problems(label, obj)
    if inspect.isfunction(obj):
        return function_problems(label, obj)
    if callable(obj) and not isinstance(obj, type):
        return []  # e.g. a functools.partial; documented where it is built
    if name not in _constant_comments(module):
        return [f"{label}: constant without a '#:' comment above it"]
    return []


def _defined_here(module, name) -> bool:
    obj = getattr(module, name)
    home = getattr(obj, "__module__", None)
    return home is None or home == module.__name__ or not (inspect.isclass(obj) or inspect.isfunction(obj))


def public_names():
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        for name in getattr(module, "__all__", ()):
            if _defined_here(module, name):
                yield pytest.param(module_name, name, id=f"{module_name}.{name}")


def _public_definitions(module) -> list[str]:
    """Public functions and classes defined in ``module`` itself."""
    return [
        n
        for n, v in vars(module).items()
        if not n.startswith("_") and (inspect.isfunction(v) or inspect.isclass(v)) and v.__module__ == module.__name__
    ]


@pytest.mark.parametrize("module_name", MODULES)
def test_every_module_has_a_docstring_and_lists_its_public_names(module_name):
    module = importlib.import_module(module_name)
    assert inspect.getdoc(module), f"{module_name} has no docstring"
    defined = _public_definitions(module)
    if defined:
        assert isinstance(getattr(module, "__all__", None), list), f"{module_name} defines {defined} but no __all__"
    for name in getattr(module, "__all__", ()):
        assert hasattr(module, name), f"{module_name}.__all__ names {name!r}, which is not there"
    # a public function outside __all__ would escape the check below: list it, or make it private
    missing = [n for n in defined if n not in getattr(module, "__all__", ())]
    assert not missing, f"{module_name}: public but not in __all__: {missing}"


@pytest.mark.parametrize("module_name, name", list(public_names()))
def test_public_object_is_documented(module_name, name):
    problems = object_problems(module_name, name)
    assert not problems, "\n".join(problems)


def test_top_level_names_are_documented_where_they_live():
    # castorlab's lazy names point at objects that the walk above checks in their own modules
    for name in castorlab.__all__:
        home = castorlab._EXPORTS[name]
        assert name in importlib.import_module(f"castorlab.{home}").__all__, f"{name} not in {home}.__all__"


# ---------------------------------------------------------------------- the checker itself
def _sample(a, b=1.0, *, c=None):
    """Sample.

    Parameters
    ----------
    a : float, m
        Length.
    b : float
        A plain number.

    Returns
    -------
    float
        The sum.
    """
    return a + b


def test_the_checker_finds_what_is_missing():
    problems = function_problems("sample", _sample)
    assert problems == [
        "sample: parameter 'c' not in Parameters",
        "sample: Parameters entry 'b' (float) has no unit",
        "sample: Returns entry 'float' (float) has no unit",
    ]

    def quiet(x):
        """Nothing else."""
        if x:
            return
        print(x)

    assert function_problems("quiet", quiet) == ["quiet: no Parameters section (takes x)"]

    @dataclasses.dataclass
    class Result:
        """A result.

        Attributes
        ----------
        force : ndarray, N
            A force.
        """

        force: float
        moment: float

        def total(self):
            return self.force

    assert class_problems("Result", Result) == [
        "Result: field 'moment' not in Parameters or Attributes",
        "Result.total: no docstring",
    ]


@pytest.mark.parametrize("module", MODULES)
def test_doctests(module):
    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0


def test_limits_page_states_every_limit_with_its_value():
    """docs/limits.md names each limit of castorlab.constants with the value the code uses."""
    from pathlib import Path

    from castorlab import constants

    page = (Path(__file__).resolve().parents[1] / "docs" / "limits.md").read_text()
    rows = {}
    for line in page.splitlines():
        for name in constants.__all__:
            if line.startswith("|") and f"`{name}`" in line:
                rows[name] = line
    for name in constants.__all__:
        if name == "GRAVITY":
            continue
        assert name in rows, f"{name} is not in docs/limits.md"
        value = getattr(constants, name)
        if name == "MEASURED_LIMITS":
            for kind, limit in value.items():
                assert f"{limit:.0e}".replace("e+0", "e") in rows[name], kind
        elif name == "SIMULATION_METHODS":
            assert all(method in rows[name] for method in value)
        else:
            assert f"`{value!r}`" in rows[name], (name, value)
    assert "(docs/limits.md)" in (Path(__file__).resolve().parents[1] / "README.md").read_text()


def test_no_issue_numbers_in_the_code_the_docs_or_the_tests():
    """Work history (issue numbers, rounds of work) belongs in the changelog and the commit messages."""
    import re
    import subprocess
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    listed = subprocess.run(
        ["git", "-C", str(root), "ls-files", "src", "tests", "docs", "benchmarks", "examples", "tools", "README.md"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    pattern = re.compile(r"\b[Ii]ssues? #?\d+|\(#\d+\)|\b[Rr]ound \d\b")
    found = []
    for name in listed:
        if not name.endswith((".py", ".md")) or name == "docs/changelog.md" or "/_static/" in name:
            continue
        for number, line in enumerate((root / name).read_text(encoding="utf-8").splitlines(), 1):
            if pattern.search(line) and "pattern = re.compile" not in line:
                found.append(f"{name}:{number}: {line.strip()[:80]}")
    assert not found, "\n".join(found)
