"""A description of the machine a benchmark ran on, for its table and JSON."""

from __future__ import annotations

import os
import platform

import jax
import numpy as np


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
