"""castorlab: castor wheels with slanted swivel axes.

Kinematics, quasi-static loads, the cosine approximation and steady turning
of a castor whose swivel axis is tilted by cant and rake (see
``docs/conventions.md`` for frames and signs). The numeric core needs only
NumPy and SciPy; plotting and the CLI live at the edges.

Examples
--------
>>> import castorlab
>>> castor = castorlab.Castor.preset("reference-treadmill")
>>> loads = castor.loads(swivel=0.0, normal_force=60.0, rolling_resistance=0.025)
>>> round(float(loads.lateral_force), 3)
5.734
"""

from .approx import CosineDifference, cosine_difference, cosine_lateral_force
from .design import Castor, presets
from .errors import CastorlabError, DataError, ParameterError, UndefinedStateError
from .kinematics import HeightRange, Kinematics
from .loads import Loads
from .turning import steady_swivel, swivel_rate

__version__ = "0.1.0"

__all__ = [
    "Castor", "presets", "Kinematics", "HeightRange", "Loads", "CosineDifference",
    "cosine_lateral_force", "cosine_difference", "steady_swivel", "swivel_rate",
    "CastorlabError", "ParameterError", "UndefinedStateError", "DataError",
]
