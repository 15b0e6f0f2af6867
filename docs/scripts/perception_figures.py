"""Figures of docs/perception.md: the same target seen from several viewpoints (with what the CNN
reads), and the shipped CNN's accuracy against distance and viewing angle.

    python docs/scripts/perception_figures.py   # writes docs/figures/digit_views.png, cnn_accuracy.png
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import jax
import jax.numpy as jnp
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
from jaxclass.perception.cnn import WEIGHTS_FILE, cnn_logits, load_cnn  # noqa: E402
from jaxclass.perception.crop import render_crops  # noqa: E402
from jaxclass.perception.digits import test_images  # noqa: E402
from jaxclass.sim import EnvParams  # noqa: E402

FIG = ROOT / "docs" / "figures"
P = EnvParams(max_targets=2, observation_model="cnn", num_classes=10)


def views() -> None:
    digit = jnp.asarray(test_images()[7, 3])
    params, _ = load_cnn()
    cases = [(3, 0, False), (8, 0, False), (13, 0, False), (6, 45, False), (6, 70, False), (6, 85, False),
             (6, 180, False), (8, 0, True)]
    fig, axes = plt.subplots(2, 4, figsize=(9, 5.2), constrained_layout=True)
    for ax, (d, a, occl) in zip(axes.ravel(), cases):
        pos = jnp.array([[20.0 + d, 25.0], [20.0 + d / 2, 25.0 + 0.55] if occl else [-50.0, -50.0]])
        heading = jnp.array([math.pi + math.radians(a), 0.0])
        noise = jax.random.normal(jax.random.PRNGKey(d * 100 + a), (2, 16, 16))
        crops, info = render_crops(jnp.array([20.0, 25.0]), jnp.asarray(0.0), pos, heading, jnp.stack([digit, digit]),
                                   jnp.array([True, occl]), noise, P)
        probs = np.asarray(jax.nn.softmax(cnn_logits(params, crops[:1])))[0]
        label = "no digit" if np.argmax(probs) == 10 else str(int(np.argmax(probs)))
        ax.imshow(np.asarray(crops[0]), cmap="gray", vmin=0, vmax=1)
        what = "half hidden by another target" if occl else ("from behind" if a == 180 else f"{a} deg")
        ax.set_title(f"{d} m, {what}\nCNN: {label} ({probs.max():.2f})", fontsize=8)
        ax.axis("off")
    fig.suptitle("The same target (digit 7, a held-out image) as the drone's camera sees it: 16 x 16 crops")
    fig.savefig(FIG / "digit_views.png", dpi=90)
    plt.close(fig)


def accuracy() -> None:
    rec = json.loads(WEIGHTS_FILE.with_suffix(".json").read_text())["test_accuracy"]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for ax, key, xlabel in ((axes[0], "by_distance_m", "horizontal distance (m), frontal view"),
                            (axes[1], "by_angle_deg_at_5m", "viewing angle from the digit's normal (deg), at 5 m")):
        x = [float(k) for k in rec[key]]
        acc = [100 * v[0] for v in rec[key].values()]
        none = [100 * v[1] for v in rec[key].values()]
        ax.plot(x, acc, "o-", label="accuracy over the 10 digits")
        ax.plot(x, none, "s--", label='mean "no digit" score')
        ax.axhline(10, color="grey", ls=":", lw=1)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("%")
        ax.set_ylim(0, 100)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="center left")
    fig.suptitle("Shipped CNN on the 600 held-out digits (one noisy crop each)")
    fig.savefig(FIG / "cnn_accuracy.png", dpi=90)
    plt.close(fig)


if __name__ == "__main__":
    FIG.mkdir(parents=True, exist_ok=True)
    views()
    accuracy()
    print(f"wrote {FIG / 'digit_views.png'} and {FIG / 'cnn_accuracy.png'}")
