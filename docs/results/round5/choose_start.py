"""round5/run.sh's START (written 2026-12-24 13:08 UTC, before halfrate's evaluation on set 6848 finished or was
looked at): python choose_start.py [HALFRATE_DIR] prints hr, h4n or h3.
hr if halfrate's rule said ship; else whichever of attention_exit (h3), the halfrate round's 2-seed mean (hr) and the
4th 1x round's 2-seed mean (h4n) has the highest 20 + 40 cv sum on set 6848 (halfrate's merged evaluation)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from ship_rule import CV, cells  # noqa: E402

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "halfrate")
if (d / "rules_output.txt").read_text().strip().splitlines()[-1].startswith("ship: replace"):
    print("hr")
else:
    c = cells(d, CV)
    two = lambda a, b: sum((c[a][n] + c[b][n]) / 2 for n in (20, 40))
    score = {"h3": sum(c["attention_exit"][n] for n in (20, 40)), "hr": two("hr_s0", "hr_s1"),
             "h4n": two("h4n_s0", "h4n_s1")}
    print(max(score, key=score.get))
