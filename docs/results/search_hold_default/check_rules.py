"""run.sh's RULE applied to its results (written 2026-12-24 04:25 UTC, before either arm ran):
python check_rules.py [DIR], DIR holding search_{hold,white}/results.json as run.sh writes them (or as committed here)."""
import json
import sys
from pathlib import Path

d = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent


def cell(shape: str, n: int) -> tuple[float, float]:
    m = json.loads((d / f"search_{shape}/results.json").read_text())["methods"]
    (name,) = m  # one method per run: the default search around attention_exit
    c = m[name]["constant_velocity"][str(n)]
    return c["pct_classified_at_t"], c["pct_classified_at_t_stderr"]


gain = {n: cell("hold", n)[0] - cell("white", n)[0] for n in (20, 40)}
print("default search (16 x 24, raw) % classified at 75 s, cv, hold / white: "
      + ", ".join(f"{n} {cell('hold', n)[0]:.2f} ± {cell('hold', n)[1]:.2f} / {cell('white', n)[0]:.2f} ± "
                  f"{cell('white', n)[1]:.2f} ({gain[n]:+.2f})" for n in (20, 40)))
print("perturb_shape default -> hold" if all(g >= 1.0 for g in gain.values()) else "perturb_shape default stays white")
