"""tools/bench_lib's arithmetic and log reading, with hand-computed expectations: the
nearest-rank percentiles the report prints, the histogram expansion of cyclictest's output, the
ratio, and what the daemon's log and strace's table say. (The YAML key replacement the bench
derives configurations with is tools/harness/yaml_text.py, tested in tests/harness.)"""
import os
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from bench_lib import alloc_count, daemon_rig, goals, stats, sweep, wakeup  # noqa: E402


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
    def report(self):
        late = {"n": 10, "min": 1, "p50": 20, "p99": 90, "max": 300}
        return {
            "wakeup": {"status": "ok", "intervals": [
                {"interval_ms": 1.0, "ratio_p99": 1.1, "contourd_late_us": late,
                 "cyclictest_latency_us": late,
                 "sync_overlap": {"faults": 2, "cycles": 20000, "threshold_us": 750.0,
                                  "cyclictest_samples_beyond": 3, "cyclictest_samples": 20000}},
                {"interval_ms": 4.0, "ratio_p99": 1.5, "contourd_late_us": late,
                 "cyclictest_latency_us": dict(late, p99=60)}]},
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
        }

    def test_each_goal_judged_on_the_run(self):
        rows = goals.judge(self.report())
        # sync-to-command 80 µs, wake-up ratio 1.5 at 4 ms, 2 overlaps, 7.1 system calls, 0.6 %
        # CPU, RSS the larger run's 25.4 MiB, paper 21x, fast not measured.
        self.assertEqual([g["met"] for g in rows], [True, False, False, True, False, False,
                                                     True, None])
        self.assertIn("run-scenario exit 1", rows[7]["reason"])
        self.assertIn("cyclictest alone", rows[2]["reason"])
        self.assertIn("4 ms: contourd p99 90 µs against cyclictest p99 60 µs", rows[1]["reason"])
        self.assertEqual(rows[0]["reason"], "")

if __name__ == "__main__":
    unittest.main()
