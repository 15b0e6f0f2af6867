"""run.sh's `ship` rule applied to its results (written 2026-12-24 03:37 UTC, before either seed's round had finished):
python ship_check_rules.py [DIR], DIR holding eval-{constant_velocity,social_forces} and eval-one-{...} of set 6833 /
6834 as `run.sh ship` writes them (or as committed in ship/ here)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent / "ship")
_, passed = apply(d, ("hold_s0_140", "hold_s1_140"))  # the two held-label rounds + the 1-40 stage
print("ship: replace attention_exit" if passed else "attention_exit stays")
