"""Fit the CNN's softmax temperature on the calibration split and ship it with the weights.

    python scripts/calibrate_digit_cnn.py [--weights jaxclass/perception/cnn_weights.npz] [--crops 20000]
    python scripts/calibrate_digit_cnn.py --weights ALL.npz --temperature-from SIBLING.npz

Weights trained on every training image (`train_digit_cnn.py --val-per-class 0`) leave no
calibration split: `--temperature-from` then takes the temperature of a sibling trained by the
same recipe on the fit split and calibrated here (cross-fitting), and measures the ECE on held-out
crops as usual.

Crops are rendered as `scripts/train_digit_cnn.py` renders its training crops (random viewpoint,
distance 1.5-15 m, any orientation, up to three other targets, sensor noise; no jitter) and kept
where the detector would read them in the loop (centre in the image, projected plate area >= B_a).
The temperature is fitted by likelihood over all 11 outputs on crops of the calibration split
(`train_set("val")`: training-set images the CNN did not train on, carried by no target); the
expected calibration error of the *reading* (the top digit's score where the reading rule
reports a digit, right when that digit is the target's) is measured before and after on crops of
the held-out images the targets carry (`test_images`), with other keys. Writes the temperature
into the weights' config (`CNNConfig.temperature`), the record into their JSON, and the
reliability diagram to docs/figures/cnn_reliability.png.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from jaxclass.perception.calibration import expected_calibration_error, fit_temperature, nll, reliability  # noqa: E402
from jaxclass.perception.cnn import WEIGHTS_FILE, cnn_logits, load_cnn, save_cnn, training_record  # noqa: E402
from jaxclass.perception.crop import render_crops  # noqa: E402
from jaxclass.perception.reading import reading_from_probs  # noqa: E402
from jaxclass.perception.digits import test_images, train_set  # noqa: E402
from jaxclass.sim.classifier import project_trapezoids  # noqa: E402
from train_digit_cnn import ENV, M, pose  # noqa: E402

BINS = 10


def read_crops(key, images, labels, n: int, params):
    """Logits (N', 11) and labels (N',) (10 = "no digit") of the crops the detector would read."""
    @jax.jit
    def batch(k):
        def one(k):
            k_pose, k_img, k_noise = jax.random.split(k, 3)
            pos, heading, active, o = pose(k_pose)
            idx = jax.random.randint(k_img, (M,), 0, images.shape[0])
            noise = jax.random.normal(k_noise, (M, ENV.crop_px, ENV.crop_px))
            crops, info = render_crops(jnp.zeros(2), jnp.asarray(0.0), pos, heading, images[idx], active, noise, ENV)
            trap = project_trapezoids(jnp.zeros(2), jnp.asarray(0.0), pos, heading, ENV)
            readable = (jnp.abs(o) < 0.5 * np.pi) & (info["plate_visible"][0] > 0.3) & info["valid"][0]
            read = trap.in_view[0] & (trap.area[0] >= ENV.min_area_px) & (info["plate_visible"][0] > 0)
            return cnn_logits(params, crops[0]), jnp.where(readable, labels[idx[0]], 10), read
        return jax.vmap(one)(jax.random.split(k, 1000))
    out = [batch(jax.random.fold_in(key, i)) for i in range(-(-n // 1000))]
    logits, lab, read = (np.concatenate([np.asarray(o[j]) for o in out]) for j in range(3))
    return logits[read], lab[read]


def reading_confidence(logits, labels, t: float):
    """(score of the top digit, right) for the crops where the reading rule
    (`jaxclass.perception.reading.reading_from_probs`, ten digits) reports a digit."""
    probs = jax.nn.softmax(jnp.asarray(logits) / t, axis=-1)
    reading, reported = (np.asarray(a) for a in reading_from_probs(probs, jnp.ones(len(labels), bool), 10))
    return reading.max(-1)[reported], (reading.argmax(-1) == labels)[reported]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--weights", type=Path, default=WEIGHTS_FILE)
    ap.add_argument("--crops", type=int, default=20000, help="rendered crops per split (before the detector's test)")
    ap.add_argument("--val-per-class", type=int, help="default: the one the weights were trained with")
    ap.add_argument("--temperature-from", type=Path, metavar="SIBLING.npz",
                    help="take the temperature of these calibrated weights (same recipe, fit split) instead of fitting one")
    ap.add_argument("--figure", type=Path, default=ROOT / "docs" / "figures" / "cnn_reliability.png")
    args = ap.parse_args(argv)
    params, config = load_cnn(str(args.weights))
    record = training_record(str(args.weights))
    vpc = args.val_per_class or record.get("val_per_class") or 0
    if not vpc and args.temperature_from is None:
        raise SystemExit(f"{args.weights} was trained on every training image: no calibration split is left "
                         "(retrain with --val-per-class, or give --temperature-from SIBLING.npz)")
    test = test_images()
    test_x, test_y = jnp.asarray(test.reshape(-1, 8, 8)), jnp.repeat(jnp.arange(10), test.shape[1])
    params = jax.tree_util.tree_map(jnp.asarray, params)
    sibling = load_cnn(str(args.temperature_from))[1] if args.temperature_from is not None else None
    if sibling is not None and sibling.temperature == 1.0:
        raise SystemExit(f"--temperature-from {args.temperature_from}: those weights are not calibrated (T = 1)")
    lt, yt = read_crops(jax.random.PRNGKey(12), test_x, test_y, args.crops, params)
    if sibling is not None:
        t = float(sibling.temperature)
        source = training_record(str(args.temperature_from)).get("calibration", {}).get("fitted_on", "?")
        result = {"temperature": round(t, 4), "fitted_on": f"transferred from {args.temperature_from.name} (same "
                  f"recipe on the fit split, calibrated by this script): {source}", "held_out_crops": len(yt),
                  "bins": BINS}
    else:
        val_x, val_y = (jnp.asarray(a) for a in train_set("val", vpc))
        lv, yv = read_crops(jax.random.PRNGKey(11), val_x, val_y, args.crops, params)
        t = fit_temperature(lv, yv)
        result = {"temperature": round(t, 4), "fitted_on": f"{len(yv)} crops of the calibration split ({vpc} images "
                  "per class)", "nll_val": {"raw": nll(lv, yv, 1.0), "calibrated": nll(lv, yv, t)},
                  "held_out_crops": len(yt), "bins": BINS}
    fig_data = {}
    for name, temp in (("raw", 1.0), ("calibrated", t)):
        conf, right = reading_confidence(lt, yt, temp)
        result[f"ece_{name}"] = expected_calibration_error(conf, right, BINS)
        result[f"readings_{name}"] = int(len(conf))
        result[f"reading_accuracy_{name}"] = float(np.mean(right))
        result[f"readings_above_b_max_{name}"] = {"count": int(np.sum(conf > ENV.b_max)),
                                                  "accuracy": float(np.mean(right[conf > ENV.b_max]))
                                                  if np.any(conf > ENV.b_max) else None}
        fig_data[name] = reliability(conf, right, BINS)
    print(json.dumps(result, indent=1))
    save_cnn(args.weights, params, dataclasses.replace(config, temperature=t),
             dict(record, calibration=result))
    args.weights.with_suffix(".json").write_text(json.dumps(dict(record, calibration=result), indent=1))
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 4), constrained_layout=True)
    for ax, (name, r) in zip(axes, fig_data.items()):
        centres = 0.5 * (r["edges"][1:] + r["edges"][:-1])
        full = r["count"] > 0
        ax.bar(centres[full], r["accuracy"][full], width=1.0 / BINS, edgecolor="k", alpha=0.7, label="accuracy")
        ax.plot([0, 1], [0, 1], "k--", lw=1, label="calibrated")
        ax.plot(r["confidence"][full], r["accuracy"][full], "ro", ms=4, label="(mean score, accuracy)")
        ece = result[f"ece_{name}"]
        temp = 1.0 if name == "raw" else t
        ax.set_title(f"{name} (T = {temp:.2f}): ECE {100 * ece:.1f}%")
        ax.set_xlabel("score of the reading's top digit")
        ax.set_ylabel("fraction right")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.legend(loc="upper left", fontsize=8)
    fig.suptitle(f"CNN readings of held-out digits ({len(yt)} crops the detector reads)")
    args.figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.figure, dpi=100)
    print(f"T = {t:.3f}; wrote {args.weights} and {args.figure}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
