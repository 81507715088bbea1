"""Lights safe for children's eyes: which blinks flash brightly more than 3 times a second."""

from __future__ import annotations

import pytest

from yolo_robot.behaviors import Blink, Move
from yolo_robot.behaviors.safety import flash_rate, flash_warnings, relative_luminance


@pytest.mark.parametrize(
    ("blink", "rate"),
    [
        (Blink("instant", "white", "high", 10, 0.2), 5.0),
        (Blink("ease_in_out", "white", "high", 0, 0.25), 4.0),  # fades to black each time
        (Blink("instant", "red", "medium", 4, 0.2), 5.0),  # a saturated red, medium counts
        (Blink("instant", "white", "low", 10, 0.2), 0.0),  # dim
        (Blink("instant", "white", "high", 1, 0.1), 0.0),  # one flash is not flashing
        (Blink("instant", "red", "high", 10, 0.2, end_color="red"), 0.0),  # no change at all
        # WCAG: the darker state must be below 0.8 relative luminance for a general flash
        (Blink("instant", "white", "high", 10, 0.2, end_color="#eeeeee"), 0.0),
        (Blink("instant", "white", "high", 10, 0.5), 2.0),  # slow: a rate, under the limit
        # pure blue on black changes luminance by 0.07 only: under WCAG's 10 %
        (Blink("instant", "blue", "high", 10, 0.1), 0.0),
    ],
)
def test_flash_rate(blink: Blink, rate: float) -> None:
    assert flash_rate(blink) == pytest.approx(rate)


def test_relative_luminance_is_wcags() -> None:
    assert relative_luminance((1.0, 1.0, 1.0)) == pytest.approx(1.0)
    assert relative_luminance((0.0, 0.0, 0.0)) == 0.0
    assert relative_luminance((1.0, 0.0, 0.0)) == pytest.approx(0.2126)


def test_each_flashing_part_warns_at_its_own_path() -> None:
    fast = Blink("instant", "white", "high", 10, 0.2)
    both = fast + Blink("instant", "yellow", "high", 10, 0.1) + Move("circle")
    assert [w.split(":")[0] for w in flash_warnings(both, "general.hello")] == [
        "general.hello.blink[0]",
        "general.hello.blink[1]",
    ]
    [one] = flash_warnings(fast + Move("circle"), "social.attention")
    assert one.startswith("social.attention.blink: flashes 5 times a second")
    assert "make seconds at least 0.34" in one
