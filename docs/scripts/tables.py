"""Every generated results table of README.md and docs/, and the shipped cards' held-out figures, from the
committed results JSON under docs/results/zoo/ (nothing typed by hand).

    python docs/scripts/tables.py                 # rewrite the tables and cards from the JSON
    python docs/scripts/tables.py --check         # exit 1 naming each table or card that differs
    python docs/scripts/tables.py --import DIR NAME   # slim an `evaluate --out DIR` into docs/results/zoo/NAME.json

A table lives between `<!-- generated: NAME -->` and `<!-- end generated: NAME -->` in a Markdown file;
`tests/test_tables.py` runs `--check`, so a table that drifts from its JSON fails the suite.
The JSON files are `python -m jaxclass.evaluate` results slimmed to the per-cell figures (the curves over
time left out), each with the command that made it.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ZOO = Path("docs/results/zoo")
COUNTS = ("5", "10", "20", "40")
DYNAMICS = ("constant_velocity", "social_forces")
KEPT = ("pct_classified_at_t", "pct_classified_at_t_stderr", "pct_classified_at_t_seed_std", "pct_correct_at_t",
        "pct_correct_at_t_stderr", "pct_correct_at_t_seed_std", "pct_misclassified_at_t", "pct_misclassified", "seeds")
METRIC = "pct_correct_at_t"  # classified with the right label at 75 s: under the synthetic model every label is right
# which evaluation gives each shipped policy's held-out figures: (results file, method)
HELD_OUT = {"attention": ("one_drone", "attention"), "lstm": ("one_drone", "lstm"),
            "deepsets": ("one_drone", "deepsets"), "single_target": ("one_drone", "single_target"),
            "attention_team": ("team", "attention_team"), "attention_cnn": ("cnn", "attention_cnn")}
# the front page's table: (label, results file, method)
FRONT = [("**`attention`** (recommended)", "one_drone", "attention"),
         ("`lstm` (baseline)", "one_drone", "lstm"),
         ("`deepsets` (baseline)", "one_drone", "deepsets"),
         ("`single_target`, sequential (baseline)", "one_drone", "single_target"),
         ("handcrafted (paper's rule)", "one_drone", "handcrafted"),
         ("**`attention_team`**, 2 drones (recommended)", "team", "attention_team"),
         ("handcrafted, 2 drones", "team", "handcrafted"),
         ("**`attention_cnn`**, CNN detector (recommended)", "cnn", "attention_cnn"),
         ("handcrafted, CNN detector", "cnn", "handcrafted")]


def slim(results: dict, command: str) -> dict:
    """An evaluate results.json without its per-step curves: the grid, and per method, dynamics and count the
    figures a table prints."""
    grid = {k: results[k] for k in ("targets", "dynamics", "drone", "episodes", "seed", "time_s", "cell_keys")
            if k in results}
    methods = {m: {d: {n: {k: cell[k] for k in KEPT if k in cell} for n, cell in by_n.items()}
                   for d, by_n in by_d.items()} for m, by_d in results["methods"].items()}
    return {"command": command, **grid, "methods": methods}


def load(root: Path = ROOT) -> dict:
    return {p.stem: json.loads(p.read_text()) for p in sorted((root / ZOO).glob("*.json"))
            if p.stem != "learning_curves"}


def held_out(sources: dict, name: str) -> dict | None:
    """A card's `held_out`: % classified at 75 s per dynamics and count, with where it comes from."""
    if name not in HELD_OUT or HELD_OUT[name][0] not in sources:
        return None
    src, method = HELD_OUT[name]
    data = sources[src]
    cells = data["methods"][method]
    return {"source": f"{ZOO}/{src}.json", "method": method, "episodes": data["episodes"], "seed": data["seed"],
            "time_s": data["time_s"],
            "metric": METRIC, **{d: {n: round(cells[d][n][METRIC], 1) for n in COUNTS if n in cells.get(d, {})}
               for d in DYNAMICS}}


