"""Files written for later loading: data only, written atomically, checked on load.

Every trained artifact (training checkpoints, final policies, shipped policies) is a NumPy `.npz`
read with `allow_pickle=False`, so loading a file never runs code from it (a pickle does: a crafted
`policy.pkl` could run any command). A pytree is stored as its leaves ("0000", "0001", ...) plus a
JSON metadata entry that holds the tree's structure; `load_tree` rebuilds the tree from a template
made from the same config and checks structure and every shape, and any unreadable, truncated or
mismatched file gives one `ArtifactError` line. `atomic_write` is the one temporary-file, fsync,
rename helper: a crash or Ctrl-C mid-write leaves the previous file intact, and a failed write (a
full or read-only disk) removes its temporary file and raises `WriteError`, one line naming the file.
"""

from __future__ import annotations

import json
import re
import os
import zipfile
from pathlib import Path
from typing import Callable

import jax
import numpy as np

META = "__meta__"
FORMAT = 2
POLICY_FILE = "policy.npz"  # the final policy in a run folder of python -m jaxclass.train


class ArtifactError(ValueError):
    """A file that cannot be loaded: missing, not ours, truncated, corrupted, or of another config."""


class WriteError(OSError):
    """A file that could not be written (full disk, read-only or missing folder, no permission):
    its message names the file and the cause in one line; the file's previous version is intact."""

    EXIT_CODE = 74  # the command lines' exit status for it (sysexits.h EX_IOERR): retry once the disk is fixed

    def __str__(self) -> str:
        return self.strerror or super().__str__()


def write_error(path: str | os.PathLike, err: OSError) -> WriteError:
    """`err` (raised while writing `path`) as one `WriteError` line: "could not write PATH: No space left on device"."""
    if isinstance(err, WriteError):
        return err
    return WriteError(err.errno, f"could not write {path}: {err.strerror or err}")


def _via_temporary(path: Path, tmp: Path, save: Callable) -> None:
    """`save(tmp)`, then rename `tmp` over `path`; on any failure `tmp` is removed and `path` keeps its
    previous content (an OSError becomes `WriteError`, an interrupt stays one)."""
    try:
        save(tmp)
        os.replace(tmp, path)
    except BaseException as err:
        tmp.unlink(missing_ok=True)
        if isinstance(err, OSError):
            raise write_error(path, err) from None
        raise


def atomic_write(path: str | os.PathLike, write: Callable) -> None:
    """`write(f)` into a temporary file beside `path`, fsync, then rename it over `path`. On any
    failure (an OSError becomes `WriteError`, an interrupt stays one) the temporary file is removed
    and `path` keeps its previous content."""
    path = Path(path)

    def save(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())

    _via_temporary(path, path.with_name(f".{path.name}.tmp"), save)


def atomic_save(path: str | os.PathLike, save: Callable) -> None:
    """`save(tmp)` writes a file at the path it is given (a figure, an animation: writers that pick the format
    from the suffix); it goes to a temporary name with `path`'s suffix, then is renamed over `path`. On any
    failure the temporary file is removed (an OSError becomes `WriteError`)."""
    path = Path(path)
    _via_temporary(path, path.with_name(f".{path.stem}.tmp{path.suffix}"), save)


def append_text(path: str | os.PathLike, text: str) -> None:
    """Append `text` to `path`; where the write fails part-way the file is cut back to its previous
    length (no half line is left), and the failure is a `WriteError`."""
    path, data = Path(path), text.encode()
    try:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    except OSError as err:
        raise write_error(path, err) from None
    try:
        size = os.fstat(fd).st_size
        try:
            while data:
                data = data[os.write(fd, data):]
        except BaseException as err:
            os.ftruncate(fd, size)
            if isinstance(err, OSError):
                raise write_error(path, err) from None
            raise
    finally:
        os.close(fd)


def write_text(path: str | os.PathLike, text: str) -> None:
    atomic_write(path, lambda f: f.write(text.encode()))


def save_tree(path: str | os.PathLike, tree, meta: dict) -> None:
    """Write a pytree's leaves and `meta` (JSON-able) as one `.npz`, atomically."""
    leaves, treedef = jax.tree_util.tree_flatten(tree)
    arrays = {f"{i:04d}": np.asarray(x) for i, x in enumerate(leaves)}
    header = {"format": FORMAT, "structure": str(treedef), "meta": meta}
    arrays[META] = np.frombuffer(json.dumps(header).encode(), np.uint8)
    atomic_write(path, lambda f: np.savez(f, **arrays))


