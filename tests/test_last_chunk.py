"""A stage's last chunk (`PPOConfig.last_chunk`): "exact" trains the stage's own count of updates,
"whole" the old way (every chunk `updates_per_chunk` long, the state past the count kept); runs saved
before the setting existed resume with "whole"."""

import json

import jax
import numpy as np
import pytest

from jaxclass import train
from jaxclass.cli import train as train_cli
from jaxclass.ppo import Phase, PPOConfig
from jaxclass.train.resume import saved_run_config

# 3 distillation updates then 3 PPO updates, 2 updates per chunk: each stage ends on a chunk of 1
EXACT = train.TrainConfig().with_flags(phases=(Phase(3 * 512, 1, 2),), num_envs=16, rollout_steps=32, minibatch_size=256,
                                       num_epochs=1, updates_per_chunk=2, network="deepsets", teacher="handcrafted",
                                       distill_steps=3 * 512)
WHOLE = EXACT.with_flags(last_chunk="whole")


def _run(config, out, **kw):
    """(stage index, the state's own update counter) after every chunk, and the last state."""
    seen, last = [], []

    def on_chunk(state, phase_index, total_steps):
        seen.append((phase_index, int(np.asarray(state.update)[0]), total_steps))
        last[:] = [state]

    result = train.run(config, out, log=lambda *a, **k: None, on_chunk=on_chunk, **kw)
    return seen, last[0], result


def _rows(out):
    return [json.loads(x) for x in (out / "metrics.jsonl").read_text().splitlines()]


@pytest.fixture(scope="module")
def exact_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("exact")
    return out, _run(EXACT, out)


def test_exact_trains_each_stage_its_own_count(exact_run):
    out, (seen, _, _) = exact_run
    # the state's update counter, not the loop's bookkeeping: 2 then 1 in each stage
    assert [(i, u) for i, u, _ in seen] == [(-1, 2), (-1, 3), (0, 2), (0, 3)]
    assert [s for _, _, s in seen] == [1024, 1536, 2560, 3072]
    assert [r["update"] for r in _rows(out)] == [1, 2, 3, 4, 5, 6]


def test_stopping_mid_chunk_and_resuming_gives_the_same_weights(exact_run, tmp_path):
    """--stop-after 1 with 2 updates per chunk: the first chunk is cut to 1 update, the resumed run's
    chunks fall elsewhere (1 | 2 | 2 + 1 against 2 + 1 | 2 + 1), the weights are the same."""
    _, (_, full, _) = exact_run
    cut = tmp_path / "cut"
    seen, _, result = _run(EXACT, cut, stop_after=1)
    assert result["stopped"] and [(i, u) for i, u, _ in seen] == [(-1, 1)]
    seen, resumed, _ = _run(EXACT, cut, resume=True)
    assert [(i, u) for i, u, _ in seen] == [(-1, 3), (0, 2), (0, 3)]
    assert [r["update"] for r in _rows(cut)] == [1, 2, 3, 4, 5, 6]
    for a, b in zip(jax.tree_util.tree_leaves(full.params), jax.tree_util.tree_leaves(resumed.params)):
        np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-6, atol=1e-7)


def test_whole_keeps_the_old_overshoot(exact_run, tmp_path):
    """"whole" reproduces the runs recorded before the setting: every chunk runs 2 updates, so each
    stage's state has done 4 while metrics.jsonl and the step counts say 3."""
    _, (_, exact_last, _) = exact_run
    out = tmp_path / "whole"
    seen, last, _ = _run(WHOLE, out)
    assert [(i, u) for i, u, _ in seen] == [(-1, 2), (-1, 4), (0, 2), (0, 4)]
    assert [s for _, _, s in seen] == [1024, 1536, 2560, 3072]
    assert [r["update"] for r in _rows(out)] == [1, 2, 3, 4, 5, 6]
    differ = [not np.allclose(np.asarray(a), np.asarray(b), rtol=1e-6, atol=1e-7)
              for a, b in zip(jax.tree_util.tree_leaves(exact_last.params), jax.tree_util.tree_leaves(last.params))]
    assert any(differ)  # the extra updates moved the weights


def test_saved_configs_without_the_setting_resume_whole():
    new = EXACT.to_dict()
    assert saved_run_config(new).ppo.last_chunk == "exact"
    assert saved_run_config(WHOLE.to_dict()).ppo.last_chunk == "whole"
    old = json.loads(json.dumps(new))
    del old["ppo"]["last_chunk"]
    assert saved_run_config(old).ppo.last_chunk == "whole"  # written before 2026-12-23
    assert saved_run_config(old).replace(ppo=EXACT.ppo) == EXACT  # nothing else changed
    flat = {"num_envs": 16, "network": "deepsets"}  # the flat config.json of the earliest runs
    assert saved_run_config(flat).ppo.last_chunk == "whole"
    assert saved_run_config(dict(flat, last_chunk="exact")).ppo.last_chunk == "exact"


def test_bad_value_is_named():
    with pytest.raises(ValueError, match=r"PPOConfig.last_chunk must be one of \('exact', 'whole'\), got 'half'"):
        PPOConfig(last_chunk="half")
    args = train_cli.make_parser().parse_args(["--last-chunk", "whole"])
    assert train_cli.config_from_args(args, train_cli.make_parser()).ppo.last_chunk == "whole"
    with pytest.raises(SystemExit):
        train_cli.config_from_args(train_cli.make_parser().parse_args(["--last-chunk", "half"]), train_cli.make_parser())
