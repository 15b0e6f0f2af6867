"""The handwritten digits painted on the targets' fronts (8x8 images of scikit-learn's bundled
digits, exported once by `scripts/export_digits.py` to `digits.npz`, 45 KiB).

`test_images()` (10, 60, 8, 8) float32 in [0, 1], grouped by class: what the targets carry in the
simulator (target j of class c shows `test_images()[c, state.target_image[j]]`), what the pose
library is built from and what every evaluation sees. `train_set()` (1197 images): what the CNN
is trained on. The split is by image, so the CNN is always tested on digits it never saw.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

DIGITS_FILE = Path(__file__).with_name("digits.npz")
NUM_DIGITS = 10
INK_MAX = 16.0  # scikit-learn's digits are 0..16


@functools.lru_cache(maxsize=1)
def _load() -> dict:
    with np.load(DIGITS_FILE, allow_pickle=False) as f:
        return {k: f[k] for k in f.files}


def test_images() -> np.ndarray:
    """(10, K, 8, 8) float32 ink in [0, 1]: K held-out images per digit."""
    return (_load()["test_images"] / INK_MAX).astype(np.float32)


def train_set(split: str = "all", val_per_class: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """(N, 8, 8) float32 ink in [0, 1] and (N,) int32 labels: the CNN's training images.

    `split`: "all" (1197 images), or "val" (the last `val_per_class` images of each class, in the
    file's order: the calibration split, which neither trains the CNN nor is carried by a target)
    and "fit" (the rest: what the CNN trains on when it is calibrated)."""
    d = _load()
    images, labels = (d["train_images"] / INK_MAX).astype(np.float32), d["train_labels"].astype(np.int32)
    if split == "all":
        return images, labels
    if split not in ("fit", "val"):
        raise ValueError(f"train_set: split must be 'all', 'fit' or 'val', got {split!r}")
    val = np.zeros(len(labels), bool)
    for c in range(NUM_DIGITS):
        idx = np.flatnonzero(labels == c)
        if not 0 < val_per_class < len(idx):
            raise ValueError(f"train_set: val_per_class must be in [1, {len(idx) - 1}], got {val_per_class}")
        val[idx[-val_per_class:]] = True
    keep = val if split == "val" else ~val
    return images[keep], labels[keep]


def images_per_class() -> int:
    return int(_load()["test_images"].shape[1])
