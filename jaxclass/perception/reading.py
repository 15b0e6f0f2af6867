"""The CNN observation model (`EnvParams(observation_model="cnn")`): each target's crop rendered
from the drone's camera (`jaxclass.perception.crop`) is read by the CNN (`jaxclass.perception.cnn`),
inside the jitted step.

The reading follows the paper's rule for its learned detector (§VII-A): a target is detected when
its projected front plate is in view with area >= B_a (`min_area_px`, the synthetic model's
trapezoid) and some of its plate is unoccluded; the CNN's softmax over the episode's C classes
(digits 0..C-1) and its "no digit" output gives the top digit and its score p; the reading is p on
that digit and (1 - p) spread evenly over the others, and uniform when nothing is detected, when
"no digit" scores higher than the top digit (the detector reports no box) or p is below 1/C. There
is no `error_rate`: the CNN's own mistakes are the errors, and it can be confidently wrong.
"""

from __future__ import annotations

import functools

import jax
import jax.numpy as jnp

from jaxclass.files import ArtifactError
from jaxclass.perception.cnn import cnn_logits, load_cnn
from jaxclass.perception.crop import render_crops
from jaxclass.perception.digits import NUM_DIGITS, test_images
from jaxclass.sim.observation_model import ClassifierInput, ObservationModel, register
from jaxclass.sim.params import EnvParams
from jaxclass.validate import check_int


@functools.lru_cache(maxsize=4)
def _model(path: str, crop_px: int, num_classes: int):
    params, config = load_cnn(path)
    if config.crop_px != crop_px:
        raise ArtifactError(f"EnvParams.crop_px is {crop_px} but the CNN weights {path or '(shipped)'} read "
                         f"{config.crop_px} px crops")
    if config.num_classes < num_classes:
        raise ArtifactError(f"EnvParams.num_classes is {num_classes} but the CNN reads {config.num_classes} classes")
    return params, config.temperature


def check_cnn(params: EnvParams) -> None:
    """The CNN weights `params` name load and fit its crop size and class count (one-line errors)."""
    _model(params.cnn_weights, params.crop_px, params.num_classes)


def with_observation_model(env: EnvParams, model: str, num_classes: int | None = None) -> EnvParams:
    """`env` read by registered observation model `model`: the CNN drops any pose library and reads
    `num_classes` digits (default: all ten); any other model keeps `env`'s class count unless given one."""
    if model == "cnn":
        return env.replace(observation_model="cnn", pose_library="", num_classes=num_classes or 10)
    return env.replace(observation_model=model, num_classes=num_classes or env.num_classes)


def reading_from_probs(probs: jnp.ndarray, detected: jnp.ndarray, num_classes: int,
                       rule: str = "top") -> tuple[jnp.ndarray, jnp.ndarray]:
    """The reading of softmax outputs (M, C + 1), the last "no digit": (readings (M, C), detected (M,)).

    rule "top" (the paper's, §VII-A): the top digit's score p on it, (1 - p) spread evenly over the
    others; "softmax": the CNN's scores over the C digits, renormalised, so a reading split
    between two digits (a 3 that may be an 8) says so instead of weighing the confuser like every
    other digit. Either is uniform where nothing is detected, where "no digit" scores higher than
    the top digit, or where p is below 1/C."""
    c = num_classes
    digits, none = probs[:, :c], probs[:, c]
    p_top = jnp.max(digits, axis=-1)
    if rule == "softmax":
        reading = digits / jnp.maximum(jnp.sum(digits, axis=-1, keepdims=True), 1e-30)
    else:
        onehot = jax.nn.one_hot(jnp.argmax(digits, axis=-1), c)
        reading = onehot * p_top[:, None] + (1.0 - onehot) * ((1.0 - p_top) / (c - 1))[:, None]
    detected = detected & (p_top > none) & (p_top > 1.0 / c)
    return jnp.where(detected[:, None], reading, 1.0 / c), detected


def temperature(params: EnvParams) -> float:
    """The softmax temperature in effect: the weights' fitted calibration (`CNNConfig.temperature`,
    unless `EnvParams.cnn_calibrated` is False) times `EnvParams.cnn_temperature`."""
    fitted = _model(params.cnn_weights, params.crop_px, params.num_classes)[1]
    return (fitted if params.cnn_calibrated else 1.0) * params.cnn_temperature


def cnn_probs(crops: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """Softmax (M, C + 1) of the CNN over the episode's C digits and "no digit", for crops (M, S, S)."""
    weights = _model(params.cnn_weights, params.crop_px, params.num_classes)[0]
    logits = cnn_logits(weights, crops) / temperature(params)
    return jax.nn.softmax(jnp.concatenate([logits[..., :params.num_classes], logits[..., -1:]], -1), axis=-1)


def classify_cnn(drone_pos, drone_yaw, target_pos, target_heading, target_class, target_image, active, pixel_noise,
                 in_view_and_large, params: EnvParams):
    """Readings (M, C) and whether each carried evidence (M,); `in_view_and_large` (M,) is the
    detector's geometric test (centre in the image, plate area >= B_a)."""
    m, c = target_pos.shape[0], params.num_classes
    images = jnp.asarray(test_images())[target_class, target_image]
    # the detector reads the `cnn_max_reads` nearest candidates (in view, area >= B_a) of this frame
    candidate = active & in_view_and_large
    dist2 = jnp.sum((target_pos - drone_pos) ** 2, axis=-1)
    _, subjects = jax.lax.top_k(jnp.where(candidate, -dist2, -jnp.inf), min(params.cnn_max_reads, m))
    crops, info = render_crops(drone_pos, drone_yaw, target_pos, target_heading, images, active, pixel_noise, params,
                               subjects)
    detected = candidate[subjects] & (info["plate_visible"] > 0)
    reading, detected = reading_from_probs(cnn_probs(crops, params), detected, c, params.cnn_reading)
    return (jnp.full((m, c), 1.0 / c).at[subjects].set(reading), jnp.zeros(m, bool).at[subjects].set(detected))


def classify_frame(x: ClassifierInput, params: EnvParams):
    """The CNN as a `jaxclass.sim.observation_model.ObservationModel`: `classify_cnn` of one frame,
    detected where the plate's centre is in the image with area >= B_a."""
    trap = x.trapezoid
    return classify_cnn(x.drone_pos, x.drone_yaw, x.target_pos, x.target_heading, x.target_class, x.target_image,
                        x.active, x.pixel_noise, trap.in_view & (trap.area >= params.min_area_px), params)


def check_cnn_params(params: EnvParams) -> None:
    """Settings the CNN cannot read: a pose library beside it, more classes than digits."""
    if params.pose_library:
        raise ValueError("EnvParams.pose_library must be '' with observation_model='cnn' (the library "
                         "approximates a model; choose one)")
    check_int(params, "num_classes", 2, NUM_DIGITS)


CNN = register(ObservationModel("cnn", classify_frame, check_params=check_cnn_params, check_files=check_cnn,
                                pixel_noise=True))
