"""`python -m jaxclass`: the command list, dispatch to each command, unknown commands."""

import subprocess
import sys

import pytest

from jaxclass.__main__ import COMMANDS, main


def test_help_lists_every_command(capsys):
    assert main([]) == 0 and main(["--help"]) == 0
    out = capsys.readouterr().out
    for name in ("train", "evaluate", "render", "demo"):
        assert f"  {name}" in out
    assert set(COMMANDS) == {"train", "evaluate", "render", "demo"}


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_dispatches_to_the_command(name, capsys):
    with pytest.raises(SystemExit) as e:
        main([name, "--help"])
    assert e.value.code == 0 and f"python -m jaxclass.{name}" in capsys.readouterr().out


def test_unknown_command_exits_2():
    p = subprocess.run([sys.executable, "-m", "jaxclass", "trian"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "unknown command 'trian'" in p.stderr and "train" in p.stderr
