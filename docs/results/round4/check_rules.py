"""run.sh's rule applied to its results (written before the results existed): python check_rules.py DIR, DIR holding
eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes them (or as committed here)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
_, passed = apply(d, ("r4_140_s0", "r4_140_s1"))  # round 4 + the 1-40 stage, named by their folders' basenames
print("ship: replace attention_exit" if passed else "attention_exit stays")
