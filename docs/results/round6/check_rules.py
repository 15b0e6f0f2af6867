"""run.sh's RULE applied to its results (written 2026-12-24 13:26 UTC, before any of its rounds ran):
python check_rules.py [DIR], DIR holding eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes
them (or as committed)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
_, passed = apply(d, ("r6_s0", "r6_s1"))  # the sixth held round (halfrate recipe), named by its folders
print("ship: replace attention_exit" if passed else "attention_exit stays")
