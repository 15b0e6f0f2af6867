"""The search around a policy (jaxclass/policies/search.py): its score against a step-by-step
reference, the prior recovered without perturbations, the plan never worse than the prior on the
simulated draws, settings checks and `evaluate --policy search`. (Whether it beats the policy is
an experiment: docs/search.md.)"""

import dataclasses
import functools

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass import nets
from jaxclass.cli.evaluate import main as evaluate_main
from jaxclass.policies.search import Search
from jaxclass.evaluation.rollout import run_episodes
from jaxclass.sim import EnvParams, draw_noise, observe, reset, transition

PARAMS = EnvParams(max_targets=4, min_targets=4)
NET, NET_CONFIG = "attention", nets.default_config("attention")
_, APPLY = nets.make(NET, NET_CONFIG)
NET_PARAMS = nets.make(NET, NET_CONFIG).init(jax.random.PRNGKey(1), PARAMS.obs_dim)
SMALL = dict(samples=4, horizon=6, perturb_steps=3, replan=2, noise=0.4)
SEARCH = Search(APPLY, NET_PARAMS, **SMALL)
SCORES = jax.jit(SEARCH.scores, static_argnums=2)  # compiled once for the module


@jax.jit
def _prior_action(s):
    obs = observe(s, PARAMS)
    mean, _, value = APPLY(NET_PARAMS, obs.features, obs.mask)
    return jnp.clip(mean, -1.0, 1.0), value


_transition = jax.jit(lambda s, a, k: transition(s, a, draw_noise(k, PARAMS), PARAMS))


def test_score_equals_a_step_by_step_reference():
    """Discounted reward plus the critic's value at the horizon, computed by a Python loop over
    `transition` with the keys the search splits, for the prior and a perturbed sequence."""
    search = SEARCH
    _, state = reset(jax.random.PRNGKey(3), PARAMS)
    key = jax.random.PRNGKey(4)
    perturb = jnp.stack([jnp.zeros((3, 3)), 0.5 * jnp.ones((3, 3))])
    got = np.asarray(SCORES(key, state, PARAMS, perturb))
    keys = jax.random.split(key, search.horizon)
    for i in range(2):
        s, ret, disc = state, 0.0, 1.0
        for t in range(search.horizon):
            delta = perturb[i, t] if t < search.perturb_steps else jnp.zeros(3)
            a = jnp.clip(_prior_action(s)[0] + delta, -1.0, 1.0)
            s, r, term, trunc, _ = _transition(s, a, keys[t])
            ret += disc * float(r)
            disc *= search.gamma
            assert not (bool(term) or bool(trunc))  # 6 steps from a reset: no end to mask here
        ret += disc * float(_prior_action(s)[1])
        np.testing.assert_allclose(got[i], ret, rtol=1e-4, atol=1e-3)
    assert abs(got[0] - got[1]) > 1e-3  # the perturbation changed the score: the check means something


@pytest.mark.slow  # whole episodes of the search beside the prior (about 35 s on a slow CPU)
def test_without_noise_it_flies_the_prior():
    key, params = jax.random.PRNGKey(5), PARAMS.replace(max_steps=12)
    prior = lambda k, obs, s, p: jnp.clip(APPLY(NET_PARAMS, obs.features, obs.mask)[0], -1.0, 1.0)
    base = run_episodes(key, prior, params, 2, series=True)
    quiet = run_episodes(key, Search(APPLY, NET_PARAMS, **dict(SMALL, noise=0.0)), params, 2, series=True)
    np.testing.assert_allclose(np.asarray(quiet["episode_return"]), np.asarray(base["episode_return"]), rtol=1e-5)


def test_the_plan_scores_at_least_the_prior():
    _, state = reset(jax.random.PRNGKey(6), PARAMS)
    key = jax.random.PRNGKey(7)
    best, gain = jax.jit(SEARCH.plan, static_argnums=2)(key, state, PARAMS, jnp.zeros((3, 3)))
    _, k_sim = jax.random.split(key)
    s_best, s_prior = SCORES(k_sim, state, PARAMS, jnp.stack([best, jnp.zeros((3, 3))]))
    assert float(s_best) >= float(s_prior) - 1e-4
    assert float(jnp.max(jnp.abs(best))) > 0.0  # from a fresh start some perturbation beat the prior here
    # the plan's gain (a DAgger label's weight, DistillConfig.label_weight) is its score over the prior's,
    # as the two sequences score when simulated again on their own
    assert float(gain) > 0.0
    np.testing.assert_allclose(float(gain), float(s_best - s_prior), rtol=1e-4, atol=1e-5)


