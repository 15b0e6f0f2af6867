"""Build an example pose library from the synthetic classifier model.

    python scripts/build_pose_library.py [--out pose_library.npz] [--n-d 57] [--n-b 61] [--n-o 73]

Grids: distance 1-15 m, bearing +-60 deg (wider than the camera's half field of view), relative
orientation -180..180 deg. Use it with `EnvParams(pose_library="pose_library.npz")`.
"""

import argparse

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.sim import EnvParams
from jaxclass.sim.classifier import ClassifierNoise, classify
from jaxclass.sim.drone import wrap_angle


def build_library(params, d_grid, b_grid, o_grid) -> dict:
    """A library from the synthetic model (no classifier errors, no occlusion) on the grids."""
    p = params.replace(max_targets=1, error_rate=0.0, pose_library="")
    c = p.num_classes

    def reading(d, b, o, cls):
        pos = jnp.stack([d * jnp.cos(b), d * jnp.sin(b)])[None]
        heading = wrap_angle(jnp.arctan2(-pos[0, 1], -pos[0, 0]) + o)[None]
        probs, _ = classify(jnp.zeros(2), jnp.asarray(0.0), pos, heading, cls[None], jnp.ones(1, bool),
                            ClassifierNoise(u=jnp.ones(1)), p)
        return probs[0]

    f = jax.jit(jax.vmap(jax.vmap(jax.vmap(jax.vmap(reading, (None, None, None, 0)), (None, None, 0, None)),
                                  (None, 0, None, None)), (0, None, None, None)))
    probs = f(jnp.asarray(d_grid, jnp.float32), jnp.asarray(b_grid, jnp.float32), jnp.asarray(o_grid, jnp.float32),
              jnp.arange(c))
    return {"probs": np.asarray(probs), "d_grid": np.asarray(d_grid, np.float32),
            "b_grid": np.asarray(b_grid, np.float32), "o_grid": np.asarray(o_grid, np.float32)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="pose_library.npz")
    ap.add_argument("--n-d", type=int, default=57)
    ap.add_argument("--n-b", type=int, default=61)
    ap.add_argument("--n-o", type=int, default=73)
    args = ap.parse_args(argv)
    lib = build_library(EnvParams(), np.linspace(1.0, 15.0, args.n_d), np.radians(np.linspace(-60, 60, args.n_b)),
                        np.radians(np.linspace(-180, 180, args.n_o)))
    np.savez_compressed(args.out, **lib)
    print(f"wrote {args.out}: probs {lib['probs'].shape}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
