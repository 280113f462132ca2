#!/usr/bin/python3
"""The predictive mode never worse than the paper's law, on surfaces made for it (the shipped
configuration, no per-surface setting): a bump rising out of a flat lead-in, a random smooth
surface, a 3 mm step down and an object of mixed features (tools/scenarios/*-75-predictive.yaml;
their headers give the shapes), each at a set 75 and 100 mm/s, in lockstep on the paper's timing,
seeds 1-5 of the cell's move-time variation, beside the same run with the paper's law
(control.prediction.enabled false):

- every run the paper's law keeps (the far end reached with the plate in contact and in range at
  every physics step, no fault latched), the predictive mode keeps too;
- over the five seeds its mean speed is at least the paper's law's, on each surface but the mixed
  one: there it is slower (the sharpest turn it has seen slows it on the flat stretches after it;
  src/control/README.md): an expected failure, which turns into a failure the day it passes;
- and the paper's object with the egm preset at the 250 mm/s cap: kept, a mean of at least
  0.95 x the set speed, and the lag it measured from the robot's poses the truth's (within 5 %,
  at least 15 ms), on every seed.

    predictive_surfaces_test.py SOURCE_DIR BUILD_DIR [TEST_NAME...]
"""
import os
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from harness import results, scenario as scenarios  # noqa: E402
from traverse_checks import SEEDS, scenario_path  # noqa: E402

SOURCE, BUILD = sys.argv[1], sys.argv[2]
WORK = tempfile.mkdtemp(prefix="contourd-surfaces-")
SPEEDS_MM_S = (75, 100)


_runs = {}


def run(name, speed, seed, predictive):
    """One lockstep run of tools/scenarios/NAME.yaml at `speed` and `seed`, with the predictive
    mode or the paper's law: its summary (each run once)."""
    tag = f"{name}-{speed}-seed{seed}-{'predictive' if predictive else 'paper'}"
    if tag not in _runs:
        _runs[tag] = _run(name, speed, seed, predictive, tag)
    return _runs[tag]


def _run(name, speed, seed, predictive, tag):
    path = scenarios.with_values(scenario_path(name, None, WORK),
                                 {"seed": seed, "speed_mm_s": speed}, os.path.join(WORK, tag + "-in"))
    out = os.path.join(WORK, tag)
    command = scenarios.command(path, out, BUILD, "lockstep")
    command += ["--set", f"control.prediction.enabled={'true' if predictive else 'false'}"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if result.returncode not in (0, 3):  # 3: written, but ended before its planned end
        raise AssertionError(f"run-scenario {tag} failed ({result.returncode}):\n"
                             f"{result.stdout}\n{result.stderr}")
    return results.read_summary(os.path.join(out, results.SUMMARY_JSON))


def kept(s):
    """The issue's "kept": the far end, in contact and in range at every physics step, no fault
    (the plate's flatness is not asked: on a step's edge it is off the normal for either law)."""
    return (s["completed"] and s["end"] == "far_end" and s["contact_fraction"] == 1.0
            and s["within_range_fraction"] == 1.0 and s["faults"] == 0)


def describe(s):
    return (f"end {s['end']}, contact {s['contact_fraction']}, range {s['within_range_fraction']}, "
            f"faults {s['faults']}, mean {s['mean_speed_mm_s']} mm/s")


class NeverWorseThanThePapersLaw(unittest.TestCase):
    def compare(self, name, check_speed=True):
        means = {}
        for speed in SPEEDS_MM_S:
            paper_sum = predictive_sum = 0.0
            for seed in SEEDS:
                paper = run(name, speed, seed, False)
                predictive = run(name, speed, seed, True)
                with self.subTest(surface=name, speed_mm_s=speed, seed=seed):
                    if kept(paper):
                        self.assertTrue(kept(predictive),
                                        f"the paper's law keeps it ({describe(paper)}), the "
                                        f"predictive mode does not ({describe(predictive)})")
                paper_sum += paper["mean_speed_mm_s"]
                predictive_sum += predictive["mean_speed_mm_s"]
            means[speed] = (paper_sum / len(SEEDS), predictive_sum / len(SEEDS))
        if check_speed:
            for speed, (paper_mean, predictive_mean) in means.items():
                self.assertGreaterEqual(predictive_mean, paper_mean,
                                        f"{name} at {speed} mm/s: mean over the seeds")
        return means

    def test_a_bump_after_a_flat_lead_in(self):
        self.compare("bump-after-flat-75-predictive")

    def test_a_random_smooth_surface(self):
        self.compare("random-smooth-75-predictive")

    def test_a_3_mm_step_down(self):
        self.compare("step-down-3mm-75-predictive")

    def test_mixed_features_are_kept(self):
        self.compare("mixed-features-75-predictive", check_speed=False)

    @unittest.expectedFailure
    def test_mixed_features_at_least_the_papers_speed(self):
        # Slower than the paper's law today: an unexpected success fails the suite, so that this
        # becomes a plain check.
        means = {}
        for speed in SPEEDS_MM_S:
            paper = [run("mixed-features-75-predictive", speed, seed, False)["mean_speed_mm_s"]
                     for seed in SEEDS]
            predictive = [run("mixed-features-75-predictive", speed, seed, True)["mean_speed_mm_s"]
                          for seed in SEEDS]
            means[speed] = (sum(paper) / len(paper), sum(predictive) / len(predictive))
        for speed, (paper_mean, predictive_mean) in means.items():
            self.assertGreaterEqual(predictive_mean, paper_mean, f"at {speed} mm/s")


class PredictionOnEgm(unittest.TestCase):
    def test_the_papers_object_at_250_mm_s_holds_95_percent_of_it(self):
        for seed in SEEDS:
            with self.subTest(seed=seed):
                s = run("dynamic-250-egm-predictive", 250, seed, True)
                self.assertTrue(kept(s), describe(s))
                self.assertGreaterEqual(s["mean_speed_mm_s"], 0.95 * 250)
                # Its lag measured from the measured poses, against the truth's: within 5 %,
                # at least 15 ms.
                self.assertIsNotNone(s["daemon_lag_ms"], "the lag was measured")
                self.assertLessEqual(abs(s["daemon_lag_ms"] - s["command_lag_ms"]),
                                     max(15.0, 0.05 * s["command_lag_ms"]))


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