@pytest.mark.slow  # ~50 s; .ci/run runs the slow tests
def test_repeated_plans_fly_the_mean_of_independent_plans():
    """`repeats` K: the plan is the mean of K plans made with `split(key, K)`, its gain their mean gain (each plan
    recomputed on its own here); K = 1 is `plan` itself; the first action flies the mean plan's first step."""
    _, state = reset(jax.random.PRNGKey(6), PARAMS)
    obs = observe(state, PARAMS)
    key, previous = jax.random.PRNGKey(8), 0.1 * jnp.ones((3, 3))
    plan = jax.jit(SEARCH.plan, static_argnums=2)
    one = [plan(k, state, PARAMS, previous) for k in jax.random.split(key, 3)]
    repeated = dataclasses.replace(SEARCH, repeats=3)
    mean_plan, mean_gain = jax.jit(repeated.repeated_plan, static_argnums=2)(key, state, PARAMS, previous)
    np.testing.assert_allclose(np.asarray(mean_plan), np.mean([np.asarray(p) for p, _ in one], axis=0), atol=1e-6)
    np.testing.assert_allclose(float(mean_gain), np.mean([float(g) for _, g in one]), rtol=1e-5, atol=1e-6)
    assert np.ptp([np.asarray(p) for p, _ in one], axis=0).max() > 1e-3  # the three plans differ: the mean averages
    for got, want in zip(jax.jit(SEARCH.repeated_plan, static_argnums=2)(key, state, PARAMS, previous),
                         plan(key, state, PARAMS, previous)):
        np.testing.assert_array_equal(np.asarray(got), np.asarray(want))
    action, (current, flown, gain) = jax.jit(repeated.__call__, static_argnums=3)(
        key, obs, state, PARAMS, repeated.init(obs, state, PARAMS))
    np.testing.assert_allclose(np.asarray(current), np.asarray(
        jax.jit(repeated.repeated_plan, static_argnums=2)(key, state, PARAMS, jnp.zeros((3, 3)))[0]), atol=1e-6)
    mean = APPLY(NET_PARAMS, obs.features, obs.mask)[0]
    np.testing.assert_allclose(np.asarray(action), np.clip(np.clip(mean, -1, 1) + current[0], -1, 1), atol=1e-6)
    assert int(flown) == 1 and float(gain) >= 0.0


# a prior at `p` on its first action component and at 0 on the others, which the perturbations move; its critic is
# a smooth function of the observation (where the targets are seen), so the bootstrapped scores differ with where
# the drone ends. Past the bound (p = 5: ten noise stds past 1) plans are chosen by components 1-2, whatever they
# draw on component 0.
_PAST = 5.0
_toy_prior = lambda p, features, mask: (jnp.array([p, 0.0, 0.0]), jnp.zeros(3),
                                        jnp.sum(jnp.where(mask[:, None], features, 0.0)))


@functools.lru_cache(maxsize=None)
def _first_actions_fn(space):
    """jit of: the search's first action from `states` reset states of 4 targets (one plan each), for the toy
    prior at `p` (traced: one compile per space for the module)."""
    def run(p, keys):
        search = Search(_toy_prior, p, **dict(SMALL, perturb_space=space))

        def one(key):
            k_reset, k_act = jax.random.split(key)
            obs, state = reset(k_reset, PARAMS)
            return search(k_act, obs, state, PARAMS, search.init(obs, state, PARAMS))[0]

        return jax.vmap(one)(keys)

    return jax.jit(run)


def _first_actions(space, p, states=96):
    return np.asarray(_first_actions_fn(space)(jnp.float32(p), jax.random.split(jax.random.PRNGKey(11), states)))


