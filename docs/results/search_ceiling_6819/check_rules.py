"""run.sh's rules applied to its results (written before the results existed): python check_rules.py [DIR]."""
import json
import sys
from pathlib import Path

d = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent)
cell = lambda run, name: {int(n): c["pct_classified_at_t"] for n, c in json.loads(
    (d / run / "results.json").read_text())["methods"][name]["constant_velocity"].items()}
policy, cheap = cell("cheap_s8_h12", "attention_exit"), cell("cheap_s8_h12", "search_attention_exit")
s16, s32 = cell("s16_h24", "search_attention_exit"), cell("s32_h24", "search_attention_exit")
for name, c in [("attention_exit", policy), ("search 8 x 12", cheap), ("search 16 x 24", s16), ("search 32 x 24", s32)]:
    print(f"{name:16s}", " / ".join(f"{n}: {c[n]:.2f}" for n in sorted(c)))
r1 = all(s16[n] - policy[n] >= 5 for n in (20, 40))
print(f"(1) search bar, 16 x 24 - policy: 20 {s16[20] - policy[20]:+.2f}, 40 {s16[40] - policy[40]:+.2f} -> {r1}")
r2 = cheap[20] - policy[20] >= 3
print(f"(2) another cheap round worth its cost, cheap - policy at 20: {cheap[20] - policy[20]:+.2f} -> {r2}")
r3 = s32[20] - cheap[20] >= 2  # judged at 20 only (run.sh: the 40-target cell was cut for time)
print(f"(3) larger teacher a lead, 32 x 24 - cheap at 20: {s32[20] - cheap[20]:+.2f} -> {r3}"
      + ("" if r3 else " (fails at 20: decided)"))