def _open(path: Path) -> tuple[dict, dict]:
    if not path.exists():
        legacy = path.with_suffix(".pkl")
        if legacy.exists():
            raise ArtifactError(
                f"{legacy} is a pickle from an older jaxclass and is not loaded (a pickle can run code); "
                f"if you made it yourself, convert it: python scripts/convert_pickle.py {legacy.parent}")
        raise ArtifactError(f"{path}: no such file")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
        header = json.loads(arrays.pop(META).tobytes().decode())
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, UnicodeDecodeError) as err:
        raise ArtifactError(f"{path}: not a readable jaxclass file (truncated or corrupted?): "
                            f"{type(err).__name__}") from None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise ArtifactError(f"{path}: unknown file format {header.get('format') if isinstance(header, dict) else None!r}")
    return header, arrays


def has_header(path: str | os.PathLike) -> bool:
    """Whether the `.npz` at `path` carries this format's header (a file of the earlier shipped
    format, `jaxclass.compat`, has none); ArtifactError where it is not a readable `.npz`."""
    try:
        with np.load(path, allow_pickle=False) as data:
            return META in data.files
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as err:
        raise ArtifactError(f"{path}: not a readable shipped policy (truncated or corrupted?): {type(err).__name__}") \
            from None


def read_meta(path: str | os.PathLike) -> dict:
    return _open(Path(path))[0]["meta"]


def read_stored(path: str | os.PathLike) -> tuple[dict, dict]:
    """(meta, stored arrays) of a `save_tree` file, read once: `load_tree(path, template, stored=...)`
    fits the arrays to a template built from the meta without reading the file again."""
    header, arrays = _open(Path(path))
    return header["meta"], {"header": header, "arrays": arrays}


def _without_fields(structure: str, node: str, fields: tuple[str, ...]) -> str:
    """`structure` (a treedef's text) as it was before `fields` were added to the dataclass named
    `node`, whose children are all leaves."""
    def drop(m):
        names = [n.strip() for n in m.group(1).split(",") if n.strip()]
        keep = [n for n in names if n.strip("'") not in fields]
        return f"{node}[({', '.join(keep)}{',' if len(keep) == 1 else ''})], [{', '.join(['*'] * len(keep))}])"
    return re.sub(re.escape(node) + r"\[\(([^()]*)\)\], \[(?:\*, )*\*\]\)", drop, structure)


def load_tree(path: str | os.PathLike, template, leading_axis: bool = False, added: dict | None = None,
              stored: dict | None = None):
    """(tree, meta) of a `save_tree` file with `template`'s structure and leaf shapes (with
    `leading_axis`, every leaf has one more leading axis, e.g. training seeds, of any length).

    `added` {dataclass name: field names}: fields added to a dataclass of all-leaf children since
    older files were written; a file without them loads, and those leaves keep the template's
    values (`jaxclass.compat.ADDED_FIELDS`: old training checkpoints still resume). `stored`: what
    `read_stored(path)` returned (the file is not read again)."""
    path = Path(path)
    header, arrays = _open(path) if stored is None else (stored["header"], stored["arrays"])
    flat, treedef = jax.tree_util.tree_flatten_with_path(template)
    leaves_t = [leaf for _, leaf in flat]
    old = str(treedef)
    fresh = [False] * len(flat)
    if header["structure"] != old and added:
        for node, fields in added.items():
            old = _without_fields(old, node, tuple(fields))
        if header["structure"] == old:
            names = {f for fields in added.values() for f in fields}
            fresh = [getattr(p[-1], "name", None) in names for p, _ in flat]  # the leaf's own attribute name
    if header["structure"] != old or len(arrays) != len(leaves_t) - sum(fresh):
        raise ArtifactError(f"{path}: does not match this configuration (different parameter tree: "
                            f"{len(arrays)} arrays for {len(leaves_t)} leaves)")
    leaves, j = [], 0
    for i, t in enumerate(leaves_t):
        if fresh[i]:  # an added field: the template's value, zeros (the reset value) where it is abstract
            leaves.append(np.zeros(t.shape, t.dtype) if isinstance(t, jax.ShapeDtypeStruct) else np.asarray(t))
            continue
        a = arrays[f"{j:04d}"]
        j += 1
        want = np.shape(t)
        got = a.shape[1:] if leading_axis else a.shape
        if got != want or (leading_axis and a.ndim == 0):
            raise ArtifactError(f"{path}: array {i} has shape {a.shape}, this configuration wants "
                                f"{('(seeds,) + ' if leading_axis else '') + str(want)}")
        leaves.append(a)
    return jax.tree_util.tree_unflatten(treedef, leaves), header["meta"]
