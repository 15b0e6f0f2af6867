"""The simulator as a gymnax `Environment` (optional extra: `pip install 'jaxclass[gymnax]'`).

    env = GymnaxEnv(EnvParams(max_targets=12))            # observation "dict" (default), "array" or "flat"
    obs, state = env.reset(key, env.default_params)
    obs, state, reward, terminated, truncated, info = env.step(key, state, action, env.default_params)

Pure JAX end to end (no host round-trip, unlike the Gymnasium bridge), so gymnax's wrappers
(`LogWrapper`, `FlattenObservationWrapper` with `observation="array"`) and the JAX learners that
take a gymnax environment (PureJaxRL-style scripts, `examples/purejaxrl_ppo.py`) run it under
`jit`, `vmap` and `lax.scan`. With the same keys it steps exactly as `jaxclass.sim.step`: gymnax
splits the key into the step's and the reset's as `step` does, `terminated` is the simulator's
(every active target classified) and `truncated` its time limit (`max_steps`, never both).

The simulator's settings (`EnvParams`) fix array shapes and static branches, so they belong to the
environment object, not to the traced `params` argument: `default_params` is gymnax's own
`EnvParams(max_steps_in_episode=max_steps)`, passed through and otherwise unused; make another
`GymnaxEnv` for other settings.

Observations: "dict" `{"features": (M, obs_dim), "mask": (M,) float}` (a `spaces.Dict`);
"array" one (M, obs_dim + 1) array, the mask in the last column (a `spaces.Box`, what
`FlattenObservationWrapper` flattens); "flat" that array flattened. Actions: (3,) in [-1, 1].
"""

from __future__ import annotations

import jax.numpy as jnp

try:
    from gymnax.environments import environment, spaces
except ImportError as err:  # pragma: no cover
    raise ImportError("jaxclass.wrappers.gymnax_env needs gymnax: pip install 'jaxclass[gymnax]'") from err

from jaxclass.sim import EnvParams, EnvState, Observation, observe, reset, step_no_reset

OBSERVATIONS = ("dict", "array", "flat")


class GymnaxEnv(environment.Environment):
    """`jaxclass.sim` behind gymnax's `Environment` interface (module docstring)."""

    def __init__(self, params: EnvParams = EnvParams(), observation: str = "dict"):
        if not isinstance(params, EnvParams):
            raise ValueError(f"GymnaxEnv.params must be a jaxclass.sim.EnvParams, got {type(params).__name__}")
        if observation not in OBSERVATIONS:
            raise ValueError(f"GymnaxEnv.observation must be one of {OBSERVATIONS}, got {observation!r}")
        self.env_params = params
        self.observation = observation

    @property
    def default_params(self) -> environment.EnvParams:
        return environment.EnvParams(max_steps_in_episode=self.env_params.max_steps)

    def _obs(self, obs: Observation):
        mask = obs.mask.astype(jnp.float32)
        if self.observation == "dict":
            return {"features": obs.features, "mask": mask}
        rows = jnp.concatenate([obs.features, mask[:, None]], axis=-1)
        return rows if self.observation == "array" else rows.reshape(-1)

    def step_env(self, key, state: EnvState, action, params):
        obs, next_state, reward, terminated, _, info = step_no_reset(key, state, action, self.env_params)
        return self._obs(obs), next_state, reward, terminated, info

    def reset_env(self, key, params):
        obs, state = reset(key, self.env_params)
        return self._obs(obs), state

    def observe(self, key, state: EnvState, action, params):
        return self._obs(observe(state, self.env_params))

    def is_terminated(self, state: EnvState, params) -> jnp.ndarray:
        return jnp.all(state.classified | ~state.active)

    def is_truncated(self, state: EnvState, params) -> jnp.ndarray:
        """The simulator's time limit, only where the episode did not end on its own."""
        return (state.time_step >= self.env_params.max_steps) & ~self.is_terminated(state, params)

    @property
    def name(self) -> str:
        return "jaxclass-ActiveClassification"

    @property
    def num_actions(self) -> int:
        return 3

    def action_space(self, params=None) -> spaces.Box:
        return spaces.Box(-1.0, 1.0, (3,), jnp.float32)

    def observation_space(self, params=None):
        m, d = self.env_params.max_targets, self.env_params.obs_dim
        if self.observation == "dict":
            return spaces.Dict({"features": spaces.Box(-jnp.inf, jnp.inf, (m, d), jnp.float32),
                                "mask": spaces.Box(0.0, 1.0, (m,), jnp.float32)})
        shape = (m, d + 1) if self.observation == "array" else (m * (d + 1),)
        return spaces.Box(-jnp.inf, jnp.inf, shape, jnp.float32)
