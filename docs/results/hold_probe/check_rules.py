"""run.sh's LEAD rule applied to its results (written 2026-12-24 02:09 UTC, before the searches' results existed):
python check_rules.py [DIR], DIR holding label_noise_hold/label_noise.json and search_{hold,white}/results.json as
run.sh writes them (or as committed here). White's label snr is distill_levers/label_noise's (the same states)."""
import json
import sys
from pathlib import Path

here = Path(__file__).resolve().parent
d = Path(sys.argv[1]) if len(sys.argv) > 1 else here
white_ln = json.loads((here.parent / "distill_levers/label_noise/exit_to_round4_s0/label_noise.json").read_text())
hold_ln = json.loads((d / "label_noise_hold/label_noise.json").read_text())


def snr(table: dict, n: int) -> float:
    return table["counts"][str(n)]["argmax"]["snr"]


def pct(shape: str, n: int) -> float:
    m = json.loads((d / f"search_{shape}/results.json").read_text())["methods"]
    (name,) = m  # one method per run: the search around attention_exit
    return m[name]["constant_velocity"][str(n)]["pct_classified_at_t"]


sa = all(snr(hold_ln, n) >= 2 * snr(white_ln, n) for n in (20, 40))
sb = all(pct("hold", n) - pct("white", n) >= -1.0 for n in (20, 40))
print("(a) argmax snr hold / white: " + ", ".join(f"{n} {snr(hold_ln, n):.3f} / {snr(white_ln, n):.3f}"
                                                 for n in (20, 40)) + f" -> {sa}")
print("(b) search % classified at 75 s, cv, hold / white: "
      + ", ".join(f"{n} {pct('hold', n):.2f} / {pct('white', n):.2f} ({pct('hold', n) - pct('white', n):+.2f})"
                  for n in (20, 40)) + f" -> {sb}")
print("LEAD" if sa and sb else "not a lead")
