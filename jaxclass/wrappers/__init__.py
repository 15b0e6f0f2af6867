"""Bridges to other RL interfaces: Gymnasium (`pip install 'jaxclass[gym]'`: `GymEnv`,
`GymVectorEnv`), gymnax (`[gymnax]`: `GymnaxEnv`, pure JAX) and PettingZoo for a team of drones
(`[marl]`: `jaxclass.wrappers.pettingzoo_env.TeamParallelEnv`)."""

try:
    import gymnasium  # noqa: F401
except ImportError as err:  # pragma: no cover
    raise ImportError("jaxclass.wrappers needs gymnasium: pip install 'jaxclass[gym]'") from err

from jaxclass.wrappers.gym_env import GymEnv
from jaxclass.wrappers.gym_vector_env import GymVectorEnv

__all__ = ["GymEnv", "GymVectorEnv", "GymnaxEnv"]


def __getattr__(name):  # gymnax (and the flax it brings) is imported only when asked for
    if name == "GymnaxEnv":
        from jaxclass.wrappers.gymnax_env import GymnaxEnv

        return GymnaxEnv
    raise AttributeError(f"module 'jaxclass.wrappers' has no attribute {name!r}")
