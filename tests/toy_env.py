"""A tiny environment with the jaxclass.sim contract, to test that PPO is env-agnostic.

Reach the origin: the agent at x in [-1, 1]^2 moves by 0.2 a[:2] per step; reward -|x|;
terminated within 0.1 of the origin (+5), truncated after 20 steps.
"""

import jax
import jax.numpy as jnp

from jaxclass.sim.state import Observation

HORIZON = 20


def _obs(s):
    f = jnp.zeros((1, 9)).at[0, :2].set(s["pos"])
    return Observation(features=f, mask=jnp.ones(1, bool))


def reset(key, params=None):
    s = {"pos": jax.random.uniform(key, (2,), minval=-1.0, maxval=1.0), "t": jnp.int32(0), "ret": jnp.float32(0)}
    return _obs(s), s


def step(key, s, action, params=None):
    pos = s["pos"] + 0.2 * jnp.clip(action[:2], -1, 1)
    dist = jnp.linalg.norm(pos)
    term = dist < 0.1
    r = -dist + 5.0 * term
    t = s["t"] + 1
    trunc = (t >= HORIZON) & ~term
    nxt = {"pos": pos, "t": t, "ret": s["ret"] + r}
    done = term | trunc
    _, fresh = reset(key)
    out = jax.tree_util.tree_map(lambda a, b: jnp.where(done, a, b), fresh, nxt)
    info = {"final_obs": _obs(nxt), "episode_return": nxt["ret"], "episode_length": t.astype(jnp.float32)}
    return _obs(out), out, r, term, trunc, info
