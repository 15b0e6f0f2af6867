"""run2.sh's rule applied to its results (written before them): python check_run2.py DIR, DIR holding run2.sh's
second{0,1}-DYN and run.sh's merged eval-DYN (as committed here)."""
import json
import sys
from pathlib import Path

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
cv, sf = "constant_velocity", "social_forces"


def cell(folder, dyn, n, name=None):
    m = json.loads((folder / "results.json").read_text())["methods"]
    c = m[name or next(iter(m))][dyn][str(n)]
    return c["pct_classified_at_t"], c["pct_classified_at_t_stderr"]


diff = {}
for dyn in (cv, sf):
    for s in (0, 1):
        b = [cell(d / f"second{s}-{dyn}", dyn, n) for n in (20, 40)]
        a = [cell(d / f"eval-{dyn}", dyn, n, f"wide_r3_s{s}")[0] for n in (20, 40)]
        print(f"{dyn} wide_r3b_s{s} " + " / ".join(f"{x:.2f} ± {e:.2f}" for x, e in b) + f"; wide_r3_s{s} "
              + " / ".join(f"{x:.2f}" for x in a) + "; diff " + " / ".join(f"{x[0] - y:+.2f}" for x, y in zip(b, a)))
        for (x, _), y, n in zip(b, a, (20, 40)):
            diff.setdefault((dyn, n), []).append(x - y)
m = {k: sum(v) / len(v) for k, v in diff.items()}
print(f"wide_r3b - wide_r3, 2-seed mean: cv {m[cv, 20]:+.2f} / {m[cv, 40]:+.2f}, sf {m[sf, 20]:+.2f} / {m[sf, 40]:+.2f}")
lead = all(m[cv, n] >= 0.5 for n in (20, 40)) and all(m[sf, n] >= -0.5 for n in (20, 40))
print(f"SECOND-STAGE LEAD (2-seed mean >= +0.5 at 20 and 40 cv, >= -0.5 at 20 and 40 sf): {lead}")
