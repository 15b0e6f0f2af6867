"""Right and wrong labels at 75 s per CNN / fusion / reading variant (docs/perception.md, "Right
labels"), from the results.json of each variant's folder under docs/results/cnn_right_labels/.

    python docs/scripts/right_labels_figure.py
"""

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parents[1] / "results" / "cnn_right_labels"
VARIANTS = json.loads((HERE / "variants.json").read_text())  # [[folder, label], ...] in table order

fig, axes = plt.subplots(1, 3, figsize=(15, 0.45 * len(VARIANTS) * 2 + 1.5), sharey=True, constrained_layout=True)
for ax, n in zip(axes, ("10", "20", "40")):
    labels, rows = [], []
    for folder, label in VARIANTS:
        r = json.loads((HERE / folder / "results.json").read_text())
        for method, by_dyn in r["methods"].items():
            c = by_dyn["constant_velocity"][n]
            labels.append(f"{method}: {label}")
            rows.append((c["pct_correct_at_t"], c["pct_misclassified_at_t"], c["pct_classified_at_t"]))
    y = range(len(rows))
    ax.barh(y, [r[0] for r in rows], color="tab:green", label="right")
    ax.barh(y, [r[1] for r in rows], left=[r[0] for r in rows], color="tab:red", label="wrong")
    ax.set_yticks(list(y), labels, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(0, 100)
    ax.set_title(f"{n} targets")
    ax.set_xlabel("% of targets at 75 s")
    ax.grid(axis="x", alpha=0.3)
axes[0].legend(loc="lower left")
fig.suptitle("CNN in the loop, constant velocity, 24 fixed episodes per cell (seed 2024)")
fig.savefig(HERE / "right_and_wrong_labels.png", dpi=90)
print(f"wrote {HERE / 'right_and_wrong_labels.png'}")
