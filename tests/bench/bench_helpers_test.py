"""tools/bench_lib's arithmetic and log reading, with hand-computed expectations: the
nearest-rank percentiles the report prints, the histogram expansion of cyclictest's output, the
ratio, and what the daemon's log and strace's table say. (The YAML key replacement the bench
derives configurations with is tools/harness/yaml_text.py, tested in tests/harness.) And the
History tools/bench_readme.py writes into tools/bench.md."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

REPO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

from bench_lib import (alloc_count, daemon_rig, goals, report_md, stats, sweep,  # noqa: E402
                       wake_trace, wakeup)


class StatsTest(unittest.TestCase):
    def test_nearest_rank_percentiles(self):
        v = list(range(1, 101))  # 1..100
        self.assertEqual(stats.percentile(v, 50), 50)
        self.assertEqual(stats.percentile(v, 99), 99)
        self.assertEqual(stats.percentile(v, 100), 100)
        # 10 samples: p99 is the 10th (ceil(9.9)), p50 the 5th.
        self.assertEqual(stats.percentile([3, 4, 5, 6, 7, 8, 9, 10, 11, 500], 99), 500)
        self.assertEqual(stats.percentile([3, 4, 5, 6, 7, 8, 9, 10, 11, 500], 50), 7)

    def test_summary_of_unsorted_samples(self):
        s = stats.summarize([40, 10, 30, 20])
        self.assertEqual((s["n"], s["min"], s["p50"], s["p99"], s["max"]), (4, 10, 20, 40, 40))
        self.assertEqual(s["mean"], 25.0)

    def test_no_samples_is_an_error(self):
        with self.assertRaises(ValueError):
            stats.percentile([], 50)

    def test_histogram_expansion(self):
        self.assertEqual(stats.expand_histogram({7: 1, 3: 2}), [3, 3, 7])

    def test_ratio_reads_zero_reference_as_one_microsecond(self):
        self.assertEqual(stats.ratio(30, 20), 1.5)
        self.assertEqual(stats.ratio(5, 0), 5.0)


class HeapCountTest(unittest.TestCase):
    """The table the preloaded shim writes (tests/bench/alloc_count_shim.cpp's layout)."""

    def table(self, slots):
        data = alloc_count.HEADER.pack(alloc_count.MAGIC, 256, len(slots))
        for tid, counts in slots:
            data += alloc_count.SLOT.pack(tid, 0, *counts, 0)
        return data

    def test_window_per_thread_and_process(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "heap.bin")
            with open(path, "wb") as f:
                f.write(self.table([(100, (10, 1, 0, 0, 9, 500)), (101, (5, 0, 0, 0, 5, 80))]))
            first = alloc_count.read(path)
            with open(path, "wb") as f:
                f.write(self.table([(100, (10, 1, 0, 0, 9, 500)), (101, (25, 0, 2, 0, 27, 99)),
                                    (102, (4, 0, 0, 1, 0, 64))]))
            last = alloc_count.read(path)
        w = alloc_count.window(first, last, 10, 100)
        self.assertEqual(w["cycle_thread_allocations_per_cycle"], 0.0)
        self.assertEqual(w["cycle_thread_frees_per_cycle"], 0.0)
        # 20 malloc + 2 realloc on 101, 4 malloc + 1 aligned on the new thread 102.
        self.assertEqual(w["process_allocations_per_cycle"], 2.7)
        self.assertEqual(w["process_frees_per_cycle"], 2.2)

    def test_not_the_shims_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "heap.bin")
            with open(path, "wb") as f:
                f.write(b"something else entirely")
            self.assertIsNone(alloc_count.read(path))
            self.assertIsNone(alloc_count.read(os.path.join(d, "missing.bin")))


