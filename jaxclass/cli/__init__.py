"""The command lines, the top layer: each reads flags, calls the library, prints and writes files.

- `train`: `python -m jaxclass.train` (the library: `jaxclass.train.run`);
- `evaluate`, `render`, `demo`: `python -m jaxclass.evaluate|render|demo` (thin modules at the root);
- `policies`: `python -m jaxclass policies`, the zoo by role;
- `export`: `python -m jaxclass export`, a policy or the detector to ONNX;
- `arguments`: the parser and the shared flags; `host_heap`: glibc's heap kept (the CLIs call it first).

Nothing below this package imports it.
"""
