"""The ``sim`` command: options, loopback by default, a token beyond it, a clean exit."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import urllib.request

from yolo_robot.apps.cli import build_parser
from yolo_robot.web.server import panel_security, panel_url


def test_sim_is_registered_with_its_options() -> None:
    args = build_parser().parse_args(["sim", "--no-browser", "--port", "0", "-c", "mickey"])
    assert args.command == "sim"
    assert args.host == "127.0.0.1"
    assert args.no_browser and args.port == 0 and args.character == "mickey"


def test_beyond_loopback_a_token_is_generated_and_in_the_url() -> None:
    token, allowed = panel_security("0.0.0.0")
    assert token is not None and len(token) >= 20
    assert allowed is None
    assert panel_url("192.168.1.20", 8765, token).endswith(f":8765/?token={token}")
    assert panel_security("0.0.0.0")[0] != token
    token, allowed = panel_security("127.0.0.1")
    assert token is None
    assert allowed is not None and "127.0.0.1" in allowed
    assert panel_url("127.0.0.1", 8765, None) == "http://localhost:8765/"


def test_sim_serves_the_page_and_stops_cleanly_on_ctrl_c() -> None:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    proc = subprocess.Popen(
        [sys.executable, "-m", "yolo_robot.apps.cli", "sim", "--no-browser", "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=env,
    )
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        assert "the panel is at http://localhost:" in line, line
        url = line.split(" at ")[1].strip().replace("localhost", "127.0.0.1")
        deadline = time.monotonic() + 10
        while True:
            try:
                with urllib.request.urlopen(url, timeout=2) as r:
                    assert r.status == 200
                    assert b'id="mat"' in r.read()
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.1)
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=10)
        assert proc.returncode == 0, out
        assert "panel stopped" in out
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_two_ctrl_c_stop_the_panel_without_a_traceback() -> None:
    import signal
    import time

    from tests.web.web_support import SimProcess

    server = SimProcess()
    try:
        assert server.command(type="ping")["type"] == "ok"  # it serves
        server.proc.send_signal(signal.SIGINT)
        time.sleep(0.1)  # the first one has started the shutdown
        server.proc.send_signal(signal.SIGINT)  # impatient: uvicorn's forced exit
        out, _ = server.proc.communicate(timeout=30)
    finally:
        if server.proc.poll() is None:
            server.proc.kill()
    assert "Traceback" not in out and "CancelledError" not in out
    assert "panel stopped, robot stopped" in out
