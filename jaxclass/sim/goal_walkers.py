"""Goal-seeking walkers that avoid each other by choosing velocities (the paper's photo-realistic
scenario, §VII-A: people walking to random goals while avoiding collisions).

A second unseen target motion beside social forces, of a different kind: no forces, but a
sampling-based velocity-obstacle rule. Each walker i, every substep, scores `num_headings`
candidate velocities (its desired speed along directions fanned around the bearing to its goal,
plus the same at half speed, plus standing still):
    cost(v) = w_goal (1 - cos(angle to goal)) + w_speed (1 - |v| / v0)
            + w_collision max(0, 1 - ttc(v) / horizon_s)
where ttc(v) is the earliest time at which i, moving at v, comes within 2 radius + clearance of
any other target moving at its current velocity (static targets included). The walker then turns
its velocity toward the cheapest candidate, changing it by at most `accel` m/s^2. Parameters and
the choices behind them: docs/dynamics.md.
"""

from __future__ import annotations

import dataclasses
import math

import jax.numpy as jnp

from jaxclass.validate import check_float, check_int


@dataclasses.dataclass(frozen=True)
class GoalWalkerParams:
    horizon_s: float = 3.0  # s, look-ahead of the collision check
    clearance: float = 0.3  # m, gap kept between the bodies' surfaces
    num_headings: int = 11  # candidate directions, spread evenly over +-max_deviation
    max_deviation: float = math.radians(100.0)  # rad
    accel: float = 1.5  # m/s^2, most change of velocity per second
    w_goal: float = 1.0
    w_speed: float = 0.5
    w_collision: float = 4.0

    def __post_init__(self):
        for name in ("horizon_s", "accel"):
            check_float(self, name, 0.0, open_lo=True)
        check_float(self, "clearance", 0.0)
        for name in ("w_goal", "w_speed", "w_collision"):
            check_float(self, name, 0.0)
        check_int(self, "num_headings", 1, 64)
        check_float(self, "max_deviation", 0.0, math.pi)


def time_to_collision(rel_pos, rel_vel, reach: float):
    """Earliest t >= 0 with |rel_pos + t rel_vel| <= reach (inf if never). Already closer than
    `reach` counts as 0 when approaching and inf when moving apart."""
    a = jnp.sum(rel_vel * rel_vel, -1)
    b = 2.0 * jnp.sum(rel_pos * rel_vel, -1)
    c = jnp.sum(rel_pos * rel_pos, -1) - reach**2
    disc = b * b - 4.0 * a * c
    t = (-b - jnp.sqrt(jnp.maximum(disc, 0.0))) / jnp.maximum(2.0 * a, 1e-12)
    hit = (disc > 0.0) & (b < 0.0) & (a > 1e-12)
    return jnp.where(c <= 0.0, jnp.where(b < 0.0, 0.0, jnp.inf), jnp.where(hit, t, jnp.inf))


def candidate_velocities(bearing, desired_speed, p: GoalWalkerParams):
    """(M, K, 2) candidates and their cost terms without collisions, (M, K)."""
    offsets = jnp.linspace(-p.max_deviation, p.max_deviation, p.num_headings) if p.num_headings > 1 \
        else jnp.zeros(1)
    ang = bearing[:, None] + offsets[None, :]
    unit = jnp.stack([jnp.cos(ang), jnp.sin(ang)], -1)  # (M, K, 2)
    full = desired_speed[:, None, None] * unit
    cands = jnp.concatenate([full, 0.5 * full, jnp.zeros_like(full[:, :1])], axis=1)
    dev = jnp.concatenate([1.0 - jnp.cos(offsets), 1.0 - jnp.cos(offsets), jnp.ones(1)])
    speed_frac = jnp.concatenate([jnp.ones_like(offsets), 0.5 * jnp.ones_like(offsets), jnp.zeros(1)])
    base = p.w_goal * dev + p.w_speed * (1.0 - speed_frac)
    return cands, jnp.broadcast_to(base, cands.shape[:2])


def walker_step(pos, vel, goal, desired_speed, walking, active, dt: float, radius: float,
                p: GoalWalkerParams = GoalWalkerParams()):
    """One substep of dt s for all M targets: new (pos, vel). Only `walking` targets move; every
    active target (walking or static) is an obstacle."""
    m = pos.shape[0]
    to_goal = goal - pos
    bearing = jnp.arctan2(to_goal[:, 1], to_goal[:, 0])
    cands, cost = candidate_velocities(bearing, desired_speed, p)  # (M, K, 2), (M, K)
    rel_pos = pos[:, None, None, :] - pos[None, None, :, :]  # (i, 1, j, 2)
    rel_vel = cands[:, :, None, :] - vel[None, None, :, :]  # (i, K, j, 2)
    ttc = time_to_collision(jnp.broadcast_to(rel_pos, rel_vel.shape), rel_vel, 2.0 * radius + p.clearance)
    other = active[None, :] & ~jnp.eye(m, dtype=bool)  # (i, j)
    ttc_min = jnp.min(jnp.where(other[:, None, :], ttc, jnp.inf), axis=-1)  # (i, K)
    cost = cost + p.w_collision * jnp.maximum(0.0, 1.0 - ttc_min / p.horizon_s)
    best = jnp.take_along_axis(cands, jnp.argmin(cost, axis=1)[:, None, None], axis=1)[:, 0]  # (M, 2)
    dv = best - vel
    dv_norm = jnp.sqrt(jnp.sum(dv * dv, -1, keepdims=True) + 1e-12)
    max_dv = p.accel * dt
    v = vel + jnp.where(dv_norm > max_dv, dv * max_dv / dv_norm, dv)
    v = jnp.where(walking[:, None], v, 0.0)
    return pos + dt * v, v

