"""What the camera sees (`jaxclass.perception.crop`) against hand-worked cases, the shipped CNN's
accuracy, and the CNN observation model inside the simulator's step (issue 15)."""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import make_state
from jaxclass.perception import digits
from jaxclass.perception.cnn import cnn_logits, load_cnn
from jaxclass.perception.crop import PLATE, render_crops
from jaxclass.perception.reading import reading_from_probs
from jaxclass.sim import EnvParams, step
from jaxclass.sim.randomize import IMAGES_PER_CLASS
from jaxclass.cli import train as train_cli

# camera level with the digit's centre, optical axis horizontal: the plate maps affinely onto the image
LEVEL = EnvParams(max_targets=3, observation_model="cnn", num_classes=10, drone_altitude=0.9, camera_pitch=0.0,
                  camera_blur_px=0.0)
DIGIT = jnp.asarray(digits.test_images()[3, 0])


_jit_render = jax.jit(render_crops)  # EnvParams is static (a pytree without leaves)


def _render(params, d=6.0, angle_deg=0.0, others=(), noise=None, image=DIGIT):
    """One target at distance d straight ahead of a drone at (20, 25) looking along +x, turned by
    `angle_deg` from facing the camera; `others`: positions of more targets (blockers)."""
    m = params.max_targets
    pos = np.full((m, 2), -100.0, np.float32)
    pos[0] = (20.0 + d, 25.0)
    active = np.zeros(m, bool)
    active[0] = True
    for i, p in enumerate(others):
        pos[i + 1], active[i + 1] = p, True
    heading = np.zeros(m, np.float32)
    heading[0] = math.pi + math.radians(angle_deg)
    images = jnp.broadcast_to(image, (m, 8, 8))
    crops, info = _jit_render(jnp.array([20.0, 25.0]), jnp.asarray(0.0), jnp.asarray(pos), jnp.asarray(heading),
                              images, jnp.asarray(active), noise, params)
    return np.asarray(crops[0]), {k: np.asarray(v)[0] for k, v in info.items()}


def _upsampled(image, s):
    """Independent reference: the 8x8 image bilinearly resampled at the centres of an s x s grid."""
    img = np.asarray(image, np.float64)
    out = np.zeros((s, s))
    for i in range(s):
        for j in range(s):
            y, x = (i + 0.5) / s * 8 - 0.5, (j + 0.5) / s * 8 - 0.5
            y0, x0 = math.floor(y), math.floor(x)
            for yy, wy in ((y0, 1 - (y - y0)), (y0 + 1, y - y0)):
                for xx, wx in ((x0, 1 - (x - x0)), (x0 + 1, x - x0)):
                    if 0 <= yy < 8 and 0 <= xx < 8:
                        out[i, j] += wy * wx * img[yy, xx]
    return out


def test_frontal_view_is_the_digit_up_to_scale():
    for d in (3.0, 8.0):
        crop, info = _render(LEVEL, d)
        np.testing.assert_allclose(info["side_px"], LEVEL.focal_px * 2 * LEVEL.target_radius / d, rtol=1e-4)
        ref = PLATE + (1 - PLATE) * _upsampled(DIGIT, LEVEL.crop_px)
        np.testing.assert_allclose(crop, ref, atol=0.02)
        assert info["plate_visible"] == pytest.approx(1.0)


def test_back_view_and_full_occlusion_show_no_digit():
    back, info = _render(LEVEL, 6.0, 180.0)
    assert info["plate_visible"] == pytest.approx(1.0)  # the plate is there ...
    np.testing.assert_allclose(back, PLATE, atol=1e-3)  # ... without ink
    # a blocker halfway, on the line of sight: it fills the view with its own body
    hidden, info = _render(LEVEL, 8.0, 0.0, others=[(24.0, 25.0)])
    assert info["plate_visible"] == 0.0
    assert hidden.max() <= PLATE + 1e-3
    # a blocker beside the line of sight hides part of the digit only
    part, info = _render(LEVEL, 8.0, 0.0, others=[(24.0, 25.55)])
    assert 0.05 < info["plate_visible"] < 0.95 and part.max() > 0.5


@pytest.mark.parametrize("angle", [0.0, 30.0, 45.0, 60.0, 75.0])
def test_foreshortening_by_the_cosine_of_the_angle(angle):
    _, info = _render(LEVEL, 12.0, angle)  # far: perspective across the plate is small
    assert info["plate_visible"] == pytest.approx(math.cos(math.radians(angle)), abs=0.05)


