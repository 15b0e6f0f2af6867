"""run.sh's rule applied to its results (written before the results existed): python check_rules.py DIR, DIR holding
eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes them (or without the `eval-` prefix, as
committed here)."""
import json
import sys
from pathlib import Path

d = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
cv, sf = "constant_velocity", "social_forces"
START, NEW = "trained_gain_s0", "round2"


def cells(dyn, one=False):
    sub = f"{'one-' if one else ''}{dyn}"
    path = d / f"eval-{sub}" if (d / f"eval-{sub}").exists() else d / sub
    m = json.loads((path / "results.json").read_text())["methods"]
    return {name: {int(n): c["pct_classified_at_t"] for n, c in m[name][dyn].items()} for name in m}


r = {dyn: cells(dyn) for dyn in (cv, sf)}
missed = {dyn: {name: round((100 - c[1]) * 8) for name, c in cells(dyn, one=True).items()} for dyn in (cv, sf)}
for dyn in (cv, sf):
    print(dyn)
    for name, c in r[dyn].items():
        print(f"  {name:16s}", " / ".join(f"{c[n]:.2f}" for n in sorted(c)), f"  lone {missed[dyn][name]} of 800 missed")
diff = lambda dyn, n: r[dyn][NEW][n] - r[dyn][START][n]
ra = all(diff(cv, n) >= 1 for n in (20, 40))
rb = all(diff(sf, n) >= -0.5 for n in (20, 40))
rc = all(missed[dyn][NEW] <= 4 for dyn in (cv, sf))
print(f"(a) cv vs {START}: 20 {diff(cv, 20):+.2f}, 40 {diff(cv, 40):+.2f} -> {ra}")
print(f"(b) sf vs {START}: 20 {diff(sf, 20):+.2f}, 40 {diff(sf, 40):+.2f} -> {rb}")
print(f"(c) lone missed: cv {missed[cv][NEW]}, sf {missed[sf][NEW]} -> {rc}")
print(f"bar (80 / 50 at 20 / 40 cv): {r[cv][NEW][20]:.2f} / {r[cv][NEW][40]:.2f}")
print("lead for a second round" if ra and rb and rc else "not a lead")
