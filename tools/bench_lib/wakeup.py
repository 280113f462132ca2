"""Part 2: wake-up lateness of contourd's cycle (timer sync) against cyclictest at the same
interval and priority, run alternately in one invocation. Each round runs contourd as it is,
contourd holding /dev/cpu_dma_latency at 0 itself (`realtime.cpu_dma_latency_us: 0`, what
cyclictest does for itself), then cyclictest."""
import os

from . import cyclictest, daemon_rig, standin, stats
from .pm_qos import CpuDmaLatency

PRIORITY = 80


def plan(quick):
    """(interval s, cycles per run, rounds)."""
    if quick:
        return [(0.001, 1000, 2), (0.004, 250, 2)]
    return [(0.001, 10000, 2), (0.004, 5000, 2)]


def _ours(log, build_dir, workdir, period_s, cycles, k, robot_fifo, pm_qos):
    label = f"{period_s * 1e3:g} ms"
    tag = "-pmqos" if pm_qos else ""
    r = standin.run(log, "wakeup", build_dir,
                    os.path.join(workdir, f"contourd{tag}-{period_s * 1e3:g}ms-{k}"),
                    name=f"contourd timer {label}{' PM QoS 0' if pm_qos else ''} round {k}",
                    period_s=period_s, sync_delay_s=period_s / 4, sync_source="timer",
                    cycles=cycles, robot_fifo=robot_fifo,
                    cpu_dma_latency_us=0 if pm_qos else -1,
                    note=f"{label}, round {k}"
                         f"{', realtime.cpu_dma_latency_us: 0' if pm_qos else ''}")
    late = [row["late_us"] for row in daemon_rig.synced_rows(r["rows"])]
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


def measure(log, build_dir, workdir, quick, robot_fifo):
    with_qos = CpuDmaLatency.available()
    intervals = []
    for period_s, cycles, rounds in plan(quick):
        label = f"{period_s * 1e3:g} ms"
        ours, ours_qos, ref, runs, ref_runs = [], [], [], [], []
        for k in range(1, rounds + 1):
            late, summary = _ours(log, build_dir, workdir, period_s, cycles, k, robot_fifo, False)
            ours += late
            runs.append(summary)
            if with_qos:
                late, summary = _ours(log, build_dir, workdir, period_s, cycles, k, robot_fifo,
                                      True)
                ours_qos += late
                runs.append(summary)
            c = cyclictest.run(log, os.path.join(workdir, f"cyclictest-{period_s * 1e3:g}ms-{k}"),
                               interval_us=round(period_s * 1e6), loops=cycles, priority=PRIORITY,
                               note=f"{label}, round {k}")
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
        }
        if with_qos:
            q = stats.summarize(ours_qos)
            entry.update(contourd_pm_qos_late_us=q,
                         pm_qos_ratio_p50=stats.ratio(q["p50"], b["p50"]),
                         pm_qos_ratio_p99=stats.ratio(q["p99"], b["p99"]))
        intervals.append(entry)
    return {"status": "ok", "priority": PRIORITY, "pm_qos_variant": with_qos,
            "intervals": intervals}
