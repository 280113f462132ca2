"""contourd against the virtual cell (contour-cell) in real time: the cell is the robot
(status frames are the sync) and writes the potentiometers' sysfs tree."""
import os
import re
import signal
import subprocess

from harness import processes, scenario, yaml_text

from . import daemon_rig
from .daemon_rig import BenchError


def preset_timing(repo, preset):
    """(cycle s, sensor read delay s) of a cell preset, from src/cell/presets/<preset>.yaml."""
    path = os.path.join(repo, "src", "cell", "presets", f"{preset}.yaml")
    text = open(path).read()
    return (float(yaml_text.scalar(text, "robot.cycle_s", path)),
            float(yaml_text.scalar(text, "lockstep.sensor_read_s", path)))


def preset_interface(repo, preset):
    """robot.interface of a cell preset: socket or egm."""
    path = os.path.join(repo, "src", "cell", "presets", f"{preset}.yaml")
    return yaml_text.scalar(open(path).read(), "robot.interface", path)


def daemon_sources(preset, sets=()):
    """The daemon's configuration for the cell with this preset, as contourd's arguments: the
    shipped file with the cell's and the preset's overlays (as tools/run-scenario runs it), and
    `sets` ("KEY=VALUE") on top."""
    args = scenario.daemon_sources({"preset": preset})
    for s in sets:
        args += ["--set", s]
    return args


def describe_sources(repo, args):
    """The sources as one line for the report: "config/contourd.yaml + ... + --set k=v"."""
    words, out = list(args), []
    while words:
        flag, value = words.pop(0), words.pop(0)
        value = os.path.relpath(value, repo) if flag != "--set" else value
        out.append(value if flag != "--set" else f"--set {value}")
    return " + ".join(out)


def daemon_config(build_dir, preset, overrides):
    """The whole configuration for the cell with this preset and `overrides` (dotted key ->
    value) on top, as the daemon merges it (contourd --print-config): one file to run with."""
    sources = daemon_sources(preset, [f"{k}={v}" for k, v in overrides.items()])
    return "\n".join(scenario.effective_config(os.path.join(build_dir, "bin", "contourd"),
                                                sources))


def still_scenario(repo, overrides):
    """The static test's scenario (TCP still on a flat surface, stick never enabled) without its
    test signal: the cycle runs the whole control law without tangential motion, for as long as
    needed."""
    path = os.path.join(repo, "tools", "scenarios", "step-dz.yaml")
    text = yaml_text.without_block(open(path).read(), "daemon_set")
    return yaml_text.override(text, overrides, path)


def _wait_for_port(log_path, cell, timeout_s):
    port = processes.cell_port(log_path, cell, timeout_s, poll_s=0.05)
    if port is not None:
        return port
    if cell.poll() is not None:
        raise BenchError(f"contour-cell exited with {cell.returncode}: "
                         f"{open(log_path).read().strip()}")
    cell.kill()
    raise BenchError(f"contour-cell did not report its port within {timeout_s} s")


def run(log, part, repo, build_dir, cell_bin, workdir, *, preset, cycles, name, daemon_args=(),
        note=""):
    os.makedirs(workdir, exist_ok=True)
    period_s, delay_s = preset_timing(repo, preset)
    sysfs = os.path.join(workdir, "sysfs")
    cfg_path = os.path.join(workdir, "contourd.yaml")
    scenario_path = os.path.join(workdir, "scenario.yaml")
    cell_log = os.path.join(workdir, "contour-cell.log")
    duration_s = round(cycles * period_s * 3 + 30)
    # EGM: the cell's UdpUc device streams to this port; the cell ends 5 s after contourd's last
    # answer (the socket preset's cell ends when its client closes the connection).
    egm = preset_interface(repo, preset) == "egm"
    egm_port = processes.free_udp_port()

    def config_for(port, csv_path):
        overrides = {
            "cycle.overrun_fault_streak": 100000, "motion.mode": "shared",
            "sensors.sysfs_root": sysfs, "robot.port": port, "telemetry.csv_path": csv_path,
            "telemetry.queue_capacity": 16384, "realtime.sched_fifo": "true",
            "realtime.priority": 80, "realtime.lock_memory": "true"}
        if egm:
            overrides["robot.egm.port"] = egm_port
        return daemon_config(build_dir, preset, overrides)

    with open(cfg_path, "w") as f:  # the scenario names it; the port is known once the cell runs
        f.write(config_for(11020, os.path.join(workdir, "telemetry.csv")))
    with open(scenario_path, "w") as f:
        f.write(still_scenario(repo, {"preset": preset, "duration_s": duration_s}))
    argv = processes.cell_argv(cell_bin, scenario_path, sysfs_dir=sysfs,
                               truth_path=os.path.join(workdir, "truth.csv"), clock="realtime",
                               options=["--preset", preset, "--preset-dir",
                                        os.path.join(repo, "src", "cell", "presets"), "--quiet",
                                        "--accept-timeout-s", "5" if egm else "30",
                                        "--egm-port", str(egm_port)])
    cell = processes.start(argv, cell_log, popen=lambda argv, **kwargs: log.popen(
        part, argv, note=f"{note}: the virtual cell".strip(": "), **kwargs))
    try:
        port = _wait_for_port(cell_log, cell, 60)
        result = daemon_rig.run(log, part, build_dir, workdir, name=name, period_s=period_s,
                                sync_delay_s=delay_s, cycles=cycles, config_for=config_for,
                                robot=None, external_port=port, daemon_args=daemon_args,
                                note=note)
        try:
            cell.wait(timeout=30)  # it ends once its client is gone (EGM: silent for 5 s)
        except subprocess.TimeoutExpired:
            cell.send_signal(signal.SIGTERM)
            cell.wait(timeout=10)
    finally:
        if cell.poll() is None:
            cell.kill()
            cell.wait()
    text = open(cell_log).read()
    result["cell_exit"] = cell.returncode
    m = re.search(r"(\d+) watchdog trips", text)
    result["cell_watchdog_trips"] = int(m.group(1)) if m else None
    m = re.search(r"(\d+) late steps", text)
    result["cell_late_steps"] = int(m.group(1)) if m else None
    result["cell_summary_line"] = next((l for l in text.splitlines() if " cycles, " in l), "")
    result["daemon_config_base"] = describe_sources(repo, daemon_sources(preset))
    return result
