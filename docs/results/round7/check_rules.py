"""run.sh's RULE applied to its results (written 2026-12-24 22:16 UTC, before set 6856 existed):
python check_rules.py [DIR] [SHIPPED], DIR holding eval-{...} as run.sh's merge writes them (nearmiss/'s table and
r7_sS); SHIPPED the line nearmiss/ shipped (r6 or qr; none: attention_exit's row is the shipped weights)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import ship_rule  # noqa: E402
from ship_rule import CV, SF  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
shipped = sys.argv[2] if len(sys.argv) > 2 else None
if shipped:  # the shipped line's 2-seed mean stands in for attention_exit: what the new one reads on these episodes
    cells = ship_rule.cells

    def cells_shipped(d, dyn, one=False, extra=()):
        c = cells(d, dyn, one, extra)
        if not one:
            c["attention_exit"] = {n: (c[f"{shipped}_s0"][n] + c[f"{shipped}_s1"][n]) / 2 for n in c[f"{shipped}_s0"]}
        return c
    ship_rule.cells = cells_shipped
r, passed = ship_rule.apply(d, ("r7_s0", "r7_s1"))
print("ship: replace attention_exit with r7_s0 / r7_s1" if passed else "attention_exit stays")
mean = lambda dyn, arm, n: (r[dyn][f"{arm}_s0"][n] + r[dyn][f"{arm}_s1"][n]) / 2
for dyn in (CV, SF):
    print(f"round {dyn[:2]} 20 / 40: r6 {mean(dyn, 'r6', 20):.2f} / {mean(dyn, 'r6', 40):.2f}, r7 {mean(dyn, 'r7', 20):.2f}"
          f" / {mean(dyn, 'r7', 40):.2f}; r7 - r6 {mean(dyn, 'r7', 20) - mean(dyn, 'r6', 20):+.2f} / "
          f"{mean(dyn, 'r7', 40) - mean(dyn, 'r6', 40):+.2f}")
