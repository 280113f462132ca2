#!/usr/bin/python3
"""Soak: 20,000 cycles of 20 ms (the fast preset: the RAPID socket module at its
shortest move time) in lockstep against the virtual cell, which runs rapid/ContourServer.mod, while a seeded
fault injector between contourd and the cell garbles, duplicates, flags, delays and cuts the
traffic and deletes sensor files; an "operator" clears latched faults with SIGUSR1. Asserts:

- contourd never crashed: it stops on SIGTERM with exit 0;
- every cycle has its telemetry row (rows == cycles the daemon reports, cycle index contiguous,
  nothing dropped);
- the robot was never commanded while a fault was latched: no row with a fault has MOTION, and
  every frame the robot received carries exactly the MOTION flag of its row;
- faults did happen (several kinds, many episodes) and motion resumed after resets.

    soak_test.py SOURCE_DIR BUILD_DIR [CYCLES]
"""
import json
import os
import random
import select
import signal
import socket
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from harness import failure_context, processes, protocol, results  # noqa: E402
from harness import scenario as scenarios  # noqa: E402

SOURCE, BUILD = sys.argv[1], sys.argv[2]
CYCLES = int(sys.argv[3]) if len(sys.argv) > 3 else 20000
SEED = 20261214
# The frame layout, from rapid/PROTOCOL.md.
FRAME = protocol.FRAME_SIZE
COMMAND, STATUS, PATH = protocol.COMMAND, protocol.STATUS, protocol.PATH


