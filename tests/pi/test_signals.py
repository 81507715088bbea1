"""SIGHUP and SIGQUIT end a session like SIGTERM: motors off, session_end, exit 0.

Real processes and real signals: ``run`` on the Pi body over gpiozero's mock pins (the
process prints its motor pins after the session), and the web panel (``sim``).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from yolo_robot.session import STOP_SIGNALS

REPO = Path(__file__).resolve().parents[2]

ROBOT = textwrap.dedent(
    """
    import argparse, os, sys
    os.environ.setdefault("BLINKA_OS_AGNOSTIC", "1")
    from gpiozero.pins.mock import MockFactory, MockPWMPin
    from yolo_robot.apps.robot_cli import cmd_run
    from yolo_robot.body.pi import Detection, build_pi_body
    from yolo_robot.body.pi.fakes import FakePixels, mock_wheel_pins

    factory = MockFactory(pin_class=MockPWMPin)
    body = build_pi_body(pin_factory=factory, pixels_factory=lambda c: FakePixels(7, 4),
                         list_devices=lambda: [])
    args = argparse.Namespace(config=None, character="exuberant", seed=3, log=sys.argv[1],
                              log_dir=None, rate=50.0, quiet=True, body="pi", panel=False,
                              scenario="football")
    factory.pin(16).drive_low()  # a child holds the robot: the puppeteer runs
    code = cmd_run(args, body=body, detection=Detection(True, "Raspberry Pi 4"))
    print("pins", mock_wheel_pins(factory), flush=True)
    sys.exit(code)
    """
)


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(REPO / "src") + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _session_end(log: Path) -> dict[str, object]:
    records = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
    ends = [r for r in records if r["type"] == "session_end"]
    assert len(ends) == 1, records[-3:]
    return ends[0]


def test_stop_signals_cover_hup_and_quit() -> None:
    names = {s.name for s in STOP_SIGNALS}
    assert {"SIGTERM", "SIGINT"} <= names
    if sys.platform != "win32":
        assert {"SIGHUP", "SIGQUIT"} <= names


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("sig", [signal.SIGHUP, signal.SIGQUIT, signal.SIGTERM])
def test_run_on_the_robot_ends_cleanly_on_a_stop_signal(
    sig: signal.Signals, tmp_path: Path
) -> None:
    pytest.importorskip("gpiozero", reason="pip install 'yolo-robot[pi]'")
    log = tmp_path / "run.jsonl"
    proc = subprocess.Popen(
        [sys.executable, "-c", ROBOT, str(log)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=_env(),
    )
    assert proc.stdout is not None
    try:
        line = proc.stdout.readline()
        assert "on the robot" in line, line
        deadline = time.monotonic() + 20
        while "session_start" not in (log.read_text() if log.exists() else ""):
            assert time.monotonic() < deadline, "the session did not start"
            time.sleep(0.05)
        time.sleep(0.3)  # a few ticks into the session
        proc.send_signal(sig)
        out, _ = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
    name = sig.name.lower()
    assert proc.returncode == 0, out
    assert f"session ended: {name}" in out
    assert "pins [(0.0, False), (0.0, False), (0.0, False)]" in out
    assert _session_end(log)["reason"] == name


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("sig", [signal.SIGHUP, signal.SIGQUIT, signal.SIGTERM])
def test_the_panel_ends_cleanly_on_a_stop_signal(sig: signal.Signals, tmp_path: Path) -> None:
    pytest.importorskip("uvicorn", reason="pip install 'yolo-robot[web]'")
    env = {k: v for k, v in _env().items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    cmd = [sys.executable, "-m", "yolo_robot.apps.cli", "sim", "--no-browser", "--port", "0"]
    proc = subprocess.Popen(
        [*cmd, "--seed", "4", "--log-dir", str(tmp_path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=env,
    )
    assert proc.stdout is not None
    try:
        line = proc.stdout.readline()
        assert " at http" in line, line
        deadline = time.monotonic() + 20
        while not any("session_start" in p.read_text() for p in tmp_path.glob("*.jsonl")):
            assert time.monotonic() < deadline, "the session did not start"
            time.sleep(0.05)
        time.sleep(0.3)
        proc.send_signal(sig)
        out, _ = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, out
    assert "panel stopped, robot stopped" in out
    (log,) = tmp_path.glob("*.jsonl")
    assert _session_end(log)["reason"] == sig.name.lower()
