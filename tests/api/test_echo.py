"""The ``echo`` movement replays the child's path on the floor (issue 6).

Tolerance, measured on the simulated body: after bringing the recorded touch path and the
robot's driven trail to the same position and size (centre and diagonal of their bounding
boxes), the largest distance between them (Hausdorff) is within 5 % of the figure's size
and the mean distance within 1.5 %. Those ignore the order of the points, so the direction
of travel is checked too: the k-th of 200 evenly spaced points of the trail is on average
within 3 % of the k-th point of the recorded path (``travel_distance``; measured at most
1.4 %, and 12-56 % for the same trail reversed). What remains is the smoothing rounding
off sharp corners and the control tick sampling the replay.
"""

from __future__ import annotations

import itertools
import math
import random
from collections.abc import Sequence
from typing import Any

import pytest

from yolo_robot import (
    Blink,
    Character,
    CreativityProfile,
    HookEvent,
    Hooks,
    Move,
    PhaseProfile,
    Shape,
    StartContext,
    Technique,
    every,
    load_character_text,
    simulate,
)
from yolo_robot.behaviors.echo import (
    STEPS,
    _resample,
    echo_path,
    shape_distance,
    smooth_path,
    travel_distance,
)
from yolo_robot.body.sim import COUNTS_PER_METRE
from yolo_robot.scenario import parse_scenario
from yolo_robot.shapes.base import Point, Recognition

HAUSDORFF_TOLERANCE = 0.05
MEAN_TOLERANCE = 0.015
TRAVEL_TOLERANCE = 0.03


class AlwaysLoops:
    """A recogniser that always says loops, so the creativity map answers every touch."""

    def classify(self, points: Sequence[Point]) -> Recognition:
        return Recognition(Shape.LOOPS, 1.0)


def echo_run(drag: dict[str, Any], speed: float = 40, seconds: float = 6.0) -> dict[str, Any]:
    """Drag the robot once, let go, and record what the echo answer drove."""
    answer = Move("echo", speed, "forward", 1, seconds) + Blink(
        "ease_in_out", "cyan", "high", 1, 2.0
    )
    character = Character(
        "Echo",
        creativity=CreativityProfile(
            rising_action=PhaseProfile(5, Technique.MIRROR, every(answer))
        ),
    )
    hold_for = float(drag.get("seconds", 3.0))
    scenario = parse_scenario(
        {
            "actions": [
                {"at": 1.0, "do": "hold"},
                {"at": 1.2, "do": "drag", **drag},
                {"at": 1.5 + hold_for, "do": "release"},
            ]
        }
    )
    got: dict[str, Any] = {}
    hooks = Hooks(strict=True)

    @hooks.behavior_start
    def started(event: HookEvent) -> None:
        if event["role"] == "creativity":
            got["start"] = event.t
            got["path"] = list(event.session.planner.last_path)

    @hooks.behavior_end
    def ended(event: HookEvent) -> None:
        if event["role"] == "creativity":
            got["end"] = event.t

    ran = simulate(character, scenario, seed=3, hooks=hooks, recognizer=AlwaysLoops())
    got["trail"] = [
        (x * COUNTS_PER_METRE, y * COUNTS_PER_METRE)
        for t, x, y in ran.world.trail
        if got["start"] - 0.03 <= t <= got["end"] + 0.03
    ]
    return got


DRAGS = [{"shape": s.value, "seconds": 2.5} for s in Shape.drawable()] + [
    {"points": [[0, 0], [400, 0], [400, 300], [0, 300], [200, 600]], "seconds": 3.0}
]


@pytest.mark.parametrize("drag", DRAGS, ids=lambda d: str(d.get("shape", "polyline")))
@pytest.mark.parametrize(("speed", "seconds"), [(40, 6.0), (90, 2.0)])
def test_driven_path_matches_the_recorded_one(
    drag: dict[str, Any], speed: float, seconds: float
) -> None:
    got = echo_run(drag, speed, seconds)
    assert got["end"] - got["start"] == pytest.approx(seconds, abs=0.03)
    hausdorff, mean = shape_distance(got["path"], got["trail"])
    assert hausdorff <= HAUSDORFF_TOLERANCE
    assert mean <= MEAN_TOLERANCE
    assert travel_distance(got["path"], got["trail"]) <= TRAVEL_TOLERANCE
    # the check sees direction: the same trail driven backwards is far off
    assert travel_distance(got["path"], got["trail"][::-1]) > 3 * TRAVEL_TOLERANCE


