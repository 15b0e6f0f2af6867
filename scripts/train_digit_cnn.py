"""Train the CNN of `EnvParams(observation_model="cnn")` on crops rendered from random viewpoints
and write `jaxclass/perception/cnn_weights.npz` (+ `.json`: how, and its accuracy).

    python scripts/train_digit_cnn.py [--steps 8000] [--channels 32,64] [--hidden 128] [--out PATH]

Each training crop is one target carrying a training-split digit (`jaxclass.perception.digits`)
seen by the simulator's camera (`jaxclass.perception.crop`) from a random viewpoint: horizontal
distance 1.5-15 m, bearing within the field of view, any orientation, up to three other targets
around it (partial occlusions), sensor noise. The label is the digit where the camera sees the
digit's side and at least 30% of the plate is unoccluded, elsewhere "no digit" (the CNN's 11th
output: there is nothing to read, and the reading rule then reports nothing). Cross-entropy, Adam.
Accuracy is then measured on the held-out digits (`test_images`) by distance and by angle.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import jax
import jax.numpy as jnp
import optax

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from jaxclass.perception.cnn import WEIGHTS_FILE, CNNConfig, cnn_logits, init_cnn, save_cnn  # noqa: E402
from jaxclass.perception.crop import render_crops  # noqa: E402
from jaxclass.perception.digits import test_images, train_set  # noqa: E402
from jaxclass.sim import EnvParams  # noqa: E402
from jaxclass.sim.drone import wrap_angle  # noqa: E402

M = 4  # the target read plus up to three others that may occlude it
ENV = EnvParams(max_targets=M, observation_model="cnn", num_classes=10)


def pose(key, d_range=(1.5, 15.0), o_range=math.pi):
    """World positions (M, 2), headings (M,), active (M,) for a drone at the origin facing +x."""
    k = jax.random.split(key, 6)
    half_fov = math.atan(0.5 * ENV.image_width / ENV.focal_px)
    d = jax.random.uniform(k[0], (), minval=d_range[0], maxval=d_range[1])
    b = jax.random.uniform(k[1], (), minval=-0.9 * half_fov, maxval=0.9 * half_fov)
    pos0 = jnp.stack([d * jnp.cos(b), d * jnp.sin(b)])
    o = jax.random.uniform(k[2], (), minval=-o_range, maxval=o_range)
    h0 = wrap_angle(jnp.arctan2(-pos0[1], -pos0[0]) + o)  # o = 0: facing the camera
    # others: near the line of sight or around the target, each present with probability 1/2
    frac = jax.random.uniform(k[3], (M - 1,), minval=0.2, maxval=1.3)
    lateral = jax.random.normal(k[4], (M - 1,)) * 1.0
    others = frac[:, None] * pos0[None] + lateral[:, None] * jnp.stack([-jnp.sin(b), jnp.cos(b)])[None]
    sep = jnp.linalg.norm(others - pos0[None], axis=-1) > 2 * ENV.target_radius + 0.05
    active = jnp.concatenate([jnp.ones(1, bool), (jax.random.uniform(k[5], (M - 1,)) < 0.5) & sep])
    heads = jax.random.uniform(jax.random.fold_in(key, 9), (M - 1,), minval=-math.pi, maxval=math.pi)
    return jnp.concatenate([pos0[None], others]), jnp.concatenate([h0[None], heads]), active, o


def jitter(key, image, rot_deg=12.0, scale=0.1, shift_px=0.6):
    """The 8x8 digit under a random small rotation, scale and shift (bilinear, ink 0 outside): more
    handwriting variety from few images (1,077 to train on)."""
    k = jax.random.split(key, 3)
    a = jnp.radians(jax.random.uniform(k[0], (), minval=-rot_deg, maxval=rot_deg))
    s = jax.random.uniform(k[1], (), minval=1.0 - scale, maxval=1.0 + scale)
    t = jax.random.uniform(k[2], (2,), minval=-shift_px, maxval=shift_px)
    r, c = jnp.meshgrid(jnp.arange(8.0) - 3.5, jnp.arange(8.0) - 3.5, indexing="ij")
    src_r = (jnp.cos(a) * r - jnp.sin(a) * c) / s + 3.5 + t[0]
    src_c = (jnp.sin(a) * r + jnp.cos(a) * c) / s + 3.5 + t[1]
    return jax.scipy.ndimage.map_coordinates(image, [src_r, src_c], order=1, mode="constant", cval=0.0)


def sample_batch(key, images, labels, batch: int, augment: bool = False):
    """Crops (B, S, S) of the target read and labels (B,): the digit, or 10 for "no digit". With
    `augment`, each digit is jittered (`jitter`) and the sensor noise scaled by U(0.6, 1.5)."""
    def one(k):
        k_pose, k_img, k_noise, k_aug = jax.random.split(k, 4)
        pos, heading, active, o = pose(k_pose)
        idx = jax.random.randint(k_img, (M,), 0, images.shape[0])
        noise = jax.random.normal(k_noise, (M, ENV.crop_px, ENV.crop_px))
        digits = images[idx]
        if augment:
            digits = jax.vmap(jitter)(jax.random.split(k_aug, M), digits)
            noise = noise * jax.random.uniform(jax.random.fold_in(k_aug, 1), (), minval=0.6, maxval=1.5)
        crops, info = render_crops(jnp.zeros(2), jnp.asarray(0.0), pos, heading, digits, active, noise, ENV)
        readable = (jnp.abs(o) < 0.5 * math.pi) & (info["plate_visible"][0] > 0.3) & info["valid"][0]
        return crops[0], jnp.where(readable, labels[idx[0]], 10)
    return jax.vmap(one)(jax.random.split(key, batch))


def crops_at(images, d, o_deg, key):
    """Crops (N, S, S) of `images` (N, 8, 8) seen alone, frontal bearing, at distance d and angle o."""
    n = images.shape[0]
    pos = jnp.zeros((n, M, 2)).at[:, 0].set(jnp.array([d, 0.0])).at[:, 1:].set(-50.0)
    heading = jnp.zeros((n, M)).at[:, 0].set(math.pi + math.radians(o_deg))
    active = jnp.zeros((n, M), bool).at[:, 0].set(True)
    imgs = jnp.zeros((n, M, 8, 8)).at[:, 0].set(images)
    noise = jax.random.normal(key, (n, M, ENV.crop_px, ENV.crop_px))
    crops, _ = jax.vmap(render_crops, in_axes=(None, None, 0, 0, 0, 0, 0, None))(
        jnp.zeros(2), jnp.asarray(0.0), pos, heading, imgs, active, noise, ENV)
    return crops[:, 0]


def accuracy_table(params, distances, angles, key) -> dict:
    """Top-1 accuracy over the ten digits on the held-out images (all 10 x K), by distance (frontal)
    and angle (at 5 m), with the mean softmax of "no digit"."""
    test = jnp.asarray(test_images())
    imgs = test.reshape((-1, 8, 8))
    labels = jnp.repeat(jnp.arange(10), test.shape[1])
    acc = jax.jit(lambda crops: jnp.mean(jnp.argmax(cnn_logits(params, crops)[:, :10], -1) == labels))
    conf = jax.jit(lambda crops: jnp.mean(jax.nn.softmax(cnn_logits(params, crops))[:, 10]))
    by_d = {f"{d:g}": [float(acc(crops_at(imgs, d, 0.0, jax.random.fold_in(key, i)))),
                       float(conf(crops_at(imgs, d, 0.0, jax.random.fold_in(key, i))))]
            for i, d in enumerate(distances)}
    by_o = {f"{o:g}": [float(acc(crops_at(imgs, 5.0, o, jax.random.fold_in(key, 100 + i)))),
                       float(conf(crops_at(imgs, 5.0, o, jax.random.fold_in(key, 100 + i))))]
            for i, o in enumerate(angles)}
    return {"by_distance_m": by_d, "by_angle_deg_at_5m": by_o}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=8000)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--lr", type=float, default=2e-3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=WEIGHTS_FILE)
    ap.add_argument("--channels", default="32,64", help="channels of the two conv layers")
    ap.add_argument("--hidden", type=int, default=128)
    ap.add_argument("--augment", action=argparse.BooleanOptionalAction, default=True,
                    help="jitter the digits and the sensor noise level (default on)")
    ap.add_argument("--val-per-class", type=int, default=20,
                    help="training images per class kept out for calibration (scripts/calibrate_digit_cnn.py); 0: none")
    args = ap.parse_args(argv)
    config = CNNConfig(crop_px=ENV.crop_px, channels=tuple(int(c) for c in args.channels.split(",")),
                       hidden=args.hidden)
    split = "fit" if args.val_per_class else "all"
    images, labels = (jnp.asarray(x) for x in train_set(split, args.val_per_class or 20))
    print(f"training on {len(labels)} images ({split} split), augment={args.augment}, {config}", flush=True)
    key = jax.random.PRNGKey(args.seed)
    params = init_cnn(jax.random.fold_in(key, 0), config)
    opt = optax.adam(optax.cosine_decay_schedule(args.lr, args.steps, 0.05))
    opt_state = opt.init(params)

    @jax.jit
    def update(params, opt_state, k):
        crops, target = sample_batch(k, images, labels, args.batch, args.augment)
        def loss_fn(p):
            logp = jax.nn.log_softmax(cnn_logits(p, crops))
            return -jnp.mean(jnp.take_along_axis(logp, target[:, None], -1))
        loss, g = jax.value_and_grad(loss_fn)(params)
        upd, opt_state = opt.update(g, opt_state, params)
        return optax.apply_updates(params, upd), opt_state, loss

    t0 = time.perf_counter()
    for step in range(1, args.steps + 1):
        params, opt_state, loss = update(params, opt_state, jax.random.fold_in(key, step))
        if step % 250 == 0 or step == 1:
            print(f"step {step:>5}/{args.steps}  loss {float(loss):.4f}  {time.perf_counter() - t0:6.0f} s", flush=True)
    wall = time.perf_counter() - t0
    table = accuracy_table(params, (2, 4, 6, 8, 10, 12, 14), (0, 15, 30, 45, 60, 75, 85, 120, 180),
                           jax.random.PRNGKey(1234))
    meta = {"command": "python scripts/train_digit_cnn.py " + " ".join(argv or sys.argv[1:]), "steps": args.steps,
            "batch": args.batch, "lr": args.lr, "seed": args.seed, "train_wall_s": round(wall, 1),
            "augment": args.augment, "split": split, "val_per_class": args.val_per_class,
            "env": {k: getattr(ENV, k) for k in ("crop_px", "camera_blur_px", "sensor_noise", "focal_px",
                                                 "drone_altitude", "camera_pitch", "target_radius")},
            "test_accuracy": table,
            "note": "[accuracy over the ten digits, mean 'no digit' softmax] on the 600 held-out digits, one crop "
                    "each with sensor noise; by distance: frontal views; by angle: at 5 m (180 = seen from behind)"}
    save_cnn(args.out, params, config, meta)
    args.out.with_suffix(".json").write_text(json.dumps(meta, indent=1))
    print(json.dumps(table, indent=1))
    print(f"wrote {args.out} ({args.out.stat().st_size / 1024:.0f} KiB), trained in {wall:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
