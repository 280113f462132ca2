"""Part 5: the virtual cell's speed sweep over the paper's test object, through
tools/run-scenario (`tools/run-scenario SCENARIO.yaml --out DIR` writing DIR/summary.json), and
the wall time of a 30 s lockstep scenario."""
import math
import os
import re
import time

from harness import results, scenario, yaml_text

from . import cell_rig

PRESETS = ("paper", "fast", "egm")
# What the sweep runs: (name in the report, the cell's preset, the daemon keys set on top of the
# preset's configuration). The predictive mode beside the paper's law, on each interface and
# timing: the report pairs "X" with "X, prediction".
PREDICTION = ("control.prediction.enabled=true",)
SWEEPS = (("paper", "paper", ()), ("fast", "fast", ()), ("egm", "egm", ()),
          ("paper, prediction", "paper", PREDICTION), ("fast, prediction", "fast", PREDICTION),
          ("egm, prediction", "egm", PREDICTION))
WALL_TIME_SCENARIO_S = 30
# Scenario time allowed per traverse, in multiples of length / set speed: the motion priority
# can hold the mean speed at a third of the set speed or less.
TIME_ALLOWANCE = 4
def kept_through(rows):
    """The highest set speed up to which every speed run was kept (0 if the lowest was not): the
    highest kept alone can sit above a speed that was lost."""
    through = 0
    for r in sorted(rows, key=lambda r: r["speed_mm_s"]):
        if r["result"] == "not configurable":
            continue
        if r["result"] != "kept":
            break
        through = r["speed_mm_s"]
    return through


CRITERION = ("summary.json contact_fraction == 1 and within_range_fraction == 1 (over every "
             "physics step), completed (the plate reached the far end of the object), and no "
             "fault latched")


def speeds(quick):
    return [100, 200] if quick else list(range(25, 401, 25))


def _run_scenario(log, repo, build_dir, scenario_path, out_dir, timeout_s, sets=()):
    argv = scenario.command(scenario_path, out_dir, build_dir, "lockstep")
    for setting in sets:
        argv += ["--set", setting]
    started = time.monotonic()
    r = log.run("speed_sweep", argv, timeout=timeout_s)
    wall_s = time.monotonic() - started
    summary_path = os.path.join(out_dir, results.SUMMARY_JSON)
    summary = results.read_summary(summary_path) if os.path.exists(summary_path) else None
    return r, wall_s, summary


def _speed_sets(speed):
    """The daemon keys of one speed of the sweep: the programmed speed, and the stick's full
    deflection as fast (tools/run-scenario sets both from the scenario as well)."""
    return (f"motion.v_max_mm_s={speed:g}", f"motion.programmed.speed_mm_s={speed:g}")


def _dynamic_scenario(repo, preset, speed):
    """The paper's object (tools/scenarios/dynamic-75-programmed.yaml) at this speed and preset,
    with time enough to traverse it."""
    path = os.path.join(repo, "tools", "scenarios", "dynamic-75-programmed.yaml")
    text = open(path).read()
    length_mm = float(yaml_text.scalar(text, "surface.length_mm", path))
    duration_s = max(float(yaml_text.scalar(text, "duration_s", path)),
                     math.ceil(TIME_ALLOWANCE * length_mm / speed))
    return yaml_text.override(text, {"preset": preset, "speed_mm_s": speed,
                                     "duration_s": duration_s}, path)


def _prepare(log, build_dir, workdir, repo, name, preset, sets, speed):
    """Writes the run's scenario; returns (its path, the daemon's objection to the speed or
    None). The cell's scenario loader takes no speed beyond the hard cap: the daemon's own
    check says why, as an engineer setting that speed would hear it."""
    d = os.path.join(workdir, f"{name.replace(', ', '-')}-{speed}")
    os.makedirs(d, exist_ok=True)
    path = os.path.join(d, "scenario.yaml")
    args = cell_rig.daemon_sources(preset, tuple(sets) + _speed_sets(speed))
    check = log.run("speed_sweep", [os.path.join(build_dir, "bin", "contourd")] +
                    ["--check-config" if a == "--config" else a for a in args])
    objection = check.stderr.strip().splitlines()[0] if check.returncode != 0 else None
    if objection is None:
        with open(path, "w") as f:
            f.write(_dynamic_scenario(repo, preset, speed))
    return path, objection


def _one_speed(log, repo, build_dir, workdir, preset, speed, scenario, sets=()):
    d = os.path.dirname(scenario)
    row = {"speed_mm_s": speed}
    r, wall_s, summary = _run_scenario(log, repo, build_dir, scenario, os.path.join(d, "out"),
                                       900, sets)
    if summary is None:
        row.update(result="failed", reason=f"run-scenario exit {r.returncode}, no summary.json: "
                   f"{(r.stderr or r.stdout).strip()[-300:]}")
        return row
    if summary["contact_fraction"] != 1.0 or summary["within_range_fraction"] != 1.0:
        result = "lost"
    elif not summary.get("completed"):
        result = "not traversed"
    elif summary.get("faults", 0) != 0:
        result = "faulted"
    else:
        result = "kept"
    row.update(result=result, wall_s=round(wall_s, 2),
               **{k: summary[k] for k in ("contact_fraction", "within_range_fraction",
                                          "mean_speed_mm_s", "distance_mm", "faults", "overruns",
                                          "cycles", "completed", "end", "command_lag_ms")
                  if k in summary})
    return row