def test_travel_distance_sees_direction_and_start_where_shape_distance_cannot() -> None:
    square = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0), (0.0, 0.0)]
    backwards = square[::-1]
    from_a_corner = square[1:] + square[1:2]
    for other in (backwards, from_a_corner):
        assert shape_distance(square, other)[0] < 0.01  # the same figure
        assert travel_distance(square, other) > 0.2
    assert travel_distance(square, [(2 * x + 7, 2 * y - 3) for x, y in square]) < 1e-9


def test_size_follows_the_robots_speed() -> None:
    drag = {"points": [[0, 0], [600, 0], [600, 400]], "seconds": 3.0}
    slow, fast = echo_run(drag, 30, 4.0), echo_run(drag, 60, 4.0)

    def length(pts: Sequence[Point]) -> float:
        return sum(math.dist(a, b) for a, b in itertools.pairwise(pts))

    assert length(fast["trail"]) / length(slow["trail"]) == pytest.approx(2.0, rel=0.03)


def turning(pts: Sequence[Point]) -> float:
    """Total absolute turning along a path, radians: jitter makes it large."""
    total = 0.0
    for a, b, c in zip(pts, pts[1:], pts[2:], strict=False):
        d = math.atan2(c[1] - b[1], c[0] - b[0]) - math.atan2(b[1] - a[1], b[0] - a[0])
        total += abs((d + math.pi) % (2 * math.pi) - math.pi)
    return total


def test_jittery_sensor_paths_are_smoothed() -> None:
    rng = random.Random(1)
    clean = [(float(i * 10), 300 * math.sin(i / 20)) for i in range(120)]
    noisy = [(x + rng.uniform(-6, 6), y + rng.uniform(-6, 6)) for x, y in clean]
    smoothed = smooth_path(noisy)
    # measured: clean 3.9 rad, noisy 58 rad, smoothed 10.7 rad
    assert turning(smoothed) < turning(_resample(noisy, len(smoothed))) / 4
    hausdorff, _ = shape_distance(clean, smoothed)
    assert hausdorff < 0.03


def test_nothing_to_echo_means_standing_still() -> None:
    assert echo_path(StartContext()) == ()
    assert echo_path(StartContext(path=((0.0, 0.0), (3.0, 4.0)))) == ()  # 5 counts: no motion
    move = Move("echo", 50, "forward", 1, 2.0)
    assert move.sample(1.0, StartContext()).motion.is_still


def test_one_repetition_has_steps_vectors_and_reverse_goes_back() -> None:
    ctx = StartContext(path=tuple((float(x), 0.0) for x in range(0, 1000, 10)))
    vectors = echo_path(ctx)
    assert len(vectors) == STEPS and all(v == (1.0, 0.0) for v in vectors)
    back = Move("echo", 50, "reverse", 1, 2.0).sample(0.5, ctx).motion
    assert (back.x, back.y) == (-1.0, 0.0)


def test_echo_in_a_character_file() -> None:
    ch = load_character_text(
        """
name = "Parrot"

[creativity.rising_action]
minutes = 1.0
technique = "mirror"

[creativity.rising_action.responses.every]
move = { shape = "echo", speed = 40, direction = "forward", repetitions = 1, seconds = 5.0 }
""",
        "parrot.toml",
    )
    answer = ch.creativity.rising_action.responses[Shape.SPIKES]
    (move,) = answer.parts
    assert isinstance(move, Move) and move.shape == "echo"
    ran = simulate(ch, "football", seed=1, recognizer=AlwaysLoops())
    echoes = [
        r
        for r in ran.session.log.records
        if r["type"] == "behavior_start" and r["role"] == "creativity"
    ]
    assert echoes and echoes[0]["parts"][0]["move"] == "echo"
