"""The black-box classifier model driven by each target's projected trapezoid (paper §V-A).

Formulas and the picture are in `docs/observation_model.md`. In short, for target j:
  - the front half of the cylinder is represented by its diametral rectangle, 2r wide and
    `target_height` tall, perpendicular to the heading; its 4 corners project to a trapezoid;
  - area A (px^2, shoelace) and skew k = |h_left - h_right| / width (the two vertical sides'
    pixel lengths over the distance between their midpoints) drive the evidence
        e = min(1, A / A_ref) * exp(-skew_gain * k) * (1 if the trapezoid fits the image
                                                       else outside_penalty);
  - the reading puts p = 1/C + (p_max - 1/C) e on one class and spreads 1 - p evenly; that class
    is the true one, or with probability `error_rate` a wrong one (uniform over the others);
  - seen from behind, out of view, occluded, inactive or A < min_area: uniform.
"""

from __future__ import annotations

import chex
import jax
import jax.numpy as jnp

from jaxclass.files import ArtifactError
from jaxclass.sim import observation_model
from jaxclass.sim.camera import camera_centre, in_image, project
from jaxclass.sim.observation_model import ClassifierInput, ObservationModel
from jaxclass.sim.occlusion import line_of_sight
from jaxclass.sim.params import EnvParams
from jaxclass.sim.pose_library import classify_library, load_library


@chex.dataclass
class Trapezoid:
    """Projected front plate of every target and the geometric tests on it."""

    area: chex.Array  # (M,) px^2
    skew: chex.Array  # (M,) dimensionless, 0 for a frontal view
    fits: chex.Array  # (M,) bool, all four corners in front of the camera and inside the image
    in_view: chex.Array  # (M,) bool, the centre is in front of the camera and inside the image
    facing: chex.Array  # (M,) bool, the camera is on the side the class marks face


