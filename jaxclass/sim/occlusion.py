"""Line of sight by ray casting against finite cylinders (paper §V-A).

A target is visible if the 3-D segment from the camera centre to the target's centre (at half its
height) misses every other active target's cylinder (radius r, from z = 0 to z = height).
"""

from __future__ import annotations

import jax.numpy as jnp

from jaxclass.sim.params import EnvParams


def segment_hits_cylinder(
    start: jnp.ndarray, end: jnp.ndarray, axis_xy: jnp.ndarray, radius: float, height: float
) -> jnp.ndarray:
    """Whether segments start->end (..., 3) cross vertical cylinders at axis_xy (..., 2).

    The segment is s in [0, 1]; inside the cylinder means horizontal distance <= radius and
    0 <= z <= height. Both conditions give an interval of s; the segment hits if the intervals
    and [0, 1] overlap. Inputs broadcast against each other.
    """
    return segment_hits_cylinder_xyz(
        start[..., 0], start[..., 1], start[..., 2],
        end[..., 0] - start[..., 0], end[..., 1] - start[..., 1], end[..., 2] - start[..., 2],
        axis_xy[..., 0], axis_xy[..., 1], radius, height,
    )


def segment_hits_cylinder_xyz(x0, y0, z0, dx, dy, dz, cx, cy, radius, height):
    """`segment_hits_cylinder` on separate components (they vectorise better on the CPU)."""
    fx, fy = x0 - cx, y0 - cy
    a = dx * dx + dy * dy
    b = 2.0 * (fx * dx + fy * dy)
    c = fx * fx + fy * fy - radius**2
    disc = b * b - 4.0 * a * c
    flat = a > 1e-12  # else the segment is vertical: inside the circle or not
    a_safe = jnp.where(flat, a, 1.0)
    sq = jnp.sqrt(jnp.maximum(disc, 0.0))
    s_lo = jnp.where(flat, (-b - sq) / (2 * a_safe), -jnp.inf)
    s_hi = jnp.where(flat, (-b + sq) / (2 * a_safe), jnp.inf)
    radial_ok = jnp.where(flat, disc >= 0, c <= 0)
    # height interval: z(s) = z0 + s dz in [0, height]
    slope = jnp.abs(dz) > 1e-12
    dz_safe = jnp.where(slope, dz, 1.0)
    t0, t1 = -z0 / dz_safe, (height - z0) / dz_safe
    z_lo = jnp.where(slope, jnp.minimum(t0, t1), -jnp.inf)
    z_hi = jnp.where(slope, jnp.maximum(t0, t1), jnp.inf)
    z_ok = slope | ((z0 >= 0) & (z0 <= height))
    lo = jnp.maximum(jnp.maximum(s_lo, z_lo), 0.0)
    hi = jnp.minimum(jnp.minimum(s_hi, z_hi), 1.0)
    return radial_ok & z_ok & (lo <= hi)


def line_of_sight(
    camera: jnp.ndarray, target_pos: jnp.ndarray, active: jnp.ndarray, params: EnvParams
) -> jnp.ndarray:
    """(M,) True where the ray camera -> target centre is blocked by no other active target.

    Pair [i, k] tests the ray to target i against the cylinder of target k.
    """
    m = target_pos.shape[0]
    tx, ty = target_pos[:, 0], target_pos[:, 1]
    hit = segment_hits_cylinder_xyz(
        camera[0], camera[1], camera[2],
        (tx - camera[0])[:, None], (ty - camera[1])[:, None], 0.5 * params.target_height - camera[2],
        tx[None, :], ty[None, :], params.target_radius, params.target_height,
    )
    blocker = active[None, :] & ~jnp.eye(m, dtype=bool)
    return ~jnp.any(hit & blocker, axis=1)
