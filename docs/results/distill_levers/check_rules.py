"""run.sh's LEAD rule applied to its results (written 2026-12-23, before the results existed): python check_rules.py
DIR, DIR holding eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes them (or as committed
here). An arm (its round + the 1-40 stage) is a lead iff it classifies >= +1.0 more than the control r4_140_s0 at 20 AND
40 constant-velocity targets and misses at most 4 of 800 lone targets under each dynamics. attention_exit is printed
beside, with no rule."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import CV, SF, table  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
CONTROL, ARMS = "r4_140_s0", ("lr3e5_s0_140", "mlp2_s0_140")
r, missed = table(d)
for arm in ARMS:
    gain = {n: r[CV][arm][n] - r[CV][CONTROL][n] for n in (20, 40)}
    lone = all(missed[dyn][arm] <= 4 for dyn in (CV, SF))
    lead = all(g >= 1.0 for g in gain.values()) and lone
    print(f"{arm}: cv vs {CONTROL} 20 {gain[20]:+.2f}, 40 {gain[40]:+.2f}; sf 20 "
          f"{r[SF][arm][20] - r[SF][CONTROL][20]:+.2f}, 40 {r[SF][arm][40] - r[SF][CONTROL][40]:+.2f}; lone missed "
          f"cv {missed[CV][arm]} sf {missed[SF][arm]} -> {'LEAD' if lead else 'not a lead'}")
