"""Build a pose library (paper §VII-A) from the synthetic classifier model or from the CNN.

    python scripts/build_pose_library.py [--out pose_library.npz] [--n-d 57] [--n-b 61] [--n-o 73]
    python scripts/build_pose_library.py --source cnn --num-classes 10 --out cnn_library.npz

Grids: distance 1-15 m, bearing +-60 deg (wider than the camera's half field of view), relative
orientation -180..180 deg. Use it with `EnvParams(pose_library="pose_library.npz")` (and the
same `num_classes`).

With `--source cnn` each entry is the CNN observation model's reading (`jaxclass.perception`: the
camera's crop of a held-out digit, read by the shipped CNN) averaged over `--images` digits of the
class and sensor-noise draws, from exactly that pose, with no other target around. As in the
paper, a reading that names the wrong class is replaced by a uniform one before averaging ("we
monitor the output of the perception system to detect classification errors, and substitute them
by a uniform probability distribution"), so the library teaches where good views are, not the
CNN's mistakes; the evaluation with the CNN in the loop then meets those mistakes.
"""

import argparse

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.sim import EnvParams
from jaxclass.sim.classifier import classify
from jaxclass.sim.drone import wrap_angle


def build_library(params, d_grid, b_grid, o_grid) -> dict:
    """A library from the synthetic model (no classifier errors, no occlusion) on the grids."""
    p = params.replace(max_targets=1, error_rate=0.0, pose_library="")
    c = p.num_classes

    def reading(d, b, o, cls):
        pos = jnp.stack([d * jnp.cos(b), d * jnp.sin(b)])[None]
        heading = wrap_angle(jnp.arctan2(-pos[0, 1], -pos[0, 0]) + o)[None]
        probs, _ = classify(jnp.zeros(2), jnp.asarray(0.0), pos, heading, cls[None], jnp.ones(1, bool),
                            jnp.ones(1), p)
        return probs[0]

    f = jax.jit(jax.vmap(jax.vmap(jax.vmap(jax.vmap(reading, (None, None, None, 0)), (None, None, 0, None)),
                                  (None, 0, None, None)), (0, None, None, None)))
    probs = f(jnp.asarray(d_grid, jnp.float32), jnp.asarray(b_grid, jnp.float32), jnp.asarray(o_grid, jnp.float32),
              jnp.arange(c))
    return {"probs": np.asarray(probs), "d_grid": np.asarray(d_grid, np.float32),
            "b_grid": np.asarray(b_grid, np.float32), "o_grid": np.asarray(o_grid, np.float32)}


def build_cnn_library(params, d_grid, b_grid, o_grid, images_per_class: int, seed: int = 0) -> dict:
    """A library from the CNN observation model (see the module docstring)."""
    from jaxclass.perception.crop import render_crops
    from jaxclass.perception.digits import test_images
    from jaxclass.perception.reading import cnn_probs, reading_from_probs
    from jaxclass.sim.classifier import project_trapezoids

    p = params.replace(max_targets=1, pose_library="", observation_model="cnn")
    c = p.num_classes
    imgs = jnp.asarray(test_images()[:c, :images_per_class])  # (C, K, 8, 8)
    key = jax.random.PRNGKey(seed)

    def reading(d, b, o, cls, k, noise_key):
        pos = jnp.stack([d * jnp.cos(b), d * jnp.sin(b)])[None]
        heading = wrap_angle(jnp.arctan2(-pos[0, 1], -pos[0, 0]) + o)[None]
        noise = jax.random.normal(noise_key, (1, p.crop_px, p.crop_px))
        crops, info = render_crops(jnp.zeros(2), jnp.asarray(0.0), pos, heading, imgs[cls, k][None], jnp.ones(1, bool),
                                   noise, p)
        trap = project_trapezoids(jnp.zeros(2), jnp.asarray(0.0), pos, heading, p)
        detected = trap.in_view & (trap.area >= p.min_area_px) & (info["plate_visible"] > 0)
        r, det = reading_from_probs(cnn_probs(crops, p), detected, c)
        right = det & (jnp.argmax(r[0]) == cls)
        return jnp.where(right, r[0], 1.0 / c)

    def cell(d, b, o, i):
        ks = jax.random.split(jax.random.fold_in(key, i), c * images_per_class).reshape(c, images_per_class, -1)
        per = jax.vmap(lambda cls, kc: jax.vmap(lambda k, kk: reading(d, b, o, cls, k, kk))(
            jnp.arange(images_per_class), kc))(jnp.arange(c), ks)  # (C, K, C)
        return jnp.mean(per, axis=1)

    d_g, b_g, o_g = (jnp.asarray(g, jnp.float32) for g in (d_grid, b_grid, o_grid))
    nb, no = len(b_grid), len(o_grid)

    @jax.jit
    def row(i_d):
        idx = i_d * nb * no + jnp.arange(nb * no)
        bb, oo = jnp.meshgrid(b_g, o_g, indexing="ij")
        return jax.vmap(cell, in_axes=(None, 0, 0, 0))(d_g[i_d], bb.ravel(), oo.ravel(), idx).reshape(nb, no, c, c)

    probs = np.stack([np.asarray(row(i)) for i in range(len(d_grid))])
    return {"probs": probs, "d_grid": np.asarray(d_grid, np.float32),
            "b_grid": np.asarray(b_grid, np.float32), "o_grid": np.asarray(o_grid, np.float32)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="pose_library.npz")
    ap.add_argument("--n-d", type=int, default=57)
    ap.add_argument("--n-b", type=int, default=61)
    ap.add_argument("--n-o", type=int, default=73)
    ap.add_argument("--source", choices=("synthetic", "cnn"), default="synthetic")
    ap.add_argument("--num-classes", type=int, default=EnvParams().num_classes)
    ap.add_argument("--images", type=int, default=3, help="--source cnn: held-out digits averaged per class and pose")
    args = ap.parse_args(argv)
    grids = (np.linspace(1.0, 15.0, args.n_d), np.radians(np.linspace(-60, 60, args.n_b)),
             np.radians(np.linspace(-180, 180, args.n_o)))
    params = EnvParams(num_classes=args.num_classes)
    if args.source == "cnn":
        lib = build_cnn_library(params, *grids, images_per_class=args.images)
    else:
        lib = build_library(params, *grids)
    np.savez_compressed(args.out, **lib)
    print(f"wrote {args.out}: probs {lib['probs'].shape}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