@pytest.mark.slow  # ~30 s; .ci/run runs the slow tests
def test_raw_space_labels_are_unbiased_past_the_bound_and_box_labels_are_not():
    """Issue 28 (docs/search.md, "Expert iteration around the student"): with a prior past the bound, the "box"
    search's actions (its DAgger labels) are never above the bound and below it whenever a perturbation was chosen:
    one-sided. The "raw" search's actions are the prior's mean plus the chosen perturbation, whose mean is 0 here
    (the score cannot see component 0 past the bound): within 4 standard errors of the perturbations' spread."""
    # margins over 12 other key sets (PRNGKey(100 + i), XLA levels 0 and 2 alike): box means 0.82-0.87 (< 0.97),
    # 64-79 of 96 plans perturbed (>= 24), raw offsets' mean within +-0.067 of 0 (bound 0.163)
    box, raw = _first_actions("box", _PAST), _first_actions("raw", _PAST)
    assert np.all(box[:, 0] <= 1.0) and np.mean(box[:, 0]) < 0.97
    offset = raw[:, 0] - _PAST
    chosen = np.abs(offset) > 0  # plans that chose a random perturbation (the rest fly the prior: offset 0)
    assert chosen.sum() >= 24, chosen.sum()  # enough perturbed plans for the check to mean something
    assert abs(offset.mean()) < 4 * SMALL["noise"] / np.sqrt(len(offset)), offset.mean()
    assert offset.max() > 0 and offset.min() < 0  # both ways, where the box's are only inward


def test_raw_and_box_fly_the_same_where_the_prior_is_inside_the_box():
    """clip(clip(m) + d) = clip(m + d) for |m| <= 1: with the prior inside the box (0.5, 0, 0), the two spaces
    choose the same plans and the simulator flies the same actions."""
    box, raw = _first_actions("box", 0.5), _first_actions("raw", 0.5)
    np.testing.assert_allclose(np.clip(raw, -1, 1), box, atol=1e-6)
    assert np.any(raw > 1.0) or np.any(raw < -1.0)  # some raw labels left the box: clipping was needed to match
    assert np.any(np.abs(raw - np.array([0.5, 0.0, 0.0])) > 1e-3)  # plans perturbed the prior: it means something


@pytest.mark.parametrize("field,value", [("samples", 1), ("horizon", 0), ("noise", -0.1), ("gamma", 1.5),
                                         ("replan", 4), ("perturb_steps", 7), ("perturb_space", "out"),
                                         ("temperature", -0.1), ("repeats", 0),
                                         ("perturb_shape", "pink")])
def test_bad_settings_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        Search(APPLY, NET_PARAMS, **dict(SMALL, **{field: value}))


def test_hold_plans_are_one_direction_held_and_white_plans_are_not():
    """perturb_shape "hold": every plan is one perturbation held for perturb_steps (its rows equal), so a DAgger
    label (the first row) is the plan's whole direction; "white" plans change from step to step. Over 8 keys from a
    fresh state (previous plan zero), a plan is the prior (zero) or a random candidate."""
    _, state = reset(jax.random.PRNGKey(3), PARAMS)
    prev = jnp.zeros((SMALL["perturb_steps"], 3))
    for shape, held in (("hold", True), ("white", False)):
        search = Search(APPLY, NET_PARAMS, **dict(SMALL, perturb_shape=shape))
        plan = jax.jit(lambda k, s=search: s.plan(k, state, PARAMS, prev))
        plans = np.stack([np.asarray(plan(jax.random.PRNGKey(20 + i))[0]) for i in range(8)])
        moved = np.abs(plans).max(axis=(1, 2)) > 0
        assert moved.sum() >= 2, (shape, moved)  # random candidates were chosen: the check means something
        steady = np.abs(plans - plans[:, :1]).max(axis=(1, 2)) < 1e-7
        assert steady.all() if held else not steady[moved].any(), (shape, steady)


@pytest.mark.slow
def test_evaluate_runs_the_search_and_names_bad_settings(tmp_path, capsys):
    code = evaluate_main(["--policy", "search", "--search", "samples=2", "--search", "perturb_steps=2", "--search",
                          "horizon=2", "--targets", "2", "--episodes", "1", "--dynamics", "constant_velocity",
                          "--out", str(tmp_path / "e")])
    assert code == 0
    assert "search" in (tmp_path / "e" / "results.md").read_text()
    for argv, says in ((["--policy", "search", "--search", "sample=2"], "no field 'sample'"),
                       (["--policy", "handcrafted", "--search", "samples=2"], "add 'search' to --policy")):
        with pytest.raises(SystemExit) as e:
            evaluate_main(argv + ["--out", str(tmp_path / "f")])
        assert e.value.code == 2 and says in capsys.readouterr().err


