"""How consistent the CNN's mistakes are: per held-out digit image, the share of 10 noise draws
read right, frontal at 4 / 8 / 12 m and at 5 m, 30 and 50 deg (docs/perception.md).

    python docs/scripts/cnn_per_image_errors.py [WEIGHTS.npz ...]   (default: the shipped weights)
"""

import sys
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from train_digit_cnn import crops_at  # noqa: E402

from jaxclass.perception.cnn import cnn_logits, load_cnn  # noqa: E402
from jaxclass.perception.digits import test_images  # noqa: E402

for w in sys.argv[1:] or [""]:
    params, cfg = load_cnn(w)
    params = jax.tree_util.tree_map(jnp.asarray, params)
    test = jnp.asarray(test_images())
    imgs, labels = test.reshape(-1, 8, 8), np.repeat(np.arange(10), test.shape[1])
    logits = jax.jit(lambda c: cnn_logits(params, c))
    print(w or "shipped weights", cfg)
    for d, o in [(4, 0), (8, 0), (12, 0), (5, 30), (5, 50)]:
        right = np.stack([np.asarray(logits(crops_at(imgs, float(d), float(o), jax.random.PRNGKey(100 * d + o + k))))
                          [:, :10].argmax(-1) == labels for k in range(10)])
        per_img = right.mean(0)
        print(f"  {d} m, {o} deg: accuracy {100 * right.mean():.1f}%, images misread more often than not "
              f"{100 * np.mean(per_img < 0.5):.1f}%, every time {100 * np.mean(per_img == 0):.1f}%")
