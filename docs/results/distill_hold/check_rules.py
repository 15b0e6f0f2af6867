"""run.sh's LEAD rule applied to its results (written 2026-12-24 03:20 UTC, before hold_probe's searches had finished
and before this round started): python check_rules.py [DIR], DIR holding eval-{constant_velocity,social_forces} and
eval-one-{...} as run.sh writes them (or as committed here). hold_s0_140 is a lead iff it classifies >= +1.0 more
than r4_140_s0 at 20 AND 40 constant-velocity targets and misses at most 4 of 800 lone targets under each dynamics;
attention_exit is in the table, no rule."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import CV, SF, table  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
r, missed = table(d)
arm, control = "hold_s0_140", "r4_140_s0"
gain = {(dyn, n): r[dyn][arm][n] - r[dyn][control][n] for dyn in (CV, SF) for n in (20, 40)}
lone = all(missed[dyn][arm] <= 4 for dyn in (CV, SF))
verdict = "LEAD" if all(gain[CV, n] >= 1.0 for n in (20, 40)) and lone else "not a lead"
print(f"{arm} - {control}: " + ", ".join(f"{dyn[:2]} {n} {v:+.2f}" for (dyn, n), v in gain.items())
      + f"; lone missed cv {missed[CV][arm]} sf {missed[SF][arm]} -> {verdict}")