def test_combine_is_the_best_candidate_or_a_softmax_of_standardised_scores():
    """`Search.combine`: temperature 0 returns the best-scoring candidate; temperature t the candidates' mean weighted
    by softmax(z / t), z = (score - max) / std (a NumPy reference); the weights do not depend on the scores' scale or
    offset, and a very high temperature gives the plain mean."""
    rng = np.random.default_rng(3)
    cands = rng.normal(size=(5, 3, 3)).astype(np.float32)
    scores = np.array([1.0, 4.0, -2.0, 3.5, 0.0], np.float32)
    best = dataclasses.replace(SEARCH, temperature=0.0).combine(jnp.asarray(cands), jnp.asarray(scores))
    np.testing.assert_array_equal(np.asarray(best), cands[1])
    for t in (0.3, 1.0):
        search = dataclasses.replace(SEARCH, temperature=t)
        z = (scores - scores.max()) / (scores.std() + 1e-6)
        w = np.exp(z / t) / np.exp(z / t).sum()
        want = np.einsum("s,sij->ij", w, cands)
        got = search.combine(jnp.asarray(cands), jnp.asarray(scores))
        np.testing.assert_allclose(np.asarray(got), want, rtol=1e-5, atol=1e-6)
        moved = search.combine(jnp.asarray(cands), jnp.asarray(10.0 * scores + 3.0))
        np.testing.assert_allclose(np.asarray(moved), want, rtol=1e-4, atol=1e-5)
    flat = dataclasses.replace(SEARCH, temperature=100.0).combine(jnp.asarray(cands), jnp.asarray(scores))
    np.testing.assert_allclose(np.asarray(flat), cands.mean(axis=0), atol=0.02)


def test_search_prior_builds_the_search_around_that_shipped_policy_and_refuses_others():
    """`evaluate --policy search --search-prior deepsets`: one search per training seed of that policy, with its
    weights, reported as `search_deepsets`; the default prior keeps the name `search`; a prior with memory or
    several agents, or a prior without `search` in --policy, is a PolicySpecError naming --search-prior."""
    from jaxclass.policies.by_name import PolicySpecError, resolve_policies
    from jaxclass.policies.networks import load_shipped

    (named,) = resolve_policies("search", ["samples=4"], "deepsets")
    shipped = load_shipped("deepsets")
    assert named.name == "search_deepsets" and len(named.policies) == 2
    for i, policy in enumerate(named.policies):
        assert policy.samples == 4 and policy.name == named.name
        got, want = jax.tree_util.tree_leaves(policy.net_params), jax.tree_util.tree_leaves(shipped.params)
        assert all(np.array_equal(g, w[i]) for g, w in zip(got, want))
    assert resolve_policies("search")[0].name == "search"
    for spec, prior, says in (("search", "lstm", "--search-prior"), ("search", "nothing", "--search-prior"),
                              ("attention", "deepsets", "add 'search' to --policy")):
        with pytest.raises(PolicySpecError, match=says):
            resolve_policies(spec, [], prior)


def test_expert_iteration_pieces_the_search_teacher_and_the_warm_start():
    """`--teacher search`: the search around the shipped attention policy's first seed; `--net
    init_from=attention` starts the attention network (for PPO and for DAgger) as that policy."""
    from jaxclass.policies.networks import load_shipped
    from jaxclass.train.teacher import teacher_policy
    from jaxclass.train import warm_started

    shipped = load_shipped("attention")
    teacher = teacher_policy("search")
    assert isinstance(teacher, Search)
    for a, b in zip(jax.tree_util.tree_leaves(teacher.net_params), jax.tree_util.tree_leaves(shipped.params)):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b)[0])
    config = NET_CONFIG.__class__(init_from="attention", init_seed=1)
    init, _ = nets.make(NET, config)
    started = warm_started(init, config)(jax.random.PRNGKey(0), PARAMS.obs_dim)
    for a, b in zip(jax.tree_util.tree_leaves(started), jax.tree_util.tree_leaves(shipped.params)):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b)[1])
    with pytest.raises(ValueError, match="init_seed"):
        NET_CONFIG.__class__(init_from="attention", init_seed=-1)