class DaemonLogTest(unittest.TestCase):
    def test_final_counts_faults_and_realtime_warnings(self):
        log = ("2026-01-01 00:00:00.000 warning realtime.sched_fifo: SCHED_FIFO priority 80 not "
               "permitted (Operation not permitted); running with normal scheduling\n"
               "2026-01-01 00:00:01.000 error fault latched at cycle 194: sync_overlap; robot "
               "stopped\n"
               "2026-01-01 00:00:02.000 info stopped after 1077 cycles: 1078 commands sent, 2 "
               "overruns, 0 sync timeouts, 1 faults, 1077 telemetry rows (0 dropped, 3 lost writing "
               "the CSV)\n")
        parsed = daemon_rig.parse_log(log)
        self.assertTrue(parsed["sched_fifo_warning"])
        self.assertFalse(parsed["lock_memory_warning"])
        self.assertEqual(parsed["faults"], [{"cycle": 194, "fault": "sync_overlap"}])
        self.assertEqual(parsed["final"]["cycles"], 1077)
        self.assertEqual(parsed["final"]["overruns"], 2)
        self.assertEqual(parsed["final"]["telemetry_dropped"], 0)
        self.assertEqual(parsed["final"]["telemetry_lost"], 3)
        self.assertNotIn("cycle_cpu", parsed)  # no "real time:" line

    def test_where_the_cycle_and_the_helpers_ran(self):
        line = ("2026-01-01 00:00:00.000 info real time: SCHED_FIFO yes, memory locked yes, CPU "
                "pinned {}, helper threads on {}, PM QoS request none\n")
        parsed = daemon_rig.parse_log(line.format("yes (CPU 3)", "CPU 0-2"))
        self.assertEqual((parsed["cycle_cpu"], parsed["helper_cpus"]), ("3", "0-2"))
        parsed = daemon_rig.parse_log(line.format("no", "any CPU"))
        self.assertEqual((parsed["cycle_cpu"], parsed["helper_cpus"]), ("", ""))

    def test_strace_summary_table(self):
        table = ("% time     seconds  usecs/call     calls    errors syscall\n"
                 "------ ----------- ----------- --------- --------- ----------------\n"
                 " 40.00    0.004000           2      2000      1000 recvfrom\n"
                 " 10.00    0.001000           2       500           sendto\n"
                 "------ ----------- ----------- --------- --------- ----------------\n"
                 "100.00    0.010000           4      2500      1000 total\n")
        self.assertEqual(daemon_rig.parse_strace_summary(table),
                         {"recvfrom": {"calls": 2000, "errors": 1000},
                          "sendto": {"calls": 500, "errors": 0}})


class SyncOverlapTest(unittest.TestCase):
    def test_a_latch_counts_once_however_many_rows_it_stays(self):
        faults = ["none", "sync_overlap", "sync_overlap", "none", "sync_overlap", "link_down",
                  "sync_overlap"]
        self.assertEqual(wakeup.sync_overlaps([{"fault": f} for f in faults]), 3)


def _start(comm_pid, cpu, t, timer, expires, function="hrtimer_wakeup"):
    return (f"  {comm_pid:>16}  [{cpu:03d}] d..1.  {t}: hrtimer_start: hrtimer={timer} "
            f"function={function} expires={expires} softexpires={expires} mode=ABS was_armed=0")


def _fire(comm_pid, cpu, t, timer, now):
    return (f"  {comm_pid:>16}  [{cpu:03d}] d.h1.  {t}: hrtimer_expire_entry: hrtimer={timer} "
            f"function=hrtimer_wakeup now={now}")


def _switch(comm_pid, cpu, t, prev, prev_pid, next_pid):
    return (f"  {comm_pid:>16}  [{cpu:03d}] d..2.  {t}: sched_switch: prev_comm={prev} "
            f"prev_pid={prev_pid} prev_prio=120 prev_state=R+ ==> next_comm=contourd "
            f"next_pid={next_pid} next_prio=19")