def test_noise_and_blur_grow_with_distance():
    p = LEVEL.replace(camera_blur_px=1.5)
    noise = jax.random.normal(jax.random.PRNGKey(0), (3, p.crop_px, p.crop_px))
    near_clean, _ = _render(p, 3.0)
    near, _ = _render(p, 3.0, noise=noise)
    far_clean, _ = _render(p, 12.0)
    far, _ = _render(p, 12.0, noise=noise)
    # noise std in crop pixels: sensor_noise * S / side_px
    for clean, noisy, d in ((near_clean, near, 3.0), (far_clean, far, 12.0)):
        side = p.focal_px * 2 * p.target_radius / d
        assert np.std(noisy - clean) == pytest.approx(p.sensor_noise * p.crop_px / side, rel=0.2)
    assert np.abs(np.diff(far_clean, axis=1)).mean() < np.abs(np.diff(near_clean, axis=1)).mean()  # blurrier


@settings(max_examples=60, deadline=None)
@given(st.floats(-5, 55), st.floats(-5, 55), st.floats(-10, 10), st.floats(-5, 55), st.floats(-5, 55),
       st.floats(-10, 10), st.sampled_from([0.0, 0.5, 1.4]))
def test_never_nan_for_any_pose(dx, dy, yaw, tx, ty, heading, pitch):
    p = EnvParams(max_targets=2, observation_model="cnn", camera_pitch=pitch)
    pos = jnp.array([[tx, ty], [dx, dy]])  # the second target may sit right under the camera
    crops, info = _jit_render(jnp.array([dx, dy]), jnp.asarray(yaw), pos, jnp.array([heading, 0.0]),
                              jnp.broadcast_to(DIGIT, (2, 8, 8)), jnp.ones(2, bool),
                              jnp.ones((2, p.crop_px, p.crop_px)), p)
    assert np.all(np.isfinite(np.asarray(crops)))
    assert all(np.all(np.isfinite(np.asarray(v))) for v in info.values())


def test_digits_split_and_the_simulators_image_count():
    test, (train, labels) = digits.test_images(), digits.train_set()
    assert test.shape == (10, IMAGES_PER_CLASS, 8, 8) and digits.images_per_class() == IMAGES_PER_CLASS
    assert train.shape[0] == labels.shape[0] == 1797 - test.shape[0] * test.shape[1]
    assert set(np.unique(labels)) == set(range(10)) and 0.0 <= test.min() and test.max() <= 1.0
    # split by image: no held-out image is also a training image
    flat_test = {x.tobytes() for x in test.reshape(-1, 64)}
    assert sum(x.tobytes() in flat_test for x in train.reshape(-1, 64)) < 10  # (a few duplicate scans exist)


@jax.jit
def _crops_of(images, d, angle_rad, noise):
    """Crops (N, S, S) of each image on a lone target d m ahead, turned by angle_rad."""
    p = EnvParams(max_targets=1, observation_model="cnn", num_classes=10)
    one = lambda img, nz: render_crops(jnp.array([20.0, 25.0]), jnp.asarray(0.0), jnp.array([[20.0 + d, 25.0]]),
                                       jnp.array([math.pi + angle_rad]), img[None], jnp.ones(1, bool), nz[None], p)[0][0]
    return jax.vmap(one)(images, noise)


def _accuracy(params, d, angle, key):
    test = digits.test_images()[:, ::6]  # 10 held-out images per digit
    images = jnp.asarray(test.reshape(-1, 8, 8))
    crops = _crops_of(images, d, math.radians(angle), jax.random.normal(key, (images.shape[0], 16, 16)))
    logits = np.asarray(cnn_logits(params, crops))
    labels = np.repeat(np.arange(10), test.shape[1])
    return float(np.mean(np.argmax(logits[:, :10], -1) == labels)), float(np.mean(np.argmax(logits, -1) == 10))


def test_shipped_cnn_reads_frontal_digits_and_fails_where_nothing_is_visible():
    params, config = load_cnn()
    assert config.num_classes == 10 and config.crop_px == 16
    key = jax.random.PRNGKey(7)
    acc_near, _ = _accuracy(params, 4.0, 0.0, key)
    acc_oblique, _ = _accuracy(params, 4.0, 80.0, key)
    _, none_back = _accuracy(params, 4.0, 180.0, key)
    assert acc_near >= 0.85, acc_near  # held-out digits, frontal at 4 m (docs/perception.md)
    assert acc_oblique < acc_near - 0.2
    assert none_back >= 0.9  # from behind it says "no digit"


