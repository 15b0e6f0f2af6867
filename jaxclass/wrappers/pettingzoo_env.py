"""`TeamParallelEnv`: a team of drones as a PettingZoo `ParallelEnv` (optional extra `jaxclass[marl]`).

Agents `drone_0 .. drone_{K-1}`. Each agent's observation is one flat `Box`: its target features
(M x obs_dim, row by row), the target mask (M, as 0/1), its teammates (K - 1 rows of 6) — the
arrays of `jaxclass.wrappers.multi_agent.TeamEnv` flattened. Action: `Box(-1, 1, (3,))` per agent. Keys
as in `jaxclass.wrappers.GymEnv`: `reset(seed=s)` starts from `PRNGKey(s)`, each step splits the
running key, so an episode equals the functional API's with those keys. The episode ends for
every agent at once; then `agents` is empty and the caller resets, as PettingZoo expects.
"""

from __future__ import annotations

import functools

import gymnasium as gym
import jax
import numpy as np
from pettingzoo import ParallelEnv

from jaxclass.wrappers.multi_agent import agent_ids
from jaxclass.sim.params import EnvParams
from jaxclass.sim.team import MATE_DIM, team_reset, team_step


def flat_agent_obs(obs, k: int) -> np.ndarray:
    """Agent k's flat observation from a `TeamObservation` (host arrays)."""
    return np.concatenate([np.asarray(obs.features[k], np.float32).reshape(-1), np.asarray(obs.mask[k], np.float32),
                           np.asarray(obs.mates[k], np.float32).reshape(-1)])


class TeamParallelEnv(ParallelEnv):
    metadata = {"name": "jaxclass_team_v0", "render_modes": []}

    def __init__(self, params: EnvParams = EnvParams(num_drones=2)):
        self.params = params
        self.possible_agents = agent_ids(params.num_drones)
        self.agents = []
        n = params.max_targets * (params.obs_dim + 1) + (params.num_drones - 1) * MATE_DIM
        self._obs_space = gym.spaces.Box(-np.inf, np.inf, (n,), np.float32)
        self._act_space = gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
        self._reset = jax.jit(team_reset, static_argnums=1)
        self._step = jax.jit(team_step, static_argnums=3)
        self._key = jax.random.PRNGKey(0)
        self._state = None

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent):
        return self._obs_space

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent):
        return self._act_space

    def _per_agent(self, obs) -> dict:
        return {a: flat_agent_obs(obs, k) for k, a in enumerate(self.possible_agents)}

    def reset(self, seed: int | None = None, options=None):
        if seed is not None:
            self._key = jax.random.PRNGKey(seed)
        k_reset, self._key = jax.random.split(self._key)
        obs, self._state = self._reset(k_reset, self.params)
        self.agents = list(self.possible_agents)
        return self._per_agent(obs), {a: {} for a in self.agents}

    def step(self, actions: dict):
        if self._state is None or not self.agents:
            raise RuntimeError("call reset() before step() (and after an episode ended)")
        joint = np.stack([np.asarray(actions.get(a, np.zeros(3)), np.float32) for a in self.possible_agents])
        self._key, k = jax.random.split(self._key)
        obs, state, r, term, trunc, info = self._step(k, self._state, joint, self.params)
        term, trunc = bool(term), bool(trunc)
        shown = info["final_obs"] if term or trunc else obs
        self._state = state
        observations = {a: o for a, o in self._per_agent(shown).items() if a in self.agents}
        rewards = {a: float(r) for a in self.agents}
        terminations = {a: term for a in self.agents}
        truncations = {a: trunc for a in self.agents}
        infos = {a: {"num_classified": int(info["num_classified"])} for a in self.agents}
        if term or trunc:
            self.agents = []
        return observations, rewards, terminations, truncations, infos
