"""Validation shared by the network configs: clear errors naming the field and its range."""

from __future__ import annotations


def check_dims(config, *names: str, hi: int = 4096) -> None:
    """Each named field is an int in [1, hi]."""
    for name in names:
        v = getattr(config, name)
        if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= hi:
            raise ValueError(f"{type(config).__name__}.{name} must be an int in [1, {hi}], got {v!r}")


def check_hidden(config, name: str = "hidden", hi: int = 4096) -> None:
    """The named field is a non-empty tuple of ints in [1, hi]."""
    v = getattr(config, name)
    if not v or any(isinstance(h, bool) or not isinstance(h, int) or not 1 <= h <= hi for h in v):
        raise ValueError(f"{type(config).__name__}.{name} must be a non-empty tuple of ints in [1, {hi}], got {v!r}")
