"""Gymnasium bridge (optional extra: `pip install 'jaxclass[gym]'`)."""

try:
    import gymnasium  # noqa: F401
except ImportError as err:  # pragma: no cover
    raise ImportError("jaxclass.wrappers needs gymnasium: pip install 'jaxclass[gym]'") from err

from jaxclass.wrappers.gym_env import GymEnv
from jaxclass.wrappers.gym_vector_env import GymVectorEnv

__all__ = ["GymEnv", "GymVectorEnv"]
