"""run.sh's rule applied to its results (written before the results existed; exit_gain_round3_140's rule plus (e);
the shared terms moved to ../ship_rule.py after, same verdict): python check_rules.py DIR, DIR holding
eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes them (or as committed here)."""
import sys
from pathlib import Path

res = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(res))
from ship_rule import CV, apply, cells  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
SEEDS = ("r3_140_s0", "r3_140_s1")  # round 3 + the 1-40 stage, named by their folders' basenames
r, passed = apply(d, SEEDS)
# (e) pooled over sets 6811 (exit_gain_round3_140), 6813 (wide_round3) and this one: the mean of the three differences
sets = [cells(res / name, CV) for name in ("exit_gain_round3_140", "wide_round3")] + [r[CV]]
gain = lambda x, n: sum(x[s][n] for s in SEEDS) / len(SEEDS) - x["attention_exit"][n]
pooled = {n: sum(gain(x, n) for x in sets) / len(sets) for n in (20, 40)}
se = all(pooled[n] >= 1 for n in (20, 40))
print("(e) pooled over sets 6811 / 6813 / 6815, cv vs attention_exit: " + ", ".join(
    f"{n} {pooled[n]:+.2f} (per set " + " / ".join(f"{gain(x, n):+.2f}" for x in sets) + ")" for n in (20, 40))
      + f" -> {se}")
print("ship: replace attention_exit" if passed and se else "attention_exit stays")
