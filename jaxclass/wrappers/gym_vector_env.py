"""`GymVectorEnv`: N jaxclass episodes as a `gymnasium.vector.VectorEnv`, stepped in one jitted call.

Autoreset mode SAME_STEP (Gymnasium 1.x): an episode that ends is reset inside the same `step`;
the observations returned are the new episodes', and `info["final_obs"]` (with
`info["_final_obs"]` marking which) holds the reached ones. Keys: `reset(seed=s)` starts from
`PRNGKey(s)`, split as (reset key, running key), the reset key split into N episode keys; each
step splits the running key and that half into N step keys for `jaxclass.sim.step_batch`.
"""

from __future__ import annotations

import gymnasium as gym
import jax
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from jaxclass.sim import EnvParams, reset, step_batch
from jaxclass.wrappers.gym_env import flatten_obs, observation_space


class GymVectorEnv(gym.vector.VectorEnv):
    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int, params: EnvParams = EnvParams(), render_mode: str | None = None):
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an int >= 1, got {num_envs!r}")
        self.num_envs = num_envs
        self.params = params
        self.render_mode = render_mode
        self.single_observation_space = observation_space(params)
        self.single_action_space = gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._reset = jax.jit(jax.vmap(reset, in_axes=(0, None)), static_argnums=1)
        self._step = jax.jit(step_batch, static_argnums=3)
        self._key = jax.random.PRNGKey(0)
        self._state = None

    def reset(self, *, seed: int | None = None, options=None):
        if seed is not None:
            self._key = jax.random.PRNGKey(seed)
        k_reset, self._key = jax.random.split(self._key)
        obs, self._state = self._reset(jax.random.split(k_reset, self.num_envs), self.params)
        return flatten_obs(obs.features, obs.mask), {}

    def step(self, actions):
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        self._key, k = jax.random.split(self._key)
        actions = np.asarray(actions, np.float32).reshape(self.num_envs, 3)
        obs, self._state, r, term, trunc, info = self._step(jax.random.split(k, self.num_envs), self._state, actions,
                                                            self.params)
        done = np.array(info["done"])
        out = {k: np.array(v) for k, v in info.items() if k != "final_obs"}  # writable copies
        out["final_obs"] = flatten_obs(info["final_obs"].features, info["final_obs"].mask)
        out["_final_obs"] = done
        return (flatten_obs(obs.features, obs.mask), np.array(r, np.float32), np.array(term), np.array(trunc), out)

    def render(self):
        if self.render_mode != "rgb_array" or self._state is None:
            return None
        from jaxclass.wrappers.render import render_frame
        return render_frame(jax.tree_util.tree_map(lambda x: x[0], self._state), self.params)
