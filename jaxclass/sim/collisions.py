"""Elastic rebounds of cylinder targets against each other and against the arena walls.

All targets have equal mass; a static target has infinite mass (a fixed obstacle). Per substep:
  1. walls: a target past a wall is mirrored back and its normal velocity flipped;
  2. pairs: every target picks its deepest approaching contact; pairs that pick each other
     exchange the normal components of their velocities (moving-moving) or the moving one is
     reflected (moving-static). The chosen pairs are disjoint, so each impulse is an exact
     two-body elastic collision: momentum and kinetic energy are conserved to float precision.
     Contacts not chosen this substep are resolved in the next one.
  3. separation: a few Jacobi passes push overlapping pairs apart along their normal (half each,
     or all of it for the moving one against a static target), staying inside the walls.
Inactive (padded) slots take part in none of it.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.sim.params import EnvParams


def _pair_geometry(pos: jnp.ndarray) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """Unit normal components nx, ny from j to i and centre distance, each (M, M), in m.

    Kept as separate x / y arrays: a trailing axis of 2 vectorises badly on the CPU.
    """
    dx = pos[:, None, 0] - pos[None, :, 0]
    dy = pos[:, None, 1] - pos[None, :, 1]
    d2 = dx * dx + dy * dy + 1e-12
    inv = jax.lax.rsqrt(d2)  # one rsqrt instead of a sqrt and a division
    return dx * inv, dy * inv, d2 * inv


def _pair_mask(active: jnp.ndarray) -> jnp.ndarray:
    m = active.shape[0]
    return active[:, None] & active[None, :] & ~jnp.eye(m, dtype=bool)


def rebound_walls(
    pos: jnp.ndarray, vel: jnp.ndarray, active: jnp.ndarray, params: EnvParams
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Mirror targets that crossed a wall back inside and flip their normal velocity."""
    lo = params.target_radius
    hi = params.arena_size - params.target_radius
    below, above = pos < lo, pos > hi
    new_pos = jnp.where(below, 2 * lo - pos, jnp.where(above, 2 * hi - pos, pos))
    new_pos = jnp.clip(new_pos, lo, hi)  # a mirror image past the other wall cannot happen at
    # realistic speeds; the clip keeps the state valid if it does
    new_vel = jnp.where((below & (vel < 0)) | (above & (vel > 0)), -vel, vel)
    keep = ~active[:, None]
    return jnp.where(keep, pos, new_pos), jnp.where(keep, vel, new_vel)


def rebound_pairs(
    pos: jnp.ndarray, vel: jnp.ndarray, static: jnp.ndarray, active: jnp.ndarray, params: EnvParams,
    geometry: tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray] | None = None,
) -> jnp.ndarray:
    """New velocities after the elastic collisions of mutually chosen, disjoint contact pairs."""
    nx, ny, dist = _pair_geometry(pos) if geometry is None else geometry
    vx, vy = vel[:, 0], vel[:, 1]
    v_rel_n = (vx[:, None] - vx[None, :]) * nx + (vy[:, None] - vy[None, :]) * ny  # < 0: approaching
    depth = 2.0 * params.target_radius - dist
    contact = _pair_mask(active) & (depth > 0) & (v_rel_n < 0) & ~(static[:, None] & static[None, :])
    score = jnp.where(contact, depth, -jnp.inf)
    # j is i's deepest approaching contact and i is j's. contact and score are symmetric
    # (depth and v_rel_n are), so j's best is the column maximum = row maximum of j: masks and
    # broadcasts instead of argmax, gathers or a transpose, all slow under vmap on the CPU.
    # Exact ties in depth have probability zero.
    best = jnp.max(score, axis=1)
    # the partner may be static, I may not (a static target's velocity stays 0)
    mutual = contact & (score >= best[:, None]) & (score >= best[None, :]) & ~static[:, None]
    # Equal masses: swap normal components (dv = -vn n). Against a static partner: reflect (-2 vn n).
    imp = jnp.where(mutual, jnp.where(static[None, :], 2.0, 1.0) * v_rel_n, 0.0)
    return vel - jnp.stack([jnp.sum(imp * nx, axis=1), jnp.sum(imp * ny, axis=1)], axis=-1)


def separate(
    pos: jnp.ndarray, static: jnp.ndarray, active: jnp.ndarray, params: EnvParams,
    geometry: tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray] | None = None,
) -> jnp.ndarray:
    """Push overlapping active pairs apart (`separation_iters` Jacobi passes), never moving
    static targets. `geometry` of `pos`, if given, saves the first pass its distances."""
    lo = params.target_radius
    hi = params.arena_size - params.target_radius
    movable = active & ~static
    # share of an overlap that i takes: 1/2 if both move, all of it against a static partner
    share = jnp.where(_pair_mask(active), jnp.where(movable[None, :], 0.5, 1.0), 0.0) * movable[:, None]

    def one_pass(p, geo):
        nx, ny, dist = geo
        push = share * jnp.maximum(2.0 * params.target_radius - dist, 0.0) * 1.001
        moved = p + jnp.stack([jnp.sum(push * nx, axis=1), jnp.sum(push * ny, axis=1)], axis=-1)
        return jnp.where(movable[:, None], jnp.clip(moved, lo, hi), p)

    for k in range(params.separation_iters):
        pos = one_pass(pos, geometry if (k == 0 and geometry is not None) else _pair_geometry(pos))
    return pos


def physics_substep(
    pos: jnp.ndarray,
    vel: jnp.ndarray,
    static: jnp.ndarray,
    active: jnp.ndarray,
    dt: float,
    params: EnvParams,
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Move for `dt` seconds at constant velocity, then resolve walls, collisions, overlap."""
    moving = (active & ~static)[:, None]
    pos = jnp.where(moving, pos + vel * dt, pos)
    pos, vel = rebound_walls(pos, vel, moving[:, 0], params)
    geometry = _pair_geometry(pos)
    vel = rebound_pairs(pos, vel, static, active, params, geometry)
    pos = separate(pos, static, active, params, geometry)
    return pos, vel
