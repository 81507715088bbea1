"""The jewel: exact pixel values for a colour at the spec's brightness levels."""

from __future__ import annotations

import importlib.util
import os

import pytest

from yolo_robot.body.config import LightsConfig
from yolo_robot.body.pi import NeoPixelLights, make_neopixel, pixel_values
from yolo_robot.body.pi.fakes import FakePixels
from yolo_robot.color import OFF, Brightness, Color, LightState
from yolo_robot.errors import HardwareError

RGBW = LightsConfig()


@pytest.mark.parametrize(
    ("color", "level", "want"),
    [
        (Color(1, 0, 0), Brightness.HIGH, (255, 0, 0, 0)),
        (Color(1, 0, 0), Brightness.LOW, (120, 0, 0, 0)),
        (Color(1, 1, 1), Brightness.HIGH, (0, 0, 0, 255)),  # white on the white LED
        (Color(1, 1, 1), Brightness.MEDIUM, (0, 0, 0, 180)),
        (Color(1.0, 0.55, 0.0), Brightness.HIGH, (255, 140, 0, 0)),
        (Color(1.0, 0.4, 0.6), Brightness.MEDIUM, (108, 0, 36, 72)),  # pink: grey part to W
        (Color(0.5, 0, 0.5), Brightness.NONE, (0, 0, 0, 0)),
    ],
)
def test_pixel_values_rgbw(color: Color, level: Brightness, want: tuple[int, ...]) -> None:
    assert pixel_values(LightState(color, float(level)), RGBW) == want


def test_pixel_values_rgb_strip_and_no_white() -> None:
    pink = LightState(Color(1.0, 0.4, 0.6), 180.0)
    assert pixel_values(pink, LightsConfig(order="GRB")) == (180, 72, 108)
    assert pixel_values(pink, LightsConfig(use_white=False)) == (180, 72, 108, 0)


def test_max_brightness_caps_all_light() -> None:
    state = LightState(Color(1, 0, 0), 255.0)
    assert pixel_values(state, LightsConfig(max_brightness=0.5)) == (128, 0, 0, 0)


def test_lights_fill_every_pixel_and_write_only_changes() -> None:
    made: list[FakePixels] = []

    def factory(cfg: LightsConfig) -> FakePixels:
        made.append(FakePixels(cfg.count, len(cfg.order)))
        return made[-1]

    lights = NeoPixelLights(RGBW, pixels_factory=factory)
    lights.show(LightState(Color(1, 0, 0), 255))  # before open: nothing, no error
    lights.open()
    strip = made[0]
    assert strip.shown == [(0, 0, 0, 0)]  # blanked on open
    red = LightState(Color(1, 0, 0), 255)
    lights.show(red)
    lights.show(red)
    assert strip.pixels == [(255, 0, 0, 0)] * 7
    assert strip.shown == [(0, 0, 0, 0), (255, 0, 0, 0)]
    lights.off()
    assert strip.pixels[0] == (0, 0, 0, 0)
    lights.show(red)
    lights.close()
    assert strip.pixels[0] == (0, 0, 0, 0) and strip.deinited
    lights.show(OFF)


def test_driver_failure_is_a_hardware_error() -> None:
    def factory(cfg: LightsConfig) -> FakePixels:
        raise RuntimeError("ws2811_init failed with code -5 (mmap() failed)")

    with pytest.raises(HardwareError, match="needs root"):
        NeoPixelLights(RGBW, pixels_factory=factory).open()


@pytest.mark.skipif(
    importlib.util.find_spec("neopixel") is None or os.environ.get("BLINKA_OS_AGNOSTIC") != "1",
    reason="needs adafruit-circuitpython-neopixel and Blinka's OS-agnostic board",
)
def test_real_neopixel_library_on_blinkas_mock_board() -> None:
    """The real NeoPixel + Blinka code path, on Blinka's mock board (never rpi_ws281x)."""
    import board

    # Blinka's mock writer walks the buffer 3 bytes at a time, so give it a multiple of 3.
    cfg = LightsConfig(count=6)
    lights = NeoPixelLights(cfg, pixels_factory=lambda c: make_neopixel(c, board.NEOPIXEL))
    lights.open()
    lights.show(LightState(Color(1.0, 0.4, 0.6), 180.0))
    strip = lights._pixels
    assert strip is not None
    assert [tuple(strip[i]) for i in range(6)] == [(108, 0, 36, 72)] * 6  # type: ignore[index]
    # GRBW on the wire: the bytes the LEDs receive for pixel 0.
    assert bytes(strip._post_brightness_buffer[:4]) == bytes([0, 108, 36, 72])  # type: ignore[attr-defined]
    lights.close()
