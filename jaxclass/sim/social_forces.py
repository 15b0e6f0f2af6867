"""Social-force pedestrian dynamics (Helbing & Molnar 1995), the paper's unseen target motion.

Pure functions over (positions, velocities, goals, desired speeds) of M walkers, used by the
simulator with `EnvParams(dynamics="social_forces")` (`jaxclass.sim.targets.move_walkers`). Per walker i:
    f_i = (v0_i e_i - v_i) / tau                                  driving, e_i toward the goal
        + sum_j w(e_i, -grad) * (-grad_r V(b_ij)),  V(b) = V0 exp(-b / sigma)     other walkers
        + sum_walls -grad_r U(r_iW),                U(r) = U0 exp(-r / R)         walls
with the elliptical b of Helbing & Molnar:  2 b = sqrt((|r| + |r - v_j dt_s e_j|)^2 - (v_j dt_s)^2),
r = x_i - x_j (b is taken between the bodies' surfaces, b - 2 radius with the targets' radius
`EnvParams.target_radius`: Helbing's pedestrians are points, our targets are cylinders),
field-of-view weight w = 1 inside 2 phi = 200 deg of the walking direction, else c = 0.5;
speed capped at 1.3 v0. Parameters: docs/dynamics.md.
"""

from __future__ import annotations

import dataclasses
import math

import jax
import jax.numpy as jnp


@dataclasses.dataclass(frozen=True)
class SocialForceParams:
    relaxation_s: float = 0.5  # tau
    v0: float = 2.1  # m^2/s^2, V0 of the walker-walker potential
    sigma: float = 0.3  # m
    u0: float = 10.0  # m^2/s^2, wall potential
    r_wall: float = 0.2  # m
    fov: float = math.radians(200.0)  # rad, full field of view 2 phi
    c_behind: float = 0.5  # weight outside the field of view
    speed_cap: float = 1.3  # x desired speed
    step_dt: float = 2.0  # s, dt_s in the elliptical b (Helbing & Molnar's value)


def _b(r, vj, ej, p: SocialForceParams):
    """Semi-minor axis b of the ellipse through r (2,), for a walker moving at speed vj along ej."""
    step = vj * p.step_dt
    n1 = jnp.sqrt(jnp.sum(r * r) + 1e-12)
    n2 = jnp.sqrt(jnp.sum((r - step * ej) ** 2) + 1e-12)
    return 0.5 * jnp.sqrt(jnp.maximum((n1 + n2) ** 2 - step**2, 1e-12))


def _pair_force(r, vj, ej, radius: float, p: SocialForceParams):
    """-grad_r V(b(r)) (2,), b measured between the surfaces of two bodies of `radius` m."""
    return -jax.grad(lambda rr: p.v0 * jnp.exp(-(_b(rr, vj, ej, p) - 2.0 * radius) / p.sigma))(r)


def forces(pos, vel, goal, desired_speed, active, arena_size: float, radius: float,
           p: SocialForceParams = SocialForceParams()):
    """Total social force (M, 2) on every walker (m/s^2) of `radius` m; zero for inactive or static ones."""
    m = pos.shape[0]
    to_goal = goal - pos
    e = to_goal / jnp.sqrt(jnp.sum(to_goal**2, -1, keepdims=True) + 1e-12)
    f_drive = (desired_speed[:, None] * e - vel) / p.relaxation_s
    speed = jnp.sqrt(jnp.sum(vel**2, -1) + 1e-12)
    heading = jnp.where(speed[:, None] > 1e-3, vel / speed[:, None], e)
    r = pos[:, None, :] - pos[None, :, :]  # (M, M, 2): x_i - x_j
    pair = jax.vmap(jax.vmap(_pair_force, in_axes=(0, None, None, None, None)), in_axes=(0, 0, 0, None, None))
    # pair[j][i] layout: vmap over j outside, i inside
    f = pair(jnp.swapaxes(r, 0, 1), speed, heading, radius, p)  # (j, i, 2)
    f = jnp.swapaxes(f, 0, 1)  # (i, j, 2): force on i from j
    # field of view: is -f (the direction of j as the force points away from it) in front of i?
    cos_half = math.cos(0.5 * p.fov)
    fn = jnp.sqrt(jnp.sum(f * f, -1) + 1e-12)
    in_view = jnp.sum(heading[:, None, :] * (-f), -1) >= fn * cos_half
    w = jnp.where(in_view, 1.0, p.c_behind)
    valid = active[:, None] & active[None, :] & ~jnp.eye(m, dtype=bool)
    f_walkers = jnp.sum(jnp.where(valid[..., None], w[..., None] * f, 0.0), axis=1)
    # walls: distance to each of the four walls, force along the inward normal
    d = jnp.stack([pos[:, 0], arena_size - pos[:, 0], pos[:, 1], arena_size - pos[:, 1]], -1)
    mag = (p.u0 / p.r_wall) * jnp.exp(-jnp.maximum(d, 0.0) / p.r_wall)
    f_walls = jnp.stack([mag[:, 0] - mag[:, 1], mag[:, 2] - mag[:, 3]], -1)
    return jnp.where(active[:, None], f_drive + f_walkers + f_walls, 0.0)


def social_step(pos, vel, goal, desired_speed, active, dt: float, arena_size: float, radius: float,
                p: SocialForceParams = SocialForceParams()):
    """Semi-implicit Euler step of dt s: new (pos, vel), speed capped at speed_cap x desired."""
    acc = forces(pos, vel, goal, desired_speed, active, arena_size, radius, p)
    v = vel + dt * acc
    cap = p.speed_cap * desired_speed[:, None]
    s = jnp.sqrt(jnp.sum(v * v, -1, keepdims=True) + 1e-12)
    v = jnp.where(s > cap, v * cap / s, v)
    v = jnp.where(active[:, None], v, 0.0)
    return pos + dt * v, v

