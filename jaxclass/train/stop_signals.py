"""Preemption: SIGTERM (a cluster's or `timeout`'s stop) and SIGINT (Ctrl-C) stop a training run at
an update boundary, where the loop checkpoints the state it holds and prints the resume command.

While `StopSignals` is active (in the main thread) either signal raises `Preempted`, a
KeyboardInterrupt, so every `except KeyboardInterrupt` path that checkpoints on Ctrl-C serves both;
inside `critical()` (the metrics row and checkpoint of a finished chunk) the signal waits for the
section's end, so a run is never stopped with its counters, metrics and checkpoint out of step."""

from __future__ import annotations

import contextlib
import signal
import threading

SIGNALS = (signal.SIGTERM, signal.SIGINT)


class Preempted(KeyboardInterrupt):
    """The run was stopped by signal `signum`; a command line exits `exit_code` (143 SIGTERM, 130 SIGINT)."""

    def __init__(self, signum: int):
        super().__init__(f"stopped by {signal.Signals(signum).name}")
        self.signum = signum
        self.exit_code = 128 + signum


class StopSignals:
    """Context manager: SIGTERM and SIGINT raise `Preempted` (the previous handlers come back on exit;
    outside the main thread, where Python cannot install handlers, nothing changes)."""

    def __init__(self):
        self._saved, self._depth, self._pending, self.stopping = {}, 0, None, False

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            self._saved = {s: signal.signal(s, self._handle) for s in SIGNALS}
        return self

    def __exit__(self, *exc):
        for s, handler in self._saved.items():
            signal.signal(s, handler)
        self._saved = {}
        return False

    def _handle(self, signum, frame):
        if self._depth or self.stopping:  # later signals of a stop under way wait too
            self._pending = signum
            return
        self.stopping = True
        raise Preempted(signum)

    @contextlib.contextmanager
    def critical(self):
        """A section a signal must not cut: one arriving inside raises `Preempted` at its end (unless the
        section itself failed, or a stop is already under way)."""
        self._depth += 1
        try:
            yield
        finally:
            self._depth -= 1
        if self._depth == 0 and self._pending is not None and not self.stopping:
            signum, self._pending, self.stopping = self._pending, None, True
            raise Preempted(signum)
