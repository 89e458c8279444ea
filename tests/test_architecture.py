"""The import graph of the package, read with ``ast`` (nothing is imported or executed).

Rules of the layering ("one house with rooms"):

(a) no module-level import cycle (imports inside functions are lazy and may close a loop);
(b) no module imports a private (``_name``) module or name that belongs to another subpackage
    (the top-level private modules ``castorlab._toml`` and ``castorlab._results`` are shared
    internals of the whole package);
(c) dependencies point one way, castor <- vehicle <- trials <- report <- cli, module-level or
    lazy: the core never imports the report, the CLI, the trials, the study or Matplotlib; the trials
    never import the report or the CLI; the study (the request layer and the design answer, which
    every front end renders) imports only the core, and the report, the CLI and the app import it. Optional heavy dependencies (Matplotlib, pyarrow) are imported
    only inside the functions that need them;
(d) every module stays under :data:`MAX_MODULE_LINES` lines, but for any listed in
    :data:`LONG_MODULES`, each with the reason it is not split yet (none is, today);
(e) every subpackage's docstring names each of its public modules: it says what the room owns.

The checker is a function of a source tree, so the tests below run it on the real package, on a
copy of it with one bad import added, and on small synthetic trees with known faults.
"""

from __future__ import annotations

import ast
import shutil
import textwrap
from dataclasses import dataclass
from pathlib import Path

import pytest

PACKAGE = "castorlab"
SOURCE = Path(__file__).resolve().parents[1] / "src" / PACKAGE

#: group -> groups it may import (module-level or lazily); "base" is the top-level modules
#: (errors, units, constants, validation, _toml, _results and the lazy ``castorlab`` namespace)
ALLOWED = {
    "base": {"base"},
    "castor": {"base", "castor"},
    "vehicle": {"base", "castor", "vehicle"},
    "trials": {"base", "castor", "vehicle", "trials"},
    # the request layer and the design answer: below every front end, above the core
    "study": {"base", "castor", "vehicle", "study"},
    "report": {"base", "castor", "vehicle", "trials", "study", "report", "cad"},
    "cad": {"base", "castor", "cad"},  # an edge beside report: the wedge's solid model
    "export": {"base", "castor", "vehicle", "export"},  # an edge beside report: MJCF and URDF of a vehicle
    "cli": {"base", "castor", "vehicle", "trials", "study", "report", "cad", "export", "cli", "app"},
    # an edge above the CLI: the app imports the core and the report, the core never imports it
    "app": {"base", "castor", "vehicle", "trials", "study", "report", "cad", "app"},
}
#: group -> third-party top-level packages it must never import
FORBIDDEN_THIRD_PARTY = {
    "base": {"matplotlib", "pyarrow", "pandas"},
    "castor": {"matplotlib", "pyarrow", "pandas"},
    "vehicle": {"matplotlib", "pyarrow", "pandas"},
    "trials": {"matplotlib"},
}
#: optional or slow dependencies: only ever imported inside the function that needs them
LAZY_ONLY = {"matplotlib", "pyarrow", "pandas", "build123d", "OCP", "mujoco"}


#: the line budget of one module (the developers' guide: "modules under about 500 lines"), counted
#: in the formatter's layout, which gives each argument of a long call its own line (the split
#: modules were 500 lines or fewer before the tree was formatted, up to 580 after)
MAX_MODULE_LINES = 600
#: module (path under the package) -> why it may exceed :data:`MAX_MODULE_LINES`, for now
LONG_MODULES: dict[str, str] = {}


@dataclass(frozen=True)
class Import:
    importer: str  # dotted module name of the importing file
    target: str  # dotted name of the imported module (inside or outside the package)
    name: str | None  # the name taken from it (``from target import name``), if not a module
    lazy: bool  # inside a function body: runs when called, not on import
    line: int


def module_names(root: Path) -> dict[str, Path]:
    """Dotted module name -> file, for every ``.py`` file under the package folder ``root``."""
    names = {}
    for path in sorted(root.rglob("*.py")):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        names[".".join(parts)] = path
    return names


def _imports_of(name: str, path: Path, modules: dict) -> list[Import]:
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []

    def visit(node, lazy):
        for child in ast.iter_child_nodes(node):
            take(child, lazy)

    def take(child, lazy):
        if _type_checking_only(child):  # its body is read only by the type checker; an else branch runs
            for statement in child.body:
                take(statement, True)
            for statement in child.orelse:
                take(statement, lazy)
            return
        # a function's body runs when the function is called
        inner = lazy or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
        if isinstance(child, ast.Import):
            for alias in child.names:
                found.append(Import(name, alias.name, None, lazy, child.lineno))
        elif isinstance(child, ast.ImportFrom):
            if child.level:
                base = package.split(".")
                base = base[: len(base) - (child.level - 1)]
                target = ".".join(base + ([child.module] if child.module else []))
            else:
                target = child.module
            for alias in child.names:
                if f"{target}.{alias.name}" in modules:  # ``from pkg import submodule``
                    found.append(Import(name, f"{target}.{alias.name}", None, lazy, child.lineno))
                else:
                    found.append(Import(name, target, alias.name, lazy, child.lineno))
        visit(child, inner)

    visit(tree, False)
    return found


