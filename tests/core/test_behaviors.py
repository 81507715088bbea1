import math

import pytest

from yolo_robot.behaviors import NOTHING, Blink, Composed, Move, StartContext
from yolo_robot.color import BLACK, WHITE, Color, LightState
from yolo_robot.errors import BehaviorError, YoloError
from yolo_robot.kinematics import wheel_command

RED = Color(1, 0, 0)
BLUE = Color(0, 0, 1)
FROM_BLACK = StartContext(LightState(BLACK, 0.0))
Q = 1 - math.cos(math.pi / 4)  # ease-in-sine at the half-way point


def light(b: Blink, t: float, ctx: StartContext = FROM_BLACK) -> LightState:
    out = b.sample(t, ctx)
    assert out.light is not None
    return out.light


def test_instant_blink_shows_target_then_end_colour_for_the_last_tenth() -> None:
    b = Blink("instant", RED, "high", 2, 1.0, BLUE)
    assert light(b, 0.0) == LightState(RED, 255)
    assert light(b, 0.88) == LightState(RED, 255)
    assert light(b, 0.95) == LightState(BLUE, 255)
    assert light(b, 1.0) == LightState(RED, 255)  # second repetition
    assert light(b, 1.92) == LightState(BLUE, 255)
    assert b.is_over(2.0) and not b.is_over(1.99)
    assert light(b, 2.0) == LightState(BLUE, 255)


def test_linear_blink_interpolates_colour_and_brightness_from_the_start_state() -> None:
    b = Blink("linear", WHITE, "medium", 1, 2.0)
    mid = light(b, 1.0)
    assert mid.color.rgb == pytest.approx((0.5, 0.5, 0.5))
    assert mid.brightness == pytest.approx(90.0)
    start = StartContext(LightState(RED, 255))
    assert light(b, 0.0, start) == LightState(RED, 255)
    assert light(b, 1.0, start).color.rgb == pytest.approx((1.0, 0.5, 0.5))
    assert light(b, 1.0, start).brightness == pytest.approx(217.5)


def test_ease_in_follows_the_sine_curve() -> None:
    b = Blink("ease-in", RED, "high", 3, 2.0)
    assert light(b, 1.0).color.rgb == pytest.approx((Q, 0, 0))
    assert light(b, 1.0).brightness == pytest.approx(255 * Q)
    assert light(b, 3.0).color.rgb == pytest.approx((Q, 0, 0))  # each repetition restarts


def test_ease_out_fades_from_target_to_black() -> None:
    b = Blink("ease_out", RED, "low", 1, 2.0)
    assert light(b, 0.0) == LightState(RED, 120)
    assert light(b, 1.0).color.rgb == pytest.approx((math.cos(math.pi / 4), 0, 0))
    assert light(b, 1.0).brightness == 120
    assert light(b, 1.999).color.red == pytest.approx(0.0, abs=1e-3)


def test_ease_in_out_rises_then_falls() -> None:
    b = Blink("ease_in_out", BLUE, "high", 1, 2.0, RED)
    assert light(b, 0.5).color.rgb == pytest.approx((0, 0, Q))
    assert light(b, 1.0) == LightState(BLUE, 255)
    assert light(b, 1.5).color.rgb == pytest.approx((0, 0, math.cos(math.pi / 4)))
    assert light(b, 2.0) == LightState(RED, 255)  # finished: the end colour


def test_forever_blink_never_ends_and_bad_parameters_are_refused() -> None:
    assert not Blink("instant", WHITE, "high", 0, 1.0).is_over(1e9)
    with pytest.raises(BehaviorError, match="not one of"):
        Blink("sparkle", WHITE)
    with pytest.raises(YoloError):
        Blink("instant", WHITE, seconds=0)
    with pytest.raises(ValueError):
        Blink("instant", WHITE, repetitions=-1)


def vec(m: Move, t: float) -> tuple[float, float]:
    out = m.sample(t, StartContext())
    return (out.motion.x, out.motion.y)


