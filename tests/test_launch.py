"""jaxclass.train.launch's handling of a failed child in a local multi-process job: the cause is named in one line, the
others are ended, the status is the shell's. Fake children first (no JAX), then real processes."""
import signal
import subprocess
import sys
import tempfile
import time

import pytest

from jaxclass.train import launch


class FakeChild:
    def __init__(self, code):
        self.code, self.terminated = code, False

    def poll(self):
        return self.code

    def terminate(self):
        self.terminated = True


def test_describe_exit_and_shell_status():
    assert launch.describe_exit(-signal.SIGKILL) == "was killed by SIGKILL"
    assert launch.describe_exit(3) == "exited with status 3"
    assert launch.describe_exit(-200) == "was killed by signal 200"
    assert launch.shell_status(-9) == 137 and launch.shell_status(-15) == 143 and launch.shell_status(2) == 2


def test_running_and_all_done():
    assert launch._first_failure([FakeChild(None), FakeChild(0)], [None, None]) is None
    assert launch._first_failure([FakeChild(0), FakeChild(0)], [None, None]) == 0


def test_the_killed_child_is_named_not_the_survivor_it_broke(capsys):
    """Process 0 already failed with Gloo's error in the same poll as process 1's SIGKILL: 1 is the cause."""
    log = tempfile.TemporaryFile()
    log.write(b"step 10\n")
    children = [FakeChild(1), FakeChild(-9), FakeChild(None)]
    assert launch._first_failure(children, [None, log, tempfile.TemporaryFile()], "runs/x") == 137
    err = capsys.readouterr().err
    assert "process 1 of 3 was killed by SIGKILL" in err and "--resume runs/x" in err and "step 10" in err
    assert children[2].terminated and not children[0].terminated


def test_an_error_exit_is_named_when_no_child_was_killed(capsys):
    children = [FakeChild(None), FakeChild(None), FakeChild(2)]
    assert launch._first_failure(children, [None, None, None]) == 2
    err = capsys.readouterr().err
    assert "process 2 of 3 exited with status 2" in err
    assert children[0].terminated and children[1].terminated


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_real_children_one_killed_the_other_ended(capsys):
    """Two real processes: one kills itself with SIGKILL, the other would run for a minute; the job stops at once."""
    procs = [subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"]),
             subprocess.Popen([sys.executable, "-c", "import os, signal; os.kill(os.getpid(), signal.SIGKILL)"])]
    try:
        for _ in range(300):
            if (code := launch._first_failure(procs, [None, None])) is not None:
                break
            time.sleep(0.05)
        assert code == 137
        assert procs[0].wait(10) == -signal.SIGTERM
        assert "process 1 of 2 was killed by SIGKILL" in capsys.readouterr().err
    finally:
        for p in procs:
            p.kill()
