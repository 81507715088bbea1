"""Touch and wheels through gpiozero: devices built from the pins in the config.

gpiozero is imported only in ``open()``, and the pin factory is passed in (a
``MockFactory`` in tests, ``None`` = gpiozero's default, lgpio on a current Pi), so this
module imports anywhere and the drivers run in CI against mock pins.
"""

from __future__ import annotations

import logging
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, Protocol

from yolo_robot.body.base import TouchSensor, Wheels
from yolo_robot.body.config import TouchConfig, WheelsConfig
from yolo_robot.errors import HardwareError
from yolo_robot.kinematics import WheelCommand

__all__ = ["GpioTouch", "GpioWheels", "park_pins"]

log = logging.getLogger(__name__)

_NEVER = float("-inf")


class _Input(Protocol):
    @property
    def is_active(self) -> bool: ...

    def close(self) -> None: ...


class _Output(Protocol):
    value: float

    def close(self) -> None: ...


def _hardware_error(what: str, exc: Exception, fallbacks: Sequence[str] = ()) -> HardwareError:
    hint = ""
    if type(exc).__name__ in ("BadPinFactory", "PinFactoryFallback"):
        hint = " (no GPIO library could start: install yolo-robot[pi], which brings lgpio)"
    tried = f"; gpiozero said: {'; '.join(fallbacks)}" if fallbacks else ""
    return HardwareError(f"{what}: {type(exc).__name__}: {exc}{hint}{tried}")


@contextmanager
def _quiet_fallbacks() -> Iterator[list[str]]:
    """gpiozero warns once per pin library it cannot load; say it in one log line instead.

    The line is a WARNING either way: when an older library was used, it names the ones
    that were missing (docs/robot.md installs lgpio, the current Pi default); when none
    loaded, it is the real cause (lgpio's notify FIFO in an unwritable directory, no
    /dev/gpiochip*, a permission) that the error alone would hide. The messages are also
    yielded, so the error can carry them.
    """
    from gpiozero import PinFactoryFallback

    caught: list[warnings.WarningMessage] = []
    fallbacks: list[str] = []
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", PinFactoryFallback)
            yield fallbacks
    finally:  # the filters are restored here, so other warnings show as usual
        fallbacks.extend(
            str(w.message) for w in caught if issubclass(w.category, PinFactoryFallback)
        )
        if fallbacks:
            log.warning("gpiozero: %s", "; ".join(fallbacks))
        for w in caught:
            if not issubclass(w.category, PinFactoryFallback):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


class GpioTouch(TouchSensor):
    """The capacitive touch sensor on one input pin (BCM 16, active low, by default)."""

    def __init__(self, config: TouchConfig, *, pin_factory: Any = None) -> None:
        self.config = config
        self.pin_factory = pin_factory
        self._dev: _Input | None = None

    def open(self) -> None:
        from gpiozero import DigitalInputDevice, GPIOZeroError

        c = self.config
        pull_up = {"up": True, "down": False, "none": None}[c.pull]
        # gpiozero infers the active level from a pull; without one it must be told.
        active_state = None if pull_up is not None else not c.active_low
        fallbacks: list[str] = []
        try:
            with _quiet_fallbacks() as fallbacks:
                self._dev = DigitalInputDevice(
                    c.pin, pull_up=pull_up, active_state=active_state, pin_factory=self.pin_factory
                )
        except (GPIOZeroError, OSError, RuntimeError) as exc:
            raise _hardware_error(f"touch sensor on GPIO {c.pin}", exc, fallbacks) from exc

    def is_touched(self) -> bool:
        return self._dev is not None and bool(self._dev.is_active)

    def close(self) -> None:
        dev, self._dev = self._dev, None
        if dev is not None:
            dev.close()


