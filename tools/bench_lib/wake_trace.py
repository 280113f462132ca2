"""Where a late wake-up's time went, from the kernel's own trace (tracefs, root only).

A thread sleeping in an absolute clock_nanosleep wakes in two steps, each of which can be late:
  1. the timer interrupt: the hrtimer fires at `now` >= its `expires` (hrtimer_expire_entry);
     late when the interrupt is delivered late (a stalled or virtualised CPU, a long section
     with interrupts off);
  2. the scheduler: the woken thread runs at the next sched_switch to it; late when something
     else holds the CPU (a higher priority, a non-preemptible section).
The daemon's `late_us` and cyclictest's latency are the sum of both (plus the return from the
system call). This module records the three events in a tracefs instance of its own (the global
buffer is left alone), and splits each wake-up of a given thread into the two steps."""
import os
import re
import subprocess

from . import stats

TRACEFS = "/sys/kernel/tracing"
INSTANCE = "contourd-bench"
EVENTS = ("timer/hrtimer_start", "timer/hrtimer_expire_entry", "sched/sched_switch")
BUFFER_KIB_PER_CPU = 65536  # a 10 s run at 1 ms on a quiet 2-core machine fills well under 10 %
SLEEP_FUNCTION = "hrtimer_wakeup"  # the hrtimer callback of every nanosleep

# "  comm-pid  [cpu] flags  seconds.micros: event: body"; the comm may hold spaces or '-', the
# flags column (irqs-off, need-resched, ...) is there with the default trace options.
_LINE = re.compile(r"^\s*(?P<comm>.*?)-(?P<pid>\d+)\s+(?:\(\s*[\d-]+\)\s+)?\[(?P<cpu>\d+)\]\s+"
                   r"(?:\S+\s+)?(?P<sec>\d+)\.(?P<usec>\d{6}):\s+(?P<event>\w+):\s+(?P<body>.*)$")
_FIELD = re.compile(r"(\w+)=(\S+)")
_NEXT_PID = re.compile(r"next_pid=(\d+)")


class TraceError(RuntimeError):
    pass


def _mounted():
    return os.path.exists(os.path.join(TRACEFS, "instances"))


def availability():
    """(True, "") when a trace can be taken here, else (False, why not)."""
    if os.geteuid() != 0:
        return False, "tracefs needs root"
    if not _mounted():
        with open("/proc/filesystems") as f:
            if "tracefs" not in f.read():
                return False, "this kernel has no tracefs"
    return True, ""


def _write(path, text):
    with open(path, "w") as f:
        f.write(text)


class Recording:
    """One trace: `prepare()` creates the instance and its buffer (slow: tens of ms), `start()`
    arms it, `stop()` disarms it and returns the text, `close()` removes the instance (and
    unmounts tracefs if this mounted it)."""

    def __init__(self):
        self._mounted_here = False
        self._dir = os.path.join(TRACEFS, "instances", INSTANCE)

    def prepare(self):
        if not _mounted():
            r = subprocess.run(["mount", "-t", "tracefs", "nodev", TRACEFS],
                               capture_output=True, text=True)
            if r.returncode != 0:
                raise TraceError(f"mount -t tracefs {TRACEFS}: {r.stderr.strip()}")
            self._mounted_here = True
        if os.path.isdir(self._dir):  # left by an interrupted run
            os.rmdir(self._dir)
        os.mkdir(self._dir)
        _write(os.path.join(self._dir, "tracing_on"), "0")  # a new instance starts armed
        _write(os.path.join(self._dir, "trace_clock"), "mono")  # = clock_gettime's MONOTONIC
        _write(os.path.join(self._dir, "buffer_size_kb"), str(BUFFER_KIB_PER_CPU))
        for event in EVENTS:
            _write(os.path.join(self._dir, "events", event, "enable"), "1")

    def start(self):
        _write(os.path.join(self._dir, "tracing_on"), "1")

    def stop(self):
        """(trace text, events lost to a full buffer)."""
        _write(os.path.join(self._dir, "tracing_on"), "0")
        lost = 0
        per_cpu = os.path.join(self._dir, "per_cpu")
        for cpu in os.listdir(per_cpu):
            with open(os.path.join(per_cpu, cpu, "stats")) as f:
                for line in f:
                    if line.startswith("overrun:"):
                        lost += int(line.split()[1])
        with open(os.path.join(self._dir, "trace")) as f:
            return f.read(), lost

    def close(self):
        if os.path.isdir(self._dir):
            os.rmdir(self._dir)
        if self._mounted_here:
            subprocess.run(["umount", TRACEFS], capture_output=True)
            self._mounted_here = False


