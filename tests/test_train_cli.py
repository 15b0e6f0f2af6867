"""`python -m jaxclass.train`: run folder, exact resume, error exits, non-finite loss handling."""

import json
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from conftest import interrupt_after
from jaxclass import train
from jaxclass.cli import train as train_cli
from jaxclass.ppo import Phase, checkpoint

TINY = train.TrainConfig().with_flags(phases=(Phase(4 * 512, 1, 2),), num_envs=16, rollout_steps=32, minibatch_size=256,
                                      num_epochs=1, updates_per_chunk=1, network="deepsets")


def _params(out):
    fresh = train.build(TINY, TINY.ppo.phases[0])[0]
    return checkpoint.load(out / "checkpoint.npz", fresh(train.seed_keys(TINY, 0)))[0]


@pytest.mark.slow
def test_run_folder_and_exact_resume(tmp_path):
    full = tmp_path / "full"
    train.run(TINY, full, log=lambda *a, **k: None)
    for name in ("config.json", "metrics.jsonl", "checkpoint.npz", "policy.npz", "learning_curve.png"):
        assert (full / name).exists(), name
    rows = [json.loads(x) for x in (full / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [1, 2, 3, 4]
    for key in ("env_steps", "steps_per_s", "loss", "pg_loss", "vf_loss", "kl", "kl_coef", "entropy"):
        assert key in rows[0]

    cut = tmp_path / "cut"
    with pytest.raises(KeyboardInterrupt):
        train.run(TINY, cut, log=interrupt_after("[phase", 2))
    assert checkpoint.read_meta(cut / "checkpoint.npz")["total_updates"] == 2
    train.run(TINY, cut, resume=True, log=lambda *a, **k: None)
    a, b = _params(full), _params(cut)
    for x, y in zip(jax.tree_util.tree_leaves(a), jax.tree_util.tree_leaves(b)):
        np.testing.assert_allclose(np.asarray(x), np.asarray(y), rtol=1e-6, atol=1e-7)
    rows_cut = [json.loads(x) for x in (cut / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows_cut] == [1, 2, 3, 4]
    np.testing.assert_allclose([r["loss"] for r in rows_cut], [r["loss"] for r in rows], rtol=1e-5)
    _closing_table_of(full)


def _closing_table_of(run, monkeypatch=None):
    """The closing table of a finished run (at 2 targets, 2 episodes, to stay small): every method
    at the count, shares of 4 targets, the same table in summary.json."""
    from jaxclass.evaluation import closing_table

    counts, closing_table.COUNTS = closing_table.COUNTS, (2,)
    try:
        lines = []
        table = train.closing(train.as_train_config(TINY), run, 2, log=lambda *a, **k: lines.append(a[0]))
    finally:
        closing_table.COUNTS = counts
    assert set(table) == {"this_run", "handcrafted", "attention"} and all(set(v) == {"2"} for v in table.values())
    assert all(100 * v["2"] % 25 < 1e-6 and 0 <= v["2"] <= 100 for v in table.values())  # of 2 x 2 targets
    assert json.loads((run / "summary.json").read_text()) == table
    assert any("attention (shipped)" in line for line in lines) and any("learning_curve.png" in line for line in lines)


def test_closing_episodes_flag():
    long_run = TINY.with_flags(phases=(Phase(2_000_000, 1, 2),))
    assert train.closing_episodes("auto", long_run) == 16 and train.closing_episodes("auto", TINY) == 0
    assert train.closing_episodes("3", TINY) == 3
    with pytest.raises(ValueError, match="--closing-episodes must be auto or an int"):
        train.closing_episodes("-1", TINY)



def test_resume_keeps_the_closing_table_choice(tmp_path, monkeypatch):
    """`--closing-episodes 0` at the start holds on `--resume` (which once fell back to auto: 16 episodes per
    count for a long run); given again it wins; a folder without the record resumes on auto."""
    from jaxclass.cli import train as cli

    long_run = TINY.with_flags(phases=(Phase(2_000_000, 1, 2),))
    tables = []
    monkeypatch.setattr(cli, "_start_jax", lambda *a, **k: None)
    monkeypatch.setattr(cli, "run", lambda *a, **k: {"stopped": False})
    monkeypatch.setattr(cli, "closing", lambda config, out, episodes: tables.append(episodes))
    monkeypatch.setattr(cli, "config_from_args", lambda *a, **k: long_run)
    monkeypatch.setattr(cli, "resumed_config", lambda folder, ap: (long_run, {}))
    out = tmp_path / "run"
    assert cli.main(["--closing-episodes", "0", "--out", str(out)]) == 0
    assert json.loads((out / train.report.CLOSING_CHOICE).read_text()) == {"episodes": 0} and tables == []
    assert cli.main(["--resume", str(out)]) == 0 and tables == []
    assert cli.main(["--resume", str(out), "--closing-episodes", "3"]) == 0 and tables == [3]
    (out / train.report.CLOSING_CHOICE).write_text("{not json")
    assert cli.main(["--resume", str(out)]) == 0 and tables == [3, 16]
    assert cli.main(["--out", str(tmp_path / "auto")]) == 0 and tables == [3, 16, 16]
    assert train.report.resumed_closing(tmp_path / "auto") == 16

@pytest.mark.slow
def test_non_finite_loss_stops_and_keeps_last_good_checkpoint(tmp_path, monkeypatch):
    real = train.compiled.step_batch

    def poisoned(keys, state, action, params):
        obs, s, r, term, trunc, info = real(keys, state, action, params)
        return obs, s, jnp.where(state.time_step >= 40, jnp.nan, r), term, trunc, info

    monkeypatch.setattr(train.compiled, "step_batch", poisoned)  # what build() steps with
    with pytest.raises(train.NonFiniteLoss):
        train.run(TINY, tmp_path, log=lambda *a, **k: None)
    # update 1 covers steps 0-31 (finite), update 2 reaches step 40: only update 1 is kept
    assert checkpoint.read_meta(tmp_path / "checkpoint.npz")["total_updates"] == 1
    assert len((tmp_path / "metrics.jsonl").read_text().splitlines()) == 1


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "jaxclass.train", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("args, needle", [
    (["--no-such-flag"], "unrecognized arguments"),
    (["--num-envs", "0"], "PPOConfig.num_envs must be in [1"),
    (["--network", "transformer"], "network must be one of"),
    (["--phases", "100:5:2"], "Phase.min_targets must be in [1, max_targets=2]"),
    (["--gamma", "1.5"], "PPOConfig.gamma"),
    (["--resume", "/nonexistent/run"], "--resume"),
    (["--network", "attention", "--net", "init_from=nosuch"], "init_from must be a shipped policy"),
    (["--cpu-devices", "zero"], "--cpu-devices must be auto or an int"),
])
def test_cli_errors_exit_2(args, needle):
    """Every bad input: exit 2 and one line, `prog: error: ... (see prog --help)`, no usage block."""
    p = _cli(*args)
    assert p.returncode == 2, p.stderr
    assert needle in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert p.stderr.startswith("python -m jaxclass.train: error: ") and "--help)" in p.stderr


def test_cli_config_file_and_flags(tmp_path):
    cfg = tmp_path / "c.json"
    cfg.write_text(json.dumps({"num_envs": 8, "num_epochs": 3}))
    ap = train_cli.make_parser()
    args = ap.parse_args(["--config", str(cfg), "--num-epochs", "2", "--phases", "1e5:1:4"])
    c = train_cli.config_from_args(args, ap)
    assert c.ppo.num_envs == 8 and c.ppo.num_epochs == 2 and c.ppo.phases == (Phase(100000, 1, 4),)
    cfg.write_text(json.dumps({"num_envz": 8}))
    with pytest.raises(SystemExit) as e:
        train_cli.config_from_args(ap.parse_args(["--config", str(cfg)]), ap)
    assert e.value.code == 2


@pytest.mark.slow
def test_seeds_run_as_one_program(tmp_path):
    config = TINY.with_flags(num_seeds=2, phases=(Phase(2 * 512, 1, 2),), network="single_target")  # small compile
    train.run(config, tmp_path, log=lambda *a, **k: None)
    rows = [json.loads(x) for x in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    assert len(rows[0]["loss_per_seed"]) == 2 and rows[0]["loss_per_seed"][0] != rows[0]["loss_per_seed"][1]
    from jaxclass.policies import load_policy
    params = load_policy(tmp_path / "policy.npz").params
    w = np.asarray(jax.tree_util.tree_leaves(params)[0])
    assert w.shape[0] == 2 and not np.allclose(w[0], w[1])
