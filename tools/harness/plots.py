"""The paper-like graphs of a scenario run, drawn by gnuplot (gnuplot-nox) from the run's CSVs:
graph1-step.png (with a test signal), graph2-sensors.png, graph3-speed.png."""
import os
import shutil
import subprocess

from .errors import Failure
from .summary import AXIS_COLUMNS, setpoint_track

GNUPLOT_HEAD = """set terminal pngcairo size 1000,600 font ',10' noenhanced
set datafile separator ','
set key autotitle columnhead
set grid
"""


class Plotting:
    """One gnuplot drawing a run's graphs as their data becomes final, its script fed on stdin
    (and kept in plots.gp): graph2 and graph3 need only the cell's truth.csv, whole once the cell
    has exited, so they are drawn while the daemon is still stopping; graph1 (with a test signal)
    needs the daemon's run.csv and comes last."""

    def __init__(self, out):
        self.out = out
        self.script = GNUPLOT_HEAD + truth_graphs(out)
        self.proc = None
        gnuplot = shutil.which("gnuplot")
        if gnuplot is not None:
            self.proc = subprocess.Popen([gnuplot], stdin=subprocess.PIPE,
                                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                         text=True)
            try:
                self.proc.stdin.write(self.script)
                self.proc.stdin.flush()
            except BrokenPipeError:  # gnuplot gone already: finish() reports its exit and stderr
                pass

    def finish(self, run, truth, test_axis):
        """graph1 (with a test signal), then waits for gnuplot; writes plots.gp."""
        if self.proc is None:
            raise Failure("gnuplot not found: no plots were written (tools/install-deps installs "
                          "gnuplot-nox)")
        rest = step_graph(self.out, run, truth, test_axis) if test_axis else ""
        self.script += rest
        path = os.path.join(self.out, "plots.gp")
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.script)
        try:
            _, stderr = self.proc.communicate(rest)
        except BrokenPipeError:  # gnuplot stopped at an error in the lines before
            _, stderr = self.proc.communicate()
        if self.proc.returncode != 0:
            raise Failure(f"gnuplot failed on {path}:\n{stderr}")

    def abandon(self):
        """The run failed before its graphs: gnuplot goes."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.communicate()


def step_graph(out, run, truth, test_axis):
    """Writes step.csv; the gnuplot lines of graph1."""
    col, _, measured = AXIS_COLUMNS[test_axis]
    unit = "mm" if test_axis == "dz" else "deg"
    with open(os.path.join(out, "step.csv"), "w", encoding="utf-8") as f:
        f.write("t_s,setpoint,measured_by_contourd\n")
        for (t, sp), r in zip(setpoint_track(run, truth, test_axis), run):
            f.write(f"{t},{sp},{r[measured]}\n")
    return f"""set output '{out}/graph1-step.png'
set title 'Graph 1: step response of {test_axis} (0.1 Hz square-wave set point)'
set xlabel 'time (s)'; set ylabel '{test_axis} ({unit})'
plot '{out}/step.csv' using 1:2 with steps lw 2 title 'set point', \\
     '{out}/truth.csv' using 't_s':'{col}' with lines lw 2 title 'true (cell)', \\
     '{out}/step.csv' using 1:3 with points pt 7 ps 0.5 title 'measured (contourd)'
"""


def truth_graphs(out):
    """The gnuplot lines of graph2 and graph3 (truth.csv alone)."""
    return f"""set output '{out}/graph2-sensors.png'
set title 'Graph 2: sensor response along the contour (ground truth)'
set xlabel 'TCP x (mm)'; set ylabel 'dz (mm), theta (deg)'; set y2label 'surface z (mm)'
set y2tics
plot '{out}/truth.csv' using 'tcp_x_mm':'extension_mm' with lines lw 2 title 'dz', \\
     '' using 'tcp_x_mm':'theta_x_deg' with lines lw 2 title 'theta x', \\
     '' using 'tcp_x_mm':'theta_y_deg' with lines lw 2 title 'theta y', \\
     '' using 'tcp_x_mm':'surface_z_mm' axes x1y2 with lines dt 2 lc 'gray' title 'surface'
unset y2tics; unset y2label
set output '{out}/graph3-speed.png'
set title 'Graph 3: tool velocity along the surface and robot (flange) velocity'
set xlabel 'time (s)'; set ylabel 'speed (mm/s)'
plot '{out}/truth.csv' using 't_s':'tcp_speed_mm_s' with lines lw 2 title 'tool (along the surface)', \\
     '' using 't_s':'flange_speed_mm_s' with lines lw 2 title 'robot flange'
"""

