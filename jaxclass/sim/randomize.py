"""Initial state of an episode with domain randomisation (paper §V-C).

Randomised: target count ~ U{min_targets..max_targets}, drone pose, non-overlapping target poses,
velocities, the static subset, classes, and (if `randomize_beliefs`) initial beliefs.

Placement: the arena is cut into square cells at least one diameter + 0.3 m wide; each target
takes a distinct random cell (see `sample_positions`) and
a random spot in it at least 0.15 m from the cell's border. Targets therefore never overlap each other or
the walls, with no rejection loop.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.sim.params import EnvParams
from jaxclass.sim.state import EnvState

_CELL_GAP = 0.15  # m, clearance of a target from its cell's border

IMAGES_PER_CLASS = 60  # held-out digit images per class (jaxclass/perception/digits.npz; checked by its test)


def _uniform_block(key: jax.Array, params: EnvParams) -> dict[str, jnp.ndarray]:
    """All uniforms a reset needs, from one draw (one threefry call is much cheaper on the CPU
    than ten small ones, and `step` computes a reset every step for auto-reset)."""
    m = params.max_targets
    sizes = {"count": 1, "drone": 3, "cells": m, "jitter": 2 * m, "static": m,
             "speed": 2 * m, "sign": 2 * m, "heading": m, "cls": m}
    u = jax.random.uniform(key, (sum(sizes.values()),))
    out, start = {}, 0
    for name, size in sizes.items():
        out[name] = u[start:start + size]
        start += size
    return out


def _ranks(x: jnp.ndarray) -> jnp.ndarray:
    """Rank of each element (0 = smallest), ties broken by index: a permutation of 0..M-1.

    Pairwise comparisons for small M (a sort is slow on the CPU under vmap), a sort otherwise.
    """
    m = x.shape[0]
    if m > 64:
        return jnp.argsort(jnp.argsort(x, stable=True), stable=True).astype(jnp.int32)
    i = jnp.arange(m)
    before = (x[None, :] < x[:, None]) | ((x[None, :] == x[:, None]) & (i[None, :] < i[:, None]))
    return jnp.sum(before, axis=1).astype(jnp.int32)


def sample_positions(u_cells: jnp.ndarray, u_jitter: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """(max_targets, 2) non-overlapping target positions (m, world frame) from uniforms.

    Distinct cells without a sort over all N cells: M iid draws d_i in [0, N - M] plus their
    rank r_i are M distinct cells (the multiset <-> set bijection: sorted, d_(k) + k is strictly
    increasing). The draws being iid, which slot gets which cell is a uniformly random
    permutation, so no slot is biased toward a part of the arena.
    """
    m = params.max_targets
    n_side = params.placement_cells_per_side
    cell = params.arena_size / n_side
    draws = jnp.minimum(jnp.floor(u_cells * (n_side * n_side - m + 1)), n_side * n_side - m).astype(jnp.int32)
    idx = draws + _ranks(draws)
    corner = jnp.stack([idx % n_side, idx // n_side], axis=-1).astype(jnp.float32) * cell
    margin = params.target_radius + _CELL_GAP
    return corner + margin + u_jitter.reshape(m, 2) * (cell - 2 * margin)


def sample_velocities(u_speed: jnp.ndarray, u_sign: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """(max_targets, 2) velocities: per-axis speed ~ N(mean, std) clipped to [0, max], random sign.

    Box-Muller: the pair (u_speed[2i], u_speed[2i+1]) gives target i's two independent normals.
    """
    u = u_speed.reshape(params.max_targets, 2)
    radius = jnp.sqrt(-2.0 * jnp.log(jnp.maximum(u[:, 0], 1e-12)))
    angle = 2.0 * jnp.pi * u[:, 1]
    z = jnp.stack([radius * jnp.cos(angle), radius * jnp.sin(angle)], axis=-1)
    speed = jnp.clip(params.target_speed_mean + params.target_speed_std * z, 0.0, params.target_speed_max)
    return speed * jnp.where(u_sign.reshape(params.max_targets, 2) < 0.5, -1.0, 1.0)


def sample_beliefs(key: jax.Array, params: EnvParams) -> jnp.ndarray:
    """(max_targets, C) initial beliefs: uniform, or random with max(belief) < b_max."""
    m, c = params.max_targets, params.num_classes
    uniform = jnp.full((m, c), 1.0 / c, dtype=jnp.float32)
    if not params.randomize_beliefs:
        return uniform
    k_dir, k_mix = jax.random.split(key)
    d = jax.random.dirichlet(k_dir, jnp.ones(c), (m,))
    # max((1 - a) / C + a * d) <= (1 - a) / C + a < b_max for a below this bound:
    a_max = 0.9 * (params.b_max - 1.0 / c) / (1.0 - 1.0 / c)
    a = jax.random.uniform(k_mix, (m, 1), maxval=a_max)
    return (1.0 - a) * uniform + a * d


def reached(pos: jnp.ndarray, goal: jnp.ndarray, radius: float) -> jnp.ndarray:
    """(M,) bool: walker within `radius` m of its goal (`EnvParams.goal_radius`, both walker models)."""
    return jnp.sum((goal - pos) ** 2, -1) < radius**2


def goals_from_uniforms(u: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """Goal positions (..., 2) in m from uniforms, at least one diameter from the walls."""
    margin = 2.0 * params.target_radius
    return margin + u * (params.arena_size - 2.0 * margin)


def sample_goals(key: jax.Array, params: EnvParams) -> jnp.ndarray:
    """(max_targets, 2) first goals of walkers; zeros (and no draw) for constant velocity."""
    if not params.has_goals:
        return jnp.zeros((params.max_targets, 2), jnp.float32)
    return goals_from_uniforms(jax.random.uniform(key, (params.max_targets, 2)), params)


def reset_state(key: jax.Array, params: EnvParams) -> EnvState:
    """A fresh, domain-randomised episode."""
    m, c = params.max_targets, params.num_classes
    k_u, k_belief = jax.random.split(key)
    u = _uniform_block(k_u, params)
    span = params.max_targets - params.min_targets + 1
    n = params.min_targets + jnp.minimum(jnp.floor(u["count"][0] * span), span - 1).astype(jnp.int32)
    active = jnp.arange(m) < n
    drone_pos = u["drone"][:2] * params.arena_size
    drone_yaw = (2.0 * u["drone"][2] - 1.0) * jnp.pi
    pos = sample_positions(u["cells"], u["jitter"], params)
    static = (u["static"] < params.static_fraction) | ~active
    vel = jnp.where(static[:, None], 0.0, sample_velocities(u["speed"], u["sign"], params))
    random_heading = (2.0 * u["heading"] - 1.0) * jnp.pi
    heading = jnp.where(static, random_heading, jnp.arctan2(vel[:, 1], vel[:, 0]))
    target_class = jnp.minimum(jnp.floor(u["cls"] * c), c - 1).astype(jnp.int32)
    return EnvState(
        drone_pos=drone_pos,
        drone_yaw=drone_yaw,
        drone_vel=jnp.zeros(2, jnp.float32),
        target_pos=pos,
        target_vel=vel,
        target_heading=heading,
        target_static=static,
        target_class=target_class,
        # its own stream: drawing it changes no other draw of the episode
        target_image=jax.random.randint(jax.random.fold_in(key, 3), (m,), 0, IMAGES_PER_CLASS, jnp.int32),
        target_goal=sample_goals(jax.random.fold_in(key, 2), params),
        target_desired_speed=jnp.where(static, 0.0, jnp.minimum(jnp.sqrt(jnp.sum(vel * vel, -1)),
                                                                params.target_speed_max)).astype(jnp.float32),
        active=active,
        belief=sample_beliefs(k_belief, params),
        classified=jnp.zeros(m, dtype=bool),
        measurement=jnp.full((m, c), 1.0 / c, dtype=jnp.float32),
        quad_state=jnp.concatenate([drone_pos, jnp.array([params.drone_altitude]), jnp.zeros(5),
                                    drone_yaw[None]]).astype(jnp.float32),
        last_view=jnp.zeros((m, 2), jnp.float32),
        view_seen=jnp.zeros(m, dtype=bool),
        evidence=jnp.zeros((m, c), jnp.float32),
        evidence_weight=jnp.zeros(m, jnp.float32),
        views=jnp.zeros(m, jnp.float32),
        mpc_z=jnp.zeros((params.mpc_horizon, 4), jnp.float32),
        time_step=jnp.zeros((), jnp.int32),
        episode_return=jnp.zeros((), jnp.float32),
    )