def front_table(sources: dict, errors: bool = False) -> str:
    """Recommended policies against the baselines, both dynamics (the README's table; `errors`: with the
    standard errors, docs/results.md's copy)."""
    one = sources["one_drone"]
    head = ("| policy | " + " | ".join(f"CV {n}" for n in COUNTS) + " | " + " | ".join(f"SF {n}" for n in COUNTS)
            + " |")
    lines, worst = [head, "|---|" + "---|" * (2 * len(COUNTS))], 0.0
    for label, src, method in FRONT:
        if src not in sources or method not in sources[src]["methods"]:
            continue
        cells = sources[src]["methods"][method]
        row = [f"{cells[d][n][METRIC]:.1f}" + (f" ± {cells[d][n][METRIC + '_stderr']:.1f}" if errors else "")
               for d in DYNAMICS for n in COUNTS]
        worst = max([worst] + [cells[d][n][METRIC + "_stderr"] for d in DYNAMICS for n in COUNTS])
        lines.append(f"| {label} | " + " | ".join(row) + " |")
    wrong = [c.get("pct_misclassified_at_t", 0.0) for m in sources.get("cnn", {}).get("methods", {}).values()
             for by_n in m.values() for c in by_n.values()]
    cnn = f"; with the CNN detector at most {max(wrong):.1f}% of targets carry a wrong label at 75 s" if wrong else ""
    spread = "± standard error" if errors else f"standard errors (at most {worst:.1f} points) in docs/results.md"
    note = (f"% of targets classified with the right label at {one['time_s']:.0f} s (under the synthetic model every "
            f"label is right{cnn}; `pct_misclassified_at_t` in the JSON); {spread}; {one['episodes']} episodes per "
            f"cell (evaluation seed {one['seed']}, fixed before the runs; two-seed policies: the mean of their seeds). "
            "CV: constant velocity, SF: social forces; columns are target counts. Made by: "
            + "; ".join(f"`{sources[s]['command']}`" for s in ("one_drone", "team", "cnn") if s in sources)
            + f" (slimmed into `{ZOO}/`), then `python docs/scripts/tables.py`.")
    return "\n".join(lines) + "\n\n" + note


def zoo_table(sources: dict, root: Path = ROOT, short: bool = False) -> str:
    """The zoo (`python -m jaxclass policies`); `short`: the front page's four columns."""
    sys.path.insert(0, str(root))
    from jaxclass import pretrained
    from jaxclass.cli import policies as zoo

    rows = pretrained.zoo()
    for r in rows:  # the figures as the JSON says, whatever the installed cards hold
        r["held_out"] = held_out(sources, r["name"])
    return zoo.compact(rows) if short else zoo.markdown(rows)


def closing_block(sources: dict, root: Path = ROOT) -> str:
    """The main job's closing table as it printed it (`jaxclass.evaluation.closing_table.format_table`), from
    docs/results/zoo/main_job.json (the run's summary.json, with the command, machine and time)."""
    sys.path.insert(0, str(root))
    from jaxclass.evaluation.closing_table import format_table
    from jaxclass.sim import EnvParams

    if "main_job" not in sources:
        return "(not yet measured)"
    job = sources["main_job"]
    text = format_table(job["table"], EnvParams(), job["episodes"], job["seed"])
    return (f"```\n{text}\n```\n\n(`{job['command']}` on {job['machine']}, {job['date']}: {job['wall_min']:.1f} min "
            "for the whole command, the table included.)")


TABLES = {"front": lambda sources, root: front_table(sources), "zoo": zoo_table, "closing": closing_block,
          "front_full": lambda sources, root: front_table(sources, errors=True),
          "zoo_short": lambda sources, root: zoo_table(sources, root, short=True)}
FILES = ("README.md", "docs/results.md")
BLOCK = re.compile(r"(<!-- generated: (\w+) -->\n)(.*?)(<!-- end generated: \2 -->)", re.S)


def rewrite(text: str, sources: dict, root: Path) -> str:
    """`text` with every generated block made again from `sources`."""
    return BLOCK.sub(lambda m: m.group(1) + TABLES[m.group(2)](sources, root).rstrip("\n") + "\n" + m.group(4), text)


def stale(root: Path = ROOT, write: bool = False) -> list[str]:
    """The tables and cards that differ from the JSON (rewritten where `write`)."""
    sources, out = load(root), []
    for name in FILES:
        path = root / name
        if not path.exists():
            continue
        text = path.read_text()
        new = rewrite(text, sources, root)
        if new != text:
            out.append(name)
            if write:
                path.write_text(new)
    for name in HELD_OUT:
        path = root / "jaxclass" / "pretrained" / f"{name}.json"
        if not path.exists():
            continue
        card = json.loads(path.read_text())
        want = held_out(sources, name)
        if want is not None and card.get("held_out") != want:
            out.append(str(path.relative_to(root)))
            if write:
                path.write_text(json.dumps(dict(card, held_out=want), indent=1))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="exit 1 where a table or card differs from the JSON")
    ap.add_argument("--import", dest="import_", nargs=2, metavar=("DIR", "NAME"),
                    help="slim DIR/results.json (an evaluate --out) into docs/results/zoo/NAME.json")
    ap.add_argument("--command", default="", help="with --import: the evaluate command that made DIR")
    ap.add_argument("--root", type=Path, default=ROOT, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.import_:
        src, name = Path(args.import_[0]), args.import_[1]
        out = args.root / ZOO / f"{name}.json"
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(slim(json.loads((src / "results.json").read_text()), args.command), indent=1) + "\n")
        print(f"wrote {out}")
        return 0
    if args.check:
        bad = stale(args.root)
        for name in bad:
            print(f"{name}: differs from {ZOO}/*.json; run python docs/scripts/tables.py", file=sys.stderr)
        return 1 if bad else 0
    for name in stale(args.root, write=True):
        print(f"rewrote {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
