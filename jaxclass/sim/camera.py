"""Pinhole camera on the drone (paper §V-A): focal 400 px, 640 x 480 px image.

The camera sits at (x, y, drone_altitude) and looks along the drone's yaw, tilted down by
`camera_pitch`. Image axes: u to the right, v downwards, principal point at the image centre.
"""

from __future__ import annotations

import jax.numpy as jnp

from jaxclass.sim.params import EnvParams


def camera_axes(yaw: jnp.ndarray, params: EnvParams) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """World-frame unit vectors (right, down, optical axis) of the camera, each (3,)."""
    c, s = jnp.cos(yaw), jnp.sin(yaw)
    cp, sp = jnp.cos(params.camera_pitch), jnp.sin(params.camera_pitch)
    forward = jnp.stack([c, s, 0.0])
    up = jnp.array([0.0, 0.0, 1.0])
    right = jnp.stack([s, -c, 0.0])
    optical = cp * forward - sp * up
    down = -(sp * forward + cp * up)
    return right, down, optical


def camera_centre(drone_pos: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """World-frame camera centre (3,) in m."""
    return jnp.concatenate([drone_pos, jnp.array([params.drone_altitude])])


def project(
    points: jnp.ndarray, drone_pos: jnp.ndarray, yaw: jnp.ndarray, params: EnvParams
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Pixel coordinates (..., 2) and depth along the optical axis (...,) in m of world points (..., 3).

    Points with depth below `near_m` get finite but meaningless pixels; callers mask them.
    """
    right, down, optical = camera_axes(yaw, params)
    cam = camera_centre(drone_pos, params)
    # components written out: contractions over a trailing axis of 3 vectorise badly on the CPU
    rx, ry, rz = (points[..., i] - cam[i] for i in range(3))
    depth = rx * optical[0] + ry * optical[1] + rz * optical[2]
    safe = jnp.where(depth > params.near_m, depth, 1.0)
    u = 0.5 * params.image_width + params.focal_px * (rx * right[0] + ry * right[1] + rz * right[2]) / safe
    v = 0.5 * params.image_height + params.focal_px * (rx * down[0] + ry * down[1] + rz * down[2]) / safe
    return jnp.stack([u, v], axis=-1), depth

def in_image(px: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """True where pixel coordinates (..., 2) lie inside the image."""
    u, v = px[..., 0], px[..., 1]
    return (u >= 0) & (u <= params.image_width) & (v >= 0) & (v <= params.image_height)
