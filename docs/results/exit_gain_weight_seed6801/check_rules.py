"""The rules of run.sh applied to its results (written before the results existed): python check_rules.py DIR,
DIR holding eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes them."""
import json
import sys
from pathlib import Path

d = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
cv, sf = "constant_velocity", "social_forces"


def cells(dyn, one=False):
    sub = f"{'one-' if one else ''}{dyn}"  # eval-SUB as run.sh writes them, SUB as committed here
    path = d / f"eval-{sub}" if (d / f"eval-{sub}").exists() else d / sub
    m = json.loads((path / "results.json").read_text())["methods"]
    return {name: {int(n): c["pct_classified_at_t"] for n, c in m[name][dyn].items()} for name in m}


r = {dyn: cells(dyn) for dyn in (cv, sf)}
one = {dyn: cells(dyn, one=True) for dyn in (cv, sf)}
for dyn in (cv, sf):
    print(dyn)
    for name, c in r[dyn].items():
        print(f"  {name:15s}", " / ".join(f"{c[n]:.2f}" for n in sorted(c)), f"  lone {one[dyn][name][1]:.3f}%"
              f" ({round((100 - one[dyn][name][1]) * 8)} of 800 missed)")
g, u, s = "gain_s0", "uniform_s0", "start_s0"
diff = lambda a, b, dyn, n: r[dyn][a][n] - r[dyn][b][n]
rule1 = all(diff(g, u, cv, n) >= 1 for n in (20, 40)) and all(diff(g, u, sf, n) >= -0.5 for n in (20, 40))
print(f"rule 1 (gain_s0 vs uniform_s0): cv 20 {diff(g, u, cv, 20):+.2f}, 40 {diff(g, u, cv, 40):+.2f}; "
      f"sf 20 {diff(g, u, sf, 20):+.2f}, 40 {diff(g, u, sf, 40):+.2f} -> {'lead' if rule1 else 'not a lead'}")
for st in (u, g):
    lone = all(round((100 - one[dyn][st][1]) * 8) <= 4 for dyn in (cv, sf))
    ok = (all(diff(st, s, cv, n) >= 1 for n in (20, 40)) and all(diff(st, s, sf, n) >= -0.5 for n in (20, 40))
          and lone)
    print(f"rule 2 ({st} vs start_s0): cv 20 {diff(st, s, cv, 20):+.2f}, 40 {diff(st, s, cv, 40):+.2f}; "
          f"sf 20 {diff(st, s, sf, 20):+.2f}, 40 {diff(st, s, sf, 40):+.2f}; lone ok {lone} -> "
          f"{'lead' if ok else 'not a lead'}")
