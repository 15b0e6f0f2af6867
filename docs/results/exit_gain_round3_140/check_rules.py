"""run.sh's rule applied to its results (written before the results existed; the shared terms moved to ../ship_rule.py
after, same verdict): python check_rules.py DIR, DIR holding eval-{constant_velocity,social_forces} and eval-one-{...}
as run.sh writes them (or without the `eval-` prefix, as committed here)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import CV as cv, MEAN, SF as sf, apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
r, passed = apply(d, ("r3_140_s0", "r3_140_s1"))  # round 3 + the 1-40 stage, named by their folders' basenames
r2 = ("r2_140_s0", "r2_140_s1")  # reported, no rule: what the third round adds over round 2 + the same stage
for dyn in (cv, sf):
    m2 = {n: sum(r[dyn][s][n] for s in r2) / 2 for n in r[dyn][r2[0]]}
    print(f"round 3 vs round 2 (each + stage, 2-seed means), {dyn[:2]}: "
          + ", ".join(f"{n} {r[dyn][MEAN][n] - m2[n]:+.2f}" for n in sorted(m2)))
print("ship: replace attention_exit" if passed else "attention_exit stays")