def test_spikes_drive_each_vector_for_half_a_repetition() -> None:
    m = Move("spikes", 80, "forward", 3, 1.5)
    assert vec(m, 0.0) == (1, 1)
    assert vec(m, 0.74) == (1, 1)
    assert vec(m, 0.76) == (1, -1)
    assert vec(m, 1.5) == (1, 1)
    assert m.sample(0.2, StartContext()).motion.speed == 80
    assert m.is_over(4.5)
    assert m.sample(4.5, StartContext()).motion.is_still


def test_reverse_and_alternating_directions() -> None:
    r = Move("spikes", 50, "reverse", 1, 1.0)
    assert [vec(r, 0.1), vec(r, 0.6)] == [(-1, 1), (-1, -1)]
    a = Move("straight", 50, "alternating", 2, 1.0)
    assert vec(a, 0.5) == (1, 0)
    assert vec(a, 1.5) == (-1, 0)


def test_every_movement_shape_has_the_spec_path() -> None:
    rect = Move("rect", 50, "forward", 1, 4.0)
    assert [vec(rect, t) for t in (0.5, 1.5, 2.5, 3.5)] == [(1, 0), (0, 1), (1, 0), (0, -1)]
    fab = Move("forward-and-back", 50, "forward", 1, 2.0)
    assert [vec(fab, 0.5), vec(fab, 1.5)] == [(1, 0), (-1, 0)]
    circle = Move("circle", 40, "forward", 1, 24.0)
    assert vec(circle, 6.5) == pytest.approx((0, 1), abs=1e-12)
    loops = Move("loops", 40, "forward", 1, 24.0)
    assert vec(loops, 0.5) == pytest.approx((4, 0))
    assert vec(loops, 12.5) == pytest.approx((-36, 0), abs=1e-9)
    curved = Move("curved", 40, "forward", 1, 48.0)
    assert vec(curved, 6.5) == pytest.approx((3.33, 20))
    assert vec(curved, 30.5) == pytest.approx((3.33, 20))  # second period


def test_movement_duty_cycles_through_the_kinematics() -> None:
    m = Move("straight", 180, "forward", 1, 1.5)
    assert m.speed == 90
    out = m.sample(0.3, StartContext()).motion
    cmd = wheel_command(out.x, out.y, out.speed)
    assert cmd.duties == pytest.approx((0.9, 0.0, 0.9))
    assert cmd.forward == (False, False, True)
    with pytest.raises(BehaviorError):
        Move("zigzag")
    with pytest.raises(BehaviorError):
        Move("straight", -1)


def test_composed_runs_parts_together_and_keeps_the_end_colour() -> None:
    c = Blink("instant", RED, "high", 1, 1.0) + Move("circle", 40, "forward", 3, 5.0)
    assert isinstance(c, Composed) and len(c.parts) == 2
    assert c.total_duration == 15.0
    at_half = c.sample(0.5, FROM_BLACK)
    assert at_half.light == LightState(RED, 255) and not at_half.motion.is_still
    later = c.sample(2.0, FROM_BLACK)
    assert later.light == LightState(BLACK, 255) and not later.motion.is_still
    assert c.is_over(15.0) and not c.is_over(14.9)
    assert c.end_output(3.0, FROM_BLACK).motion.is_still


def test_later_running_light_part_wins() -> None:
    c = Composed([Blink("instant", RED, "high", 1, 1.0), Blink("ease_out", BLUE, "low", 1, 1.0)])
    assert c.sample(0.0, FROM_BLACK).light == LightState(BLUE, 120)


def test_empty_composed_is_over_at_once() -> None:
    assert NOTHING.is_empty and NOTHING.is_over(0.0)
    assert NOTHING.sample(0.0, FROM_BLACK).light is None


def test_a_blinks_colours_are_read_only() -> None:
    """Its light states are built once, so a colour changed afterwards could never show."""
    b = Blink("linear", "red", "high", 1, 1.0, end_color="blue")
    for attr in ("color", "brightness", "end_color"):
        with pytest.raises(AttributeError):
            setattr(b, attr, "green")
    assert b.target.color == Color.parse("red") and b.end_state.color == Color.parse("blue")
