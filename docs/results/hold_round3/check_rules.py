"""run.sh's RULE applied to its results (written 2026-12-24 06:17 UTC, before either round ran):
python check_rules.py [DIR] [3|4], DIR holding eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh
writes them (or as committed); round 4's are in DIR/r4/."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
rnd = int(sys.argv[2]) if len(sys.argv) > 2 else 3
_, passed = apply(d / "r4" if rnd == 4 else d, (f"h{rnd}_s0_140", f"h{rnd}_s1_140"))  # round + the 1-40 stage
print("ship: replace attention_exit" if passed else "attention_exit stays")