class Injector:
    """A TCP proxy between contourd (downstream) and the cell (upstream), frame by frame.

    The cell keeps one connection (its program ends when its client goes); contourd may
    reconnect, so commands are renumbered upstream and status seqs mapped back."""

    def __init__(self, cell_port, sysfs_dir, rng):
        self.rng = rng
        self.sysfs = os.path.join(sysfs_dir, "iio:device0")
        self.listener = socket.socket()
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(1)
        self.port = self.listener.getsockname()[1]
        self.up = socket.create_connection(("127.0.0.1", cell_port))
        self.up.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.down = None
        self.connection = 0
        self.up_buf = b""
        self.down_buf = b""
        self.up_seq = 0
        self.seq_map = {}          # upstream seq -> (connection, downstream seq)
        self.received = []         # (connection, downstream seq, flags) of every command
        self.statuses = 0
        self.held = []             # status frames waiting for a (re)connected contourd
        self.delay_until = 0.0
        self.injected = {}

    def count(self, kind):
        self.injected[kind] = self.injected.get(kind, 0) + 1

    def accept(self):
        self.down, _ = self.listener.accept()
        self.down.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.connection += 1
        self.down_buf = b""

    def drop_down(self):
        if self.down is not None:
            self.down.close()
        self.down = None

    def to_down(self, frame):
        try:
            self.down.sendall(frame)
        except OSError:
            self.drop_down()

    def status_down(self, frame):
        """Translate the status seq and forward, maybe with a fault instead. A path frame (its
        seq at the status frame's offset) is translated and forwarded as it is."""
        if PATH.read(frame, "magic") == PATH.magic:
            self.to_down(self.translate_only(frame))
            return
        seq = STATUS.read(frame, "seq")
        conn, down_seq = self.seq_map.get(seq, (None, 0))
        frame = bytearray(frame)
        STATUS.write(frame, "seq", down_seq if conn == self.connection else 0)
        self.statuses += 1
        r = self.rng.random()
        if self.statuses < 300 or r >= 0.012:  # a quiet start, then ~1 fault per 80 cycles
            self.to_down(bytes(frame))
            return
        kind = self.rng.choice(["burst", "rejected", "watchdog", "garbage", "cut", "stall",
                                "sensor"])
        self.count(kind)
        if kind == "burst":
            self.to_down(bytes(frame))
            self.to_down(bytes(frame))
        elif kind in ("rejected", "watchdog"):
            flags = STATUS.read(frame, "flags")
            flags |= STATUS.flags["REJECTED" if kind == "rejected" else "WATCHDOG"]
            STATUS.write(frame, "flags", flags)
            self.to_down(bytes(frame))
        elif kind == "garbage":
            self.to_down(bytes(self.rng.randrange(256) for _ in range(FRAME)))
            self.held.append(bytes(frame))  # the sync is delivered after the reconnect
        elif kind == "cut":
            self.drop_down()
            self.held.append(bytes(frame))
        elif kind == "stall":
            self.held.append(bytes(frame))
            self.delay_until = time.monotonic() + 0.4  # longer than sync.timeout_s (0.25 s)
        elif kind == "sensor":
            name = "in_voltage%d_raw" % self.rng.randrange(3)
            try:
                os.remove(os.path.join(self.sysfs, name))
            except OSError:
                pass
            self.to_down(bytes(frame))

    def command_up(self, frame):
        magic, seq = COMMAND.read(frame, "magic"), COMMAND.read(frame, "seq")
        flags = COMMAND.read(frame, "flags")
        if magic != COMMAND.magic:
            raise AssertionError("contourd sent a frame with magic 0x%08x" % magic)
        self.received.append((self.connection, seq, flags))
        self.up_seq += 1
        self.seq_map[self.up_seq] = (self.connection, seq)
        frame = bytearray(frame)
        COMMAND.write(frame, "seq", self.up_seq)
        self.up.sendall(bytes(frame))

    def step(self, timeout):
        """One round of the event loop. False once the cell has closed its side."""
        now = time.monotonic()
        if self.down is not None and self.held and now >= self.delay_until:
            for frame in self.held:
                self.to_down(frame)
            self.held = []
        socks = [self.up, self.listener if self.down is None else self.down]
        ready, _, _ = select.select(socks, [], [], timeout)
        for s in ready:
            if s is self.listener:
                self.accept()
            elif s is self.down:
                try:
                    data = self.down.recv(4096)
                except OSError:
                    data = b""
                if not data:
                    self.drop_down()
                    continue
                self.down_buf += data
                while len(self.down_buf) >= FRAME:
                    frame, self.down_buf = self.down_buf[:FRAME], self.down_buf[FRAME:]
                    self.command_up(frame)
            elif s is self.up:
                data = self.up.recv(4096)
                if not data:
                    return False
                self.up_buf += data
                while len(self.up_buf) >= FRAME:
                    frame, self.up_buf = self.up_buf[:FRAME], self.up_buf[FRAME:]
                    if self.down is None or time.monotonic() < self.delay_until:
                        self.held.append(frame)  # translated when delivered
                        self.held[-1] = self.translate_only(frame)
                    else:
                        self.status_down(frame)
        return True

    def translate_only(self, frame):
        seq = STATUS.read(frame, "seq")
        conn, down_seq = self.seq_map.get(seq, (None, 0))
        frame = bytearray(frame)
        STATUS.write(frame, "seq", down_seq if conn == self.connection else 0)
        return bytes(frame)


def main():
    work = tempfile.mkdtemp(prefix="contourd-soak-")
    with failure_context.reported(work):
        soak(work)


