#!/usr/bin/python3
"""The predictive mode against the paper's law, rerun in lockstep against the virtual
cell and asserted from the ground truth of summary.json. What it holds today (src/control/README.md
gives the figures and the goals it does not reach yet):

- the paper's object at a set 75 mm/s: contact, range and flatness kept at every physics step,
  a mean speed of at least 60 mm/s (the paper's law: about a third of the set speed);
- at a set 100 mm/s: kept too, a mean speed of at least 80 mm/s, and more than twice the paper's
  law's;
- the fast preset (20 ms) at the 250 mm/s cap: kept, a mean of at least 0.9 x the set speed;
- the two-wave object at 75 mm/s, where the paper's law leaves the range at the crests: in
  contact, in range at least 99 % of the physics steps (its goal), and slowed well below
  the set speed (the blind horizon, which remembers the sharpest curvature it has seen);
- the prediction really runs: the telemetry says `ok` in most cycles of a traverse;
- its lag is the robot's, measured from the RAPID module's path frames (protocol v1.1), and
  agrees with the lag the cell's truth shows (within 5 %, at least 15 ms), on the paper's and
  the fast timing;
- the static step of dz with prediction: below 5 % overshoot and 1 % secondary overshoot (the
  paper's static test criterion); the steps of theta_x and theta_y: below 5 % overshoot, faster
  than the paper's law, and no secondary overshoot beyond the plate's rocking on the cell's
  surface once settled (which a response that settles at its set point crosses, and which is
  above 1 % of these steps);
- determinism: the same predictive run twice, one on a loaded machine, gives the same truth.

    predictive_experiments_test.py SOURCE_DIR BUILD_DIR
"""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from harness import failure_context, paths, results, scenario as scenarios, yaml_text  # noqa: E402
from traverse_checks import assert_kept  # noqa: E402

SOURCE, BUILD = sys.argv[1], sys.argv[2]
WORK = tempfile.mkdtemp(prefix="contourd-predictive-")


def run(scenario, out_name=None):
    """tools/run-scenario on tools/scenarios/SCENARIO.yaml in lockstep: (summary, out dir)."""
    out = os.path.join(WORK, out_name or scenario)
    result = subprocess.run(scenarios.command(paths.scenario(scenario), out, BUILD, "lockstep"),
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
    def check_kept(self, scenario):
        s, out = run(scenario)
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
        s = self.check_kept("dynamic-75-predictive")
        self.assertGreaterEqual(s["mean_speed_mm_s"], 60.0)
        self.check_lag(s)

    def test_100_mm_s_holds_at_least_80_mm_s_and_doubles_the_papers_speed(self):
        s = self.check_kept("dynamic-100-predictive")
        self.assertGreaterEqual(s["mean_speed_mm_s"], 80.0)
        paper, _ = run("dynamic-100-programmed", "dynamic-100-paper-beside-predictive")
        self.assertGreater(s["mean_speed_mm_s"], 2.0 * paper["mean_speed_mm_s"])

    def test_the_fast_preset_holds_nine_tenths_of_the_cap(self):
        s = self.check_kept("dynamic-250-fast-predictive")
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

    def test_the_two_wave_object_slows_and_stays_in_range_longer_than_the_papers_law(self):
        s, _ = run("stress-wave250-75-predictive")
        paper, _ = run("stress-wave250-75-programmed", "stress-wave250-75-paper")
        self.assertTrue(s["completed"], f"the traverse ended with {s['end']}: {s['end_text']}")
        self.assertEqual(s["contact_fraction"], 1.0)
        self.assertGreater(s["within_range_fraction"], paper["within_range_fraction"])
        self.assertGreaterEqual(s["within_range_fraction"], 0.99)
        self.assertLess(s["mean_speed_mm_s"], 0.5 * s["set_speed_mm_s"],
                        "the blind horizon slows it on a surface it cannot predict far")


class PredictiveStepTests(unittest.TestCase):
    def test_the_dz_step_with_prediction_meets_the_static_criterion(self):
        s, out = run("step-dz-predictive")
        self.assertEqual(s["steps"], 4)
        self.assertLess(s["overshoot_pct"], 5.0)
        self.assertLess(s["secondary_overshoot_pct"], 1.0)
        self.assertGreater(predicted_share(out), 0.5, "the prediction ran")

    def check_angle_step(self, axis):
        s, out = run(f"step-{axis}-predictive")
        paper, _ = run(f"step-{axis}", f"step-{axis}-paper")
        self.assertEqual(s["steps"], 4)
        self.assertLess(s["overshoot_pct"], 5.0)
        self.assertLess(s["rise_time_s"], paper["rise_time_s"])
        # No secondary overshoot beyond the plate's own rocking once settled (summary.json
        # settled_rocking_pct): the noise floor of this axis, above the 1 % of the paper's test.
        self.assertLess(s["secondary_overshoot_pct"], s["settled_rocking_pct"])
        self.assertGreater(predicted_share(out), 0.5, "the prediction ran")

    def test_the_theta_x_step_with_prediction_overshoots_less_than_5_percent(self):
        self.check_angle_step("theta-x")

    def test_the_theta_y_step_with_prediction_overshoots_less_than_5_percent(self):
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
    unittest.main(argv=[sys.argv[0]], testRunner=failure_context.runner(WORK, verbosity=2))
