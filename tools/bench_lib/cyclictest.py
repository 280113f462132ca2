"""The reference: rt-tests' cyclictest, one SCHED_FIFO thread sleeping on an absolute
CLOCK_MONOTONIC timer, at the daemon's interval and priority."""
import json
import os
import subprocess
import time

from . import proc, stats
from .daemon_rig import BenchError

HISTOGRAM_MAX_US = 100000


def run(log, workdir, *, interval_us, loops, priority, note="", window=None):
    """Latency samples (us) of one cyclictest run, and the policy its measuring thread ran with.

    cyclictest 2.4 exits 0 even on an unknown option, so success is judged from its JSON
    output: one thread that counted exactly `loops` cycles. window: start(None) before the
    start, stop() after the end (the kernel trace of wake_trace)."""
    os.makedirs(workdir, exist_ok=True)
    json_path = os.path.join(workdir, "cyclictest.json")
    if os.path.exists(json_path):
        os.remove(json_path)
    argv = ["cyclictest", "-m", "-p", str(priority), "-i", str(interval_us), "-l", str(loops),
            "-q", "-h", str(HISTOGRAM_MAX_US), f"--histfile={os.path.join(workdir, 'hist.txt')}",
            f"--json={json_path}"]
    if window is not None:
        window.start(None)
    p = log.popen("wakeup", argv, note=note, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                  text=True)
    policy, tid = None, None
    while p.poll() is None and policy is None:
        time.sleep(0.05)
        try:
            for thread in proc.threads(p.pid):
                name, prio = proc.scheduling(p.pid, thread)
                if name == "SCHED_FIFO":
                    policy, tid = (name, prio), int(thread)
        except (FileNotFoundError, ProcessLookupError):
            break
    out, err = p.communicate(timeout=loops * interval_us / 1e6 * 3 + 30)
    if window is not None:
        window.stop()
    try:
        with open(json_path) as f:
            doc = json.load(f)
        thread = doc["thread"]["0"]
        cycles = int(thread["cycles"])
    except (OSError, ValueError, KeyError) as e:
        raise BenchError(f"cyclictest gave no usable JSON ({e}); exit {p.returncode}; "
                         f"output: {(out + err).strip()[-600:]}")
    if doc.get("num_threads") != 1 or cycles != loops:
        raise BenchError(f"cyclictest: {doc.get('num_threads')} threads, {cycles} cycles; "
                         f"expected 1 thread and {loops} cycles; output: {(out + err).strip()}")
    histogram = {int(k): int(v) for k, v in thread["histogram"].items()}
    overflows = cycles - sum(histogram.values())
    samples = stats.expand_histogram(histogram) + [int(thread["max"])] * overflows
    return {"samples": samples, "overflows": overflows,
            "policy": policy[0] if policy else "not SCHED_FIFO",
            "rt_priority": policy[1] if policy else 0,
            "tid": tid,  # the measuring thread's, None when it was never seen SCHED_FIFO
            "version": doc.get("rt_test_version:")}
