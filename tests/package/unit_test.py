#!/usr/bin/python3
"""package.unit: the installed systemd unit passes `systemd-analyze verify` without a single
diagnostic, and its `systemd-analyze security` exposure stays below THRESHOLD; both checks are
shown to fail on broken or weakened copies of the unit. Skipped (77) without systemd-analyze.

usage: unit_test.py CMAKE BUILD_DIR
"""
import os
import re
import sys

from pkgtest import check, fail, main, need_tool, run

# Measured 1.8 with systemd 252 (Debian 12). What is left exposed is what the daemon needs: the
# network (the robot, the operator's page), devices (no PrivateDevices), SCHED_FIFO and memory
# locking (CAP_SYS_NICE, CAP_IPC_LOCK, no RestrictRealtime), netlink for SDL's hot-plug, @resources
# for sched_setscheduler, and no IP allow list (the robot's address is the integrator's). 2.0
# leaves 0.2 for another systemd's scoring, and fails as soon as the service runs as root or
# loses its file system or kernel protections (the weakened copy below).
THRESHOLD = 2.0

cmake, build = sys.argv[1], sys.argv[2]


def verify(unit_path):
    """`systemd-analyze verify`: (ok, output). Any diagnostic counts: systemd only warns, and
    exits 0, on an unknown key or a value it cannot parse."""
    p = run([analyze, "verify", unit_path], check=False)
    return p.returncode == 0 and p.stdout.strip() == "", p.stdout


def exposure(unit_path):
    # Shown: what is exposed (the lines marked ✗) and the total.
    p = run([analyze, "security", "--offline=yes", unit_path], check=False,
            show=lambda line: not line.startswith("✓"))
    m = re.search(r"Overall exposure level for \S+: ([0-9.]+)", p.stdout)
    if not m:
        fail(f"no exposure level in the output of systemd-analyze security (exit {p.returncode})")
    return float(m.group(1))


def body(tmp):
    stage = f"{tmp}/stage"
    run([cmake, "--install", build, "--prefix", "/usr", "--component", "contourd"],
        env={"DESTDIR": stage})
    installed = f"{stage}/usr/lib/systemd/system/contourd.service"
    check(os.path.isfile(installed), "the unit is installed in the staging root")
    text = open(installed).read()
    # verify checks that the commands exist: point them at the staged binary (same file, only the
    # root differs); everything else is checked as installed.
    staged_bin = f"{stage}/usr/bin/contourd"
    check(os.access(staged_bin, os.X_OK), "the staged binary exists")
    check(text.count("/usr/bin/contourd") == 2, "ExecStartPre and ExecStart name /usr/bin/contourd")

    def copy(name, content):
        d = f"{tmp}/{name}"
        os.makedirs(d)
        path = f"{d}/contourd.service"  # verify and security take the unit's name from the file
        with open(path, "w") as f:
            f.write(content.replace("/usr/bin/contourd", staged_bin))
        return path

    ok, out = verify(copy("as-installed", text))
    check(ok, "systemd-analyze verify: no diagnostics on the installed unit")

    # The same verification must catch real unit errors.
    broken = {
        "unknown key": text.replace("ProtectProc=invisible", "ProtectProcess=invisible"),
        "bad value": text.replace("Type=notify", "Type=notifying"),
        "missing binary": text.replace("/usr/bin/contourd --config", "/usr/bin/contourdx --config"),
    }
    for i, (what, content) in enumerate(broken.items()):
        check(content != text, f"broken copy ({what}) differs from the unit")
        bad, _ = verify(copy(f"broken-{i}", content))
        check(not bad, f"systemd-analyze verify catches a broken copy ({what})")

    score = exposure(copy("security", text))
    print(f"exposure level of the installed unit: {score} (threshold {THRESHOLD})", flush=True)
    check(score < THRESHOLD, f"exposure {score} < {THRESHOLD}")

    # A weakened copy (as root, no file system / kernel protections) must go over the threshold.
    weak_keys = ("User=", "Group=", "ProtectSystem=", "ProtectHome=", "ProtectKernel", "NoNewPrivileges=")
    weak = "\n".join(l for l in text.splitlines() if not l.startswith(weak_keys)) + "\n"
    weak_score = exposure(copy("weakened", weak))
    check(weak_score >= THRESHOLD, f"a weakened copy scores {weak_score} >= {THRESHOLD}")


analyze = need_tool("systemd-analyze")
main(body)
