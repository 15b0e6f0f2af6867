"""Non-learned policies and the episode runner."""

import jax
import numpy as np
import pytest

from conftest import make_state
from jaxclass.cli.demo import main as demo_main
from jaxclass.policies import fly_to_viewpoint, handcrafted, make_handcrafted, random_policy
from jaxclass.evaluation.rollout import run_episodes
from jaxclass.sim import EnvParams, observe, step

P = EnvParams(max_targets=4, max_steps=120)


def test_handcrafted_classifies_a_lone_static_target():
    s = make_state(P, drone_pos=(5.0, 5.0), drone_yaw=2.0, targets=[{"pos": (30.0, 20.0), "heading": 1.0}])
    jstep = jax.jit(step)
    key = jax.random.PRNGKey(0)
    memory = handcrafted.init(observe(s, P), s, P)
    for t in range(P.max_steps):
        key, k_pol, k_step = jax.random.split(key, 3)
        a, memory = handcrafted(k_pol, observe(s, P), s, P, memory)
        assert np.all(np.abs(np.asarray(a)) <= 1.0)
        _, s, _, term, trunc, info = jstep(k_step, s, a, P)
        if bool(term):
            break
    assert bool(term) and int(info["num_misclassified"]) == 0
    # it needs ~25 m of flight at <= 0.5 m per axis per step: not instantaneous
    assert t > 20


def test_run_episodes_statistics():
    stats = run_episodes(jax.random.PRNGKey(1), handcrafted, P, 32)
    rnd = run_episodes(jax.random.PRNGKey(1), random_policy, P, 32)
    s = {k: np.asarray(v) for k, v in stats.items()}
    np.testing.assert_array_equal(s["num_targets"], np.asarray(rnd["num_targets"]))  # same episodes
    assert np.all(s["num_classified"] <= s["num_targets"])
    assert np.all((s["episode_length"] >= 1) & (s["episode_length"] <= P.max_steps))
    done = s["terminated"]
    np.testing.assert_array_equal(s["num_classified"][done], s["num_targets"][done])
    assert np.all(s["episode_length"][~done] == P.max_steps)
    assert s["num_classified"].sum() > np.asarray(rnd["num_classified"]).sum()


def test_demo_runs(capsys):
    assert demo_main(["--episodes", "4", "--targets", "3"]) == 0
    out = capsys.readouterr().out
    assert "handcrafted" in out and "random" in out


def test_demo_rejects_bad_targets(capsys):
    with pytest.raises(SystemExit) as e:
        demo_main(["--targets", "0"])
    assert e.value.code == 2
    assert "max_targets" in capsys.readouterr().err


def test_sequential_keeps_its_target_until_classified():
    """A nearer unclassified target does not steal the drone; once its target is classified it
    moves on to the nearest one left, and with none left it stays."""
    s = make_state(P, drone_pos=(10.0, 10.0), targets=[{"pos": (20.0, 10.0)}, {"pos": (30.0, 10.0)},
                                                       {"pos": (11.0, 12.0)}])
    obs = observe(s, P)
    k = jax.random.PRNGKey(0)
    a, j = handcrafted(k, obs, s, P, handcrafted.init(obs, s, P))
    assert int(j) == 2  # nearest first
    np.testing.assert_allclose(np.asarray(a), np.asarray(fly_to_viewpoint(s, P, 2)))
    _, j = handcrafted(k, obs, s, P, jax.numpy.int32(1))
    assert int(j) == 1  # committed to target 1 although target 2 is nearer
    s2 = s.replace(classified=s.classified.at[1].set(True))
    _, j = handcrafted(k, obs, s2, P, jax.numpy.int32(1))
    assert int(j) == 2
    s3 = s.replace(classified=s.active)
    a, j = handcrafted(k, obs, s3, P, jax.numpy.int32(1))
    assert int(j) == -1 and np.all(np.asarray(a) == 0.0)


@pytest.mark.slow  # two 8-target episode rollouts compiled (about 25 s); the commitment itself is checked by hand above
def test_sequential_differs_from_greedy_in_episodes():
    """Commitment is real: against a memoryless nearest-target rule the episodes differ."""
    greedy = lambda k, o, s, p: fly_to_viewpoint(s, p, jax.numpy.argmin(jax.numpy.where(
        s.active & ~s.classified, jax.numpy.sum((s.target_pos - s.drone_pos) ** 2, -1), jax.numpy.inf)), 2.0)
    p = EnvParams(min_targets=8, max_targets=8, max_steps=100)
    a = run_episodes(jax.random.PRNGKey(3), handcrafted, p, 8)
    b = run_episodes(jax.random.PRNGKey(3), greedy, p, 8)
    assert not np.array_equal(np.asarray(a["episode_return"]), np.asarray(b["episode_return"]))


def test_make_handcrafted_rejects_bad_distance():
    with pytest.raises(ValueError, match="distance must be in"):
        make_handcrafted(-1.0)
