"""Checks that need a real Raspberry Pi with the robot attached (``pytest -m pi``).

They only prove the libraries and permissions on the Pi work; whether the LEDs light and
the wheels turn is for ``yolo-robot selftest``, with a person watching.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from yolo_robot.body.config import load_config
from yolo_robot.body.pi import build_pi_body, detect


def _is_pi() -> bool:
    try:
        return b"Raspberry Pi" in Path("/proc/device-tree/model").read_bytes()
    except OSError:
        return False


pytestmark = [
    pytest.mark.pi,
    pytest.mark.skipif(not _is_pi(), reason="needs a real Raspberry Pi with the robot attached"),
]


def test_detect_says_ready() -> None:
    d = detect(lights_driver=load_config().lights.driver)
    assert d.ok, d.summary()


def test_body_opens_stops_and_closes() -> None:
    config = load_config()
    pin_driver = config.lights.driver == "pin" and not detect().pi5
    if os.geteuid() != 0 and pin_driver:
        pytest.skip("the pin LED driver of a Pi 1-4 (rpi_ws281x) needs root: run with sudo")
    body = build_pi_body(config)
    body.open()
    try:
        assert isinstance(body.touch.is_touched(), bool)
        assert body.optical.read_motion() is not None
        body.safe_stop()
    finally:
        body.close()