def _wall_time(log, repo, build_dir, workdir, preset):
    d = os.path.join(workdir, f"wall-{preset}")
    os.makedirs(d, exist_ok=True)
    scenario = os.path.join(d, "scenario.yaml")
    with open(scenario, "w") as f:
        f.write(cell_rig.still_scenario(repo, {"preset": preset,
                                               "duration_s": WALL_TIME_SCENARIO_S}))
    r, wall_s, summary = _run_scenario(log, repo, build_dir, scenario, os.path.join(d, "out"),
                                       900)
    if summary is None:
        return {"preset": preset, "status": "failed",
                "reason": f"run-scenario exit {r.returncode}: {(r.stderr or r.stdout)[-300:]}"}
    simulated = float(summary.get("duration_s", WALL_TIME_SCENARIO_S))
    return {"preset": preset, "status": "ok", "simulated_s": simulated,
            "wall_s": round(wall_s, 2), "faster_than_real_time": round(simulated / wall_s, 2),
            "end": summary.get("end", ""),
            "split": time_split(os.path.join(d, "out"), wall_s)}


CELL_TIME = re.compile(r"contour-cell: time: CPU ([\d.]+) s user, ([\d.]+) s system .*MuJoCo "
                       r"step ([\d.]+) s wall in (\d+) steps")
DAEMON_TIME = re.compile(r"CPU time: ([\d.]+) s user, ([\d.]+) s system")


def time_split(out_dir, wall_s):
    """Where a run's wall time went, from the lines contour-cell and contourd print at their end
    (cell.log, contourd.log in the run's directory); {} when they are not there."""
    def find(name, pattern):
        path = os.path.join(out_dir, name)
        if not os.path.exists(path):
            return None
        m = pattern.search(open(path, errors="replace").read())
        return m.groups() if m else None
    cell, daemon = find("cell.log", CELL_TIME), find("contourd.log", DAEMON_TIME)
    if cell is None or daemon is None:
        return {}
    cell_cpu = float(cell[0]) + float(cell[1])
    daemon_cpu = float(daemon[0]) + float(daemon[1])
    return {"wall": f"{wall_s:.2f} s",
            "cell CPU": f"{cell_cpu:.2f} s, of which MuJoCo's mj_step {float(cell[2]):.2f} s "
                        f"({cell[3]} steps)",
            "daemon CPU": f"{daemon_cpu:.2f} s",
            "the rest (start-up, stop, plots, hand-overs)":
                f"{max(0.0, wall_s - cell_cpu - daemon_cpu):.2f} s"}


def measure(log, repo, build_dir, workdir, quick):
    runner = os.path.join(repo, "tools", "run-scenario")
    missing = [p for p in (runner, os.path.join(build_dir, "bin", "contour-cell"))
               if not os.access(p, os.X_OK)]
    if missing:
        return {"status": "not_run",
                "reason": "the virtual cell is not there yet: missing " + ", ".join(missing),
                "planned": {"speeds_mm_s": speeds(quick), "presets": [n for n, _, _ in SWEEPS],
                            "criterion": CRITERION}}
    presets = {}
    for name, preset, sets in SWEEPS:
        rows, failures = [], 0
        for speed in speeds(quick):
            scenario, objection = _prepare(log, build_dir, workdir, repo, name, preset, sets,
                                           speed)
            if objection:
                rows.append({"speed_mm_s": speed, "result": "not configurable",
                             "reason": objection})
            elif failures >= 2:
                rows.append({"speed_mm_s": speed, "result": "not run",
                             "reason": "the two speeds below were not kept"})
            else:
                row = _one_speed(log, repo, build_dir, workdir, preset, speed, scenario, sets)
                failures = failures + 1 if row["result"] != "kept" else 0
                rows.append(row)
        kept = [r["speed_mm_s"] for r in rows if r["result"] == "kept"]
        presets[name] = {"highest_kept_mm_s": max(kept) if kept else 0,
                         "kept_through_mm_s": kept_through(rows), "speeds": rows,
                         "preset": preset,
                         "daemon_config_base": cell_rig.describe_sources(
                             repo, cell_rig.daemon_sources(preset, sets))}
    wall = [_wall_time(log, repo, build_dir, workdir, p) for p in PRESETS[: 1 if quick else 2]]
    out = {"status": "ok", "criterion": CRITERION, "presets": presets, "wall_time": wall}
    # A run that could not be judged (run-scenario itself failed) fails the part; a run that
    # lost contact is a result.
    broken = [f"{p} {r['speed_mm_s']} mm/s: {r['reason']}" for p, s in presets.items()
              for r in s["speeds"] if r["result"] == "failed"]
    broken += [f"wall time {w['preset']}: {w['reason']}" for w in wall if w["status"] != "ok"]
    if broken:
        out.update(status="failed", reason="; ".join(broken))
    return out
