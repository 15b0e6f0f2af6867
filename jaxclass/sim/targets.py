"""Target motion over one policy step: constant velocity with elastic rebounds (paper §V-B).

The step of dt seconds is split into `EnvParams.physics_substeps` substeps, each moving and then
resolving collisions (`jaxclass.sim.collisions`). Targets face their direction of motion; a static
target keeps the heading it was given at reset.
"""

from __future__ import annotations

import jax.numpy as jnp

from jaxclass.sim.collisions import physics_substep, separate
from jaxclass.sim.params import EnvParams
from jaxclass.sim import goal_walkers
from jaxclass.sim.randomize import goals_from_uniforms, reached
from jaxclass.sim.social_forces import social_step


def heading_of(vel: jnp.ndarray, previous: jnp.ndarray) -> jnp.ndarray:
    """Direction of motion (rad); the previous heading where the target (nearly) stands still."""
    speed2 = jnp.sum(vel**2, axis=-1)
    return jnp.where(speed2 > 1e-8, jnp.arctan2(vel[..., 1], vel[..., 0]), previous)


def move_targets(
    pos: jnp.ndarray,
    vel: jnp.ndarray,
    heading: jnp.ndarray,
    static: jnp.ndarray,
    active: jnp.ndarray,
    params: EnvParams,
) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """Advance all targets by dt: returns new positions (M, 2), velocities (M, 2), headings (M,)."""
    sub_dt = params.dt / params.physics_substeps

    # unrolled (physics_substeps is small and static): lets XLA fuse across substeps, which a
    # lax.scan would prevent (about 25% faster on the CPU)
    for _ in range(params.physics_substeps):
        pos, vel = physics_substep(pos, vel, static, active, sub_dt, params)
    return pos, vel, heading_of(vel, heading)


def move_walkers(
    pos: jnp.ndarray,
    vel: jnp.ndarray,
    heading: jnp.ndarray,
    goal: jnp.ndarray,
    desired_speed: jnp.ndarray,
    static: jnp.ndarray,
    active: jnp.ndarray,
    goal_u: jnp.ndarray,
    params: EnvParams,
):
    """Walkers to random goals over dt (docs/dynamics.md): `physics_substeps` substeps of social
    forces (`EnvParams.dynamics="social_forces"`) or of the goal walkers' velocity choice
    ("goal_walkers"), each followed by walls and overlap resolved as for constant velocity (a safety net: the forces
    keep walkers apart). A walker within goal_radius of its goal gets a new one from `goal_u`.
    Returns (pos, vel, heading, goal)."""
    walking = active & ~static
    sub_dt = params.dt / params.physics_substeps
    lo, hi = params.target_radius, params.arena_size - params.target_radius
    for _ in range(params.physics_substeps):
        if params.dynamics == "goal_walkers":
            pos, vel = goal_walkers.walker_step(pos, vel, goal, desired_speed, walking, active, sub_dt,
                                                params.target_radius, params.walkers)
        else:
            pos, vel = social_step(pos, vel, goal, desired_speed, walking, sub_dt, params.arena_size,
                                   params.target_radius, params.social)
        clipped = jnp.clip(pos, lo, hi)
        vel = jnp.where(clipped != pos, 0.0, vel)  # pressed against a wall: stop that component
        pos = separate(clipped, static, active, params)
    arrived = reached(pos, goal, params.goal_radius)
    goal = jnp.where((walking & arrived)[:, None], goals_from_uniforms(goal_u, params), goal)
    return pos, vel, heading_of(vel, heading), goal
