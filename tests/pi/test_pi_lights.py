"""The jewel: exact pixel values for a colour at the spec's brightness levels."""

from __future__ import annotations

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
    os.environ.get("BLINKA_OS_AGNOSTIC") != "1", reason="needs Blinka's OS-agnostic board"
)
def test_real_neopixel_library_on_blinkas_mock_board() -> None:
    """The real NeoPixel + Blinka code path, on Blinka's mock board (never rpi_ws281x)."""
    pytest.importorskip("neopixel", reason="pip install 'yolo-robot[pi]'")
    board = pytest.importorskip("board", reason="pip install 'yolo-robot[pi]'")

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


class FakeSpiBus:
    """A spidev stand-in: what ``neopixel_spi`` configures and writes, byte for byte."""

    def __init__(self) -> None:
        self.frequency = 0
        self.writes: list[bytes] = []

    def try_lock(self) -> bool:
        return True

    def unlock(self) -> None:
        pass

    def configure(self, *, baudrate: int, polarity: int = 0, phase: int = 0, bits: int = 8) -> None:
        self.frequency = baudrate

    def write(self, buf: bytes, *, start: int = 0, end: int | None = None) -> None:
        self.writes.append(bytes(buf[start:end]))


def wire_bytes(spi: bytes, reset: int) -> bytes:
    """The NeoPixel bytes in an SPI write: one SPI byte per data bit, between resets."""
    body = spi[reset : len(spi) - reset]
    assert spi[:reset] == spi[len(spi) - reset :] == bytes(reset)  # low before and after
    assert set(body) <= {0b11000000, 0b11110000}, set(body)
    bits = [1 if b == 0b11110000 else 0 for b in body]
    return bytes(int("".join(map(str, bits[i : i + 8])), 2) for i in range(0, len(bits), 8))


def test_real_neopixel_spi_library_sends_grbw_bits_at_6_4_mhz() -> None:
    """The default driver: the real ``neopixel_spi`` on a fake bus, decoded bit by bit."""
    pytest.importorskip("neopixel_spi", reason="pip install 'yolo-robot[pi]'")
    from yolo_robot.body.pi import make_neopixel_spi

    bus = FakeSpiBus()
    lights = NeoPixelLights(RGBW, pixels_factory=lambda c: make_neopixel_spi(c, bus))
    lights.open()  # opening blanks them
    lights.show(LightState(Color(1.0, 0.4, 0.6), 180.0))
    lights.close()
    assert bus.frequency == 6_400_000
    reset = round(6_400_000 * 80e-6 / 8)  # 80 µs low: the latch
    blank, pink, dark = (wire_bytes(w, reset) for w in bus.writes[:3])
    assert blank == dark == bytes(7 * 4)
    assert pink == bytes([0, 108, 36, 72]) * 7  # G R B W of (108, 0, 36, 72), all 7 pixels
