"""Pure-JAX simulator of active classification of moving targets (paper §III-V).

Public API (see docs/api.md): `EnvParams`, `EnvState`, `Observation`, `reset`, `step`,
`step_batch`, `transition`, `conflate`, `normalized_entropy`, `entropy`.
"""

from jaxclass.sim.batch import step_batch
from jaxclass.sim.conflation import conflate, entropy, normalized_entropy
from jaxclass.sim.env import reset, step, transition
from jaxclass.sim.params import EnvParams
from jaxclass.sim.state import EnvState, Observation

__all__ = [
    "EnvParams",
    "EnvState",
    "Observation",
    "conflate",
    "entropy",
    "normalized_entropy",
    "reset",
    "step",
    "step_batch",
    "transition",
]
