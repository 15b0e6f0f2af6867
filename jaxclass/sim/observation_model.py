"""Observation models as plug-ins: how each target's reading (M, C) and its detected flag come
from the scene, chosen by `EnvParams.observation_model`.

An `ObservationModel` is a name, its `classify(inputs, params) -> (readings (M, C), detected (M,))`
over one frame (`ClassifierInput`: the drone's and targets' poses, classes, digit images, the
step's random draws and the projected trapezoids the simulator computes anyway), a
`check_params(params)` that raises a ValueError naming the `EnvParams` field it cannot read (run
when an `EnvParams` is built), a `check_files(params)` that loads its files before anything
compiles (one-line `jaxclass.files.ArtifactError`), and whether the step draws per-pixel sensor
noise for it. The simulator ships the paper's synthetic model (`jaxclass.sim.classifier`);
`jaxclass.perception` registers the CNN ("cnn") when the package is imported; `register` adds
one's own (then `EnvParams(observation_model="mine")`, `--env observation_model=mine`). A pose
library (`EnvParams.pose_library`, `jaxclass.sim.pose_library`) replaces whichever model it was
built from.

The simulator depends on this interface only, never on the modules that implement it.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable, NamedTuple


class ClassifierInput(NamedTuple):
    """One frame as an observation model sees it (world frame, m and rad)."""
    drone_pos: Any  # (3,)
    drone_yaw: Any  # ()
    target_pos: Any  # (M, 2)
    target_heading: Any  # (M,)
    target_class: Any  # (M,) int32, the true classes
    target_image: Any  # (M,) int32, which digit image of its class a target shows
    active: Any  # (M,) bool
    wrong_u: Any  # (M,) uniforms of this step (the synthetic model's misreads)
    pixel_noise: Any  # (M, S, S) standard normals or None (models with pixel_noise=True)
    trapezoid: Any  # jaxclass.sim.classifier.Trapezoid of every target's front plate


def _nothing(params) -> None:
    return None


@dataclasses.dataclass(frozen=True)
class ObservationModel:
    name: str
    classify: Callable  # (ClassifierInput, EnvParams) -> (readings (M, C), detected (M,) bool)
    check_params: Callable = _nothing  # (EnvParams) -> None or ValueError naming the field
    check_files: Callable = _nothing  # (EnvParams) -> None or ArtifactError / ValueError
    pixel_noise: bool = False  # the step draws (M, crop_px, crop_px) standard normals for it


_MODELS: dict[str, ObservationModel] = {}


def register(model: ObservationModel, replace: bool = False) -> ObservationModel:
    """Add `model` under `model.name` (a second model of the same name needs `replace=True`)."""
    if not isinstance(model, ObservationModel):
        raise TypeError(f"register takes an ObservationModel, got {type(model).__name__}")
    if model.name in _MODELS and not replace and _MODELS[model.name] is not model:
        raise ValueError(f"an observation model named {model.name!r} is registered already (replace=True to swap it)")
    _MODELS[model.name] = model
    return model


def names() -> tuple[str, ...]:
    """The registered models' names, in registration order."""
    return tuple(_MODELS)


def get(name: str) -> ObservationModel:
    if name not in _MODELS:
        raise ValueError(f"EnvParams.observation_model must be one of {sorted(_MODELS)}, got {name!r}")
    return _MODELS[name]