# A cycle thread (pid 500) at a 1 ms tick with a 250 µs sync delay, as this kernel prints it.
TRACE = "\n".join([
    "# tracer: nop",
    "#           TASK-PID     CPU#  |||||  TIMESTAMP  FUNCTION",
    # tick sleep for 100.001000: interrupt 40 µs late, thread running 12 µs after it
    _start("contourd-500", 1, "100.000100", "aaaa", 100001000000),
    _start("kworker/0:1-20", 0, "100.000200", "bbbb", 100001000000),  # another thread's sleep
    _fire("<idle>-0", 1, "100.001040", "aaaa", 100001040500),
    _fire("<idle>-0", 0, "100.001041", "bbbb", 100001041000),
    _switch("<idle>-0", 1, "100.001052", "swapper/1", 0, 500),
    # delay sleep for 100.001250: interrupt 250 µs late, running 30 µs after it; a comm with a
    # space and a dash, a timer that is no sleep of this thread's
    _start("contourd-500", 1, "100.001060", "aaaa", 100001250000),
    _start("contourd-500", 1, "100.001061", "cccc", 100001700000, "tick_nohz_handler"),
    _fire("my app-thread-7", 0, "100.001500", "aaaa", 100001500999),
    _switch("my app-thread-7", 0, "100.001530", "my app-thread", 7, 500),
    # tick sleep for 100.002000, woken early by a signal (no expiry) and begun again: the
    # interrupt on time (3 µs), the scheduler 897 µs late
    _start("contourd-500", 1, "100.001700", "aaaa", 100002000000),
    _switch("<idle>-0", 1, "100.001800", "swapper/1", 0, 500),
    _start("contourd-500", 1, "100.001801", "aaaa", 100002000000),
    _fire("<idle>-0", 1, "100.002003", "aaaa", 100002003000),
    _switch("busy-9", 1, "100.002900", "busy", 9, 500),
    # delay sleep for 100.002250 begun at 100.002910, 660 µs after its expiry: the interrupt
    # 5 µs after the start, the thread 2 µs after that
    _start("contourd-500", 1, "100.002910", "aaaa", 100002250000),
    _fire("<idle>-0", 1, "100.002915", "aaaa", 100002915400),
    _switch("<idle>-0", 1, "100.002917", "swapper/1", 0, 500),
    # tick sleep for 100.003000, on time (interrupt 1 µs late, thread 4 µs after), then a delay
    # sleep for 100.003250 begun at 100.003400: its timer fires (4 µs after the start) before
    # the thread has switched out, so no switch follows; the next tick sleep ends it
    _start("contourd-500", 1, "100.002950", "aaaa", 100003000000),
    _fire("<idle>-0", 1, "100.003001", "aaaa", 100003001000),
    _switch("<idle>-0", 1, "100.003005", "swapper/1", 0, 500),
    _start("contourd-500", 1, "100.003400", "aaaa", 100003250000),
    _fire("contourd-500", 1, "100.003404", "aaaa", 100003404200),
    _start("contourd-500", 1, "100.003500", "aaaa", 100004000000),
])


class WakeTraceTest(unittest.TestCase):
    def test_each_wake_up_split_into_interrupt_and_scheduler(self):
        wakes = wake_trace.wakeups(wake_trace.parse(TRACE), 500)
        self.assertEqual([(w["started_late_us"], w["fire_late_us"], w["fire_to_run_us"])
                          for w in wakes], [(0, 40, 12), (0, 250, 30), (0, 3, 897), (660, 5, 2),
                                            (0, 1, 4), (150, 4, 0)])
        self.assertEqual(wakes[1]["expires_ns"], 100001250000)

    def test_only_the_sync_delay_sleeps(self):
        wakes = wake_trace.wakeups(wake_trace.parse(TRACE), 500, delay_ns=250000)
        # The last one never switched out (its sleep began after its expiry): it is there too.
        self.assertEqual([w["expires_ns"] for w in wakes],
                         [100001250000, 100002250000, 100003250000])

    def test_another_threads_wake_ups(self):
        self.assertEqual(wake_trace.wakeups(wake_trace.parse(TRACE), 20), [])
        self.assertEqual(wake_trace.split([]), {"wakeups": 0})

    def test_the_slowest_one_percent_and_its_largest_part(self):
        # 98 wake-ups of 10 + 5 µs, then one where the interrupt came 300 µs late and one
        # where the scheduler ran the thread 400 µs late: the p99 of the 100 sums (the 99th
        # smallest) is 310 µs.
        wakes = ([{"started_late_us": 0, "fire_late_us": 10, "fire_to_run_us": 5}] * 98 +
                 [{"started_late_us": 0, "fire_late_us": 300, "fire_to_run_us": 10},
                  {"started_late_us": 0, "fire_late_us": 2, "fire_to_run_us": 400}])
        s = wake_trace.split(wakes)
        self.assertEqual(s["wakeups"], 100)
        self.assertEqual(s["tail"]["from_us"], 310)
        self.assertEqual(s["tail"]["wakeups"], 2)
        self.assertEqual(s["tail"]["largest_part"],
                         {"interrupt": 1, "scheduler": 1, "before_sleep": 0})
        self.assertEqual(s["tail"]["fire_late_us"]["max"], 300)
        self.assertEqual(s["fire_to_run_us"]["p50"], 5)


