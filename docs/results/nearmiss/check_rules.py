"""run.sh's RULE applied to its results (written 2026-12-24 22:16 UTC, before set 6856 existed):
python check_rules.py [DIR], DIR holding eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes
them (or as committed). Each line (r6, qr) under docs/results/ship_rule.py; if both pass, the larger mean (a) gain."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import CV, MEAN, apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
gains = {}
for line in ("r6", "qr"):
    print(f"== line {line}")
    r, passed = apply(d, (f"{line}_s0", f"{line}_s1"))
    gain = sum(r[CV][MEAN][n] - r[CV]["attention_exit"][n] for n in (20, 40)) / 2
    print(f"line {line}: {'passes' if passed else 'fails'}; mean (a) gain {gain:+.2f}\n")
    if passed:
        gains[line] = gain
print(f"ship: attention_exit becomes {max(gains, key=gains.get)}_s0 / _s1" if gains else "attention_exit stays")
