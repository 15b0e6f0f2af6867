"""The black-box classifier of issue 15: a small CNN over a grey crop, as plain JAX functions over
a parameter pytree (no Flax, like `jaxclass.nets`).

    conv 3x3 (c1) - ReLU - max-pool 2 - conv 3x3 (c2) - ReLU - max-pool 2 - dense (hidden) - ReLU - dense (10 + 1)

Outputs: the ten digits and a last "no digit" class (the back of a target, an occluded or
unreadable plate): like a detector that reports no box, so that a view with nothing to read
gives no reading rather than a weak random one (`jaxclass.perception.reading`).

On a 16 x 16 crop, `CNNConfig`'s defaults: 16 and 32 channels, 64 hidden units, 0.37 M multiply-adds per crop;
the shipped weights are wider (32, 64, 128: 1.39 M; their config is stored with them). Trained
by `scripts/train_digit_cnn.py` on crops rendered from random viewpoints (`jaxclass.perception.crop`);
the shipped weights are `cnn_weights.npz` beside this file, their training record `cnn_weights.json`.
"""

from __future__ import annotations

import dataclasses
import functools
import json
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.files import ArtifactError, load_tree, read_meta
from jaxclass.validate import check_float, check_int

WEIGHTS_FILE = Path(__file__).with_name("cnn_weights.npz")


@dataclasses.dataclass(frozen=True)
class CNNConfig:
    crop_px: int = 16
    channels: tuple = (16, 32)
    hidden: int = 64
    num_classes: int = 10  # digits; the network has one more output, "no digit" (the last)
    # softmax temperature fitted on the calibration split (scripts/calibrate_digit_cnn.py;
    # jaxclass.perception.calibration); 1: uncalibrated. Used unless EnvParams.cnn_calibrated=False.
    temperature: float = 1.0

    def __post_init__(self):
        check_float(self, "temperature", 0.0, 1000.0, open_lo=True)
        check_int(self, "crop_px", 4, 128)
        check_int(self, "hidden", 1, 4096)
        check_int(self, "num_classes", 2, 1000)
        if len(self.channels) != 2 or any(not isinstance(c, int) or c < 1 for c in self.channels):
            raise ValueError(f"CNNConfig.channels must be two positive ints, got {self.channels!r}")
        if self.crop_px % 4:
            raise ValueError(f"CNNConfig.crop_px must be a multiple of 4 (two 2x poolings), got {self.crop_px}")


def init_cnn(key: jax.Array, config: CNNConfig = CNNConfig()) -> dict:
    """He-normal weights, zero biases."""
    c1, c2 = config.channels
    k1, k2, k3, k4 = jax.random.split(key, 4)
    flat = (config.crop_px // 4) ** 2 * c2
    he = lambda k, shape, fan_in: jax.random.normal(k, shape, jnp.float32) * jnp.sqrt(2.0 / fan_in)
    return {"conv1": {"w": he(k1, (3, 3, 1, c1), 9), "b": jnp.zeros(c1)},
            "conv2": {"w": he(k2, (3, 3, c1, c2), 9 * c1), "b": jnp.zeros(c2)},
            "dense": {"w": he(k3, (flat, config.hidden), flat), "b": jnp.zeros(config.hidden)},
            "out": {"w": he(k4, (config.hidden, config.num_classes + 1), config.hidden) * 0.1,
                    "b": jnp.zeros(config.num_classes + 1)}}


def _conv(x, p):
    y = jax.lax.conv_general_dilated(x, p["w"], (1, 1), "SAME", dimension_numbers=("NHWC", "HWIO", "NHWC"))
    return jax.nn.relu(y + p["b"])


def _pool(x):
    return jax.lax.reduce_window(x, -jnp.inf, jax.lax.max, (1, 2, 2, 1), (1, 2, 2, 1), "VALID")


def pool_by_reshape(x):
    """2x2 max-pooling (stride 2) of NHWC `x` as a reshape and a max: the same values as `_pool`
    (sides are even), in the ops ONNX exporters translate (`jaxclass.cli.export`'s detector; jax2onnx
    0.17 writes `_pool`'s reduce_window as a MaxPool onnxruntime refuses)."""
    n, h, w, c = x.shape
    return jnp.max(x.reshape(n, h // 2, 2, w // 2, 2, c), axis=(2, 4))


def cnn_logits(params: dict, crops: jnp.ndarray, pool=_pool) -> jnp.ndarray:
    """Logits (..., num_classes + 1) of crops (..., S, S), the last one "no digit"; any leading axes."""
    lead = crops.shape[:-2]
    x = crops.reshape((-1,) + crops.shape[-2:] + (1,))
    x = pool(_conv(x, params["conv1"]))
    x = pool(_conv(x, params["conv2"]))
    x = x.reshape(x.shape[0], -1)
    x = jax.nn.relu(x @ params["dense"]["w"] + params["dense"]["b"])
    return (x @ params["out"]["w"] + params["out"]["b"]).reshape(lead + (-1,))


def save_cnn(path, params: dict, config: CNNConfig, meta: dict) -> None:
    from jaxclass.files import save_tree
    from jaxclass.settings import to_dict

    save_tree(path, jax.tree_util.tree_map(np.asarray, params), dict(meta, config=to_dict(config)))


@functools.lru_cache(maxsize=4)
def load_cnn(path: str = "") -> tuple[dict, CNNConfig]:
    """(params as NumPy, config) of a weights file ("" = the shipped one), shape-checked; one-line
    `ArtifactError` for a missing, corrupted or mismatched file."""
    from jaxclass.settings import from_dict

    file = Path(path) if path else WEIGHTS_FILE
    meta = read_meta(file)
    try:
        config = from_dict(CNNConfig, meta.get("config", {}) if isinstance(meta, dict) else {})
    except (ValueError, TypeError) as err:
        raise ArtifactError(f"{file}: not CNN weights: {err}") from None
    params, _ = load_tree(file, init_cnn(jax.random.PRNGKey(0), config))
    return jax.tree_util.tree_map(np.asarray, params), config


def training_record(path: str = "") -> dict:
    """The metadata saved with the weights (accuracy, how they were trained)."""
    file = Path(path) if path else WEIGHTS_FILE
    side = file.with_suffix(".json")
    return json.loads(side.read_text()) if side.exists() else read_meta(file)
