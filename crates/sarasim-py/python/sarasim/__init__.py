"""sarasim: flight dynamics of recoverable sub-orbital capsules (the SARA platform of IAE),
from booster separation to splashdown, in Python.

The same library and the same result shaping as the ``sarasim`` command-line tool (a run's
numbers are bit for bit those of its summary.json and CSVs):

>>> import sarasim
>>> mission = sarasim.load("scenarios/sara.toml").run()
>>> mission.summary["descent"]["velocity_splashdown_m_s"]  # m/s
>>> mission.history("descent")["altitude_m"]               # numpy array, m

SI units, angles in radians unless a name says otherwise (``_deg``); every key and column name
carries its unit. docs/python.md is the API reference.
"""

from ._errors import ScenarioError, SimulationError
from ._sarasim import (
    Mission,
    MonteCarlo,
    Scenario,
    Sweep,
    __version__,
    load,
    montecarlo,
    sweep,
    validate,
)

__all__ = [
    "load",
    "Scenario",
    "Mission",
    "montecarlo",
    "MonteCarlo",
    "sweep",
    "Sweep",
    "validate",
    "ScenarioError",
    "SimulationError",
    "__version__",
]
