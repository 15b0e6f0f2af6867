"""run.sh's RULE applied to its results (written 2026-12-24 08:27 UTC, before any round ran): python check_rules.py [DIR], DIR
holding eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes them (or as committed)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
_, passed = apply(d, ("nc3_s0", "nc3_s1"))  # three held rounds, no stage between them, named by their folders
print("ship: replace attention_exit" if passed else "attention_exit stays")
