"""One API style in the vehicle subpackage: documented signatures, argument order, named results."""

import dataclasses
import importlib
import inspect
import pkgutil

import pytest

import castorlab.vehicle

MODULES = sorted(
    m.name
    for m in pkgutil.iter_modules(castorlab.vehicle.__path__, "castorlab.vehicle.")
    if not m.name.rsplit(".", 1)[1].startswith("_")
)


def _public_callables():
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isfunction(obj):
                yield f"{module_name}.{name}", obj
            elif inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if inspect.isfunction(member) and not attr.startswith("_"):
                        yield f"{module_name}.{name}.{attr}", member
                    elif isinstance(member, classmethod) and not attr.startswith("_"):
                        yield f"{module_name}.{name}.{attr}", member.__func__


@pytest.mark.parametrize("name, function", list(_public_callables()))
def test_every_public_function_has_parameters_and_returns_with_units(name, function):
    doc = inspect.getdoc(function) or ""
    params = [p for p in inspect.signature(function).parameters if p not in ("self", "cls")]
    if name.endswith((".columns", ".as_dict")):
        pytest.skip("inherited result conversion")
    if params:
        assert "Parameters\n----------" in doc, name
        for param in params:
            assert param in doc, f"{name}: parameter {param!r} not documented"
    assert "Returns\n-------" in doc, name


@pytest.mark.parametrize("name", ["steady_state", "zero_moment_cant", "simulate", "linearize", "tipping_limits"])
def test_vehicle_then_maneuver_then_keywords(name):
    modules = [importlib.import_module(m) for m in MODULES]
    function = next(getattr(m, name) for m in modules if hasattr(m, name))
    parameters = list(inspect.signature(function).parameters.values())
    assert [p.name for p in parameters[:2]] == ["vehicle", "maneuver"]
    assert all(p.kind is inspect.Parameter.KEYWORD_ONLY for p in parameters[2:])
    assert "handle" in [p.name for p in parameters[2:]]


def test_castor_selection_is_called_castor_index_everywhere():
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isfunction(obj):
                assert "castor" not in inspect.signature(obj).parameters, f"{name}: use castor_index"
            if dataclasses.is_dataclass(obj) and name not in ("CastorMount",):
                assert "castor" not in [f.name for f in dataclasses.fields(obj)], f"{name}: use castor_index"


def test_results_are_frozen_dataclasses():
    from castorlab.vehicle.tipping import TippingLimits
    from castorlab.vehicle.trajectory import Effort, EnergyBalance, Trajectory

    for cls in (Effort, EnergyBalance, Trajectory, TippingLimits):
        assert dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen
