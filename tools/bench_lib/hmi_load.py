"""Part 3c: what the operator's page costs the cycle. Sync-to-command at 4 ms against the paced
stand-in, the page on in every run, alternately with no client and with 50 WebSocket clients
streaming it (the page's own load: the server pushes up to 20 samples a second to each), three
times each in the same invocation. The page's cost is the ratio of the median p99s of the two
kinds; this machine's noise is the spread (largest over smallest p99) between the runs without a
client, which differ in nothing but the moment they ran."""
import os
import re
import select
import socket
import threading
import time

from . import cell_rig, daemon_rig, standin, stats
from .daemon_rig import BenchError

CLIENTS = 50
HMI_AT = re.compile(r"HMI at http://127\.0\.0\.1:(\d+)/")
UPGRADE = (b"GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
           b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n")


class Clients:
    """`count` WebSocket clients opened when the measured window starts, each read on one thread
    until it stops; counts the bytes they got (proof that they streamed)."""

    def __init__(self, count, log_path):
        self.count, self.log_path = count, log_path
        self.socks, self.bytes = [], 0
        self.quit = threading.Event()
        self.thread = None

    def start(self, pid):
        if self.count == 0:
            return
        with open(self.log_path) as f:
            m = HMI_AT.search(f.read())
        if not m:
            raise BenchError(f"no 'HMI at' line in {self.log_path}")
        port = int(m.group(1))
        for _ in range(self.count):
            s = socket.create_connection(("127.0.0.1", port), timeout=5)
            s.sendall(UPGRADE)
            head = b""
            while b"\r\n\r\n" not in head:
                chunk = s.recv(4096)
                if not chunk:
                    raise BenchError("the HMI closed a WebSocket during its handshake")
                head += chunk
            if not head.startswith(b"HTTP/1.1 101"):
                raise BenchError(f"the HMI refused a WebSocket: {head[:40]!r}")
            s.setblocking(False)
            self.socks.append(s)
        self.thread = threading.Thread(target=self._read)
        self.thread.start()

    def _read(self):
        while not self.quit.is_set():
            ready, _, _ = select.select(self.socks, [], [], 0.05)
            for s in ready:
                try:
                    self.bytes += len(s.recv(65536))
                except BlockingIOError:
                    pass

    def stop(self):
        self.quit.set()
        if self.thread is not None:
            self.thread.join()
        for s in self.socks:
            s.close()


def measure(log, repo, build_dir, workdir, quick, robot_fifo):
    cycles = 1000 if quick else 3000
    period_s, delay_s = cell_rig.preset_timing(repo, "egm")
    runs = []
    order = (0, CLIENTS) * (1 if quick else 3)
    for i, clients in enumerate(order):
        run_dir = os.path.join(workdir, f"contourd-hmi-{clients}-clients-{i // 2 + 1}")
        load = Clients(clients, os.path.join(run_dir, "contourd.log"))
        r = standin.run(log, "hmi_load", build_dir, run_dir,
                        name=f"contourd robot sync {period_s * 1e3:g} ms, page on, "
                             f"{clients} clients",
                        period_s=period_s, sync_delay_s=delay_s, sync_source="robot",
                        cycles=cycles, robot_fifo=robot_fifo, window=load,
                        hmi_listen="127.0.0.1:0", note=f"page on, {clients} WebSocket clients")
        if clients and load.bytes == 0:
            raise BenchError(f"{r['name']}: the {clients} clients received nothing")
        rows = daemon_rig.synced_rows(r["rows"])
        runs.append(dict(standin.run_summary(r), clients=clients, client_bytes=load.bytes,
                         sync_to_send_us=stats.summarize([x["sync_to_send_us"] for x in rows])))
    p99 = {n: sorted(r["sync_to_send_us"]["p99"] for r in runs if r["clients"] == n)
           for n in (0, CLIENTS)}
    median = {n: v[len(v) // 2] for n, v in p99.items()}
    quiet = p99[0]
    return {"status": "ok", "period_ms": period_s * 1e3, "cycles": cycles, "clients": CLIENTS,
            "runs": runs, "median_p99_us": {str(n): v for n, v in median.items()},
            "ratio_p99": round(median[CLIENTS] / median[0], 3) if median[0] > 0 else 0,
            "noise_p99": round(quiet[-1] / quiet[0], 3) if quiet[0] > 0 else 0}
