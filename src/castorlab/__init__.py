"""castorlab: castor wheels with slanted swivel axes.

Kinematics, quasi-static loads, the cosine approximation and steady turning
of a castor whose swivel axis is tilted by cant and rake (see
``docs/conventions.md`` for frames and signs). The numeric core needs only
NumPy and SciPy; plotting and the CLI live at the edges. Attributes load on
first use, so ``import castorlab`` (and ``castorlab --help``) stays instant.

Examples
--------
>>> import castorlab
>>> castor = castorlab.Castor.preset("reference-treadmill")
>>> loads = castor.loads(swivel=0.0, normal_force=60.0, rolling_resistance=0.025)
>>> round(float(loads.lateral_force), 3)
5.734
"""

import importlib

__version__ = "0.1.0"

#: public name -> module that defines it
_EXPORTS = {
    "Castor": "design", "presets": "design",
    "Kinematics": "kinematics", "HeightRange": "kinematics",
    "Loads": "loads",
    "CosineDifference": "approx", "cosine_lateral_force": "approx", "cosine_difference": "approx",
    "steady_swivel": "turning", "swivel_rate": "turning",
    "CastorlabError": "errors", "ParameterError": "errors", "UndefinedStateError": "errors",
    "DataError": "errors",
}

__all__ = list(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'castorlab' has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_EXPORTS])
