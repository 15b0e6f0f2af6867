"""Heat map of the classifier model's true-class probability over relative positions (cf. paper Fig. 3).

    python docs/scripts/observation_model_heatmap.py [--out docs/figures/observation_model.png]

The drone is at the origin of its body frame (x forward, y left) looking along +x; one target
stands at each grid point, turned away from facing the camera head-on by 0, 30, 60 and 90 deg.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import jax
import jax.numpy as jnp
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from jaxclass.sim import EnvParams  # noqa: E402
from jaxclass.sim.classifier import classify  # noqa: E402


def true_class_probability(params: EnvParams, xs: np.ndarray, ys: np.ndarray, turn: float) -> np.ndarray:
    """(len(ys), len(xs)) true-class probability of a lone target at body-frame (x, y) whose
    front is turned `turn` rad away from the direction facing the camera."""
    p = params.replace(max_targets=1, error_rate=0.0)

    def one(x, y):
        heading = jnp.pi + turn  # pi: facing back along -x, towards the drone
        probs, _ = classify(jnp.zeros(2), jnp.asarray(0.0), jnp.stack([x, y])[None], heading[None] * jnp.ones(1),
                            jnp.zeros(1, jnp.int32), jnp.ones(1, bool), jnp.ones(1), p)
        return probs[0, 0]

    gx, gy = jnp.meshgrid(jnp.asarray(xs), jnp.asarray(ys))
    return np.asarray(jax.jit(jax.vmap(jax.vmap(one)))(gx, gy))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent.parent / "figures" / "observation_model.png")
    args = ap.parse_args(argv)
    params = EnvParams()
    xs = np.linspace(0.0, 16.0, 321)
    ys = np.linspace(-10.0, 10.0, 401)
    turns = [0, 30, 60, 90]
    fig, axes = plt.subplots(1, len(turns), figsize=(4.2 * len(turns), 4.4), sharey=True, constrained_layout=True)
    probs = [true_class_probability(params, xs, ys, np.radians(deg)) for deg in turns]
    top = max(float(p.max()) for p in probs)
    for ax, deg, prob in zip(axes, turns, probs):
        im = ax.pcolormesh(xs, ys, prob, vmin=1.0 / params.num_classes, vmax=top, cmap="viridis", shading="auto")
        ax.set_title(f"front turned {deg} deg from the camera")
        ax.set_xlabel("forward x (m)")
        ax.set_aspect("equal")
        ax.plot([0], [0], marker=">", color="red", markersize=9)
        # an arrow showing the target's facing direction
        h = np.pi + np.radians(deg)
        ax.arrow(12.5, 7.5, 1.8 * np.cos(h), 1.8 * np.sin(h), width=0.15, color="white")
    axes[0].set_ylabel("left y (m)")
    fig.colorbar(im, ax=axes, shrink=0.8, label="true-class probability (2 classes)")
    fig.suptitle(f"Classifier model: drone at the origin, altitude {params.drone_altitude:g} m, "
                 f"camera pitch {np.degrees(params.camera_pitch):.0f} deg; white arrow: target facing")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
