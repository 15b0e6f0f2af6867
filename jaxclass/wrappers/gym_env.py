"""`GymEnv`: one jaxclass episode as a `gymnasium.Env` (optional extra `jaxclass[gym]`).

Observation: `Box` of shape (max_targets * (obs_dim + 1),): the features (max_targets, obs_dim)
flattened row by row, then the mask as 0/1. Action: `Box(-1, 1, (3,))`. Keys: `reset(seed=s)`
starts from `jax.random.PRNGKey(s)`, split as (reset key, running key); each step splits the
running key and calls `jaxclass.sim.step` with the new half, so an episode equals the functional
API's with those keys. At the end of an episode the observation returned is the reached state's
(`info["final_obs"]` of the functional step), and the caller resets, as Gymnasium expects.
"""

from __future__ import annotations

import gymnasium as gym
import jax
import numpy as np

from jaxclass.sim import EnvParams, reset, step


def flatten_obs(features, mask) -> np.ndarray:
    f = np.asarray(features, np.float32)
    m = np.asarray(mask, np.float32)
    return np.concatenate([f.reshape(f.shape[:-2] + (-1,)), m], axis=-1)


def observation_space(params: EnvParams) -> gym.spaces.Box:
    n = params.max_targets * (params.obs_dim + 1)
    return gym.spaces.Box(-np.inf, np.inf, (n,), np.float32)


def info_dict(info) -> dict:
    """Host copy of a single episode's step info (scalars as Python numbers), without final_obs."""
    return {k: np.asarray(v).item() for k, v in info.items() if k != "final_obs"}


class GymEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, params: EnvParams = EnvParams(), render_mode: str | None = None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.params = params
        self.render_mode = render_mode
        self.observation_space = observation_space(params)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
        self._reset = jax.jit(reset, static_argnums=1)
        self._step = jax.jit(step, static_argnums=3)
        self._key = jax.random.PRNGKey(0)
        self._state = None

    def reset(self, *, seed: int | None = None, options=None):
        super().reset(seed=seed)
        if seed is not None:
            self._key = jax.random.PRNGKey(seed)
        k_reset, self._key = jax.random.split(self._key)
        obs, self._state = self._reset(k_reset, self.params)
        return flatten_obs(obs.features, obs.mask), {}

    def step(self, action):
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        self._key, k = jax.random.split(self._key)
        obs, state, r, term, trunc, info = self._step(k, self._state, np.asarray(action, np.float32), self.params)
        done = bool(term) or bool(trunc)
        shown = info["final_obs"] if done else obs
        self._state = state
        return flatten_obs(shown.features, shown.mask), float(r), bool(term), bool(trunc), info_dict(info)

    def render(self):
        if self.render_mode != "rgb_array" or self._state is None:
            return None
        from jaxclass.wrappers.render import render_frame
        return render_frame(self._state, self.params)