def test_reading_rule():
    probs = jnp.array([[0.7, 0.1, 0.1, 0.1], [0.2, 0.1, 0.1, 0.6], [0.3, 0.3, 0.3, 0.1]])  # 3 digits + none
    reading, detected = reading_from_probs(probs, jnp.ones(3, bool), 3)
    np.testing.assert_allclose(np.asarray(reading[0]), [0.7, 0.15, 0.15], atol=1e-6)
    np.testing.assert_allclose(np.asarray(reading[1]), [1 / 3] * 3, atol=1e-6)  # "no digit" wins: nothing
    np.testing.assert_allclose(np.asarray(reading[2]), [1 / 3] * 3, atol=1e-6)  # p = 0.3 < 1/3: nothing
    assert np.asarray(detected).tolist() == [True, False, False]
    # the softmax rule: the digits' scores renormalised (0.7, 0.1, 0.1 of 0.9), the same tests for nothing
    soft, detected_soft = reading_from_probs(probs, jnp.ones(3, bool), 3, rule="softmax")
    np.testing.assert_allclose(np.asarray(soft[0]), [7 / 9, 1 / 9, 1 / 9], atol=1e-6)
    np.testing.assert_allclose(np.asarray(soft[1:]), np.full((2, 3), 1 / 3), atol=1e-6)
    assert np.asarray(detected_soft).tolist() == [True, False, False]
    with pytest.raises(ValueError, match=r"EnvParams.cnn_reading must be one of \('top', 'softmax'\)"):
        EnvParams(cnn_reading="mean")


def test_cnn_observation_model_in_the_jitted_step():
    """A target 5 m ahead facing the camera is read as its digit through the step (renderer + CNN
    inside jit); one seen from behind gives no reading."""
    p = EnvParams(max_targets=3, observation_model="cnn", num_classes=10)
    s = make_state(p, drone_pos=(20.0, 25.0), targets=[{"pos": (25.0, 25.0), "heading": math.pi, "cls": 7},
                                                     {"pos": (25.0, 29.0), "heading": 0.4, "cls": 2}])
    s = s.replace(target_image=jnp.array([3, 5, 0], jnp.int32))
    jstep = jax.jit(step, static_argnums=3)
    right = 0
    for t in range(10):
        obs, s2, r, term, trunc, info = jstep(jax.random.PRNGKey(t), s, jnp.zeros(3), p)
        m = np.asarray(s2.measurement)
        assert np.all(np.isfinite(m)) and np.allclose(m.sum(-1), 1.0, atol=1e-5)
        assert np.all(np.isfinite(np.asarray(obs.features)))
        right += int(np.argmax(m[0]) == 7 and m[0].max() > 0.5)
        np.testing.assert_allclose(m[1], 0.1, atol=1e-6)  # its back: "no digit", a uniform reading
    assert right >= 8
    with pytest.raises(ValueError, match="EnvParams.pose_library must be '' with observation_model='cnn'"):
        EnvParams(observation_model="cnn", pose_library="x.npz")
    with pytest.raises(ValueError, match=r"EnvParams.num_classes must be in \[2, 10\]"):
        EnvParams(observation_model="cnn", num_classes=12)


def test_pose_library_from_the_cnn():
    from scripts.build_pose_library import build_cnn_library

    p = EnvParams(num_classes=3)
    lib = build_cnn_library(p, np.array([4.0, 8.0]), np.radians([-10.0, 0.0, 10.0]), np.radians([-180.0, 0.0, 90.0]), 2)
    probs = lib["probs"]
    assert probs.shape == (2, 3, 3, 3, 3)
    np.testing.assert_allclose(probs.sum(-1), 1.0, atol=1e-5)
    frontal, back, side = probs[:, :, 1], probs[:, :, 0], probs[:, :, 2]
    for c in range(3):
        assert np.all(frontal[:, :, c, c] > 0.5)  # the true digit, read from the front
    np.testing.assert_allclose(back, 1 / 3, atol=1e-6)  # nothing from behind
    np.testing.assert_allclose(side, 1 / 3, atol=1e-6)  # nor edge-on
    # wrong readings are replaced by uniform ones: the true class never gets less than 1/C
    assert np.all(np.einsum("...cc->...c", probs) >= 1 / 3 - 1e-6)


