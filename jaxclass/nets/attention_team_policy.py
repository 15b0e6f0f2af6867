"""The attention policy for a team of drones (issue 25): the paper's set encoder over targets, then
each target's code attends to the drone's teammates, then pooling and heads as in
`attention_policy` (one set of parameters shared by every drone; any team size).

One observation is a whole team's (`jaxclass.sim.team.learner_observation`): per drone, rows of
targets (features, flag 0) and of teammates (`MATE_DIM` features zero-padded, flag 1) in the
drone's frame; `apply` returns the team's joint action (K drones x 3, drone-major), so PPO's
Gaussian log-probability is the sum over drones (parameter sharing on the joint action), and the
team value: by default (`critic="mean"`) the mean of the drones' values (every drone sees the whole
team belief); `critic="pooled"` adds a centralised critic on top, an MLP over the mean and the
maximum over drones of the drones' pooled codes, which sees how every drone stands to every target
at once (its output layer starts at zero, so it starts as the mean; docs/team.md "Critic").

The teammate attention's output layer starts at zero, so a fresh network with the shipped
attention policy's parameters copied in (`AttentionTeamConfig.init_from`, done by the trainer)
acts exactly as K independent copies of it: training starts from the baseline it has to beat.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from jaxclass.features import MATE_DIM
from jaxclass.nets.attention import multi_head_attention
from jaxclass.nets.attention_policy import init_pma, pma
from jaxclass.nets.config_checks import check_dims, check_warm_start
from jaxclass.nets.heads import apply_heads, init_heads
from jaxclass.nets.linear import init_linear, linear
from jaxclass.nets.set_encoder import init_sab, sab
from jaxclass.nets.network import Network
from jaxclass.validate import check_choice

CRITICS = ("mean", "pooled")


@dataclasses.dataclass(frozen=True)
class AttentionTeamConfig:
    num_heads: int = 4
    head_dim: int = 16
    log_std_init: float = -0.5
    log_std_min: float = -5.0
    log_std_max: float = 1.0
    # a shipped single-drone attention policy whose parameters start the target encoder, pooling
    # and heads ("" = a random start), and which of its training seeds
    init_from: str = ""
    init_seed: int = 0
    # the team value: "mean" of the drones' values, or "pooled" (that mean plus a centralised critic
    # over the drones' pooled codes, its mean and maximum over drones)
    critic: str = "mean"

    def __post_init__(self):
        check_dims(self, "num_heads", "head_dim")
        check_warm_start(self)
        check_choice(self, "critic", CRITICS)


def make_attention_team(config: AttentionTeamConfig):
    d, h = config.num_heads * config.head_dim, config.num_heads

    def init(key: jax.Array, obs_dim: int) -> dict:
        """`obs_dim` target features per row (the rows carry one more column, the teammate flag)."""
        k1, k2, k3, k4, k5, k6, k7 = jax.random.split(key, 7)
        params = {"sab": init_sab(k1, obs_dim, h, config.head_dim),
                  "pma": init_pma(k2, d, h, config.head_dim),
                  "heads": init_heads(k3, d, config.log_std_init),
                  "mates": {"embed": init_linear(k4, MATE_DIM, d, "he_normal"), "q": init_linear(k5, d, d),
                            "k": init_linear(k6, d, d), "v": init_linear(k7, d, d),
                            "out": init_linear(k7, d, d, "zeros")}}
        if config.critic == "pooled":
            kc = jax.random.fold_in(key, 8)  # its own key: the other blocks start as they do without it
            params["critic"] = {"hidden": init_linear(kc, 2 * d, d, "he_normal"),
                                "out": init_linear(kc, d, 1, "zeros")}
        return params

    def one_drone(params, rows, mask):
        obs_dim = rows.shape[-1] - 1
        is_mate = rows[:, obs_dim] > 0.5
        tmask, mmask = mask & ~is_mate, mask & is_mate
        n = rows.shape[0]
        e1 = sab(params["sab"], rows[:, :obs_dim], tmask, h)
        mp = params["mates"]
        m = jax.nn.relu(linear(mp["embed"], rows[:, :MATE_DIM]))
        q = linear(mp["q"], e1).reshape(n, h, -1)
        k = linear(mp["k"], m).reshape(n, h, -1)
        v = linear(mp["v"], m).reshape(n, h, -1)
        c = multi_head_attention(q, k, v, mmask).reshape(n, -1)
        e1 = jnp.where(tmask[:, None], e1 + linear(mp["out"], c), 0.0)
        e2 = pma(params["pma"], e1, tmask, h)
        return apply_heads(params["heads"], e2, config.log_std_min, config.log_std_max), e2

    def apply(params: dict, features: jnp.ndarray, mask: jnp.ndarray):
        """features (K, N, obs_dim + 1), mask (K, N) -> joint mean (3K,), log_std (3K,), value ()."""
        (mean, log_std, value), codes = jax.vmap(one_drone, in_axes=(None, 0, 0))(params, features, mask)
        value = jnp.mean(value)
        if config.critic == "pooled":  # the centralised critic: all drones' codes at once
            cp = params["critic"]
            pooled = jnp.concatenate([jnp.mean(codes, axis=0), jnp.max(codes, axis=0)])
            value = value + linear(cp["out"], jax.nn.relu(linear(cp["hidden"], pooled)))[0]
        return mean.reshape(-1), log_std.reshape(-1), value

    return Network(init, apply)
