"""Build an example pose library from the synthetic classifier model.

    python scripts/build_pose_library.py [--out pose_library.npz] [--n-d 57] [--n-b 61] [--n-o 73]

Grids: distance 1-15 m, bearing +-60 deg (wider than the camera's half field of view), relative
orientation -180..180 deg. Use it with `EnvParams(pose_library="pose_library.npz")`.
"""

import argparse

import numpy as np

from jaxclass.sim import EnvParams
from jaxclass.sim.pose_library import build_library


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
