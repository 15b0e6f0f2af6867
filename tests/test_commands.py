"""`python -m jaxclass`: the command list, dispatch to each command, unknown commands."""

import subprocess
import sys

import pytest

from jaxclass.__main__ import COMMANDS, main


def test_help_lists_every_command(capsys):
    assert main([]) == 0 and main(["--help"]) == 0
    out = capsys.readouterr().out
    for name in ("train", "evaluate", "render", "demo", "policies", "export"):
        assert f"  {name}" in out
    assert set(COMMANDS) == {"train", "evaluate", "render", "demo", "policies", "export"}


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_dispatches_to_the_command(name, capsys):
    with pytest.raises(SystemExit) as e:
        main([name, "--help"])
    out = capsys.readouterr().out
    assert e.value.code == 0 and (f"python -m jaxclass.{name}" in out or f"python -m jaxclass {name}" in out)


def test_unknown_command_exits_2():
    p = subprocess.run([sys.executable, "-m", "jaxclass", "trian"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "unknown command 'trian'" in p.stderr and "train" in p.stderr


def test_drone_names_are_the_env_values_and_mpc_stays_an_alias():
    from jaxclass.cli.arguments import drone_model
    from jaxclass.sim.param_groups import DRONE_MODELS

    assert [drone_model(d, "first_order") for d in DRONE_MODELS] == list(DRONE_MODELS)
    assert drone_model("mpc", "first_order") == "quadrotor" and drone_model(None, "quadrotor") == "quadrotor"


def test_render_rejects_a_bad_out_name_before_rendering(tmp_path, capsys):
    from jaxclass.cli.render import main as render_main

    with pytest.raises(SystemExit) as e:
        render_main(["--out", str(tmp_path / "x.txt"), "--policy", "no-such-policy"])  # the name is checked first
    assert e.value.code == 2 and "--out must name a .gif or .mp4 file" in capsys.readouterr().err
    assert not (tmp_path / "x.txt").exists()
