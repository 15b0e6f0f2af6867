"""What the drone's CNN reads, drawn beside the top-down map (`python -m jaxclass.render
--observation-model cnn`): the crops of the targets it detects this step, nearest first, each
titled with the CNN's label and score and the true digit (green when right, red when wrong)."""

from __future__ import annotations

import functools

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.perception.crop import render_crops
from jaxclass.perception.digits import test_images
from jaxclass.perception.reading import cnn_probs, reading_from_probs
from jaxclass.sim import EnvParams
from jaxclass.sim.classifier import project_trapezoids

VIEW_SLOTS = 8  # crops drawn per frame


@functools.lru_cache(maxsize=4)
def _reader(params: EnvParams):
    def read(s, key):
        images = jnp.asarray(test_images())[s.target_class, s.target_image]
        noise = jax.random.normal(key, (params.max_targets, params.crop_px, params.crop_px))
        crops, info = render_crops(s.drone_pos, s.drone_yaw, s.target_pos, s.target_heading, images, s.active, noise,
                                   params)
        trap = project_trapezoids(s.drone_pos, s.drone_yaw, s.target_pos, s.target_heading, params)
        detected = s.active & trap.in_view & (trap.area >= params.min_area_px) & (info["plate_visible"] > 0)
        reading, detected = reading_from_probs(cnn_probs(crops, params), detected, params.num_classes,
                                                params.cnn_reading)
        return crops, reading, detected

    return jax.jit(read)


def camera_readings(state, params: EnvParams, key: jax.Array):
    """(crops (M, S, S), readings (M, C), detected (M,)) as NumPy, for one unbatched state."""
    s = jax.tree_util.tree_map(jnp.asarray, state)
    return tuple(np.asarray(x) for x in _reader(params)(s, key))


def draw_drone_view(axes, state, params: EnvParams, key: jax.Array) -> None:
    """Fill `axes` (a list of VIEW_SLOTS matplotlib axes) with the detected targets' crops."""
    crops, reading, detected = camera_readings(state, params, key)
    pos, drone = np.asarray(state["target_pos"]), np.asarray(state["drone_pos"])
    order = [j for j in np.argsort(np.linalg.norm(pos - drone, axis=-1)) if detected[j]][:len(axes)]
    truth = np.asarray(state["target_class"])
    for ax in axes:
        ax.clear()
        ax.axis("off")
    for ax, j in zip(axes, order):
        label, p = int(np.argmax(reading[j])), float(np.max(reading[j]))
        ax.imshow(crops[j], cmap="gray", vmin=0.0, vmax=1.0)
        ax.set_title(f"#{j}: {label} ({p:.2f}) true {truth[j]}", fontsize=7,
                     color="green" if label == truth[j] else "red")