class TimeSplitTest(unittest.TestCase):
    def test_read_from_the_cell_and_daemon_end_lines(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "cell.log"), "w") as f:
                f.write("contour-cell: far end at t=9.000 s: ...\n"
                        "contour-cell: time: CPU 1.250 s user, 0.250 s system (all threads); "
                        "MuJoCo step 1.100 s wall in 30000 steps\n")
            with open(os.path.join(d, "contourd.log"), "w") as f:
                f.write("2026-01-01 00:00:02.000 info CPU time: 0.100 s user, 0.050 s system "
                        "(all threads, start-up included)\n")
            split = sweep.time_split(d, 2.0)
        self.assertEqual(split["cell CPU"], "1.50 s, of which MuJoCo's mj_step 1.10 s "
                                            "(30000 steps)")
        self.assertEqual(split["daemon CPU"], "0.15 s")
        self.assertEqual(split["the rest (start-up, stop, plots, hand-overs)"], "0.35 s")

    def test_missing_lines_give_no_split(self):
        with tempfile.TemporaryDirectory() as d:
            self.assertEqual(sweep.time_split(d, 2.0), {})


class GoalsTest(unittest.TestCase):
    @staticmethod
    def traced(late_interrupt_us):
        return ([{"started_late_us": 0, "fire_late_us": 10, "fire_to_run_us": 5}] * 49 +
                [{"started_late_us": 0, "fire_late_us": late_interrupt_us, "fire_to_run_us": 7}])

    def report(self):
        late = {"n": 10, "min": 1, "p50": 20, "p99": 90, "max": 300}
        return {
            "wakeup": {"status": "ok", "intervals": [
                {"interval_ms": 1.0, "ratio_p99": 1.1, "contourd_late_us": late,
                 "cyclictest_latency_us": late,
                 "sync_overlap": {"faults": 2, "cycles": 20000, "threshold_us": 750.0,
                                  "cyclictest_samples_beyond": 3, "cyclictest_samples": 20000}},
                {"interval_ms": 4.0, "ratio_p99": 1.5, "contourd_late_us": late,
                 "cyclictest_latency_us": dict(late, p99=60),
                 "trace": {"status": "ok", "events_lost": 0,
                           "contourd": wake_trace.split(self.traced(300)),
                           "cyclictest": wake_trace.split(self.traced(200))}}]},
            "sync_to_command": {"status": "ok", "period_ms": 4.0, "sources": {"robot": {
                "sync_to_send_us": dict(late, p99=80),
                "stages_us": {k: late for k in ("late_us", "read_us", "compute_us",
                                                "send_us")}}}},
            "profile": {"status": "ok", "syscalls_per_cycle": 7.1,
                        "by_syscall_per_cycle": {"pread64": {"calls": 3.0, "failed": 0}}},
            "resources": {"status": "ok", "usage": [
                {"period_ms": 150.0, "peak_rss_kib": 20000, "cpu_percent": 0.6,
                 "threads_cpu_us_per_cycle": []},
                {"period_ms": 4.0, "peak_rss_kib": 26000, "cpu_percent": 5.0,
                 "threads_cpu_us_per_cycle": []}]},
            "speed_sweep": {"status": "ok", "wall_time": [
                {"preset": "paper", "status": "ok", "faster_than_real_time": 21.0},
                {"preset": "fast", "status": "failed", "reason": "run-scenario exit 1"}]},
            "hmi_load": {"status": "ok", "goal_ratio": 1.2, "noise_p99": 1.5,
                         "quiet_p99_us": [80, 120, 100], "quiet_median_p99_us": 100, "loads": {
                             "clients": {"ratio_p99": 1.1, "median_p99_us": 110,
                                         "p99_us": [110, 90, 130], "met": True},
                             "egm_flood": {"ratio_p99": 2.0, "median_p99_us": 200,
                                           "p99_us": [200, 210, 190], "met": False}}},
        }

    def test_each_goal_judged_on_the_run(self):
        rows = goals.judge(self.report())
        # sync-to-command 80 µs, wake-up ratio 1.5 at 4 ms, 2 overlaps, 7.1 system calls, 0.6 %
        # CPU, RSS the larger run's 25.4 MiB, paper 21x, fast not measured.
        # And the EGM flood twice the quiet runs' p99.
        self.assertEqual([g["met"] for g in rows], [True, False, False, True, False, False,
                                                     True, None, False])
        self.assertIn("run-scenario exit 1", rows[7]["reason"])
        self.assertEqual(rows[8]["measured"], "clients 1.1× / EGM flood 2×")
        self.assertEqual(rows[8]["reason"],
                         "EGM flood: median p99 200 µs against 100 µs quiet (runs 200 / 210 / "
                         "190 µs); the quiet runs' own p99 ranged 80 to 120 µs (noise 1.5×)")
        self.assertIn("cyclictest alone", rows[2]["reason"])
        self.assertIn("4 ms: contourd p99 90 µs against cyclictest p99 60 µs", rows[1]["reason"])
        # The kernel's trace of the same runs: the slowest 1 % (the one late wake-up of 50)
        # lost its time to the timer interrupt, in both programs.
        self.assertIn("contourd's slowest 1 % (1 of 50 wake-ups, from 307 µs) lost most time "
                      "to the timer interrupt in 1, to the scheduler in 0", rows[1]["reason"])
        self.assertIn("cyclictest's slowest 1 % (1 of 50 wake-ups, from 207 µs)",
                      rows[1]["reason"])
        self.assertEqual(rows[0]["reason"], "")
        report = self.report()
        del report["hmi_load"]  # a report from before the part: not measured
        self.assertIsNone(goals.judge(report)[8]["met"])

