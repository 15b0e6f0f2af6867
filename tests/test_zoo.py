"""The zoo: at most 7 shipped policies named by role, one recommended per use, small cards, retired names
answered with their successor, and `python -m jaxclass policies`."""

import json
import subprocess
import sys

import pytest

from jaxclass import pretrained


def test_the_zoo_by_role():
    rows = pretrained.zoo()
    assert 1 <= len(rows) <= 7
    recommended = [r for r in rows if r["recommended"]]
    assert {r["name"] for r in recommended} == {"attention", "attention_cnn", "attention_team"}
    assert rows[:len(recommended)] == recommended  # recommended first
    for r in rows:
        assert r["role"] and r["budget"] and r["network"], r["name"]
        held = r["held_out"]
        assert held and set(held["constant_velocity"]) == {"5", "10", "20", "40"}, r["name"]
        assert all(0.0 <= v <= 100.0 for d in ("constant_velocity", "social_forces") for v in held[d].values())
    for name in pretrained.available():
        assert (pretrained.HERE / f"{name}.json").stat().st_size <= 20_000, name
        assert "curve" not in pretrained.card(name)


def test_policies_command_marks_the_recommended_ones():
    p = subprocess.run([sys.executable, "-m", "jaxclass", "policies"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "**`attention`**" in p.stdout and "| `lstm` |" in p.stdout
    rows = json.loads(subprocess.run([sys.executable, "-m", "jaxclass", "policies", "--json"], capture_output=True,
                                     text=True, timeout=120).stdout)
    assert [r["name"] for r in rows] == [r["name"] for r in pretrained.zoo()]


@pytest.mark.parametrize("old, new", sorted((k, v[0]) for k, v in pretrained.RETIRED.items()))
def test_a_retired_name_answers_with_its_successor(old, new):
    from jaxclass.policies.by_name import PolicySpecError, resolve_policies

    assert old not in pretrained.available() and new in pretrained.available()
    with pytest.raises(PolicySpecError, match=f"'{old}' was retired in 0.2.0: use '{new}'"):
        resolve_policies(f"handcrafted,{old}")


def test_retired_names_on_the_command_lines_and_in_recorded_runs(capsys):
    import dataclasses

    from jaxclass import train
    from jaxclass.train.resume import saved_run_config

    p = subprocess.run([sys.executable, "-m", "jaxclass.cli.evaluate", "--policy", "attention_exit"], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "use 'attention'" in p.stderr
    config = train.TrainConfig().with_flags(network="attention")
    net = dataclasses.replace(config.network, config=dataclasses.replace(config.network.config, init_from="attention_ft40"))
    recorded = saved_run_config(config.replace(network=net).to_dict())  # a run folder of 0.1.0 still resumes
    assert recorded.network.config.init_from == "attention" and "retired in 0.2.0" in capsys.readouterr().err
    with pytest.raises(ValueError, match="retired in 0.2.0"):
        train.warm_start.check_init_from(net.config)
