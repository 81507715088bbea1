"""gpiozero's pin-library fallback warnings go to the log once, not to the maker's terminal."""

from __future__ import annotations

import logging
import warnings

import pytest

pytest.importorskip("gpiozero", reason="pip install 'yolo-robot[pi]'")

from gpiozero import PinFactoryFallback

from yolo_robot.body.pi.gpio import _quiet_fallbacks


def test_a_fallback_that_worked_is_one_warning_in_the_log(
    caplog: pytest.LogCaptureFixture,
) -> None:
    caplog.set_level(logging.INFO, logger="yolo_robot.body.pi.gpio")
    with warnings.catch_warnings(record=True) as shown:
        warnings.simplefilter("always")
        with _quiet_fallbacks():
            warnings.warn(
                "Falling back from lgpio: No module named 'lgpio'", PinFactoryFallback, stacklevel=1
            )
            warnings.warn(
                "Falling back from rpigpio: No module named 'RPi'", PinFactoryFallback, stacklevel=1
            )
            warnings.warn("something else", UserWarning, stacklevel=1)
    assert [str(w.message) for w in shown] == ["something else"]
    assert [(r.levelname, r.getMessage()) for r in caplog.records] == [
        (
            "WARNING",
            "gpiozero: Falling back from lgpio: No module named 'lgpio'; "
            "Falling back from rpigpio: No module named 'RPi'",
        )
    ]


def test_fallbacks_are_a_warning_and_in_the_error_when_opening_fails(
    caplog: pytest.LogCaptureFixture,
) -> None:
    """When no pin library loads, gpiozero's reasons (e.g. lgpio's FIFO) are the real cause."""
    caplog.set_level(logging.DEBUG, logger="yolo_robot.body.pi.gpio")
    with pytest.raises(RuntimeError, match="no pin library"), warnings.catch_warnings():
        warnings.simplefilter("error")  # a fallback warning reaching the terminal would fail
        with _quiet_fallbacks() as fallbacks:
            warnings.warn("Falling back from rpigpio", PinFactoryFallback, stacklevel=1)
            raise RuntimeError("no pin library")
    assert fallbacks == ["Falling back from rpigpio"]
    assert [(r.levelname, r.getMessage()) for r in caplog.records] == [
        ("WARNING", "gpiozero: Falling back from rpigpio")
    ]


def test_the_hardware_error_names_what_gpiozero_tried() -> None:
    from gpiozero import BadPinFactory

    from yolo_robot.body.pi.gpio import _hardware_error

    fifo = "Falling back from lgpio: can not open gpiochip (.lgd-nfy0: Permission denied)"
    err = _hardware_error("wheels on GPIO (19, 17, 20)", BadPinFactory("Unable to load"), [fifo])
    assert "install yolo-robot[pi]" in str(err) and fifo in str(err)