def wrong_class_offset(u: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """Offset in [1, C-1] of the wrong class, uniform given u < error_rate (reuses the draw)."""
    frac = u / jnp.maximum(params.error_rate, 1e-12)
    return 1 + jnp.clip(jnp.floor(frac * (params.num_classes - 1)), 0, params.num_classes - 2).astype(jnp.int32)


def front_plate_corners(pos: jnp.ndarray, heading: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """World corners (M, 4, 3) of each target's front plate, in polygon order: the two bottom
    corners, then the two top ones above them in reverse order."""
    side = jnp.stack([-jnp.sin(heading), jnp.cos(heading)], axis=-1) * params.target_radius
    left, right = pos - side, pos + side
    z0 = jnp.zeros(pos.shape[:-1] + (1,))
    z1 = z0 + params.target_height
    return jnp.stack(
        [
            jnp.concatenate([left, z0], -1),
            jnp.concatenate([right, z0], -1),
            jnp.concatenate([right, z1], -1),
            jnp.concatenate([left, z1], -1),
        ],
        axis=-2,
    )


def project_trapezoids(
    drone_pos: jnp.ndarray,
    drone_yaw: jnp.ndarray,
    target_pos: jnp.ndarray,
    target_heading: jnp.ndarray,
    params: EnvParams,
) -> Trapezoid:
    """Project every target's front plate (world frame inputs, m and rad)."""
    px, depth = project(front_plate_corners(target_pos, target_heading, params), drone_pos, drone_yaw, params)
    u = [px[:, k, 0] for k in range(4)]  # per corner, (M,) each: written out for the CPU
    v = [px[:, k, 1] for k in range(4)]
    area = 0.5 * jnp.abs(sum(u[k] * v[(k + 1) % 4] - u[(k + 1) % 4] * v[k] for k in range(4)))
    h_left = jnp.hypot(u[3] - u[0], v[3] - v[0])
    h_right = jnp.hypot(u[2] - u[1], v[2] - v[1])
    width = 0.5 * jnp.hypot(u[2] + u[1] - u[3] - u[0], v[2] + v[1] - v[3] - v[0])
    skew = jnp.abs(h_left - h_right) / jnp.maximum(width, 1.0)
    front = jnp.all(depth > params.near_m, axis=-1)
    fits = front & jnp.all(in_image(px, params), axis=-1)
    centre = jnp.concatenate([target_pos, jnp.full(target_pos.shape[:-1] + (1,), 0.5 * params.target_height)], -1)
    c_px, c_depth = project(centre, drone_pos, drone_yaw, params)
    in_view = (c_depth > params.near_m) & in_image(c_px, params)
    facing = ((drone_pos[0] - target_pos[:, 0]) * jnp.cos(target_heading)
              + (drone_pos[1] - target_pos[:, 1]) * jnp.sin(target_heading)) > 0
    # A plate with a corner behind the camera has no meaningful area.
    area = jnp.where(front, area, 0.0)
    skew = jnp.where(front, skew, 0.0)
    return Trapezoid(area=area, skew=skew, fits=fits, in_view=in_view, facing=facing)


def evidence(trap: Trapezoid, params: EnvParams) -> jnp.ndarray:
    """Evidence e in [0, 1] of each trapezoid (before visibility checks)."""
    e = jnp.minimum(trap.area / params.area_ref_px, 1.0) * jnp.exp(-params.skew_gain * trap.skew)
    return e * jnp.where(trap.fits, 1.0, params.outside_penalty)


def check_observation_files(params: EnvParams) -> None:
    """Load the files the observation model reads (pose library, CNN weights) and check them
    against `params`, so that a command line fails with one line before compiling anything
    (`jaxclass.files.ArtifactError`, or ValueError for a class-count or crop-size mismatch)."""
    if params.pose_library:
        lib = load_library(params.pose_library)
        if lib["probs"].shape[-1] != params.num_classes:
            raise ArtifactError(f"EnvParams.pose_library {params.pose_library} has {lib['probs'].shape[-1]} classes, "
                                f"num_classes is {params.num_classes}")
    observation_model.get(params.observation_model).check_files(params)


def classify(
    drone_pos: jnp.ndarray,
    drone_yaw: jnp.ndarray,
    target_pos: jnp.ndarray,
    target_heading: jnp.ndarray,
    target_class: jnp.ndarray,
    active: jnp.ndarray,
    wrong_u: jnp.ndarray,
    params: EnvParams,
    target_image: jnp.ndarray | None = None,
    pixel_noise: jnp.ndarray | None = None,
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Classifier output (M, C) for every target and whether it produced evidence (M,) bool.
    `wrong_u` (M,) uniform in [0, 1): a reading points to a wrong class where it is below
    `error_rate` (`jaxclass.sim.env.StepNoise`)."""
    if params.pose_library:
        return classify_library(drone_pos, drone_yaw, target_pos, target_heading, target_class, active, params)
    trap = project_trapezoids(drone_pos, drone_yaw, target_pos, target_heading, params)
    image = jnp.zeros_like(target_class) if target_image is None else target_image
    inputs = ClassifierInput(drone_pos, drone_yaw, target_pos, target_heading, target_class, image, active, wrong_u,
                             pixel_noise, trap)
    return observation_model.get(params.observation_model).classify(inputs, params)


def classify_synthetic(x: ClassifierInput, params: EnvParams) -> tuple[jnp.ndarray, jnp.ndarray]:
    """The paper's synthetic model (module docstring): the trapezoid's evidence on the true class,
    or with probability `error_rate` on a wrong one."""
    c, trap = params.num_classes, x.trapezoid
    visible = line_of_sight(camera_centre(x.drone_pos, params), x.target_pos, x.active, params)
    detected = x.active & trap.in_view & trap.facing & visible & (trap.area >= params.min_area_px)
    p_top = 1.0 / c + (params.p_max - 1.0 / c) * evidence(trap, params)
    wrong = x.wrong_u < params.error_rate
    read_class = jnp.where(wrong, (x.target_class + wrong_class_offset(x.wrong_u, params)) % c, x.target_class)
    onehot = jax.nn.one_hot(read_class, c)
    probs = onehot * p_top[:, None] + (1.0 - onehot) * ((1.0 - p_top) / (c - 1))[:, None]
    probs = jnp.where(detected[:, None], probs, 1.0 / c)
    return probs, detected


SYNTHETIC = observation_model.register(ObservationModel("synthetic", classify_synthetic))
