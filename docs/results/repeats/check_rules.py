"""run.sh's rule applied to its results (written before the results existed): python check_rules.py DIR, DIR holding
constant_velocity/ and social_forces/ (evaluate's folders with the k1 and k4 rows). For context, no rule: attention_exit
and the weight-average pair's seed-0 arms on the same episodes (docs/results/weight_average/, exit_gain_round3_140/)."""
import json
import sys
from pathlib import Path

d = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
here = Path(__file__).resolve().parent
cv, sf = "constant_velocity", "social_forces"


def cells(folder, dyn):
    m = json.loads((folder / dyn / "results.json").read_text())["methods"]
    return {Path(name).name: {int(n): (c["pct_classified_at_t"], c["pct_classified_at_t_stderr"])
                              for n, c in m[name][dyn].items()} for name in m}


r = {dyn: cells(d, dyn) for dyn in (cv, sf)}
context = {dyn: cells(here.parent / "weight_average", dyn) for dyn in (cv, sf)}
for dyn in (cv, sf):
    print(dyn)
    for name, c in list(r[dyn].items()) + [(k, v) for k, v in context[dyn].items() if k in ("attention_exit", "ema_s0",
                                                                                           "live_s0")]:
        print(f"  {name:15s}", " / ".join(f"{c[n][0]:.2f} ± {c[n][1]:.2f}" for n in (20, 40)))
diff = {dyn: {n: r[dyn]["k4"][n][0] - r[dyn]["k1"][n][0] for n in (20, 40)} for dyn in (cv, sf)}
for dyn in (cv, sf):
    print(f"k4 - k1, {dyn[:2]}: 20 {diff[dyn][20]:+.2f}, 40 {diff[dyn][40]:+.2f}")
lead = all(diff[cv][n] >= 0.5 for n in (20, 40)) and all(diff[sf][n] >= -0.5 for n in (20, 40))
print(f"repeats lead (k4 - k1 >= +0.5 at 20 and 40 cv, >= -0.5 at 20 and 40 sf): {lead}")
