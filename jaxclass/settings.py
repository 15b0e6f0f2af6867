"""Frozen settings dataclasses to and from JSON-ready dicts, and `field=value` assignments.

One way to save and rebuild every settings class (`EnvParams` with its nested social-force,
walker, quadrotor and MPC settings, the network configs, `PPOConfig` with its tuple of phases,
`TrainConfig`, a tree of them), so that a run folder's
config.json and a policy file's header rebuild exactly the settings a run used. The command
lines' `--env dynamics=social_forces` and `--net num_heads=8` go through `assign`. The bottom
layer: it imports nothing from jaxclass.
"""

from __future__ import annotations

import dataclasses
import json


def to_dict(obj) -> dict:
    """Every field of a (nested) settings dataclass; tuples become lists."""
    def conv(v):
        if getattr(type(v), "flat_settings", False):  # e.g. EnvParams: its own flat record (its to_dict)
            return v.to_dict()
        if dataclasses.is_dataclass(v) and not isinstance(v, type):
            return {f.name: conv(getattr(v, f.name)) for f in dataclasses.fields(v)}
        if isinstance(v, (tuple, list)):
            return [conv(x) for x in v]
        return v

    return conv(obj)


def from_dict(cls, data, where: str | None = None):
    """`cls` built from `data` (a `to_dict` result, possibly with fields left out: those keep
    their defaults). Nested settings fields, and the items of a tuple of settings
    (`PPOConfig.phases`), are rebuilt by the type of their default; other lists become tuples.
    Unknown fields raise a ValueError naming them and the known ones."""
    where = where or cls.__name__
    if isinstance(data, cls):
        return data
    if getattr(cls, "flat_settings", False):  # e.g. EnvParams: its groups by flat field names
        return cls.from_dict(data, where)
    if not isinstance(data, dict):
        raise ValueError(f"{where} must be a JSON object of {cls.__name__} fields, got {data!r}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ValueError(f"unknown {where} field(s) {unknown}; known: {sorted(fields)}")
    kwargs = {}
    for name, value in data.items():
        default = _default(fields[name])
        if dataclasses.is_dataclass(default) and not isinstance(default, type):
            kwargs[name] = from_dict(type(default), value, f"{where}.{name}")
        elif isinstance(value, (list, tuple)) and _dataclass_items(default):  # e.g. PPOConfig.phases
            kwargs[name] = tuple(from_dict(type(default[0]), v, f"{where}.{name}[{i}]")
                                 for i, v in enumerate(value))
        elif isinstance(value, list):
            kwargs[name] = tuple(_tuple_item(v) for v in value)
        else:
            kwargs[name] = value
    return cls(**kwargs)


def _dataclass_items(default) -> bool:
    """Whether a field's default is a non-empty tuple of settings dataclasses (its items are rebuilt
    as that class)."""
    return isinstance(default, tuple) and bool(default) and all(
        dataclasses.is_dataclass(x) and not isinstance(x, type) for x in default)


def _tuple_item(v):
    return tuple(_tuple_item(x) for x in v) if isinstance(v, list) else v


def _default(field):
    if field.default is not dataclasses.MISSING:
        return field.default
    if field.default_factory is not dataclasses.MISSING:
        return field.default_factory()
    return None


def parse_assignment(text: str, flag: str) -> tuple[list[str], str]:
    """'a.b=value' -> (['a', 'b'], 'value'), or a ValueError naming `flag`."""
    name, sep, value = text.partition("=")
    path = name.strip().split(".")
    if not sep or not all(path):
        raise ValueError(f"{flag} takes FIELD=VALUE (e.g. {flag} dynamics=social_forces), got {text!r}")
    return path, value.strip()


def assign(obj, text: str, flag: str):
    """A copy of settings `obj` with one (possibly nested: `social.v0=3`) field set from the text
    `FIELD=VALUE`; the value is read by the type of the field's current value (bool: true/false,
    int, float, str, tuple: comma-separated or JSON). Errors name `flag`, the field and the known
    fields; the class's own checks then validate the value."""
    path, raw = parse_assignment(text, flag)
    return _assign(obj, path, raw, flag, type(obj).__name__)


def _assign(obj, path, raw, flag, where):
    names = [f.name for f in dataclasses.fields(obj)]
    flat = getattr(obj, "FLAT_GROUP", None) if getattr(type(obj), "flat_settings", False) else None
    if flat and path[0] in flat:  # a flat name (`--env focal_px=500`) is its group's field (`camera.focal_px`)
        group = flat[path[0]]
        return dataclasses.replace(obj, **{group: _assign(getattr(obj, group), path, raw, flag, where)})
    if flat and path[0] not in names:
        raise ValueError(f"{flag}: {where} has no field {path[0]!r}; known: {', '.join(flat)} (or GROUP.FIELD of the "
                         f"groups {', '.join(names)})")
    if path[0] not in names:
        raise ValueError(f"{flag}: {where} has no field {path[0]!r}; known: {', '.join(names)}")
    current = getattr(obj, path[0])
    if len(path) > 1:
        if not (dataclasses.is_dataclass(current) and not isinstance(current, type)):
            raise ValueError(f"{flag}: {where}.{path[0]} has no fields (it is {current!r})")
        value = _assign(current, path[1:], raw, flag, f"{where}.{path[0]}")
    elif dataclasses.is_dataclass(current) and not isinstance(current, type):
        try:
            value = from_dict(type(current), json.loads(raw), f"{where}.{path[0]}")
        except json.JSONDecodeError:
            raise ValueError(f"{flag}: {where}.{path[0]} takes a JSON object of fields or {path[0]}.FIELD=VALUE, "
                             f"got {raw!r}") from None
    else:
        value = parse_value(current, raw, f"{flag}: {where}.{path[0]}")
    return dataclasses.replace(obj, **{path[0]: value})


def parse_value(current, raw: str, what: str):
    """`raw` read as the type of `current` (a bool, int, float, str or tuple)."""
    try:
        if isinstance(current, bool):
            low = raw.lower()
            if low in ("1", "true", "yes", "on"):
                return True
            if low in ("0", "false", "no", "off"):
                return False
            raise ValueError
        if isinstance(current, int):
            return int(raw)
        if isinstance(current, float):
            return float(raw)
        if isinstance(current, tuple):
            if raw.startswith("["):
                return _tuple_item(json.loads(raw))
            items = [s.strip() for s in raw.split(",") if s.strip()]
            kind = type(current[0]) if current else int
            return tuple(parse_value(kind(), s, what) for s in items)
        if current is None or isinstance(current, str):
            return raw
    except (ValueError, json.JSONDecodeError):
        pass
    raise ValueError(f"{what} must be {type(current).__name__}-valued, got {raw!r}")
