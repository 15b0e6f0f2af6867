"""What a run reports: per-update metric rows, the progress line, the closing summary, the
learning-curve figure and the closing table (this run against the handcrafted rule and the
shipped attention policy, `jaxclass.evaluation.closing_table`)."""

from __future__ import annotations

import json
import time
import warnings
from pathlib import Path

import numpy as np

from jaxclass import files, nets
from jaxclass.evaluation import closing_table
from jaxclass.policies import load_policy
from jaxclass.train.stages import stages_of


def host_metrics(metrics: dict) -> list[dict]:
    """Per-update rows from chunk metrics shaped (seeds, updates): seed means and per-seed lists."""
    m = {k: np.asarray(v, np.float64) for k, v in metrics.items()}
    rows = []
    for u in range(next(iter(m.values())).shape[1]):
        row = {}
        for k, v in m.items():
            col = v[:, u]
            row[k] = None if np.all(np.isnan(col)) else float(np.nanmean(col))
            if col.shape[0] > 1:
                row[k + "_per_seed"] = [None if np.isnan(x) else float(x) for x in col]
        rows.append(row)
    return rows


def fmt(x, spec):
    return "   n/a" if x is None else format(x, spec)


def progress_line(stage, num_phases: int, row: dict, total_updates: int, total_steps: int, rate: float,
                  eta_s: float) -> str:
    """One progress line after a chunk: stage, update, env steps, steps/s, return, classified %,
    the stage's loss (behaviour cloning or PPO's KL) and the time left."""
    classified = None if row.get("classified_fraction") is None else 100 * row["classified_fraction"]
    loss = f"bc {row['bc_loss']:.4f}" if stage.is_distill else f"kl {row['kl']:.4f}"
    return (f"[{stage.label(num_phases)} {stage.phase.min_targets}-{stage.phase.max_targets} targets] "
            f"update {total_updates:>5}  steps {total_steps:>12,}  {rate:>8,.0f} steps/s  "
            f"return {fmt(row.get('episode_return'), '8.1f')}  classified {fmt(classified, '5.1f')}%  "
            f"{loss}  ETA {time.strftime('%H:%M:%S', time.gmtime(eta_s))}")


def latest_episodes(rows: list[dict], before: dict) -> dict:
    """The episode figures (return, classified fraction, length) of the latest of `rows` in which episodes
    ended, else `before`'s: what the progress line shows when episodes all end together (most updates none)."""
    for r in reversed(rows):
        if r.get("episode_return") is not None:
            return {k: r.get(k) for k in ("episode_return", "classified_fraction", "episode_length")}
    return before


def summarise(rows: list[dict]) -> dict:
    """First against last tenth of the updates in which episodes ended: return, classified fraction, length."""

    def mean(key, part):
        vals = [r[key] for r in part if r.get(key) is not None]
        return float(np.mean(vals)) if vals else None

    s = {}
    for key in ("episode_return", "classified_fraction", "episode_length"):
        # the updates in which episodes ended: where all episodes end together, most updates have none
        have = [r for r in rows if r.get(key) is not None]
        n = max(1, len(have) // 10)
        s[key] = (mean(key, have[:n]), mean(key, have[-n:]))
    lines = [f"summary over {len(rows)} updates (first vs last tenth of those in which episodes ended):"]
    for key, (a, b) in s.items():
        lines.append(f"  {key:<20} {fmt(a, '10.3f')} -> {fmt(b, '10.3f')}")
    return {"first": {key: v[0] for key, v in s.items()}, "last": {key: v[1] for key, v in s.items()},
            "text": "\n".join(lines)}


def plot_learning_curve(rows: list[dict], path: Path, config) -> None:
    """Return and classified fraction against env steps (seed range shaded, stage edges dashed),
    written atomically to `path`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = np.array([r["total_env_steps"] for r in rows], float)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for ax, key, label in ((axes[0], "episode_return", "mean episode return"),
                           (axes[1], "classified_fraction", "fraction of targets classified")):
        y = np.array([np.nan if r.get(key) is None else r[key] for r in rows], float)
        per = [r.get(key + "_per_seed") for r in rows]
        if per and all(p is not None for p in per):
            arr = np.array([[np.nan if v is None else v for v in p] for p in per], float)
            with warnings.catch_warnings():  # updates in which no episode ended are all-NaN
                warnings.simplefilter("ignore", RuntimeWarning)
                ax.fill_between(x, np.nanmin(arr, 1), np.nanmax(arr, 1), alpha=0.25, label="seed range")
        ax.plot(x, y, alpha=0.3, lw=0.8, label="per update (mean over seeds)")
        w = max(1, len(y) // 30)
        valid = np.isfinite(y)
        if valid.sum() >= w:
            ys, xs = y[valid], x[valid]
            smooth = np.convolve(ys, np.ones(w) / w, mode="valid")
            ax.plot(xs[w - 1:], smooth, lw=2, label=f"running mean of {w} updates")
        edge = 0
        for stage in stages_of(config)[:-1]:
            edge += config.ppo.updates_in(stage.phase) * config.ppo.steps_per_update
            ax.axvline(edge, color="grey", ls="--", lw=0.8)
        ax.set_xlabel("environment steps")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right")
    fig.suptitle(f"PPO, {config.network.name} policy, {config.run.num_seeds} seed(s)")
    try:
        files.atomic_save(path, lambda tmp: fig.savefig(tmp, dpi=100))
    finally:
        plt.close(fig)


CLOSING_CHOICE = "closing.json"  # the run folder's record of its closing-table size, for --resume


def remember_closing(out: Path, episodes: int) -> None:
    """Record a new run's closing-table size in its folder, so that `--resume` keeps it (atomic write)."""
    out.mkdir(parents=True, exist_ok=True)
    files.write_text(out / CLOSING_CHOICE, json.dumps({"episodes": int(episodes)}))


def resumed_closing(out: Path) -> int | None:
    """The closing-table size a resumed run was started with (None: a folder written before it was recorded)."""
    try:
        n = json.loads((out / CLOSING_CHOICE).read_text())["episodes"]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return n if isinstance(n, int) and 0 <= n <= 10_000 else None


def closing_episodes(text: str, config) -> int:
    """Episodes per count of the closing table from `--closing-episodes` (see its help)."""
    if text == "auto":
        planned = sum(config.ppo.updates_in(p) * config.ppo.steps_per_update for p in config.ppo.phases)
        return closing_table.EPISODES if planned + config.distill.steps >= 1_000_000 else 0
    try:
        n = int(text)
        if not 0 <= n <= 10_000:
            raise ValueError
    except ValueError:
        raise ValueError(f"--closing-episodes must be auto or an int in [0, 10000], got {text!r}") from None
    return n


def closing(config, out: Path, episodes: int, log=print) -> dict | None:
    """Print the closing table of the finished run in `out` and write its summary.json (one-drone
    networks; a team's run has its own evaluation, `evaluate --drones`)."""
    if nets.takes_team(config.network.name):
        return None
    log(f"closing table: {episodes} episodes per count at {', '.join(map(str, closing_table.COUNTS))} targets ...",
        flush=True)
    table = closing_table.closing_table(load_policy(out / files.POLICY_FILE), config.env, episodes)
    log(closing_table.format_table(table, config.env, episodes))
    closing_table.write_summary(table, out)
    log(f"run folder {out}: policy {files.POLICY_FILE}, learning curve learning_curve.png, metrics metrics.jsonl, "
        f"this table {closing_table.SUMMARY_FILE}")
    return table
