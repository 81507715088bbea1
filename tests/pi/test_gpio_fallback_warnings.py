"""gpiozero's pin-library fallback warnings go to the log once, not to the maker's terminal."""

from __future__ import annotations

import logging
import warnings

import pytest
from gpiozero import PinFactoryFallback

from yolo_robot.body.pi.gpio import _quiet_fallbacks


def test_fallback_warnings_are_logged_not_shown(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.INFO, logger="yolo_robot.body.pi.gpio")
    with warnings.catch_warnings(record=True) as shown:
        warnings.simplefilter("always")
        with _quiet_fallbacks():
            warnings.warn(
                "Falling back from lgpio: No module named 'lgpio'", PinFactoryFallback, stacklevel=1
            )
            warnings.warn("something else", UserWarning, stacklevel=1)
    assert [str(w.message) for w in shown] == ["something else"]
    assert "gpiozero: Falling back from lgpio: No module named 'lgpio'" in caplog.messages
