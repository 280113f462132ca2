"""Part 3: from the sync event to the command frame written on the socket, the configured delay
excluded (the CSV's sync_to_send_us), at 4 ms: the robot's status frames as the sync (paced
stand-in), the timer, EGM (each EgmRobot of the paced EGM stand-in is the sync; kernel receive
time to the EgmSensor's sendto), and the virtual cell's fast (socket, 20 ms) and egm (EGM, 4 ms)
presets when it is built. With the
per-stage breakdown of the cycle and, against the paced stand-in, the same interval seen from
the robot's side of the socket."""
import os
import threading
import time

from . import cell_rig, cyclictest, daemon_rig, standin, stats
from .daemon_rig import BenchError

BUDGET_US = 2000  # the paper: 0.5 ms acquisition + 1.5 ms transfer
STAGES = ("late_us", "read_us", "compute_us", "send_us")


def _latency(result):
    rows = daemon_rig.synced_rows(result["rows"])
    out = dict(standin.run_summary(result), unsynced_cycles=result["unsynced_in_window"],
               sync_to_send_us=stats.summarize([r["sync_to_send_us"] for r in rows]),
               stages_us={s: stats.summarize([r[s] for r in rows]) for s in STAGES})
    out["within_budget_p99"] = out["sync_to_send_us"]["p99"] <= BUDGET_US
    if result.get("robot_round_trip_us"):
        out["robot_side_us"] = stats.summarize(result["robot_round_trip_us"])
    return out


def cell_binary(build_dir):
    path = os.path.join(build_dir, "bin", "contour-cell")
    return path if os.access(path, os.X_OK) else None


def measure(log, repo, build_dir, workdir, quick, robot_fifo, runs_out):
    """runs_out collects the full run results (part 4 reads their /proc samples)."""
    cycles = 1000 if quick else 10000
    period_s, delay_s = cell_rig.preset_timing(repo, "egm")
    sources = {}
    # (name, sync source, robot interface)
    for source, sync_source, interface in (("robot", "robot", "socket"), ("timer", "timer", "socket"),
                                           ("egm", "robot", "egm")):
        r = standin.run(log, "sync_to_command", build_dir,
                        os.path.join(workdir, f"contourd-{source}-4ms"),
                        name=f"contourd {source} sync {period_s * 1e3:g} ms",
                        period_s=period_s, sync_delay_s=delay_s, sync_source=sync_source,
                        cycles=cycles, robot_fifo=robot_fifo, note=f"{source} sync",
                        interface=interface)
        runs_out[f"{source}_4ms"] = r
        sources[source] = _latency(r)
    cell = cell_binary(build_dir)
    for preset in ("fast", "egm"):
        if cell is not None:
            sources[f"cell_{preset}"] = _cell(log, repo, build_dir, cell, workdir, cycles, preset)
        else:
            sources[f"cell_{preset}"] = {
                "status": "not_run",
                "reason": f"no contour-cell in {os.path.join(build_dir, 'bin')} "
                          "(the virtual cell is not built)"}
    return {"status": "ok", "period_ms": period_s * 1e3, "sync_delay_ms": delay_s * 1e3,
            "cycles": cycles, "budget_us": BUDGET_US, "sources": sources}


def _cell(log, repo, build_dir, cell, workdir, cycles, preset):
    """contourd --dry-run against the cell in real time: the fast preset (the RAPID socket module
    at 20 ms, the shortest move time it accepts; frames without MOTION: the robot acknowledges
    each after its move time, so the pace is the preset's while the tool stays put) or the egm
    preset (rapid/ContourEGM.mod, an EgmRobot every 4 ms; references that hold the robot where it
    is); then the same again with cyclictest running beside them: how late any SCHED_FIFO thread
    wakes on this machine while the cell's physics runs."""
    period_s, _ = cell_rig.preset_timing(repo, preset)
    try:
        r = cell_rig.run(log, "sync_to_command", repo, build_dir, cell,
                         os.path.join(workdir, f"contourd-cell-{preset}"),
                         preset=preset, cycles=cycles, daemon_args=["--dry-run"],
                         name=f"contourd against contour-cell {preset}",
                         note=f"virtual cell, {preset} preset")
        out = dict(_latency(r), status="ok", period_ms=period_s * 1e3, daemon_args=["--dry-run"],
                   daemon_config_base=r["daemon_config_base"],
                   cell_exit=r["cell_exit"], cell_watchdog_trips=r["cell_watchdog_trips"],
                   cell_late_steps=r["cell_late_steps"], cell_summary=r["cell_summary_line"])
        beside = {}

        def reference():
            time.sleep(2.0)  # start-up of the cell and the daemon
            try:
                beside.update(cyclictest.run(
                    log, os.path.join(workdir, "cyclictest-beside-cell"),
                    interval_us=round(period_s * 1e6), loops=cycles // 2, priority=80,
                    note="beside the virtual cell and contourd"))
            except BenchError as e:
                beside["error"] = str(e)

        t = threading.Thread(target=reference)
        t.start()
        try:
            cell_rig.run(log, "sync_to_command", repo, build_dir, cell,
                         os.path.join(workdir, f"contourd-cell-{preset}-beside"),
                         preset=preset, cycles=cycles, daemon_args=["--dry-run"],
                         name=f"contourd against contour-cell {preset}, cyclictest beside",
                         note="virtual cell again, cyclictest beside")
        finally:
            t.join()
        if "samples" in beside:
            out["cyclictest_beside_cell_us"] = stats.summarize(beside["samples"])
        else:
            out["status"] = "failed"
            out["reason"] = f"cyclictest beside the cell: {beside.get('error', 'did not run')}"
        return out
    except BenchError as e:
        return {"status": "failed", "reason": str(e)}


def profile(log, repo, build_dir, workdir, quick, robot_fifo):
    """System calls per cycle on the cycle thread (strace -c attached for the measured window),
    against the paced stand-in at 4 ms. strace slows every call: this run's latencies are not
    reported."""
    cycles = 500 if quick else 2000
    period_s, delay_s = cell_rig.preset_timing(repo, "egm")
    r = standin.run(log, "profile", build_dir, os.path.join(workdir, "contourd-strace-4ms"),
                    name=f"contourd robot sync {period_s * 1e3:g} ms under strace",
                    period_s=period_s, sync_delay_s=delay_s, sync_source="robot", cycles=cycles,
                    robot_fifo=robot_fifo, strace=True, note="strace -c on the cycle thread")
    calls = r.get("strace_calls")
    if not calls:
        raise BenchError("strace -c produced no summary (is strace installed, ptrace allowed?)")
    traced = r["sample_last"]["rows"] - r["sample_first"]["rows"]
    by_calls = sorted(calls.items(), key=lambda kv: -kv[1]["calls"])
    per_cycle = {k: {"calls": round(v["calls"] / traced, 2),
                     "failed": round(v["errors"] / traced, 2)} for k, v in by_calls}
    return {"status": "ok", "cycles_traced": traced,
            "syscalls_per_cycle": round(sum(v["calls"] for v in calls.values()) / traced, 2),
            "failed_per_cycle": round(sum(v["errors"] for v in calls.values()) / traced, 2),
            "by_syscall_per_cycle": per_cycle}
