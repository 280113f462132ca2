"""What a failing test prints beside its assertion: the machine's load (a test that fails only on
a busy machine is a defect to be told apart from a regression) and the tail of every program's
log the test wrote. Standard library only.

    unittest.main(..., testRunner=failure_context.runner(WORK))  # WORK: where the runs' logs go
"""
import os
import subprocess
import time
import unittest

TAIL_LINES = 25


def machine_load():
    """One paragraph: the load averages against the CPU count, and the busiest processes."""
    try:
        with open("/proc/loadavg", encoding="ascii") as f:
            one, five, fifteen = f.read().split()[:3]
    except OSError:
        one = five = fifteen = "?"
    text = f"load average {one} / {five} / {fifteen} (1 / 5 / 15 min) on {os.cpu_count()} CPUs"
    try:
        ps = subprocess.run(["ps", "-eo", "pcpu=,comm=", "--sort=-pcpu"], capture_output=True,
                            text=True, timeout=5).stdout.splitlines()[:6]
        busiest = ", ".join(" ".join(reversed(line.split(None, 1))) + " %" for line in ps if line)
        text += f"; busiest: {busiest}"
    except (OSError, subprocess.SubprocessError):
        pass
    return text


def log_tails(root, since_s, lines=TAIL_LINES):
    """The last `lines` of every *.log file under `root` written since `since_s` (time.time())."""
    out = []
    for folder, _, names in os.walk(root):
        for name in sorted(names):
            path = os.path.join(folder, name)
            if not name.endswith(".log") or os.path.getmtime(path) < since_s:
                continue
            with open(path, encoding="utf-8", errors="replace") as f:
                tail = f.read().splitlines()[-lines:]
            out.append(f"--- {path} (last {len(tail)} lines)\n" + "\n".join(tail))
    return "\n".join(out)


def context(root, since_s):
    tails = log_tails(root, since_s) if root else ""
    return "failure context: " + machine_load() + ("\n" + tails if tails else "")


def runner(root, **kwargs):
    """A TextTestRunner whose failures and errors are followed by the load and the log tails of
    runs under `root` written during that test."""

    class Result(unittest.TextTestResult):
        def startTest(self, test):
            self._started_s = time.time()
            super().startTest(test)

        def _context(self):
            self.stream.writeln(context(root, getattr(self, "_started_s", 0.0)))

        def addFailure(self, test, err):
            super().addFailure(test, err)
            self._context()

        def addError(self, test, err):
            super().addError(test, err)
            self._context()

        def addSubTest(self, test, subtest, err):
            super().addSubTest(test, subtest, err)
            if err is not None:
                self._context()

    return unittest.TextTestRunner(resultclass=Result, **kwargs)


class reported:
    """A context manager for a test written as a script: an exception leaving it (a failed
    assert) is followed by the load and the log tails under `root`."""

    def __init__(self, root):
        self.root, self.started_s = root, time.time()

    def __enter__(self):
        return self

    def __exit__(self, kind, value, traceback):
        if kind is not None and not issubclass(kind, (KeyboardInterrupt, SystemExit)):
            print(context(self.root, self.started_s), flush=True)
        return False
