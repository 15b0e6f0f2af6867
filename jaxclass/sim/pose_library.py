"""The second black-box observation model: a pose library (paper §VII-A).

A library maps a relative pose, on a regular grid of (distance d in m, bearing b in rad,
relative orientation o in rad), to the class distribution a real classifier gave for an image
of a target of each true class from that pose: an array `probs` (n_d, n_b, n_o, C, C), where
probs[i, j, k, c] is the reading for true class c. Inside the jitted step each target's pose is
snapped to the nearest grid point and the reading looked up; occlusion is ray-cast as before.
  d: horizontal distance drone -> target; b: bearing of the target in the drone frame (atan2 of
  its body-frame position); o: the target's facing relative to the direction target -> drone
  (0 = looking straight at the camera).
File format (.npz): `probs`, `d_grid`, `b_grid`, `o_grid` (each grid regular, increasing).
`scripts/build_pose_library.py` builds one from the synthetic model (its `build_library`) or from
the CNN observation model (`--source cnn`); the CNN-built one ships as
`EnvParams(pose_library="jaxclass:perception/cnn_library.npz", num_classes=10)`.
"""

from __future__ import annotations

import functools
import zipfile
from pathlib import Path

import jax.numpy as jnp
import numpy as np

from jaxclass.files import ArtifactError
from jaxclass.sim.camera import camera_centre
from jaxclass.sim.drone import rotate, wrap_angle
from jaxclass.sim.occlusion import line_of_sight


PACKAGE_PREFIX = "jaxclass:"  # "jaxclass:perception/cnn_library.npz": a file shipped inside the package
SHIPPED_CNN_LIBRARY = "jaxclass:perception/cnn_library.npz"  # built from the CNN (docs/perception.md)


def resolve_path(path: str) -> str:
    """A library path as given, or inside the installed package for a `jaxclass:` path."""
    if path.startswith(PACKAGE_PREFIX):
        return str(Path(__file__).resolve().parents[1] / path[len(PACKAGE_PREFIX):])
    return path


@functools.lru_cache(maxsize=8)
def load_library(path: str) -> dict:
    """Arrays of a library file (loaded once per path and process); a one-line `ArtifactError`
    for a missing, unreadable or malformed file (data only: no pickles)."""
    try:
        with np.load(resolve_path(path), allow_pickle=False) as f:
            lib = {k: np.asarray(f[k], np.float32) for k in ("probs", "d_grid", "b_grid", "o_grid")}
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as err:
        raise ArtifactError(f"EnvParams.pose_library {path}: not a readable pose library ({type(err).__name__}: "
                            f"{err})") from None
    n = lib["probs"].shape
    if lib["probs"].ndim != 5 or n[3] != n[4] or n[:3] != (len(lib["d_grid"]), len(lib["b_grid"]), len(lib["o_grid"])):
        raise ArtifactError(f"{path}: probs must be (n_d, n_b, n_o, C, C) matching the grids, got {n}")
    return lib


def relative_pose(drone_pos, drone_yaw, target_pos, target_heading):
    """(d, b, o) of every target, in m, rad, rad (see the module docstring)."""
    rel = rotate(target_pos - drone_pos, -drone_yaw)
    d = jnp.sqrt(jnp.sum(rel * rel, -1) + 1e-12)
    b = jnp.arctan2(rel[:, 1], rel[:, 0])
    to_drone = jnp.arctan2(drone_pos[1] - target_pos[:, 1], drone_pos[0] - target_pos[:, 0])
    return d, b, wrap_angle(target_heading - to_drone)


def _nearest(v, grid):
    step = (grid[-1] - grid[0]) / max(len(grid) - 1, 1)
    return jnp.clip(jnp.round((v - grid[0]) / step), 0, len(grid) - 1).astype(jnp.int32)


def classify_library(drone_pos, drone_yaw, target_pos, target_heading, target_class, active, params):
    """Readings (M, C) and whether each carried evidence (M,), from `params.pose_library`."""
    lib = load_library(params.pose_library)
    c = params.num_classes
    if lib["probs"].shape[-1] != c:
        raise ArtifactError(f"EnvParams.pose_library {params.pose_library} has {lib['probs'].shape[-1]} classes, "
                            f"num_classes is {c}")
    d, b, o = relative_pose(drone_pos, drone_yaw, target_pos, target_heading)
    inside = (d >= lib["d_grid"][0]) & (d <= lib["d_grid"][-1])
    i, j, k = _nearest(d, lib["d_grid"]), _nearest(b, lib["b_grid"]), _nearest(o, lib["o_grid"])
    probs = jnp.asarray(lib["probs"])[i, j, k, target_class]
    visible = line_of_sight(camera_centre(drone_pos, params), target_pos, active, params)
    detected = active & inside & visible & (jnp.max(probs, -1) > 1.0 / c + 1e-6)
    return jnp.where(detected[:, None], probs, 1.0 / c), detected
