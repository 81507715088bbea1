"""The systemd notify protocol over a real AF_UNIX datagram socket, as systemd listens.

READY=1 comes once the body is open (the first tick), WATCHDOG=1 from the loop's ticks at
most every WatchdogSec/3 of the notifier's clock, STOPPING=1 at the end.
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import os
import queue
import socket
import sys
import threading
import time
import uuid
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from yolo_robot.apps.robot_cli import cmd_run
from yolo_robot.apps.sdnotify import SdNotifier
from yolo_robot.body.pi import Detection, build_pi_body
from yolo_robot.body.pi.fakes import FakeDeviceTree, FakePixels, motor_pins_zero
from yolo_robot.clock import VirtualClock

pytestmark = pytest.mark.skipif(sys.platform != "linux", reason="AF_UNIX abstract sockets")


class Listener:
    """systemd's side: a datagram socket in the abstract namespace, as NOTIFY_SOCKET names,
    read by a thread as systemd reads it (a datagram queue holds only a few messages)."""

    def __init__(self) -> None:
        self.name = f"yolo-test-{uuid.uuid4().hex}"
        self.address = "@" + self.name
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.sock.bind("\0" + self.name)
        self.sock.settimeout(0.05)
        self.messages: queue.SimpleQueue[str] = queue.SimpleQueue()
        self._quit = threading.Event()
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _read(self) -> None:
        while not self._quit.is_set():
            try:
                data = self.sock.recv(4096)
            except TimeoutError:
                continue
            self.messages.put(data.decode())

    def take(self, expected: int) -> list[str]:
        """The messages so far, once ``expected`` of them have arrived (or 5 s passed)."""
        out = []
        with contextlib.suppress(queue.Empty):
            while len(out) < expected:
                out.append(self.messages.get(timeout=5))
        time.sleep(0.002)  # and nothing more than that
        while not self.messages.empty():
            out.append(self.messages.get())
        return out

    def close(self) -> None:
        self._quit.set()
        self._thread.join(2)
        self.sock.close()


@pytest.fixture
def listener() -> Iterator[Listener]:
    lst = Listener()
    yield lst
    lst.close()


def received(sock: socket.socket) -> list[str]:
    out = []
    while True:
        try:
            out.append(sock.recv(4096).decode())
        except BlockingIOError:
            return out


class Steps:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_ready_once_then_watchdog_rate_limited(listener: Listener) -> None:
    clock = Steps()
    n = SdNotifier({"NOTIFY_SOCKET": listener.address, "WATCHDOG_USEC": "750000"}, clock=clock)
    assert n.enabled and n.interval == 0.25
    pings: list[float] = []
    for i in range(100):  # ticks 1/64 s apart (exact in binary): a ping every 16 ticks
        clock.now = 100.0 + i / 64
        n.on_tick()
        sent = n._last_ping == clock.now
        got = listener.take(1 if sent else 0)
        if i == 0:
            assert got == ["READY=1\nSTATUS=running"]
        elif sent:
            assert got == ["WATCHDOG=1"]
            pings.append(clock.now - 100.0)
        else:
            assert got == []
    assert pings == [0.25, 0.5, 0.75, 1.0, 1.25, 1.5]
    n.stopping()
    assert listener.take(1) == ["STOPPING=1"]
    n.close()


def test_a_path_socket_and_no_watchdog_for_another_pid(tmp_path: Path) -> None:
    path = str(tmp_path / "notify")
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    sock.bind(path)
    sock.setblocking(False)
    try:
        other = str(os.getpid() + 1)
        n = SdNotifier({"NOTIFY_SOCKET": path, "WATCHDOG_USEC": "1000000", "WATCHDOG_PID": other})
        assert n.interval is None  # the watchdog is meant for another process
        n.on_tick()
        n.on_tick()
        assert received(sock) == ["READY=1\nSTATUS=running"]
    finally:
        sock.close()


def test_outside_systemd_nothing_is_sent_and_nothing_fails() -> None:
    n = SdNotifier({})
    assert not n.enabled and not n.notify("READY=1")
    n.on_tick()
    gone = SdNotifier({"NOTIFY_SOCKET": "@yolo-nobody-listens-" + uuid.uuid4().hex})
    assert not gone.notify("READY=1")  # ECONNREFUSED: logged once, never raised
    gone.on_tick()


def test_a_full_queue_loses_a_ping_but_never_blocks_the_loop(tmp_path: Path) -> None:
    path = str(tmp_path / "notify")
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    sock.bind(path)  # nobody reads: the queue fills after a few datagrams
    try:
        n = SdNotifier({"NOTIFY_SOCKET": path})
        results = [n.notify("WATCHDOG=1") for _ in range(2000)]
        assert results[0] and not results[-1]  # it returned every time, lost the rest
    finally:
        sock.close()


def test_run_notifies_ready_after_the_body_is_open_and_pings_from_its_ticks(
    listener: Listener, factory: Any, tree: FakeDeviceTree
) -> None:
    virtual = VirtualClock()
    n = SdNotifier(
        {"NOTIFY_SOCKET": listener.address, "WATCHDOG_USEC": "600000"}, clock=virtual.now
    )
    seen_at_ready: list[bool] = []
    body = build_pi_body(
        pin_factory=factory,
        pixels_factory=lambda c: FakePixels(7, 4),
        list_devices=tree.list_devices,
        open_device=tree.open_device,
    )
    plain_ready = n.ready

    def ready(status: str = "") -> None:
        seen_at_ready.append(body.gpio_wheels is not None and body.gpio_wheels.is_open)
        plain_ready(status)

    n.ready = ready  # type: ignore[method-assign]
    sent_at: list[tuple[float, str]] = []
    plain_notify = n.notify

    got: list[str] = []

    def notify(message: str) -> bool:
        sent_at.append((virtual.now(), message))
        ok = plain_notify(message)
        got.extend(listener.take(1))  # systemd reads at once; virtual time runs much faster
        return ok

    n.notify = notify  # type: ignore[method-assign]
    args = argparse.Namespace(
        character="mickey", config=None, body="pi", seed=3, log=None, log_dir=None,
        rate=50.0, scenario="football", quiet=True, panel=False,
    )  # fmt: skip
    code = cmd_run(
        args,
        detection=Detection(True, "Raspberry Pi 4"),
        body=body,
        clock=virtual,
        max_seconds=3.0,
        notifier=n,
    )
    assert code == 1  # time_limit: not a stop anybody asked for
    messages = got
    assert messages[0] == "READY=1\nSTATUS=running" and seen_at_ready == [True]
    assert messages[-1] == "STOPPING=1"
    assert messages == [m for _, m in sent_at]
    assert set(messages[1:-1]) == {"WATCHDOG=1"}
    times = [t for t, _ in sent_at[:-1]]  # READY at the first tick, then the pings
    assert times[0] == 0.0
    gaps = [round(b - a, 9) for a, b in itertools.pairwise(times)]
    assert all(0.2 <= g <= 0.2 + 1 / 50 for g in gaps), gaps  # every third of 0.6 s, by tick
    assert 3.0 - times[-1] < 0.2 and len(gaps) >= 13
    assert motor_pins_zero(factory)