class GpioWheels(Wheels):
    """The three wheel motors: a PWM speed pin and a direction pin each.

    ``drive`` writes the command's duties (0–1) and direction levels (high = forward,
    unless the wheel is configured ``reverse``). Before ``open`` and after ``close`` it does
    nothing, so a stop on any exit path is always safe to call.

    A wheel that changes direction is never reversed while it turns: lgpio applies a new
    duty only at the start of the next PWM cycle (lgPthTx.c), so flipping the direction pin
    with the new duty would run the wheel backwards at its old speed for up to a cycle
    (50 ms at 20 Hz). Instead its duty goes to 0 first, and the direction pin flips (with
    the new duty) at the first drive at least one full PWM period later.
    """

    def __init__(
        self,
        config: WheelsConfig,
        *,
        pin_factory: Any = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.config = config
        self.pin_factory = pin_factory
        self.clock = clock
        self._pwm: list[_Output] = []
        self._dir: list[_Output] = []
        self.command: WheelCommand | None = None
        #: What each wheel's pins show now: duty, direction pin level, since when duty is 0.
        self._duty = [0.0, 0.0, 0.0]
        self._high = [False, False, False]
        self._zero_since = [_NEVER] * 3

    def open(self) -> None:
        from gpiozero import GPIOZeroError

        c = self.config
        fallbacks: list[str] = []
        try:
            with _quiet_fallbacks() as fallbacks:
                self._open_pins()
        except (GPIOZeroError, OSError, RuntimeError) as exc:
            self.close()
            raise _hardware_error(
                f"wheels on GPIO {c.pwm_pins}/{c.direction_pins}", exc, fallbacks
            ) from exc
        self._duty = [0.0, 0.0, 0.0]
        self._high = [False, False, False]
        self._zero_since = [_NEVER] * 3  # freshly claimed at 0: no PWM cycle is running

    def _open_pins(self) -> None:
        from gpiozero import DigitalOutputDevice, PWMOutputDevice

        c = self.config
        for pwm_pin, dir_pin in zip(c.pwm_pins, c.direction_pins, strict=True):
            self._dir.append(
                DigitalOutputDevice(dir_pin, initial_value=False, pin_factory=self.pin_factory)
            )
            self._pwm.append(
                PWMOutputDevice(
                    pwm_pin, frequency=c.frequency, initial_value=0.0, pin_factory=self.pin_factory
                )
            )

    @property
    def is_open(self) -> bool:
        return len(self._pwm) == 3

    def drive(self, command: WheelCommand) -> None:
        # The session drives every tick (that feeds the watchdog); the pins are written
        # only when the command changes, or while a reversal waits for its PWM cycle.
        if not self.is_open or command == self.command:
            return
        now = self.clock()
        period = 1.0 / self.config.frequency
        done = True
        for i in range(3):
            duty = min(max(command.duties[i], 0.0), 1.0)
            high = command.forward[i] != self.config.reverse[i]
            if high != self._high[i] and duty > 0:
                if self._duty[i] > 0:  # turning the other way now: stop it first
                    self._set_duty(i, 0.0, now)
                    done = False
                    continue
                if now - self._zero_since[i] < period:  # its last PWM cycle may still run
                    done = False
                    continue
                self._dir[i].value = 1.0 if high else 0.0
                self._high[i] = high
            self._set_duty(i, duty, now)
        # Not done: the same command is applied again at the next drive, until it is.
        self.command = command if done else None

    def _set_duty(self, i: int, duty: float, now: float) -> None:
        if duty == 0 and self._duty[i] > 0:
            self._zero_since[i] = now
        self._pwm[i].value = duty
        self._duty[i] = duty

    def stop(self) -> None:
        """Every speed pin to 0 (tries all three); the wheels are off.

        The direction pins stay as they are: flipping one now, while the last PWM cycle of
        the old duty may still run, would be the very reversal ``drive`` avoids. They go
        low in ``close``, once the PWM itself has been stopped.
        """
        now = self.clock()
        for i, dev in enumerate(self._pwm):
            try:
                dev.value = 0.0
            except Exception:
                log.exception("could not set a wheel's speed pin to 0")
            if self._duty[i] > 0:
                self._zero_since[i] = now
            self._duty[i] = 0.0
        self.command = None

    def close(self) -> None:
        self.stop()
        for dev in self._pwm:  # closing a PWM device ends its PWM (frequency None)
            try:
                dev.close()
            except Exception:
                log.exception("could not release a wheel's speed pin")
        for dev in self._dir:
            try:
                dev.value = 0.0
                dev.close()
            except Exception:
                log.exception("could not release a wheel's direction pin")
        if self._pwm or self._dir:
            park_pins(self.factory(), (*self.config.pwm_pins, *self.config.direction_pins))
        self._pwm.clear()
        self._dir.clear()
        self._high = [False, False, False]

    def factory(self) -> Any:
        """The pin factory the wheels use (gpiozero's default unless one was given)."""
        if self.pin_factory is not None:
            return self.pin_factory
        from gpiozero import Device

        return Device.pin_factory


def stop_pins(factory: Any, pins: tuple[int, ...]) -> None:
    """Drive each line low, then park it (:func:`park_pins`): for pins known only as
    numbers (a damaged config's), not as a wheel's speed or direction."""
    if factory is None:
        return
    for number in pins:
        try:
            pin = factory.pin(number)
            pin.function = "output"
            pin.state = 0
        except Exception:
            log.exception("could not set GPIO %s to 0", number)
    park_pins(factory, pins)


def park_pins(factory: Any, pins: tuple[int, ...]) -> None:
    """Leave each released motor line an input with its pull-down on, for good.

    gpiozero's ``close`` makes a pin a *floating* input (lgpio: ``SET_PULL_NONE``, the bias
    disabled), and a floating driver input may read high. So each line is switched to an
    input with pull-down, and taken out of the factory's pin table: gpiozero's own close of
    the factory at exit (``PiFactory.close`` closes every pin in that table) then leaves
    it so, and lgpio's ``gpiochip_close`` releases the line as it is (the kernel keeps a
    released line's bias unless ``dtparam=strict_gpiod``, which restores the default:
    pull-down on GPIO 9-27, where the motor pins are). Each pin is tried on its own.
    """
    if factory is None:
        return
    table = getattr(factory, "pins", None)
    for number in pins:
        try:
            pin = factory.pin(number)
            pin.function = "input"
            pin.pull = "down"
        except Exception:
            log.exception("could not leave GPIO %s pulled down", number)
            continue
        if isinstance(table, dict):
            for key, value in list(table.items()):
                if value is pin:
                    del table[key]
