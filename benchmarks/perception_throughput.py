"""Environment steps per second with the CNN in the loop against the synthetic model and the
pose library, side by side in one run (issue 15).

    python benchmarks/perception_throughput.py [--envs 64,1024] [--targets 1,12,40] [--library cnn_library.npz]
        [--cnn-weights other.npz,...]

`step_batch` random-action rollouts (`benchmarks/env_throughput.time_jax`, the same timing), with
`EnvParams(num_classes=10)` and observation_model "synthetic", "cnn" (every target's crop rendered
with per-pixel occlusion and read by the CNN inside the jitted step) and, with `--library`, the
pose library. Prints a table, writes `benchmarks/results/perception_throughput-<backend>.{json,txt}`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks import machine  # noqa: E402
from benchmarks.env_throughput import _ints, time_jax  # noqa: E402
from jaxclass.sim import EnvParams  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", type=_ints, default=[64, 1024])
    ap.add_argument("--targets", type=_ints, default=[1, 12, 40])
    ap.add_argument("--library", default="", help="a pose library .npz with 10 classes (scripts/build_pose_library.py)")
    ap.add_argument("--cnn-weights", default="",
                    help="comma-separated CNN weight files to time as more columns beside the shipped CNN's")
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args(argv)
    info = machine.describe()
    models = {"synthetic": {}, "cnn": {"observation_model": "cnn"}}
    if args.library:
        models["pose_library"] = {"pose_library": args.library}
    for w in [w for w in args.cnn_weights.split(",") if w]:
        models[f"cnn:{Path(w).stem}"] = {"observation_model": "cnn", "cnn_weights": w}
    lines = [f"machine: {machine.headline(info)}",
             f"{'targets':>7} {'envs':>6} " + " ".join(f"{k + '/s':>16}" for k in models) + f" {'cnn/synthetic':>14}"]
    print("\n".join(lines))
    rows = []
    for m in args.targets:
        for n in args.envs:
            rates = {k: time_jax(EnvParams(max_targets=m, min_targets=m, num_classes=10, **kw), n, args.seconds, True)
                     for k, kw in models.items()}
            rows.append({"targets": m, "num_envs": n, **{f"{k}_steps_per_s": v for k, v in rates.items()},
                         "cnn_over_synthetic": rates["cnn"] / rates["synthetic"]})
            line = f"{m:>7} {n:>6} " + " ".join(f"{v:>16,.0f}" for v in rates.values()) + \
                f" {rates['cnn'] / rates['synthetic']:>13.3f}x"
            lines.append(line)
            print(line, flush=True)
    path = machine.write_result(args.out, "perception_throughput", info, {"seconds_per_cell": args.seconds, "rows": rows},
                                text="\n".join(lines))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
