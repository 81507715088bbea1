"""A classroom on one machine: N simulated robots, the hub, Mosquitto, and what goes wrong.

    python benchmarks/classroom.py [--robots 30] [--stops 20] [--keep DIR]

Everything runs on loopback, each robot its own process with its own login
(``yolo-robot run --body sim --hub-credentials ...``, started as ``fleet simulate`` starts
them: ``nice`` 10, one BLAS thread), the hub its own process
(``yolo-robot hub --broker ...``) and Mosquitto started here with the hub's generated config.
It prints:

1. how long until all N robots are ``online`` in ``GET /api/robots``;
2. Mosquitto's CPU (and the hub's, and the robots' together) over 10 s of normal play;
3. STOP ALL: per-robot latency from the hub's publish to each robot's ``cmd/result``, over
   ``--stops`` rounds (p50, p95, p99, max), while every robot plays (30 sessions end at
   once) and again when they are stopped;
4. presence: a robot frozen with SIGSTOP → ``lost`` after how long, SIGCONT → ``online``;
   another killed with SIGKILL → ``lost`` after how long;
5. disasters: the hub SIGKILLed for 10 s and started again, Mosquitto restarted (SIGTERM,
   then SIGKILL + start), one robot cut off for 20 s (a loopback TCP proxy that stops
   forwarding, as dead Wi-Fi does);
6. then every robot's sessions compared line by line with what the hub collected:
   lines lost, lines duplicated, sessions identical.

Figures, not assertions; the machine may be shared, so run it more than once. The first
line is the machine's speed at the start (``timeit`` of ``sum(range(1000))``, best of 5):
on a virtual machine it moves from hour to hour, and these figures with it.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
from pathlib import Path
from typing import Any

from yolo_robot.apps.hub_cli import fleet_process, robot_command
from yolo_robot.hub.broker import Broker, BrokerSettings, add_robot, hub_login


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def machine_speed_us() -> float:
    """Microseconds for ``sum(range(1000))``, best of 5 (lower is faster)."""
    import timeit

    return min(timeit.repeat("sum(range(1000))", number=2000, repeat=5)) / 2000 * 1e6


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def pct(values: list[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, max(0, round(q * (len(s) - 1))))]


class Proxy:
    """A loopback TCP proxy that can be cut: it stops forwarding, then drops everything."""

    def __init__(self, target: int) -> None:
        self.target = target
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(16)
        self.port = int(self.sock.getsockname()[1])
        self.cut = threading.Event()
        self.closed = threading.Event()
        self.conns: list[socket.socket] = []
        self.lock = threading.Lock()
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self) -> None:
        while not self.closed.is_set():
            try:
                client, _ = self.sock.accept()
            except OSError:
                return
            if self.cut.is_set():
                client.close()  # no route to the broker while cut
                continue
            upstream = socket.create_connection(("127.0.0.1", self.target))
            for s in (client, upstream):
                s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                s.settimeout(0.05)
            with self.lock:
                self.conns += [client, upstream]
            threading.Thread(target=self._pump, args=(client, upstream), daemon=True).start()
            threading.Thread(target=self._pump, args=(upstream, client), daemon=True).start()

    def _pump(self, src: socket.socket, dst: socket.socket) -> None:
        while not self.closed.is_set():
            if self.cut.is_set():
                time.sleep(0.05)  # nothing moves: both ends wait, as over dead Wi-Fi
                continue
            try:
                data = src.recv(65536)
            except TimeoutError:
                continue
            except OSError:
                break
            if not data:
                break
            try:
                dst.sendall(data)
            except OSError:
                break
        for s in (src, dst):
            with contextlib.suppress(OSError):
                s.close()

    def cut_for(self, seconds: float) -> None:
        self.cut.set()
        time.sleep(seconds)
        with self.lock:
            conns, self.conns = self.conns, []
        for s in conns:  # the links that were cut are dead; new ones will work
            with contextlib.suppress(OSError):
                s.close()
        self.cut.clear()

    def close(self) -> None:
        self.closed.set()
        self.sock.close()


class Bench:
    def __init__(self, args: argparse.Namespace, root: Path) -> None:
        self.args = args
        self.root = root
        self.data = root / "hub"
        self.broker = Broker(self.data, BrokerSettings(port=free_port()))
        self.url = self.broker.url
        hub_login(self.data, self.url)
        self.http_port = free_port()
        self.base = f"http://127.0.0.1:{self.http_port}"
        self.hub: subprocess.Popen[bytes] | None = None
        self.robots: dict[str, subprocess.Popen[bytes]] = {}
        self.proxy: Proxy | None = None

    # -- processes ------------------------------------------------------------------------
    def env(self) -> dict[str, str]:
        return {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}

    def start_hub(self) -> None:
        self.hub = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "yolo_robot.apps.cli",
                "hub",
                "--broker",
                self.url,
                "--data",
                str(self.data),
                "--port",
                str(self.http_port),
                "--no-browser",
            ],
            env=self.env(),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
        )
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            try:
                self.get("/api/robots")
                return
            except OSError:
                time.sleep(0.05)
        raise SystemExit("the hub did not start")

    def start_robot(self, name: str, url: str | None = None) -> None:
        login = add_robot(self.data, name, self.url, reset=True)
        cmd = robot_command(login, self.root / "robots" / name)
        if url is not None:
            cmd += ["--hub", url]
        self.robots[name] = fleet_process(cmd, self.env())

    def close(self) -> None:
        for p in self.robots.values():
            if p.poll() is None:
                p.send_signal(signal.SIGCONT)
                p.kill()
        for p in self.robots.values():
            p.wait()
        if self.hub is not None and self.hub.poll() is None:
            self.hub.kill()
            self.hub.wait()
        if self.proxy is not None:
            self.proxy.close()
        self.broker.stop()

    # -- the hub's API --------------------------------------------------------------------
    def get(self, path: str) -> Any:
        with urllib.request.urlopen(self.base + path, timeout=5) as r:
            return json.loads(r.read())

    def post(self, path: str) -> Any:
        req = urllib.request.Request(self.base + path, data=b"", method="POST")
        with urllib.request.urlopen(req, timeout=15) as r:
            return json.loads(r.read())

    def statuses(self) -> dict[str, str]:
        return {r["name"]: r["status"] for r in self.get("/api/robots")}

    def wait_status(self, name: str, want: set[str], timeout: float) -> float | None:
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            try:
                if self.statuses().get(name) in want:
                    return time.monotonic() - t0
            except OSError:
                pass
            time.sleep(0.02)
        return None

    # -- the runs -------------------------------------------------------------------------
    def run(self) -> None:
        a = self.args
        print(f"machine speed: sum(range(1000)) in {machine_speed_us():.1f} µs (best of 5)")
        self.broker.start()
        self.start_hub()
        names = [f"sim{i:02d}" for i in range(1, a.robots + 1)]
        self.proxy = Proxy(self.broker.settings.port)
        t0 = time.monotonic()
        for name in names:
            # the last robot goes through the proxy that will be cut
            via = f"mqtt://127.0.0.1:{self.proxy.port}" if name == names[-1] else None
            self.start_robot(name, via)
        online_at = None
        at_10s: int | None = None
        while time.monotonic() - t0 < 90:
            s = self.statuses()
            if at_10s is None and time.monotonic() - t0 >= 10:
                at_10s = sum(v == "online" for v in s.values())
            if len(s) == len(names) and all(v == "online" for v in s.values()):
                online_at = time.monotonic() - t0
                break
            time.sleep(0.05)
        if at_10s is None:
            at_10s = len(names) if online_at is not None else 0
        print(f"robots: {len(names)} processes, each its own login")
        print(
            "1. all online in /api/robots after "
            + (f"{online_at:.2f} s" if online_at is not None else "MORE THAN 90 s")
            + f" (from the first process start); online at 10 s: {at_10s} of {len(names)}; "
            f"load average before: {os.getloadavg()[0]:.1f}"
        )
        if online_at is None:
            self._all_online(names, 120)  # measure the rest with every robot there

        assert self.broker.pid is not None and self.hub is not None
        b0, h0 = cpu_seconds(self.broker.pid), cpu_seconds(self.hub.pid)
        r0 = sum(cpu_seconds(p.pid) for p in self.robots.values())
        w0 = time.monotonic()
        time.sleep(10)
        wall = time.monotonic() - w0
        b1, h1 = cpu_seconds(self.broker.pid), cpu_seconds(self.hub.pid)
        r1 = sum(cpu_seconds(p.pid) for p in self.robots.values())
        print(
            f"2. CPU over {wall:.1f} s of play: Mosquitto {100 * (b1 - b0) / wall:.1f} % of a "
            f"core, hub {100 * (h1 - h0) / wall:.1f} %, all {len(names)} robots "
            f"{100 * (r1 - r0) / wall:.0f} % ({100 * (r1 - r0) / wall / len(names):.1f} % each)"
        )

        # Each round: STOP ALL while every robot plays (the stop that matters: 30 sessions
        # end at once and send their last lines), then again on the stopped robots, then
        # every robot starts a new session.
        playing: list[float] = []
        idle: list[float] = []
        missing = 0
        for _ in range(a.stops):
            for into in (playing, idle):
                res = self.post("/api/stop-all?wait=5")
                missing += len(res["missing"])
                into += [r["latency_ms"] for r in res["results"].values()]
                time.sleep(0.3)
            for name in names:
                self.post(f"/api/robots/{name}/start")
            time.sleep(1.5)
        for label, lat in (("while playing", playing), ("when stopped", idle)):
            print(
                f"3. STOP ALL {label} x{a.stops}: {len(lat)} results; latency "
                f"p50 {pct(lat, 0.5):.2f} ms, p95 {pct(lat, 0.95):.2f} ms, "
                f"p99 {pct(lat, 0.99):.2f} ms, max {max(lat):.2f} ms"
            )
        print(f"   {missing} results missing")
        time.sleep(1.5)

        frozen, killed = names[0], names[1]
        p = self.robots[frozen]
        p.send_signal(signal.SIGSTOP)
        lost = self.wait_status(frozen, {"lost"}, 10)
        time.sleep(max(0.0, 5 - (lost or 0)))
        p.send_signal(signal.SIGCONT)
        back = self.wait_status(frozen, {"online"}, 15)
        self.robots[killed].kill()
        dead = self.wait_status(killed, {"lost", "offline"}, 10)
        print(
            f"4. {frozen} SIGSTOP -> lost after {_s(lost)}; SIGCONT (after 5 s frozen) -> "
            f"online after {_s(back)}; {killed} SIGKILL -> lost after {_s(dead)}"
        )
        self.robots[killed].wait()
        self.start_robot(killed)  # a new process: its old session stays as collected

        time.sleep(3)
        self.hub.kill()
        self.hub.wait()
        time.sleep(10)
        self.start_hub()
        back_all = self._all_online(names, 30)
        print(f"5a. hub SIGKILLed for 10 s, restarted: all online again after {_s(back_all)}")
        time.sleep(2)
        self.broker.stop()
        self.broker.start()
        back_all = self._all_online(names, 30)
        print(f"5b. Mosquitto restarted (SIGTERM): all online again after {_s(back_all)}")
        time.sleep(2)
        self.broker.kill()
        self.broker.start()
        back_all = self._all_online(names, 30)
        print(f"5c. Mosquitto SIGKILLed and started: all online again after {_s(back_all)}")
        time.sleep(2)
        cut = names[-1]
        assert self.proxy is not None
        self.proxy.cut_for(20)
        back = self.wait_status(cut, {"online"}, 30)
        print(f"5d. {cut} cut off for 20 s: online again {_s(back)} after the link came back")
        time.sleep(2)

        # End: every robot leaves cleanly (its session ends and is logged), then compare.
        for proc in self.robots.values():
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        for proc in self.robots.values():
            proc.wait(30)
        time.sleep(1)
        self.compare(names)

    def _all_online(self, names: list[str], timeout: float) -> float | None:
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            try:
                s = self.statuses()
                if all(s.get(n) == "online" for n in names):
                    return time.monotonic() - t0
            except OSError:
                pass
            time.sleep(0.05)
        return None

    def compare(self, names: list[str]) -> None:
        lost = dup = lines = sessions = same = 0
        problems = []
        for name in names:
            for local in sorted((self.root / "robots" / name).glob("*.jsonl")):
                want = local.read_text(encoding="utf-8").splitlines()
                sid = json.loads(want[0])["session_id"]
                path = self.data / "logs" / name / f"{sid}.jsonl"
                got = path.read_text(encoding="utf-8").splitlines() if path.exists() else []
                sessions += 1
                lines += len(want)
                missing = len(set(want) - set(got))
                extra = len(got) - len(set(got))
                lost += missing
                dup += extra
                if got == want:
                    same += 1
                else:
                    problems.append(f"{name}/{sid}: {len(want)} local, {len(got)} collected")
        print(
            f"6. logs: {sessions} sessions, {lines} lines journalled by the robots; "
            f"{lost} lost, {dup} duplicated; {same} of {sessions} collected files identical "
            "to the robot's own"
        )
        for p in problems[:10]:
            print("   differs:", p)


def _s(value: float | None) -> str:
    return "NEVER (timeout)" if value is None else f"{value:.2f} s"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robots", type=int, default=30)
    ap.add_argument("--stops", type=int, default=20)
    ap.add_argument("--keep", default=None, help="keep the data in this folder")
    a = ap.parse_args()
    if a.robots < 3:
        ap.error("--robots: at least 3 (one frozen, one killed, one cut off)")
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(a.keep) if a.keep else Path(tmp)
        bench = Bench(a, root)
        try:
            bench.run()
        finally:
            bench.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
