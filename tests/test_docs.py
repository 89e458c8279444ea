"""Docstrings: every public object documented, every result field listed, doctests pass."""

import dataclasses
import doctest
import importlib
import inspect
import pkgutil

import pytest

import castorlab

MODULES = sorted(m.name for m in pkgutil.walk_packages(castorlab.__path__, "castorlab."))


def public_objects():
    for name in castorlab.__all__:
        yield name, getattr(castorlab, name)


@pytest.mark.parametrize("name, obj", list(public_objects()))
def test_public_objects_have_numpy_style_docstrings(name, obj):
    doc = inspect.getdoc(obj)
    assert doc, f"{name} has no docstring"
    if inspect.isfunction(obj):
        params = [p for p in inspect.signature(obj).parameters if p not in ("self",)]
        if params:
            assert "Parameters\n----------" in doc, name
            for param in params:
                assert param in doc, f"{name}: parameter {param!r} not documented"
        assert "Returns\n-------" in doc, name


@pytest.mark.parametrize("name, obj", [(n, o) for n, o in public_objects()
                                       if dataclasses.is_dataclass(o) and n != "Castor"])
def test_every_result_field_is_documented(name, obj):
    doc = inspect.getdoc(obj)
    for field in dataclasses.fields(obj):
        assert f"\n{field.name}" in doc or f", {field.name}" in doc, f"{name}.{field.name} not documented"


def test_castor_parameters_documented():
    doc = inspect.getdoc(castorlab.Castor)
    for field in dataclasses.fields(castorlab.Castor):
        assert f"\n{field.name} :" in doc, field.name


@pytest.mark.parametrize("module", MODULES)
def test_doctests(module):
    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0


def test_limits_page_states_every_limit_with_its_value():
    """Issue 8: docs/limits.md names each limit of castorlab.constants with the value the code uses."""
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
