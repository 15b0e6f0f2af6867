"""A description of the machine a benchmark ran on, for its table and JSON."""

from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path

import jax
import numpy as np

from jaxclass.files import write_text


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def describe() -> dict:
    devices = jax.devices()
    return {
        "cpu": cpu_model(),
        "cpu_cores": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "jax": jax.__version__,
        "numpy": np.__version__,
        "jax_backend": jax.default_backend(),
        "jax_devices": [d.device_kind for d in devices],
    }


def headline(info: dict) -> str:
    return (f"{info['cpu']} ({info['cpu_cores']} cores), JAX {info['jax']} on {info['jax_backend']} "
            f"[{', '.join(sorted(set(info['jax_devices'])))}], NumPy {info['numpy']}")


def write_result(out_dir: Path, name: str, info: dict, payload: dict, text: str | None = None) -> Path:
    """Write `<out_dir>/<name>-<backend>.json` atomically, with the benchmark name, date and machine
    (and the printed table as `.txt` beside it when `text` is given)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{name}-{info['jax_backend']}.json"
    write_text(path, json.dumps({"benchmark": name, "date": time.strftime("%Y-%m-%d"), "machine": info, **payload},
                                indent=2))
    if text is not None:
        write_text(path.with_suffix(".txt"), text.rstrip("\n") + "\n")
    return path
