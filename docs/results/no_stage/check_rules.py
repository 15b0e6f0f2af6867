"""run.sh's RULE applied to its results (written 2026-12-24 07:12 UTC, before sets 6840 / 6842 exist):
python check_rules.py [DIR] [A|B], DIR holding A/ and B/, each with eval-{constant_velocity,social_forces} and
eval-one-{...} as run.sh writes them (or as committed)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
arm = sys.argv[2] if len(sys.argv) > 2 else "A"
seeds = ("h3_s0", "h3_s1") if arm == "A" else ("h4n_s0", "h4n_s1")  # round-only policies, named by their folders
_, passed = apply(d / arm, seeds)
print("ship: replace attention_exit" if passed else "attention_exit stays")
