"""Nothing a user does loses a run (docs/training.md, "What a run folder guarantees"): a run folder is
never trained over, one process writes it at a time, a failed write leaves no temporary file and the
previous file intact, SIGTERM checkpoints at an update boundary and a bare --resume ends bit-identical."""

import errno
import hashlib
import json
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

from jaxclass import files
from jaxclass.train import run_folder

TINY_FLAGS = ["--preset", "ppo", "--phases", "2048:1:2", "--num-envs", "16", "--rollout-steps", "32",
              "--minibatch-size", "256", "--num-epochs", "1", "--updates-per-chunk", "1", "--network", "deepsets",
              "--closing-episodes", "0"]


def _train(*args, **kw):
    return subprocess.run([sys.executable, "-m", "jaxclass.train", *args], capture_output=True, text=True,
                          timeout=kw.pop("timeout", 300), **kw)


def _digests(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()}


def _fake_run(folder):
    folder.mkdir(parents=True)
    for name, data in (("config.json", b"{}"), ("metrics.jsonl", b'{"update": 1}\n' * 64),
                       ("checkpoint.npz", os.urandom(512)), ("policy.npz", os.urandom(256)),
                       ("learning_curve.png", os.urandom(128))):
        (folder / name).write_bytes(data)
    return _digests(folder)


def test_train_refuses_a_folder_that_holds_a_run(tmp_path):
    old = _fake_run(tmp_path / "run")
    p = _train(*TINY_FLAGS, "--out", str(tmp_path / "run"))
    assert p.returncode == 2, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and "--resume" in p.stderr and "--overwrite" in p.stderr
    new = _digests(tmp_path / "run")
    new.pop(run_folder.LOCK, None)
    assert new == old  # every file of the old run byte-identical


def test_overwrite_moves_the_old_run_aside_whole(tmp_path):
    old = _fake_run(tmp_path / "run")
    aside = run_folder.claim(tmp_path / "run", overwrite=True)
    try:
        assert aside.name.startswith("run.replaced-") and aside.parent == tmp_path
        moved = _digests(aside)
        moved.pop(run_folder.LOCK, None)
        assert moved == old
        assert [p.name for p in (tmp_path / "run").iterdir()] == [run_folder.LOCK]  # nothing of the old run mixed in
        assert run_folder.claim(tmp_path / "run") is None  # an empty folder: claimed again by its holder
    finally:
        run_folder.release(tmp_path / "run")


def test_python_api_refuses_a_run_folder(tmp_path):
    from jaxclass import train

    _fake_run(tmp_path / "run")
    with pytest.raises(run_folder.RunFolderError, match="holds a run already"):
        train.run(train.TrainConfig(), tmp_path / "run")


def test_a_second_process_is_refused_until_the_first_ends(tmp_path):
    folder = tmp_path / "run"
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time; from jaxclass.train import run_folder; "
                               f"run_folder.lock({str(folder)!r}); print('held', flush=True); time.sleep(60)"],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(run_folder.RunFolderError, match=f"in use by another training process \\(pid {holder.pid}\\)"):
            run_folder.claim(folder)
        p = _train(*TINY_FLAGS, "--out", str(folder))
        assert p.returncode == 2 and "in use by another training process" in p.stderr, p.stderr
    finally:
        holder.kill()  # dies without letting go: the kernel releases the lock
        holder.wait()
    assert run_folder.claim(folder) is None
    run_folder.release(folder)


def test_new_folder_names_are_unique(tmp_path):
    made = [run_folder.new_folder(tmp_path / "runs" / "default-20261225-120000") for _ in range(3)]
    assert [p.name for p in made] == ["default-20261225-120000", "default-20261225-120000-2",
                                      "default-20261225-120000-3"]
    assert all(p.is_dir() for p in made)


def test_a_failed_write_leaves_no_temporary_file_and_the_old_content(tmp_path, monkeypatch):
    path = tmp_path / "checkpoint.npz"
    path.write_bytes(b"the last good checkpoint")

    def full_disk(f):
        f.write(b"x" * 1000)
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    with pytest.raises(files.WriteError) as err:
        files.atomic_write(path, full_disk)
    assert str(err.value) == f"could not write {path}: No space left on device" and err.value.errno == errno.ENOSPC
    assert path.read_bytes() == b"the last good checkpoint" and sorted(os.listdir(tmp_path)) == ["checkpoint.npz"]

    def fails(tmp):
        tmp.write_bytes(b"half a figure")
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    with pytest.raises(files.WriteError, match="Read-only file system"):
        files.atomic_save(tmp_path / "curve.png", fails)
    assert sorted(os.listdir(tmp_path)) == ["checkpoint.npz"]


