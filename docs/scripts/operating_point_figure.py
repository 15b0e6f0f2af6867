"""Right and wrong labels of the shipped attention_cnn against the mean pool's information power
(`EnvParams.fusion_info_power`), from the tuning set's results (docs/perception.md, "The mean pool's
operating point"): python docs/scripts/operating_point_figure.py [RESULTS_DIR]"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DYNAMICS = ("constant_velocity", "social_forces")


def read(results_dir: Path) -> dict:
    """{(dynamics, targets): [(power, right %, right s.e., wrong %), ...]} from p{P}-{dynamics}/results.json."""
    cells = {}
    for path in sorted(results_dir.glob("p*-*/results.json")):
        power = float(path.parent.name[1:].split("-")[0])
        r = json.loads(path.read_text())
        for dyn, per in r["methods"]["attention_cnn"].items():
            for n, c in per.items():
                cells.setdefault((dyn, int(n)), []).append(
                    (power, c["pct_correct_at_t"], c["pct_correct_at_t_stderr"], c["pct_misclassified_at_t"]))
    return {k: sorted(v) for k, v in cells.items()}


def main(results_dir: Path) -> Path:
    cells = read(results_dir)
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    for col, dyn in enumerate(DYNAMICS):
        for n, style in ((20, "o-"), (40, "s-")):
            rows = cells.get((dyn, n), [])
            if not rows:
                continue
            p, right, se, wrong = zip(*rows)
            axes[0, col].errorbar(p, right, yerr=se, fmt=style, capsize=3, label=f"{n} targets")
            axes[1, col].plot(p, wrong, style, label=f"{n} targets")
        axes[0, col].axhline(80.0, color="grey", ls=":", lw=1)
        axes[1, col].axhline(3.0, color="red", ls=":", lw=1)
        axes[0, col].set_title(dyn.replace("_", " "))
        axes[1, col].set_xlabel("fusion_info_power (mean pool)")
        axes[0, col].legend(fontsize=8)
    axes[0, 0].set_ylabel("% right at 75 s")
    axes[1, 0].set_ylabel("% wrong at 75 s")
    fig.suptitle("attention_cnn (2 seeds), CNN in the loop, tuning set (seed 9800, 40 episodes)")
    fig.tight_layout()
    out = results_dir / "right_wrong_vs_power.png"
    fig.savefig(out, dpi=110)
    return out


if __name__ == "__main__":
    print(main(Path(sys.argv[1] if len(sys.argv) > 1 else "docs/results/cnn_operating_point_seed9800")))
