"""Temperature scaling and the expected calibration error (`jaxclass.perception.calibration`)
against hand-worked cases and a known temperature."""

import numpy as np
import pytest

from jaxclass.perception.calibration import expected_calibration_error, fit_temperature, nll, reliability


def test_ece_by_hand():
    # bins of width 0.5: [0, .5) holds 0.2, 0.4 (right, wrong): conf 0.3, acc 0.5 -> |0.2| * 2/5
    # [.5, 1] holds 0.6, 0.9, 1.0 (right, right, wrong): conf 2.5/3, acc 2/3 -> |1/6| * 3/5
    conf = np.array([0.2, 0.4, 0.6, 0.9, 1.0])
    correct = np.array([1, 0, 1, 1, 0])
    r = reliability(conf, correct, bins=2)
    np.testing.assert_array_equal(r["count"], [2, 3])
    np.testing.assert_allclose(r["confidence"], [0.3, 2.5 / 3])
    np.testing.assert_allclose(r["accuracy"], [0.5, 2 / 3])
    assert expected_calibration_error(conf, correct, bins=2) == pytest.approx(0.2 * 2 / 5 + (1 / 6) * 3 / 5)
    assert expected_calibration_error(np.array([0.75, 0.75, 0.75, 0.75]), np.array([1, 1, 1, 0]), bins=10) == 0.0
    with pytest.raises(ValueError, match="no samples"):
        expected_calibration_error(np.array([]), np.array([]))


@pytest.mark.parametrize("t_true", [0.5, 1.0, 2.5])
def test_fit_recovers_a_known_temperature_and_calibrates(t_true):
    """Labels drawn from softmax(z / T): the fitted T is T (to sampling error), and the scores it
    gives are calibrated while the raw ones are not (unless T = 1)."""
    rng = np.random.default_rng(int(10 * t_true))
    z = rng.normal(size=(20000, 11)) * 3.0
    p = np.exp(z / t_true - (z / t_true).max(-1, keepdims=True))
    p /= p.sum(-1, keepdims=True)
    labels = (p.cumsum(-1) > rng.uniform(size=(len(p), 1))).argmax(-1)
    t = fit_temperature(z, labels)
    assert t == pytest.approx(t_true, rel=0.05)
    assert nll(z, labels, t) <= min(nll(z, labels, t * 1.1), nll(z, labels, t / 1.1))
    fitted = np.exp(z / t - (z / t).max(-1, keepdims=True))
    fitted /= fitted.sum(-1, keepdims=True)
    raw = np.exp(z - z.max(-1, keepdims=True))
    raw /= raw.sum(-1, keepdims=True)
    top = z.argmax(-1)
    correct = labels == top
    assert expected_calibration_error(fitted.max(-1), correct) < 0.02
    if t_true != 1.0:
        assert expected_calibration_error(raw.max(-1), correct) > 0.05


def test_the_weights_fitted_temperature_is_in_effect_unless_turned_off(tmp_path):
    import jax

    from jaxclass.perception.cnn import CNNConfig, init_cnn, load_cnn, save_cnn
    from jaxclass.perception.reading import temperature
    from jaxclass.sim import EnvParams

    path = tmp_path / "cnn.npz"
    save_cnn(path, init_cnn(jax.random.PRNGKey(0)), CNNConfig(temperature=2.5), {})
    assert load_cnn(str(path))[1].temperature == 2.5
    env = EnvParams(observation_model="cnn", num_classes=10, cnn_weights=str(path))
    assert temperature(env) == 2.5
    assert temperature(env.replace(cnn_temperature=2.0)) == 5.0
    assert temperature(env.replace(cnn_calibrated=False, cnn_temperature=2.0)) == 2.0
    with pytest.raises(ValueError, match="EnvParams.cnn_calibrated must be a bool"):
        env.replace(cnn_calibrated="yes")
    with pytest.raises(ValueError, match="CNNConfig.temperature must be finite and in"):
        CNNConfig(temperature=0.0)


def test_calibration_split_is_disjoint_from_the_training_images_and_the_targets_images():
    from jaxclass.perception import digits

    all_x, all_y = digits.train_set()
    fit_x, fit_y = digits.train_set("fit", 20)
    val_x, val_y = digits.train_set("val", 20)
    assert len(val_y) == 200 and np.all(np.bincount(val_y) == 20) and len(fit_y) + len(val_y) == len(all_y)
    fit, val = {x.tobytes() for x in fit_x}, {x.tobytes() for x in val_x}
    carried = {x.tobytes() for x in digits.test_images().reshape(-1, 8, 8)}
    assert len(val & fit) <= 2 and len(val & carried) <= 2  # (a few duplicate scans exist in the data set)
    with pytest.raises(ValueError, match="split must be"):
        digits.train_set("test")


def test_weights_trained_on_every_image_take_a_calibrated_siblings_temperature(tmp_path):
    """scripts/calibrate_digit_cnn.py: weights with no calibration split left are refused unless
    --temperature-from names calibrated weights, whose temperature they then carry."""
    import jax

    from jaxclass.perception.cnn import CNNConfig, init_cnn, load_cnn, save_cnn, training_record
    from scripts import calibrate_digit_cnn

    tiny = CNNConfig(channels=(2, 2), hidden=4)
    every, sibling, raw = tmp_path / "every.npz", tmp_path / "sibling.npz", tmp_path / "raw.npz"
    always_three = init_cnn(jax.random.PRNGKey(0), tiny)
    always_three["out"]["b"] = always_three["out"]["b"].at[3].set(5.0)  # so that readings are reported
    save_cnn(every, always_three, tiny, {"val_per_class": 0})
    save_cnn(sibling, init_cnn(jax.random.PRNGKey(1), tiny), CNNConfig(channels=(2, 2), hidden=4, temperature=1.3),
             {"val_per_class": 20, "calibration": {"fitted_on": "the calibration split"}})
    save_cnn(raw, init_cnn(jax.random.PRNGKey(2), tiny), tiny, {"val_per_class": 20})
    with pytest.raises(SystemExit, match="no calibration split is left.*--temperature-from"):
        calibrate_digit_cnn.main(["--weights", str(every)])
    with pytest.raises(SystemExit, match="not calibrated"):
        calibrate_digit_cnn.main(["--weights", str(every), "--temperature-from", str(raw)])
    assert calibrate_digit_cnn.main(["--weights", str(every), "--temperature-from", str(sibling), "--crops", "500",
                                     "--figure", str(tmp_path / "fig.png")]) == 0
    load_cnn.cache_clear()
    assert load_cnn(str(every))[1].temperature == pytest.approx(1.3)
    record = training_record(str(every))["calibration"]
    assert "transferred from sibling.npz" in record["fitted_on"] and "nll_val" not in record
    assert 0.0 <= record["ece_calibrated"] <= 1.0 and (tmp_path / "fig.png").exists()
