"""`python -m jaxclass COMMAND [ARGS]` (or the `jaxclass` console script): the package's commands.

    train     train a policy with PPO (python -m jaxclass.train)
    evaluate  the paper's comparison on fixed episodes (python -m jaxclass.evaluate)
    render    a top-down video or frames of one episode (python -m jaxclass.render)
    demo      random and handcrafted policies on identical episodes (python -m jaxclass.demo)
    policies  the shipped policies by role, with their held-out figures (jaxclass.cli.policies)
    export    a policy to ONNX with its contract, for onnxruntime without JAX (jaxclass.cli.export)

`python -m jaxclass COMMAND --help` shows a command's flags.
"""

from __future__ import annotations

import importlib
import sys

COMMANDS = {
    "train": ("jaxclass.cli.train", "train a policy with PPO; with no flags the embedded default (a few minutes)"),
    "evaluate": ("jaxclass.cli.evaluate", "every policy on the same fixed episodes: tables, figures, results.json"),
    "render": ("jaxclass.cli.render", "a top-down animation (GIF or MP4) or frames of one episode"),
    "demo": ("jaxclass.cli.demo", "random and handcrafted policies on identical episodes, with statistics"),
    "export": ("jaxclass.cli.export", "a policy to ONNX (policy.onnx + contract.json) for a flight stack without JAX"),
    "policies": ("jaxclass.cli.policies", "the shipped policies by role: which to use, what each achieves on held-out episodes"),
}


def usage() -> str:
    width = max(map(len, COMMANDS))
    lines = ["usage: python -m jaxclass COMMAND [ARGS]   (or: jaxclass COMMAND [ARGS])", "", "commands:"]
    lines += [f"  {name:<{width}}  {text}" for name, (_, text) in COMMANDS.items()]
    lines += ["", "python -m jaxclass COMMAND --help shows a command's flags."]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(usage())
        return 0
    if argv[0] not in COMMANDS:
        print(f"{usage()}\n\nerror: unknown command {argv[0]!r}; choose from {', '.join(COMMANDS)}", file=sys.stderr)
        return 2
    module = importlib.import_module(COMMANDS[argv[0]][0])
    return module.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
