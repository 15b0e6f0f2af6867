"""Validation shared by the network configs: clear errors naming the field and its range
(`jaxclass.validate`, the one format of every settings class)."""

from __future__ import annotations

from jaxclass.validate import check_int


def check_dims(config, *names: str, hi: int = 4096) -> None:
    """Each named field is an int in [1, hi]."""
    for name in names:
        check_int(config, name, 1, hi)


def check_hidden(config, name: str = "hidden", hi: int = 4096) -> None:
    """The named field is a non-empty tuple of ints in [1, hi]."""
    v = getattr(config, name)
    if not v or any(isinstance(h, bool) or not isinstance(h, int) or not 1 <= h <= hi for h in v):
        raise ValueError(f"{type(config).__name__}.{name} must be a non-empty tuple of ints in [1, {hi}], got {v!r}")


def check_warm_start(config) -> None:
    """`init_from` is a shipped policy's name or "" (a random start); `init_seed` an int >= 0."""
    if not isinstance(config.init_from, str):
        raise ValueError(f"{type(config).__name__}.init_from must be a shipped policy name or '', got {config.init_from!r}")
    if isinstance(config.init_seed, bool) or not isinstance(config.init_seed, int) or config.init_seed < 0:
        raise ValueError(f"{type(config).__name__}.init_seed must be an integer >= 0, got {config.init_seed!r}")
