"""Part 2: wake-up lateness of contourd's cycle (timer sync) against cyclictest at the same
interval and priority, run alternately in one invocation. Each round runs contourd as it is,
contourd holding /dev/cpu_dma_latency at 0 itself (`realtime.cpu_dma_latency_us: 0`, what
cyclictest does for itself), then cyclictest.

Where tracefs is there (root), the plain contourd runs and the cyclictest runs are traced by the
kernel (wake_trace): each wake-up is split into the timer interrupt's lateness and the
scheduler's, so a difference between the two programs has a measured cause."""
import os

from . import cyclictest, daemon_rig, standin, stats, wake_trace
from .pm_qos import CpuDmaLatency

PRIORITY = 80


def plan(quick):
    """(interval s, cycles per run, rounds)."""
    if quick:
        return [(0.001, 1000, 2), (0.004, 250, 2)]
    return [(0.001, 10000, 2), (0.004, 5000, 2)]


class _TracedWindow:
    """A kernel trace over one run's measured window (daemon_rig / cyclictest call start and
    stop); the text is split into wake-ups at once and dropped."""

    def __init__(self):
        self.recording = wake_trace.Recording()
        self.events = None
        self.lost = 0
        self.wakes = []

    def start(self, _pid):
        self.recording.start()

    def stop(self):
        text, self.lost = self.recording.stop()
        self.events = wake_trace.parse(text)

    def wakeups(self, tid, delay_ns=None):
        if self.events is None or tid is None:
            return []
        return wake_trace.wakeups(self.events, tid, delay_ns)


def _ours(log, build_dir, workdir, period_s, cycles, k, robot_fifo, pm_qos, trace=None):
    label = f"{period_s * 1e3:g} ms"
    tag = "-pmqos" if pm_qos else ""
    r = standin.run(log, "wakeup", build_dir,
                    os.path.join(workdir, f"contourd{tag}-{period_s * 1e3:g}ms-{k}"),
                    name=f"contourd timer {label}{' PM QoS 0' if pm_qos else ''} round {k}",
                    period_s=period_s, sync_delay_s=period_s / 4, sync_source="timer",
                    cycles=cycles, robot_fifo=robot_fifo,
                    cpu_dma_latency_us=0 if pm_qos else -1, window=trace,
                    note=f"{label}, round {k}"
                         f"{', realtime.cpu_dma_latency_us: 0' if pm_qos else ''}")
    late = [row["late_us"] for row in daemon_rig.synced_rows(r["rows"])]
    if trace is not None:
        # The sleep `late_us` measures: the sync delay's, which ends a delay after the tick's.
        trace.wakes = trace.wakeups(r["pid"], delay_ns=round(period_s / 4 * 1e9))
        trace.events = None
    return late, dict(standin.run_summary(r), late_us=stats.summarize(late),
                      unsynced_cycles=r["unsynced_in_window"],
                      sync_overlaps=sync_overlaps(r["rows"]))


def sync_overlaps(rows):
    """sync_overlap latches among the measured rows: a row showing the fault after one that did
    not (a latched fault stays in every row until the bench clears it with SIGUSR1)."""
    count, before = 0, "none"
    for row in rows:
        if row["fault"] == "sync_overlap" and before != "sync_overlap":
            count += 1
        before = row["fault"]
    return count


def _with_trace(tracing, body):
    """body(window or None), the window's tracefs instance removed whatever happens."""
    if not tracing:
        return body(None), None
    window = _TracedWindow()
    try:
        window.recording.prepare()
        return body(window), window
    finally:
        window.recording.close()


def _trace_summary(tracing, why_not, ours, ref, lost):
    if not tracing:
        return {"status": "not_run", "reason": why_not}
    return {"status": "ok", "events_lost": lost,
            "contourd": wake_trace.split(ours), "cyclictest": wake_trace.split(ref)}


def measure(log, build_dir, workdir, quick, robot_fifo):
    with_qos = CpuDmaLatency.available()
    tracing, why_not = wake_trace.availability()
    intervals = []
    for period_s, cycles, rounds in plan(quick):
        label = f"{period_s * 1e3:g} ms"
        ours, ours_qos, ref, runs, ref_runs = [], [], [], [], []
        traced_ours, traced_ref, lost = [], [], 0
        for k in range(1, rounds + 1):
            (late, summary), window = _with_trace(tracing, lambda w: _ours(
                log, build_dir, workdir, period_s, cycles, k, robot_fifo, False, w))
            if window is not None:
                traced_ours += window.wakes
                lost += window.lost
            ours += late
            runs.append(summary)
            if with_qos:
                late, summary = _ours(log, build_dir, workdir, period_s, cycles, k, robot_fifo,
                                      True)
                ours_qos += late
                runs.append(summary)
            c, window = _with_trace(tracing, lambda w: cyclictest.run(
                log, os.path.join(workdir, f"cyclictest-{period_s * 1e3:g}ms-{k}"),
                interval_us=round(period_s * 1e6), loops=cycles, priority=PRIORITY,
                note=f"{label}, round {k}", window=w))
            if window is not None:
                traced_ref += window.wakeups(c["tid"])
                lost += window.lost
            ref += c["samples"]
            ref_runs.append({"policy": c["policy"], "rt_priority": c["rt_priority"],
                             "overflows": c["overflows"],
                             "latency_us": stats.summarize(c["samples"])})
        a, b = stats.summarize(ours), stats.summarize(ref)
        # The next tick comes period - delay after the delay's end: a wake-up later than that
        # makes the cycle overlap the next sync. cyclictest's samples beyond it are the kernel's
        # share of the overlaps.
        overlap_threshold_us = (period_s - period_s / 4) * 1e6
        entry = {
            "interval_ms": period_s * 1e3,
            "sync_delay_ms": period_s / 4 * 1e3,
            "cycles_per_run": cycles,
            "rounds": rounds,
            "contourd_late_us": a,
            "cyclictest_latency_us": b,
            "ratio_p50": stats.ratio(a["p50"], b["p50"]),
            "ratio_p99": stats.ratio(a["p99"], b["p99"]),
            "sync_overlap": {
                "faults": sum(r["sync_overlaps"] for r in runs if "PM QoS" not in r["name"]),
                "cycles": cycles * rounds,
                "threshold_us": overlap_threshold_us,
                "cyclictest_samples_beyond": sum(1 for v in ref if v > overlap_threshold_us),
                "cyclictest_samples": len(ref)},
            "contourd_runs": runs,
            "cyclictest_runs": ref_runs,
            "trace": _trace_summary(tracing, why_not, traced_ours, traced_ref, lost),
        }
        if with_qos:
            q = stats.summarize(ours_qos)
            entry.update(contourd_pm_qos_late_us=q,
                         pm_qos_ratio_p50=stats.ratio(q["p50"], b["p50"]),
                         pm_qos_ratio_p99=stats.ratio(q["p99"], b["p99"]))
        intervals.append(entry)
    return {"status": "ok", "priority": PRIORITY, "pm_qos_variant": with_qos,
            "intervals": intervals}
