"""A planner that uses the simulator itself: a reference for what this simulator allows, not a
deployable policy (it reads the true state and simulates the future).

Receding horizon over viewpoint choices. Every `replan` steps (or when its target is classified)
it scores each candidate (one of the `candidates` nearest unclassified targets x each viewing
distance in `distances`) by simulating `horizon` steps of flying to that target's viewpoint
(`fly_to_viewpoint`) with `jaxclass.sim.transition` from the true state, the classifier's draws
sampled afresh, and summing the paper's reward (eq. 5) over the simulated steps; then it flies to
the best candidate's viewpoint. The reward counts every target the simulated flight classifies,
so a viewpoint from which several targets are seen at once scores higher: the planner exploits
co-observation where the sequential baselines cannot.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from jaxclass.policies.handcrafted import fly_to_viewpoint
from jaxclass.sim import draw_noise, transition
from jaxclass.validate import check_int


@dataclasses.dataclass(frozen=True, eq=False)
class Planner:
    """Policy with memory: carry = (key, target index, distance index, steps until the next plan)."""

    distances: tuple = (2.5, 4.0)  # m in front of the target
    candidates: int = 4  # nearest unclassified targets considered
    horizon: int = 24  # simulated steps per candidate (6 s at dt = 0.25 s)
    replan: int = 4  # steps between plans (1 s)
    name: str = "planner"
    stateful = True

    def __post_init__(self):
        if not self.distances or not all(isinstance(d, (int, float)) and 0.0 <= d <= 50.0 for d in self.distances):
            raise ValueError(f"Planner.distances must be a non-empty tuple of metres in [0, 50], got {self.distances!r}")
        for name, hi in (("candidates", 1000), ("horizon", 10**4), ("replan", 10**4)):
            check_int(self, name, 1, hi)

    def init(self, obs, state, params):
        return jnp.int32(-1), jnp.int32(0), jnp.int32(0)

    def plan(self, key, state, params):
        """(target, distance index) of the candidate with the highest simulated return."""
        todo = state.active & ~state.classified
        rel = state.target_pos - state.drone_pos
        d2 = jnp.where(todo, jnp.sum(rel * rel, axis=-1), jnp.inf)
        k = min(self.candidates, d2.shape[0])
        near = jnp.argsort(d2)[:k]
        dist = jnp.asarray(self.distances, jnp.float32)
        cand_j = jnp.repeat(near, len(self.distances))
        cand_d = jnp.tile(jnp.arange(len(self.distances)), k)
        valid = jnp.isfinite(d2[cand_j])

        def simulated_return(j, di, key):
            def body(carry, k_step):
                s, ret, done = carry
                a = fly_to_viewpoint(s, params, j, dist[di])
                nxt, r, term, trunc, _ = transition(s, a, draw_noise(k_step, params), params)
                s = jax.tree_util.tree_map(lambda old, new: jnp.where(done, old, new), s, nxt)
                return (s, ret + jnp.where(done, 0.0, r), done | term | trunc), None

            (_, ret, _), _ = jax.lax.scan(body, (state, jnp.float32(0.0), jnp.bool_(False)),
                                          jax.random.split(key, self.horizon))
            return ret

        scores = jax.vmap(simulated_return)(cand_j, cand_d, jax.random.split(key, cand_j.shape[0]))
        best = jnp.argmax(jnp.where(valid, scores, -jnp.inf))
        return cand_j[best].astype(jnp.int32), cand_d[best].astype(jnp.int32)

    def __call__(self, key, obs, state, params, carry):
        j, di, left = carry
        todo = state.active & ~state.classified
        need = (left <= 0) | (j < 0) | ~todo[jnp.maximum(j, 0)]
        j, di, left = jax.lax.cond(need, lambda: self.plan(key, state, params) + (jnp.int32(self.replan),),
                                   lambda: (j, di, left))
        any_left = jnp.any(todo)
        action = jnp.where(any_left, fly_to_viewpoint(state, params, j, jnp.asarray(self.distances, jnp.float32)[di]),
                           0.0)
        return action, (j, di, left - 1)


planner = Planner()