def test_append_cut_short_is_rolled_back(tmp_path, monkeypatch):
    path = tmp_path / "metrics.jsonl"
    path.write_text('{"update": 1}\n')
    real, calls = os.write, []

    def half_then_full(fd, data):
        calls.append(len(data))
        if len(calls) == 1:
            return real(fd, data[:len(data) // 2])
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "write", half_then_full)
    with pytest.raises(files.WriteError, match="No space left on device"):
        files.append_text(path, '{"update": 2}\n{"update": 3}\n')
    monkeypatch.undo()
    assert path.read_text() == '{"update": 1}\n'  # no half row
    files.append_text(path, '{"update": 2}\n')
    assert path.read_text().splitlines() == ['{"update": 1}', '{"update": 2}']


def test_resumed_layout_is_the_recorded_one(capsys):
    """A bare --resume asks for the recorded devices per process; a layout that differs exits 2 unless asked
    for, and then says that the numerics will differ."""
    import jax

    from jaxclass.cli import train as cli

    args = cli.make_parser().parse_args(["--resume", "r"])
    cli.follow_recorded_layout(args, {"devices": 4, "processes": 2})
    assert (args.cpu_devices, args.local_processes) == ("2", 2)
    args = cli.make_parser().parse_args(["--resume", "r", "--cpu-devices", "3"])
    cli.follow_recorded_layout(args, {"devices": 1})
    assert (args.cpu_devices, args.local_processes) == ("3", None)

    same = {"devices": jax.device_count(), "processes": 1, "backend": jax.default_backend()}
    other = dict(same, devices=jax.device_count() + 1)
    cli.check_resumed_layout(args, cli.make_parser(), same, None, given=False)  # silent
    assert capsys.readouterr().err == ""
    with pytest.raises(SystemExit) as exit_:
        cli.check_resumed_layout(args, cli.make_parser(), other, None, given=False)
    assert exit_.value.code == 2 and "pass --cpu-devices N" in capsys.readouterr().err
    cli.check_resumed_layout(args, cli.make_parser(), other, None, given=True)
    assert "numerics will differ" in capsys.readouterr().err


def test_full_disk_while_checkpointing_one_line_and_resumable(tmp_path, monkeypatch, capsys):
    """The second checkpoint hits a full disk: exit 74, one line naming the file, no temporary file, the first
    checkpoint and its metrics kept; --resume then finishes the run."""
    from jaxclass.ppo import checkpoint
    from jaxclass.cli import train as cli
    from jaxclass.train import loop

    real, saves = checkpoint.save, []

    def disk_full(f):
        f.write(b"part of a checkpoint")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def full_after_one(path, tree, meta):
        saves.append(meta["total_updates"])
        if len(saves) == 2:
            files.atomic_write(path, disk_full)  # the real writer, on a disk that fills up
        real(path, tree, meta)

    monkeypatch.setattr(loop.checkpoint, "save", full_after_one)
    out = tmp_path / "run"
    capsys.readouterr()
    assert cli.main([*TINY_FLAGS, "--out", str(out), "--cpu-devices", "1"]) == files.WriteError.EXIT_CODE
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"could not write {out / 'checkpoint.npz'}: No space left on device" in err[0]
    assert f"--resume {out}" in err[0]
    assert not [p for p in os.listdir(out) if p.endswith(".tmp") or ".tmp." in p]
    assert checkpoint.read_meta(out / "checkpoint.npz")["total_updates"] == 1
    monkeypatch.undo()
    run_folder.release(out)
    assert cli.main(["--resume", str(out)]) == 0
    rows = [json.loads(x) for x in (out / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [1, 2, 3, 4]
    run_folder.release(out)


def _final_params(out):
    from jaxclass.policies import load_policy

    return load_policy(out / files.POLICY_FILE).params


@pytest.mark.slow
def test_sigterm_checkpoints_and_a_bare_resume_ends_bit_identical(tmp_path):
    """SIGTERM mid-run (on 1 device): exit 143, checkpoint at the update reached; a bare --resume (which
    would otherwise take the machine's default layout) ends with the uninterrupted run's parameters exactly."""
    flags = [*TINY_FLAGS, "--phases", "6144:1:2", "--cpu-devices", "1"]  # 12 updates
    whole = _train(*flags, "--out", str(tmp_path / "whole"))
    assert whole.returncode == 0, whole.stderr[-2000:]

    cut = tmp_path / "cut"
    proc = subprocess.Popen([sys.executable, "-m", "jaxclass.train", *flags, "--out", str(cut)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    seen = 0
    for line in proc.stdout:  # progress lines: one per update
        seen += line.startswith("[phase")
        if seen == 3:
            proc.send_signal(signal.SIGTERM)
            break
    rest = proc.stdout.read()
    assert proc.wait(timeout=120) == 143, rest
    assert f"continue with --resume {cut}" in rest
    from jaxclass.ppo import checkpoint

    stopped_at = checkpoint.read_meta(cut / "checkpoint.npz")["total_updates"]
    assert 3 <= stopped_at < 12 and not (cut / files.POLICY_FILE).exists()
    assert len((cut / "metrics.jsonl").read_text().splitlines()) == stopped_at  # counters, rows, checkpoint in step

    resumed = _train("--resume", str(cut))
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    assert "numerics will differ" not in resumed.stderr
    import jax

    for a, b in zip(jax.tree_util.tree_leaves(_final_params(tmp_path / "whole")),
                    jax.tree_util.tree_leaves(_final_params(cut)), strict=True):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
