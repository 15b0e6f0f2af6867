"""Pool one method's cells over several evaluate result sets (disjoint episode seeds): the
episode-weighted mean of each cell's % right / wrong / classified at the evaluated time, its
standard error (the sets' standard errors combined: sqrt(sum n_i^2 se_i^2) / sum n_i; wrong has
none recorded, so the binomial one over targets), and the range over the sets.

    python docs/scripts/pool_results.py METHOD RESULTS.json [RESULTS.json ...] [--json OUT.json]
"""

import argparse
import json
import math
from pathlib import Path

FIELDS = ("pct_correct_at_t", "pct_misclassified_at_t", "pct_classified_at_t")


def pool(method: str, files: list[Path]) -> dict:
    """{dynamics: {targets: {field: {"mean", "stderr", "min", "max"}, "episodes", "sets"}}}."""
    cells: dict = {}
    seen: set = set()
    for f in files:
        r = json.loads(Path(f).read_text())
        if method not in r["methods"]:
            raise SystemExit(f"{f}: no method {method!r} (has {', '.join(r['methods'])})")
        key = (r["seed"], tuple(r["dynamics"]))
        if key in seen:
            raise SystemExit(f"{f}: seed {r['seed']} appears twice for {r['dynamics']}: the sets must be disjoint")
        seen.add(key)
        for dyn, by_n in r["methods"][method].items():
            for n, c in by_n.items():
                cells.setdefault(dyn, {}).setdefault(int(n), []).append((r["episodes"], c))
    out: dict = {}
    for dyn, by_n in cells.items():
        for n, rows in sorted(by_n.items()):
            total = sum(e for e, _ in rows)
            cell = {"episodes": total, "sets": len(rows)}
            for k in FIELDS:
                vals = [c[k] for _, c in rows]
                mean = sum(e * c[k] for e, c in rows) / total
                if f"{k}_stderr" in rows[0][1]:
                    se = math.sqrt(sum((e * c[f"{k}_stderr"]) ** 2 for e, c in rows)) / total
                else:
                    p = mean / 100.0
                    se = 100.0 * math.sqrt(max(p * (1 - p), 0.0) / (total * n))
                cell[k] = {"mean": mean, "stderr": se, "min": min(vals), "max": max(vals)}
            out.setdefault(dyn, {})[n] = cell
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("method")
    ap.add_argument("results", nargs="+", type=Path)
    ap.add_argument("--json", type=Path, help="also write the pooled table here")
    args = ap.parse_args(argv)
    table = pool(args.method, args.results)
    print(f"{args.method}, pooled over {len(args.results)} result files: mean ± s.e. [range over sets]")
    for dyn, by_n in table.items():
        for n, c in by_n.items():
            parts = [f"{k.split('_')[1]} {c[k]['mean']:.1f} ± {c[k]['stderr']:.1f} [{c[k]['min']:.1f}, {c[k]['max']:.1f}]"
                     for k in FIELDS]
            print(f"  {dyn:17s} {n:>3} targets, {c['episodes']:>4} episodes ({c['sets']} sets): " + "; ".join(parts))
    if args.json:
        args.json.write_text(json.dumps(table, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