class KeptThroughTest(unittest.TestCase):
    """The highest set speed up to which every speed run was kept: a lost one ends it, however
    high a kept one above it."""

    def test_a_lost_speed_ends_it_and_unconfigurable_ones_do_not_count(self):
        def rows(*results):
            return [{"speed_mm_s": 25 * (i + 1), "result": r} for i, r in enumerate(results)]
        self.assertEqual(sweep.kept_through(rows("kept", "kept", "lost", "kept")), 50)
        self.assertEqual(sweep.kept_through(rows("kept", "kept", "kept", "not configurable")), 75)
        self.assertEqual(sweep.kept_through(rows("lost", "kept")), 0)
        self.assertEqual(sweep.kept_through(list(reversed(rows("kept", "lost")))), 25)
        self.assertEqual(sweep.kept_through([]), 0)


class PredictionSideBySideTest(unittest.TestCase):
    """The sweep's report sets each timing's paper's law and predictive mode side by side."""

    def test_pairs_each_timing_with_its_predictive_run(self):
        def preset(top, mean):
            return {"highest_kept_mm_s": top, "daemon_config_base": "config/x.yaml",
                    "speeds": [{"speed_mm_s": top, "result": "kept", "mean_speed_mm_s": mean}]}
        p = {"status": "ok", "criterion": "kept", "wall_time": [], "presets": {
            "paper": preset(125, 33.9), "fast": preset(250, 145.7), "egm": preset(250, 153.1),
            "paper, prediction": preset(175, 101.2), "fast, prediction": preset(250, 228.3)}}
        text = report_md._sweep(p)
        self.assertIn("| paper | 125 mm/s (mean 33.9 mm/s) | 175 mm/s (mean 101.2 mm/s) |", text)
        self.assertIn("| fast | 250 mm/s (mean 145.7 mm/s) | 250 mm/s (mean 228.3 mm/s) |", text)
        self.assertNotIn("| egm |", text)  # no predictive run of it: no pair

    def test_the_sweep_runs_both_modes_on_each_interface_and_timing(self):
        names = [n for n, _, _ in sweep.SWEEPS]
        for timing in ("paper", "fast", "egm"):
            self.assertIn(timing, names)
            self.assertIn(timing + ", prediction", names)
        for name, _, sets in sweep.SWEEPS:
            self.assertEqual("control.prediction.enabled=true" in sets, "prediction" in name,
                             name)


