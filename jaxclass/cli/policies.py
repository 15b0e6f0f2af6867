"""The zoo's table: the shipped policies by role, `python -m jaxclass policies` (rows: `jaxclass.pretrained.zoo()`).

One row per shipped policy, read from its card: what it is for (the recommended one per use marked),
its network, what it was trained on (targets, dynamics, observation model, drones), its training
budget (the whole chain in words, the last stage's wall time and machine), and its held-out %
of targets classified with the right label at 75 s at 5 / 10 / 20 / 40 targets under both dynamics (`held_out` on the card,
written from committed evaluation results by `docs/scripts/tables.py`)."""

from __future__ import annotations

import argparse
import json
import sys

from jaxclass import pretrained

COUNTS = ("5", "10", "20", "40")
DYNAMICS = ("constant_velocity", "social_forces")


def _cell(held: dict | None, dynamics: str) -> str:
    if not held or dynamics not in held:
        return "n/a"
    return " / ".join(f"{held[dynamics][n]:.1f}" if n in held[dynamics] else "-" for n in COUNTS)


def _targets(t: dict) -> str:
    lo, hi = t["targets"]
    return f"{hi} target{'s' if hi > 1 else ''}" if lo == hi else f"{lo}-{hi} targets"


def compact(rows: list[dict]) -> str:
    """The zoo in four columns (the front page's): policy, use, network, what it was trained on."""
    lines = ["| policy | use it for | network | trained on (last stage) |", "|---|---|---|---|"]
    for r in rows:
        t = r["trained_on"]
        name = f"**`{r['name']}`**" if r["recommended"] else f"`{r['name']}`"
        on = (f"{_targets(t)}, {t['observation_model']} model"
              + (f", {t['drones']} drones" if t["drones"] > 1 else ""))
        lines.append(f"| {name} | {r['role']} | {r['network']} | {on} |")
    return "\n".join(lines)


def markdown(rows: list[dict]) -> str:
    """The zoo as one Markdown table."""
    lines = ["| policy | use it for | network | trained on | training | "
             "held-out % right at 5 / 10 / 20 / 40 targets: constant velocity | social forces |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        t = r["trained_on"]
        on = (f"{_targets(t)}, {t['dynamics']}, {t['observation_model']} model"
              + (f", {t['drones']} drones" if t["drones"] > 1 else ""))
        name = f"**`{r['name']}`**" if r["recommended"] else f"`{r['name']}`"
        wall = f"; last stage {r['train_wall_s'] / 60:.0f} min per seed on {r['machine']}" if r["train_wall_s"] else ""
        lines.append(f"| {name} | {r['role']} | {r['network']} | {on} (last stage) | {r['budget']}{wall} | "
                     f"{_cell(r['held_out'], DYNAMICS[0])} | {_cell(r['held_out'], DYNAMICS[1])} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    from jaxclass.cli.arguments import ArgumentParser

    ap = ArgumentParser(prog="python -m jaxclass policies", description=__doc__.split("\n\n")[0],
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true", help="the rows as JSON instead of a table")
    args = ap.parse_args(argv)
    rows = pretrained.zoo()
    if args.json:
        print(json.dumps(rows, indent=1))
        return 0
    print(markdown(rows))
    held = next((r["held_out"] for r in rows if r["held_out"]), None)
    if held:
        print(f"\nbold: recommended. Held-out figures: {held.get('episodes')} episodes per cell, evaluation seed "
              f"{held.get('seed')}, % of targets classified at 75 s ({held.get('source')}).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
