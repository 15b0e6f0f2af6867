"""run.sh's rule applied to its results (written before the results existed; the shared rule moved to
../ship_rule.py after, same verdict): python check_rules.py DIR, DIR holding eval-{constant_velocity,social_forces},
eval-one-{...} and attention's 5 / 10-target part ref1-{...} as run.sh writes them (as committed here)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import CV, MEAN, SF, apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
r, passed = apply(d, ("wide_r3_s0", "wide_r3_s1"), extra=("ref1-",))  # round 3 + layers + the two stages
r3 = ("r3_140_s0", "r3_140_s1")  # reported, no rule: what the layers + stages add over round 3 + its stage
for dyn in (CV, SF):
    m3 = {n: sum(r[dyn][s][n] for s in r3) / 2 for n in r[dyn][r3[0]]}
    print(f"wide_r3 vs r3_140 (2-seed means), {dyn[:2]}: " + ", ".join(f"{n} {r[dyn][MEAN][n] - m3[n]:+.2f}"
                                                                     for n in sorted(m3)))
print("ship: replace attention_exit" if passed else "attention_exit stays")
