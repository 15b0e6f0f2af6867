"""evalB's one method is sl/s0 (the link's target names it 's0' like sr/s0): rename it 'exit_long' before merging."""
import json
import sys
for f in sys.argv[1:]:
    r = json.load(open(f))
    r["methods"] = {("exit_long" if k == "s0" else k): v for k, v in r["methods"].items()}
    json.dump(r, open(f, "w"), indent=1)
