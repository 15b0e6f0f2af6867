"""Range checks for the frozen settings dataclasses (`EnvParams`, `PPOConfig`, the network, MPC
and walker configs): one error format everywhere, naming the class, the field, the allowed range
and the value given (`owner`: the class an error names instead of the object's own, e.g. "EnvParams"
for its groups, so that an error names the setting as users write it). The bottom layer: it imports
nothing from jaxclass.
"""

from __future__ import annotations

import math


def check_int(obj, name: str, lo: int, hi: int, hi_name: str | None = None, owner: str | None = None) -> None:
    """`obj.name` is an int (not a bool) in [lo, hi]; `hi_name` names a bound set by another field."""
    v = getattr(obj, name)
    cls = owner or type(obj).__name__
    if isinstance(v, bool) or not isinstance(v, int):
        raise ValueError(f"{cls}.{name} must be an int, got {v!r}")
    if not lo <= v <= hi:
        raise ValueError(f"{cls}.{name} must be in [{lo}, {f'{hi_name}={hi}' if hi_name else hi}], got {v}")


def check_float(obj, name: str, lo: float, hi: float = math.inf, open_lo: bool = False, open_hi: bool = False,
                lo_text: str | None = None, owner: str | None = None) -> None:
    """`obj.name` is a finite number in [lo, hi] (either end open); `lo_text` names a bound set by
    another field."""
    v = getattr(obj, name)
    cls = owner or type(obj).__name__
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{cls}.{name} must be a number, got {v!r}")
    if not (math.isfinite(v) and (v > lo if open_lo else v >= lo) and (v < hi if open_hi else v <= hi)):
        raise ValueError(f"{cls}.{name} must be finite and in {'(' if open_lo else '['}{lo_text or lo}, {hi}"
                         f"{')' if open_hi else ']'}, got {v!r}")


def check_choice(obj, name: str, choices: tuple, owner: str | None = None) -> None:
    """`obj.name` is one of `choices` (a setting that names a model, method or precision)."""
    v = getattr(obj, name)
    if v not in choices:
        raise ValueError(f"{owner or type(obj).__name__}.{name} must be one of {choices}, got {v!r}")


def check_type(obj, name: str, kind, what: str, owner: str | None = None) -> None:
    """`obj.name` is an instance of `kind` (`what` says what it must be, e.g. "a path string")."""
    v = getattr(obj, name)
    if not isinstance(v, kind):
        raise ValueError(f"{owner or type(obj).__name__}.{name} must be {what}, got {v!r}")
