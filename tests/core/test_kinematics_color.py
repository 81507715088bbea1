import math

import pytest

from yolo_robot.color import BLACK, Brightness, Color, LightState, parse_brightness
from yolo_robot.kinematics import STOP, body_velocity, clip_speed, wheel_command


def test_straight_drives_the_outer_wheels_against_each_other() -> None:
    cmd = wheel_command(1, 0, 90)
    assert cmd.duties == pytest.approx((0.9, 0.0, 0.9))
    assert cmd.forward == (False, False, True)


def test_spikes_vector_follows_the_matrix() -> None:
    # F = T · [y, x, w] with x = y = 1: (0.333 - 0.577, -0.667, 0.333 + 0.577)
    cmd = wheel_command(1, 1, 50)
    f = (0.333 - 0.577, -0.667, 0.333 + 0.577)
    peak = max(abs(v) for v in f)
    assert cmd.duties == pytest.approx(tuple(abs(v) / peak * 0.5 for v in f))
    assert cmd.forward == (False, False, True)


def test_sideways_motion_uses_all_three_wheels() -> None:
    cmd = wheel_command(0, 1, 60)
    assert cmd.duties == pytest.approx((0.333 / 0.667 * 0.6, 0.6, 0.333 / 0.667 * 0.6))
    assert cmd.forward == (True, False, True)


def test_speed_is_clipped_to_90_and_zero_motion_stops() -> None:
    assert wheel_command(1, 0, 180).duties == pytest.approx((0.9, 0.0, 0.9))
    assert clip_speed(-5) == 0.0
    assert clip_speed(math.nan) == 0.0
    assert wheel_command(0, 0, 90) == STOP
    assert wheel_command(1, 0, 0) == STOP


def test_inverse_kinematics_recovers_the_direction() -> None:
    for x, y in [(1, 0), (0, 1), (1, 1), (-1, 0.5)]:
        vx, vy, w = body_velocity(wheel_command(x, y, 90), 1.0)
        n = math.hypot(x, y)
        assert (vx / math.hypot(vx, vy), vy / math.hypot(vx, vy)) == pytest.approx((x / n, y / n))
        assert w == pytest.approx(0.0, abs=1e-9)


def test_colours_parse_from_names_hex_and_rgb() -> None:
    assert Color.parse("red") == Color(1, 0, 0)
    assert Color.parse("#ff6699") == Color(1.0, 0.4, 0.6)
    assert Color.parse([0.5, 0, 0.5]).rgb == (0.5, 0.0, 0.5)
    with pytest.raises(ValueError, match="0–1"):
        Color.parse([255, 0, 0])
    with pytest.raises(ValueError, match="not a colour"):
        Color.parse("reddish")


def test_brightness_levels_and_emitted_light() -> None:
    assert [int(b) for b in Brightness] == [0, 120, 180, 255]
    assert parse_brightness("medium") == 180.0
    assert parse_brightness(17) == 17.0
    with pytest.raises(ValueError):
        parse_brightness(300)
    assert LightState(Color(1, 0.5, 0), 102).emitted() == pytest.approx((0.4, 0.2, 0.0))
    assert LightState(BLACK, 255).is_off
