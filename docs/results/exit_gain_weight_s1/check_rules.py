"""run.sh's ship rule applied to its results (written before the results existed): python check_rules.py DIR,
DIR holding ship-{constant_velocity,social_forces} and ship-one-{...} as run.sh writes them (or those names without
the `ship-` prefix, as committed here)."""
import json
import sys
from pathlib import Path

d = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
cv, sf = "constant_velocity", "social_forces"
SEEDS = ("trained_gain_s0", "gain_s1")  # the two gain-weighted students, named by their folders' basenames


def cells(dyn, one=False):
    sub = f"{'one-' if one else ''}{dyn}"
    path = d / f"ship-{sub}" if (d / f"ship-{sub}").exists() else d / sub
    m = json.loads((path / "results.json").read_text())["methods"]
    return {name: {int(n): c["pct_classified_at_t"] for n, c in m[name][dyn].items()} for name in m}


r = {dyn: cells(dyn) for dyn in (cv, sf)}
one = {dyn: cells(dyn, one=True) for dyn in (cv, sf)}
for dyn in (cv, sf):
    r[dyn]["gain (2-seed mean)"] = {n: sum(r[dyn][s][n] for s in SEEDS) / len(SEEDS) for n in r[dyn][SEEDS[0]]}
missed = {dyn: {name: round((100 - c[1]) * 8) for name, c in one[dyn].items()} for dyn in (cv, sf)}
for dyn in (cv, sf):
    print(dyn)
    for name, c in r[dyn].items():
        lone = f"  lone {missed[dyn][name]} of 800 missed" if name in missed[dyn] else ""
        print(f"  {name:20s}", " / ".join(f"{c[n]:.2f}" for n in sorted(c)), lone)
g, e, a = "gain (2-seed mean)", "attention_exit", "attention"
diff = lambda x, y, dyn, n: r[dyn][x][n] - r[dyn][y][n]
ra = all(diff(g, e, cv, n) >= 1 for n in (20, 40))
rb = all(diff(g, e, sf, n) >= -0.5 for n in (20, 40))
rc = all(diff(g, a, dyn, n) >= -1.5 for dyn in (cv, sf) for n in (5, 10))
rd = all(missed[dyn][s] <= 4 for dyn in (cv, sf) for s in SEEDS)
print(f"(a) cv vs attention_exit: 20 {diff(g, e, cv, 20):+.2f}, 40 {diff(g, e, cv, 40):+.2f} -> {ra}")
print(f"(b) sf vs attention_exit: 20 {diff(g, e, sf, 20):+.2f}, 40 {diff(g, e, sf, 40):+.2f} -> {rb}")
print("(c) vs attention at 5 / 10: " + ", ".join(f"{dyn[:2]} {n} {diff(g, a, dyn, n):+.2f}" for dyn in (cv, sf)
                                               for n in (5, 10)) + f" -> {rc}")
print("(d) lone missed per seed: " + ", ".join(f"{s} {dyn[:2]} {missed[dyn][s]}" for dyn in (cv, sf) for s in SEEDS)
      + f" -> {rd}")
print("ship: replace attention_exit" if ra and rb and rc and rd else "attention_exit stays")
