"""Export scikit-learn's bundled 8x8 handwritten digits to `jaxclass/perception/digits.npz`.

    pip install scikit-learn && python scripts/export_digits.py

scikit-learn is needed here only (no download: the data ships inside scikit-learn); the package
reads the exported file. Split by image, per class: the first `--test-per-class` images of each
digit in a fixed random order (seed 0) are the test set (targets' digits in the simulator, the
pose library and every evaluation), the rest train the CNN. Values 0..16 as uint8.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parents[1] / "jaxclass" / "perception" / "digits.npz"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--test-per-class", type=int, default=60)
    args = ap.parse_args(argv)
    from sklearn.datasets import load_digits

    d = load_digits()
    images = np.rint(d.images).astype(np.uint8)  # (1797, 8, 8), 0..16
    labels = d.target.astype(np.uint8)
    order = np.random.default_rng(0).permutation(len(labels))
    test, train = [], []
    for c in range(10):
        idx = order[labels[order] == c]
        test.append(images[idx[:args.test_per_class]])
        train.extend(idx[args.test_per_class:].tolist())
    train = np.sort(np.asarray(train))
    np.savez_compressed(args.out, test_images=np.stack(test), train_images=images[train], train_labels=labels[train])
    print(f"wrote {args.out} ({args.out.stat().st_size / 1024:.0f} KiB): test {np.stack(test).shape} "
          f"(class, image, 8, 8), train {images[train].shape}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