def _type_checking_only(node) -> bool:
    """``if TYPE_CHECKING:`` (or ``typing.TYPE_CHECKING``), whose imports never run."""
    test = getattr(node, "test", None) if isinstance(node, ast.If) else None
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def group(module: str, packages: set) -> str:
    """The room a module lives in: its subpackage, ``'base'`` for the top-level modules."""
    parts = module.split(".")
    if len(parts) == 1 or (len(parts) == 2 and module not in packages):
        return "cli" if parts[1:] == ["__main__"] else "base"  # ``python -m castorlab`` is the CLI
    return parts[1]


def _private_owner(full: str, modules: dict, packages: set) -> str | None:
    """Who may use ``full``: None if nothing in it is private, ``'*'`` for everyone, else a group."""
    parts = full.split(".")
    for i, part in enumerate(parts):
        if part.startswith("_") and not (part.startswith("__") and part.endswith("__")):
            owner = ".".join(parts[:i])
            if owner == PACKAGE and full.startswith(f"{owner}.{part}") and f"{owner}.{part}" in modules:
                return "*"  # a top-level private module: shared internals of the package
            return group(owner, packages)
    return None


def _cycles(edges: dict[str, set]) -> list[list[str]]:
    """Strongly connected components with more than one module (or a self-loop): Tarjan."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []
    counter = [0]

    def strongconnect(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v), on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in edges.get(v, ()):
                out.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            strongconnect(v)
    return out


def check_tree(root: Path) -> list[str]:
    """Every rule broken by the package in folder ``root``, one line each (empty: all is well)."""
    modules = module_names(root)
    packages = {name for name, path in modules.items() if path.name == "__init__.py"}
    imports = [imp for name, path in modules.items() for imp in _imports_of(name, path, modules)]
    problems = []
    edges: dict[str, set] = {}
    for imp in imports:
        where = f"{imp.importer} line {imp.line}: "
        inside = imp.target == PACKAGE or imp.target.startswith(PACKAGE + ".")
        source = group(imp.importer, packages)
        if source not in ALLOWED:
            problems.append(f"{where}subpackage {source!r} has no place in the layering (add it to ALLOWED)")
            continue
        if not inside:
            top = imp.target.split(".")[0]
            if top in FORBIDDEN_THIRD_PARTY.get(source, ()):
                problems.append(f"{where}{source} must not import {top}")
            elif top in LAZY_ONLY and not imp.lazy:
                problems.append(f"{where}{top} imported at module level (import it where it is used)")
            continue
        full = imp.target + (f".{imp.name}" if imp.name else "")
        target_group = group(imp.target, packages)
        if target_group not in ALLOWED.get(source, ()):
            kind = "lazily imports" if imp.lazy else "imports"
            problems.append(
                f"{where}{source} {kind} {target_group} ({full}): against castor <- vehicle <- trials <- report <- cli"
            )
        owner = _private_owner(full, modules, packages)
        if owner not in (None, "*") and owner != source:
            problems.append(f"{where}private {full} belongs to {owner}, not to {source}")
        if not imp.lazy and imp.target in modules and imp.target != imp.importer:
            edges.setdefault(imp.importer, set()).add(imp.target)
    for component in _cycles(edges):
        problems.append("module-level import cycle: " + " -> ".join(component))
    return problems


def long_modules(root: Path, limit: int = MAX_MODULE_LINES) -> dict[str, int]:
    """Module (path under ``root``, with ``/``) -> its line count, for every module longer than ``limit``."""
    counts = {path.relative_to(root).as_posix(): len(path.read_text().splitlines()) for path in root.rglob("*.py")}
    return {name: count for name, count in sorted(counts.items()) if count > limit}


def budget_problems(root: Path, exceptions: dict[str, str], limit: int = MAX_MODULE_LINES) -> list[str]:
    """Modules over the line budget that no exception names, and exceptions no longer needed."""
    long = long_modules(root, limit)
    problems = [
        f"{name}: {count} lines, over {limit} (split it by the concepts it holds)"
        for name, count in long.items()
        if name not in exceptions
    ]
    problems += [
        f"{name}: listed in LONG_MODULES but {'gone' if not (root / name).exists() else 'within budget'}; "
        "remove the exception"
        for name in sorted(exceptions)
        if name not in long
    ]
    return problems


def docstring_problems(root: Path) -> list[str]:
    """Public modules a subpackage's docstring does not name, and names in it of modules that do not exist.

    A subpackage's docstring says what the room owns: it names each public module (no leading
    ``_``) and each subpackage in it as ``castorlab.<package>.<module>`` (as in ``:mod:`` roles).
    """
    import re

    problems = []
    for init in sorted(root.glob("*/__init__.py")):
        package = init.parent.name
        doc = ast.get_docstring(ast.parse(init.read_text())) or ""
        if not doc.strip():
            problems.append(f"{PACKAGE}.{package}: no docstring (say what the subpackage owns)")
            continue
        owned = {p.stem for p in init.parent.glob("*.py") if not p.stem.startswith("_")}
        owned |= {p.name for p in init.parent.iterdir() if (p / "__init__.py").is_file()}
        named = set(re.findall(rf"\b{PACKAGE}\.{package}\.(\w+)", doc))
        problems += [
            f"{PACKAGE}.{package}: its docstring does not name {PACKAGE}.{package}.{m}" for m in sorted(owned - named)
        ]
        existing = owned | {p.stem for p in init.parent.glob("_*.py")}
        problems += [
            f"{PACKAGE}.{package}: its docstring names {PACKAGE}.{package}.{m}, which does not exist"
            for m in sorted(named - existing)
        ]
    return problems


# ---------------------------------------------------------------------- the real package
def test_the_package_follows_the_layering():
    problems = check_tree(SOURCE)
    assert not problems, "\n".join(problems)


def test_every_module_is_within_the_line_budget():
    problems = budget_problems(SOURCE, LONG_MODULES)
    assert not problems, "\n".join(problems)


def test_every_subpackage_says_what_it_owns():
    problems = docstring_problems(SOURCE)
    assert not problems, "\n".join(problems)


def test_the_checker_sees_the_whole_package():
    # guards against a checker that passes because it parsed nothing
    modules = module_names(SOURCE)
    assert {
        "castorlab.castor.loads",
        "castorlab.vehicle.steady",
        "castorlab.report.figures",
        "castorlab.cli",
        "castorlab.__main__",
    } <= set(modules)
    imports = [i for n, p in modules.items() for i in _imports_of(n, p, modules)]
    assert any(
        i.importer == "castorlab.castor.loads" and i.target == "castorlab.castor.frames" and not i.lazy for i in imports
    )
    assert any(i.importer == "castorlab.cli.report" and i.lazy for i in imports)
    packages = {n for n, p in modules.items() if p.name == "__init__.py"}
    assert {group(m, packages) for m in modules} == set(ALLOWED)


@pytest.mark.parametrize(
    "module, line, expected",
    [
        ("castor/loads.py", "from ..report import figures", "castor imports report"),
        ("vehicle/steady.py", "from ..trials.io import read_dataset", "vehicle imports trials"),
        ("trials/analysis.py", "from ..cli import main", "trials imports cli"),
        ("castor/kinematics.py", "import matplotlib.pyplot as plt", "castor must not import matplotlib"),
        ("report/html.py", "import matplotlib", "matplotlib imported at module level"),
        ("cli/design.py", "from castorlab.units import _split_unit", "private castorlab.units._split_unit"),
        ("castor/design.py", "from .loads import Loads", "module-level import cycle"),
        ("vehicle/cant_design.py", "from ..study.rules import push_handle", "vehicle imports study"),
        ("study/answer.py", "from ..report.data import SummaryRow", "study imports report"),
    ],
)
def test_a_bad_import_in_a_copy_of_the_package_is_caught(tmp_path, module, line, expected):
    copy = tmp_path / PACKAGE
    shutil.copytree(SOURCE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    path = copy / module
    path.write_text(line + "\n" + path.read_text())
    problems = check_tree(copy)
    assert any(expected in p for p in problems), problems


def test_lazy_imports_against_the_direction_are_caught(tmp_path):
    copy = tmp_path / PACKAGE
    shutil.copytree(SOURCE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    path = copy / "vehicle" / "model.py"
    path.write_text(path.read_text() + "\n\ndef _late():\n    from ..report.figures import FIGURES\n")
    assert any("vehicle lazily imports report" in p for p in check_tree(copy))


# ---------------------------------------------------------------------- synthetic trees
def _tree(root: Path, files: dict[str, str]) -> Path:
    for relative, text in files.items():
        path = root / PACKAGE / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
    return root / PACKAGE


CLEAN = {
    "__init__.py": "",
    "errors.py": "",
    "_toml.py": "",
    "castor/__init__.py": "",
    "castor/_kernel.py": "from .._toml import x\n",
    "castor/loads.py": "from ._kernel import geometry\nfrom ..errors import E\nimport numpy as np\n",
    "vehicle/__init__.py": "",
    "vehicle/model.py": "from ..castor.loads import loads\n",
    "vehicle/steady.py": "from .model import Vehicle\n",
    "vehicle/simulate.py": "from . import steady\n\ndef f():\n    from . import stability\n",
    "vehicle/stability.py": "from .simulate import simulate\n",
    "trials/__init__.py": "",
    "trials/io.py": "def read():\n    import pyarrow\n    from ..vehicle import model\n",
    "report/__init__.py": "",
    "report/plots.py": "def draw():\n    import matplotlib\n",
    "report/figures.py": "from ..trials.io import read\n\ndef draw():\n    from .plots import draw\n",
    "cli/__init__.py": "from ._options import flag\n",
    "cli/_options.py": "from castorlab import __version__\n",
    "__main__.py": "from .cli import main\n",
}


def test_a_clean_synthetic_tree_passes(tmp_path):
    # a lazy loop (simulate -> stability at call time, stability -> simulate on import) is allowed
    assert check_tree(_tree(tmp_path, CLEAN)) == []


def test_a_heavy_import_for_the_type_checker_only_is_allowed(tmp_path):
    tree = dict(CLEAN)
    tree["report/html.py"] = "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import matplotlib.figure\n"
    assert check_tree(_tree(tmp_path, tree)) == []
    tree["report/html.py"] += "else:\n    import matplotlib.pyplot\n"  # the else branch runs
    assert [p.split(": ", 1)[1] for p in check_tree(_tree(tmp_path, tree))] == [
        "matplotlib imported at module level (import it where it is used)"
    ]


def test_a_faulty_synthetic_tree_reports_each_fault(tmp_path):
    faulty = dict(CLEAN)
    faulty["vehicle/steady.py"] = "from .model import Vehicle\nfrom .simulate import simulate\n"  # cycle
    faulty["vehicle/model.py"] = "from ..castor._kernel import geometry\n"  # private
    faulty["castor/loads.py"] = "from ..vehicle.model import Vehicle\n"  # direction
    faulty["trials/io.py"] = "def read():\n    from ..report import figures\n"  # lazy, direction
    faulty["report/html.py"] = "import matplotlib.pyplot\n"  # heavy at import
    faulty["cli/_options.py"] = "from castorlab.errors import _hidden\n"  # private name
    problems = check_tree(_tree(tmp_path, faulty))
    expected = [
        "castorlab.castor.loads line 1: castor imports vehicle (castorlab.vehicle.model.Vehicle)",
        "castorlab.cli._options line 1: private castorlab.errors._hidden belongs to base, not to cli",
        "castorlab.report.html line 1: matplotlib imported at module level",
        "castorlab.trials.io line 2: trials lazily imports report (castorlab.report.figures)",
        "castorlab.vehicle.model line 1: private castorlab.castor._kernel.geometry belongs to castor, not to vehicle",
        "module-level import cycle: castorlab.vehicle.simulate -> castorlab.vehicle.steady",
    ]
    assert len(problems) == len(expected), problems
    for problem, start in zip(sorted(problems), expected):
        assert problem.startswith(start), problems


def test_the_line_budget_reports_a_long_module_and_a_stale_exception(tmp_path):
    root = _tree(
        tmp_path,
        {
            "__init__.py": "",
            "castor/__init__.py": "",
            "castor/short.py": "x = 1\n" * MAX_MODULE_LINES,
            "castor/long.py": "x = 1\n" * (MAX_MODULE_LINES + 1),
            "castor/listed.py": "x = 1\n" * (2 * MAX_MODULE_LINES),
        },
    )
    exceptions = {"castor/listed.py": "a reason", "castor/short.py": "a reason", "castor/gone.py": "a reason"}
    assert budget_problems(root, exceptions) == [
        f"castor/long.py: {MAX_MODULE_LINES + 1} lines, over {MAX_MODULE_LINES} (split it by the concepts it holds)",
        "castor/gone.py: listed in LONG_MODULES but gone; remove the exception",
        "castor/short.py: listed in LONG_MODULES but within budget; remove the exception",
    ]


def test_a_subpackage_docstring_that_misses_or_invents_a_module_is_reported(tmp_path):
    root = _tree(
        tmp_path,
        {
            "__init__.py": "",
            "castor/__init__.py": '"""The castor: :mod:`castorlab.castor.loads` and :mod:`castorlab.castor.gone`."""\n',
            "castor/loads.py": "",
            "castor/swivel.py": "",
            "castor/_kernel.py": "",
            "vehicle/__init__.py": "",
            "vehicle/model.py": "",
        },
    )
    assert docstring_problems(root) == [
        "castorlab.castor: its docstring does not name castorlab.castor.swivel",
        "castorlab.castor: its docstring names castorlab.castor.gone, which does not exist",
        "castorlab.vehicle: no docstring (say what the subpackage owns)",
    ]
