#!/usr/bin/env python3
"""tools/run-scenario end to end: the cell and contourd from this build tree run a short lockstep
scenario; every output file is written, summary.json holds the keys src/cell/README.md lists
("Summary") with values that fit the scenario, and the plots are PNG files. The same run planned to reach the far end
(it cannot: the tool stands still) writes everything, says `completed: false` and why, and exits
3. The engineer's --config overlay and --set key reach the daemon on top of the scenario's
configuration, and the merged contourd.yaml names where each came from; a key the daemon refuses
fails the run with exit 2 and the daemon's message. A RAPID module with a syntax error makes
contour-cell exit 2 with the error's file:line:column, and run-scenario print it and fail.

    run_scenario_test.py SOURCE_DIR CONTOUR_CELL CONTOURD
"""
import os
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from harness import failure_context, results, scenario as scenarios  # noqa: E402

source, cell, daemon = sys.argv[1:4]
env = dict(os.environ, CONTOUR_CELL=cell, CONTOURD=daemon)
failures = []
runs = {"out": None}  # the run whose logs a failed check shows


def check(ok, what):
    if not ok:
        failures.append(what + "\n" + failure_context.context(runs["out"], 0))


with tempfile.TemporaryDirectory() as out, tempfile.TemporaryDirectory() as work:
    runs["out"] = out
    scenario = os.path.join(source, "tests/cell/data/runner-smoke.yaml")
    gains = os.path.join(work, "gains.yaml")
    with open(gains, "w", encoding="utf-8") as f:
        f.write("control:\n  theta_x:\n    P: 0.07\n")
    # command() runs the script on the interpreter running this test (CMake's python3).
    r = subprocess.run(scenarios.command(scenario, out) +
                       ["--config", gains, "--set", "control.dz.P=0.05"], env=env,
                       capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"exit status {r.returncode}: {r.stderr}")
    for name in ("run.csv", "truth.csv", "summary.json", "contourd.yaml", "graph2-sensors.png",
                 "graph3-speed.png"):
        check(os.path.isfile(os.path.join(out, name)), f"{name} missing")
    for name in ("graph2-sensors.png", "graph3-speed.png"):
        path = os.path.join(out, name)
        if os.path.isfile(path):
            with open(path, "rb") as f:
                check(f.read(8) == b"\x89PNG\r\n\x1a\n", f"{name} is not a PNG")
    if os.path.isfile(os.path.join(out, results.SUMMARY_JSON)):
        s = results.read_summary(os.path.join(out, results.SUMMARY_JSON))
        for key in ("cycles", "duration_s", "set_speed_mm_s", "mean_speed_mm_s", "distance_mm",
                    "contact_fraction", "within_range_fraction", "rms_dz_mm", "max_abs_dz_mm",
                    "rms_theta_x_deg", "rms_theta_y_deg", "max_abs_theta_x_deg",
                    "max_abs_theta_y_deg", "overruns", "faults", "completed", "end",
                    "planned_end", "physics_steps", "flat_fraction", "rms_plate_angle_deg",
                    "max_plate_angle_deg"):
            check(key in s, f"summary.json lacks {key}")
        check(s.get("clock") == "lockstep", f"clock {s.get('clock')}")
        check(s.get("end") == "duration", f"end {s.get('end')}")
        check(s.get("planned_end") == "duration", f"planned end {s.get('planned_end')}")
        check(s.get("completed") is True, f"completed {s.get('completed')}")
        # Every 1 ms physics step of the 3 s is judged, not only the ~18 sampled ones.
        check(2990 <= s.get("physics_steps", 0) <= 3010, f"physics steps {s.get('physics_steps')}")
        check(s.get("flat_fraction") == 1.0, f"flat on a flat surface {s.get('flat_fraction')}")
        check(abs(s.get("duration_s", 0) - 3.0) < 0.01, f"duration {s.get('duration_s')}")
        check(s.get("set_speed_mm_s") == 0, "set speed")
        check(s.get("cycles", 0) >= 15, f"cycles {s.get('cycles')}")  # about 3 s / 0.17 s
        check(s.get("distance_mm", 99) < 1.0, f"distance {s.get('distance_mm')}")
        check(s.get("contact_fraction") == 1.0, f"contact {s.get('contact_fraction')}")
        check("overshoot_pct" not in s, "step figures without a test signal")
    with open(os.path.join(out, "contourd.yaml")) as f:
        config = f.read()
    check("sysfs_root: " + os.path.join(out, "sysfs") in config, "sysfs_root not set")
    check("mode: shared" in config, "mode not set")
    lines = config.splitlines()
    check(any(line.strip().startswith("P: 0.07") and gains + ":3" in line for line in lines),
          "the --config overlay's theta_x.P is not in the merged configuration with its origin")
    check(any(line.strip().startswith("P: 0.05") and "--set control.dz.P=0.05" in line
              for line in lines),
          "the --set key is not in the merged configuration with its origin")
    check(any(line.strip().startswith("enabled: true") and
              "--set control.prediction.enabled=true" in line for line in lines),
          "the scenario's daemon_set is not in the merged configuration")

