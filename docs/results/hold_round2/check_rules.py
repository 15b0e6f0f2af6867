"""run.sh's RULE applied to its results (written 2026-12-24 05:02 UTC, before either round ran): python check_rules.py
[DIR], DIR holding eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes them (or as committed)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
_, passed = apply(d, ("h2_s0_140", "h2_s1_140"))  # two held rounds + the 1-40 stage, named by their folders
print("ship: replace attention_exit" if passed else "attention_exit stays")
