"""run.sh's diagnostic rule applied to its results (written before they existed): python check_rules.py [DIR], DIR
holding eval-{constant_velocity,social_forces} (run.sh merge's, or as committed here)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import CV, SF, cells  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
r = {dyn: cells(d, dyn) for dyn in (CV, SF)}
for dyn in (CV, SF):
    print(dyn)
    for name, c in r[dyn].items():
        print(f"  {name:16s}", " / ".join(f"{c[n]:.2f}" for n in sorted(c)))
g = {(dyn, n): r[dyn]["mlp2_s0_140"][n] - r[dyn]["r4_140_s0"][n] for dyn in (CV, SF) for n in (20, 40)}
ok = g[CV, 20] >= 1.0 and g[CV, 40] >= 0.0 and g[SF, 20] >= -0.5 and g[SF, 40] >= -0.5
print("mlp2_s0_140 - r4_140_s0: " + ", ".join(f"{dyn[:2]} {n} {v:+.2f}" for (dyn, n), v in g.items())
      + (" -> a second seed next session" if ok else " -> the layers inside a round are dropped"))
