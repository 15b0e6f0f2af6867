"""What `python -m jaxclass.evaluate` writes: results.md's tables, the figures, and the merge of
results from separate runs on the same grid (same episodes)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from jaxclass import files
from jaxclass.sim import EnvParams


class MergeError(ValueError):
    """Results that are not of the same episodes, or name a method twice (`--merge` answers with it, exit 2)."""


# what makes two results the same episodes; "env" absent = defaults, "cell_keys" absent = keyed by grid index
GRID_KEYS = ("targets", "dynamics", "drone", "episodes", "seed", "time_s", "env", "cell_keys")


def merge_results(parts: list[dict]) -> dict:
    """One result from evaluations of different methods on the same grid (same episodes: equal
    targets, dynamics, drone, environment, episodes, seed and time)."""
    merged = {k: parts[0].get(k) for k in GRID_KEYS}
    for k in ("env", "cell_keys"):
        if merged[k] is None:
            merged.pop(k)
    merged["methods"] = {}
    for part in parts:
        for k in GRID_KEYS:
            if _episodes_key(part, k) != _episodes_key(parts[0], k):
                raise MergeError(f"--merge: results differ in {k} ({part.get(k)!r} vs {parts[0].get(k)!r}): "
                                 "not the same episodes")
        for name, cells in part["methods"].items():
            if name in merged["methods"]:
                raise MergeError(f"--merge: method {name!r} appears twice")
            merged["methods"][name] = cells
    return merged


def _episodes_key(result: dict, k: str):
    """A result's `k` as far as it decides the episodes: the observation's feature set
    (EnvParams.features) is what a policy reads, not what happens, so it is left out."""
    v = result.get(k)
    if k != "env":
        return v
    v = EnvParams(min_targets=1, max_targets=1).to_dict() if v is None else v  # absent = the defaults
    return {f: x for f, x in v.items() if f != "features"}


def results_tables(results: dict) -> list[str]:
    """results.md's lines: per dynamics, % classified at t and % classified with the right label
    at t (± standard error across episodes), with % misclassified at t and at the end (mean over
    the cells)."""
    t, targets = results["time_s"], results["targets"]
    lines = [f"{results['episodes']} episodes per cell, {results['drone']} drone; ± standard error across episodes. "
             f"Right = classified with the true label; wrong = classified with another label (final).", ""]
    fmt = lambda c, k: f"{c[k]:.1f} ± {c[k + '_stderr']:.1f}" if k in c else "–"
    mean_over = lambda cells, k: (f"{np.mean([cells[str(n)][k] for n in targets]):.2f}"
                                  if all(k in cells[str(n)] for n in targets) else "–")
    for dyn in results["dynamics"]:
        for key, what in (("pct_classified_at_t", "classified"), ("pct_correct_at_t", "classified right")):
            lines += [f"### {dyn}: % of targets {what} at {t:g} s", "",
                      "| method | " + " | ".join(str(n) for n in targets) + f" | wrong at {t:g} s % | wrong at end % |",
                      "|---" * (len(targets) + 3) + "|"]
            for name, by_dyn in results["methods"].items():
                cells = by_dyn[dyn]
                row = [fmt(cells[str(n)], key) for n in targets]
                lines.append(f"| {name} | " + " | ".join(row) + f" | {mean_over(cells, 'pct_misclassified_at_t')} | "
                             f"{mean_over(cells, 'pct_misclassified')} |")
            lines.append("")
    return lines


def write_outputs(results: dict, out: Path) -> None:
    """results.json, results.md and the figures (each written atomically)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    files.write_text(out / "results.json", json.dumps(results, indent=1))
    files.write_text(out / "results.md", "\n".join(results_tables(results)))
    _figures_over_targets(plt, results, out)
    _figures_over_time(plt, results, out)


def _panels(plt, results: dict):
    """(figure, axes): one panel per dynamics, side by side."""
    return plt.subplots(1, len(results["dynamics"]), figsize=(5.5 * len(results["dynamics"]), 4),
                        squeeze=False, constrained_layout=True)


def _save(plt, fig, axes, path: Path) -> None:
    axes[0][0].legend()
    try:
        files.atomic_save(path, lambda tmp: fig.savefig(tmp, dpi=100))
    finally:
        plt.close(fig)


def _figures_over_targets(plt, results: dict, out: Path) -> None:
    """% classified (and classified right) at the time limit against the number of targets."""
    for key, label in (("pct_classified_at_t", "classified"), ("pct_correct_at_t", "classified right")):
        if not all(key in c for by_dyn in results["methods"].values() for cells in by_dyn.values()
                   for c in cells.values()):
            continue  # a merged result from before the right-label metric
        fig, axes = _panels(plt, results)
        for ax, dyn in zip(axes[0], results["dynamics"]):
            for name, by_dyn in results["methods"].items():
                y = [by_dyn[dyn][str(n)][key] for n in results["targets"]]
                e = [by_dyn[dyn][str(n)][key + "_stderr"] for n in results["targets"]]
                ax.errorbar(results["targets"], y, yerr=e, marker="o", capsize=3, label=name)
            ax.axvline(12, color="grey", ls=":", lw=1)  # the largest count seen in training (paper preset)
            ax.set_title(dyn)
            ax.set_xlabel("number of targets")
            ax.set_ylabel(f"% {label} at {results['time_s']:g} s")
            ax.set_ylim(0, 100)
            ax.grid(alpha=0.3)
        _save(plt, fig, axes, out / f"{key.replace('_at_t', '')}_vs_targets.png")


def _figures_over_time(plt, results: dict, out: Path) -> None:
    """Curves over the episode at 30 targets (or the largest count evaluated)."""
    n30 = 30 if 30 in results["targets"] else max(results["targets"])
    for key, label, fname in (("observed_over_time", "unclassified targets observed simultaneously",
                               "simultaneous_observations"),
                              ("classified_over_time", "targets classified", "classification_speed"),
                              ("correct_over_time", "targets classified right", "right_label_speed")):
        if not all(key in by_dyn[dyn][str(n30)] for by_dyn in results["methods"].values() for dyn in results["dynamics"]):
            continue
        fig, axes = _panels(plt, results)
        for ax, dyn in zip(axes[0], results["dynamics"]):
            for name, by_dyn in results["methods"].items():
                y = np.asarray(by_dyn[dyn][str(n30)][key])
                ax.plot(np.arange(1, len(y) + 1) * results.get("env", {}).get("dt", EnvParams().dt), y, label=name)
            ax.set_title(f"{dyn}, {n30} targets")
            ax.set_xlabel("time (s)")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        _save(plt, fig, axes, out / f"{fname}_{n30}_targets.png")
