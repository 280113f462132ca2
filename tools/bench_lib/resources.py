"""Part 4: peak resident memory and CPU time per cycle at 150 ms and 4 ms (from /proc, over the
measured window, so start-up does not count), and the heap calls of the daemon itself per cycle
over the same window (counted by a preloaded shim, per thread: the cycle thread's and the whole
process's), beside the CycleAllocation tests, run here."""
import os
import re

from . import alloc_count, cell_rig, proc, standin


def usage(result):
    a, b = result["sample_first"], result["sample_last"]
    cycles = b["rows"] - a["rows"]
    tick_ns = 1e9 / proc.clock_ticks_per_s()
    ticks = (b["utime_ticks"] + b["stime_ticks"]) - (a["utime_ticks"] + a["stime_ticks"])
    return {
        "period_ms": result["period_s"] * 1e3,
        "run": result["name"],
        "cycles_sampled": cycles,
        "peak_rss_kib": b["vm_hwm_kib"],
        "rss_kib": b["vm_rss_kib"],
        "locked_kib": b["vm_lck_kib"],
        "threads": b["threads"],
        "page_faults_in_window": {
            "cycle_thread_minor": b["cycle_thread_minor_faults"] - a["cycle_thread_minor_faults"],
            "cycle_thread_major": b["cycle_thread_major_faults"] - a["cycle_thread_major_faults"],
            "process_minor": b["minor_faults"] - a["minor_faults"],
            "process_major": b["major_faults"] - a["major_faults"]},
        "cpu_us_per_cycle_process": round((b["process_cpu_ns"] - a["process_cpu_ns"]) /
                                          cycles / 1e3, 2),
        "cpu_us_per_cycle_cycle_thread": round((b["cycle_thread_cpu_ns"] -
                                                a["cycle_thread_cpu_ns"]) / cycles / 1e3, 2),
        "cpu_us_per_cycle_stat_ticks": round(ticks * tick_ns / cycles / 1e3, 1),
        "cpu_percent": round(100 * (b["process_cpu_ns"] - a["process_cpu_ns"]) /
                             (cycles * result["period_s"] * 1e9), 2),
        "threads_cpu_us_per_cycle": _per_thread(result, a, b, cycles),
        "context_switches_per_cycle": round(
            ((b["cycle_thread_voluntary_switches"] + b["cycle_thread_involuntary_switches"]) -
             (a["cycle_thread_voluntary_switches"] + a["cycle_thread_involuntary_switches"])) /
            cycles, 2),
    }


def _per_thread(result, a, b, cycles):
    """CPU per cycle of each thread alive in both samples, in creation (thread id) order; the
    main thread runs the cycle."""
    pid = b["pid"]
    out = []
    for tid in sorted(b["per_thread"], key=int):
        if tid not in a["per_thread"]:
            continue
        name = b["per_thread"][tid]["name"]
        if int(tid) == pid:
            name += " (main: the cycle)"
        used = b["per_thread"][tid]["cpu_ns"] - a["per_thread"][tid]["cpu_ns"]
        out.append({"thread": name, "cpu_us_per_cycle": round(used / cycles / 1e3, 2),
                    "cpu_percent": round(100 * used / (cycles * result["period_s"] * 1e9), 2)})
    return out


def allocation_test(log, build_dir):
    argv = ["ctest", "--test-dir", build_dir, "-R", "CycleAllocation", "--output-on-failure",
            "-V"]
    r = log.run("resources", argv)
    out = r.stdout + r.stderr
    cases = re.findall(r"\[\s+OK\s+\]\s+(CycleAllocation\.\S+)", out)
    m = re.search(r"(\d+)% tests passed, (\d+) tests failed out of (\d+)", out)
    if not m or int(m.group(3)) == 0:
        return {"status": "not_run", "reason": f"no CycleAllocation test in {build_dir}"}
    passed = r.returncode == 0 and int(m.group(2)) == 0 and bool(cases)
    result = {"status": "ok" if passed else "failed", "tests_passed": int(m.group(3)) -
              int(m.group(2)), "tests_failed": int(m.group(2)), "cases_passed": cases}
    if not passed:
        result["output_tail"] = out[-1500:]
    return result


def daemon_heap(result):
    """What the shim counted over the run's measured window."""
    a, b = result["sample_first"].get("heap"), result["sample_last"].get("heap")
    if a is None or b is None:
        return {"status": "failed", "reason": "the heap-counting shim's table was not readable"}
    cycles = b_rows = result["sample_last"]["rows"] - result["sample_first"]["rows"]
    out = alloc_count.window(a, b, cycles, result["sample_last"]["pid"])
    return dict(out, status="ok", run=result["name"], cycles=b_rows)


def measure(log, repo, build_dir, workdir, quick, robot_fifo, runs):
    """runs: part 3's results (its 4 ms robot-sync run is reused)."""
    period_s, delay_s = cell_rig.preset_timing(repo, "paper")
    slow = standin.run(log, "resources", build_dir, os.path.join(workdir, "contourd-robot-150ms"),
                       name=f"contourd robot sync {period_s * 1e3:g} ms", period_s=period_s,
                       sync_delay_s=delay_s, sync_source="robot", cycles=20 if quick else 200,
                       robot_fifo=robot_fifo, note="paper timing", count_heap=True)
    table = [usage(slow)]
    if "robot_4ms" in runs:
        table.append(usage(runs["robot_4ms"]))
    return {"status": "ok", "usage": table, "heap": allocation_test(log, build_dir),
            "daemon_heap": daemon_heap(slow)}