class InterfacesTest(unittest.TestCase):
    """The socket and EGM interfaces side by side, from one run's sweep and sync-to-command."""

    @staticmethod
    def speeds(lag_at_100, top, mean_at_top):
        return [{"speed_mm_s": 100, "result": "kept", "mean_speed_mm_s": 70.0,
                 "command_lag_ms": lag_at_100},
                {"speed_mm_s": top, "result": "kept", "mean_speed_mm_s": mean_at_top}]

    def test_each_interface_from_its_own_runs(self):
        late = {"n": 10, "min": 1, "p50": 20, "p99": 90, "max": 300}
        r = {"speed_sweep": {"status": "ok", "presets": {
                 "paper": {"highest_kept_mm_s": 150, "speeds": self.speeds(739, 150, 36.6)},
                 "fast": {"highest_kept_mm_s": 250, "speeds": self.speeds(72, 250, 145.7)},
                 "egm": {"highest_kept_mm_s": 250, "speeds": self.speeds(57, 250, 153.1)}}},
             "sync_to_command": {"status": "ok", "period_ms": 4.0, "sources": {
                 "robot": {"sync_to_send_us": dict(late, p99=140)},
                 "egm": {"sync_to_send_us": dict(late, p99=130)},
                 "cell_fast": {"period_ms": 20.0, "sync_to_send_us": dict(late, p99=500)},
                 "cell_egm": {"status": "failed", "reason": "x"}}}}
        rows = dict(report_md.interface_rows(r))
        lag = next(v for k, v in rows.items() if k.startswith("lag"))
        self.assertEqual(lag, ["739 ms", "72 ms", "57 ms"])
        top = next(v for k, v in rows.items() if k.startswith("highest"))
        self.assertEqual(top, ["150 mm/s (mean 36.6 mm/s)", "250 mm/s (mean 145.7 mm/s)",
                               "250 mm/s (mean 153.1 mm/s)"])
        cell = next(v for k, v in rows.items() if "virtual cell" in k)
        self.assertEqual(cell, ["-", "500 µs at 20 ms", "-"])
        stand_in = next(v for k, v in rows.items() if "stand-in" in k)
        self.assertEqual(stand_in, ["-", "140 µs at 4 ms", "130 µs at 4 ms"])

    def test_a_preset_the_sweep_did_not_run_is_not_measured(self):
        r = {"speed_sweep": {"status": "ok", "presets": {
                "paper": {"highest_kept_mm_s": 0, "speeds": []}}},
             "sync_to_command": {"status": "failed"}}
        rows = dict(report_md.interface_rows(r))
        top = next(v for k, v in rows.items() if k.startswith("highest"))
        self.assertEqual(top, ["0 mm/s", "not measured", "not measured"])
        self.assertEqual(report_md.interface_rows({"speed_sweep": {"status": "failed"},
                                                   "sync_to_command": {"status": "failed"}}), [])


class HistoryTest(unittest.TestCase):
    """tools/bench_readme.py: the History in tools/bench.md, newest first, without repeating the
    run that "This machine" shows."""

    def record(self, when, value):
        return {"generated_utc": when, "invocation": "tools/bench", "note": f"note of {when}",
                "machine": f"CPU, 2 cores, kernel k, SCHED_FIFO granted; `tools/bench`, {when}.",
                "rows": [["measure", value]]}

    def test_the_shown_run_is_named_not_repeated(self):
        with tempfile.TemporaryDirectory() as repo:
            os.makedirs(os.path.join(repo, "tools", "bench-history"))
            shutil.copy(os.path.join(REPO, "tools", "readme_section.py"),
                        os.path.join(repo, "tools"))
            old, new = self.record("2026-01-01 10:00:00 UTC", "11"), self.record(
                "2026-01-02 10:00:00 UTC", "22")
            for rec in (old, new):
                name = rec["generated_utc"][:10] + ".json"
                with open(os.path.join(repo, "tools", "bench-history", name), "w") as f:
                    json.dump(rec, f)
            doc = os.path.join(repo, "tools", "bench.md")
            with open(doc, "w", encoding="utf-8") as f:
                f.write("<!-- bench: generated by tools/bench --update-readme -->\n"
                        f"{new['machine']}\n\n| measure | 22 |\n<!-- bench: end -->\n\n"
                        "<!-- bench-history: generated by tools/bench --history -->\n"
                        "<!-- bench-history: end -->\n")
            subprocess.run([sys.executable, os.path.join(REPO, "tools", "bench_readme.py"),
                            "--repo", repo, "--rebuild-history"], check=True)
            with open(doc, encoding="utf-8") as f:
                text = f.read()
        history = text.split("bench-history: generated")[1]
        self.assertEqual(text.count(new["machine"]), 1)  # in "This machine" only
        self.assertIn(old["machine"], history)
        self.assertIn("| measure | 11 |", history)
        self.assertNotIn("| measure | 22 |", history)
        self.assertIn("**2026-01-02 10:00:00 UTC**: note of 2026-01-02 10:00:00 UTC", history)
        self.assertLess(history.index("2026-01-02"), history.index("2026-01-01"))


if __name__ == "__main__":
    unittest.main()
