"""Learning curves of the shipped policies (docs/results/zoo/learning_curves.json, the per-update training
records taken off their cards in 0.2.0; stage boundaries from each card's config): docs/results/learning_curves.png."""

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
from jaxclass.train.config import TrainConfig  # noqa: E402


def smooth(y, k=15):
    y = np.array([np.nan if v is None else v for v in y], float)
    out = np.full_like(y, np.nan)
    for i in range(len(y)):
        w = y[max(0, i - k + 1):i + 1]
        if np.isfinite(w).any():
            out[i] = np.nanmean(w)
    return out


def main() -> int:
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    curves = json.loads((ROOT / "docs" / "results" / "zoo" / "learning_curves.json").read_text())
    for name, record in sorted(curves.items()):
        path = ROOT / "jaxclass" / "pretrained" / f"{name}.json"
        meta = json.loads(path.read_text())
        curve = record["rows"]
        steps = np.array([c[0] for c in curve]) / 1e6
        for ax, i in zip(axes, (1, 2)):
            ax.plot(steps, smooth([c[i] for c in curve]) * (100 if i == 2 else 1), label=path.stem)
        config = TrainConfig.from_dict(meta["config"])  # a card's config: the settings tree or the earlier flat format
        stages = [config.distill.steps] + [p.steps for p in config.ppo.phases]
        ends = np.cumsum([s for s in stages if s])[:-1] / 1e6
        for e in ends:
            for ax in axes:
                ax.axvline(e, color="grey", ls=":", lw=1)
    axes[0].set_ylabel("episode return (training episodes)")
    axes[1].set_ylabel("% classified (training episodes)")
    for ax in axes:
        ax.set_xlabel("env steps (millions)")
        ax.grid(alpha=0.3)
    axes[1].legend()
    fig.suptitle("training curves (moving mean over 15 updates; dotted: a new phase: 1-6 target fine-tuning, "
                 "or PPO after distillation)")
    out = ROOT / "docs" / "results" / "learning_curves.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