# A key the daemon refuses: exit 2, the daemon's own message naming the setting.
with tempfile.TemporaryDirectory() as out:
    runs["out"] = out
    r = subprocess.run(scenarios.command(os.path.join(source, "tests/cell/data/runner-smoke.yaml"),
                                         out) + ["--set", "control.dz.P=-1"],
                       env=env, capture_output=True, text=True, timeout=120)
    check(r.returncode == 2, f"run-scenario with a refused key: exit {r.returncode}: {r.stderr}")
    check("--set control.dz.P=-1: control.dz.P: -1 is out of range" in r.stderr,
          f"run-scenario does not print the daemon's message: {r.stderr!r}")

# The same run, planned to reach the far end of the surface: it ends with its duration instead.
with tempfile.TemporaryDirectory() as out:
    runs["out"] = out
    with open(os.path.join(source, "tests/cell/data/runner-smoke.yaml"), encoding="utf-8") as f:
        text = f.read()
    planned = os.path.join(out, "far-end.yaml")
    with open(planned, "w", encoding="utf-8") as f:
        f.write(text + "planned_end: far_end\n")
    r = subprocess.run(scenarios.command(planned, os.path.join(out, "run")),
                       env=env, capture_output=True, text=True, timeout=120)
    check(r.returncode == 3, f"run-scenario on a run cut short: exit {r.returncode}: {r.stderr}")
    check("did not complete" in r.stderr and "duration" in r.stderr,
          f"run-scenario does not say the run did not complete: {r.stderr!r}")
    path = os.path.join(out, "run", results.SUMMARY_JSON)
    check(os.path.isfile(path), "no summary.json for a run cut short")
    if os.path.isfile(path):
        s = results.read_summary(path)
        check(s.get("completed") is False and s.get("end") == "duration" and
              s.get("planned_end") == "far_end", f"summary of a run cut short: {s}")

# A copy of the robot's module with one syntax error in it.
with tempfile.TemporaryDirectory() as out:
    runs["out"] = out
    with open(os.path.join(source, "rapid/ContourServer.mod"), encoding="utf-8") as f:
        module = f.read()
    good, bad = "    IF NOT DecodeCommand() THEN", "    IF NOT DecodeCommand( THEN"
    check(module.count(good) == 1, "the module's line to break is not there once")
    broken = os.path.join(out, "Broken.mod")
    with open(broken, "w", encoding="utf-8") as f:
        f.write(module.replace(good, bad))
    line = module[:module.index(good)].count("\n") + 1
    where = f"{broken}:{line}:"
    scenario = os.path.join(source, "tests/cell/data/runner-smoke.yaml")
    r = subprocess.run([cell, "--scenario", scenario, "--robot-program", broken,
                        "--sysfs-dir", os.path.join(out, "sysfs"), "--port", "0",
                        "--truth", os.path.join(out, "truth.csv")],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 2, f"contour-cell with a broken module: exit {r.returncode}")
    check(where in r.stderr, f"contour-cell does not say {where}...: {r.stderr!r}")
    r = subprocess.run(scenarios.command(scenario, os.path.join(out, "run"),
                                         robot_program=broken),
                       env=env, capture_output=True, text=True, timeout=120)
    check(r.returncode == 2, f"run-scenario with a broken module: exit {r.returncode}")
    check(where in r.stderr, f"run-scenario does not print {where}...: {r.stderr!r}")
    check(not os.path.exists(os.path.join(out, "run", results.SUMMARY_JSON)),
          "run-scenario wrote a summary for a run that did not happen")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
