"""The ship rule of issue 28's distilled policies (exit_gain_weight_s1 and every run.sh since), for the check_rules.py
scripts that apply it: two seeds' mean against `attention_exit` on one evaluation set,
(a) >= +1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5 below `attention` at
5 / 10 targets under either dynamics, (d) each seed misses at most 4 of 800 lone targets under each dynamics.
A folder holds eval-{constant_velocity,social_forces} and eval-one-{...} (`evaluate --merge` of its parts; or the
same without the `eval-` prefix); `extra` names further part folders (prefix + dynamics) whose methods join the table,
e.g. a policy evaluated at other target counts, which `--merge` cannot join."""
import json
from pathlib import Path

CV, SF = "constant_velocity", "social_forces"
MEAN = "2-seed mean"


def cells(d: Path, dyn: str, one: bool = False, extra: tuple = ()) -> dict:
    """{method: {targets: % classified at 75 s}} of one dynamics."""
    sub = f"{'one-' if one else ''}{dyn}"
    path = d / f"eval-{sub}" if (d / f"eval-{sub}").exists() else d / sub
    m = json.loads((path / "results.json").read_text())["methods"]
    for prefix in () if one else extra:
        m.update(json.loads((d / f"{prefix}{dyn}" / "results.json").read_text())["methods"])
    return {name: {int(n): c["pct_classified_at_t"] for n, c in m[name][dyn].items()} for name in m}


def table(d: Path):
    """Print every method's cells (and lone targets missed of 800) under both dynamics; return (r, missed):
    r[dyn][method][targets] % classified at 75 s, missed[dyn][method] lone targets missed. For the lead rules of
    distill_levers / distill_lr3e4, which compare single seeds with their paired controls."""
    r = {dyn: cells(d, dyn) for dyn in (CV, SF)}
    missed = {dyn: {m: round((100 - c[1]) * 8) for m, c in cells(d, dyn, one=True).items()} for dyn in (CV, SF)}
    for dyn in (CV, SF):
        print(dyn)
        for name, c in r[dyn].items():
            print(f"  {name:16s}", " / ".join(f"{c[n]:.2f}" for n in sorted(c)),
                  f"  lone {missed[dyn][name]} of 800 missed")
    return r, missed


def apply(d: Path, seeds: tuple, extra: tuple = ()):
    """Print the table and the rule's four terms; return (r, passed): r[dyn][method][targets], MEAN included."""
    r = {dyn: cells(d, dyn, extra=extra) for dyn in (CV, SF)}
    missed = {dyn: {name: round((100 - c[1]) * 8) for name, c in cells(d, dyn, one=True).items()} for dyn in (CV, SF)}
    for dyn in (CV, SF):
        r[dyn][MEAN] = {n: sum(r[dyn][s][n] for s in seeds) / len(seeds) for n in r[dyn][seeds[0]]}
        print(dyn)
        for name, c in r[dyn].items():
            lone = f"  lone {missed[dyn][name]} of 800 missed" if name in missed[dyn] else ""
            print(f"  {name:16s}", " / ".join(f"{c[n]:.2f}" for n in sorted(c)), lone)
    diff = lambda x, y, dyn, n: r[dyn][x][n] - r[dyn][y][n]
    e, a = "attention_exit", "attention"
    sa = all(diff(MEAN, e, CV, n) >= 1 for n in (20, 40))
    sb = all(diff(MEAN, e, SF, n) >= -0.5 for n in (20, 40))
    sc = all(diff(MEAN, a, dyn, n) >= -1.5 for dyn in (CV, SF) for n in (5, 10))
    sd = all(missed[dyn][s] <= 4 for dyn in (CV, SF) for s in seeds)
    print(f"(a) cv vs {e}: 20 {diff(MEAN, e, CV, 20):+.2f}, 40 {diff(MEAN, e, CV, 40):+.2f} -> {sa}")
    print(f"(b) sf vs {e}: 20 {diff(MEAN, e, SF, 20):+.2f}, 40 {diff(MEAN, e, SF, 40):+.2f} -> {sb}")
    print("(c) vs attention at 5 / 10: " + ", ".join(f"{dyn[:2]} {n} {diff(MEAN, a, dyn, n):+.2f}"
                                                   for dyn in (CV, SF) for n in (5, 10)) + f" -> {sc}")
    print("(d) lone missed per seed: " + ", ".join(f"{s} {dyn[:2]} {missed[dyn][s]}" for dyn in (CV, SF) for s in seeds)
          + f" -> {sd}")
    print(f"bar (80 / 50 at 20 / 40 cv): {r[CV][MEAN][20]:.2f} / {r[CV][MEAN][40]:.2f}")
    return r, sa and sb and sc and sd
