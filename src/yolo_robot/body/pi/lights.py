"""The LED jewel through Adafruit's NeoPixel libraries: over SPI, or on a data pin.

The pixel values are computed here (`pixel_values`, pure) and the library's own
brightness stays at 1.0, so the spec's 0–255 levels land exactly on the LEDs. The pixel
object is made by a factory passed in; the default one (`make_pixels`) follows
``lights.driver`` and imports its library only when the lights are opened: ``spi``,
``neopixel_spi`` writing /dev/spidev0.0 (GPIO 10, MOSI) through Adafruit_PureIO, which
needs the ``spi`` group only; ``pin``, ``neopixel`` over Blinka on the data pin (tests
pass a fake, a fake SPI bus, or Blinka's OS-agnostic mock board).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any, Protocol

from yolo_robot.body.base import Lights
from yolo_robot.body.config import LightsConfig
from yolo_robot.color import LightState
from yolo_robot.errors import HardwareError

__all__ = [
    "NeoPixelLights",
    "PixelStrip",
    "SpidevBus",
    "make_neopixel",
    "make_neopixel_spi",
    "make_pixels",
    "pixel_values",
]

log = logging.getLogger(__name__)


class PixelStrip(Protocol):
    """The part of ``neopixel.NeoPixel`` the lights use."""

    def fill(self, color: Any) -> None: ...

    def show(self) -> None: ...

    def deinit(self) -> None: ...


def pixel_values(state: LightState, config: LightsConfig) -> tuple[int, ...]:
    """The byte values (R, G, B[, W]) every pixel gets for ``state``.

    The emitted colour is colour × brightness/255 × max_brightness. On an RGBW part the
    grey part common to R, G and B goes to the white LED (W = min(R, G, B), subtracted from
    each), which is what the white LED is for: brighter, truer white at lower current.
    """
    k = config.max_brightness * 255.0
    r, g, b = (round(min(max(c, 0.0), 1.0) * k) for c in state.emitted())
    if not config.has_white:
        return (r, g, b)
    if not config.use_white:
        return (r, g, b, 0)
    w = min(r, g, b)
    return (r - w, g - w, b - w, w)


def _is_pi5() -> bool:
    from yolo_robot.body.pi.detect import compatible, is_pi5_family

    return is_pi5_family(compatible())


class SpidevBus:
    """The part of ``busio.SPI`` that ``neopixel_spi`` uses, on a Linux spidev device.

    Through Adafruit_PureIO (ioctl on /dev/spidevB.D, Blinka's own SPI backend), without
    ``board``/``busio``: those import Blinka's GPIO pins (libgpiod), which the bus does not
    need. One owner, so the lock is always free.
    """

    def __init__(self, device: str = "/dev/spidev0.0") -> None:
        from Adafruit_PureIO.spi import SPI

        self._spi = SPI(device)
        self.frequency = 0

    def try_lock(self) -> bool:
        return True

    def unlock(self) -> None:
        pass

    def configure(
        self, *, baudrate: int = 100_000, polarity: int = 0, phase: int = 0, bits: int = 8
    ) -> None:
        self._spi.max_speed_hz = baudrate
        self._spi.mode = (polarity << 1) | phase
        self._spi.bits_per_word = bits
        self.frequency = baudrate

    def write(self, buf: bytes, *, start: int = 0, end: int | None = None) -> None:
        self._spi.writebytes(buf[start:end])

    def deinit(self) -> None:
        self._spi.close()


def _strip_options(config: LightsConfig) -> dict[str, Any]:
    """Both libraries' options: the library's brightness stays 1 (the values are ours),
    written only on ``show``."""
    order = config.order
    return {"bpp": len(order), "brightness": 1.0, "auto_write": False, "pixel_order": order}


def make_neopixel_spi(config: LightsConfig, bus: Any = None) -> PixelStrip:
    """A ``neopixel_spi.NeoPixel_SPI`` on ``bus`` (default: /dev/spidev0.0, MOSI = GPIO 10).

    Each data bit is one SPI byte at 6.4 MHz (the library's default): 0b11000000 for a 0
    (about 310 ns high), 0b11110000 for a 1 (about 625 ns), inside the SK6812's timing.
    """
    import neopixel_spi

    if bus is None:
        try:
            bus = SpidevBus()
        except OSError as exc:
            raise HardwareError(
                f"lights on SPI (GPIO 10): {exc} (SPI off: dtparam=spi=on; or the spi group)"
            ) from exc
    strip: PixelStrip = neopixel_spi.NeoPixel_SPI(bus, config.count, **_strip_options(config))
    return strip


def make_pixels(config: LightsConfig) -> PixelStrip:
    """The pixel strip of ``lights.driver``."""
    return make_neopixel_spi(config) if config.driver == "spi" else make_neopixel(config)


def make_neopixel(config: LightsConfig, pin: Any = None) -> PixelStrip:
    """A ``neopixel.NeoPixel`` for the config (``pin`` overrides ``board.D<pin>``)."""
    import board
    import neopixel

    if pin is None:
        pin = getattr(board, f"D{config.pin}", None)
        if pin is None:
            raise HardwareError(f"lights: this board has no pin D{config.pin}")
    if config.dma != 10 and not _is_pi5():
        # Blinka's rpi_ws281x driver (Pi 1–4) reads its DMA channel from this constant.
        from adafruit_blinka.microcontroller.bcm283x import neopixel as ws

        ws.LED_DMA_NUM = config.dma
    strip: PixelStrip = neopixel.NeoPixel(pin, config.count, **_strip_options(config))
    return strip


class NeoPixelLights(Lights):
    """All pixels of the jewel one colour; writes only when the values change."""

    def __init__(
        self,
        config: LightsConfig,
        *,
        pixels_factory: Callable[[LightsConfig], PixelStrip] | None = None,
    ) -> None:
        self.config = config
        self.pixels_factory = pixels_factory or make_pixels
        self._pixels: PixelStrip | None = None
        self.values: tuple[int, ...] | None = None

    def open(self) -> None:
        try:
            self._pixels = self.pixels_factory(self.config)
        except HardwareError:
            raise
        except (ImportError, OSError, RuntimeError, ValueError, NotImplementedError) as exc:
            hint = (
                " (the LED driver needs root on a Pi 1-4: wire the jewel to GPIO 10 for the "
                "spi driver, or `service install --privileged`; docs/robot.md)"
                if "mmap" in str(exc)
                else ""
            )
            raise HardwareError(
                f"lights on GPIO {self.config.pin}: {type(exc).__name__}: {exc}{hint}"
            ) from exc
        self.values = None
        self.off()

    def show(self, state: LightState) -> None:
        if self._pixels is None:
            return
        values = pixel_values(state, self.config)
        if values == self.values:
            return
        self._pixels.fill(values)
        self._pixels.show()
        self.values = values

    def close(self) -> None:
        pixels, self._pixels = self._pixels, None
        if pixels is None:
            return
        try:
            pixels.fill((0,) * len(self.config.order))
            pixels.show()
        finally:
            pixels.deinit()
