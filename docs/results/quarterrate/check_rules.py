"""run.sh's RULE applied to its results (written 2026-12-24 15:45 UTC, before any of its rounds ran):
python check_rules.py [DIR], DIR holding eval-{constant_velocity,social_forces} and eval-one-{...} as run.sh writes
them (or as committed). Then the curve beside it (no rule): 2-seed means of qr - hr and hr - h4n."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import CV, SF, apply  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
r, passed = apply(d, ("qr_s0", "qr_s1"))  # the quarter-rate, four-times-as-long round, named by its folders
print("ship: replace attention_exit" if passed else "attention_exit stays")
mean = lambda dyn, arm, n: (r[dyn][f"{arm}_s0"][n] + r[dyn][f"{arm}_s1"][n]) / 2
for dyn in (CV, SF):
    print(f"curve {dyn[:2]} 20 / 40: 1x h4n {mean(dyn, 'h4n', 20):.2f} / {mean(dyn, 'h4n', 40):.2f}, "
          f"2x hr {mean(dyn, 'hr', 20):.2f} / {mean(dyn, 'hr', 40):.2f}, 4x qr {mean(dyn, 'qr', 20):.2f} / "
          f"{mean(dyn, 'qr', 40):.2f}; qr - hr {mean(dyn, 'qr', 20) - mean(dyn, 'hr', 20):+.2f} / "
          f"{mean(dyn, 'qr', 40) - mean(dyn, 'hr', 40):+.2f}, hr - h4n {mean(dyn, 'hr', 20) - mean(dyn, 'h4n', 20):+.2f}"
          f" / {mean(dyn, 'hr', 40) - mean(dyn, 'h4n', 40):+.2f}")
