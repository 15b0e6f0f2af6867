"""Value loss and classified share over training for the two team critics (docs/team.md, "Critic"):
python docs/scripts/critic_figure.py [DIR] reads DIR/metrics/{mean,pooled}_s{0,1}.jsonl (the runs'
metrics.jsonl) and writes DIR/critic_training.png."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(root: Path) -> Path:
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    for path in sorted((root / "metrics").glob("*.jsonl")):
        rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
        steps = [r["total_env_steps"] for r in rows]
        style = "-" if path.stem.startswith("mean") else "--"
        axes[0].plot(steps, [r["vf_loss"] for r in rows], style, label=path.stem)
        pts = [(r["total_env_steps"], 100 * r["classified_fraction"]) for r in rows if r.get("classified_fraction") is not None]
        axes[1].plot(*zip(*pts), style, label=path.stem)
    axes[0].set_ylabel("value loss (own rollouts)")
    axes[1].set_ylabel("% classified, training episodes")
    for ax in axes:
        ax.set_xlabel("team steps")
        ax.legend(fontsize=8)
    fig.suptitle("attention_team from stage 2: critic 'mean' (solid) vs 'pooled' (dashed)")
    fig.tight_layout()
    out = root / "critic_training.png"
    fig.savefig(out, dpi=110)
    return out


if __name__ == "__main__":
    print(main(Path(sys.argv[1] if len(sys.argv) > 1 else "docs/results/team_critic_seed7700")))
