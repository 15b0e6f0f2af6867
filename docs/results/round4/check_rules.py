"""run.sh's rule applied to its results (written before the results existed): python check_rules.py DIR, DIR holding
eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes them (or without the `eval-` prefix, as
committed here)."""
import json
import sys
from pathlib import Path

d = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
cv, sf = "constant_velocity", "social_forces"
SEEDS = ("r4_140_s0", "r4_140_s1")  # round 4 + the 1-40 stage, named by their folders' basenames
MEAN = "2-seed mean"


def cells(dyn, one=False):
    sub = f"{'one-' if one else ''}{dyn}"
    path = d / f"eval-{sub}" if (d / f"eval-{sub}").exists() else d / sub
    m = json.loads((path / "results.json").read_text())["methods"]
    return {name: {int(n): c["pct_classified_at_t"] for n, c in m[name][dyn].items()} for name in m}


r = {dyn: cells(dyn) for dyn in (cv, sf)}
missed = {dyn: {name: round((100 - c[1]) * 8) for name, c in cells(dyn, one=True).items()} for dyn in (cv, sf)}
for dyn in (cv, sf):
    r[dyn][MEAN] = {n: sum(r[dyn][s][n] for s in SEEDS) / len(SEEDS) for n in r[dyn][SEEDS[0]]}
    print(dyn)
    for name, c in r[dyn].items():
        lone = f"  lone {missed[dyn][name]} of 800 missed" if name in missed[dyn] else ""
        print(f"  {name:16s}", " / ".join(f"{c[n]:.2f}" for n in sorted(c)), lone)
diff = lambda x, y, dyn, n: r[dyn][x][n] - r[dyn][y][n]
e, a = "attention_exit", "attention"
sa = all(diff(MEAN, e, cv, n) >= 1 for n in (20, 40))
sb = all(diff(MEAN, e, sf, n) >= -0.5 for n in (20, 40))
sc = all(diff(MEAN, a, dyn, n) >= -1.5 for dyn in (cv, sf) for n in (5, 10))
sd = all(missed[dyn][s] <= 4 for dyn in (cv, sf) for s in SEEDS)
print(f"(a) cv vs {e}: 20 {diff(MEAN, e, cv, 20):+.2f}, 40 {diff(MEAN, e, cv, 40):+.2f} -> {sa}")
print(f"(b) sf vs {e}: 20 {diff(MEAN, e, sf, 20):+.2f}, 40 {diff(MEAN, e, sf, 40):+.2f} -> {sb}")
print("(c) vs attention at 5 / 10: " + ", ".join(f"{dyn[:2]} {n} {diff(MEAN, a, dyn, n):+.2f}"
                                               for dyn in (cv, sf) for n in (5, 10)) + f" -> {sc}")
print("(d) lone missed per seed: " + ", ".join(f"{s} {dyn[:2]} {missed[dyn][s]}" for dyn in (cv, sf) for s in SEEDS)
      + f" -> {sd}")
print(f"bar (80 / 50 at 20 / 40 cv): {r[cv][MEAN][20]:.2f} / {r[cv][MEAN][40]:.2f}")
print("ship: replace attention_exit" if sa and sb and sc and sd else "attention_exit stays")
