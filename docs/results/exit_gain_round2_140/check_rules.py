"""run.sh's rule applied to its results (written before the results existed; the shared terms moved to ../ship_rule.py
after, same verdict): python check_rules.py DIR, DIR holding eval-{constant_velocity,social_forces} and eval-one-{...}
as run.sh writes them (or without the `eval-` prefix, as committed here)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
_, passed = apply(d, ("r2_140_s0", "r2_140_s1"))  # round 2 + the 1-40 stage, named by their folders' basenames
print("ship: replace attention_exit" if passed else "attention_exit stays")