@pytest.mark.slow
def test_evaluate_and_render_with_the_cnn_in_the_loop(tmp_path, capsys):
    import json

    from jaxclass.cli import evaluate
    from jaxclass.cli import render

    out = tmp_path / "eval"
    assert evaluate.main(["--policy", "handcrafted", "--observation-model", "cnn", "--targets", "2", "--episodes", "2",
                          "--time-s", "5", "--dynamics", "constant_velocity", "--out", str(out)]) == 0
    assert "num_classes=10, observation_model='cnn'" in capsys.readouterr().out
    res = json.loads((out / "results.json").read_text())
    assert res["env"]["observation_model"] == "cnn" and res["env"]["num_classes"] == 10
    gif = tmp_path / "cnn.gif"
    assert render.main(["--policy", "handcrafted", "--observation-model", "cnn", "--targets", "3", "--max-steps", "2",
                        "--out", str(gif)]) == 0
    assert gif.exists()


@pytest.mark.parametrize("cli", ["evaluate", "render", "train"])
def test_bad_observation_files_exit_2_with_one_line(cli, tmp_path, capsys):
    from jaxclass.cli import evaluate
    from jaxclass.cli import render

    broken = tmp_path / "broken.npz"
    broken.write_bytes(b"PK\x03\x04 not really")
    lib = tmp_path / "lib2.npz"
    np.savez(lib, probs=np.full((2, 2, 2, 2, 2), 0.5, np.float32), d_grid=np.array([1.0, 2.0]),
             b_grid=np.array([0.0, 1.0]), o_grid=np.array([0.0, 1.0]))
    cases = [(["--env", "observation_model=cnn", "--env", f"cnn_weights={broken}"], "not a readable jaxclass file"),
             (["--env", f"pose_library={broken}"], "not a readable pose library"),
             (["--env", f"pose_library={lib}", "--env", "num_classes=3"], "has 2 classes, num_classes is 3")]
    main = {"evaluate": evaluate.main, "render": render.main, "train": train_cli.main}[cli]
    extra = {"evaluate": ["--policy", "random", "--targets", "1", "--out", str(tmp_path / "e")],
             "render": ["--policy", "random", "--out", str(tmp_path / "r.gif")],
             "train": ["--out", str(tmp_path / "t"), "--cpu-devices", "1"]}[cli]
    for args, needle in cases:
        with pytest.raises(SystemExit) as e:
            main(extra + args)
        err = capsys.readouterr().err
        assert e.value.code == 2 and needle in err and "Traceback" not in err, err


def test_the_detector_reads_the_nearest_candidates_only():
    from jaxclass.sim import StepNoise, transition

    full = EnvParams(max_targets=4, observation_model="cnn", num_classes=10, cnn_max_reads=4)
    capped = full.replace(cnn_max_reads=2)
    targets = [{"pos": (24.0 + 2 * i, 25.0 + 3.0 * (i - 1)), "heading": math.pi, "cls": i} for i in range(3)]
    s = make_state(full, drone_pos=(20.0, 25.0), targets=targets).replace(target_image=jnp.arange(4, dtype=jnp.int32))
    noise = StepNoise(wrong_u=jnp.ones(4), pixel=jax.random.normal(jax.random.PRNGKey(3), (4, 16, 16)))
    jt = jax.jit(transition)
    a = np.asarray(jt(s, jnp.zeros(3), noise, full)[0].measurement)
    b = np.asarray(jt(s, jnp.zeros(3), noise, capped)[0].measurement)
    assert np.all(a[:3].max(-1) > 0.5)  # all three frontal targets read with all slots
    np.testing.assert_allclose(b[:2], a[:2], atol=1e-6)  # the two nearest: the same readings
    np.testing.assert_allclose(b[2], 0.1, atol=1e-6)  # the third is not read this step


def test_temperature_softens_the_reading_and_keeps_the_label():
    from jaxclass.perception.reading import cnn_probs

    crop, _ = _render(LEVEL.replace(camera_blur_px=1.5), 6.0)
    p1 = np.asarray(cnn_probs(jnp.asarray(crop)[None], EnvParams(observation_model="cnn", num_classes=10)))[0]
    p2 = np.asarray(cnn_probs(jnp.asarray(crop)[None], EnvParams(observation_model="cnn", num_classes=10,
                                                                  cnn_temperature=3.0)))[0]
    assert np.argmax(p1) == np.argmax(p2) == 3
    assert p2.max() < p1.max()
    np.testing.assert_allclose(p2, np.exp(np.log(p1) / 3.0) / np.sum(np.exp(np.log(p1) / 3.0)), rtol=1e-4)
