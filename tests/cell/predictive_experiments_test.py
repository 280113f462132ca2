#!/usr/bin/python3
"""The predictive mode against the paper's law, rerun in lockstep against the virtual
cell and asserted from the ground truth of summary.json, for each of the seeds 1-5 of the cell's
move-time variation unless said otherwise (src/control/README.md gives the figures):

- the paper's object at a set 75 mm/s: contact, range and flatness kept at every physics step, no
  fault, a mean speed of at least 60 mm/s (the paper's law: about a third of the set speed);
- at a set 100 mm/s: kept too, more than twice the paper's law's mean speed, and a mean of at
  least 80 mm/s;
- the fast preset (20 ms) at the 250 mm/s cap: kept, a mean of at least 0.9 x the set speed;
- the two-wave object at 75 mm/s, where the paper's law leaves the range at the crests: in
  contact, flat on the surface at least 99 % of the physics steps, in range longer than the
  paper's law, and slowed well below the set speed (the blind horizon, which remembers the
  sharpest curvature it has seen), in range at least 99 % of the steps. Its control, the paper's
  law at a crawl
  (10 mm/s): kept, the plate within 1 deg of the surface normal under it;
- the speed sweep on the paper's object with the paper's timing: every set speed from 25 to
  200 mm/s kept (contact, range, flatness, the far end reached, no fault);
- the prediction really runs: the telemetry says `ok` in most cycles of a traverse;
- its lag is the robot's, measured from the RAPID module's path frames (protocol v1.1), and
  agrees with the lag the cell's truth shows (within 5 %, at least 15 ms), on the paper's and
  the fast timing;
- the static steps of dz, theta_x and theta_y with prediction: below 5 % overshoot and 1 %
  secondary overshoot (the paper's static test criterion, from the truth's extremes of every
  physics step), the angle steps faster than the paper's law;
- determinism: the same predictive run twice, one on a loaded machine, gives the same truth.

    predictive_experiments_test.py SOURCE_DIR BUILD_DIR [TEST_NAME...]
"""
import csv
import math
import os
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from harness import failure_context, paths, results, scenario as scenarios, yaml_text  # noqa: E402
from traverse_checks import SEEDS, assert_kept, scenario_path  # noqa: E402

SOURCE, BUILD = sys.argv[1], sys.argv[2]
WORK = tempfile.mkdtemp(prefix="contourd-predictive-")


