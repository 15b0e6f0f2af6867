"""Convert a run folder of an older jaxclass (checkpoint.pkl, policy.pkl) to the data-only format.

    python scripts/convert_pickle.py RUN_DIR [RUN_DIR ...]

WARNING: this unpickles the old files, and unpickling runs whatever code a pickle holds. Use it
only on run folders you trained yourself; never on one you downloaded. Writes checkpoint.npz and
policy.npz beside the old files (which it leaves in place).
"""

import argparse
import pickle
import sys
from pathlib import Path

import jax
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from jaxclass.files import FORMAT, META, atomic_write  # noqa: E402
from jaxclass.policies import save_policy  # noqa: E402


def convert_checkpoint(old: Path, new: Path) -> None:
    payload = pickle.loads(old.read_bytes())
    if payload.get("format") != 1:
        raise ValueError(f"{old}: not a format-1 jaxclass checkpoint")
    import json

    arrays = {f"{i:04d}": np.asarray(x) for i, x in enumerate(payload["leaves"])}
    header = {"format": FORMAT, "structure": payload["structure"], "meta": payload["meta"]}
    arrays[META] = np.frombuffer(json.dumps(header).encode(), np.uint8)
    atomic_write(new, lambda f: np.savez(f, **arrays))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", type=Path, nargs="+")
    args = ap.parse_args(argv)
    print("warning: unpickling old files runs any code they hold; only convert run folders you made yourself",
          file=sys.stderr)
    for run in args.runs:
        done = []
        if (run / "policy.pkl").exists():
            saved = pickle.loads((run / "policy.pkl").read_bytes())
            save_policy(run / "policy.npz", saved["network"], saved["obs_dim"],
                        jax.tree_util.tree_map(np.asarray, saved["params"]))
            done.append("policy.npz")
        if (run / "checkpoint.pkl").exists():
            convert_checkpoint(run / "checkpoint.pkl", run / "checkpoint.npz")
            done.append("checkpoint.npz")
        print(f"{run}: wrote {', '.join(done) or 'nothing (no .pkl files)'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
