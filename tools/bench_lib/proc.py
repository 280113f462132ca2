"""What /proc says about a running process: CPU time, memory, scheduling policy."""
import os

SCHED_POLICIES = {0: "SCHED_OTHER", 1: "SCHED_FIFO", 2: "SCHED_RR", 3: "SCHED_BATCH",
                  5: "SCHED_IDLE", 6: "SCHED_DEADLINE"}


def _stat_fields(path):
    with open(path) as f:
        text = f.read()
    # The command name (field 2) is in parentheses and may hold spaces: split after it.
    return text[text.rindex(")") + 2:].split()


def _status(path):
    out = {}
    with open(path) as f:
        for line in f:
            key, _, value = line.partition(":")
            out[key] = value.strip()
    return out


def _kib(text):
    return int(text.split()[0])


def _schedstat_ns(path):
    with open(path) as f:
        return int(f.read().split()[0])


def scheduling(pid, tid=None):
    """(policy name, rt priority) of a thread (the main thread by default)."""
    fields = _stat_fields(f"/proc/{pid}/task/{tid or pid}/stat")
    # After the name, field k of proc(5) is at index k - 3: rt_priority is 40, policy 41.
    return SCHED_POLICIES.get(int(fields[38]), fields[38]), int(fields[37])


def threads(pid):
    return sorted(int(t) for t in os.listdir(f"/proc/{pid}/task"))


def sample(pid):
    """CPU time (ticks from stat, ns from schedstat), memory and context switches, now."""
    fields = _stat_fields(f"/proc/{pid}/stat")
    status = _status(f"/proc/{pid}/status")
    main_status = _status(f"/proc/{pid}/task/{pid}/status")
    main_fields = _stat_fields(f"/proc/{pid}/task/{pid}/stat")
    total_ns = 0
    per_thread = {}
    for tid in threads(pid):
        try:
            ns = _schedstat_ns(f"/proc/{pid}/task/{tid}/schedstat")
            with open(f"/proc/{pid}/task/{tid}/comm") as f:
                per_thread[str(tid)] = {"name": f.read().strip(), "cpu_ns": ns}
            total_ns += ns
        except FileNotFoundError:
            pass  # a thread that ended meanwhile
    return {
        "pid": pid,
        "utime_ticks": int(fields[11]),
        "stime_ticks": int(fields[12]),
        "process_cpu_ns": total_ns,
        "cycle_thread_cpu_ns": _schedstat_ns(f"/proc/{pid}/task/{pid}/schedstat"),
        "cycle_thread_voluntary_switches": int(main_status["voluntary_ctxt_switches"]),
        "cycle_thread_involuntary_switches": int(main_status["nonvoluntary_ctxt_switches"]),
        # Page faults (proc(5) fields 10 and 12): after mlock, a fault in the window is a page
        # the real-time set-up left out.
        "minor_faults": int(fields[7]),
        "major_faults": int(fields[9]),
        "cycle_thread_minor_faults": int(main_fields[7]),
        "cycle_thread_major_faults": int(main_fields[9]),
        "vm_hwm_kib": _kib(status["VmHWM"]),
        "vm_rss_kib": _kib(status["VmRSS"]),
        "vm_lck_kib": _kib(status.get("VmLck", "0 kB")),
        "threads": len(per_thread),
        "per_thread": per_thread,
    }


def clock_ticks_per_s():
    return os.sysconf("SC_CLK_TCK")
