"""Pure-JAX simulator of active classification of moving targets (paper §III-V).

Public API (see docs/api.md): `EnvParams`, `EnvState`, `Observation`, `reset`, `step`,
`step_batch`, `step_no_reset`, `transition`, `StepNoise`, `draw_noise`, `observe`, `conflate`,
`normalized_entropy`, `entropy`.
"""

from jaxclass.sim.batch import step_batch
from jaxclass.sim.conflation import conflate, entropy, normalized_entropy
from jaxclass.sim.observation import observe
from jaxclass.sim.env import StepNoise, draw_noise, reset, step, step_no_reset, transition
from jaxclass.sim.params import EnvParams
from jaxclass.sim.state import EnvState, Observation

__all__ = [
    "EnvParams",
    "EnvState",
    "Observation",
    "StepNoise",
    "conflate",
    "draw_noise",
    "entropy",
    "normalized_entropy",
    "observe",
    "reset",
    "step",
    "step_batch",
    "step_no_reset",
    "transition",
]
