"""creep_env: exact stability margins, an LP oracle and Gymnasium environments for
quadruped (and n-legged) creeping gaits, after McGhee & Frank (1968)."""

from creep_env.gait import EVENT_TOL, GaitError, GaitFormula, gait_name
from creep_env.margins import (
    interference,
    margin_trace,
    min_longitudinal_margin,
    min_static_margin,
)

__version__ = "0.1.0"

__all__ = [
    "EVENT_TOL",
    "GaitError",
    "GaitFormula",
    "__version__",
    "gait_name",
    "interference",
    "margin_trace",
    "min_longitudinal_margin",
    "min_static_margin",
]

from creep_env.envs import register_envs as _register_envs

_register_envs()
