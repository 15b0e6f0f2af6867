"""A JaxMARL-style multi-agent interface to a team of drones (`jaxclass.sim.team`, issue 25).

    env = TeamEnv(EnvParams(num_drones=2, min_targets=10, max_targets=10))
    obs, state = env.reset(key)                             # obs: {"drone_0": {...}, "drone_1": {...}}
    obs, state, rewards, dones, infos = env.step(key, state, {"drone_0": a0, "drone_1": a1})

Pure functions of explicit keys, `jit`- and `vmap`-able like the rest of the simulator. Each
agent's observation is a dict: `features` (M, obs_dim) and `mask` (M,) of its target set, `mates`
(K - 1, 6) and `mate_mask` (K - 1,) of its teammates, all in its own frame (docs/team.md). The
team shares one reward (every agent gets it) and one episode: `dones[agent]` and `dones["__all__"]`
are True together when it ended (terminated: every target classified; truncated: out of time,
`infos["truncated"]`). As in JaxMARL, `step` resets a finished episode; the observation of the
state it reached is `infos["final_obs"]`.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from jaxclass.sim.params import EnvParams
from jaxclass.sim.team import TeamObservation, TeamState, team_reset, team_step


def agent_ids(num_drones: int) -> list[str]:
    return [f"drone_{k}" for k in range(num_drones)]


@dataclasses.dataclass(frozen=True)
class TeamEnv:
    """Static settings only (hashable); the episode lives in the `TeamState` the methods pass around."""

    params: EnvParams = EnvParams(num_drones=2)

    @property
    def agents(self) -> list[str]:
        return agent_ids(self.params.num_drones)

    @property
    def num_agents(self) -> int:
        return self.params.num_drones

    def per_agent(self, obs: TeamObservation) -> dict:
        """{agent: {"features", "mask", "mates", "mate_mask"}} of a `TeamObservation`."""
        return {a: {"features": obs.features[k], "mask": obs.mask[k], "mates": obs.mates[k],
                    "mate_mask": obs.mate_mask[k]} for k, a in enumerate(self.agents)}

    def joint_action(self, actions: dict) -> jax.Array:
        """(K, 3) from {agent: (3,)}; a missing agent is a clear KeyError naming it."""
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise KeyError(f"TeamEnv.step: actions for {missing} missing (agents: {self.agents})")
        return jnp.stack([jnp.asarray(actions[a], jnp.float32) for a in self.agents])

    def reset(self, key: jax.Array) -> tuple[dict, TeamState]:
        obs, state = team_reset(key, self.params)
        return self.per_agent(obs), state

    def step(self, key: jax.Array, state: TeamState, actions: dict):
        obs, state, r, term, trunc, info = team_step(key, state, self.joint_action(actions), self.params)
        done = term | trunc
        rewards = {a: r for a in self.agents}
        dones = dict({a: done for a in self.agents}, __all__=done)
        infos = dict({k: v for k, v in info.items() if k != "final_obs"}, terminated=term, truncated=trunc,
                     final_obs=self.per_agent(info["final_obs"]))
        return self.per_agent(obs), state, rewards, dones, infos
