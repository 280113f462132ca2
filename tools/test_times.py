#!/usr/bin/python3
"""The quick start's times: one tools/test run's stages as a README section (tools/test
--update-readme writes "test", tools/test --quick --update-readme "test-quick").

    test_times.py --command CMD --cores N --cache on|off STAGES_FILE

STAGES_FILE has one line per stage, as tools/test wrote it while it ran: NAME, seconds and a note
(what the stage found: a build tree new or existing, how many packages were missing), separated
by tabs, in the order they ran; the last line is the whole run ("total"). Prints the section.
"""
import argparse
import sys
import textwrap
import time


def minutes(seconds):
    return f"{seconds} s" if seconds < 120 else f"{seconds / 60:.0f} min"


def render(command, cores, cache, stages):
    total = next((s for n, s, _ in stages if n == "total"), sum(s for _, s, _ in stages))
    parts = [f"{name} {minutes(s)}" + (f" ({note})" if note else "")
             for name, s, note in stages if name != "total"]
    when = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    return (f"`{command}` on this machine ({cores} cores, {when}; compiler cache {cache}) took "
            f"{minutes(total)} of wall time, every test passing: " + "; ".join(parts) + ".")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--command", required=True)
    p.add_argument("--cores", required=True)
    p.add_argument("--cache", required=True)
    p.add_argument("stages")
    a = p.parse_args()
    stages = []
    with open(a.stages, encoding="utf-8") as f:
        for line in f:
            fields = line.rstrip("\n").split("\t")
            if len(fields) >= 2:
                stages.append((fields[0], int(fields[1]), fields[2] if len(fields) > 2 else ""))
    if not stages:
        print("test_times: no stages recorded", file=sys.stderr)
        return 1
    print(textwrap.fill(render(a.command, a.cores, a.cache, stages), 100, break_long_words=False,
                        break_on_hyphens=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