def parse(text):
    """The trace's event lines as (pid, time µs, event, body), in the file's (time) order."""
    out = []
    for line in text.splitlines():
        if line.startswith("#"):
            continue
        m = _LINE.match(line)
        if m:
            out.append((int(m["pid"]), int(m["sec"]) * 1000000 + int(m["usec"]), m["event"],
                        m["body"]))
    return out


def wakeups(events, tid, delay_ns=None):
    """The timer wake-ups of thread `tid`: one dict per sleep that ended in the timer firing and
    the thread running. Its lateness past `expires_ns` is split in three, each truncated to
    whole µs as the trace's own timestamps are:
      started_late_us: the sleep began after its expiry (the time was lost before it: a late
                       earlier wake-up, the thread's own work);
      fire_late_us:    the timer interrupt came after the expiry (or after the start);
      fire_to_run_us:  the thread ran after the interrupt.

    delay_ns: keep only the sleeps that end `delay_ns` after the thread's previous sleep's
    expiry (the daemon's sync-delay sleep after its tick sleep: the one `late_us` measures)."""
    started = {}  # hrtimer -> (expires ns, previous expires ns, start µs): armed by the thread
    previous_expires = None
    fired = None  # (started entry, interrupt time µs) awaiting the switch to the thread
    out = []

    def record(entry, fire_us, run_us):
        expires, before, start_us = entry
        if delay_ns is not None and (before is None or expires - before != delay_ns):
            return
        due_us = expires // 1000
        out.append({"expires_ns": expires,
                    "started_late_us": max(0, start_us - due_us),
                    "fire_late_us": max(0, fire_us - max(due_us, start_us)),
                    "fire_to_run_us": max(0, run_us - fire_us)})

    for pid, t_us, event, body in events:
        if event == "hrtimer_start" and pid == tid:
            f = dict(_FIELD.findall(body))
            if f.get("function") != SLEEP_FUNCTION:
                continue
            if fired is not None:
                # The timer fired before the thread had switched out (a sleep begun at or after
                # its expiry): it never left the CPU, so it ran on at the interrupt.
                record(fired[0], fired[1], fired[1])
                fired = None
            expires = int(f["expires"])
            started[f["hrtimer"]] = (expires, previous_expires, t_us)
            previous_expires = expires
        elif event == "hrtimer_expire_entry":
            f = dict(_FIELD.findall(body))
            if f.get("function") == SLEEP_FUNCTION and f.get("hrtimer") in started:
                fired = (started.pop(f["hrtimer"]), int(f["now"]) // 1000)
        elif event == "sched_switch" and fired is not None:
            m = _NEXT_PID.search(body)
            if m and int(m[1]) == tid:
                record(fired[0], fired[1], t_us)
                fired = None
    return out


PARTS = ("started_late_us", "fire_late_us", "fire_to_run_us")
_PART_NAMES = {"started_late_us": "before_sleep", "fire_late_us": "interrupt",
               "fire_to_run_us": "scheduler"}


def split(wakes):
    """What made the slowest 1 % of these wake-ups late: those at or beyond the p99 of the
    sum, how many of them each part made latest (interrupt, scheduler, before the sleep), and
    each part's spread, for the tail and for all."""
    if not wakes:
        return {"wakeups": 0}
    total = [sum(w[k] for k in PARTS) for w in wakes]
    edge = stats.percentile(sorted(total), 99)
    tail = [w for w, t in zip(wakes, total) if t >= edge]
    largest = {name: 0 for name in _PART_NAMES.values()}
    for w in tail:
        largest[_PART_NAMES[max(PARTS, key=lambda k: w[k])]] += 1
    out = {"wakeups": len(wakes), "tail": {"from_us": edge, "wakeups": len(tail),
                                           "largest_part": largest}}
    for k in PARTS:
        out[k] = stats.summarize([w[k] for w in wakes])
        out["tail"][k] = stats.summarize([w[k] for w in tail])
    return out