def soak(work):
    scenario_path = os.path.join(SOURCE, "tools", "scenarios", "soak-fast.yaml")
    cell_bin = os.path.join(BUILD, "bin", "contour-cell")
    daemon_bin = os.path.join(BUILD, "bin", "contourd")
    scenario, _ = scenarios.describe(cell_bin, scenario_path)
    sysfs = os.path.join(work, "sysfs")
    cell_log = os.path.join(work, "cell.log")
    cell = processes.start(processes.cell_argv(
        cell_bin, scenario_path, sysfs_dir=sysfs, truth_path=os.path.join(work, "truth.csv"),
        clock="lockstep", options=["--quiet"]), cell_log)
    daemon = None
    try:
        port = processes.cell_port(cell_log, cell, 60)
        assert port is not None, "contour-cell did not start"
        injector = Injector(port, sysfs, random.Random(SEED))
        csv_path = os.path.join(work, results.RUN_CSV)
        daemon_args = scenarios.write_run_config(
            daemon_bin, scenarios.daemon_sources(scenario), work,
            scenarios.run_overlay(scenario, injector.port, sysfs, csv_path))
        daemon_log = os.path.join(work, "contourd.log")
        daemon = processes.start([daemon_bin] + daemon_args, daemon_log)
        start = time.monotonic()
        last_reset = 0.0
        while injector.statuses < CYCLES:
            if not injector.step(0.05):
                raise AssertionError("the cell closed the connection early:\n" +
                                     processes.tail(cell_log))
            if daemon.poll() is not None:
                raise AssertionError("contourd exited during the soak (status %s):\n%s"
                                     % (daemon.returncode, processes.tail(daemon_log)))
            # The operator clears a latched fault now and then (SIGUSR1 = reset).
            now = time.monotonic()
            if injector.connection > 0 and now - last_reset > 0.25:
                daemon.send_signal(signal.SIGUSR1)
                last_reset = now
            if now - start > 900:
                raise AssertionError("soak did not finish in 900 s")
        daemon.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + 20
        while daemon.poll() is None and time.monotonic() < deadline:
            injector.step(0.01)
        status = daemon.poll()
        assert status == 0, "contourd did not stop cleanly: %s\n%s" % (
            status, processes.tail(daemon_log))
    finally:
        if daemon is not None and daemon.poll() is None:
            daemon.kill()
        cell.kill()
        cell.wait()

    with open(daemon_log) as f:
        log_text = f.read()
    final = results.final_counts(log_text)
    assert final, "no final statistics line in the daemon log"
    cycles, rows_written, dropped = (final["cycles"], final["telemetry_rows"],
                                     final["telemetry_dropped"])
    rows = results.read_csv(csv_path)
    assert cycles >= CYCLES, f"{cycles} cycles < {CYCLES}"
    assert final["telemetry_lost"] == 0, f"{final['telemetry_lost']} telemetry rows lost"
    assert dropped == 0 and rows_written == cycles == len(rows), (cycles, rows_written, len(rows))
    assert [int(r["cycle"]) for r in rows] == list(range(cycles)), "cycle index not contiguous"

    faulted = [r for r in rows if r["fault"] != "none"]
    bad = [r for r in faulted if r["motion"] != "0"]
    assert not bad, f"{len(bad)} rows with MOTION while a fault was latched, e.g. {bad[0]}"

    # Every frame the robot received carries its row's MOTION flag: rows with a seq, split where
    # seq restarts (a new connection), line up with the injector's connections.
    segments, current = [], []
    for r in rows:
        seq = int(r["seq"])
        if seq == 0:
            continue
        if current and seq <= current[-1][0]:
            segments.append(current)
            current = []
        current.append((seq, r["motion"] == "1"))
    if current:
        segments.append(current)
    by_connection = {}
    for conn, seq, flags in injector.received:
        by_connection.setdefault(conn, []).append((seq, flags))
    received_connections = [by_connection[c] for c in sorted(by_connection)]
    checked = 0
    mismatch = []
    for segment, frames in zip(segments, received_connections):
        motion_of = dict(segment)
        for seq, flags in frames:
            if seq in motion_of:
                checked += 1
                if bool(flags & COMMAND.flags["MOTION"]) != motion_of[seq]:
                    mismatch.append((seq, flags, motion_of[seq]))
    assert not mismatch, f"{len(mismatch)} frames disagree with their rows: {mismatch[:5]}"
    assert checked > 0.9 * CYCLES, f"only {checked} frames matched to rows"

    kinds = sorted({r["fault"] for r in faulted})
    episodes = sum(1 for a, b in zip(rows, rows[1:]) if a["fault"] == "none" != b["fault"])
    resumed = sum(1 for a, b in zip(rows, rows[1:])
                  if a["state"] != "running" and b["state"] == "running")
    print(json.dumps({"cycles": cycles, "rows": len(rows), "frames_checked": checked,
                      "injected": injector.injected, "fault_kinds": kinds,
                      "fault_episodes": episodes, "motion_resumed": resumed,
                      "connections": injector.connection,
                      "wall_s": round(time.monotonic() - start, 1)}, indent=1))
    assert len(kinds) >= 3, f"too few kinds of faults latched: {kinds}"
    assert episodes >= 10, f"only {episodes} fault episodes"
    assert resumed >= 5, f"motion resumed only {resumed} times after faults"
    print("soak passed")


if __name__ == "__main__":
    main()
