#!/usr/bin/python3
"""Prints the table of a set of scenario runs from their summary.json files (tools/demo), as
text for the terminal or, with --markdown, as the README's table.

    summary_table.py [--markdown] OUT_DIR SCENARIO[=LABEL]...
"""
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # tools/, for harness

from harness import results  # noqa: E402

# (heading, summary.json key, format); the text table has them all, the README the marked ones.
COLUMNS = [
    ("cycles", "cycles", "{}", True),
    ("set mm/s", "set_speed_mm_s", "{:.0f}", True),
    ("mean mm/s", "mean_speed_mm_s", "{:.1f}", True),
    ("lag ms", "command_lag_ms", "{}", True),
    ("own lag ms", "daemon_lag_ms", "{}", True),
    ("end", "end", "{}", True),
    ("contact", "contact_fraction", "{:.3f}", True),
    ("in range", "within_range_fraction", "{:.3f}", True),
    ("flat", "flat_fraction", "{:.3f}", True),
    ("rms plate °", "rms_plate_angle_deg", "{:.2f}", True),
    ("max plate °", "max_plate_angle_deg", "{:.2f}", True),
    ("rms tool °", "rms_tool_angle_deg", "{:.2f}", True),
    ("max tool °", "max_tool_angle_deg", "{:.2f}", True),
    ("rms dz mm", "rms_dz_mm", "{:.2f}", False),
    ("max dz mm", "max_abs_dz_mm", "{:.2f}", True),
    ("max θx °", "max_abs_theta_x_deg", "{:.2f}", False),
    ("max θy °", "max_abs_theta_y_deg", "{:.2f}", True),
    ("overshoot %", "overshoot_pct", "{:.1f}", True),
    ("2nd os %", "secondary_overshoot_pct", "{:.1f}", True),
    ("rise s", "rise_time_s", "{:.2f}", True),
    ("rocking %", "settled_rocking_pct", "{:.1f}", True),
    ("faults", "faults", "{}", False),
]


def cell(summary, key, fmt, blank="-"):
    value = summary.get(key)
    if value is None:
        return blank
    return fmt.format(value)


def rows_of(out, names, markdown):
    columns = [c for c in COLUMNS if c[3] or not markdown]
    rows, plots = [["scenario"] + [c[0] for c in columns]], []
    for entry in names:
        name, _, label = entry.partition("=")
        path = os.path.join(out, name, results.SUMMARY_JSON)
        try:
            summary = results.read_summary(path)
        except (OSError, ValueError) as e:
            rows.append([label or name, "no summary: " + str(e)])
            continue
        blank = "" if markdown else "-"
        rows.append([label or name] + [cell(summary, key, fmt, blank) for _, key, fmt, _ in columns])
        for png in sorted(os.listdir(os.path.join(out, name))):
            if png.endswith(".png"):
                plots.append(os.path.join(out, name, png))
    return rows, plots


def main():
    args = sys.argv[1:]
    markdown = bool(args) and args[0] == "--markdown"
    if markdown:
        args = args[1:]
    out, names = args[0], args[1:]
    rows, plots = rows_of(out, names, markdown)
    if markdown:
        print("| " + " | ".join(rows[0]) + " |")
        print("|" + "---|" * len(rows[0]))
        for r in rows[1:]:
            print("| " + " | ".join(r) + " |")
        return
    widths = [max(len(r[i]) for r in rows if i < len(r)) for i in range(len(rows[0]))]
    for r in rows:
        print("  ".join(v.rjust(widths[i]) if i else v.ljust(widths[i]) for i, v in enumerate(r)))
    print()
    print("plots:")
    for p in plots:
        print("  " + os.path.relpath(p))


if __name__ == "__main__":
    main()
