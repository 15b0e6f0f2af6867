"""A run folder's guarantees (docs/training.md, "What a run folder guarantees"): one run per folder,
never trained over, written by one process at a time.

- `claim(folder, ...)` is what `python -m jaxclass.train` does before it writes anything: it takes
  the folder's lock (`.lock`, an advisory `flock` the kernel releases when the process ends or
  dies, so a crashed run never leaves a stale lock) and refuses a folder that already holds a run
  unless told to move the old one aside (`--overwrite`: the old folder is renamed
  `DIR.replaced-<time>`, whole, never mixed with the new run's files).
- `new_folder(base)` makes a fresh default folder: `base`, else `base-2`, `base-3`, ... (created
  with `mkdir`, which fails where another process made it first, so two runs started in the same
  second get two folders)."""

from __future__ import annotations

import fcntl
import os
import time
from pathlib import Path

RUN_FILES = ("config.json", "checkpoint.npz", "metrics.jsonl", "policy.npz")  # any one: the folder holds a run
LOCK = ".lock"
ENV_CLAIMED = "JAXCLASS_RUN_FOLDER_CLAIMED"  # set by a parent that claimed the folder for its child processes


class RunFolderError(ValueError):
    """A run folder that cannot be used as asked: the command exits 2 with its one-line message."""


def holds_run(folder: str | os.PathLike) -> bool:
    """Whether `folder` holds (part of) a training run."""
    return any((Path(folder) / name).exists() for name in RUN_FILES)


def new_folder(base: str | os.PathLike) -> Path:
    """A new, empty folder `base` (or `base-2`, `base-3`, ... where that exists)."""
    base = Path(base)
    base.parent.mkdir(parents=True, exist_ok=True)
    for i in range(1, 10_000):
        path = base if i == 1 else base.with_name(f"{base.name}-{i}")
        try:
            path.mkdir()
            return path
        except FileExistsError:
            continue
    raise RunFolderError(f"no free run folder name beside {base}")


_held: dict[str, int] = {}  # folder -> file descriptor of its lock, held until the process ends


def lock(folder: str | os.PathLike) -> None:
    """Hold `folder`'s lock for the rest of this process (no-op where this process holds it already,
    or where the parent that started this process claimed it); RunFolderError where another process
    holds it."""
    folder = Path(folder)
    key = str(folder.resolve())
    if key in _held or os.environ.get(ENV_CLAIMED) == key:
        return
    folder.mkdir(parents=True, exist_ok=True)
    fd = os.open(folder / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        other = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
        os.close(fd)
        raise RunFolderError(f"{folder} is in use by another training process (pid {other}); wait for it to "
                             "end, or choose another --out") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
    _held[key] = fd


def release(folder: str | os.PathLike) -> None:
    """Let go of `folder`'s lock (where this process holds it)."""
    fd = _held.pop(str(Path(folder).resolve()), None)
    if fd is not None:
        os.close(fd)  # closing the descriptor releases the flock


def claimed_env(folder: str | os.PathLike) -> dict:
    """The environment of a child process that writes `folder` under its parent's lock."""
    return {**os.environ, ENV_CLAIMED: str(Path(folder).resolve())}


def claim(folder: str | os.PathLike, overwrite: bool = False) -> Path | None:
    """Lock `folder` for a new run. Where it holds a run already: RunFolderError (pointing at
    `--resume` and `--overwrite`), or with `overwrite` the old run is moved aside whole and its new
    place returned (None where there was nothing to move)."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise RunFolderError(f"--out {folder}: is a file, not a folder")
    lock(folder)  # before looking: another process may be starting a run there
    if not holds_run(folder):
        return None
    if not overwrite:
        raise RunFolderError(f"--out {folder} holds a run already; continue it with --resume {folder}, choose "
                             "another --out, or pass --overwrite to move the old run aside")
    aside = folder.with_name(f"{folder.name}.replaced-{time.strftime('%Y%m%d-%H%M%S')}")
    aside = new_folder(aside)  # a fresh name
    aside.rmdir()
    folder.rename(aside)  # the old run, its lock file too, moved whole
    release(folder)  # the lock moved with it; the new, empty folder gets its own
    lock(folder)
    return aside