def test_the_search_teachers_settings_reach_it_and_bad_ones_name_the_field():
    """`--teacher search --teacher-setting samples=8`: the DAgger teacher is the search with those fields (a cheaper
    search labels more steps per second); a field that is not a setting, or settings for another teacher, fail
    with the flag and the field named, before anything compiles."""
    from jaxclass.train.teacher import teacher_policy
    from jaxclass.ppo import DistillConfig
    from jaxclass.cli.train import config_from_args, make_parser

    teacher = teacher_policy("search", ("samples=8", "horizon=12", "perturb_steps=6"))
    assert (teacher.samples, teacher.horizon, teacher.perturb_steps, teacher.noise) == (8, 12, 6, 0.3)
    # the teacher's perturb_shape default stays "white" (what every recorded teacher_settings was trained with), the
    # evaluation search's is "hold" (docs/results/search_hold_default/); a setting reaches the teacher either way
    assert teacher.perturb_shape == "white" and Search(APPLY, NET_PARAMS).perturb_shape == "hold"
    assert teacher_policy("search", ("perturb_shape=hold",)).perturb_shape == "hold"
    with pytest.raises(ValueError, match="--teacher-setting.*no field 'net_params'.*samples"):
        teacher_policy("search", ("net_params=1",))
    with pytest.raises(ValueError, match="Search.horizon"):
        teacher_policy("search", ("horizon=0",))
    with pytest.raises(ValueError, match="teacher_settings.*'handcrafted'"):
        DistillConfig(teacher="handcrafted", steps=10, teacher_settings=("samples=8",))
    ap = make_parser()
    args = ap.parse_args(["--teacher", "search", "--distill-steps", "4096", "--teacher-setting", "samples=8",
                          "--teacher-setting", "horizon=12"])
    config = config_from_args(args, ap)
    assert config.distill.teacher_settings == ("samples=8", "horizon=12")
    assert type(config).from_dict(config.to_dict()) == config  # config.json keeps them


def test_the_teacher_prior_follows_the_student_only_for_the_search():
    """`--teacher-prior student`: the search's prior is the network being distilled; any other teacher, or an
    unknown value, fails naming the field before anything compiles."""
    from jaxclass.ppo import DistillConfig
    from jaxclass.cli.train import config_from_args, make_parser

    ap = make_parser()
    args = ap.parse_args(["--teacher", "search", "--distill-steps", "4096", "--teacher-prior", "student"])
    config = config_from_args(args, ap)
    assert config.distill.teacher_prior == "student"
    assert type(config).from_dict(config.to_dict()) == config
    with pytest.raises(ValueError, match="teacher_prior='student' is the 'search' teacher's"):
        DistillConfig(teacher="handcrafted", steps=10, teacher_prior="student")
    with pytest.raises(ValueError, match="DistillConfig.teacher_prior must be 'shipped' or 'student'"):
        DistillConfig(teacher="search", steps=10, teacher_prior="mine")


@pytest.mark.slow  # compiles a search inside a distillation stage (about a minute)
def test_the_search_around_the_student_labels_the_students_own_action():
    """Through the training stage (`train.build_distill`): a search whose perturbations are zero (noise 0) can only
    fly its prior, so with `teacher_prior="student"` its labels are the student's own mean action: imitation loss 0
    before the update's one gradient step (with the shipped attention prior, a fresh DeepSets student is far from its
    labels; the contrast at the distiller's level: test_distill.py)."""
    from jaxclass import train
    from jaxclass.ppo import DistillConfig, Phase

    config = train.TrainConfig().with_flags(phases=(Phase(256, 1, 2),), num_envs=4, rollout_steps=4, minibatch_size=16,
                                            num_epochs=1, updates_per_chunk=1, network="deepsets")
    config = config.replace(distill=DistillConfig(
        teacher="search", steps=64, learning_rate=1e-3, teacher_prior="student",
        teacher_settings=("samples=2", "replan=1", "perturb_steps=1", "horizon=1", "noise=0")))
    fresh, chunk = train.build_distill(config)
    _, metrics = chunk(fresh(train.seed_keys(config, -1)))
    bc = np.asarray(metrics["bc_loss"])
    assert np.all(bc < 1e-8), bc
