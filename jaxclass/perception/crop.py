"""What the camera sees of each target: a fixed-size grey crop (S x S, `EnvParams.crop_px`) of the
drone's pinhole image around the digit painted on the target's front (issue 15; docs/perception.md).

Geometry (the simulator's own camera, `jaxclass.sim.camera`): the digit is a square of side 2r
(r = `target_radius`) on the front plate (the diametral plane perpendicular to the heading, as in
the synthetic model), centred at half the target's height. The crop is the square image window
centred on the projected digit centre whose side is the projected digit height `side_px` (image
px): so a frontal view fills the crop with the digit (up to scale), and seen at an angle theta the
digit's width shrinks by cos(theta) (foreshortening) while its height stays. Each crop pixel is a
camera ray cast onto the plate plane:
  - on the front side and inside the digit: ink (bilinear in the 8x8 image) over the plate's grey;
  - on the plate elsewhere, or from behind (no digit on the back): the plate's grey `PLATE`;
  - off the plate: background 0;
  - a ray blocked by another target's cylinder (`jaxclass.sim.occlusion`, exact per pixel: partial
    occlusion) sees that target's body, grey `PLATE`.
Distance: the crop resamples `side_px` image pixels into S, so the camera's blur (a Gaussian of
`camera_blur_px` image px) and its sensor noise (`sensor_noise`, std per image pixel) shrink by
S / side_px in crop pixels when close and grow to their full size far away. Never NaN: every
division is guarded; a digit behind the camera gives a zero crop and `valid = False`.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.sim.camera import camera_axes, camera_centre, project
from jaxclass.sim.occlusion import segment_hits_cylinder_xyz
from jaxclass.sim.params import EnvParams

PLATE = 0.2  # grey of the targets' bodies (ink is 1, background 0)
BLUR_TAPS = 3  # the Gaussian blur is exact within +-3 crop pixels of the centre of its kernel


def digit_centre(target_pos: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """World points (M, 3) at the centre of each target's digit (m)."""
    return jnp.concatenate([target_pos, jnp.full(target_pos.shape[:-1] + (1,), 0.5 * params.target_height)], -1)


def crop_windows(drone_pos, drone_yaw, target_pos, params: EnvParams):
    """(centre px (M, 2), side px (M,), valid (M,)): the crop window of each target's digit."""
    c = digit_centre(target_pos, params)
    dz = jnp.array([0.0, 0.0, params.target_radius])
    pts = jnp.stack([c, c + dz, c - dz], axis=1)  # centre, top, bottom of the digit
    px, depth = project(pts, drone_pos, drone_yaw, params)
    valid = jnp.all(depth > params.near_m, axis=-1)
    side = jnp.hypot(px[:, 1, 0] - px[:, 2, 0], px[:, 1, 1] - px[:, 2, 1])
    side = jnp.where(valid, jnp.clip(side, 1.0, 1e5), 1.0)
    centre = jnp.where(valid[:, None], jnp.clip(px[:, 0], -1e5, 1e5), 0.0)
    return centre, side, valid


def _bilinear(image: jnp.ndarray, row: jnp.ndarray, col: jnp.ndarray) -> jnp.ndarray:
    """Image (H, W) sampled at continuous (row, col) (pixel centres at k + 0.5), 0 outside."""
    h, w = image.shape
    y, x = row - 0.5, col - 0.5
    y0, x0 = jnp.floor(y), jnp.floor(x)
    fy, fx = y - y0, x - x0
    out = 0.0
    for dy, wy in ((0, 1.0 - fy), (1, fy)):
        for dx, wx in ((0, 1.0 - fx), (1, fx)):
            yi, xi = (y0 + dy).astype(jnp.int32), (x0 + dx).astype(jnp.int32)
            inside = (yi >= 0) & (yi < h) & (xi >= 0) & (xi < w)
            out = out + wy * wx * jnp.where(inside, image[jnp.clip(yi, 0, h - 1), jnp.clip(xi, 0, w - 1)], 0.0)
    return out


def _blur_matrix(sigma: jnp.ndarray, s: int) -> jnp.ndarray:
    """(S, S) row-normalised Gaussian of `sigma` crop pixels (zero outside +-BLUR_TAPS)."""
    i = jnp.arange(s, dtype=jnp.float32)
    d = i[:, None] - i[None, :]
    k = jnp.exp(-0.5 * (d / jnp.maximum(sigma, 1e-3)) ** 2) * (jnp.abs(d) <= BLUR_TAPS)
    return k / jnp.sum(k, axis=1, keepdims=True)