def run(scenario, out_name=None, seed=None, path=None):
    """tools/run-scenario on tools/scenarios/SCENARIO.yaml (or `path`) in lockstep, with its own
    seed or `seed`: (summary, out dir)."""
    out = os.path.join(WORK, out_name or (scenario if seed is None else f"{scenario}-seed{seed}"))
    path = path or scenario_path(scenario, seed, WORK)
    result = subprocess.run(scenarios.command(path, out, BUILD, "lockstep"),
                            capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        raise AssertionError(f"run-scenario {scenario} failed ({result.returncode}):\n"
                             f"{result.stdout}\n{result.stderr}")
    return results.read_summary(os.path.join(out, results.SUMMARY_JSON)), out


def predicted_share(out):
    """The share of running cycles whose command came from the prediction (`ok`)."""
    with open(os.path.join(out, "run.csv"), newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["state"] == "running"]
    return sum(r["prediction"] == "ok" for r in rows) / len(rows) if rows else 0.0


class PredictiveDynamicTests(unittest.TestCase):
    def check_kept(self, scenario, seed):
        s, out = run(scenario, seed=seed)
        assert_kept(self, s)
        self.assertGreater(predicted_share(out), 0.8, "the prediction ran most of the traverse")
        return s

    def check_lag(self, s):
        """The daemon's lag (median of its telemetry) against the truth's, within 5 % (15 ms)."""
        self.assertIsNotNone(s["daemon_lag_ms"], "the lag was measured")
        tolerance = max(15.0, 0.05 * s["command_lag_ms"])
        self.assertLessEqual(abs(s["daemon_lag_ms"] - s["command_lag_ms"]), tolerance,
                             f"own lag {s['daemon_lag_ms']} ms, truth {s['command_lag_ms']} ms")

    def test_75_mm_s_holds_at_least_60_mm_s(self):
        for seed in SEEDS:
            with self.subTest(seed=seed):
                s = self.check_kept("dynamic-75-predictive", seed)
                self.assertGreaterEqual(s["mean_speed_mm_s"], 60.0)
                self.check_lag(s)

    def check_100_mm_s(self, seed, mean_at_least_mm_s=None):
        s = self.check_kept("dynamic-100-predictive", seed)
        paper, _ = run("dynamic-100-programmed", f"dynamic-100-paper-beside-predictive-{seed}",
                       seed=seed)
        self.assertGreater(s["mean_speed_mm_s"], 2.0 * paper["mean_speed_mm_s"])
        if mean_at_least_mm_s is not None:
            self.assertGreaterEqual(s["mean_speed_mm_s"], mean_at_least_mm_s)

    def test_100_mm_s_is_kept_and_doubles_the_papers_speed(self):
        for seed in SEEDS:
            with self.subTest(seed=seed):
                self.check_100_mm_s(seed)

    def test_100_mm_s_holds_at_least_80_mm_s_on_every_seed(self):
        for seed in SEEDS:
            with self.subTest(seed=seed):
                s, _ = run("dynamic-100-predictive", seed=seed)
                self.assertGreaterEqual(s["mean_speed_mm_s"], 80.0)

    def test_the_fast_preset_holds_nine_tenths_of_the_cap(self):
        for seed in SEEDS:
            with self.subTest(seed=seed):
                s = self.check_kept("dynamic-250-fast-predictive", seed)
                self.assertGreaterEqual(s["mean_speed_mm_s"], 0.9 * s["set_speed_mm_s"])
                self.check_lag(s)

    def test_the_configurations_measure_the_lag_from_the_robot(self):
        daemon_bin = os.path.join(BUILD, "bin", "contourd")
        cell_bin = os.path.join(BUILD, "bin", "contour-cell")
        for name in ("dynamic-75-predictive", "dynamic-250-fast-predictive",
                     "step-dz-predictive", "step-theta-x-predictive", "step-theta-y-predictive"):
            scenario, _ = scenarios.describe(cell_bin, paths.scenario(name))
            lines = scenarios.effective_config(daemon_bin, scenarios.daemon_sources(scenario))
            get = lambda key: yaml_text.get_value(lines, key)  # noqa: E731
            self.assertEqual(get("control.prediction.enabled"), "true", name)
            self.assertEqual(get("control.prediction.lag_source"), "robot", name)

    def check_two_wave(self, seed, range_at_least=None):
        s, _ = run("stress-wave250-75-predictive", seed=seed)
        paper, _ = run("stress-wave250-75-programmed", f"stress-wave250-75-paper-{seed}",
                       seed=seed)
        self.assertTrue(s["completed"], f"the traverse ended with {s['end']}: {s['end_text']}")
        self.assertEqual(s["contact_fraction"], 1.0)
        self.assertEqual(s["faults"], 0)
        self.assertGreaterEqual(s["flat_fraction"], 0.99,
                                f"max plate angle {s['max_plate_angle_deg']} deg")
        self.assertGreater(s["within_range_fraction"], paper["within_range_fraction"])
        self.assertLess(s["mean_speed_mm_s"], 0.5 * s["set_speed_mm_s"],
                        "the blind horizon slows it on a surface it cannot predict far")
        if range_at_least is not None:
            self.assertGreaterEqual(s["within_range_fraction"], range_at_least)

    def test_the_two_wave_object_slows_stays_flat_and_in_range_longer_than_the_papers_law(self):
        for seed in SEEDS:
            with self.subTest(seed=seed):
                self.check_two_wave(seed)

    def test_the_two_wave_object_stays_in_range_99_percent_on_every_seed(self):
        for seed in SEEDS:
            with self.subTest(seed=seed):
                s, _ = run("stress-wave250-75-predictive", seed=seed)
                self.assertGreaterEqual(s["within_range_fraction"], 0.99)

    def test_the_two_wave_crawl_keeps_the_plate_within_1_degree(self):
        # The control row: the paper's law at 10 mm/s follows the crests, and the plate stands
        # within 1 deg of the normal under its centre (the flat face on a 10 mm crest of a 250 mm
        # wave: src/cell/README.md, "Tool and surface").
        for seed in SEEDS:
            with self.subTest(seed=seed):
                s, _ = run("stress-wave250-10-programmed", seed=seed)
                assert_kept(self, s)
                self.assertLessEqual(s["max_plate_angle_deg"], 1.0)


class PredictiveSweep(unittest.TestCase):
    SPEEDS_MM_S = range(25, 201, 25)

    def test_every_set_speed_up_to_200_mm_s_is_kept(self):
        # tools/bench's sweep (tools/bench_lib/sweep.py) in lockstep on the paper's object and
        # timing, each speed with time enough to traverse it; "kept" includes no fault latched
        # (the workspace box inside the module's own bound: cell.workspace_bounds).
        base = paths.scenario("dynamic-75-predictive")
        with open(base, encoding="utf-8") as f:
            length_mm = float(yaml_text.scalar(f.read(), "surface.length_mm", base))
        for speed in self.SPEEDS_MM_S:
            for seed in SEEDS:
                with self.subTest(speed_mm_s=speed, seed=seed):
                    name = f"sweep-{speed}-seed{seed}"
                    path = scenarios.with_values(
                        base, {"seed": seed, "speed_mm_s": speed,
                               "duration_s": max(30, math.ceil(4 * length_mm / speed))},
                        os.path.join(WORK, name + "-in"))
                    s, _ = run("dynamic-75-predictive", name, path=path)
                    assert_kept(self, s)


class PredictiveStepTests(unittest.TestCase):
    def check_step(self, axis, seed):
        s, out = run(f"step-{axis}-predictive", seed=seed)
        where = f"step-{axis}-predictive, seed {seed}"
        self.assertEqual(s["steps"], 4, where)
        self.assertLess(s["overshoot_pct"], 5.0, where)
        self.assertLess(s["secondary_overshoot_pct"], 1.0, where)
        self.assertGreater(predicted_share(out), 0.5, f"{where}: the prediction ran")
        return s

    def test_the_dz_step_with_prediction_meets_the_static_criterion(self):
        for seed in SEEDS:
            with self.subTest(seed=seed):
                self.check_step("dz", seed)

    def check_angle_step(self, axis):
        for seed in SEEDS:
            with self.subTest(seed=seed):
                s = self.check_step(axis, seed)
                paper, _ = run(f"step-{axis}", f"step-{axis}-paper-{seed}", seed=seed)
                self.assertLess(s["rise_time_s"], paper["rise_time_s"])

    def test_the_theta_x_step_with_prediction_meets_the_static_criterion(self):
        self.check_angle_step("theta-x")

    def test_the_theta_y_step_with_prediction_meets_the_static_criterion(self):
        self.check_angle_step("theta-y")


class PredictiveDeterminism(unittest.TestCase):
    def test_the_predictive_truth_does_not_depend_on_the_machines_load(self):
        _, idle = run("dynamic-75-predictive", "dynamic-75-predictive-idle")
        procs = [subprocess.Popen(["/usr/bin/python3", "-c", "while True: pass"])
                 for _ in range(os.cpu_count() or 2)]
        try:
            _, busy = run("dynamic-75-predictive", "dynamic-75-predictive-busy")
        finally:
            for p in procs:
                p.kill()
                p.wait()
        with open(os.path.join(idle, results.TRUTH_CSV), "rb") as a, \
                open(os.path.join(busy, results.TRUTH_CSV), "rb") as b:
            self.assertEqual(a.read(), b.read())


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:],
                  testRunner=failure_context.runner(WORK, verbosity=2))