def render_crops(drone_pos, drone_yaw, target_pos, target_heading, digit_images, active, pixel_noise,
                 params: EnvParams, subjects=None):
    """Crops (K, S, S) float32 of the targets `subjects` (K,) indices (None: all M), with
    `digit_images` (M, 8, 8) ink in [0, 1] and `pixel_noise` (M, S, S) standard normals (or None:
    no sensor noise); world-frame inputs (m, rad). Every active target other than the subject
    itself can occlude it.

    Returns (crops, info) with info = {"side_px": (K,), "valid": (K,) digit in front of the camera,
    "plate_visible": (K,) fraction of crop pixels that see the target's own plate unoccluded}.
    """
    s = params.crop_px
    m = target_pos.shape[0]
    subjects = jnp.arange(m) if subjects is None else subjects
    blockers = target_pos
    target_pos, target_heading, digit_images = target_pos[subjects], target_heading[subjects], digit_images[subjects]
    pixel_noise = None if pixel_noise is None else pixel_noise[subjects]
    r, height = params.target_radius, params.target_height
    cam = camera_centre(drone_pos, params)
    right, down, optical = camera_axes(drone_yaw, params)
    centre, side, valid = crop_windows(drone_pos, drone_yaw, target_pos, params)
    g = (jnp.arange(s, dtype=jnp.float32) + 0.5) / s - 0.5
    u = centre[:, 0, None, None] + g[None, None, :] * side[:, None, None]  # (M, S, S): columns
    v = centre[:, 1, None, None] + g[None, :, None] * side[:, None, None]  # rows
    du, dv = (u - 0.5 * params.image_width) / params.focal_px, (v - 0.5 * params.image_height) / params.focal_px
    ray = [optical[i] + du * right[i] + dv * down[i] for i in range(3)]  # world ray direction per pixel
    ch, sh = jnp.cos(target_heading)[:, None, None], jnp.sin(target_heading)[:, None, None]
    tx, ty = target_pos[:, 0, None, None], target_pos[:, 1, None, None]
    denom = ray[0] * ch + ray[1] * sh  # ray . plate normal
    num = (tx - cam[0]) * ch + (ty - cam[1]) * sh  # (plate point - camera) . normal
    ok = jnp.abs(denom) > 1e-6
    t = jnp.where(ok, num / jnp.where(ok, denom, 1.0), -1.0)
    t = jnp.clip(t, -1.0, 1e4)
    hx, hy, hz = cam[0] + t * ray[0], cam[1] + t * ray[1], cam[2] + t * ray[2]
    lateral = (hx - tx) * (-sh) + (hy - ty) * ch  # along the plate, to the right of a frontal viewer
    on_plate = ok & (t > 0) & (jnp.abs(lateral) <= r) & (hz >= 0) & (hz <= height)
    facing = num < 0  # the camera is on the side the digit faces
    zc = 0.5 * height
    col = (lateral + r) / (2 * r) * digit_images.shape[-1]
    row = (zc + r - hz) / (2 * r) * digit_images.shape[-2]
    ink = jax.vmap(_bilinear)(digit_images, row, col)
    value = jnp.where(on_plate, PLATE + (1.0 - PLATE) * ink * facing, 0.0)
    # per-pixel occlusion: the segment camera -> plate point against every other active cylinder
    seg = [hx - cam[0], hy - cam[1], hz - cam[2]]
    blocked = segment_hits_cylinder_xyz(cam[0], cam[1], cam[2], seg[0][..., None], seg[1][..., None], seg[2][..., None],
                    blockers[None, None, None, :, 0], blockers[None, None, None, :, 1], r, height)
    others = active[None, :] & (jnp.arange(m)[None, :] != subjects[:, None])  # (K, M): [subject, blocker]
    blocked = jnp.any(blocked & others[:, None, None, :], axis=-1) & on_plate
    value = jnp.where(blocked, PLATE, value)
    inside = (u >= 0) & (u <= params.image_width) & (v >= 0) & (v <= params.image_height)
    value = jnp.where(inside, value, 0.0)  # beyond the image's edge the camera sees nothing
    # camera blur and sensor noise, in crop pixels (one crop pixel covers side_px / S image pixels)
    scale = s / side  # crop px per image px
    sigma = jnp.clip(params.camera_blur_px * scale, 0.3, 3.0)
    blur = jax.vmap(_blur_matrix, in_axes=(0, None))(sigma, s)
    value = jnp.einsum("mij,mjk,mlk->mil", blur, value, blur)
    if pixel_noise is not None:
        value = value + params.sensor_noise * jnp.minimum(scale, 1.0)[:, None, None] * pixel_noise
    value = jnp.where(valid[:, None, None], value, 0.0)
    visible = jnp.mean(on_plate & ~blocked, axis=(1, 2)) * valid
    return value.astype(jnp.float32), {"side_px": side, "valid": valid, "plate_visible": visible}
